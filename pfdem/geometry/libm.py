"""arctan2, arccos and exp of float64 arrays by the C library, as numpy ufuncs.

numpy computes these functions with its own AVX-512 loops on a CPU that has AVX-512, and
with the C library's functions on one that has not; the two differ in the last bit for some
arguments (numpy's cos, sin and tanh do not). Through the polygons' polar angles, the η
rebuild and the phase field's diffusion factor, that bit changed the numbers of every run
with a phase field between an AMD EPYC with AVX-512 and a CPU without it
(``docs/campaigns.md``, *Reproducibility*). These ufuncs are compiled by numba, which calls
the C library's functions on every CPU, so a run's numbers are the same on both. Arguments
are cast to float64 and broadcast as numpy's are.
"""

from __future__ import annotations

import math

from numba import vectorize

_UNARY = ["float64(float64)"]
_BINARY = ["float64(float64, float64)"]


@vectorize(_BINARY, cache=True)
def arctan2(y, x):
    """The angle of the point (x, y) in (−π, π], rad."""
    return math.atan2(y, x)


@vectorize(_UNARY, cache=True)
def arccos(x):
    """arccos(x) in [0, π], rad, for x in [−1, 1] (NaN outside)."""
    return math.acos(x) if -1.0 <= x <= 1.0 else math.nan


@vectorize(_UNARY, cache=True)
def exp(x):
    """exp(x)."""
    return math.exp(x)
