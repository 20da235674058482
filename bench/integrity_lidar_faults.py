#!/usr/bin/python3
"""Integrity under injected LiDAR faults: `ins_ndt_fdie sim` of a scenario (its segments
include the degenerate tunnel), `ins_ndt_fdie inject` of LiDAR faults into the bag (a
half-blocked scan: the points on the left stop at a wall; a dropout), `ins_ndt_fdie run` of
the pipeline with the reference, a faults.csv of the injected windows (bag-relative starts
turned into data time) beside the run, then scripts/integrity_report.py: per fault window
(during, 10 s after) the largest errors and PLs, MI and HMI for both alert-limit sets.

usage: integrity_lidar_faults.py --program PATH [--scenario S.yaml] [--pipeline P.yaml]
       [--faults 'KIND:start=S,duration=D;...'] [--work DIR] --out PREFIX
       (writes PREFIX.md, PREFIX.json)
"""
import argparse
import os
import subprocess
import sys

import rosbag

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(HERE)
DEFAULT_FAULTS = ("lidar_half_blocked:start=30,duration=10;"
                  "lidar_half_blocked:start=100,duration=10;"
                  "lidar_dropout:start=160,duration=10")


def call(cmd, log):
    with open(log, "w") as f:
        code = subprocess.call(["nice"] + cmd, stdout=f, stderr=subprocess.STDOUT)
    if code != 0:
        sys.exit("%s failed (exit %d, see %s)" % (" ".join(cmd[:2]), code, log))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--program", required=True)
    parser.add_argument("--scenario", default=os.path.join(SOURCE, "launch_cfg/scenarios/urban_loop.yaml"))
    parser.add_argument("--pipeline", default=os.path.join(SOURCE, "launch_cfg/pipelines/ins_gnss_lidar.yaml"))
    parser.add_argument("--faults", default=DEFAULT_FAULTS)
    parser.add_argument("--work", default="/tmp/ins_ndt_fdie_integrity_lidar_faults")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    drive = os.path.join(args.work, "drive")
    bag = os.path.join(drive, "drive.bag")
    if not os.path.exists(bag):
        os.makedirs(drive, exist_ok=True)
        call([args.program, "sim", "--scenario", args.scenario, "--out", drive, "--quiet"],
             os.path.join(args.work, "sim.log"))
    faults = [f for f in args.faults.split(";") if f]
    faulted = os.path.join(args.work, "faulted.bag")
    inject = [args.program, "inject", "--in", bag, "--out", faulted]
    for f in faults:
        inject += ["--fault", f]
    call(inject, os.path.join(args.work, "inject.log"))
    run = os.path.join(args.work, "run")
    call([args.program, "run", "--pipeline", args.pipeline, "--bag", faulted, "--reference",
          os.path.join(drive, "reference.csv"), "--out", run, "--quiet"],
         os.path.join(args.work, "run.log"))
    bag_start = rosbag.Bag(bag).get_start_time()
    with open(os.path.join(run, "faults.csv"), "w") as out:
        out.write("start_s,end_s,type,east_m,north_m,up_m\n")
        for f in faults:
            kind, _, options = f.partition(":")
            values = dict(kv.split("=", 1) for kv in options.split(",") if "=" in kv)
            start = bag_start + float(values.get("start", 5.0))
            out.write("%.3f,%.3f,%s,0,0,0\n" % (start, start + float(values.get("duration", 1.0)),
                                                kind))
    with open(os.path.join(drive, "segments.csv")) as src, \
            open(os.path.join(run, "segments.csv"), "w") as dst:
        dst.write(src.read())
    sys.exit(subprocess.call([os.path.join(SOURCE, "scripts/integrity_report.py"), "--run", run,
                              "--md", args.out + ".md", "--json", args.out + ".json",
                              "--title", "Integrity of ins_gnss_lidar under injected LiDAR "
                              "faults (%s)" % args.faults], stdout=subprocess.DEVNULL))


if __name__ == "__main__":
    main()
