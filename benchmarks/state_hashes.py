"""One hash per small run of every case: a check that a change kept the numbers bit for bit.

Each run (tiny configs of the quick profiles) is built and iterated in memory to its end, as
``pfdem run`` would; its hash (SHA-256, first 16 hex digits) covers every record (wall-clock
timings left out), every snapshot and the final state tree (every array's dtype, shape and
bytes, every scalar). A change that keeps the algorithms keeps every hash; one that changes
an order of operations changes the hashes of the runs it touches. One JSON object per line,
{"name", "value", "unit"}; the runs are serial (under the DEM's and the phase field's
parallel thresholds), so the hashes do not depend on the number of threads.

    python benchmarks/state_hashes.py            # every run
    python benchmarks/state_hashes.py --runs acid_squares disk_dissolution
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import sys
import time
import warnings

import numpy as np

ACID = [
    "case_params.sample.grains=24",
    "case_params.size_step=0.03",
    "run.max_iterations=3",
    "dem.max_steps=6000",
]
STUDY = [
    "case_params.study=sample",
    "case_params.sample.grains=12",
    "case_params.sample_vertices=[10, 40]",
    "case_params.polygon_steps=300",
    "case_params.trace_every=150",
    "dem.friction_grain_grain=0.0",
]
RUNS = {  # name: (case, profile, assignments)
    "acid_squares": ("oedometer_acid", "quick", ACID),
    "acid_disks": ("oedometer_acid", "quick", [*ACID, "case_params.sample.dissolvable_shape=disk"]),
    "acid_squares_exact_disks": (
        "oedometer_acid",
        "quick",
        [*ACID, "case_params.sample.undissolvable_shape=disk"],
    ),
    "acid_control": ("oedometer_acid", "quick", [*ACID, "case_params.dissolve=false"]),
    "disk_dissolution": (
        "disk_dissolution",
        None,
        [
            "case_params.sample.grains=12",
            "case_params.radius_step=0.05",
            "case_params.target_dissolved=0.3",
        ],
    ),
    "ps_two_grains": ("pressure_solution_two_grains", "quick", ["run.max_iterations=3"]),
    "ps_multigrain": ("pressure_solution_multigrain", "quick", ["run.max_iterations=3"]),
    "discretisation_sample": ("discretisation", None, STUDY),
    "discretisation_overlap": (
        "discretisation",
        None,
        [
            "case_params.overlap_vertices=[10, 20]",
            "case_params.overlaps=[0.1, 0.2]",
            "case_params.rotations=20",
        ],
    ),
}


def _feed(digest, value) -> None:
    """Hash a state tree: frozen dataclasses field by field, arrays by dtype, shape and bytes,
    mappings by sorted key, sequences in order, scalars by their repr."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        digest.update(type(value).__name__.encode())
        for field in dataclasses.fields(value):
            digest.update(field.name.encode())
            _feed(digest, getattr(value, field.name))
    elif isinstance(value, np.ndarray):
        a = np.ascontiguousarray(value)
        digest.update(f"{a.dtype.str}{a.shape}".encode())
        digest.update(a.tobytes())
    elif isinstance(value, dict):
        for key in sorted(value):
            digest.update(str(key).encode())
            _feed(digest, value[key])
    elif isinstance(value, (list, tuple)):
        digest.update(f"{type(value).__name__}{len(value)}".encode())
        for item in value:
            _feed(digest, item)
    else:
        digest.update(repr(value).encode())


def run_hash(name: str) -> tuple[str, int]:
    """(hash, iterations) of run ``name`` of :data:`RUNS`."""
    from pfdem import cases, resolution

    case_name, profile, assignments = RUNS[name]
    config = resolution.resolve(case_name, profile, assignments)
    case = cases.get(case_name)
    digest = hashlib.sha256()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # small samples may hit a step cap
        state = case.build(config)
        while True:
            record = {k: v for k, v in case.record(state).items() if not k.startswith("wall_time")}
            _feed(digest, record)
            if state.iteration % config.run.snapshot_every == 0:
                _feed(digest, case.snapshot(state))
            if state.iteration >= config.run.max_iterations or case.done(state, config):
                break
            state = case.step(state, config)
    _feed(digest, state)
    return digest.hexdigest()[:16], int(state.iteration)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", nargs="+", choices=list(RUNS), default=list(RUNS))
    args = parser.parse_args()
    for name in args.runs:
        t0 = time.perf_counter()
        value, iterations = run_hash(name)
        print(json.dumps({"name": name, "value": value, "unit": "sha256[:16]"}), flush=True)
        print(f"{name}: {iterations} iterations, {time.perf_counter() - t0:.1f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
