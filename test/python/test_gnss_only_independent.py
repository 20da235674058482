"""GNSS-only on the real recordings equals an independent recomputation of the fixes' error.

The recomputation shares no code with the C++ side: the bag is read with the Python rosbag API,
geodetic -> ECEF -> local ENU uses its own WGS84 formulas, the reference is interpolated with
numpy, and the statistics are computed here.
"""
import json
import math
import subprocess

import numpy as np
import pytest

from conftest import SOURCE_DIR, shared_data_dir

A = 6378137.0
F = 1.0 / 298.257223563
E2 = F * (2.0 - F)

RECORDINGS = ["comma2k19_highway/drive.bag", "urbannav_hk_tst/fix.bag"]


def ecef(lat_deg, lon_deg, h):
    lat, lon = np.radians(lat_deg), np.radians(lon_deg)
    n = A / np.sqrt(1.0 - E2 * np.sin(lat) ** 2)
    return np.stack([(n + h) * np.cos(lat) * np.cos(lon), (n + h) * np.cos(lat) * np.sin(lon),
                     (n * (1.0 - E2) + h) * np.sin(lat)], axis=-1)


def enu_rotation(lat_deg, lon_deg):
    lat, lon = math.radians(lat_deg), math.radians(lon_deg)
    return np.array([[-math.sin(lon), math.cos(lon), 0.0],
                     [-math.sin(lat) * math.cos(lon), -math.sin(lat) * math.sin(lon), math.cos(lat)],
                     [math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon), math.sin(lat)]])


def read_fixes(bag_path):
    import rosbag  # Debian's python3-rosbag
    rows = []
    with rosbag.Bag(str(bag_path)) as bag:
        for _, msg, _ in bag.read_messages(topics=["/gnss/fix"]):
            if msg.status.status >= 0:
                rows.append((msg.header.stamp.to_sec(), msg.latitude, msg.longitude, msg.altitude))
    return np.array(sorted(rows))


def expected_errors(bag_path, reference_path, max_gap_s=2.5):
    fixes = read_fixes(bag_path)
    ref = np.loadtxt(reference_path, delimiter=",", comments="#")
    t = ref[:, 0]
    errors = []
    for time_s, lat, lon, h in fixes:
        k = np.searchsorted(t, time_s)
        if time_s == t[-1]:
            k = len(t) - 1
        if k == 0 and time_s < t[0] or k >= len(t):
            continue
        lo, hi = max(k - 1, 0), k
        if t[hi] - t[lo] > max_gap_s:
            continue
        w = 0.0 if hi == lo else (time_s - t[lo]) / (t[hi] - t[lo])
        ref_llh = (1 - w) * ref[lo, 1:4] + w * ref[hi, 1:4]
        d = enu_rotation(ref_llh[0], ref_llh[1]) @ (ecef(lat, lon, h) - ecef(*ref_llh))
        errors.append(d)
    return np.array(errors)


@pytest.mark.parametrize("recording", RECORDINGS)
def test_gnss_only_reproduces_the_fixes_error(recording, program, tmp_path):
    bag = shared_data_dir() / "real" / recording
    reference = bag.parent / "reference.csv"
    if not bag.exists():
        pytest.skip(f"shared data absent: {bag}")
    out = tmp_path / "out"
    subprocess.run([program, "run", "--pipeline",
                    str(SOURCE_DIR / "launch_cfg" / "pipelines" / "gnss_only.yaml"),
                    "--bag", str(bag), "--reference", str(reference), "--out", str(out), "--quiet"],
                   check=True, capture_output=True)
    report = json.loads((out / "report.json").read_text())
    stats = report["solutions"]["gnss_only"]["stats"]
    e = expected_errors(bag, reference)
    assert stats["E"]["count"] == len(e)
    rmse = lambda v: float(np.sqrt(np.mean(v ** 2)))
    assert stats["E"]["rmse"] == pytest.approx(rmse(e[:, 0]), abs=2e-3)
    assert stats["N"]["rmse"] == pytest.approx(rmse(e[:, 1]), abs=2e-3)
    assert stats["U"]["rmse"] == pytest.approx(rmse(e[:, 2]), abs=2e-3)
    horizontal = np.hypot(e[:, 0], e[:, 1])
    assert stats["2D"]["rmse"] == pytest.approx(rmse(horizontal), abs=2e-3)
    assert stats["3D"]["rmse"] == pytest.approx(rmse(np.linalg.norm(e, axis=1)), abs=2e-3)
    assert stats["2D"]["max"] == pytest.approx(horizontal.max(), abs=2e-3)
