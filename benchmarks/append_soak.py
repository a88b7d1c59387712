"""Append soak: run files appended to under a campaign's concurrency while readers open them.

Writers (``--writers``, 2 as a campaign with ``--cores 2``) each write ``--runs`` short run
files in the real layout and through the real append path (``netcdf.create``,
``write_record``, ``write_snapshot``, created as ``pfdem run`` does by ``driver.start``) from a
built 12-grain disk_dissolution state: ``--records`` records each and a snapshot every
``--snapshot-every``. At the same time readers
open the run files, mostly the ones being written: ``pfdem info`` and the gather rule's code
(``analysis.gather.gather``). HDF5 locks a file while it is open, so an append that meets a
reader is refused (``NetCDF: HDF error``) and waits for it; ``--patience 0`` turns that wait
off, as before, to show the failure. Prints one JSON object per line: {"name", "value",
"unit"}; exits 1 if an append failed.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import multiprocessing as mp
import random
import re
import tempfile
import time
from pathlib import Path

from analysis.gather import gather
from pfdem import cli, driver, resolution
from pfdem.cases import disk_dissolution as case
from pfdem.io import netcdf
from pfdem.timing import Clock


def _emit(name: str, value: float, unit: str) -> None:
    print(json.dumps({"name": name, "value": value, "unit": unit}), flush=True)


def _message(err: Exception) -> str:
    """An error's message with the run file's name left out, to count errors by kind."""
    return re.sub(r"\S*w\d+_\d+\.nc'?", "RUN", str(err))[:120]


def _built():
    """A tiny built state (12-grain disk_dissolution) and its config, record and snapshot:
    what every run file of the soak holds."""
    config = resolution.resolve("disk_dissolution", assignments=["case_params.sample.grains=12"])
    state = case.build(config, Clock())
    record = case.record(state)
    return config, state, record, driver.snapshot(case, state, config, record)


def _write(folder: Path, writer: int, args, built, results) -> None:
    netcdf.APPEND_PATIENCE = args.patience
    config, state, record, snapshot = built
    appends = failures = 0
    errors: dict[str, int] = {}
    for n in range(args.runs):
        path = folder / f"w{writer}_{n:05d}.nc"
        try:
            driver.start(case, config, state, path, {})  # as 'pfdem run': under a .part name
            for i in range(1, args.records):
                netcdf.write_record(path, i, record)
                appends += 1
                if i % args.snapshot_every == 0:
                    netcdf.write_snapshot(path, i // args.snapshot_every, snapshot)
                    appends += 1
        except Exception as err:  # counted, and the soak goes on with the next run
            failures += 1
            errors[_message(err)] = errors.get(_message(err), 0) + 1
    results.put(("writer", appends, failures, errors))


def _read(folder: Path, reader: int, done, results) -> None:
    rng = random.Random(reader)
    reads = failures = 0
    errors: dict[str, int] = {}
    while not done.is_set():
        files = sorted(folder.glob("w*.nc"))
        if not files:
            time.sleep(0.01)
            continue
        recent = files[-4:] if rng.random() < 0.7 else files  # mostly runs being written
        try:
            if reader % 2 == 0:  # pfdem info
                with (
                    contextlib.redirect_stdout(io.StringIO()),
                    contextlib.redirect_stderr(io.StringIO()) as err,
                ):
                    if cli.main(["info", str(rng.choice(recent))]) != 0:
                        raise OSError(err.getvalue().strip())
            else:  # the gather rule
                paths = rng.sample(recent, min(3, len(recent)))
                gather(paths, {})
            reads += 1
        except Exception as err:  # a reader meeting a file mid-write: counted, not fatal
            failures += 1
            errors[_message(err)] = errors.get(_message(err), 0) + 1
    results.put(("reader", reads, failures, errors))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--writers", type=int, default=2)
    parser.add_argument("--readers", type=int, default=2, help="half pfdem info, half gather")
    parser.add_argument("--runs", type=int, default=1000, help="run files per writer")
    parser.add_argument("--records", type=int, default=10, help="records per run file")
    parser.add_argument("--snapshot-every", type=int, default=5)
    parser.add_argument(
        "--patience",
        type=float,
        default=netcdf.APPEND_PATIENCE,
        help="seconds an append waits for readers (0: not at all)",
    )
    args = parser.parse_args()
    built = _built()
    context = mp.get_context("fork")
    results, done = context.Queue(), context.Event()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        started = time.perf_counter()
        writers = [
            context.Process(target=_write, args=(folder, w, args, built, results))
            for w in range(args.writers)
        ]
        readers = [
            context.Process(target=_read, args=(folder, r, done, results))
            for r in range(args.readers)
        ]
        for p in writers + readers:
            p.start()
        for p in writers:
            p.join()
        seconds = time.perf_counter() - started
        done.set()
        totals = {"writer": [0, 0, {}], "reader": [0, 0, {}]}
        for _ in writers + readers:
            kind, count, failures, errors = results.get()
            totals[kind][0] += count
            totals[kind][1] += failures
            for message, times in errors.items():
                totals[kind][2][message] = totals[kind][2].get(message, 0) + times
        for p in readers:
            p.join()
    _emit("run files written", args.writers * args.runs, "1")
    _emit("appends", totals["writer"][0], "1")
    _emit("runs failed in an append", totals["writer"][1], "1")
    _emit("reads (pfdem info, gather)", totals["reader"][0], "1")
    _emit("reads failed", totals["reader"][1], "1")
    _emit("wall time", round(seconds, 1), "s")
    for kind, (_, _, errors) in totals.items():
        for message, times in errors.items():
            _emit(f"{kind} error: {message}", times, "1")
    return 1 if totals["writer"][1] else 0


if __name__ == "__main__":
    raise SystemExit(main())
