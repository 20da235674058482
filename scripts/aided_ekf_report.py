#!/usr/bin/python3
"""The LiDAR-aided EKF of one run, per segment type of the simulated drive.

Reads a run folder of `ins_ndt_fdie run` (errors_<solution>.csv, fault_isolation_<filter>.csv)
and the simulator's segments.csv; prints and writes (Markdown + JSON):
  - 2D / 3D RMSE of every solution per segment type (and the whole drive),
  - GNSS fixes fused and rejected by the chi-square test of each filter per segment type
    (the aided filter's tighter prediction is what lets the test reject NLOS fixes),
  - the LiDAR relative motions fused and rejected, and the mean NIS of the fused ones
    (chi-square with 6 degrees of freedom: mean 6 when the measurement noise is right).
Usage: aided_ekf_report.py --run DIR --segments segments.csv [--aided ins_gnss_lidar]
       [--baseline ins_gnss_fi] [--md OUT.md] [--json OUT.json]
"""
import argparse
import csv
import json
import math
import os
import sys


def read_segments(path):
    with open(path) as f:
        return [(float(r["start_s"]), float(r["end_s"]), r["label"]) for r in csv.DictReader(f)]


def label_at(segments, t):
    for start, end, label in segments:
        if start <= t < end:
            return label
    return None


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def rmse(values):
    return math.sqrt(sum(v * v for v in values) / len(values)) if values else float("nan")


def errors_by_segment(run, solution, segments):
    path = os.path.join(run, f"errors_{solution}.csv")
    if not os.path.exists(path):
        return None
    out = {}
    for r in read_csv(path):
        t = float(r["time_s"])
        for key in (label_at(segments, t), "all"):
            if key is None:
                continue
            e = out.setdefault(key, {"2d": [], "3d": []})
            e["2d"].append(float(r["horizontal_m"]))
            e["3d"].append(float(r["spatial_m"]))
    return {k: {"n": len(v["2d"]), "rmse_2d_m": rmse(v["2d"]), "rmse_3d_m": rmse(v["3d"]),
                "max_2d_m": max(v["2d"])} for k, v in out.items()}


def decisions_by_segment(run, filter_name, segments):
    path = os.path.join(run, f"fault_isolation_{filter_name}.csv")
    if not os.path.exists(path):
        return None
    out = {}
    for r in read_csv(path):
        kind = r["update"]
        if kind not in ("gnss_position", "gnss_horizontal", "lidar_motion"):
            continue
        kind = "lidar_motion" if kind == "lidar_motion" else "gnss"
        t = float(r["time_s"])
        for key in (label_at(segments, t), "all"):
            if key is None:
                continue
            c = out.setdefault(key, {}).setdefault(
                kind, {"fused": 0, "rejected": 0, "nis_sum": 0.0})
            if r["accepted"] == "1":
                c["fused"] += 1
                c["nis_sum"] += float(r["lambda"])
            else:
                c["rejected"] += 1
    for counts in out.values():
        for c in counts.values():
            c["mean_nis_fused"] = c.pop("nis_sum") / c["fused"] if c["fused"] else float("nan")
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--run", required=True)
    p.add_argument("--segments", required=True)
    p.add_argument("--aided", default="ins_gnss_lidar")
    p.add_argument("--baseline", default="ins_gnss_fi")
    p.add_argument("--solutions", default="ins_gnss_lidar,ins_gnss_fi,rts,ndt,ndt_fde")
    p.add_argument("--md")
    p.add_argument("--json")
    a = p.parse_args()
    if not os.path.isdir(a.run):
        sys.exit(f"aided_ekf_report: no run folder {a.run}")
    segments = read_segments(a.segments)
    labels = []
    for _, _, label in segments:
        if label not in labels:
            labels.append(label)
    labels.append("all")
    solutions = {s: errors_by_segment(a.run, s, segments) for s in a.solutions.split(",")}
    solutions = {s: v for s, v in solutions.items() if v}
    filters = {f: decisions_by_segment(a.run, f, segments) for f in (a.aided, a.baseline)}
    filters = {f: v for f, v in filters.items() if v}

    lines = [f"## LiDAR-aided EKF by segment type: {a.run}", ""]
    lines.append("| segment | " + " | ".join(f"{s} 2D / 3D RMSE [m]" for s in solutions) +
                 f" | 2D gain of {a.aided} vs {a.baseline} |")
    lines.append("|---|" + "---|" * (len(solutions) + 1))
    for label in labels:
        cells = []
        for s in solutions:
            e = solutions[s].get(label)
            cells.append(f"{e['rmse_2d_m']:.3f} / {e['rmse_3d_m']:.3f}" if e else "-")
        aided, base = solutions.get(a.aided, {}).get(label), solutions.get(a.baseline, {}).get(label)
        gain = (f"{100 * (base['rmse_2d_m'] - aided['rmse_2d_m']) / base['rmse_2d_m']:.1f} %"
                if aided and base and base["rmse_2d_m"] > 0 else "-")
        lines.append(f"| {label} | " + " | ".join(cells) + f" | {gain} |")
    lines += ["", "| segment | " + " | ".join(
        f"{f}: GNSS fused / rejected" for f in filters) +
        f" | {a.aided}: LiDAR motions fused / rejected (mean NIS of fused, chi2_6 mean 6) |",
        "|---|" + "---|" * (len(filters) + 1)]
    for label in labels:
        cells = []
        for f in filters:
            g = filters[f].get(label, {}).get("gnss")
            cells.append(f"{g['fused']} / {g['rejected']}" if g else "-")
        m = filters.get(a.aided, {}).get(label, {}).get("lidar_motion")
        cells.append(f"{m['fused']} / {m['rejected']} ({m['mean_nis_fused']:.2f})" if m else "-")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    text = "\n".join(lines) + "\n"
    print(text)
    if a.md:
        with open(a.md, "w") as f:
            f.write(text)
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"run": a.run, "solutions": solutions, "filters": filters}, f, indent=1)


if __name__ == "__main__":
    main()
