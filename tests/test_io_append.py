"""Appends to a run file that a reader holds open: they wait for it (HDF5 locks open files)
instead of failing with 'NetCDF: HDF error'; and a short run of the append soak."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import netCDF4
import pytest

from pfdem.io import netcdf

ROOT = Path(__file__).resolve().parents[1]


def _held_open(path: Path, seconds: float, mode: str = "r") -> subprocess.Popen:
    """A process that holds ``path`` open (to read, or ``mode`` "a" to append) for ``seconds``
    (returned once it is open)."""
    reader = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import sys, time, netCDF4\n"
            f"with netCDF4.Dataset({str(path)!r}, {mode!r}):\n    print('open', flush=True)\n"
            f"    time.sleep({seconds})",
        ],
        stdout=subprocess.PIPE,
        text=True,
    )
    assert reader.stdout.readline() == "open\n"
    return reader


@pytest.fixture
def run_file(tmp_path):
    path = tmp_path / "run.nc"
    with netCDF4.Dataset(path, "w") as nc:
        nc.createDimension("iteration", None)
    return path


def test_an_append_waits_for_a_reader_to_close_the_file(run_file):
    reader = _held_open(run_file, 1.0)
    started = time.monotonic()
    netcdf.write_record(run_file, 0, {"time": 1.0})
    assert time.monotonic() - started > 0.3  # it did wait for the reader
    reader.wait()
    assert netcdf.open_run(run_file)["time"].values.tolist() == [1.0]


def test_a_read_waits_for_an_append_to_close_the_file(run_file):
    netcdf.write_record(run_file, 0, {"time": 1.0})
    writer = _held_open(run_file, 1.0, mode="a")
    started = time.monotonic()
    assert netcdf.open_run(run_file)["time"].values.tolist() == [1.0]
    assert time.monotonic() - started > 0.3  # it did wait for the writer
    writer.wait()


def test_without_patience_a_reader_makes_the_append_fail_with_the_hdf_error(run_file, monkeypatch):
    """The failure the wait prevents, as a campaign met it once in 334 runs."""
    monkeypatch.setattr(netcdf, "APPEND_PATIENCE", 0.0)
    reader = _held_open(run_file, 1.0)
    with pytest.raises(OSError, match="NetCDF: HDF error"):
        netcdf.write_record(run_file, 0, {"time": 1.0})
    reader.wait()


def test_a_short_append_soak_has_no_failed_append():
    """benchmarks/append_soak.py at 1 % of its default size: 2 writers of 10 run files each,
    2 readers (pfdem info, gather) on them at the same time."""
    done = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks/append_soak.py"), "--runs", "10", "--records", "6"],
        capture_output=True,
        text=True,
    )
    figures = {f["name"]: f["value"] for f in map(json.loads, done.stdout.splitlines())}
    assert done.returncode == 0, done.stdout + done.stderr
    assert figures["appends"] == 2 * 10 * (5 + 1) and figures["runs failed in an append"] == 0
    assert figures["reads (pfdem info, gather)"] + figures["reads failed"] > 0
