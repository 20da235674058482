#!/usr/bin/python3
"""Soak: one long drive through a pipeline, its memory and per-scan time at the start and the
end (issue 14's resource bounds: RSS growth < 10 %, per-scan time at the end within 1.2x the
start). Runs `ins_ndt_fdie run` on a bag, samples the process's resident set (VmRSS) every
--interval seconds, and takes the per-scan time from ndt_scans_<name>.csv (the matcher's
total_cpu_ms and total_ms of every scan it matched).

  start / end RSS: the median of the samples taken while the run read the drive from --warmup
  to --warmup + --window of it (the maps, windows and caches fill in the first lap) and from
  90 to 100 % of it (the drive fraction from the run's progress lines); per-scan time: the median over the first / last --scan-window-s of drive time (one
  lap: each scan of the last lap paired with the first lap's scan at the same place).

usage: bench/soak.py --pipeline P.yaml --bag B.bag [--reference R.csv] --out DIR
       [--interval S] [--warmup F] [--window F] [--scan-window-s S] [--md OUT.md] [--json OUT.json]
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.realpath(__file__))
REPO = os.path.dirname(HERE)
PROGRAM = os.path.join(REPO, ".ws/devel/lib/ins_ndt_fdie/ins_ndt_fdie")
RSS_GROWTH_LIMIT = 0.10
SCAN_TIME_RATIO_LIMIT = 1.2


def rss_kb(pid):
    """VmRSS of the process [kB], None once it is gone."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        return None
    return None


def last_progress(log):
    """The drive fraction of the run's last `progress: N%` line (0 before the first)."""
    try:
        with open(log, errors="replace") as f:
            lines = [l for l in f if l.startswith("progress: ")]
    except OSError:
        return 0.0
    return float(lines[-1].split()[1].rstrip("%")) / 100.0 if lines else 0.0


def run_sampled(cmd, log, interval_s):
    """Runs cmd, sampling its RSS: (wall s since start, rss kB, drive fraction read so far),
    also written as they come (rss.csv beside log). The fraction comes from the run's progress
    lines (every 10 % of the drive), so start and end are places in the drive, not wall times
    on a machine whose load changes; 1.0 once the drive is read (the report is written then)."""
    samples = []
    started = time.time()
    with open(log, "w") as out, open(os.path.join(os.path.dirname(log), "rss.csv"), "w") as series:
        series.write("wall_s,rss_kb,drive_fraction\n")
        proc = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT)
        while proc.poll() is None:
            value = rss_kb(proc.pid)
            if value is not None:
                samples.append((time.time() - started, value, last_progress(log)))
                series.write(f"{samples[-1][0]:.1f},{value},{samples[-1][2]:.2f}\n")
                series.flush()
            time.sleep(interval_s)
    return proc.returncode, time.time() - started, samples


def drive_window_median(samples, begin, end):
    """Median RSS of the samples taken while the drive fraction read was in [begin, end)."""
    values = [v for _, v, f in samples if begin <= f < end]
    return statistics.median(values) if values else None


def scan_times(path, window_s, pair_radius_m=5.0):
    """Per-scan times of the first and the last window_s of the drive. The scene sets the cost
    of a scan, so with window_s = one lap the end's scans are compared with the start's at the
    same place: each end scan with the start scan nearest to it (within pair_radius_m)."""
    rows = [r for r in csv.DictReader(open(path)) if r["matched"] == "1"]
    if not rows:
        return None
    t0, t1 = float(rows[0]["time_s"]), float(rows[-1]["time_s"])
    start = [r for r in rows if float(r["time_s"]) <= t0 + window_s]
    end = [r for r in rows if float(r["time_s"]) >= t1 - window_s]

    def xy(r):
        return float(r["x_m"]), float(r["y_m"])
    pairs = []
    for e in end:
        ex, ey = xy(e)
        best = min(start, key=lambda r: (xy(r)[0] - ex) ** 2 + (xy(r)[1] - ey) ** 2)
        bx, by = xy(best)
        if (bx - ex) ** 2 + (by - ey) ** 2 <= pair_radius_m ** 2:
            pairs.append((best, e))

    def medians(chosen):
        return {"scans": len(chosen),
                "cpu_ms": statistics.median(float(r["total_cpu_ms"]) for r in chosen),
                "wall_ms": statistics.median(float(r["total_ms"]) for r in chosen)}
    if not pairs:
        return {"drive_s": t1 - t0, "paired": False, "start": medians(start), "end": medians(end)}
    return {"drive_s": t1 - t0, "paired": True, "start": medians([b for b, _ in pairs]),
            "end": medians([e for _, e in pairs])}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--pipeline", required=True)
    p.add_argument("--bag", required=True)
    p.add_argument("--reference", default=None)
    p.add_argument("--out", required=True)
    p.add_argument("--interval", type=float, default=2.0)
    p.add_argument("--warmup", type=float, default=0.1)
    p.add_argument("--window", type=float, default=0.1)
    p.add_argument("--scan-window-s", type=float, default=300.0)
    p.add_argument("--md")
    p.add_argument("--json")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    cmd = [PROGRAM, "run", "--pipeline", a.pipeline, "--bag", a.bag, "--out", a.out]
    if a.reference:
        cmd += ["--reference", a.reference]
    rc, wall_s, samples = run_sampled(cmd, os.path.join(a.out, "soak_run.log"), a.interval)
    if not samples:
        sys.exit("soak: no RSS sample (the run ended at once, see soak_run.log)")
    # start: after the first --warmup of the drive (the first lap fills the maps and windows);
    # end: the last tenth before the whole drive is read (the report phase is reported apart).
    rss_start = drive_window_median(samples, a.warmup, a.warmup + a.window)
    rss_end = drive_window_median(samples, 0.9, 1.0)
    if rss_start is None or rss_end is None:
        sys.exit("soak: no RSS sample in the start or end window of the drive")
    rss_report = [v for _, v, f in samples if f >= 1.0]
    name = os.path.splitext(os.path.basename(a.pipeline))[0]
    scans_csv = [f for f in os.listdir(a.out) if f.startswith("ndt_scans_") and f.endswith(".csv")]
    scans = scan_times(os.path.join(a.out, scans_csv[0]), a.scan_window_s) if scans_csv else None
    result = {"pipeline": name, "bag": a.bag, "exit_code": rc, "wall_s": round(wall_s, 1),
              "rss_start_kb": rss_start, "rss_end_kb": rss_end,
              "rss_max_kb": max(v for _, v, _ in samples),
              "rss_report_max_kb": max(rss_report) if rss_report else None,
              "rss_growth": (rss_end / rss_start - 1.0) if rss_start else None,
              "scan_time": scans, "rss_samples": samples}
    if scans:
        result["scan_cpu_ratio"] = scans["end"]["cpu_ms"] / scans["start"]["cpu_ms"]
        result["scan_wall_ratio"] = scans["end"]["wall_ms"] / scans["start"]["wall_ms"]
    md = markdown(result, a)
    print(md)
    if a.md:
        open(a.md, "w").write(md)
    if a.json:
        json.dump(result, open(a.json, "w"), indent=1)
    sys.exit(rc)


def markdown(r, a):
    verdict = lambda ok: "yes" if ok else "**no**"
    lines = [f"Soak of `{r['pipeline']}` on `{os.path.basename(os.path.dirname(a.bag))}/"
             f"{os.path.basename(a.bag)}`: exit {r['exit_code']}, {r['wall_s']:.0f} s wall.", "",
             "| measure | start | end | ratio | bound | within |", "|---|---:|---:|---:|---:|---|"]
    growth = r["rss_growth"]
    lines.append(f"| RSS [MB] (median of the samples while {a.warmup:.0%}-"
                 f"{a.warmup + a.window:.0%} and 90-100 % of the drive were read) | "
                 f"{r['rss_start_kb'] / 1024:.1f} | "
                 f"{r['rss_end_kb'] / 1024:.1f} | {1 + growth:.3f} | < {1 + RSS_GROWTH_LIMIT:.2f} | "
                 f"{verdict(growth < RSS_GROWTH_LIMIT)} |")
    s = r["scan_time"]
    if s:
        for key, label in (("cpu_ms", "CPU"), ("wall_ms", "wall")):
            ratio = s["end"][key] / s["start"][key]
            lines.append(f"| per-scan NDT {label} time [ms] (median of the matched scans in the "
                         f"first / last {a.scan_window_s:.0f} s of the drive: {s['start']['scans']} / "
                         f"{s['end']['scans']} scans) | {s['start'][key]:.2f} | {s['end'][key]:.2f} | "
                         f"{ratio:.3f} | <= {SCAN_TIME_RATIO_LIMIT:.1f} | "
                         f"{verdict(ratio <= SCAN_TIME_RATIO_LIMIT)} |")
    lines.append("")
    report = r["rss_report_max_kb"]
    lines.append(f"Peak RSS {r['rss_max_kb'] / 1024:.1f} MB"
                 + (f" (after the drive, while the report was computed: {report / 1024:.1f} MB)"
                    if report else "") + f"; {len(r['rss_samples'])} samples every "
                 f"{a.interval:g} s; drive of {s['drive_s']:.0f} s between the first and last matched "
                 "scan." if s else "")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
