#!/usr/bin/python3
"""Real time of the nodelets: a bag played with `rosbag play -r R` through play_bag.launch.

Per rate R: input messages in the bag vs received by the host (the difference was dropped by a
queue), scans in the bag vs registrations published, and the latency of the primary solution
(scan stamp -> odometry publish, on the bag clock, and divided by R: wall seconds). The same
bag is also run offline (`ins_ndt_fdie run`), the baseline of the trajectories: the largest
position difference to it is reported per rate. Prints a Markdown table, writes JSON.
  bench/ros_realtime.py --bag B.bag [--pipeline P.yaml] [--rates 1 2 5] --json OUT.json --md OUT.md
"""
import argparse
import json
import math
import os
import socket
import subprocess
import sys
import tempfile
import time

import rosbag

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EARTH_RADIUS_M = 6378137.0


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def bag_counts(path):
    with rosbag.Bag(path) as bag:
        return {t: i.message_count for t, i in bag.get_type_and_topic_info().topics.items()}


def read_counts(path, prefix=""):
    out = {}
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.startswith(prefix):
                continue
            key, value = line[len(prefix):].rsplit(" ", 1)
            out[key.strip()] = value.strip()
    return out


def read_csv(path):
    rows = {}
    with open(path) as f:
        for line in f:
            if line[0] in "#t" or not line.strip():
                continue
            v = line.split(",")
            rows[round(float(v[0]), 4)] = tuple(float(x) for x in v[1:4])
    return rows


def read_latency(path):
    """{median, p95, max} of the host's line `latency_s median A p95 B max C` (bag clock s)."""
    with open(path) as f:
        for line in f:
            if line.startswith("latency_s "):
                v = line.split()[1:]
                return dict(zip(v[0::2], map(float, v[1::2])))
    return {}


def max_difference_m(a, b):
    worst = 0.0
    for t, p in a.items():
        if t not in b:
            return float("inf")
        q = b[t]
        north = math.radians(q[0] - p[0]) * EARTH_RADIUS_M
        east = math.radians(q[1] - p[1]) * EARTH_RADIUS_M * math.cos(math.radians(p[0]))
        worst = max(worst, math.sqrt(north ** 2 + east ** 2 + (q[2] - p[2]) ** 2))
    return worst


def play(bag, pipeline, rate, out):
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI="http://localhost:%d" % port)
    start = time.time()
    subprocess.run(["roslaunch", "-p", str(port), "ins_ndt_fdie", "play_bag.launch", "bag:=" + bag,
                    "pipeline:=" + pipeline, "rate:=%g" % rate, "out:=" + out],
                   env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    return time.time() - start


def measure(args, bag_msgs, offline, rate, tmp):
    out = os.path.join(tmp, "rate_%g" % rate)
    wall = play(args.bag, args.pipeline, rate, out)
    inputs = read_counts(os.path.join(out, "inputs.txt"))
    received = {k[len("received "):]: int(v) for k, v in inputs.items() if k.startswith("received ")}
    skipped = sum(int(v) for k, v in inputs.items() if k.startswith("skipped "))
    topics = read_counts(os.path.join(out, "topics.txt"))
    lat = read_latency(os.path.join(out, "inputs.txt"))
    lidar = args.lidar_topic
    scans_published = sum(int(v) for k, v in topics.items() if "/scan_match/" in k)
    # The host counts every message on arrival, before any check: the rest was dropped by a queue.
    dropped = sum(bag_msgs[t] - received.get(t, 0) for t in args.input_topics if t in bag_msgs)
    out_of_order = sum(int(v) for k, v in inputs.items() if k.endswith(": out_of_order"))
    return {
        "rate": rate, "wall_s": wall,
        "scans_in_bag": bag_msgs.get(lidar, 0), "scans_received": received.get(lidar, 0),
        "scans_published": scans_published,
        "input_dropped": dropped, "input_skipped": skipped, "input_out_of_order": out_of_order,
        "latency_bag_s": lat, "latency_wall_s": {k: v / rate for k, v in lat.items()},
        "max_difference_to_offline_m": max_difference_m(offline,
                                                        read_csv(os.path.join(out, "trajectory.csv"))),
    }


def markdown(rows, bag):
    lines = ["Nodelets under `rosbag play -r R` (%s)" % os.path.basename(bag), "",
             "| R | scans in bag | received | registrations published | input dropped | "
             "late (out of order) | latency median / p95 / max (wall s) | max diff. to offline (m) |",
             "|---:|---:|---:|---:|---:|---:|---|---:|"]
    for r in rows:
        w = r["latency_wall_s"]
        lines.append("| %g | %d | %d | %d | %d | %d | %.3f / %.3f / %.3f | %.6f |" % (
            r["rate"], r["scans_in_bag"], r["scans_received"], r["scans_published"],
            r["input_dropped"], r["input_out_of_order"], w.get("median", float("nan")),
            w.get("p95", float("nan")), w.get("max", float("nan")),
            r["max_difference_to_offline_m"]))
    return "\n".join(lines) + "\n"


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--bag", required=True)
    p.add_argument("--pipeline",
                   default=os.path.join(SOURCE, "launch_cfg/pipelines/ins_gnss_fi_ndt_fde.yaml"))
    p.add_argument("--rates", type=float, nargs="+", default=[1, 2, 5])
    p.add_argument("--program", default=os.path.join(SOURCE, ".ws/devel/lib/ins_ndt_fdie/ins_ndt_fdie"))
    p.add_argument("--lidar-topic", default="/velodyne_points")
    p.add_argument("--input-topics", nargs="+",
                   default=["/imu/data", "/gnss/fix", "/gnss/vel", "/velodyne_points"])
    p.add_argument("--json")
    p.add_argument("--md")
    args = p.parse_args()
    bag_msgs = bag_counts(args.bag)
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([args.program, "run", "--pipeline", args.pipeline, "--bag", args.bag,
                        "--out", os.path.join(tmp, "offline"), "--quiet"], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        offline = read_csv(os.path.join(tmp, "offline", "trajectory.csv"))
        offline_scans = sum(1 for _ in open(os.path.join(tmp, "offline", "ndt_scans_ndt.csv"))) - 1
        rows = [measure(args, bag_msgs, offline, r, tmp) for r in args.rates]
    table = markdown(rows, args.bag) + "\nOffline (`ins_ndt_fdie run`, the baseline): %d registrations.\n" % offline_scans
    print(table)
    if args.md:
        with open(args.md, "w") as f:
            f.write(table)
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"bag": args.bag, "pipeline": args.pipeline, "offline_registrations": offline_scans,
                       "rates": rows}, f, indent=2)


if __name__ == "__main__":
    sys.exit(main())
