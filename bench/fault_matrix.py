#!/usr/bin/python3
"""Fault matrix (`ins_ndt_fdie bench faults`): every injected fault x the shipped pipelines on a
simulated drive. Per cell: the exit code, the largest 2D error during the fault and in the 10 s
after it, the time to recover (2D error back under 1 m after the fault's end), the skipped
input counts, the plugins' health levels and whether the output is complete (epochs up to the
end of the drive, compared with the clean run of the same pipeline). Prints a Markdown table,
writes it and the JSON of every cell.

usage: ins_ndt_fdie bench faults [--scenario S.yaml] [--pipelines a.yaml,b.yaml]
       [--faults KIND[:k=v,...];...] [--work DIR] [--md OUT.md] [--json OUT.json]
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys
import time

import rosbag

# The build copies this script beside the ins_ndt_fdie program with the source folder filled in.
CONFIGURED_REPO = "@FAULT_MATRIX_SOURCE_DIR@"
HERE = os.path.dirname(os.path.realpath(__file__))
REPO = CONFIGURED_REPO if not CONFIGURED_REPO.startswith("@") else os.path.dirname(HERE)
RECOVERED_2D_M = 1.0
AFTER_WINDOW_S = 10.0

# The faults, timed for a short drive: start 5 s after the first message.
DEFAULT_FAULTS = [
    "gnss_jump:start=5,duration=3,magnitude=5", "gnss_jump:start=5,duration=3,magnitude=40",
    "gnss_frozen:start=5,duration=3", "gnss_outage:start=5,duration=60",
    "imu_gap:start=5,duration=0.2", "imu_gap:start=5,duration=1", "imu_gap:start=5,duration=5",
    "imu_saturation:start=5,duration=1", "lidar_dropout:start=5,duration=1",
    "lidar_dropout:start=5,duration=10", "lidar_half_blocked:start=5,duration=5",
    "scan_nan:start=5", "clock_jump:start=5,duration=1,magnitude=5",
    "clock_jump:start=5,duration=1,magnitude=-5", "stamp_outlier:start=5",
    "duplicate:start=5,duration=1", "reorder:start=5,duration=1", "wrong_type:start=5",
    "bad_cloud:start=5", "truncate:magnitude=0.6",
]
DEFAULT_PIPELINES = ["ins_gnss_fi.yaml", "ins_gnss_fi_ndt.yaml", "ins_gnss_fi_ndt_fde.yaml"]


def program_path():
    beside = os.path.join(HERE, "ins_ndt_fdie")
    return beside if os.path.exists(beside) else os.path.join(REPO, ".ws/devel/lib/ins_ndt_fdie/ins_ndt_fdie")


def run(cmd, log):
    with open(log, "w") as f:
        started = time.time()
        rc = subprocess.call(cmd, stdout=f, stderr=subprocess.STDOUT)
    return rc, time.time() - started


def fault_window(spec, bag_start):
    kind, _, options = spec.partition(":")
    values = dict(kv.split("=", 1) for kv in options.split(",") if "=" in kv)
    start = bag_start + float(values.get("start", 5.0))
    duration = float(values.get("duration", 0.1 if kind in ("scan_nan", "stamp_outlier",
                                                              "wrong_type", "bad_cloud") else 1.0))
    return kind, start, start + duration


def read_errors(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [(float(r["time_s"]), float(r["horizontal_m"])) for r in csv.DictReader(f)
                if r["horizontal_m"] != "nan"]


def summary_counts(run_dir):
    skipped, health = {}, {}
    path = os.path.join(run_dir, "run_summary.txt")
    if not os.path.exists(path):
        return skipped, health, 0
    section = None
    epochs = {}
    for line in open(path):
        if line.startswith("input skipped"):
            section = "skipped"
            continue
        if line.startswith("input accepted"):
            section = "accepted"
            continue
        m = re.match(r"plugin (\S+): (\w+)", line)
        if m:
            section = None
            health[m.group(1)] = m.group(2)
        m = re.match(r"solution (\S+): (\d+) epochs", line)
        if m:
            section = None
            epochs[m.group(1)] = int(m.group(2))
        if section == "skipped" and line.startswith("  "):
            key, _, count = line.strip().rpartition(": ")
            skipped[key] = int(count)
    return skipped, health, epochs


def cell_metrics(errors, begin, end, clean_last_t):
    during = [e for t, e in errors if begin <= t <= end]
    after = [e for t, e in errors if end < t <= end + AFTER_WINDOW_S]
    recovered_at = None
    for t, e in errors:
        if t > end and e < RECOVERED_2D_M:
            recovered_at = t - end
            break
    last_t = errors[-1][0] if errors else float("nan")
    return {
        "max_2d_during_m": max(during) if during else None,
        "max_2d_after_m": max(after) if after else None,
        "recovery_s": recovered_at,
        "last_epoch_lag_s": (clean_last_t - last_t) if errors else None,
    }


def fmt(v, digits=2):
    if v is None:
        return "–"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else f"{v:.{digits}f}"
    return str(v)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scenario", default=os.path.join(REPO, "launch_cfg/scenarios/smoke.yaml"))
    p.add_argument("--pipelines", default=",".join(DEFAULT_PIPELINES))
    p.add_argument("--faults", default=";".join(DEFAULT_FAULTS))
    p.add_argument("--work", default="/tmp/ins_ndt_fdie_fault_matrix")
    p.add_argument("--md", default=None)
    p.add_argument("--json", default=None)
    a = p.parse_args()
    prog = program_path()
    os.makedirs(a.work, exist_ok=True)
    drive = os.path.join(a.work, "drive")
    bag = os.path.join(drive, "drive.bag")
    reference = os.path.join(drive, "reference.csv")
    if not os.path.exists(bag):
        rc, _ = run([prog, "sim", "--scenario", a.scenario, "--out", drive, "--quiet"],
                    os.path.join(a.work, "sim.log"))
        if rc != 0:
            sys.exit("bench faults: the simulation failed (see %s/sim.log)" % a.work)
    bag_start = rosbag.Bag(bag).get_start_time()
    pipelines = [x if os.path.isabs(x) else os.path.join(REPO, "launch_cfg/pipelines", x)
                 for x in a.pipelines.split(",")]
    faults = [f for f in a.faults.split(";") if f]

    def run_pipeline(bag_path, pipeline, out):
        rc, seconds = run([prog, "run", "--pipeline", pipeline, "--bag", bag_path, "--reference",
                           reference, "--out", out, "--quiet"], out + ".log")
        return rc, seconds

    cells, clean = [], {}
    for pipeline in pipelines:
        name = os.path.splitext(os.path.basename(pipeline))[0]
        out = os.path.join(a.work, "runs", "clean", name)
        os.makedirs(os.path.dirname(out), exist_ok=True)
        rc, seconds = run_pipeline(bag, pipeline, out)
        errors = read_errors(os.path.join(out, "errors_" + primary_of(out) + ".csv"))
        clean[name] = {"rc": rc, "errors": errors, "last_t": errors[-1][0] if errors else float("nan"),
                       "max_2d_m": max(e for _, e in errors) if errors else None}
    for spec in faults:
        kind, begin, end = fault_window(spec, bag_start)
        label = re.sub(r"[^A-Za-z0-9_.=-]+", "_", spec)
        faulted = os.path.join(a.work, "faults", label + ".bag")
        os.makedirs(os.path.dirname(faulted), exist_ok=True)
        run([prog, "inject", "--in", bag, "--out", faulted, "--fault", spec], faulted + ".log")
        for pipeline in pipelines:
            name = os.path.splitext(os.path.basename(pipeline))[0]
            out = os.path.join(a.work, "runs", label, name)
            os.makedirs(os.path.dirname(out), exist_ok=True)
            rc, seconds = run_pipeline(faulted, pipeline, out)
            errors = read_errors(os.path.join(out, "errors_" + primary_of(out) + ".csv"))
            skipped, health, epochs = summary_counts(out)
            cell = {"fault": spec, "pipeline": name, "exit_code": rc, "seconds": round(seconds, 1),
                    "skipped": skipped, "health": health, "epochs": epochs,
                    "clean_exit_code": clean[name]["rc"]}
            cell.update(cell_metrics(errors, begin, end, clean[name]["last_t"]))
            baseline = cell_metrics(clean[name]["errors"], begin, end, clean[name]["last_t"])
            cell["clean_max_2d_during_m"] = baseline["max_2d_during_m"]
            cell["clean_max_2d_after_m"] = baseline["max_2d_after_m"]
            cells.append(cell)
            print(f"{spec} x {name}: exit {rc}, max 2D during {fmt(cell['max_2d_during_m'])} m, "
                  f"after {fmt(cell['max_2d_after_m'])} m, recovery {fmt(cell['recovery_s'])} s",
                  flush=True)
    md = markdown(cells, a.scenario)
    print(md)
    if a.md:
        open(a.md, "w").write(md)
    if a.json:
        json.dump({"scenario": a.scenario, "cells": cells}, open(a.json, "w"), indent=1)


def primary_of(run_dir):
    """The primary solution's name, from run_summary.txt's first solution line (trajectory.csv)."""
    path = os.path.join(run_dir, "report.json")
    if os.path.exists(path):
        report = json.load(open(path))
        solutions = list(report.get("solutions", {}).keys())
        if solutions:
            return solutions[0]
    return ""


def markdown(cells, scenario):
    lines = [f"Fault matrix on `{os.path.basename(scenario)}`: 2D errors of the primary solution "
             f"[m] during the fault and in the {AFTER_WINDOW_S:.0f} s after, recovery = time "
             f"after the fault's end until the 2D error is under {RECOVERED_2D_M} m, lag = the "
             "clean run's last epoch minus this run's (0: nothing lost at the end); in "
             "parentheses the clean run's value over the same window (the baseline).", "",
             "| fault | pipeline | exit | max 2D during (clean) | max 2D after (clean) | "
             "recovery s | lag s | skipped | health |", "|---|---|---:|---:|---:|---:|---:|---|---|"]
    for c in cells:
        skipped = ", ".join(f"{k}: {v}" for k, v in c["skipped"].items()) or "none"
        health = ", ".join(f"{k}: {v}" for k, v in c["health"].items())
        lines.append(f"| `{c['fault']}` | {c['pipeline']} | {c['exit_code']} | "
                     f"{fmt(c['max_2d_during_m'])} ({fmt(c['clean_max_2d_during_m'])}) | "
                     f"{fmt(c['max_2d_after_m'])} ({fmt(c['clean_max_2d_after_m'])}) | "
                     f"{fmt(c['recovery_s'])} | {fmt(c['last_epoch_lag_s'])} | {skipped} | {health} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
