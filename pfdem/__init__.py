"""pfdem: the Phase-Field Discrete Element Method for chemo-mechanical coupling in 2D grains.

The public API (:mod:`pfdem.api`) is reachable from here, loaded on first use::

    import pfdem
    config = pfdem.defaults("oedometer_acid", "quick")
    run = pfdem.run(config, "acid.nc")
"""

import importlib
import os
import sys

from pfdem.version import __version__ as __version__

# numba's threading layer, chosen at the first parallel launch: OpenMP, then workqueue, TBB
# last (numba's own order puts TBB first wherever libtbb is installed, and a 2 000-element
# prange launch then costs 93–496 µs against about 5 µs with OpenMP). Set in the environment,
# before the DEM or the phase field compiles or launches anything, so that numba's config
# reloads keep it and subprocesses inherit it; an order the user set is kept.
_LAYERS = os.environ.setdefault("NUMBA_THREADING_LAYER_PRIORITY", "omp workqueue tbb")
if "numba" in sys.modules:  # imported before pfdem: its config has read the environment
    sys.modules["numba"].config.THREADING_LAYER_PRIORITY = _LAYERS.split()

__all__ = [  # the names of pfdem.api
    "Case",
    "Config",
    "ConfigError",
    "Packing",
    "SampleParams",
    "Sample",
    "Stage",
    "case",
    "defaults",
    "dumps",
    "load_config",
    "measure",
    "open_run",
    "open_runs",
    "relax",
    "resume",
    "run",
    "sample",
]


def __getattr__(name: str):
    if name in __all__:
        return getattr(importlib.import_module("pfdem.api"), name)
    raise AttributeError(f"module 'pfdem' has no attribute {name!r}")
