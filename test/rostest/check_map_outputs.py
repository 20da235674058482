#!/usr/bin/python3
"""rostest: the dynamic map's topics, ~save_map and maps/ (map_outputs.test).

Simulates the smoke drive, plays its bag through the running nodelets with play_bag_driver,
then checks the latched maps with check_octomap_overlap (the OctoMap library reads them; their
occupied cells lie on the simulator's static world), the occupied-cell cloud and the occupancy
grid, ~save_map into a new folder and the maps the end of data left in maps/.
"""
import json
import os
import shutil
import subprocess
import time
import unittest

import rospy
import rostest
import tf2_ros
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import PointCloud2

from ins_ndt_fdie.srv import SaveMap
from check_trajectory_equality import PACKAGE, program, run

HOST = "/ins_ndt_fdie"
# Share of the map's occupied cells within one world cell (0.4 m) of the static world. What
# does not overlap: moving objects still in the local map (vehicles and pedestrians are not in
# world.bt) and cells beside thin structures. Measured 0.991 (15521 of 15665 cells) on the smoke
# drive.
MIN_OVERLAP = 0.95
MIN_OCCUPIED_CELLS = 1000


class MapOutputs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.out = rospy.get_param("~out")
        cls.scenario = rospy.get_param("~scenario")
        shutil.rmtree(cls.out, ignore_errors=True)
        sim = os.path.join(cls.out, "sim")
        cls.ros = os.path.join(cls.out, "ros")
        cls.world = os.path.join(sim, "world.bt")
        run([program(PACKAGE), "sim", "--scenario", cls.scenario, "--out", sim, "--quiet"])
        cls.received = {"occupied_cells": [], "occupancy_grid": [], "registered_scan": []}
        cls.tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(600))
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.subscribers = [
            rospy.Subscriber(HOST + "/registered_scan", PointCloud2,
                             lambda m: cls.received["registered_scan"].append(m.header.stamp)),
            rospy.Subscriber(HOST + "/occupied_cells", PointCloud2,
                             lambda m: cls.received["occupied_cells"].append(m)),
            rospy.Subscriber(HOST + "/occupancy_grid", OccupancyGrid,
                             lambda m: cls.received["occupancy_grid"].append(m))]
        hosts = rospy.get_param("~hosts", "")  # the split deployment's nodelets
        run([program("play_bag_driver"), "--bag", os.path.join(sim, "drive.bag"),
             "--out", cls.ros] + (["--hosts", hosts] if hosts else []))
        time.sleep(1.0)  # wall time: the bag clock stopped with the bag
        done = subprocess.run([program("check_octomap_overlap"), cls.world, cls.scenario, "30"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        print(done.stdout, done.stderr)
        cls.overlap = json.loads(done.stdout) if done.returncode == 0 else None

    def test_latched_octomaps_overlap_the_world(self):
        self.assertIsNotNone(self.overlap, "check_octomap_overlap failed (see its output)")
        self.assertEqual(self.overlap["map_frame"], "map")
        for kind in ("binary", "full"):
            o = self.overlap[kind]
            share = o["overlapping"] / max(o["occupied"], 1)
            print("%s: %d occupied cells, %.3f within one world cell" % (kind, o["occupied"], share))
            self.assertGreater(o["occupied"], MIN_OCCUPIED_CELLS, kind)
            self.assertGreaterEqual(share, MIN_OVERLAP, kind)
        self.assertEqual(self.overlap["binary"]["occupied"], self.overlap["full"]["occupied"])

    def test_occupied_cells_and_occupancy_grid_arrive(self):
        cells = self.received["occupied_cells"]
        grids = self.received["occupancy_grid"]
        self.assertGreater(len(cells), 0)
        self.assertGreater(len(grids), 0)
        self.assertEqual(cells[-1].header.frame_id, "map")
        self.assertGreater(cells[-1].width, MIN_OCCUPIED_CELLS)
        grid = grids[-1]
        self.assertEqual(len(grid.data), grid.info.width * grid.info.height)
        self.assertGreater(sum(1 for v in grid.data if v == 100), 100)
        self.assertGreater(sum(1 for v in grid.data if v == 0), 100)
        with open(os.path.join(self.ros, "topics.txt")) as f:
            counts = dict(line.split() for line in f if not line.startswith("#"))
        for topic in ("octomap_binary", "octomap_full", "occupied_cells", "occupancy_grid"):
            self.assertGreater(int(counts.get(HOST + "/" + topic, 0)), 1, topic)

    def test_tf_map_odom_base_link_at_scan_times(self):
        """REP-105: map -> odom (static identity) -> base_link, looked up at each scan's stamp."""
        stamps = self.received["registered_scan"]
        self.assertGreater(len(stamps), 50)
        odom = self.tf_buffer.lookup_transform("map", "odom", rospy.Time(0))
        self.assertEqual(odom.transform.rotation.w, 1.0)
        for stamp in stamps[::5]:
            self.tf_buffer.lookup_transform("map", "base_link", stamp)  # raises if unknown

    def test_save_map_writes_bt_ot_pcd(self):
        target = os.path.join(self.out, "saved")
        rospy.wait_for_service(HOST + "/save_map", timeout=10)
        response = rospy.ServiceProxy(HOST + "/save_map", SaveMap)(target)
        self.assertTrue(response.success, response.message)
        for suffix in (".bt", ".ot", ".pcd", "_local.bt"):
            self.assertTrue(any(f.endswith(suffix) and os.path.getsize(f) > 100
                                for f in response.files), suffix)
        with open(next(f for f in response.files if f.endswith(".bt")), "rb") as f:
            self.assertTrue(f.readline().startswith(b"# Octomap OcTree binary file"))
        bad = rospy.ServiceProxy(HOST + "/save_map", SaveMap)("/proc/no_such_dir")
        self.assertFalse(bad.success)
        self.assertIn("/proc/no_such_dir", bad.message)

    def test_maps_of_the_end_of_data_in_maps_dir(self):
        names = os.listdir(os.path.join(self.ros, "maps"))
        for suffix in (".bt", ".ot", ".pcd", "map_origin.yaml"):
            self.assertTrue(any(n.endswith(suffix) for n in names), (suffix, names))


if __name__ == "__main__":
    rospy.init_node("check_map_outputs")
    rostest.rosrun(PACKAGE, "map_outputs", MapOutputs)
