"""Shared pieces of the Python package's tests (run by ctest: tests/CMakeLists.txt sets PYTHONPATH
to build/python, HHV_BINARY to the `hhv` executable and HHV_SHARED_DATA as for the C++ tests)."""
import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
HHV = os.environ.get("HHV_BINARY", str(ROOT / "build" / "hhv"))
SHARED = pathlib.Path(os.environ.get("HHV_SHARED_DATA", ROOT.parent / "shared" / "data"))

if SHARED.is_dir():  # named cycles and DPM's tables for the library, as for the executable
    os.environ["HHV_DATA_PATH"] = os.pathsep.join(filter(None, [str(SHARED), os.environ.get("HHV_DATA_PATH")]))


def cli_json(*args):
    """`hhv ARGS --json`, parsed."""
    out = subprocess.run([HHV, *args, "--json"], check=True, capture_output=True, text=True, env=os.environ)
    return json.loads(out.stdout)


def without_timings(summary):
    """The summary without the keys that measure time (not reproducible)."""
    return {k: v for k, v in summary.items() if "seconds" not in k and not k.endswith("real_time_factor")}


@pytest.fixture
def shared_data():
    """../shared/data (or $HHV_SHARED_DATA); the test is skipped when it is not there."""
    if not SHARED.is_dir():
        pytest.skip(f"reference data not found at {SHARED}")
    return SHARED


def text(attribute):
    """An HDF5 string attribute as str (h5py gives the files' fixed-length strings as bytes)."""
    return attribute.decode() if isinstance(attribute, bytes) else str(attribute)
