"""The live launches run a pipeline without offline stores: the default pipeline of
localization.launch and localization_split.launch is ins_gnss_lidar_live.yaml, which is the
primary pipeline ins_gnss_lidar.yaml line for line except that no filter keeps an RTS
smoother (its forward pass grows with the drive: a vehicle's host would run out of memory)."""
import xml.etree.ElementTree as ElementTree

import pytest
import yaml

from conftest import SOURCE_DIR

PIPELINES = SOURCE_DIR / "launch_cfg" / "pipelines"
LIVE = PIPELINES / "ins_gnss_lidar_live.yaml"
OFFLINE = PIPELINES / "ins_gnss_lidar.yaml"
# Plugin parameters that make a plugin store something for every epoch of the drive.
UNBOUNDED_STORES = ["rts_solution_name"]


def default_pipeline(launch_file):
    root = ElementTree.parse(SOURCE_DIR / "launch_cfg" / "launch" / launch_file).getroot()
    defaults = [a.get("default") for a in root.iter("arg") if a.get("name") == "pipeline"]
    assert len(defaults) == 1, launch_file
    return defaults[0].replace("$(find ins_ndt_fdie)/", "")


@pytest.mark.parametrize("launch_file", ["localization.launch", "localization_split.launch"])
def test_live_launch_runs_the_live_pipeline(launch_file):
    assert default_pipeline(launch_file) == "launch_cfg/pipelines/ins_gnss_lidar_live.yaml"


def plugin_params(spec):
    """A plugin's parameters as the loader sees them: its params file, then the inline keys."""
    inline = dict(spec.get("params") or {})
    merged = {}
    if "file" in inline:
        merged.update(yaml.safe_load((PIPELINES / inline.pop("file")).read_text()) or {})
    merged.update(inline)
    return merged


@pytest.mark.parametrize("key", UNBOUNDED_STORES)
def test_live_pipeline_keeps_no_store_that_grows_with_the_drive(key):
    plugins = yaml.safe_load(LIVE.read_text())["plugins"]
    assert plugins
    for spec in plugins:
        assert not plugin_params(spec).get(key), f"{spec['name']}: {key} set in {LIVE.name}"


def test_offline_pipeline_has_the_rts_the_live_one_drops():
    specs = yaml.safe_load(OFFLINE.read_text())["plugins"]
    assert any(plugin_params(spec).get("rts_solution_name") for spec in specs)


def body(path):
    """The lines after the header comment, without the name and the RTS key."""
    lines = path.read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("name:"))
    return [line for line in lines[start + 1:] if line.strip() != "rts_solution_name: rts"]


def test_live_pipeline_is_the_offline_one_without_its_rts():
    assert body(LIVE) == body(OFFLINE), (
        "ins_gnss_lidar_live.yaml must follow ins_gnss_lidar.yaml (only the RTS key removed)")
