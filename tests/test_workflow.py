"""The Snakemake workflow: lint, dry runs of every profile, and a real smoke campaign."""

from __future__ import annotations

import base64
import json
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import PIL.Image
import pytest
import xarray as xr
import yaml
from conftest import assert_same_records, pfdem

from pfdem import config as cfg
from pfdem import driver, resolution
from pfdem.io import netcdf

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


def _expected_jobs(profile_file: str) -> dict[str, int]:
    """The jobs of each rule a campaign set plans, counted from its campaigns' definitions and
    run sheets: one simulate per row of the profile, one figure per figure,
    the summary, Andrade and picture rules where declared, one reproduction."""
    chosen = yaml.safe_load((ROOT / "campaigns" / profile_file).read_text())
    jobs = dict.fromkeys(["all", "reproduction"], 1)
    for name in chosen["campaigns"]:
        spec = yaml.safe_load((ROOT / "campaigns" / name / "campaign.yaml").read_text())
        rows = (ROOT / "campaigns" / name / "runs.tsv").read_text().splitlines()[1:]
        count = {
            "run_sheet": 1,
            "gather": 1,
            "figure": len(spec.get("figures", [])),
            "simulate": sum(r.split("\t")[0] == chosen["profile"] for r in rows),
            "summary": int("summary" in spec),
            "andrade": int("andrade" in spec),
            "configuration": int(bool(spec.get("pictures"))),
            "movie": int(bool(spec.get("pictures"))),
        }
        for rule, n in count.items():
            jobs[rule] = jobs.get(rule, 0) + n
    return {rule: n for rule, n in jobs.items() if n}


@pytest.mark.parametrize("profile", PROFILES)
def test_dry_run_plans_every_campaign(profile):
    """Every rule is planned as many times as the campaigns' sheets and definitions say,
    whatever results/ already holds (--forceall: the README's main job may have run in this
    clone before the tests)."""
    done = snakemake("-n", "--forceall", "--configfile", f"campaigns/{profile}", "--quiet", "rules")
    assert done.returncode == 0, done.stdout + done.stderr
    table = (done.stdout + done.stderr).split("Job stats:")[1].split("total")[0]
    planned = {rule: int(n) for rule, n in re.findall(r"^(\w+)\s+(\d+)$", table, re.M)}
    assert planned == _expected_jobs(profile)


def test_smoke_campaign_runs_every_rule(tmp_path):
    """A real run of the smoke campaign writes the gathered dataset, figures, summary and
    report; into the results folder given with --config, which the report follows too."""
    work = tmp_path / "repo"
    shutil.copytree(
        ROOT,
        work,
        ignore=shutil.ignore_patterns(
            ".git", ".venv", "results", "logs", ".snakemake", "__pycache__"
        ),
    )
    done = snakemake(
        "--cores",
        "2",
        "--configfile",
        "campaigns/smoke.yaml",
        "--config",
        "results=elsewhere",
        cwd=work,
    )
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    results = work / "elsewhere" / "smoke"
    assert not (work / "results").exists()
    gathered = xr.load_dataset(results / "gathered.nc")
    sheet = (results / "runs.tsv").read_text().splitlines()
    assert gathered.sizes["run"] == len(sheet) - 1
    for name in yaml.safe_load((ROOT / "campaigns/smoke.yaml").read_text())["campaigns"]:
        spec = yaml.safe_load((ROOT / "campaigns" / name / "campaign.yaml").read_text())
        drawn = sorted(p.name for p in (work / "elsewhere" / name / "figures").glob("*.png"))
        assert drawn == sorted(f"{f['name']}.png" for f in spec["figures"]), name
    for (name, figure), expected in _smoke_drawings(gathered).items():
        assert _drawn(work / "elsewhere" / name / "figures" / f"{figure}.png") == expected, figure
    assert (results / "pictures/configuration.png").exists()
    summary = json.loads((results / "summary.json").read_text())
    assert summary["values"] == [12, 16] and summary["conclusion"]
    assert summary["conclusion"] in (results / "summary.html").read_text()
    report = (work / "report.html").read_text()
    missing = [
        png.relative_to(work).as_posix()
        for png in sorted((work / "elsewhere").glob("*/*/*.png"))
        if base64.b64encode(png.read_bytes()).decode() not in report
    ]
    assert not missing, f"not in report.html: {missing}"


def _drawn(png: Path) -> dict:
    """What a figure draws, as its PNG's Description says: per panel the title and the labels
    of its labelled lines (unlabelled ones, such as a line per run, counted), the legend."""
    shown = json.loads(PIL.Image.open(png).text["Description"])
    return {
        "panels": [
            (p["title"], [line for line in p["lines"] if line], p["lines"].count(""))
            for p in shown["panels"]
        ],
        "legend": shown["legend"],
    }


def _smoke_drawings(smoke: xr.Dataset) -> dict:
    """The figures the smoke profile must draw, read from the campaigns' specs and sheets:
    the smoke campaign's 2 seeds of 12 and of 16 grains, the preparation campaign's 4 runs
    of one seed (square grains at 15 %, frictionless and frictional builds, each with its
    control). Curves reach the last record in every run, so no mean line is cut short."""
    groups = ["grains=12 (2 runs)", "grains=16 (2 runs)"]
    contacts = [smoke[f"contacts_{k}"].attrs["long_name"] for k in ("uu", "ud", "dd", "gw")]
    builds = [
        f"preparation={p}{c}" for p in ("frictional", "frictionless") for c in ("", ", control")
    ]
    return {
        ("smoke", "k0"): {"panels": [("", groups, 0)] * 3, "legend": groups},
        ("smoke", "k0_runs"): {"panels": [(g, [], 2) for g in groups], "legend": []},
        ("smoke", "contacts"): {"panels": [(g, contacts, 0) for g in groups], "legend": []},
        ("smoke", "k0_spread"): {
            "panels": [
                (
                    "spread of k0, mean over dissolved_fraction ≥ 0",
                    ["Q3 − Q1 over runs, n = 2 each", "tolerance 0.05"],
                    0,
                )
            ],
            "legend": [],
        },
        ("preparation", "k0"): {
            "panels": [("shape=square, fraction=0.15\n(1 run each)", builds, 0)]
            + [("", builds, 0)] * 3,
            "legend": builds,
        },
    }


def _small_campaign(tmp_path, rows=None, profile=None, **sets) -> Path:
    """A copy of the repository whose smoke campaign has longer runs (``sets``), no pictures,
    optionally fewer ``rows`` of its sheet and other ``profile`` resources: the only campaign
    of the command :data:`CAMPAIGN` runs there."""
    work = tmp_path / "repo"
    shutil.copytree(
        ROOT,
        work,
        ignore=shutil.ignore_patterns(
            ".git", ".venv", "results", "logs", ".snakemake", "__pycache__"
        ),
    )
    path = work / "campaigns/smoke/campaign.yaml"
    definition = yaml.safe_load(path.read_text())
    definition["pictures"] = False
    definition["profiles"]["smoke"]["set"].update(sets)
    definition["profiles"]["smoke"].update(profile or {})
    path.write_text(yaml.safe_dump(definition, sort_keys=False))
    if rows:
        sheet = work / "campaigns/smoke/runs.tsv"
        sheet.write_text("".join(sheet.read_text().splitlines(keepends=True)[: rows + 1]))
    return work


CAMPAIGN = ("--cores", "2", "--configfile", "campaigns/smoke.yaml", "--config", "campaigns=[smoke]")


def _run_state(run_dir: Path) -> tuple[str, object]:
    """('finished', (inode, mtime)) for a run in place, ('resumable', iterations recorded) for
    one with a checkpoint in working/, else ('none', None)."""
    if (run_dir / "run.nc").exists():
        stat = (run_dir / "run.nc").stat()
        return "finished", (stat.st_ino, stat.st_mtime_ns)
    if (run_dir / "working/run.ckpt.npz").exists():
        with netcdf.inspect_run(run_dir / "working/run.nc") as run:
            return "resumable", run.sizes["iteration"] - 1
    return "none", None


def _ended(work: Path, name: str) -> bool:
    """Whether run ``name`` has logged its last line (it has finished its iterations, and
    only its link into place may be missing)."""
    log = work / "logs/smoke" / name / "run.log"
    return (
        log.exists() and re.search(r" finished[^:]*: \d+ iterations", log.read_text()) is not None
    )


@pytest.mark.parametrize(("signum", "seed"), [(signal.SIGTERM, 1), (signal.SIGKILL, 2)])
def test_a_killed_campaign_finishes_with_the_same_command(tmp_path, signum, seed):
    """The whole campaign (snakemake and its runs, as a scheduler or a lost node kills a job)
    is killed at a seeded random moment after its first run finished, once another is in
    progress past its first checkpoint; the same command again
    recomputes no finished run, resumes the others from their checkpoints and writes the
    records of uninterrupted runs."""
    work = _small_campaign(tmp_path, **{"case_params.radius_step": 0.01, "run.max_iterations": 25})
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}")
    command = [sys.executable, "-m", "snakemake", *CAMPAIGN]
    campaign = subprocess.Popen(
        command,
        cwd=work,
        env=env,
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    runs = work / "results/smoke/runs"
    deadline = time.monotonic() + 600
    while not list(runs.glob("*/run.nc")):
        assert campaign.poll() is None and time.monotonic() < deadline, "no run finished"
        time.sleep(0.1)
    time.sleep(random.Random(seed).uniform(0.0, 2.0))
    # then at the first moment a run is in progress past its first checkpoint (on a loaded
    # machine the others may still be building their samples when the random moment comes),
    # not one that has logged its end and is about to be linked into place
    while not any(
        (d / "working/run.ckpt.npz").exists()
        and not (d / "run.nc").exists()
        and not _ended(work, d.name)
        for d in runs.iterdir()
    ):
        assert campaign.poll() is None and time.monotonic() < deadline, "no run to resume"
        time.sleep(0.02)
    os.killpg(campaign.pid, signum)
    campaign.wait(timeout=300)
    before = {d.name: _run_state(d) for d in runs.iterdir()}
    before = {  # a run that has logged its end and was killed before its link into place
        name: ("ended", None) if kind == "resumable" and _ended(work, name) else (kind, what)
        for name, (kind, what) in before.items()
    }
    kinds = [kind for kind, _ in before.values()]
    assert "finished" in kinds and "resumable" in kinds, before

    done = snakemake(*CAMPAIGN, cwd=work)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    assert xr.load_dataset(work / "results/smoke/gathered.nc").sizes["run"] == 4
    for name, (kind, what) in before.items():
        if kind == "finished":
            assert _run_state(runs / name) == (kind, what), f"{name} was recomputed"
        elif kind in ("resumable", "ended"):
            log = (work / "logs/smoke" / name / "run.log").read_text()
            working = Path("results/smoke/runs", name, "working/run.nc")
            # a run that ended before the kill but was not yet in place is not run again
            said = (
                f"resuming {working} at iteration" if kind == "resumable" else "nothing to resume"
            )
            assert said in log, log[-600:]
            reference = driver.run(
                resolution.load_config((runs / name / "config.yaml").read_text()),
                tmp_path / f"{name}.nc",
                quiet=True,
            )
            assert_same_records(netcdf.open_run(reference), netcdf.open_run(runs / name / "run.nc"))


def test_a_run_of_an_edited_campaign_starts_again(tmp_path):
    """A campaign profile edited after its run finished (another run.max_iterations): the run
    is computed again from iteration 0 in place of the old one, not refused nor resumed."""
    work = _small_campaign(tmp_path, rows=1, **{"run.max_iterations": 3})
    assert snakemake(*CAMPAIGN, cwd=work).returncode == 0
    path = work / "campaigns/smoke/campaign.yaml"
    path.write_text(path.read_text().replace("run.max_iterations: 3", "run.max_iterations: 2"))
    done = snakemake(*CAMPAIGN, cwd=work)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    (run_file,) = (work / "results/smoke/runs").glob("*/run.nc")
    run = netcdf.open_run(run_file)
    assert run.sizes["iteration"] == 3 and "resumed" not in run.attrs["history"]


def _slurm_cluster() -> bool:
    """Whether a SLURM cluster with a usable node answers here."""
    if not shutil.which("sinfo"):
        return False
    done = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True)
    return done.returncode == 0 and any(
        state.strip("*~#") in ("idle", "mixed", "allocated") for state in done.stdout.split()
    )


@pytest.mark.skipif(
    not _slurm_cluster(),
    reason="no SLURM cluster here (CI starts one: campaigns/slurm/local-cluster.sh start)",
)
def test_on_slurm_a_run_three_time_limits_long_finishes_across_jobs(tmp_path):
    """A run of about six minutes in jobs of one minute: SLURM sends SIGTERM at each job's
    limit, the run checkpoints and stops, and the retries resume it in the next job until it
    is finished, in at least 3 jobs (SLURM lets a job overrun its limit by up to a minute, and
    the machine's pace may change: six minutes keep three jobs sure). Its iterations are
    counted from the pace of a timed run here, so that it lasts that long on this machine.
    Takes 8 to 12 minutes."""
    # steps small enough that no machine's count of iterations comes near the end of the
    # dissolution, where each relaxation takes many more DEM steps than the timed ones (with
    # steps of 1e-4, a fast CPU's 12 000 iterations reached 99 % dissolved at 4 s each)
    sets = {"case_params.radius_step": 0.00001, "case_params.target_dissolved": 0.99}
    config = tmp_path / "timed.yaml"
    config.write_text(
        cfg.dumps(
            resolution.resolve(
                "disk_dissolution",
                assignments=[
                    "case_params.sample.grains=12",
                    "case_params.dissolvable_fraction=0.25",
                    "run.max_iterations=100",
                    *(f"{k}={v}" for k, v in sets.items()),
                ],
            )
        )
    )
    # one thread, as the rule's runs; the pace of iterations 50 to 100
    timed = pfdem(
        "run",
        str(config),
        "-o",
        str(tmp_path / "timed.nc"),
        "-q",
        "--threads",
        "1",
        "--log-every",
        "50",
    ).stderr
    at_50, at_100 = map(float, re.findall(r"iteration (?:50|100) .*; ([\d.]+) s elapsed", timed))
    iterations = int(50 * 360 / (at_100 - at_50))
    work = _small_campaign(
        tmp_path, rows=1, profile={"runtime": 1}, **sets, **{"run.max_iterations": iterations}
    )
    done = snakemake(
        "--workflow-profile",
        "campaigns/profiles/slurm-local",
        *CAMPAIGN[2:],
        "--retries",
        "9",
        cwd=work,
    )
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    (run_file,) = (work / "results/smoke/runs").glob("*/run.nc")
    run = netcdf.open_run(run_file)
    assert run.sizes["iteration"] == iterations + 1  # finished (far from its target_dissolved)
    assert run["dissolved_fraction"].values[-1] < 0.5
    resumed = [
        int(line.split("resumed at iteration ")[1].split(",")[0])
        for line in run.attrs["history"].splitlines()
        if "resumed at iteration" in line
    ]
    assert len(resumed) >= 2 and resumed == sorted(resumed) and resumed[0] > 0, resumed
