"""The Snakemake workflow: lint, dry runs of every profile, and a real smoke campaign."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
PROFILES = sorted(p.name for p in (ROOT / "campaigns").glob("*.yaml") if "schema" not in p.name)


def snakemake(*args, cwd=ROOT):
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}")
    return subprocess.run(
        [sys.executable, "-m", "snakemake", *args], cwd=cwd, capture_output=True, text=True, env=env
    )


def test_lint():
    done = snakemake("--lint", "--configfile", "campaigns/smoke.yaml")
    assert done.returncode == 0, done.stdout + done.stderr


@pytest.mark.parametrize("profile", PROFILES)
def test_dry_run_plans_every_campaign(profile):
    """Every rule is planned, whatever results/ already holds (--forceall: the README's main
    job may have run in this clone before the tests)."""
    done = snakemake("-n", "--forceall", "--configfile", f"campaigns/{profile}", "--quiet", "rules")
    assert done.returncode == 0, done.stdout + done.stderr
    assert "simulate" in done.stdout + done.stderr


def test_smoke_campaign_runs_every_rule(tmp_path):
    """A real run of the smoke campaign writes the gathered dataset, figures, summary and
    report; into the results folder given with --config, which the report follows too."""
    work = tmp_path / "repo"
    shutil.copytree(ROOT, work, ignore=shutil.ignore_patterns(".git", ".venv", "results", "logs",
                                                              ".snakemake", "__pycache__"))
    done = snakemake("--cores", "2", "--configfile", "campaigns/smoke.yaml",
                     "--config", "results=elsewhere", cwd=work)  # fmt: skip
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    results = work / "elsewhere" / "smoke"
    assert not (work / "results").exists()
    gathered = xr.load_dataset(results / "gathered.nc")
    sheet = (results / "runs.tsv").read_text().splitlines()
    assert gathered.sizes["run"] == len(sheet) - 1
    for png in (results / "figures").glob("*.png"):
        assert png.stat().st_size > 10_000
    assert (results / "pictures/configuration.png").exists()
    summary = json.loads((results / "summary.json").read_text())
    assert summary["values"] == [12, 16] and summary["conclusion"]
    assert summary["conclusion"] in (results / "summary.html").read_text()
    assert (work / "report.html").stat().st_size > 100_000
