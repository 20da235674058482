#!/usr/bin/python3
"""Fault matrix (`ins_ndt_fdie bench faults`): every injected fault x the shipped pipelines on a
simulated drive. Per cell: the exit code, the largest 2D error during the fault and in the 10 s
after it, the time to recover (2D error back under 1 m after the fault's end), the skipped
input counts, the plugins' health levels and whether the output is complete (epochs up to the
end of the drive, compared with the clean run of the same pipeline). Prints a Markdown table,
writes it and the JSON of every cell.

usage: ins_ndt_fdie bench faults [--scenario S.yaml] [--duration S] [--fault-start S]
       [--pipelines a.yaml,b.yaml] [--faults KIND[:k=v,...];...] [--work DIR] [--md OUT.md]
       [--json OUT.json]
  --duration     simulate only the first S seconds of the scenario (a copy with duration_s)
  --fault-start  the default faults' start, seconds after the bag's start (default 5)
  --reuse        keep the runs already in --work (an interrupted matrix resumes; the table of
                 runs made by several invocations)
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

# The faults; {s}: the start, seconds after the bag's start (--fault-start).
DEFAULT_FAULTS = [
    "gnss_jump:start={s},duration=3,magnitude=5", "gnss_jump:start={s},duration=3,magnitude=40",
    "gnss_frozen:start={s},duration=3", "gnss_outage:start={s},duration=60",
    "imu_gap:start={s},duration=0.2", "imu_gap:start={s},duration=1", "imu_gap:start={s},duration=5",
    "imu_saturation:start={s},duration=1", "lidar_dropout:start={s},duration=1",
    "lidar_dropout:start={s},duration=10", "lidar_half_blocked:start={s},duration=5",
    "scan_nan:start={s}", "clock_jump:start={s},duration=1,magnitude=5",
    "clock_jump:start={s},duration=1,magnitude=-5", "stamp_outlier:start={s}",
    "duplicate:start={s},duration=1", "reorder:start={s},duration=1", "wrong_type:start={s}",
    "bad_cloud:start={s}", "truncate:magnitude=0.6",
]
DEFAULT_PIPELINES = ["ins_gnss_fi.yaml", "ins_gnss_fi_ndt.yaml", "ins_gnss_fi_ndt_fde.yaml",
                     "ins_gnss_lidar.yaml"]
# The number for a 40 m GNSS jump: the error stays under this during it.
JUMP_LIMIT_2D_M = 2.0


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


def missing_epochs(errors, clean_errors, begin, end):
    """How many fewer epochs than the clean run this run has up to its last epoch, outside the
    fault's window and the second after it: output lost. Counted, not matched by time: after a
    gap or reordered input the epochs may follow at another phase of the same rate."""
    if not errors:
        return len(clean_errors)
    last_t = errors[-1][0]

    def outside(ts):
        return sum(1 for t, _ in ts if t <= last_t + 0.005 and not begin - 0.005 <= t <= end + 1.0)

    return max(0, outside(clean_errors) - outside(errors))


def verdict(cell):
    """The issue's numbers for one cell: no crash (exit 0, or 1 with an error for a truncated
    bag), nothing lost (no clean epoch missing outside the fault; at the end the clean run's last
    epoch, but for a truncated bag), back under 1 m within the 10 s after the fault, under 2 m
    during a 40 m GNSS jump. Returns the list of what is not met (empty: all met)."""
    truncated = cell["fault"].startswith("truncate")
    failed = []
    if cell["exit_code"] != (1 if truncated else 0):
        failed.append(f"exit {cell['exit_code']}")
    if cell["missing_epochs"]:
        failed.append(f"{cell['missing_epochs']} epochs lost")
    if not truncated:
        lag = cell["last_epoch_lag_s"]
        if lag is None or lag > 0.15:
            failed.append(f"last epoch {fmt(lag)} s early")
        if cell["recovery_s"] is None:
            failed.append("not under 1 m within 10 s")
    if cell["fault"].startswith("gnss_jump") and "magnitude=40" in cell["fault"]:
        during = cell["max_2d_during_m"]
        if during is None or during >= JUMP_LIMIT_2D_M:
            failed.append(f"{fmt(during)} m during the jump")
    return failed


def cell_metrics(errors, begin, end, clean_last_t):
    during = [e for t, e in errors if begin <= t <= end]
    after = [e for t, e in errors if end < t <= end + AFTER_WINDOW_S]
    # Recovered: from this epoch on the error stays under the bound through the after window
    # (the first epoch after the last one above it).
    recovered_at = None
    window = [(t, e) for t, e in errors if t > end and t <= end + AFTER_WINDOW_S]
    if window:
        above = [t for t, e in window if e >= RECOVERED_2D_M]
        if not above:
            recovered_at = window[0][0] - end
        else:
            later = [t for t, _ in window if t > above[-1]]
            recovered_at = later[0] - end if later else None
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
    p.add_argument("--duration", type=float, default=None)
    p.add_argument("--fault-start", type=float, default=5.0)
    p.add_argument("--pipelines", default=",".join(DEFAULT_PIPELINES))
    p.add_argument("--faults", default=None)
    p.add_argument("--work", default="/tmp/ins_ndt_fdie_fault_matrix")
    p.add_argument("--md", default=None)
    p.add_argument("--json", default=None)
    p.add_argument("--reuse", action="store_true")
    a = p.parse_args()
    prog = program_path()
    os.makedirs(a.work, exist_ok=True)
    drive = os.path.join(a.work, "drive")
    bag = os.path.join(drive, "drive.bag")
    reference = os.path.join(drive, "reference.csv")
    scenario = a.scenario
    if a.duration:
        scenario = truncated_scenario(a.scenario, a.duration, a.work)
    if not os.path.exists(bag):
        rc, _ = run([prog, "sim", "--scenario", scenario, "--out", drive, "--quiet"],
                    os.path.join(a.work, "sim.log"))
        if rc != 0:
            sys.exit("bench faults: the simulation failed (see %s/sim.log)" % a.work)
    bag_start = rosbag.Bag(bag).get_start_time()
    pipelines = [x if os.path.isabs(x) else os.path.join(REPO, "launch_cfg/pipelines", x)
                 for x in a.pipelines.split(",")]
    fault_start = f"{a.fault_start:g}"
    specs = a.faults if a.faults else ";".join(f.format(s=fault_start) for f in DEFAULT_FAULTS)
    faults = [f for f in specs.split(";") if f]

    def run_pipeline(bag_path, pipeline, out):
        if a.reuse and os.path.exists(os.path.join(out, "run_summary.txt")):
            return previous_exit_code(out), 0.0
        rc, seconds = run([prog, "run", "--pipeline", pipeline, "--bag", bag_path, "--reference",
                           reference, "--out", out, "--quiet"], out + ".log")
        with open(out + ".rc", "w") as f:
            f.write(f"{rc}\n")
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
        done = [os.path.join(a.work, "runs", label, os.path.splitext(os.path.basename(x))[0],
                             "run_summary.txt") for x in pipelines]
        if not (a.reuse and all(os.path.exists(d) for d in done)):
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
            cell["missing_epochs"] = missing_epochs(errors, clean[name]["errors"], begin, end)
            cell["not_met"] = verdict(cell)
            baseline = cell_metrics(clean[name]["errors"], begin, end, clean[name]["last_t"])
            cell["clean_max_2d_during_m"] = baseline["max_2d_during_m"]
            cell["clean_max_2d_after_m"] = baseline["max_2d_after_m"]
            cells.append(cell)
            print(f"{spec} x {name}: exit {rc}, max 2D during {fmt(cell['max_2d_during_m'])} m, "
                  f"after {fmt(cell['max_2d_after_m'])} m, recovery {fmt(cell['recovery_s'])} s",
                  flush=True)
    md = markdown(cells, a.scenario, a.duration)
    print(md)
    if a.md:
        open(a.md, "w").write(md)
    if a.json:
        json.dump({"scenario": a.scenario, "duration_s": a.duration, "cells": cells},
                  open(a.json, "w"), indent=1)


def truncated_scenario(path, duration_s, work):
    """A copy of the scenario whose top-level duration_s is the given one (the rest as is)."""
    lines = open(path).read().split("\n")
    out, replaced = [], False
    for line in lines:
        if re.match(r"^duration_s:", line):
            line, replaced = f"duration_s: {duration_s:g}", True
        out.append(line)
    if not replaced:
        out.append(f"duration_s: {duration_s:g}")
    copy = os.path.join(work, "scenario_first_%gs.yaml" % duration_s)
    open(copy, "w").write("\n".join(out))
    return copy


def previous_exit_code(out):
    """The exit code a reused run recorded (out.rc), else read from its log: the program names
    itself on the line of every error that ends it with a non-zero code."""
    if os.path.exists(out + ".rc"):
        return int(open(out + ".rc").read().strip())
    log = out + ".log"
    text = open(log).read() if os.path.exists(log) else ""
    return 1 if "ins_ndt_fdie run:" in text else 0


def primary_of(run_dir):
    """The primary solution's name, from run_summary.txt's first solution line (trajectory.csv)."""
    path = os.path.join(run_dir, "report.json")
    if os.path.exists(path):
        report = json.load(open(path))
        solutions = list(report.get("solutions", {}).keys())
        if solutions:
            return solutions[0]
    return ""


def markdown(cells, scenario, duration_s=None):
    drive = os.path.basename(scenario) + (f", first {duration_s:g} s" if duration_s else "")
    lines = [f"Fault matrix on `{drive}`: 2D errors of the primary solution "
             f"[m] during the fault and in the {AFTER_WINDOW_S:.0f} s after, recovery = time "
             f"after the fault's end from which the 2D error stays under {RECOVERED_2D_M} m "
             f"through the {AFTER_WINDOW_S:.0f} s after (– : not within them), lag = the "
             "clean run's last epoch minus this run's (0: nothing lost at the end), lost = "
             "how many fewer epochs than the clean run this run has up to its last one, outside "
             "the fault and the second after it; in parentheses the clean run's value over the same "
             "window (the baseline). Met: exit 0 (1 for a truncated bag), nothing lost, "
             f"recovered within {AFTER_WINDOW_S:.0f} s, a 40 m jump under {JUMP_LIMIT_2D_M:g} m.",
             "", "| fault | pipeline | exit | max 2D during (clean) | max 2D after (clean) | "
             "recovery s | lag s | lost | met | skipped | health |",
             "|---|---|---:|---:|---:|---:|---:|---:|---|---|---|"]
    for c in cells:
        skipped = ", ".join(f"{k}: {v}" for k, v in c["skipped"].items()) or "none"
        health = ", ".join(f"{k}: {v}" for k, v in c["health"].items())
        lines.append(f"| `{c['fault']}` | {c['pipeline']} | {c['exit_code']} | "
                     f"{fmt(c['max_2d_during_m'])} ({fmt(c['clean_max_2d_during_m'])}) | "
                     f"{fmt(c['max_2d_after_m'])} ({fmt(c['clean_max_2d_after_m'])}) | "
                     f"{fmt(c['recovery_s'])} | {fmt(c['last_epoch_lag_s'])} | "
                     f"{c['missing_epochs']} | {'yes' if not c['not_met'] else 'no: ' + '; '.join(c['not_met'])} | "
                     f"{skipped} | {health} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
