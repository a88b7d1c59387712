"""A run from its config to its run file: build, iterate, record, checkpoint, resume.

:func:`run` builds the case of a config and iterates it to its end, writing one record per
iteration to the run file, a snapshot every ``run.snapshot_every`` iterations and a
checkpoint ``RUN.ckpt.npz`` every ``run.checkpoint_every``; :func:`resume` continues from that
checkpoint with the config stored in the run file. A run file is written under a lock, created
under a temporary name and renamed into place, and a SIGTERM (a scheduler's time limit)
checkpoints and exits between iterations, so a kill at any moment leaves a run that
``pfdem run --resume`` or ``pfdem resume`` continues. Progress goes to a bar on a terminal,
else to log lines (logger ``pfdem``). :mod:`pfdem.cli` and :mod:`pfdem.api` are its faces.
"""

from __future__ import annotations

import fcntl
import logging
import os
import signal
import stat
import sys
import tempfile
import threading
import time
from contextlib import contextmanager
from pathlib import Path

from tqdm import tqdm

from pfdem import cases
from pfdem import config as cfg
from pfdem.dem import kernels
from pfdem.io import checkpoint, netcdf, samples
from pfdem.resolution import load_config, resolve
from pfdem.timing import Clock
from pfdem.version import __version__

log = logging.getLogger("pfdem")


def checkpoint_path(run_path: Path) -> Path:
    """Where the checkpoint of a run file lives: beside it, ``RUN.ckpt.npz``."""
    return run_path.with_suffix(".ckpt.npz")


def _progress_postfix(record: dict) -> dict[str, str]:
    keys = ("dissolved_fraction", "vertical_strain", "k0")
    return {k: f"{record[k]:.3g}" for k in keys if k in record}


BAR_FORMAT = "{desc} |{bar}| {percentage:3.0f} % ETA {remaining}"
"""The progress bar: the case's figures first (:func:`_bar_figures`), the bar, the done
fraction and the time left (hours:minutes:seconds); 70 columns or fewer besides the bar."""


def _bar_figures(record: dict, not_converged: int) -> str:
    """The progress bar's figures in a fixed order: k0, the dissolved fraction (else the
    phase-field time, s), the vertical strain where there is no k0, the relaxations not
    converged so far, the iteration."""
    parts = [f"k0 {record['k0']:.3f}"] if "k0" in record else []
    if "dissolved_fraction" in record:
        parts.append(f"dissolved {record['dissolved_fraction']:.3f}")
    elif "time" in record:
        parts.append(f"t {record['time']:.3g} s")
    if "k0" not in record and "vertical_strain" in record:
        parts.append(f"strain {record['vertical_strain']:.3g}")
    parts += [f"{not_converged} not conv.", f"it {record.get('iteration', 0)}"]
    return " · ".join(parts)


def progress_bar(fraction: float, **options) -> tqdm:
    """A progress bar over the run's done fraction (per mille), figures set by
    ``set_description_str(_bar_figures(...))``; ``options`` go to :class:`tqdm.tqdm`."""
    return tqdm(total=1000, initial=round(1000 * fraction), bar_format=BAR_FORMAT, **options)


def duration(seconds: float) -> str:
    """A wall time for people: 42 s, 12.5 min, 3.2 h."""
    if seconds < 120:
        return f"{seconds:.1f} s"
    return f"{seconds / 60:.1f} min" if seconds < 7200 else f"{seconds / 3600:.1f} h"


class ProgressLog:
    """The progress bar's information as log lines, for a stderr that is not a terminal (a
    batch job's log): one line every ``every`` iterations or ``seconds`` s, whichever comes
    first, with the estimated time left from the pace since ``started``."""

    def __init__(self, every: int, seconds: float, iteration: int, fraction: float):
        self.every, self.seconds = every, seconds
        self.started = self.last_time = time.perf_counter()
        self.last_iteration, self.first_fraction = iteration, fraction

    def __call__(self, iteration: int, fraction: float, record: dict, not_converged: int):
        now = time.perf_counter()
        if iteration - self.last_iteration < self.every and now - self.last_time < self.seconds:
            return
        self.last_time, self.last_iteration = now, iteration
        values = [f"{k} {v}" for k, v in _progress_postfix(record).items()]
        if "dem_steps" in record:
            values.append(f"{int(record['dem_steps'])} DEM steps")
        if "converged" in record:
            values.append("converged" if record["converged"] else "NOT converged")
        pace = (now - self.started) / max(fraction - self.first_fraction, 1e-12)
        log.info(
            "iteration %d (%.0f %% done): %s; %d not converged so far; %s elapsed, ETA %s",
            iteration,
            100 * fraction,
            ", ".join(values),
            not_converged,
            duration(now - self.started),
            duration(pace * (1.0 - fraction)),
        )


@contextmanager
def _deferred_sigterm():
    """Turn SIGTERM (a scheduler's time limit, a cancelled job) into a flag, ``stop[0]``,
    that the loop reads between iterations: it checkpoints and exits there instead of dying
    in a write. Only the main thread can take signals; elsewhere SIGTERM stays fatal."""
    stop = [False]
    if threading.current_thread() is not threading.main_thread():
        yield stop
        return

    def request(signum, frame):
        stop[0] = True

    before = signal.signal(signal.SIGTERM, request)
    try:
        yield stop
    finally:
        signal.signal(signal.SIGTERM, before)


LOG_EVERY, LOG_SECONDS = 10, 60.0
"""Default cadence of the progress lines: every 10 iterations or 60 s, whichever comes first."""


def execute(
    case,
    config: cfg.Config,
    state,
    run_path: Path,
    *,
    quiet: bool = False,
    log_every: int = LOG_EVERY,
    log_seconds: float = LOG_SECONDS,
):
    """Iterate ``state`` to the end of the run, recording and checkpointing as it goes; the
    progress goes to a bar on a terminal, else (or ``quiet``) to log lines, every
    ``log_every`` iterations or ``log_seconds`` s (:class:`ProgressLog`)."""
    config_yaml = cfg.dumps(config, commented=False)
    ckpt = checkpoint_path(run_path)

    def save(state, record):
        netcdf.write_record(run_path, state.iteration, record)
        if state.iteration % config.run.snapshot_every == 0:
            netcdf.write_snapshot(
                run_path,
                state.iteration // config.run.snapshot_every,
                snapshot(case, state, config, record),
            )

    def finished(state) -> bool:
        return state.iteration >= config.run.max_iterations or case.done(state, config)

    def fraction(state) -> float:
        """Done of the run: of the case's own end or of the iteration cap, the nearer."""
        return min(
            1.0, max(case.progress(state, config), state.iteration / config.run.max_iterations)
        )

    unconverged = _not_converged(netcdf.open_run(run_path))
    first = state.iteration
    started = time.perf_counter()
    terminal = not quiet and sys.stderr.isatty()
    lines = ProgressLog(log_every, log_seconds, first, fraction(state))
    bar = progress_bar(fraction(state), disable=not terminal, leave=True)
    with bar, _deferred_sigterm() as stop:
        while not finished(state):
            clock = Clock()
            state = case.step(state, config, clock)
            record = case.record(state) | clock.record()
            save(state, record)
            if state.iteration % config.run.checkpoint_every == 0 or finished(state) or stop[0]:
                _checkpoint(ckpt, state, config_yaml, run_path)
            if stop[0] and not finished(state):
                log.warning(
                    "stopped by SIGTERM at iteration %d, checkpointed; continue with "
                    "'pfdem resume %s'",
                    state.iteration,
                    run_path,
                )
                raise SystemExit(128 + signal.SIGTERM)
            unconverged += int(record.get("converged", 1) == 0)
            if terminal:
                bar.update(min(1000, round(1000 * fraction(state))) - bar.n)
                bar.set_description_str(
                    _bar_figures({"iteration": state.iteration, **record}, unconverged)
                )
            else:
                lines(state.iteration, fraction(state), record, unconverged)
    resumed = f" ({state.iteration - first} from iteration {first})" if first else ""
    why = "" if case.done(state, config) else " at run.max_iterations"
    log.info(
        "%s finished%s: %d iterations%s in %s, %d of %d relaxations not converged, run file %s",
        config.case,
        why,
        state.iteration,
        resumed,
        duration(time.perf_counter() - started),
        unconverged,
        state.iteration + 1,
        run_path,
    )
    if unconverged:
        log.warning(
            "%d of %d records were taken after a relaxation that did not converge "
            "(converged = 0 in the run file; see 'pfdem info')",
            unconverged,
            state.iteration + 1,
        )
    return state


def snapshot(case, state, config: cfg.Config, record: dict) -> dict:
    """What a snapshot stores: the case's ``snapshot``, the record's phase-field ``time`` as
    ``snapshot_time`` (s), and the case's ``fields`` if it has them and the iteration is one
    of ``run.fields_every``."""
    values = case.snapshot(state)
    if "time" in record:
        values["snapshot_time"] = record["time"]
    if hasattr(case, "fields") and state.iteration % config.run.fields_every == 0:
        values.update(case.fields(state, config))
    return values


def _not_converged(run) -> int:
    """Records of an opened run file whose relaxation did not converge."""
    return int((run["converged"] == 0).sum()) if "converged" in run else 0


def _check_output(run_path: Path, force: bool, mkdir: bool = True) -> None:
    """Refuse, before any work, an output the run could not write or should not replace;
    create its folder only if ``mkdir``."""
    if run_path.is_symlink() and not run_path.exists():
        raise cfg.ConfigError(f"{run_path} is a dangling symbolic link; name a run file")
    if run_path.is_dir():
        raise cfg.ConfigError(f"{run_path} is a directory; name a run file, e.g. {run_path}/run.nc")
    for parent in run_path.parents:
        if parent.exists():
            if not parent.is_dir():
                raise cfg.ConfigError(f"cannot write {run_path}: {parent} is a file")
            break
    ckpt = checkpoint_path(run_path)
    if ckpt.exists():
        owner = checkpoint.metadata(ckpt).get("run_file")
        if owner and owner != run_path.name and (run_path.parent / owner).exists():
            raise cfg.ConfigError(
                f"{ckpt} is the checkpoint of {run_path.parent / owner}; choose another name "
                f"than {run_path.name}"
            )
        if not force and run_path.exists() and owner == run_path.name:
            raise cfg.ConfigError(
                f"{run_path} exists; use 'pfdem resume {run_path}' or --force to overwrite it"
            )
        if not force:
            raise cfg.ConfigError(
                f"{ckpt} exists without its run file {owner or run_path.name}; remove it or "
                "use --force"
            )
    if run_path.exists() and not force and not _restartable(run_path):
        raise cfg.ConfigError(
            f"{run_path} exists (with recorded iterations, or not a pfdem run file) and has "
            "no checkpoint to resume from; use --force to overwrite it"
        )
    if not run_path.parent.is_dir() and not mkdir:
        raise cfg.ConfigError(
            f"cannot write {run_path}: no folder {run_path.parent}; create it, or use --mkdir"
        )
    run_path.parent.mkdir(parents=True, exist_ok=True)
    if not os.access(run_path.parent, os.W_OK):
        raise cfg.ConfigError(f"cannot write {run_path}: {run_path.parent} is not writable")


def _restartable(run_path: Path) -> bool:
    """A pfdem run file that holds no more than the built state (a run stopped before its
    first checkpoint): it is restarted without --force. Anything else is kept."""
    try:
        with netcdf.inspect_run(run_path) as run:
            return run.sizes.get("iteration", 0) <= 1
    except (OSError, ValueError):
        return False


def _checkpoint(ckpt: Path, state, config_yaml: str, run_path: Path) -> None:
    """Write the checkpoint of ``run_path``, readable by whoever may read the run file (its
    permission bits)."""
    checkpoint.save(ckpt, state, config=config_yaml, version=__version__, run_file=run_path.name)
    os.chmod(ckpt, stat.S_IMODE(run_path.stat().st_mode))


@contextmanager
def _lock(run_path: Path):
    """Hold an exclusive lock on ``run_path`` (a ``.RUN.nc.lock`` file beside it, removed
    at the end) for the run: a second process writing the same run file is refused, also one
    that opened the lock file just before its holder removed it."""
    path = run_path.parent / f".{run_path.name}.lock"
    busy = cfg.ConfigError(f"another pfdem process is writing {run_path}")
    with open(path, "a") as handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise busy from None
        try:
            if not path.exists() or not os.path.samefile(path, handle.fileno()):
                raise busy  # removed or replaced by a holder that has finished
        except FileNotFoundError:
            raise busy from None
        try:
            yield
        finally:
            path.unlink(missing_ok=True)


def _parameters(config: cfg.Config, static: dict) -> dict[str, tuple[object, str, str]]:
    """The run parameters stored with the run; for a sample file, the digest of the file and
    its number of grains (that of the per-grain ``static`` arrays) in place of the config's,
    which is not used."""
    out = cfg.parameters(config)
    given = getattr(getattr(config.case_params, "sample", None), "file", "")
    if given:
        out["case_params_sample_file_sha256"] = (
            samples.digest(given),
            "-",
            "SHA-256 of the sample file the build read",
        )
        unused = config.case_params.sample.grains
        out["case_params_sample_grains"] = (
            len(next(iter(static.values()))),
            "1",
            f"number of grains, of the sample file (the config's {unused} unused)",
        )
    return out


def start(case, config: cfg.Config, state, run_path: Path, timings: dict[str, float]) -> None:
    """Write the run file with its first record under a temporary name, rename it into
    place, then write the first checkpoint: a kill at any moment leaves either nothing, a run
    file with only the built state and no checkpoint (``pfdem run`` restarts it without
    --force), or a resumable run. ``timings`` (``wall_time_<stage>``, s) join the record."""
    config_yaml = cfg.dumps(config, commented=False)
    part = run_path.parent / f".{run_path.name}.part"
    static = case.static(state)
    netcdf.create(
        part,
        case=config.case,
        config_yaml=config_yaml,
        seed=config.run.seed,
        static=static,
        parameters=_parameters(config, static),
    )
    record = case.record(state) | timings
    netcdf.write_record(part, 0, record)
    netcdf.write_snapshot(part, 0, snapshot(case, state, config, record))
    os.replace(part, run_path)
    _checkpoint(checkpoint_path(run_path), state, config_yaml, run_path)


def resumable(config: cfg.Config, run_path: Path, replace: bool = False) -> bool:
    """Whether ``run_path`` holds a checkpointed run of ``config`` (``pfdem run --resume``
    continues it); a checkpointed run of another config is refused, or with ``replace`` is
    not resumable (``pfdem run --resume --force`` starts it again)."""
    ckpt = checkpoint_path(run_path)
    if not (run_path.is_file() and ckpt.is_file()):
        return False
    meta = checkpoint.metadata(ckpt)
    if meta.get("run_file") != run_path.name:
        return False  # not this run file's checkpoint: _check_output says why
    if meta.get("config") != cfg.dumps(config, commented=False):
        if replace:
            return False
        raise cfg.ConfigError(
            f"{run_path} holds a run of another config; remove it or use --force to replace it"
        )
    return True


def run(
    config: cfg.Config,
    run_path: Path,
    *,
    force: bool = False,
    quiet: bool = False,
    log_every: int = LOG_EVERY,
    log_seconds: float = LOG_SECONDS,
    mkdir: bool = True,
) -> Path:
    """Build the case of ``config``, run it to its end into ``run_path`` (records,
    snapshots, checkpoints; ``force`` replaces an existing run; ``mkdir`` creates its folder)
    and return the path. A relative ``case_params.sample.file`` is read from the current
    directory and stored as an absolute path."""
    run_path = Path(run_path)
    config = cfg.with_sample_file_from(config, Path.cwd())  # a config given as text: from here
    _check_output(run_path, force, mkdir)
    _announce_compilation()
    case = cases.get(config.case)
    with _lock(run_path):
        log.info(
            "building case %s (seed %d): generating and loading the sample",
            config.case,
            config.run.seed,
        )
        started, clock = time.perf_counter(), Clock()
        state = case.build(config, clock)
        built = ", ".join(f"{k} {v}" for k, v in _progress_postfix(case.record(state)).items())
        log.info(
            "built in %s%s", duration(time.perf_counter() - started), f": {built}" if built else ""
        )
        checkpoint_path(run_path).unlink(missing_ok=True)  # --force: the old run's
        start(case, config, state, run_path, clock.record())
        execute(
            case, config, state, run_path, quiet=quiet, log_every=log_every, log_seconds=log_seconds
        )
    return run_path


def resume(
    run_path: Path,
    *,
    quiet: bool = False,
    log_every: int = LOG_EVERY,
    log_seconds: float = LOG_SECONDS,
) -> None:
    """Continue the run of ``run_path`` from its checkpoint to its end (a finished run is
    said to be finished and left as it is)."""
    with netcdf.inspect_run(run_path) as run:
        stored = str(run.attrs["config"])
    config = load_config(stored)
    case = cases.get(config.case)
    ckpt = checkpoint_path(run_path)
    if not ckpt.exists():
        raise cfg.ConfigError(
            f"{run_path} has no checkpoint ({ckpt}): it stopped before its first one; start it "
            f"again with 'pfdem run CONFIG -o {run_path}'"
        )
    with _lock(run_path):
        state, meta = checkpoint.load(ckpt, case.State)
        if meta.get("config") != stored:
            raise cfg.ConfigError(f"the checkpoint of {run_path} belongs to another config")
        if meta.get("run_file", run_path.name) != run_path.name:
            raise cfg.ConfigError(f"{ckpt} belongs to run file {meta['run_file']!r}")
        if state.iteration >= config.run.max_iterations or case.done(state, config):
            print(f"{run_path} is finished ({state.iteration} iterations); nothing to resume")
            return
        log.info("resuming %s at iteration %d", run_path, state.iteration)
        netcdf.add_history(run_path, f"resumed at iteration {state.iteration}, pfdem {__version__}")
        _announce_compilation()
        execute(
            case, config, state, run_path, quiet=quiet, log_every=log_every, log_seconds=log_seconds
        )


COMPILE_RUNS = {
    "disk_dissolution": {"case_params.sample.grains": 12},
    "oedometer_acid": {"case_params.sample.grains": 20},
    "pressure_solution_two_grains": {},
    "pressure_solution_multigrain": {},
    "discretisation": {
        "case_params.overlap_vertices": [10],
        "case_params.sample_vertices": [20],
        "case_params.sample.grains": 12,
    },
}
"""The smallest run of each built-in case: one iteration of each calls every numba kernel."""


def _announce_compilation() -> None:
    """Say so when the run will first compile the numba kernels (an empty cache)."""
    if not kernels.cached():
        log.info(
            "compiling the numba kernels, once for this installation: 1.5 to 3 min before the "
            "first output ('pfdem compile' does it ahead)"
        )


def compile_kernels() -> float:
    """Compile and cache every numba kernel: one iteration of the smallest run of each
    built-in case (:data:`COMPILE_RUNS`) in a temporary folder. Returns the wall time, s."""
    started = time.perf_counter()
    level = log.level
    log.setLevel(max(level, logging.WARNING))  # the runs' own lines are not the point
    try:
        with tempfile.TemporaryDirectory() as folder:
            for case, changes in COMPILE_RUNS.items():
                print(f"compiling the kernels of {case} (one iteration)", file=sys.stderr)
                config = resolve(case, "quick", changes={**changes, "run.max_iterations": 1})
                run(config, Path(folder) / f"{case}.nc", quiet=True)
    finally:
        log.setLevel(level)
    return time.perf_counter() - started
