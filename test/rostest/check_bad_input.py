#!/usr/bin/python3
"""rostest: bad input messages are counted skips with a reason in /diagnostics, never a crash.

NaN fields, an empty cloud, a cloud without the `time` field, a cloud in another frame than
the LiDAR's, a fix without a fix status, stamps going backwards, a topic that never arrives
and no tf for the LiDAR's extrinsics."""
import math
import struct
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import Imu, NavSatFix, NavSatStatus, PointCloud2, PointField
from std_srvs.srv import Trigger

T0 = 1600000000.0


def imu(t, nan=False):
    m = Imu()
    m.header.stamp = rospy.Time.from_sec(t)
    m.header.frame_id = "imu_link"
    m.linear_acceleration.z = float("nan") if nan else 9.81
    m.orientation_covariance[0] = -1.0
    return m


def cloud(t, points, with_time=True, frame_id="velodyne"):
    m = PointCloud2()
    m.header.stamp = rospy.Time.from_sec(t)
    m.header.frame_id = frame_id
    names = ["x", "y", "z", "intensity"] + (["time"] if with_time else [])
    m.fields = [PointField(name=n, offset=4 * i, datatype=PointField.FLOAT32, count=1)
                for i, n in enumerate(names)]
    m.point_step = 4 * len(names)
    m.width, m.height = points, 1
    m.row_step = m.point_step * points
    m.is_dense = True
    m.data = b"".join(struct.pack("<%df" % len(names), *([10.0 + i, 1.0, 0.5, 7.0, 0.0][:len(names)]))
                      for i in range(points))
    return m


def fix_without_status(t):
    m = NavSatFix()
    m.header.stamp = rospy.Time.from_sec(t)
    m.status.status = NavSatStatus.STATUS_NO_FIX
    m.latitude, m.longitude, m.altitude = 22.3, 114.2, 10.0
    return m


class BadInput(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.inputs = None
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics)
        imu_pub = rospy.Publisher("/imu/data", Imu, queue_size=10000)
        lidar_pub = rospy.Publisher("/velodyne_points", PointCloud2, queue_size=100)
        fix_pub = rospy.Publisher("/gnss/fix", NavSatFix, queue_size=100)
        rospy.wait_for_service("/ins_ndt_fdie/finish", timeout=60)
        deadline = time.time() + 30
        while min(p.get_num_connections() for p in (imu_pub, lidar_pub, fix_pub)) == 0:
            if time.time() > deadline:
                raise RuntimeError("the host did not subscribe to the inputs")
            time.sleep(0.1)
        for i in range(800):  # 8 s of data at 100 Hz, sent faster than real time
            t = T0 + 0.01 * i
            imu_pub.publish(imu(t, nan=(i == 100)))
            if i == 300:
                imu_pub.publish(imu(t - 0.2))  # stamp backwards within the stream
            if i % 10 == 0:
                lidar_pub.publish(cloud(t, 0) if i == 200 else cloud(t, 50, with_time=(i != 400)))
            if i == 505:
                lidar_pub.publish(cloud(t, 50, frame_id="camera"))  # not the LiDAR's frame
            if i % 100 == 0:
                fix_pub.publish(fix_without_status(t))
            time.sleep(0.001)
        deadline = time.time() + 30  # until a 1 Hz report has counted every message sent
        while time.time() < deadline:
            if cls.inputs and cls.inputs[1].get("received /imu/data") == "801" \
                    and cls.inputs[1].get("skipped /gnss/fix: no_fix_status") == "8":
                break
            time.sleep(0.2)

    @classmethod
    def on_diagnostics(cls, msg):
        for status in msg.status:
            if status.name.endswith(": inputs"):
                cls.inputs = (status.message, {kv.key: kv.value for kv in status.values}, status.level)

    def test_each_bad_message_is_a_counted_skip_with_its_reason(self):
        self.assertIsNotNone(self.inputs, "no inputs status on /diagnostics")
        values = self.inputs[1]
        print(values)
        for key in ["skipped /imu/data: non_finite", "skipped /imu/data: stamp_backwards",
                    "skipped /velodyne_points: empty_scan",
                    "skipped /velodyne_points: no_point_time"]:
            self.assertEqual(values.get(key), "1", key)
        self.assertEqual(values.get("skipped /gnss/fix: no_fix_status"), "8")
        self.assertEqual(values.get(
            "skipped /velodyne_points: wrong_frame_id 'camera' (expected 'velodyne')"), "1")
        self.assertEqual(values.get("received /imu/data"), "801")

    def test_a_topic_that_never_arrives_is_reported(self):
        self.assertIn("no messages on /gnss/vel (gnss_velocity)", self.inputs[0])
        self.assertGreaterEqual(self.inputs[2], 1)  # warn or error

    def test_missing_extrinsics_tf_is_reported_and_counted(self):
        """No /tf_static here: the LiDAR's mounting comes from the params, which is said."""
        self.assertIn("no tf base_link <- velodyne for /velodyne_points", self.inputs[0])
        self.assertGreaterEqual(int(self.inputs[1].get("without tf /velodyne_points", 0)), 81)

    def test_the_host_is_still_running(self):
        rospy.wait_for_service("/ins_ndt_fdie/finish", timeout=5)
        self.assertTrue(rospy.ServiceProxy("/ins_ndt_fdie/finish", Trigger)().success)


if __name__ == "__main__":
    rospy.init_node("check_bad_input")
    rostest.rosrun("ins_ndt_fdie", "bad_input", BadInput)
