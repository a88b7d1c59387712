"""How the kernels are compiled: numba's options, shared by every kernel module.

numpy's error model: a division by zero gives inf/NaN (caught by the finiteness check of
:func:`~pfdem.dem.kernels.step.advance`) instead of a test before every division. Every kernel
is cached on disk (``cache=True``); ``inlined`` ones are inlined into their callers by numba,
``parallel`` ones are the small stages whose only parallel loop is over chunks.
"""

from __future__ import annotations

from numba import njit

compiled = njit(cache=True, error_model="numpy")
inlined = njit(cache=True, error_model="numpy", inline="always")
parallel = njit(cache=True, error_model="numpy", parallel=True)
