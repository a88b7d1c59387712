"""The ``pfdem`` command: run, resume, defaults, info, export, compile.

``pfdem run CONFIG -o RUN.nc`` reads one resolved config file, builds the case, and iterates,
writing one record per iteration to ``RUN.nc``, a snapshot every ``run.snapshot_every``
iterations and a checkpoint ``RUN.ckpt.npz`` every ``run.checkpoint_every`` iterations.
``pfdem resume RUN.nc`` continues from that checkpoint with the config stored in the run file.
``pfdem export RUN.nc --vtk DIR`` writes the snapshots as a ParaView series
(:mod:`pfdem.io.vtk`). ``pfdem compile`` fills numba's cache of the compiled kernels, which
the first run of an installation would otherwise fill (1.5 to 3 min).
The runs themselves are :mod:`pfdem.driver`'s, the configs :mod:`pfdem.resolution`'s; this
module reads the arguments, sets up logging and turns an error into one line.
"""

from __future__ import annotations

import argparse
import logging
import os
import shlex
import sys
import time
from pathlib import Path

import numba
import numpy as np

from pfdem import cases, driver
from pfdem import config as cfg
from pfdem.io import netcdf, vtk
from pfdem.resolution import load_config, resolve
from pfdem.version import __version__

log = logging.getLogger("pfdem")


def cmd_run(args) -> int:
    output, started = Path(args.output), time.time()
    try:
        config = _run_config(args)
        progress = _progress_options(args)
        if args.resume and driver.resumable(config, output, replace=args.force):
            driver.resume(output, **progress)
        else:
            driver.run(config, output, force=args.force, mkdir=args.mkdir, **progress)
    except KeyboardInterrupt:
        ckpt = driver.checkpoint_path(output)
        if ckpt.exists() and ckpt.stat().st_mtime >= started:
            command = shlex.join(["pfdem", "resume", str(output)])
            raise KeyboardInterrupt(f"continue with {command}") from None
        again = shlex.join(["pfdem", *_run_words(args)])
        raise KeyboardInterrupt(f"before the first checkpoint; start again with {again}") from None
    return 0


def _run_config(args) -> cfg.Config:
    """The config of ``pfdem run``: read from its file (a relative sample file from the file's
    folder), or resolved like ``pfdem defaults`` prints it (from the current directory), and
    written to ``--save-config``."""
    if (args.config is None) == (args.case is None):
        raise cfg.ConfigError("give a config file or --case CASE (one of the two)")
    if args.case is None:
        if args.profile or args.set or args.save_config:
            raise cfg.ConfigError(
                "--profile, --set and --save-config go with --case, not with a config file"
            )
        path = Path(args.config)
        if not path.is_file():
            raise cfg.ConfigError(f"no config file at {path}")
        return cfg.with_sample_file_from(load_config(path.read_text()), path.parent)
    config = cfg.with_sample_file_from(resolve(args.case, args.profile, args.set or ()), ".")
    if args.save_config:
        Path(args.save_config).write_text(cfg.dumps(config, commented=True))
    return config


def _run_words(args) -> list[str]:
    """The arguments of this ``pfdem run``, to start it again (its options already checked
    by :func:`_run_config`)."""
    source = [args.config] if args.case is None else ["--case", args.case]
    source += ["--profile", args.profile] * bool(args.profile)
    for assignment in args.set or ():
        source += ["--set", assignment]
    source += ["--save-config", args.save_config] * bool(args.save_config)
    return [
        "run",
        *source,
        "-o",
        args.output,
        *["--force"] * args.force,
        *["--resume"] * args.resume,
    ]


def cmd_resume(args) -> int:
    run_path = Path(args.run)
    try:
        driver.resume(run_path, **_progress_options(args))
    except KeyboardInterrupt:
        raise KeyboardInterrupt(
            f"continue with {shlex.join(['pfdem', 'resume', str(run_path)])}"
        ) from None
    return 0


def cmd_compile(args) -> int:
    seconds = driver.compile_kernels()
    print(f"numba kernels compiled and cached in {driver.duration(seconds)}")
    return 0


def _progress_options(args) -> dict:
    """The progress options of ``run`` and ``resume`` as the driver's keywords."""
    return {"quiet": args.quiet, "log_every": args.log_every, "log_seconds": args.log_seconds}


def cmd_defaults(args) -> int:
    if args.list:
        for name, module in sorted(cases.available().items()):
            doc = (cases.get(name).__doc__ or "").strip().splitlines()
            sys.stdout.write(f"{name:<30} {doc[0] if doc else module}\n")
        return 0
    if args.case is None:
        raise cfg.ConfigError("name a case (pfdem defaults --list shows them)")
    config = resolve(args.case, args.profile, args.set or ())
    sys.stdout.write(cfg.dumps(config, commented=True))
    return 0


def _preparation(run, config: cfg.Config) -> list[str]:
    """The sample's preparation and what it left (the iteration-0 record), if it has one."""
    params = config.case_params
    sample = getattr(params, "sample", None)
    if not isinstance(sample, cfg.SampleParams):
        return []
    first = {
        n: float(run[n][0]) for n in ("k0", "compacity", "coordination") if n in run and run[n].size
    }
    built = ", ".join(f"{n} {v:.4g}" for n, v in first.items())
    control = "" if getattr(params, "dissolve", True) else "   no-dissolution control"
    return [f"preparation   {sample.preparation} (initial {built}){control}"]


def cmd_info(args) -> int:
    with netcdf.inspect_run(args.run) as run:
        print("\n".join(_info(run, Path(args.run))))
    return 0


def _info(run, path: Path) -> list[str]:
    """The lines of ``pfdem info`` for a lazily opened run file: only single records and the
    iteration-long series are read, after checking their length against the stored config."""
    config = load_config(str(run.attrs["config"]))
    records = run.sizes.get("iteration", 0)
    if records > config.run.max_iterations + 1:
        raise ValueError(
            f"{path} declares {records} records but its config allows at most "
            f"{config.run.max_iterations + 1}: not a run file pfdem wrote"
        )
    lines = [
        f"run file      {path}",
        f"case          {run.attrs.get('case')}   seed {run.attrs.get('seed')}   "
        f"pfdem {run.attrs.get('pfdem_version')}   created {run.attrs.get('created')}",
        f"grains        {run.sizes.get('grain', 0)}",
        f"iterations    {records} recorded   snapshots {run.sizes.get('snapshot', 0)}",
    ]
    ckpt = driver.checkpoint_path(path)
    lines.append(f"checkpoint    {ckpt if ckpt.exists() else 'none'}")
    lines += _preparation(run, config)
    if "converged" in run:
        bad = np.flatnonzero(np.asarray(run["converged"]) == 0)
        where = f"; not converged at iterations {bad.tolist()}" if bad.size else ""
        lines.append(
            f"relaxations   {records - bad.size} of {records} "
            f"converged (iteration 0: the sample build){where}"
        )
    if "unbalanced_force" in run and run["unbalanced_force"].size:
        lines.append(
            f"force balance largest unbalanced force {float(run['unbalanced_force'].max()):.2e}"
            " of a relaxation (mean net force / mean contact force)"
        )
    lines.append("last record:")
    for name, da in run.data_vars.items():
        if da.dims == ("iteration",) and da.size:
            value = np.asarray(da[-1])
            lines.append(
                f"  {name:<26} {value:.6g} {da.attrs.get('units', '')}   "
                f"{da.attrs.get('long_name', '')}"
            )
    return lines


def cmd_export(args) -> int:
    pvd = vtk.export(args.run, args.vtk)
    print(f"wrote {pvd} (open it in ParaView)")
    return 0


THREADS_HELP = (
    "threads of the DEM (default NUMBA_NUM_THREADS or all cores); the results are the same "
    "for any number"
)


def _set_threads(count: int | None) -> None:
    if count is None:
        return
    available = numba.config.NUMBA_NUM_THREADS
    if not 1 <= count <= available:
        raise cfg.ConfigError(
            f"--threads {count}: choose 1 to {available} (NUMBA_NUM_THREADS or the cores)"
        )
    numba.set_num_threads(count)


LOG_LEVELS = ("debug", "info", "warning", "error")

PROGRESS_HELP = (
    "On a terminal a progress bar shows the run; when stderr is not a terminal (a batch job, "
    "nohup, a redirected log) or with --quiet, a log line every --log-every iterations or "
    "--log-seconds seconds, whichever comes first, gives the iteration, the dissolved fraction "
    "or strain, k0, the DEM steps to equilibrium, whether the relaxation converged, how many "
    "did not, and the estimated time left. The sample build logs its loadings, a DEM "
    "relaxation still running after a minute logs its steps and k0 every minute, and a last "
    "line sums up the run."
)


def _positive(kind):
    def read(text: str):
        value = kind(text)
        if not value > 0:
            raise argparse.ArgumentTypeError(f"must be positive, got {text}")
        return value

    return read


def _running_options() -> argparse.ArgumentParser:
    """The options of the commands that iterate a run (run, resume)."""
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument(
        "-q",
        "--quiet",
        action="store_true",
        help="no progress bar: progress as log lines, as when stderr is not a terminal",
    )
    common.add_argument("--threads", type=int, help=THREADS_HELP)
    common.add_argument(
        "--log-level",
        choices=LOG_LEVELS,
        default="info",
        help="least important messages shown (default info; warning hides the progress lines)",
    )
    common.add_argument(
        "--log-every",
        type=_positive(int),
        default=driver.LOG_EVERY,
        metavar="N",
        help="without a progress bar, log the progress every N iterations or S seconds "
        "(--log-seconds), whichever comes first (default 10)",
    )
    common.add_argument(
        "--log-seconds",
        type=_positive(float),
        default=driver.LOG_SECONDS,
        metavar="S",
        help="see --log-every (default 60)",
    )
    return common


def parser() -> argparse.ArgumentParser:
    top = argparse.ArgumentParser(
        prog="pfdem",
        description="Phase-Field Discrete Element Method runs.",
    )
    top.add_argument("--version", action="version", version=f"pfdem {__version__}")
    top.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    sub = top.add_subparsers(dest="command", required=True)
    running = _running_options()

    run = sub.add_parser(
        "run",
        parents=[running],
        help="run a case from a config file",
        description=f"Run one case from a resolved YAML config file. {PROGRESS_HELP}",
    )
    run.add_argument("config", nargs="?", help="YAML config (see 'pfdem defaults CASE')")
    run.add_argument(
        "--case",
        choices=sorted(cases.available()),
        help="instead of a config file, the config 'pfdem defaults CASE' prints with the same "
        "--profile and --set, resolved in this process",
    )
    run.add_argument("--profile", help="with --case: as in 'pfdem defaults'")
    run.add_argument(
        "--set",
        action="append",
        metavar="SECTION.KEY=VALUE",
        help="with --case: as in 'pfdem defaults'",
    )
    run.add_argument(
        "--save-config",
        metavar="FILE",
        help="with --case: write the resolved config to FILE (as 'pfdem defaults' prints it)",
    )
    run.add_argument("-o", "--output", required=True, help="run file to write (netCDF4)")
    run.add_argument(
        "--force",
        action="store_true",
        help="overwrite an existing run file; with --resume, replace a run of another config "
        "instead of refusing it",
    )
    run.add_argument(
        "--mkdir",
        action="store_true",
        help="create the run file's folder if it does not exist (else that is an error)",
    )
    run.add_argument(
        "--resume",
        action="store_true",
        help="if the run file holds a checkpointed run of this config, continue it (a finished "
        "run is left as it is); a run of another config is refused, or replaced with --force "
        "(the campaigns' mode)",
    )
    run.set_defaults(func=cmd_run)

    resume = sub.add_parser(
        "resume",
        parents=[running],
        help="continue a run from its checkpoint",
        description="Continue a run from RUN.ckpt.npz beside RUN.nc (a finished run is said "
        f"to be finished). {PROGRESS_HELP}",
    )
    resume.add_argument("run", help="run file written by 'pfdem run'")
    resume.set_defaults(func=cmd_resume)

    defaults = sub.add_parser(
        "defaults",
        help="print the commented default config of a case",
        description="Print a complete, commented YAML config that 'pfdem run' accepts unchanged.",
    )
    defaults.add_argument("case", nargs="?", choices=sorted(cases.available()), help="case name")
    defaults.add_argument(
        "--list", action="store_true", help="list every case (built-in and installed) and stop"
    )
    defaults.add_argument(
        "--profile",
        help="start from a named profile of the case: quick (laptop size, seconds to minutes) "
        "or paper (the paper's sizes); every built-in case has both",
    )
    defaults.add_argument(
        "--set",
        action="append",
        metavar="SECTION.KEY=VALUE",
        help="override one parameter (repeatable), e.g. --set run.seed=3",
    )
    defaults.set_defaults(func=cmd_defaults)

    info = sub.add_parser(
        "info", help="summarise a run file", description="Print a summary of a run file."
    )
    info.add_argument("run", help="run file")
    info.set_defaults(func=cmd_info)

    export = sub.add_parser(
        "export",
        help="write a run file's snapshots for ParaView",
        description="Write the snapshots of a run file as a .pvd time series of .vtu files "
        "(grains, contacts, walls, phase fields) into a folder.",
    )
    export.add_argument("run", help="run file")
    export.add_argument("--vtk", required=True, metavar="DIR", help="folder to write into")
    export.set_defaults(func=cmd_export)

    compile_ = sub.add_parser(
        "compile",
        help="compile the numba kernels into their cache ahead of the first run",
        description="Compile and cache the numba kernels (one iteration of each built-in "
        "case, at its smallest, in a temporary folder), so that no later run waits for them; "
        "1.5 to 3 min, once per installation.",
    )
    compile_.set_defaults(func=cmd_compile)
    return top


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    logging.basicConfig(format="%(asctime)s %(levelname)s %(message)s", datefmt="%Y-%m-%d %H:%M:%S")
    log.setLevel(getattr(args, "log_level", "info").upper())
    try:
        _set_threads(getattr(args, "threads", None))
        return args.func(args)
    except BrokenPipeError:  # the reader went away (pfdem info RUN | head): not an error
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except (cfg.ConfigError, FileNotFoundError, ValueError, OSError) as err:
        if args.debug:
            raise
        print(f"pfdem: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as stop:
        print(f"pfdem: interrupted{'; ' + stop.args[0] if stop.args else ''}", file=sys.stderr)
        return 130
