"""The command line: defaults → run → info, resume after a kill, one-line errors."""

from __future__ import annotations

import re
import subprocess
import sys

import pytest
from conftest import TINY, assert_same_records, kill_and_resume, pfdem, rewrite_member

from pfdem import cli, driver
from pfdem.io import netcdf


def test_defaults_run_info(tmp_path, tiny_config):
    """A run into a new folder (--mkdir) leaves the run file and its checkpoint, of the same
    permission bits, and no lock file."""
    run = tmp_path / "out" / "r.nc"
    done = pfdem("run", str(tiny_config), "-o", str(run), "-q", check=False)
    assert done.returncode == 2 and done.stderr == (
        f"pfdem: error: cannot write {run}: no folder {run.parent}; create it, or use --mkdir\n"
    )
    assert not run.parent.exists()
    pfdem("run", str(tiny_config), "-o", str(run), "-q", "--mkdir")
    assert sorted(p.name for p in run.parent.iterdir()) == ["r.ckpt.npz", "r.nc"]
    assert driver.checkpoint_path(run).stat().st_mode == run.stat().st_mode
    ds = netcdf.open_run(run)
    assert ds.sizes["iteration"] > 1
    assert ds.attrs["config"].startswith("case: disk_dissolution")
    info = pfdem("info", str(run)).stdout
    assert "k0" in info
    assert f"preparation   frictionless (initial k0 {float(ds['k0'][0]):.4g}, compacity" in info


def test_a_run_of_a_case_resolves_its_config_in_its_own_process(tmp_path, tiny_config):
    """'pfdem run --case CASE --set ...' keeps in --save-config what 'pfdem defaults' prints
    and writes the records of 'pfdem run CONFIG'; with --resume a run of another config is
    refused, and with --resume --force (the campaigns' mode) replaced from iteration 0."""
    sets = [word for assignment in TINY for word in ("--set", assignment)]
    saved, by_case, by_file = tmp_path / "saved.yaml", tmp_path / "case.nc", tmp_path / "file.nc"
    case = ("run", "--case", "disk_dissolution")
    pfdem(*case, *sets, "--save-config", str(saved), "-o", str(by_case), "-q")
    assert saved.read_text() == tiny_config.read_text()
    pfdem("run", str(tiny_config), "-o", str(by_file), "-q")
    assert_same_records(netcdf.open_run(by_case), netcdf.open_run(by_file))
    assert netcdf.open_run(by_case).sizes["iteration"] > 3
    edited = [*sets, "--set", "run.max_iterations=2"]
    done = pfdem(*case, *edited, "-o", str(by_case), "--resume", "-q", check=False)
    assert done.returncode == 2 and "holds a run of another config" in done.stderr
    pfdem(*case, *edited, "-o", str(by_case), "--resume", "--force", "-q")
    run = netcdf.open_run(by_case)
    assert run.sizes["iteration"] == 3 and "resumed" not in run.attrs["history"]
    for args, message in (
        ((str(tiny_config), "--case", "disk_dissolution"), "give a config file or --case CASE"),
        ((), "give a config file or --case CASE"),
        ((str(tiny_config), "--set", "run.seed=1"), "go with --case, not with a config file"),
    ):
        done = pfdem("run", *args, "-o", str(tmp_path / "x.nc"), check=False)
        assert done.returncode == 2 and message in done.stderr.splitlines()[-1], done.stderr


def test_relaxations_not_converged_are_counted_or_fail_the_run(tmp_path, tiny_config):
    """A 10-step cap: the records say converged = 0, info counts them and names the
    iterations; with dem.on_not_converged 'fail' the run stops with a one-line error."""
    run = tmp_path / "ok.nc"
    pfdem("run", str(tiny_config), "-o", str(run), "-q")
    n = netcdf.open_run(run).sizes["iteration"]
    assert f"relaxations   {n} of {n} converged" in pfdem("info", str(run)).stdout
    capped = tmp_path / "capped.yaml"
    capped.write_text(tiny_config.read_text().replace("max_steps: 2000000", "max_steps: 10"))
    run = tmp_path / "capped.nc"
    pfdem("run", str(capped), "-o", str(run), "-q")
    ds = netcdf.open_run(run)
    assert (ds["converged"] == 0).all() and (ds["dem_steps"][1:] == 10).all()
    info = pfdem("info", str(run)).stdout
    assert f"0 of {ds.sizes['iteration']} converged" in info and "iterations [0, 1," in info
    failing = tmp_path / "fail.yaml"
    failing.write_text(
        capped.read_text().replace("on_not_converged: warn", "on_not_converged: fail")
    )
    done = pfdem("run", str(failing), "-o", str(tmp_path / "fail.nc"), "-q", check=False)
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "not converged after 10 steps" in done.stderr and "'fail'" in done.stderr


def test_existing_run_file_is_not_overwritten(tmp_path, tiny_config):
    run = tmp_path / "r.nc"
    run.write_text("precious")
    done = pfdem("run", str(tiny_config), "-o", str(run), check=False)
    assert done.returncode == 2 and "exists" in done.stderr
    assert run.read_text() == "precious"


def test_misspelt_key_fails_in_one_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("case: disk_dissolution\ncase_params: {grain: 3}\n")
    done = pfdem("run", str(bad), "-o", str(tmp_path / "r.nc"), check=False)
    assert done.returncode == 2
    assert (
        done.stderr.strip()
        .splitlines()[-1]
        .startswith("pfdem: error: unknown key 'case_params.grain'")
    )
    assert "Traceback" not in done.stderr


def test_missing_files_give_clear_errors(tmp_path):
    for args in (
        ["run", str(tmp_path / "none.yaml"), "-o", "x.nc"],
        ["info", "none.nc"],
        ["resume", str(tmp_path / "none.nc")],
    ):
        done = pfdem(*args, check=False)
        assert done.returncode == 2 and "Traceback" not in done.stderr, done.stderr


def test_killed_run_resumes_to_identical_records(tmp_path, tiny_config):
    """A run killed mid-way and resumed writes exactly the records of an uninterrupted run."""
    whole, resumed = kill_and_resume(tiny_config, "pfdem.cases.disk_dissolution", 2, tmp_path)
    assert_same_records(whole, resumed)
    assert driver.checkpoint_path(tmp_path / "killed.nc").exists()
    created, resumed_line = resumed.attrs["history"].splitlines()
    assert "created by pfdem" in created and "resumed at iteration 2" in resumed_line


def test_bad_output_paths_are_refused_before_the_build(tmp_path, tiny_config):
    """A directory, a path under a file and a dangling symlink as -o: one-line errors before
    any sample is built."""
    (tmp_path / "plain").write_text("x")
    (tmp_path / "link.nc").symlink_to(tmp_path / "missing" / "r.nc")
    for output, message in (
        (tmp_path, "is a directory"),
        (tmp_path / "plain" / "r.nc", "is a file"),
        (tmp_path / "link.nc", "dangling symbolic link"),
    ):
        done = pfdem("run", str(tiny_config), "-o", str(output), "-q", check=False)
        assert done.returncode == 2 and message in done.stderr, done.stderr
        assert "building case" not in done.stderr and "Traceback" not in done.stderr


def test_info_refuses_foreign_and_oversized_files_without_reading_them(tmp_path, tiny_config):
    """info on a text file, on a netCDF without pfdem's attributes, and on a crafted 'run
    file' whose iteration dimension declares 2e9 records (a few KB on disk): one-line errors,
    nothing of the declared size allocated."""
    import netCDF4

    text = tmp_path / "notes.nc"
    text.write_text("not netCDF")
    foreign = tmp_path / "foreign.nc"
    with netCDF4.Dataset(foreign, "w") as nc:
        nc.createDimension("x", 3)
    crafted = tmp_path / "crafted.nc"
    with netCDF4.Dataset(crafted, "w") as nc:
        nc.setncattr("case", "disk_dissolution")
        nc.setncattr("config", tiny_config.read_text())
        nc.createDimension("iteration", 2_000_000_000)
        nc.createVariable("converged", "i1", ("iteration",), fill_value=1)
    assert crafted.stat().st_size < 100_000
    for path, message in (
        (text, "is not a netCDF file pfdem can read"),
        (foreign, "is not a pfdem run file"),
        (crafted, "declares 2000000000 records but its config allows"),
    ):
        done = pfdem("info", str(path), check=False)
        assert done.returncode == 2 and message in done.stderr, done.stderr
        assert "Traceback" not in done.stderr


@pytest.mark.parametrize(
    "case, assignment, message",
    [
        (
            "oedometer_acid",
            "case_params.sample.grains=100000000000",
            "a sample of 100000000000 grains",
        ),
        (
            "disk_dissolution",
            "case_params.sample.grains=100000000000",
            "a sample of 100000000000 grains",
        ),
        ("oedometer_acid", "phasefield.nodes_per_width=1000000", "a phase-field mesh of"),
        ("pressure_solution_two_grains", "case_params.radius=1000", "a phase-field mesh of"),
    ],
)
def test_sizes_no_machine_holds_are_refused_up_front(tmp_path, case, assignment, message):
    """One line naming the estimate and the machine's memory, within seconds, no traceback."""
    config = tmp_path / "c.yaml"
    config.write_text(pfdem("defaults", case, "--set", assignment).stdout)
    done = pfdem("run", str(config), "-o", str(tmp_path / "r.nc"), "-q", check=False)
    assert done.returncode == 2 and "Traceback" not in done.stderr, done.stderr
    assert message in done.stderr and "GiB, more than this machine's" in done.stderr


def _killed_at(config, output, target: str) -> None:
    """``pfdem run`` killed (SIGKILL) when it first calls ``target`` (module:function)."""
    import subprocess
    import sys
    import textwrap

    module, name = target.split(":")
    script = textwrap.dedent(f"""
        import importlib, os, signal
        from pfdem import cli
        where = importlib.import_module({module!r})
        def dying(*args, **kwargs):
            os.kill(os.getpid(), signal.SIGKILL)
        setattr(where, {name!r}, dying)
        cli.main(["run", {str(config)!r}, "-o", {str(output)!r}, "-q"])
    """)
    assert subprocess.run([sys.executable, "-c", script]).returncode == -9


@pytest.mark.parametrize(
    "target, left",
    [
        ("pfdem.io.netcdf:write_record", "nothing"),  # the run file is still a .part
        ("os:replace", "nothing"),
        ("pfdem.io.checkpoint:save", "restartable"),  # renamed, no checkpoint yet
    ],
)
def test_a_kill_in_the_first_write_leaves_a_run_that_starts_again(
    tmp_path, tiny_config, target, left
):
    """Killed while the run file and the first checkpoint are written: either no run file
    (a plain rerun works) or a run file holding only the built state and no checkpoint,
    which 'pfdem run' restarts without --force and 'pfdem resume' explains in one line."""
    run = tmp_path / "r.nc"
    _killed_at(tiny_config, run, target)
    assert run.exists() == (left == "restartable")
    if left == "restartable":
        done = pfdem("resume", str(run), check=False)
        assert done.returncode == 2 and "has no checkpoint" in done.stderr
    pfdem("run", str(tiny_config), "-o", str(run), "-q")
    assert netcdf.open_run(run).sizes["iteration"] > 1


def test_checkpoints_are_never_shared_or_silently_replaced(tmp_path, tiny_config):
    """An orphan RUN.ckpt.npz is kept unless --force; r.h5 cannot take the checkpoint of an
    existing r.nc even with --force; a second process on the same run file is refused."""
    import fcntl
    import shutil

    run = tmp_path / "r.nc"
    pfdem("run", str(tiny_config), "-o", str(run), "-q")
    ckpt = driver.checkpoint_path(run)
    done = pfdem("run", str(tiny_config), "-o", str(tmp_path / "r.h5"), "--force", check=False)
    assert done.returncode == 2 and "is the checkpoint of" in done.stderr
    shutil.move(run, tmp_path / "elsewhere.nc")
    done = pfdem("run", str(tiny_config), "-o", str(run), check=False)
    assert done.returncode == 2 and "exists without its run file" in done.stderr
    assert ckpt.exists()
    with open(tmp_path / ".r.nc.lock", "w") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        done = pfdem("run", str(tiny_config), "-o", str(run), "--force", check=False)
        assert done.returncode == 2 and "another pfdem process is writing" in done.stderr
    pfdem("run", str(tiny_config), "-o", str(run), "--force", "-q")


def test_resume_from_a_checkpoint_with_a_bad_member_is_a_one_line_error(tmp_path, tiny_config):
    """A checkpoint whose grains.position is (G, 3), whose grains.mass has one grain too
    few, or whose grains.kind holds reals: 'pfdem resume' names the member, the shape or
    kind found and the one expected, in one line."""
    import numpy as np

    run = tmp_path / "r.nc"
    pfdem("run", str(tiny_config), "-o", str(run), "-q")
    ckpt = driver.checkpoint_path(run)
    good = ckpt.read_bytes()
    with np.load(ckpt) as archive:
        g = archive["state.grains.mass"].shape[0]
        kind = archive["state.grains.kind"]
    for key, value, message in (
        (
            "state.grains.position",
            np.zeros((g, 3)),
            f"has shape ({g}, 3), expected ({g}, 2) = (G, 2)",
        ),
        (
            "state.grains.mass",
            np.ones(g - 1),
            f"has shape ({g - 1},), expected ({g},) = (G,): G = {g} in the other members of "
            f"'state.grains'",
        ),
        (
            "state.grains.kind",
            kind.astype(float),
            f"has shape ({g},) of float64, expected (G,) of int",
        ),
    ):
        ckpt.write_bytes(good)
        rewrite_member(ckpt, key, value)
        done = pfdem("resume", str(run), check=False)
        assert done.returncode == 2, done.stderr
        assert done.stderr == f"pfdem: error: checkpoint member '{key}' {message}\n"


def test_kills_at_random_moments_of_the_start_leave_a_run_that_completes(tmp_path, tiny_config):
    """SIGKILL at five moments drawn from a seeded RNG over the run's start (between 0.4 and
    0.95 of the time an uninterrupted run takes, 0.8–1.8 s here: the imports, the build,
    the .part file, its rename, the first checkpoint, the first iterations): whatever the
    kill left, 'pfdem resume' (with a checkpoint) or 'pfdem run' without --force (without
    one) completes it, and its records are those of the uninterrupted run."""
    import subprocess
    import sys
    import time

    import numpy as np

    whole = tmp_path / "whole.nc"
    started = time.perf_counter()
    pfdem("run", str(tiny_config), "-o", str(whole), "-q")
    duration = time.perf_counter() - started
    reference = netcdf.open_run(whole)
    for k, fraction in enumerate(np.random.default_rng(2024).uniform(0.4, 0.95, 5)):
        run = tmp_path / f"kill{k}" / "r.nc"
        run.parent.mkdir()
        child = subprocess.Popen(
            [sys.executable, "-m", "pfdem", "run", str(tiny_config), "-o", str(run), "-q"],
            stderr=subprocess.DEVNULL,
        )
        time.sleep(fraction * duration)
        child.kill()
        assert child.wait() in (0, -9)
        left = (
            "finished"
            if child.returncode == 0
            else "resumable"
            if driver.checkpoint_path(run).exists()
            else "restartable"
            if run.exists()
            else "nothing"
        )
        if left == "resumable":
            pfdem("resume", str(run), "-q")
        elif left != "finished":
            pfdem("run", str(tiny_config), "-o", str(run), "-q")
        with netcdf.open_run(run) as done:
            assert_same_records(reference, done)


def test_a_batch_run_logs_its_progress_and_a_finished_run_is_not_resumed(tmp_path, tiny_config):
    """Under nohup (stderr a file, not a terminal) the run logs the sample build's loading,
    a progress line per iteration (--log-every 1) and a summary line; resuming the finished
    run says so in one line and exits 0, leaving the run file as it was."""
    run = tmp_path / "r.nc"
    with open(tmp_path / "log", "w") as log:
        done = subprocess.run(
            [
                sys.executable,
                "-m",
                "pfdem",
                "run",
                str(tiny_config),
                "-o",
                str(run),
                "--log-every",
                "1",
            ],
            stdin=subprocess.DEVNULL,
            stdout=log,
            stderr=log,
        )
    text = (tmp_path / "log").read_text()
    assert done.returncode == 0, text
    assert "sample: loading 1 of 1 (disks, frictionless), at most 500000 steps" in text
    assert re.search(r"sample: loading 1 of 1 done: \d+ steps, k0 [\d.]+, converged", text)
    iterations = netcdf.open_run(run).sizes["iteration"] - 1
    progress = re.findall(
        r"INFO iteration (\d+) \(\d+ % done\): dissolved_fraction [\d.]+, vertical_strain "
        r"[\d.e-]+, k0 [\d.]+, \d+ DEM steps, converged; 0 not converged so far; [\d.]+ s "
        r"elapsed, ETA [\d.]+ s",
        text,
    )
    assert [int(k) for k in progress] == list(range(1, iterations + 1)), text
    assert re.search(
        rf"disk_dissolution finished: {iterations} iterations in [\d.]+ s, 0 of "
        rf"{iterations + 1} relaxations not converged, run file {run}",
        text,
    )
    before = run.read_bytes()
    done = pfdem("resume", str(run))
    assert done.stdout == f"{run} is finished ({iterations} iterations); nothing to resume\n"
    assert done.stderr == "" and run.read_bytes() == before
    quiet = pfdem("run", str(tiny_config), "-o", str(tmp_path / "q.nc"), "--log-level", "warning")
    assert quiet.stderr == ""


def test_info_and_resume_on_what_is_not_a_run_file_say_so_in_one_line(tmp_path, capsys):
    (tmp_path / "d.nc").mkdir()
    (tmp_path / "r.ckpt.npz").write_bytes(b"PK\x03\x04")
    (tmp_path / "c.txt").write_text("case: disk_dissolution\n")
    for path, message in (
        (tmp_path / "d.nc", "is a directory, not a run file"),
        (tmp_path / "r.ckpt.npz", "is not a netCDF file pfdem can read; it is a checkpoint"),
        (tmp_path / "c.txt", "is not a netCDF file pfdem can read"),
        (tmp_path / "none.nc", "no run file at"),
    ):
        for command in ("info", "resume"):
            assert cli.main([command, str(path)]) == 2
            lines = capsys.readouterr().err.splitlines()
            assert len(lines) == 1 and lines[0].startswith("pfdem: error: "), lines
            assert message in lines[0], lines


def test_progress_bar_fits_80_columns_with_its_figures_in_order():
    """The bar at 80 columns with the longest figures (k0, dissolved fraction, a two-digit
    count not converged, a four-digit iteration): every drawn line fits, the figures keep
    their order and the bar keeps 10 columns; a run without a dissolved fraction shows its
    time in s."""
    import io

    out = io.StringIO()
    record = {
        "iteration": 1234,
        "k0": 0.41234,
        "time": 12345.678,
        "vertical_strain": 0.0123,
        "dissolved_fraction": 0.1534,
    }
    with driver.progress_bar(0.1, file=out, ncols=80, mininterval=0) as bar:
        for done in (0.25, 0.5, 0.999):
            bar.update(round(1000 * done) - bar.n)
            bar.set_description_str(driver._bar_figures(record, not_converged=12))
    lines = [line.rstrip() for line in out.getvalue().replace("\n", "\r").split("\r") if line]
    assert lines and all(len(line) <= 80 for line in lines), lines
    last = lines[-1]
    assert re.fullmatch(
        r"k0 0\.412 · dissolved 0\.153 · 12 not conv\. · it 1234 \|.{10,}\| 100 % ETA \S+", last
    ), last
    time_only = driver._bar_figures({"iteration": 3, "time": 1.5e4, "vertical_strain": 0.002}, 0)
    assert time_only == "t 1.5e+04 s · strain 0.002 · 0 not conv. · it 3"


def test_ctrl_c_names_the_next_command_for_where_the_run_stopped(tmp_path, tiny_config):
    """Ctrl-C during the sample build: start again with the same 'pfdem run' (there is no
    checkpoint to resume); during the iterations: 'pfdem resume'."""
    for where, expected in (
        (
            "build",
            f"before the first checkpoint; start again with pfdem run {tiny_config} -o {tmp_path / 'r.nc'}\n",
        ),
        ("step", f"continue with pfdem resume {tmp_path / 'r.nc'}\n"),
    ):
        script = (
            "import sys; from pfdem import cli; import pfdem.cases.disk_dissolution as case\n"
            f"def stop(*args): raise KeyboardInterrupt\ncase.{where} = stop\n"
            f"sys.exit(cli.main(['run', {str(tiny_config)!r}, '-o', {str(tmp_path / 'r.nc')!r},"
            " '-q']))\n"
        )
        done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
        assert done.returncode == 130, done.stderr
        assert done.stderr.endswith("pfdem: interrupted; " + expected), done.stderr
        assert not (tmp_path / ".r.nc.lock").exists()
    pfdem("resume", str(tmp_path / "r.nc"), "-q")


def test_an_empty_numba_cache_is_announced(tmp_path, monkeypatch, caplog):
    """The first run of an installation says that it compiles; with the cache's index files
    of the DEM kernels it says nothing."""
    monkeypatch.setattr(driver.kernels, "cache_folders", lambda: [tmp_path])
    with caplog.at_level("INFO", logger="pfdem"):
        driver._announce_compilation()
    assert "compiling the numba kernels, once for this installation" in caplog.text
    (tmp_path / "step.advance-120.py311.nbi").write_bytes(b"")
    caplog.clear()
    with caplog.at_level("INFO", logger="pfdem"):
        driver._announce_compilation()
    assert caplog.text == ""


def test_compile_runs_one_iteration_of_every_built_in_case(tmp_path, monkeypatch):
    """'pfdem compile' (here with the kernels cached, seconds) runs each built-in case and
    leaves nothing behind in the working folder."""
    monkeypatch.chdir(tmp_path)
    done = pfdem("compile")
    assert set(driver.COMPILE_RUNS) == {
        n for n in driver.cases.available() if n != "stepped_loading"
    }
    assert done.stderr.count("compiling the kernels of ") == len(driver.COMPILE_RUNS)
    assert re.fullmatch(r"numba kernels compiled and cached in [\d.]+ (s|min)\n", done.stdout)
    assert list(tmp_path.iterdir()) == []
