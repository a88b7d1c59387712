"""A run's numbers do not depend on the machine's BLAS: its kernels by CPU type, its threads.

numpy and scipy hand dot products to OpenBLAS, which picks its kernels by CPU type at load
time and splits long products over threads; either changes the last bits of a result. pfdem
keeps BLAS out of every number a run computes, so a run is the same with OpenBLAS's
Sandy Bridge kernels, with this machine's, and on one BLAS thread (``OPENBLAS_CORETYPE`` and
``OPENBLAS_NUM_THREADS`` choose them; another BLAS ignores them and the runs agree anyway).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _hashes(**env) -> dict[str, str]:
    """The state hashes of a multigrain pressure-solution run (DEM build with its damping,
    phase field, solute, coupling) and an acid run, computed in a fresh process."""
    done = subprocess.run(
        [sys.executable, "benchmarks/state_hashes.py", "--runs", "ps_multigrain", "acid_disks"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env={**os.environ, **env},
        check=True,
    )
    return {row["name"]: row["value"] for row in map(json.loads, done.stdout.splitlines())}


def test_runs_are_the_same_whatever_the_blas_kernels_and_threads():
    here = _hashes()
    assert here == _hashes(OPENBLAS_CORETYPE="SANDYBRIDGE")
    assert here == _hashes(OPENBLAS_NUM_THREADS="1")
