"""Cost and convergence against sample size: disk_dissolution and oedometer_acid (15 % squares).

For each case and grain count, one subprocess builds the default sample (seed 0) and runs a
few iterations, and reports the build time, DEM steps per relaxation and their length in
wave-crossing times of the box (:func:`pfdem.dem.engine.crossing_time`), DEM / phase-field /
coupling seconds per iteration, the DEM's grain-steps per second, peak memory and the
fraction of converged relaxations (the build's included); then the fitted exponent in N of
each cost, of the steps, crossings and grain-step rate: the DEM's exponent is 1 + that of
the steps − that of the rate. One JSON object per line; ``--threads`` sets numba's threads
(default ``NUMBA_NUM_THREADS`` or all cores).

    python benchmarks/scale.py                # 300, 1000, 3000, 10000 grains
    python benchmarks/scale.py --grains 300 1000 --iterations 3 --cases disk_dissolution
    python benchmarks/scale.py --threads 1    # one core
    python benchmarks/scale.py --cases oedometer_acid \
        --set case_params.sample.undissolvable_shape=disk   # exact undissolvable disks
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time
import warnings

import numpy as np

CASES = ("disk_dissolution", "oedometer_acid")


def emit(name: str, value: float, unit: str) -> None:
    print(json.dumps({"name": name, "value": value, "unit": unit}), flush=True)


def measure(case_name: str, grains: int, iterations: int, sets: list[str]) -> dict:
    """Build and iterate one run in this process; the figures of one size (``sets``: more
    ``SECTION.KEY=VALUE`` assignments of its config)."""
    from pfdem import cases, resolution
    from pfdem.dem.engine import crossing_time
    from pfdem.timing import Clock

    config = resolution.resolve(case_name, None, [f"case_params.sample.grains={grains}", *sets])
    case = cases.get(case_name)
    warnings.simplefilter("ignore", RuntimeWarning)
    t0 = time.perf_counter()
    state = case.build(config)
    build = time.perf_counter() - t0
    records = [case.record(state)]
    crossings = []  # wave-crossing times of the box per relaxation
    for _ in range(iterations):
        clock = Clock()
        state = case.step(state, config, clock)
        records.append(case.record(state) | clock.record())
        crossing = crossing_time(state.grains, state.walls, config.material)
        crossings.append(records[-1]["dem_steps"] * records[-1]["dt_dem"] / crossing)
    steps = [r["dem_steps"] for r in records[1:]]
    converged = [r["converged"] for r in records]
    out = {
        "build": build,
        "steps": float(np.mean(steps)),
        "crossings": float(np.mean(crossings)),
        "dem": float(np.mean([r["wall_time_dem"] for r in records[1:]])),
        "rate": float(grains * np.sum(steps) / np.sum([r["wall_time_dem"] for r in records[1:]])),
        "pf": float(np.mean([r["wall_time_pf"] for r in records[1:]])),
        "coupling": float(np.mean([r["wall_time_coupling"] for r in records[1:]])),
        "converged": float(np.mean(converged)),
        "unbalanced": float(max(r["unbalanced_force"] for r in records)),
        "k0": [round(float(r["k0"]), 4) for r in records],
        "memory": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
    }
    return out


UNITS = {
    "build": "s",
    "steps": "steps",
    "crossings": "1",
    "dem": "s",
    "pf": "s",
    "coupling": "s",
    "rate": "grain-steps/s",
    "converged": "1",
    "unbalanced": "1",
    "memory": "MiB",
}
FITTED = ("dem", "pf", "coupling", "build", "steps", "crossings", "rate")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grains", type=int, nargs="+", default=[300, 1000, 3000, 10000])
    ap.add_argument("--iterations", type=int, default=2)
    ap.add_argument("--cases", nargs="+", choices=CASES, default=list(CASES))
    ap.add_argument("--threads", type=int, help="numba threads of every run")
    ap.add_argument(
        "--set",
        nargs="*",
        default=[],
        metavar="SECTION.KEY=VALUE",
        help="config assignments of every run",
    )
    ap.add_argument("--one", nargs=2, metavar=("CASE", "GRAINS"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.one:
        print(json.dumps(measure(args.one[0], int(args.one[1]), args.iterations, args.set)))
        return
    env = dict(os.environ)
    if args.threads is not None:
        env["NUMBA_NUM_THREADS"] = str(args.threads)
    emit("threads", int(env.get("NUMBA_NUM_THREADS", os.cpu_count() or 1)), "1")
    # a tiny run first fills the compiled-code cache, so no size pays for compiling
    sets = ["--set", *args.set] if args.set else []
    subprocess.run(
        [sys.executable, __file__, "--one", args.cases[0], "12", "--iterations", "1", *sets],
        capture_output=True,
        check=False,
        env=env,
    )
    for case_name in args.cases:
        sizes, costs = [], {k: [] for k in FITTED}
        for n in args.grains:
            done = subprocess.run(
                [
                    sys.executable,
                    __file__,
                    "--one",
                    case_name,
                    str(n),
                    "--iterations",
                    str(args.iterations),
                    *sets,
                ],
                capture_output=True,
                text=True,
                check=False,
                env=env,
            )
            if done.returncode != 0:
                emit(f"{case_name}/{n}/error", float(done.returncode), done.stderr[-300:])
                continue
            fig = json.loads(done.stdout.strip().splitlines()[-1])
            for key, unit in UNITS.items():
                emit(f"{case_name}/{n}/{key}", fig[key], unit)
            emit(f"{case_name}/{n}/k0", fig["k0"], "1 per record")
            sizes.append(n)
            for key in costs:
                costs[key].append(fig[key])
        if len(sizes) >= 2:
            for key, values in costs.items():
                v = np.asarray(values)
                if np.all(v > 0):
                    slope = np.polyfit(np.log(sizes), np.log(v), 1)[0]
                    emit(f"{case_name}/exponent/{key}", round(float(slope), 2), "1 (∝ N^x)")


if __name__ == "__main__":
    main()
