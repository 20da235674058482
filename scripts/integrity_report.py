#!/usr/bin/python3
"""@brief Integrity evaluation of `ins_ndt_fdie run` outputs: availability, error/PL, MI, HMI.

usage: integrity_report.py --run DIR [--run DIR ...] [--solution NAME] [--levels FILE.csv]
                           [--md OUT.md]
                           [--json OUT.json] [--stanford PREFIX] [--title T]

Each DIR holds integrity_<NAME>.csv (the IntegrityMonitor's levels), errors_<NAME>.csv (the
solution's error against the reference, written by `run` with a reference) and segments.csv
(written by `run --scenario`); faults.csv when the scenario injected GNSS faults. Per run and
per segment type, for both alert-limit sets of Reid et al. 2019 (the levels do not depend on
the set; availability and alerts do):
  availability   share of epochs with usable levels within the lateral, longitudinal and
                 vertical alert limits and no failed separation test;
  error/PL       the largest |error| / PL per axis over epochs with usable levels;
  err > PL       epochs whose error exceeds the level, alerted or not (the bound failed);
  MI             misleading information: |error| > PL on an axis and no alert;
  HMI            hazardously misleading: |error| > AL on an axis and no alert.
Along/cross errors are those of `eval` (the reference's heading); where it has none (standing
still) the horizontal error stands in for both (never smaller). Per fault of faults.csv: the
largest errors and PLs during and 10 s after it, and its MI/HMI counts. --stanford writes
PREFIX_<axis>.png: error vs PL (2-D histogram), the alert limit and the regions shaded.
Uses only Debian's numpy and matplotlib (Agg backend).
"""

import argparse
import csv
import json
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
from matplotlib.colors import LogNorm  # noqa: E402

ALERT_LIMITS = {  # Reid et al. 2019 (SAE J. CAV 2(3)); vertical: road-level separation
    "local_street": {"lateral": 0.29, "longitudinal": 0.29, "vertical": 1.30},
    "freeway": {"lateral": 0.57, "longitudinal": 1.40, "vertical": 1.30},
}
AXES = ("lateral", "longitudinal", "vertical")
AFTER_FAULT_S = 10.0
# Reasons whose levels are not claimed (bad or missing input, no consistency factor yet).
UNUSABLE_PREFIXES = ("primary_", "sub_filter_", "consistency_")
# Reasons that alert whatever the levels (the primary's GNSS is locked out).
FORCED_ALERT_REASONS = ("gnss_locked_out",)


def read_csv(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    return rows[0], rows[1:]


def load_run(run_dir, solution, levels_file=None):
    """Epochs with levels and errors, joined on time (ms)."""
    header, rows = read_csv(os.path.join(run_dir, levels_file or "integrity_%s.csv" % solution))
    col = {name: i for i, name in enumerate(header)}
    levels = {}
    for r in rows:
        levels[round(float(r[col["time_s"]]) * 1000.0)] = r
    eheader, erows = read_csv(os.path.join(run_dir, "errors_%s.csv" % solution))
    ecol = {name: i for i, name in enumerate(eheader)}
    out = {k: [] for k in ("t", "pl_lateral", "pl_longitudinal", "pl_vertical", "usable",
                           "detected", "forced_alert", "err_lateral", "err_longitudinal",
                           "err_vertical", "reason", "inflation_lateral",
                           "inflation_longitudinal", "inflation_vertical")}
    for e in erows:
        key = round(float(e[ecol["time_s"]]) * 1000.0)
        r = levels.get(key)
        if r is None:
            continue
        horizontal = abs(float(e[ecol["horizontal_m"]]))
        along, cross = float(e[ecol["along_m"]]), float(e[ecol["cross_m"]])
        out["t"].append(key / 1000.0)
        out["pl_lateral"].append(float(r[col["lateral_pl_m"]]))
        out["pl_longitudinal"].append(float(r[col["longitudinal_pl_m"]]))
        out["pl_vertical"].append(float(r[col["vertical_pl_m"]]))
        out["usable"].append(not r[col["reason"]].startswith(UNUSABLE_PREFIXES))
        out["detected"].append(r[col["fault_detected"]] == "1")
        out["forced_alert"].append(r[col["reason"]] in FORCED_ALERT_REASONS)
        out["reason"].append(r[col["reason"]].split(":")[0])
        for a in AXES:  # the consistency factor (1 where the CSV has none)
            name = "%s_inflation" % a
            out["inflation_" + a].append(float(r[col[name]]) if name in col else 1.0)
        out["err_lateral"].append(abs(cross) if np.isfinite(cross) else horizontal)
        out["err_longitudinal"].append(abs(along) if np.isfinite(along) else horizontal)
        out["err_vertical"].append(abs(float(e[ecol["up_m"]])))
    arrays = {k: np.array(v) for k, v in out.items()}
    arrays["label"] = segment_labels(run_dir, arrays["t"])
    arrays["unmatched_levels"] = len(levels) - len(arrays["t"])
    return arrays


def segment_labels(run_dir, times):
    path = os.path.join(run_dir, "segments.csv")
    labels = np.array(["none"] * len(times), dtype=object)
    if not os.path.exists(path):
        return labels
    _, rows = read_csv(path)
    for start, end, label in rows:
        labels[(times >= float(start)) & (times < float(end))] = label
    return labels


def faults_of(run_dir):
    path = os.path.join(run_dir, "faults.csv")
    if not os.path.exists(path):
        return []
    header, rows = read_csv(path)
    return [dict(zip(header, r)) for r in rows]


def statistics(ep, mask, limits):
    """Availability, error/PL, MI and HMI of the epochs in mask for one alert-limit set."""
    n = int(mask.sum())
    within = ep["usable"].copy()
    for a in AXES:
        within &= ep["pl_" + a] <= limits[a]
    available = within & ~ep["detected"] & ~ep["forced_alert"]
    alert = ~available
    s = {"epochs": n, "available": int((available & mask).sum()),
         "availability": float((available & mask).sum() / n) if n else float("nan")}
    usable = mask & ep["usable"]
    for a in AXES:
        err, pl = ep["err_" + a], ep["pl_" + a]
        ratio = err[usable] / np.maximum(pl[usable], 1e-12)
        s[a] = {"max_error_m": float(err[mask].max()) if n else float("nan"),
                "max_error_over_pl": float(ratio.max()) if ratio.size else float("nan"),
                "error_above_pl": int((usable & (err > pl)).sum()),
                "mi": int((mask & ~alert & (err > pl)).sum()),
                "hmi": int((mask & ~alert & (err > limits[a])).sum())}
    return s


def evaluate_run(ep, faults):
    result = {"epochs": int(len(ep["t"])), "unmatched_levels": int(ep["unmatched_levels"]),
              "unusable_epochs": int((~ep["usable"]).sum()),
              "fault_detected_epochs": int(ep["detected"].sum()), "by_limits": {}}
    reasons, counts = np.unique(ep["reason"], return_counts=True)
    result["reasons"] = {str(r): int(c) for r, c in zip(reasons, counts)}
    usable = ep["usable"]
    result["pl_m"] = {a: {q: float(np.percentile(ep["pl_" + a][usable], p)) if usable.any()
                          else float("nan") for q, p in (("p5", 5), ("median", 50), ("p95", 95))}
                      for a in AXES}
    result["inflation"] = {a: {q: float(np.percentile(ep["inflation_" + a], p))
                               for q, p in (("median", 50), ("p95", 95), ("max", 100))}
                           for a in AXES}
    everything = np.ones(len(ep["t"]), dtype=bool)
    for name, limits in ALERT_LIMITS.items():
        per = {"all": statistics(ep, everything, limits)}
        for label in sorted(set(ep["label"])):
            per[label] = statistics(ep, ep["label"] == label, limits)
        result["by_limits"][name] = per
    result["faults"] = []
    for f in faults:
        start, end = float(f["start_s"]), float(f["end_s"])
        during = (ep["t"] >= start) & (ep["t"] < end)
        after = (ep["t"] >= end) & (ep["t"] < end + AFTER_FAULT_S)
        entry = {"type": f["type"], "start_s": start, "end_s": end,
                 "offset_m": [float(f["east_m"]), float(f["north_m"]), float(f["up_m"])]}
        for window, mask in (("during", during), ("after_10s", after)):
            entry[window] = {"epochs": int(mask.sum()),
                             "detected_epochs": int((mask & ep["detected"]).sum())}
            for a in AXES:
                entry[window]["max_error_%s_m" % a] = float(ep["err_" + a][mask].max()) \
                    if mask.any() else float("nan")
                entry[window]["max_pl_%s_m" % a] = float(ep["pl_" + a][mask].max()) \
                    if mask.any() else float("nan")
            for name, limits in ALERT_LIMITS.items():
                st = statistics(ep, mask, limits)
                entry[window][name] = {a: {"mi": st[a]["mi"], "hmi": st[a]["hmi"]} for a in AXES}
                entry[window][name]["availability"] = st["availability"]
        result["faults"].append(entry)
    return result


def concatenate(epoch_sets):
    keys = [k for k in epoch_sets[0] if k != "unmatched_levels"]
    out = {k: np.concatenate([e[k] for e in epoch_sets]) for k in keys}
    out["unmatched_levels"] = sum(e["unmatched_levels"] for e in epoch_sets)
    return out


def stanford(ep, prefix, title):
    for a in AXES:
        err, pl = ep["err_" + a][ep["usable"]], ep["pl_" + a][ep["usable"]]
        if err.size == 0:
            continue
        top = max(float(np.percentile(np.concatenate([err, pl]), 99.9)) * 1.1, 1.6)
        fig, ax = plt.subplots(figsize=(6.4, 5.6))
        ax.fill_between([0, top], [0, top], [0, 0], color="#f4b6b6", alpha=0.6, lw=0,
                        label="misleading (error > PL)")
        for name, style in (("local_street", "--"), ("freeway", ":")):
            al = ALERT_LIMITS[name][a]
            ax.axvline(al, color="k", ls=style, lw=1)
            ax.axhline(al, color="k", ls=style, lw=1, label="AL %s %.2f m" % (name, al))
        al = ALERT_LIMITS["local_street"][a]
        ax.fill_between([al, top], [al, al], [0, 0], color="#c0392b", alpha=0.35, lw=0,
                        label="hazardous (error > AL > PL), local_street")
        ax.fill_between([0, top], [top, top], [al, al], color="#d5dbdb", alpha=0.5, lw=0,
                        label="unavailable (PL > AL), local_street")
        h = ax.hist2d(np.clip(err, 0, top), np.clip(pl, 0, top), bins=120,
                      range=[[0, top], [0, top]], norm=LogNorm(), cmap="viridis", cmin=1)
        fig.colorbar(h[3], ax=ax, label="epochs")
        ax.plot([0, top], [0, top], "k-", lw=0.8)
        ax.set_xlim(0, top)
        ax.set_ylim(0, top)
        ax.set_xlabel("%s error [m]" % a)
        ax.set_ylabel("%s protection level [m]" % a)
        ax.set_title("%s: %s (%d epochs)" % (title, a, err.size), fontsize=10)
        ax.legend(loc="upper left", fontsize=7)
        fig.tight_layout()
        fig.savefig("%s_%s.png" % (prefix, a), dpi=110)
        plt.close(fig)


def markdown(report):
    lines = ["# %s" % report["title"], "",
             "Runs: %d, epochs: %d (solution `%s`). Levels: solution separation over the "
             "sub-filters of the pipeline (plugins/integrity_monitor/protection_levels.h)."
             % (len(report["runs"]), report["pooled"]["epochs"], report["solution"]), ""]
    for name in ALERT_LIMITS:
        al = ALERT_LIMITS[name]
        lines += ["## Alert limits `%s` (lateral %.2f, longitudinal %.2f, vertical %.2f m)"
                  % (name, al["lateral"], al["longitudinal"], al["vertical"]), "",
                  "| segment | epochs | availability | max err/PL lat / lon / vert | "
                  "err > PL (alerted or not) lat / lon / vert | "
                  "MI lat / lon / vert | HMI lat / lon / vert |", "|---|---|---|---|---|---|---|"]
        for label, s in report["pooled"]["by_limits"][name].items():
            lines.append("| %s | %d | %.1f %% | %s | %s | %s | %s |" % (
                label, s["epochs"], 100.0 * s["availability"],
                " / ".join("%.2f" % s[a]["max_error_over_pl"] for a in AXES),
                " / ".join(str(s[a]["error_above_pl"]) for a in AXES),
                " / ".join(str(s[a]["mi"]) for a in AXES),
                " / ".join(str(s[a]["hmi"]) for a in AXES)))
        lines.append("")
    pooled = report["pooled"]
    lines += ["## Reasons of the epochs (local_street levels; `ok`: available)", "",
              "| reason | epochs |", "|---|---|"]
    lines += ["| %s | %d |" % (r, c) for r, c in sorted(pooled["reasons"].items(),
                                                        key=lambda rc: -rc[1])]
    lines += ["", "Consistency factor (sigma scale from the separations) median / p95 / max: " +
              "; ".join("%s %.2f / %.2f / %.2f" % (a, pooled["inflation"][a]["median"],
                                                  pooled["inflation"][a]["p95"],
                                                  pooled["inflation"][a]["max"]) for a in AXES),
              "", "Protection levels over the usable epochs, p5 / median / p95 [m]: " +
              "; ".join("%s %.2f / %.2f / %.2f" % (a, pooled["pl_m"][a]["p5"],
                                                  pooled["pl_m"][a]["median"],
                                                  pooled["pl_m"][a]["p95"]) for a in AXES),
              ""]
    lines += ["## Per run", "", "| run | epochs | availability local / freeway | "
              "max err/PL lat / lon / vert | MI (lat+lon+vert) | HMI local / freeway |",
              "|---|---|---|---|---|---|"]
    for run in report["runs"]:
        loc, fw = run["by_limits"]["local_street"]["all"], run["by_limits"]["freeway"]["all"]
        lines.append("| %s | %d | %.1f / %.1f %% | %s | %d | %d / %d |" % (
            run["name"], run["epochs"], 100 * loc["availability"], 100 * fw["availability"],
            " / ".join("%.2f" % loc[a]["max_error_over_pl"] for a in AXES),
            sum(loc[a]["mi"] for a in AXES), sum(loc[a]["hmi"] for a in AXES),
            sum(fw[a]["hmi"] for a in AXES)))
    faults = [(run["name"], f) for run in report["runs"] for f in run["faults"]]
    if faults:
        lines += ["", "## Injected faults (during / 10 s after)", "",
                  "| run | fault | window | detected epochs | max err lat / lon / vert [m] | "
                  "max PL lat / lon / vert [m] | MI | HMI local / freeway |",
                  "|---|---|---|---|---|---|---|---|"]
        for name, f in faults:
            for window in ("during", "after_10s"):
                w = f[window]
                lines.append("| %s | %s %.0f-%.0f s %s | %s | %d / %d | %s | %s | %d | %d / %d |" % (
                    name, f["type"], f["start_s"] % 1e4, f["end_s"] % 1e4,
                    "(%.0f, %.0f, %.0f) m" % tuple(f["offset_m"]) if f["type"] == "jump" else "",
                    window, w["detected_epochs"], w["epochs"],
                    " / ".join("%.2f" % w["max_error_%s_m" % a] for a in AXES),
                    " / ".join("%.2f" % w["max_pl_%s_m" % a] for a in AXES),
                    sum(w["local_street"][a]["mi"] for a in AXES),
                    sum(w["local_street"][a]["hmi"] for a in AXES),
                    sum(w["freeway"][a]["hmi"] for a in AXES)))
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--run", action="append", required=True)
    parser.add_argument("--solution", default="ins_gnss_lidar")
    parser.add_argument("--levels", help="the levels CSV in each DIR (default "
                        "integrity_<solution>.csv)")
    parser.add_argument("--md")
    parser.add_argument("--json")
    parser.add_argument("--stanford")
    parser.add_argument("--title", default="Integrity of the primary solution")
    args = parser.parse_args()
    epoch_sets, runs = [], []
    for run_dir in args.run:
        ep = load_run(run_dir, args.solution, args.levels)
        if len(ep["t"]) == 0:
            sys.exit("%s: no epoch with both levels and errors" % run_dir)
        epoch_sets.append(ep)
        run = evaluate_run(ep, faults_of(run_dir))
        run["name"] = os.path.basename(os.path.normpath(run_dir))
        runs.append(run)
    pooled = evaluate_run(concatenate(epoch_sets), [])
    report = {"title": args.title, "solution": args.solution, "runs": runs, "pooled": pooled}
    if args.json:
        with open(args.json, "w") as f:
            json.dump(report, f, indent=1)
    text = markdown(report)
    if args.md:
        with open(args.md, "w") as f:
            f.write(text)
    if args.stanford:
        stanford(concatenate(epoch_sets), args.stanford, args.title)
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
