#!/usr/bin/python3
"""Integrity over seeded drives: `ins_ndt_fdie run` of a pipeline (default ins_gnss_lidar.yaml,
whose IntegrityMonitor writes integrity_<solution>.csv) on a scenario once per seed (the
scenario copied into --work with its `seed:` changed), then scripts/integrity_report.py over
all runs: availability per segment type for both alert-limit sets, the largest error/PL ratio,
MI and HMI counts, per-fault errors, and the Stanford diagrams. Runs --jobs drives at a time
(nice), prints progress, and keeps finished runs (a rerun skips them).

usage: integrity_runs.py --program PATH [--scenario S.yaml] [--pipeline P.yaml]
       --seeds 'own,1,2' [--jobs N] [--work DIR] --out PREFIX [--title T]
       (writes PREFIX.md, PREFIX.json, PREFIX_stanford_<axis>.png)
"""
import argparse
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(HERE)


def seeded_scenario(scenario, seed, work):
    with open(scenario) as f:
        text = f.read()
    stem = os.path.splitext(os.path.basename(scenario))[0]
    if seed == "own":
        return scenario, stem + "_own"
    text, count = re.subn(r"(?m)^seed:\s*\d+", "seed: %d" % int(seed), text)
    if count != 1:
        sys.exit("%s: expected one top-level 'seed:' line" % scenario)
    path = os.path.join(work, "%s_seed%s.yaml" % (stem, seed))
    with open(path, "w") as f:
        f.write(text)
    return path, "%s_seed%s" % (stem, seed)


def start_run(args, seed):
    """Starts one drive (nice); returns (name, out, process, start time) or a finished entry."""
    scenario, name = seeded_scenario(args.scenario, seed, args.work)
    out = os.path.join(args.work, name)
    if os.path.exists(os.path.join(out, "errors_ins_gnss_lidar.csv")):
        print("%s: done before, kept" % name, flush=True)
        return name, out, None, 0.0
    process = subprocess.Popen(["nice", args.program, "run", "--pipeline", args.pipeline,
                                "--scenario", scenario, "--out", out, "--quiet"],
                               stdout=subprocess.DEVNULL, stderr=open(out + ".log", "w"))
    return name, out, process, time.time()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--program", required=True)
    parser.add_argument("--scenario", default=os.path.join(SOURCE, "launch_cfg/scenarios/urban_loop.yaml"))
    parser.add_argument("--pipeline", default=os.path.join(SOURCE, "launch_cfg/pipelines/ins_gnss_lidar.yaml"))
    parser.add_argument("--seeds", default="own")
    parser.add_argument("--jobs", type=int, default=1, help="drives run at once")
    parser.add_argument("--work", default="/tmp/ins_ndt_fdie_integrity_runs")
    parser.add_argument("--out", required=True)
    parser.add_argument("--title", default="Integrity of ins_gnss_lidar on urban_loop")
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    queue = [s for s in args.seeds.split(",") if s]
    run_dirs, running = [], {}
    while queue or running:
        while queue and len(running) < max(1, args.jobs):
            name, out, process, started = start_run(args, queue.pop(0))
            if process is None:
                run_dirs.append(out)
            else:
                running[process.pid] = (name, out, process, started)
        if not running:
            continue
        pid, status, usage = os.wait4(-1, 0)
        if pid not in running:
            continue
        name, out, process, started = running.pop(pid)
        process.returncode = os.waitstatus_to_exitcode(status)
        print("%s: exit %d, %.0f s wall, %.0f s CPU" % (
            name, process.returncode, time.time() - started, usage.ru_utime + usage.ru_stime),
            flush=True)
        if process.returncode == 0:
            run_dirs.append(out)
    if not run_dirs:
        sys.exit("no run finished")
    command = [os.path.join(SOURCE, "scripts/integrity_report.py"), "--md", args.out + ".md",
               "--json", args.out + ".json", "--stanford", args.out + "_stanford",
               "--title", args.title]
    for d in sorted(run_dirs):
        command += ["--run", d]
    sys.exit(subprocess.call(command, stdout=subprocess.DEVNULL))


if __name__ == "__main__":
    main()
