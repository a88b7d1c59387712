"""numba's threading layer: pfdem puts OpenMP and workqueue before TBB, whose parallel-loop
launch costs tens to hundreds of microseconds against a few for OpenMP."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import numba
import numpy as np

from pfdem import dem
from pfdem.config import DEMParams, MaterialParams
from pfdem.state import Contacts, Packing


def test_a_parallel_dem_call_runs_on_a_threading_layer_other_than_tbb():
    """After a DEM stage (its kernels are parallel loops) the layer numba loaded is not TBB,
    and the order pfdem sets is in numba's config."""
    grains = dem.disks(np.array([[0.0, 0.0]]), np.array([1e-3]), 1.0, np.array([0]))
    walls = dem.oedometer(-2e-3, 2e-3, -2e-3, 2e-3, 0.0)
    dem.run(Packing(grains, walls, Contacts.empty()), MaterialParams(), DEMParams(), 2)
    assert numba.threading_layer() in ("omp", "workqueue")
    assert numba.config.THREADING_LAYER_PRIORITY[-1] == "tbb"


def test_the_order_holds_when_numba_is_imported_before_pfdem():
    """A script that imports numba first (its config already read from the environment)
    still gets OpenMP or workqueue at its first parallel launch once it imports pfdem."""
    script = textwrap.dedent("""
        import numba
        import numpy as np
        import pfdem  # noqa: F401

        @numba.njit(parallel=True)
        def bump(a):
            for k in numba.prange(a.shape[0]):
                a[k] += 1.0

        bump(np.zeros(2000))
        print(numba.threading_layer(), " ".join(numba.config.THREADING_LAYER_PRIORITY))
    """)
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_THREADING")}
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, env=env, check=True
    )
    layer, order = done.stdout.split(maxsplit=1)
    assert layer in ("omp", "workqueue")
    assert order.split() == ["omp", "workqueue", "tbb"]
