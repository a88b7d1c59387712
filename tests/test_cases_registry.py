"""Cases from other packages: registered by entry point, run like the built-in ones."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pfdem import cases
from pfdem.config import ConfigError
from pfdem.io import netcdf
from pfdem.resolution import resolve

EXAMPLE = Path(__file__).parents[1] / "examples" / "stepped_loading"


def test_a_case_from_another_package_is_listed_run_and_recorded(tmp_path):
    """The example package installed (pip, into a folder on PYTHONPATH) registers
    ``stepped_loading``; pfdem lists it, writes its defaults and runs it; its top force doubles
    at each iteration, so σ_I does too at every equilibrium."""
    site, source = tmp_path / "site", tmp_path / "stepped_loading"
    shutil.copytree(EXAMPLE, source)  # the build leaves its files beside the sources
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "--quiet",
            "--no-deps",
            "--target",
            str(site),
            str(source),
        ],
        check=True,
        capture_output=True,
    )
    env = {**os.environ, "PYTHONPATH": str(site)}

    def pfdem(*args) -> str:
        done = subprocess.run(
            [sys.executable, "-m", "pfdem", *args],
            capture_output=True,
            text=True,
            env=env,
            cwd=tmp_path,
        )
        assert done.returncode == 0, done.stderr
        return done.stdout

    assert "stepped_loading" in pfdem("defaults", "--list")
    (tmp_path / "loading.yaml").write_text(pfdem("defaults", "stepped_loading"))
    pfdem("run", "loading.yaml", "-o", "loading.nc", "-q")
    run = netcdf.open_run(tmp_path / "loading.nc")
    assert run.attrs["case"] == "stepped_loading"
    assert run.sizes["iteration"] == 4 and np.all(run["converged"].values == 1)
    ratio = run["sigma_I"].values[1:] / run["sigma_I"].values[:-1]
    np.testing.assert_allclose(ratio, 2.0, rtol=0.01)
    assert np.all(run["wall_time_dem"].values > 0)
    assert "stepped_loading" in pfdem("info", "loading.nc")
    assert "is finished" in pfdem("resume", "loading.nc")


def test_a_module_that_lacks_part_of_a_case_is_refused_in_one_line(monkeypatch):
    monkeypatch.setattr(cases, "available", lambda: {"broken": "json"})
    with pytest.raises(ConfigError, match="case 'broken' \\(json\\) lacks Params, State, build"):
        cases.get("broken")


def test_an_unknown_case_names_the_available_ones():
    with pytest.raises(ConfigError, match="unknown case 'nope'; available: discretisation"):
        cases.get("nope")


@pytest.mark.parametrize(
    "case", ["disk_dissolution", "pressure_solution_multigrain", "discretisation"]
)
def test_a_case_without_a_dissolvable_population_refuses_one(case):
    """The cases that draw no dissolvable grains (or none of the sample's) say so in one line
    that names the key, before any work is done."""
    config = resolve(case, "quick", ["case_params.sample.dissolvable_fraction=0.1"])
    with pytest.raises(
        ConfigError, match=r"^case_params\.sample\.dissolvable_fraction must be 0: "
    ):
        cases.get(case).build(config)
