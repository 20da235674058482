"""The aided chain (filter, matcher, FDE) shipped in ins_gnss_lidar.yaml is the one the demo's
tables (paper_tables.yaml) and the dynamic map (ins_gnss_lidar_map.yaml) run: same parameters,
only the plugin and solution names differ."""
import pytest
import yaml

from conftest import SOURCE_DIR

PIPELINES = SOURCE_DIR / "launch_cfg" / "pipelines"
# Keys that name a plugin's outputs and inputs, not how it computes.
NAMING_KEYS = {"solution_name", "rts_solution_name", "lidar_motion_source", "prior_source",
               "nav_state_source", "scan_match_source", "write_decisions_csv",
               "write_per_scan_csv", "csv_file_name"}


def plugins(file_name):
    with open(PIPELINES / file_name) as f:
        return {p["name"]: p for p in yaml.safe_load(f)["plugins"]}


def computing_params(plugin):
    return {k: v for k, v in plugin["params"].items() if k not in NAMING_KEYS}


def aided_chain(file_name):
    """The aided filter, the matcher whose prior it is and the FDE that feeds it back."""
    by_name = plugins(file_name)
    aided = by_name["ins_gnss_lidar"]
    fde = by_name[aided["params"]["lidar_motion_source"]]
    matcher = by_name[fde["params"]["scan_match_source"]]
    assert matcher["params"]["prior_source"] == "ins_gnss_lidar", file_name
    assert fde["params"]["nav_state_source"] == "ins_gnss_lidar", file_name
    return {"filter": aided, "matcher": matcher, "fde": fde}


@pytest.mark.parametrize("file_name", ["paper_tables.yaml", "ins_gnss_lidar_map.yaml"])
@pytest.mark.parametrize("part", ["filter", "matcher", "fde"])
def test_aided_chain_equals_the_shipped_one(file_name, part):
    shipped = aided_chain("ins_gnss_lidar.yaml")[part]
    other = aided_chain(file_name)[part]
    assert other["class_name"] == shipped["class_name"]
    assert computing_params(other) == computing_params(shipped), (
        f"{file_name}: the aided {part} ({other['name']}) differs from ins_gnss_lidar.yaml's "
        f"({shipped['name']})")
