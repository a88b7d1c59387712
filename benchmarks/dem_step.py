"""DEM speed: grain-steps per second of a packed oedometer sample (300 grains by default).

The threads are numba's (``NUMBA_NUM_THREADS``, default all cores; samples under
``pfdem.dem.engine.PARALLEL_GRAINS`` run on one); the states are the same bit for bit for any
number. Prints one JSON object per line: {"name", "value", "unit"}, first the threading layer
numba loaded and the median cost of launching one 2 000-element ``prange`` on it. The packed
sample is generated once per run of this script (in memory) and reused for both grain types;
``--case`` adds the wall time of one full disk_dissolution run (300 grains, 15 %, 0.5 %
steps to 60 %).
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numba
import numpy as np
from numba import njit, prange

from pfdem import dem
from pfdem.config import DEMParams, MaterialParams, SampleParams
from pfdem.dem import sample
from pfdem.geometry import polygon
from pfdem.state import Contacts, Packing


def _emit(name: str, value: float, unit: str) -> None:
    print(json.dumps({"name": name, "value": value, "unit": unit}), flush=True)


def _rate(stage: dem.Stage, material: MaterialParams, params: DEMParams, n_steps: int) -> float:
    """Best of three timed runs (the least disturbed by other work on the machine)."""
    dem.run(stage.packing, material, params, 10)  # compile, warm
    best = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        dem.run(stage.packing, material, params, n_steps)
        best = min(best, time.perf_counter() - t0)
    return stage.grains.count * n_steps / best


@njit(parallel=True)
def _bump(values):
    for k in prange(values.shape[0]):
        values[k] += 1.0


def _launch_cost(launches: int = 2000) -> float:
    """Median wall time of one parallel launch over 2 000 elements, s: the fixed cost every
    parallel stage of a DEM step pays (three per step)."""
    values = np.zeros(2000)
    _bump(values)  # compile, start the threads
    times = np.empty(launches)
    for k in range(launches):
        t0 = time.perf_counter()
        _bump(values)
        times[k] = time.perf_counter() - t0
    return float(np.median(times))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--steps", type=int, default=20000, help="timed steps per grain type")
    parser.add_argument("--case", action="store_true", help="also time disk_dissolution")
    parser.add_argument("--grains", type=int, default=300, help="grains of the sample")
    args = parser.parse_args()
    n = args.grains
    _emit("dem_threads", numba.get_num_threads(), "threads")
    cost = _launch_cost()
    _emit("threading_layer", numba.threading_layer(), "numba layer")
    _emit("prange_launch_2000", cost * 1e6, "µs")
    material, params = MaterialParams(), DEMParams()
    t0 = time.perf_counter()
    dem.run(_tiny(), material, params, 2)
    _emit("dem_compile_time", time.perf_counter() - t0, "s")
    t0 = time.perf_counter()
    packed = sample.generate(
        material,
        params,
        np.random.default_rng(0),
        SampleParams(grains=n, dissolvable_fraction=0.15),
        discretise=False,
    )
    _emit(f"dem_sample_generation_{n}_disks", time.perf_counter() - t0, "s")
    first = packed.stages[0]
    _emit(f"dem_disks_{n}", _rate(first, material, params, args.steps), "grain-steps/s")
    g = first.grains
    phase = np.random.default_rng(1).uniform(0.0, 2 * np.pi / 80, g.count)
    outline = polygon.disk(g.radius, 80, phase) + g.position[:, None, :]
    poly = dem.polygons(outline, g.density, g.kind)
    settled = dem.run(Packing(poly, first.walls, Contacts.empty()), material, params, 2000)
    _emit(f"dem_80gons_{n}", _rate(settled, material, params, args.steps), "grain-steps/s")
    if args.case:
        from pfdem.cases import disk_dissolution
        from pfdem.config import Config, RunParams

        config = Config(
            case="disk_dissolution",
            case_params=disk_dissolution.Params(),
            run=RunParams(max_iterations=10000),
        )
        t0 = time.perf_counter()
        state = disk_dissolution.build(config)
        while not disk_dissolution.done(state, config):
            state = disk_dissolution.step(state, config)
        _emit("disk_dissolution_300_run", time.perf_counter() - t0, "s")


def _tiny():
    grains = dem.disks(np.array([[0.0, 0.0]]), np.array([1e-3]), 1.0, np.array([0]))
    walls = dem.oedometer(-2e-3, 2e-3, -2e-3, 2e-3, 0.0)
    return Packing(grains, walls, Contacts.empty())


if __name__ == "__main__":
    main()
