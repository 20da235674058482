"""Shared paths for the python checks: the package sources, the program, the shared data."""
import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]


def program_path():
    env = os.environ.get("INS_NDT_FDIE_PROGRAM")
    if env:
        return env
    return str(SOURCE_DIR / ".ws" / "devel" / "lib" / "ins_ndt_fdie" / "ins_ndt_fdie")


def shared_data_dir():
    return pathlib.Path(os.environ.get("INS_NDT_FDIE_SHARED_DATA", SOURCE_DIR.parent / "shared" / "data"))


@pytest.fixture
def program():
    path = program_path()
    if not os.path.exists(path):
        pytest.fail(f"program not built: {path}")
    return path
