"""The play_bag.launch contract: `roslaunch ins_ndt_fdie play_bag.launch bag:=B out:=DIR` plays
the bag through the nodelets, exits by itself, and leaves trajectory.csv, maps/ and topics.txt."""
import os
import shutil
import socket
import subprocess

import pytest

from conftest import SOURCE_DIR


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def test_play_bag_launch_exits_by_itself_and_leaves_its_outputs(program, tmp_path):
    found = shutil.which("rospack") and subprocess.run(["rospack", "find", "ins_ndt_fdie"],
                                                       capture_output=True).returncode == 0
    if not found:
        pytest.skip("the workspace is not sourced (rospack find ins_ndt_fdie fails)")
    subprocess.run([program, "sim", "--scenario", str(SOURCE_DIR / "launch_cfg/scenarios/smoke.yaml"),
                    "--out", str(tmp_path / "sim"), "--quiet"], check=True, capture_output=True)
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI="http://localhost:%d" % port)
    out = tmp_path / "ros"
    done = subprocess.run(["roslaunch", "-p", str(port), "ins_ndt_fdie", "play_bag.launch",
                           "bag:=%s" % (tmp_path / "sim" / "drive.bag"), "out:=%s" % out, "rate:=2"],
                          env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout[-3000:]
    epochs = [l for l in (out / "trajectory.csv").read_text().splitlines() if l[:1].isdigit()]
    assert len(epochs) > 50
    assert (out / "maps" / "map_origin.yaml").exists()
    counts = dict(l.rsplit(" ", 1) for l in (out / "topics.txt").read_text().splitlines()
                  if not l.startswith("#"))
    assert int(counts["/ins_ndt_fdie/odometry"]) == len(epochs)
