#!/usr/bin/python3
"""Integrity over seeded drives: `ins_ndt_fdie run` of a pipeline (default ins_gnss_lidar.yaml,
whose IntegrityMonitor writes integrity_<solution>.csv) on a scenario once per seed (the
scenario copied into --work with its `seed:` changed), then scripts/integrity_report.py over
all runs: availability per segment type for both alert-limit sets, the largest error/PL ratio,
MI and HMI counts, per-fault errors, and the Stanford diagrams. Runs one drive at a time
(nice), prints progress, and keeps finished runs (a rerun skips them).

usage: integrity_runs.py --program PATH [--scenario S.yaml] [--pipeline P.yaml]
       --seeds 'own,1,2' [--work DIR] --out PREFIX [--title T]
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


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--program", required=True)
    parser.add_argument("--scenario", default=os.path.join(SOURCE, "launch_cfg/scenarios/urban_loop.yaml"))
    parser.add_argument("--pipeline", default=os.path.join(SOURCE, "launch_cfg/pipelines/ins_gnss_lidar.yaml"))
    parser.add_argument("--seeds", default="own")
    parser.add_argument("--work", default="/tmp/ins_ndt_fdie_integrity_runs")
    parser.add_argument("--out", required=True)
    parser.add_argument("--title", default="Integrity of ins_gnss_lidar on urban_loop")
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    run_dirs = []
    for seed in [s for s in args.seeds.split(",") if s]:
        scenario, name = seeded_scenario(args.scenario, seed, args.work)
        out = os.path.join(args.work, name)
        if os.path.exists(os.path.join(out, "errors_ins_gnss_lidar.csv")):
            print("%s: done before, kept" % name, flush=True)
            run_dirs.append(out)
            continue
        start = time.time()
        cpu_start = os.times()
        code = subprocess.call(["nice", args.program, "run", "--pipeline", args.pipeline,
                                "--scenario", scenario, "--out", out, "--quiet"],
                               stdout=subprocess.DEVNULL, stderr=open(out + ".log", "w"))
        cpu = os.times()
        cpu_s = cpu.children_user + cpu.children_system - cpu_start.children_user - \
            cpu_start.children_system
        print("%s: exit %d, %.0f s wall, %.0f s CPU" % (name, code, time.time() - start, cpu_s),
              flush=True)
        if code == 0:
            run_dirs.append(out)
    if not run_dirs:
        sys.exit("no run finished")
    command = [os.path.join(SOURCE, "scripts/integrity_report.py"), "--md", args.out + ".md",
               "--json", args.out + ".json", "--stanford", args.out + "_stanford",
               "--title", args.title]
    for d in run_dirs:
        command += ["--run", d]
    sys.exit(subprocess.call(command, stdout=subprocess.DEVNULL))


if __name__ == "__main__":
    main()
