"""Shared fixtures: read-only arrays, the command line, kill-and-resume, checkpoint edits."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from pfdem.io import netcdf

WALL_CLOCK = ("wall_time_dem", "wall_time_pf", "wall_time_coupling")
TINY = [
    "case_params.sample.grains=12",
    "case_params.radius_step=0.05",
    "case_params.target_dissolved=0.3",
]
"""A disk_dissolution run of a few seconds."""


@pytest.fixture
def readonly():
    """Mark arrays read-only, so that a stage writing into its inputs raises."""

    def freeze(*arrays: np.ndarray):
        for a in arrays:
            a.setflags(write=False)
        return arrays if len(arrays) > 1 else arrays[0]

    return freeze


def pfdem(*args, check=True) -> subprocess.CompletedProcess:
    """Run ``python -m pfdem ARGS`` and return the finished process."""
    done = subprocess.run([sys.executable, "-m", "pfdem", *args], capture_output=True, text=True)
    if check:
        assert done.returncode == 0, done.stderr
    return done


@pytest.fixture
def tiny_config(tmp_path):
    """The config file of a :data:`TINY` disk_dissolution run."""
    path = tmp_path / "c.yaml"
    args = ["defaults", "disk_dissolution"]
    for assignment in TINY:
        args += ["--set", assignment]
    path.write_text(pfdem(*args).stdout)
    return path


def kill_and_resume(config: Path, case_module: str, kill_at: int, workdir: Path):
    """Run ``config`` whole, and again killed (SIGKILL) at iteration ``kill_at`` then resumed;
    returns both run files opened, for comparing records."""
    whole, killed = workdir / "whole.nc", workdir / "killed.nc"
    pfdem("run", str(config), "-o", str(whole), "-q")
    script = textwrap.dedent(f"""
        import importlib, os, signal
        from pfdem import cli
        case = importlib.import_module({case_module!r})
        step = case.step
        def dying_step(state, config, clock):
            if state.iteration == {kill_at}:
                os.kill(os.getpid(), signal.SIGKILL)
            return step(state, config, clock)
        case.step = dying_step
        cli.main(["run", {str(config)!r}, "-o", {str(killed)!r}, "-q"])
    """)
    assert subprocess.run([sys.executable, "-c", script]).returncode == -9
    assert netcdf.open_run(killed).sizes["iteration"] == kill_at + 1
    pfdem("resume", str(killed), "-q")
    return netcdf.open_run(whole), netcdf.open_run(killed)


def assert_same_records(a, b) -> None:
    """Every variable identical, wall-clock timings aside."""
    assert set(a.data_vars) == set(b.data_vars)
    for name in a.data_vars:
        if name not in WALL_CLOCK:
            np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)


def rewrite_member(path: Path, key: str, value) -> None:
    """Replace (or add) one member of a checkpoint, keeping the others and the metadata."""
    with np.load(path, allow_pickle=False) as archive:
        members = {k: archive[k] for k in archive.files}
    members[key] = np.asarray(value)
    with open(path, "wb") as fh:
        np.savez(fh, **members)


def iterate(case, config, n: int) -> list:
    """The built state of ``case`` (a case module) and its next ``n`` states, in memory."""
    states = [case.build(config)]
    for _ in range(n):
        states.append(case.step(states[-1], config))
    return states
