#!/usr/bin/python3
"""rostest: the nodelets' trajectory equals the offline runner's on the same bag within 1 mm.

Simulates the smoke drive (bag + truth), runs `ins_ndt_fdie run` on the bag, plays the bag
through the running nodelets with play_bag_driver (what play_bag.launch runs), then compares
the two trajectory.csv files epoch by epoch and their accuracy against the truth. With ~plays
> 1 the bag is played that many times in a row (the clock jumps back, as with rosbag play -l):
the nodelets restart, and the last play's trajectory must equal the offline run's.
"""
import json
import math
import os
import shutil
import subprocess
import threading
import time
import unittest

import rospy
import rostest
import tf2_ros
from nav_msgs.msg import Odometry

PACKAGE = "ins_ndt_fdie"
TOLERANCE_M = 0.001
EARTH_RADIUS_M = 6378137.0


def program(name):
    """An executable of the package: devel/lib or the source tree's scripts."""
    import roslib.packages
    found = roslib.packages.find_node(PACKAGE, name)
    if not found:
        raise RuntimeError("%s not found in package %s" % (name, PACKAGE))
    return found[0]


def run(command):
    """Runs a command; its output is printed (rosunit captures stdout, which has no fileno)."""
    print("+ " + " ".join(command))
    done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    print(done.stdout[-4000:])
    if done.returncode != 0:
        raise RuntimeError("%s failed (%d): %s" % (command[0], done.returncode, done.stdout[-2000:]))


def read_csv(path):
    """time -> (lat, lon, height) of a reference-format CSV."""
    rows = {}
    with open(path) as f:
        for line in f:
            if line.startswith("#") or line.startswith("time") or not line.strip():
                continue
            v = line.split(",")
            rows[round(float(v[0]), 4)] = (float(v[1]), float(v[2]), float(v[3]))
    return rows


def distance_m(a, b):
    north = math.radians(b[0] - a[0]) * EARTH_RADIUS_M
    east = math.radians(b[1] - a[1]) * EARTH_RADIUS_M * math.cos(math.radians(a[0]))
    return math.sqrt(north ** 2 + east ** 2 + (b[2] - a[2]) ** 2)


def rmse_2d(report_json, solution=None):
    """2D RMSE of a solution of a report.json (default: the first, the primary)."""
    with open(report_json) as f:
        solutions = json.load(f)["solutions"]
    name = solution or next(iter(solutions))
    return solutions[name]["stats"]["2D"]["rmse"]


class OdometryListener:
    """Subscribes to every /ins_ndt_fdie/odometry* topic as it appears; keeps the messages and
    their receipt times (ROS clock: the bag's)."""

    def __init__(self, prefix="/ins_ndt_fdie/odometry"):
        self.prefix = prefix
        self.received = {}
        self.subscribers = {}
        self.lock = threading.Lock()
        self.running = True
        self.thread = threading.Thread(target=self._discover, daemon=True)
        self.thread.start()

    def _discover(self):
        while self.running:
            for topic, datatype in rospy.get_published_topics():
                if topic.startswith(self.prefix) and topic not in self.subscribers:
                    self.received[topic] = []
                    self.subscribers[topic] = rospy.Subscriber(
                        topic, Odometry, self._on_message, topic, queue_size=100000)
            time.sleep(0.2)

    def _on_message(self, message, topic):
        with self.lock:
            self.received[topic].append((rospy.get_time(), message))

    def stop(self):
        self.running = False
        self.thread.join()
        for s in self.subscribers.values():
            s.unregister()


def last_play(items, stamp, jump_s=1.0):
    """The items after the last jump back in time of more than jump_s (all of them if none)."""
    start = 0
    for i in range(1, len(items)):
        if stamp(items[i]) < stamp(items[i - 1]) - jump_s:
            start = i
    return items[start:]


def write_last_play(csv_path, out_path):
    """The reference-format CSV's header and its last play's rows."""
    with open(csv_path) as f:
        lines = f.readlines()
    header = [l for l in lines if l.startswith("#") or l.startswith("time") or not l.strip()]
    rows = [l for l in lines if l not in header]
    with open(out_path, "w") as f:
        f.writelines(header + last_play(rows, lambda l: float(l.split(",")[0])))
    return out_path


def offline_epoch_rate(csv_path):
    stamps = sorted(read_csv(csv_path))
    return (len(stamps) - 1) / (stamps[-1] - stamps[0])


class TrajectoryEquality(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = rospy.get_param("~out")
        pipeline = rospy.get_param("~pipeline")
        scenario = rospy.get_param("~scenario")
        cli = program(PACKAGE)
        shutil.rmtree(cls.out, ignore_errors=True)
        sim, offline = os.path.join(cls.out, "sim"), os.path.join(cls.out, "offline")
        cls.ros = os.path.join(cls.out, "ros")
        cls.reference = os.path.join(sim, "reference.csv")
        bag = os.path.join(sim, "drive.bag")
        run([cli, "sim", "--scenario", scenario, "--out", sim])
        run([cli, "run", "--pipeline", pipeline, "--bag", bag, "--reference", cls.reference,
             "--out", offline, "--quiet"])
        cls.tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(600))
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.listener = OdometryListener()
        hosts = rospy.get_param("~hosts", "")
        cls.plays = rospy.get_param("~plays", 1)
        run([program("play_bag_driver"), "--bag", bag, "--out", cls.ros,
             "--plays", str(cls.plays)] + (["--hosts", hosts] if hosts else []))
        time.sleep(1.0)
        cls.listener.stop()
        cls.offline_dir = offline
        ros_trajectory = write_last_play(os.path.join(cls.ros, "trajectory.csv"),
                                         os.path.join(cls.ros, "trajectory_last_play.csv"))
        run([cli, "eval", "--reference", cls.reference, "--estimate", "ros=" + ros_trajectory,
             "--out", os.path.join(cls.out, "eval")])
        cls.offline_csv = read_csv(os.path.join(offline, "trajectory.csv"))
        cls.ros_csv = read_csv(ros_trajectory)
        cls.offline_report = os.path.join(offline, "report.json")
        cls.ros_report = os.path.join(cls.out, "eval", "report.json")

    def test_same_epochs(self):
        self.assertGreater(len(self.offline_csv), 50)
        missing = sorted(set(self.offline_csv) - set(self.ros_csv))
        extra = sorted(set(self.ros_csv) - set(self.offline_csv))
        self.assertEqual(missing, [], "epochs of the offline run the nodelets did not publish")
        self.assertEqual(extra, [], "epochs the nodelets published that the offline run has not")

    def test_positions_within_1mm(self):
        worst = max((distance_m(p, self.ros_csv[t]), t) for t, p in self.offline_csv.items()
                    if t in self.ros_csv)
        print("largest difference: %.6f m at t=%.4f" % worst)
        self.assertLessEqual(worst[0], TOLERANCE_M)

    def test_accuracy_as_offline(self):
        offline = rmse_2d(self.offline_report)
        ros = rmse_2d(self.ros_report, "ros")
        print("2D RMSE against the truth: offline %.4f m, nodelets %.4f m" % (offline, ros))
        self.assertLessEqual(ros, offline + TOLERANCE_M)

    def test_odometry_rates_as_offline(self):
        """Every solution's topic runs at the offline run's epoch rate (hztest, on the bag clock)."""
        solutions = {"/ins_ndt_fdie/odometry/" + f[len("trajectory_"):-len(".csv")]:
                     os.path.join(self.offline_dir, f)
                     for f in os.listdir(self.offline_dir)
                     if f.startswith("trajectory_") and f.endswith(".csv")}
        solutions["/ins_ndt_fdie/odometry"] = os.path.join(self.offline_dir, "trajectory.csv")
        self.assertGreater(len(self.listener.received.get("/ins_ndt_fdie/odometry", [])), 10)
        for topic, csv_path in solutions.items():
            received = self.listener.received.get(topic, [])
            if not received:  # advertised only at the end of data (RTS): no rate to test
                print("%s: not published during the play" % topic)
                continue
            receipt = last_play([t for t, _ in received], lambda t: t)
            rate = (len(receipt) - 1) / max(receipt[-1] - receipt[0], 1e-9)
            expected = offline_epoch_rate(csv_path)
            print("%s: %.2f Hz received, offline %.2f Hz" % (topic, rate, expected))
            self.assertLess(abs(rate - expected), 0.25 * expected, topic)

    def test_tf_map_to_base_link_at_scan_times(self):
        primary = last_play(self.listener.received.get("/ins_ndt_fdie/odometry", []),
                            lambda r: r[0])
        self.assertGreater(len(primary), 50)
        for _, odometry in primary[::10]:
            t = self.tf_buffer.lookup_transform("map", "base_link", odometry.header.stamp)
            p = odometry.pose.pose.position
            d = t.transform.translation
            self.assertLess(math.sqrt((p.x - d.x) ** 2 + (p.y - d.y) ** 2 + (p.z - d.z) ** 2), 1e-6)

    def test_no_event_out_of_the_offline_order(self):
        """The split deployment counts events it could not deliver in the offline order."""
        with open(os.path.join(self.ros, "inputs.txt")) as f:
            late = [l.split()[1] for l in f if l.startswith("late_events ")]
        print("late events: %s" % (late or "none reported (one host)"))
        self.assertTrue(all(v == "0" for v in late), late)

    def test_restarted_once_per_extra_play(self):
        """Every host restarts its plugins at each jump back of the clock, and only then."""
        with open(os.path.join(self.ros, "inputs.txt")) as f:
            restarts = [l.split() for l in f if l.startswith("restarts ")]
        print("restarts per host: %s" % restarts)
        self.assertGreater(len(restarts), 0)
        for _, count, host in restarts:
            self.assertEqual(int(count), self.plays - 1, host)

    def test_outputs_of_the_play_bag_contract(self):
        with open(os.path.join(self.ros, "topics.txt")) as f:
            counts = dict(l.split() for l in f if not l.startswith("#"))
        self.assertGreater(int(counts.get("/ins_ndt_fdie/odometry", 0)), 50)
        with open(self.offline_report) as f:
            primary = next(iter(json.load(f)["solutions"]))
        self.assertEqual(counts.get("/ins_ndt_fdie/odometry"),
                         counts.get("/ins_ndt_fdie/odometry/" + primary))
        self.assertTrue(os.path.exists(os.path.join(self.ros, "maps", "map_origin.yaml")))


if __name__ == "__main__":
    rospy.init_node("check_trajectory_equality")
    rostest.rosrun(PACKAGE, "trajectory_equality", TrajectoryEquality)
