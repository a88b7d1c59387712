"""PFDEM acid oedometer speed: wall time per iteration at paper size, split by part.

Builds the paper's sample (300 grains, 15 % dissolvable squares, 80 vertices; Table 1), then
times ``--iterations`` PFDEM iterations of the oedometer_acid case and prints one JSON object
per line: {"name", "value", "unit"}: the build time, the mean wall time per iteration and
its DEM / phase-field / coupling parts, the DEM steps per iteration, the projected time of a
whole run to 60 % dissolved, and k0 before and after.
"""

from __future__ import annotations

import argparse
import json
import time
import warnings

import numpy as np

from pfdem import resolution
from pfdem.cases import oedometer_acid
from pfdem.timing import Clock


def _emit(name: str, value: float, unit: str) -> None:
    print(json.dumps({"name": name, "value": value, "unit": unit}), flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--iterations", type=int, default=5)
    parser.add_argument("--shape", default="square", choices=["square", "disk"])
    parser.add_argument("--grains", type=int, default=300)
    args = parser.parse_args()
    config = resolution.resolve(
        "oedometer_acid",
        None,
        [
            f"case_params.sample.dissolvable_shape={args.shape}",
            f"case_params.sample.grains={args.grains}",
        ],
    )
    warnings.simplefilter("ignore", RuntimeWarning)
    t0 = time.perf_counter()
    state = oedometer_acid.build(config)
    _emit(f"acid_build_{args.grains}_{args.shape}", time.perf_counter() - t0, "s")
    k0_start = oedometer_acid.record(state)["k0"]
    parts = {"dem": [], "pf": [], "coupling": [], "total": [], "steps": [], "dissolved": []}
    for _ in range(args.iterations):
        t0 = time.perf_counter()
        clock = Clock()
        state = oedometer_acid.step(state, config, clock)
        rec = oedometer_acid.record(state) | clock.record()
        parts["total"].append(time.perf_counter() - t0)
        parts["dem"].append(rec["wall_time_dem"])
        parts["pf"].append(rec["wall_time_pf"])
        parts["coupling"].append(rec["wall_time_coupling"])
        parts["steps"].append(rec["dem_steps"])
        parts["dissolved"].append(rec["dissolved_fraction"])
    tag = f"{args.grains}_{args.shape}"
    for part in ("total", "dem", "pf", "coupling"):
        _emit(f"acid_iteration_{part}_{tag}", float(np.mean(parts[part])), "s")
    _emit(f"acid_dem_steps_per_iteration_{tag}", float(np.mean(parts["steps"])), "1")
    per_iteration = parts["dissolved"][-1] / args.iterations
    iterations = config.case_params.target_dissolved / per_iteration
    _emit(f"acid_iterations_to_60pc_{tag}", float(iterations), "1")
    _emit(f"acid_projected_run_{tag}", float(iterations * np.mean(parts["total"])) / 60.0, "min")
    _emit(f"acid_k0_start_{tag}", float(k0_start), "1")
    _emit(f"acid_k0_after_{args.iterations}_{tag}", float(rec["k0"]), "1")


if __name__ == "__main__":
    main()
