#!/usr/bin/python3
"""Prints the paper's Tables 4-6 side by side from a run's errors_<solution>.csv files.

Rows are the paper's solutions (INS/GNSS, +FI, +NDT, +NDT+FDE, +NDT+FDI+FDE by default, or the
--row LABEL=SOLUTION given, in order), each in the paper's layout (Min/Max/Mean/STD/RMSE of E, N, U, along,
cross, 2D, 3D; Min..STD of |error|, RMSE of the signed error), the improvement % of the 2D and
3D RMSE against the baseline, and the 2D RMSE per segment type when a segments CSV
(start_s,end_s,label, as `ins_ndt_fdie sim` writes) is given.
"""
import argparse
import csv
import math
import os
import sys

COMPONENTS = [("E", "east_m"), ("N", "north_m"), ("U", "up_m"), ("Along", "along_m"),
              ("Cross", "cross_m"), ("2D", "horizontal_m"), ("3D", "spatial_m")]
DEFAULT_ROWS = [("INS/GNSS", "ins_gnss"), ("INS/GNSS+FI", "ins_gnss_fi"),
                ("+NDT", "ndt"), ("+NDT+FDE", "ndt_fde"), ("+NDT+FDI+FDE", "ndt_fdie")]


def errors_file_name(name):
    return "errors_" + "".join(c if c.isalnum() or c in "._-" else "_" for c in name) + ".csv"


def read_errors(run_dir, solution):
    path = os.path.join(run_dir, errors_file_name(solution))
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return [{k: float(v) for k, v in row.items()} for row in rows]


def read_segments(path):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        next(reader, None)
        return [(float(r[0]), float(r[1]), r[2]) for r in reader if len(r) >= 3]


def statistics(values):
    """Min, Max, Mean, STD of |value|, RMSE of value; None when empty."""
    finite = [v for v in values if math.isfinite(v)]
    if not finite:
        return None
    magnitudes = [abs(v) for v in finite]
    n = len(finite)
    mean = sum(magnitudes) / n
    std = math.sqrt(sum((m - mean) ** 2 for m in magnitudes) / n)
    return (min(magnitudes), max(magnitudes), mean, std, math.sqrt(sum(v * v for v in finite) / n))


def rmse_2d(epochs):
    s = statistics([e["horizontal_m"] for e in epochs])
    return s[4] if s else float("nan")


def improvement(baseline, candidate):
    return (baseline - candidate) / baseline * 100.0 if baseline > 0 else float("nan")


def print_paper_table(label, epochs, baseline_epochs):
    print(f"\n### {label}\n")
    print("| | " + " | ".join(c for c, _ in COMPONENTS) + " |")
    print("|---" * (len(COMPONENTS) + 1) + "|")
    stats = [statistics([e[key] for e in epochs]) for _, key in COMPONENTS]
    for i, name in enumerate(["Min", "Max", "Mean", "STD", "RMSE"]):
        print(f"| {name} | " + " | ".join(f"{s[i]:.3f}" if s else "-" for s in stats) + " |")
    if baseline_epochs is not None:
        gains = []
        for _, key in COMPONENTS[5:]:
            b = statistics([e[key] for e in baseline_epochs])
            c = statistics([e[key] for e in epochs])
            gains.append(improvement(b[4], c[4]) if b and c else float("nan"))
        print("| Improvement % | " + " | ".join([""] * 5) + " | " +
              " | ".join(f"{g:.1f}" for g in gains) + " |")


def segment_of(time_s, segments):
    for start, end, label in segments:
        if start <= time_s < end:
            return label
    return None


def print_segment_table(rows, baseline_name, segments):
    labels = sorted({s[2] for s in segments})
    print("\n### 2D RMSE [m] per segment type (improvement % vs " + baseline_name + ")\n")
    print("| segment | " + " | ".join(label for label, _, _ in rows) + " |")
    print("|---" * (len(rows) + 1) + "|")
    by_row = {}
    for label, _, epochs in rows:
        split = {}
        for e in epochs:
            split.setdefault(segment_of(e["time_s"], segments), []).append(e)
        by_row[label] = split
    baseline = next((split for (label, name, _), split in
                     zip(rows, by_row.values()) if name == baseline_name), {})
    for segment in labels:
        cells = []
        for label, _, _ in rows:
            r = rmse_2d(by_row[label].get(segment, []))
            b = rmse_2d(baseline.get(segment, []))
            cells.append(f"{r:.3f} ({improvement(b, r):.0f})" if math.isfinite(r) else "-")
        print(f"| {segment} | " + " | ".join(cells) + " |")


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--run-dir", required=True, help="folder of errors_<SOLUTION>.csv")
    parser.add_argument("--segments", help="segments CSV (start_s,end_s,label)")
    parser.add_argument("--baseline", default="ins_gnss_fi")
    parser.add_argument("--row", action="append", default=[],
                        help="LABEL=SOLUTION, the rows in order (default: the paper's)")
    args = parser.parse_args(argv)
    wanted = [tuple(r.split("=", 1)) for r in args.row] or DEFAULT_ROWS
    rows = [(label, name, read_errors(args.run_dir, name)) for label, name in wanted]
    rows = [r for r in rows if r[2]]
    if not rows:
        print(f"paper_tables: no errors_*.csv of {[n for _, n in wanted]} in {args.run_dir}",
              file=sys.stderr)
        return 1
    baseline = next((epochs for _, name, epochs in rows if name == args.baseline), None)
    print("## The paper's Tables 4-6 on this drive [m]")
    print("\n| solution | 2D RMSE | 3D RMSE | 2D improvement % | 3D improvement % |")
    print("|---|---|---|---|---|")
    for label, name, epochs in rows:
        r2 = rmse_2d(epochs)
        r3 = statistics([e["spatial_m"] for e in epochs])[4]
        b2 = rmse_2d(baseline) if baseline else float("nan")
        b3 = statistics([e["spatial_m"] for e in baseline])[4] if baseline else float("nan")
        print(f"| {label} ({name}) | {r2:.3f} | {r3:.3f} | {improvement(b2, r2):.1f} | "
              f"{improvement(b3, r3):.1f} |")
    for label, name, epochs in rows:
        print_paper_table(f"{label} ({name})", epochs, baseline)
    if args.segments:
        print_segment_table(rows, args.baseline, read_segments(args.segments))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
