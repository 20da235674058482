"""The installed package works from its own prefix: `cmake --install` of the test build into a
temporary prefix (no rebuild), then the installed program loads the installed plugin modules
(not the build's), runs a short pipeline from the installed launch_cfg, and the bench programs,
scripts, launch files and nodelet_plugins.xml are installed where they are looked for."""
import os
import pathlib
import re
import subprocess

import pytest

from conftest import SOURCE_DIR


def build_dir(program):
    """devel/lib/ins_ndt_fdie/ins_ndt_fdie -> the workspace's build folder."""
    return pathlib.Path(program).resolve().parents[3] / "build"


@pytest.fixture(scope="module")
def prefix(tmp_path_factory):
    program = os.environ.get("INS_NDT_FDIE_PROGRAM",
                             str(SOURCE_DIR / ".ws/devel/lib/ins_ndt_fdie/ins_ndt_fdie"))
    build = build_dir(program)
    if not (build / "CMakeCache.txt").exists():
        pytest.skip("no catkin build folder beside %s" % program)
    prefix = tmp_path_factory.mktemp("install")
    done = subprocess.run(["cmake", "--install", str(build), "--prefix", str(prefix)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    return prefix


def installed_env(prefix):
    env = dict(os.environ)
    env["LD_LIBRARY_PATH"] = str(prefix / "lib") + ":" + env.get("LD_LIBRARY_PATH", "")
    env.pop("INS_NDT_FDIE_PLUGIN_PATH", None)
    return env


def test_installed_program_loads_the_installed_modules(prefix):
    program = prefix / "lib/ins_ndt_fdie/ins_ndt_fdie"
    env = dict(installed_env(prefix), LD_DEBUG="libs")
    done = subprocess.run([str(program), "params", "--class", "ins_ndt_fdie::GnssOnly",
                           "--module", "libins_ndt_fdie_gnss_only.so"],
                          capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr[-3000:]
    assert done.stdout.strip(), "no default parameters printed"
    # glibc's loader names every library it initialises, with its path.
    loaded = set(re.findall(r"calling init: (\S*libins_ndt_fdie\S*\.so)", done.stderr))
    assert str(prefix / "lib/libins_ndt_fdie_gnss_only.so") in loaded, loaded
    assert str(prefix / "lib/libins_ndt_fdie_core.so") in loaded, loaded
    assert all(path.startswith(str(prefix)) for path in loaded), loaded


def test_installed_program_runs_an_installed_pipeline(prefix, tmp_path):
    share = prefix / "share/ins_ndt_fdie/launch_cfg"
    done = subprocess.run([str(prefix / "lib/ins_ndt_fdie/ins_ndt_fdie"), "run",
                           "--pipeline", str(share / "pipelines/gnss_only.yaml"),
                           "--scenario", str(share / "scenarios/smoke.yaml"),
                           "--out", str(tmp_path / "run"), "--quiet"],
                          capture_output=True, text=True, env=installed_env(prefix), timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    epochs = [l for l in (tmp_path / "run/trajectory.csv").read_text().splitlines() if l[:1].isdigit()]
    assert len(epochs) > 5


def test_programs_scripts_launch_files_and_nodelets_are_installed(prefix):
    bin_dir = prefix / "lib/ins_ndt_fdie"
    for name in ["ins_ndt_fdie_bench_sim", "ins_ndt_fdie_bench_ndt", "ins_ndt_fdie_bench_map",
                 "play_bag_driver", "ros_realtime.py", "plot_report.py"]:
        assert os.access(bin_dir / name, os.X_OK), name
    share = prefix / "share/ins_ndt_fdie"
    for name in ["launch_cfg/launch/localization.launch", "launch_cfg/launch/play_bag.launch",
                 "launch_cfg/params/dynamic_map.yaml", "nodelet_plugins.xml", "package.xml"]:
        assert (share / name).exists(), name
    library = re.search(r'library path="([^"]+)"', (share / "nodelet_plugins.xml").read_text())
    assert (prefix / (library.group(1) + ".so")).exists(), library.group(1)
    for module in ["gnss_only", "ins_gnss_filter", "ndt_matcher", "fdie_arbitrator", "dynamic_map"]:
        assert (prefix / "lib" / ("libins_ndt_fdie_%s.so" % module)).exists(), module
