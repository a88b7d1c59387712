"""A run's numbers do not depend on the machine: its BLAS's kernels and threads, or numpy's
AVX-512 loops.

numpy and scipy hand dot products to OpenBLAS, which picks its kernels by CPU type at load
time and splits long products over threads; either changes the last bits of a result. pfdem
keeps BLAS out of every number a run computes, so a run is the same with OpenBLAS's
Sandy Bridge kernels, with this machine's, and on one BLAS thread (``OPENBLAS_CORETYPE`` and
``OPENBLAS_NUM_THREADS`` choose them; another BLAS ignores them and the runs agree anyway).
numpy's arctan2, arccos and exp run AVX-512 loops where the CPU has them, whose
last bits differ from the C library's: a run takes those functions from
:mod:`pfdem.geometry.libm`, so it is the same with numpy's AVX-512 loops turned off
(``NPY_DISABLE_CPU_FEATURES``), as on a CPU without them.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from numpy._core._multiarray_umath import __cpu_features__

from pfdem.geometry import libm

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


@pytest.mark.skipif(not __cpu_features__.get("AVX512F"), reason="this CPU has no AVX-512")
def test_runs_are_the_same_with_and_without_numpys_avx512_loops():
    assert _hashes() == _hashes(NPY_DISABLE_CPU_FEATURES="X86_V4,AVX512_ICL")


def test_the_elementary_functions_are_the_c_librarys_to_the_last_bit():
    """Arguments where numpy's AVX-512 loops and the C library differ on an AMD EPYC; the
    ufuncs broadcast like numpy's."""
    import math

    x = np.random.default_rng(0).uniform(-1e-3, 1e-3, (2000, 2))
    angle = np.arctan2(x[:, 1], x[:, 0])
    pairs = (
        (libm.arctan2(x[:, 1], x[:, 0]), [math.atan2(b, a) for a, b in x]),
        (libm.arccos(angle / 4), [math.acos(a / 4) for a in angle]),
        (libm.exp(-1e4 * x[:, 0]), [math.exp(-1e4 * a) for a in x[:, 0]]),
    )
    for ours, c_library in pairs:
        assert ours.tobytes() == np.array(c_library).tobytes()
    assert libm.exp(np.zeros((3, 1))).shape == (3, 1) and libm.arctan2(1, [1.0, -1.0]).shape == (2,)
