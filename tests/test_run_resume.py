"""'pfdem run --resume', the campaigns' mode: start, or resume the same config's run; SIGTERM
stops a run at a checkpoint."""

from __future__ import annotations

import subprocess
import sys
import textwrap

from conftest import assert_same_records, pfdem

from pfdem.io import netcdf


def test_resume_mode_starts_resumes_and_refuses_another_config(tmp_path, tiny_config):
    """--resume continues or leaves a run of its config, refuses one of another, and with
    --force replaces it from iteration 0."""
    run = tmp_path / "run.nc"
    pfdem("run", str(tiny_config), "-o", str(run), "--resume", "-q")
    iterations = netcdf.open_run(run).sizes["iteration"] - 1
    done = pfdem("run", str(tiny_config), "-o", str(run), "--resume", "-q")
    assert done.stdout == f"{run} is finished ({iterations} iterations); nothing to resume\n"
    other = tmp_path / "other.yaml"
    other.write_text(tiny_config.read_text().replace("seed: 0", "seed: 1"))
    assert other.read_text() != tiny_config.read_text()
    done = pfdem("run", str(other), "-o", str(run), "--resume", check=False)
    assert done.returncode == 2
    assert done.stderr == (
        f"pfdem: error: {run} holds a run of another config; remove it or "
        "use --force to replace it\n"
    )
    pfdem("run", str(other), "-o", str(run), "--resume", "--force", "-q")  # replaced
    replaced = netcdf.open_run(run)
    assert "seed: 1" in replaced.attrs["config"] and "resumed" not in replaced.attrs["history"]


def test_sigterm_checkpoints_the_run_and_resume_mode_continues_it(tmp_path, tiny_config):
    """SIGTERM during an iteration (checkpoints 1000 iterations apart): the run ends that
    iteration, checkpoints it and exits with 143; 'pfdem run --resume' continues from there
    to the records of an uninterrupted run."""
    config = tmp_path / "sparse.yaml"
    config.write_text(
        tiny_config.read_text().replace("checkpoint_every: 1", "checkpoint_every: 1000")
    )
    assert config.read_text() != tiny_config.read_text()
    whole, stopped = tmp_path / "whole.nc", tmp_path / "stopped.nc"
    pfdem("run", str(config), "-o", str(whole), "-q")
    script = textwrap.dedent(f"""
        import os, signal
        from pfdem import cli
        from pfdem.cases import disk_dissolution as case
        step = case.step
        def stepped_on(state, config, clock):
            if state.iteration == 2:
                os.kill(os.getpid(), signal.SIGTERM)
            return step(state, config, clock)
        case.step = stepped_on
        cli.main(["run", {str(config)!r}, "-o", {str(stopped)!r}, "-q"])
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert done.returncode == 143, done.stderr
    assert "stopped by SIGTERM at iteration 3, checkpointed" in done.stderr
    done = pfdem("run", str(config), "-o", str(stopped), "--resume", "-q")
    assert f"resuming {stopped} at iteration 3" in done.stderr
    assert_same_records(netcdf.open_run(whole), netcdf.open_run(stopped))
