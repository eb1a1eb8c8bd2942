"""Shared fixtures of the Python module's tests (run by CTest, label python, with
RAGMOP_BIN_DIR and RAGMOP_SOURCE_DIR set and build/python on PYTHONPATH)."""

import json
import os
import subprocess
from pathlib import Path

import pytest

SOURCE = Path(os.environ.get("RAGMOP_SOURCE_DIR", Path(__file__).resolve().parents[2]))
BIN = Path(os.environ.get("RAGMOP_BIN_DIR", SOURCE / "build" / "bin"))
SAMPLE = SOURCE / "configs" / "cases" / "shuttle-1972-sample.json"
DEMO = SOURCE / "configs" / "cases" / "two-stage-demo.json"
STUDY = SOURCE / "configs" / "studies" / "demo-grid.json"


def cli(*args, check=True):
    """`ragmop ARGS...` of this build; returns the CompletedProcess."""
    p = subprocess.run([str(BIN / "ragmop"), *map(str, args)], capture_output=True, text=True)
    if check and p.returncode not in (0, 1):
        raise AssertionError(f"ragmop {' '.join(map(str, args))} exited {p.returncode}:\n{p.stderr}")
    return p


def without_wall_time(summary):
    """summary.json minus what the wall clock writes into it."""
    s = json.loads(json.dumps(summary))
    s.get("counters", {}).pop("wall_time_s", None)
    return s


@pytest.fixture
def tmp(tmp_path):
    return tmp_path
