"""Compiled DEM inner loop: detection, contact laws, walls, servo and integration in one call.

:func:`~pfdem.dem.kernels.step.advance` runs many steps without returning to Python;
everything it needs is passed as a few named tuples of arrays: the constants :class:`Params`,
the grains' :class:`Outline`, :class:`Body` and :class:`Motion`, the walls'
:class:`Boundary`, the contacts' :class:`PairState` and :class:`WallState`, and the
:class:`Series` it writes (:mod:`pfdem.dem.engine` packs them once per stage). Their arrays
are mutated in place; the PairState is rebuilt (and returned) when a grain has moved more
than half the skin.

=========  ==================================================================
symbol     meaning
=========  ==================================================================
δ          normal overlap (> 0 in contact), m
n, t       contact normal from i towards j (towards the wall), t = n rotated +90°
R*, m*     equivalent radius 1/R* = Σ1/R, equivalent mass 1/m* = Σ1/m
Y*, G*     1/Y* = Σ(1−ν²)/Y, 1/G* = Σ(2−ν)/G (a rigid wall contributes nothing)
k          Hertz constant 4/3·Y*·√R*: F_n = k·δ^{3/2}, energy U = ⅖·k·δ^{5/2}
a          contact radius √(R*·δ): F_n = 4/3·Y*·a·δ, S_n = 2·Y*·a, k_t0 = 8·G*·a
S_n        normal tangent stiffness dF_n/dδ = 3/2·k·√δ = 2·Y*·√(R*δ)
k_t0       Mindlin tangential stiffness 8·G*·√(R*δ)
c          damping coefficient, F_d = −c·√(m*·S) ·v (calibrated to the restitution e)
μ          Coulomb friction coefficient
=========  ==================================================================

One module per role (listed in docs/architecture.md, *Rules of the compiled kernels*); the
names the rest of pfdem uses are re-exported here (``kernels.X``).
"""

from pathlib import Path

from pfdem.dem.kernels import algebra, disks, jit, law, neighbours, polygons, records, step, walls
from pfdem.dem.kernels.disks import disk_polygon
from pfdem.dem.kernels.law import (
    contact_law,
    hertz_constant,
    hertz_contact,
    hertz_energy,
    hertz_force,
    hertz_stiffness,
)
from pfdem.dem.kernels.neighbours import CELLS_PER_GRAIN, build_pairs
from pfdem.dem.kernels.polygons import SHARP_TURN, polygon_pair
from pfdem.dem.kernels.records import (
    GRAIN_GRAIN,
    GRAIN_WALL,
    LAW,
    NOT_FINITE,
    OK,
    TOO_MANY_PAIRS,
    Body,
    Boundary,
    Motion,
    Outline,
    PairState,
    Params,
    Series,
    WallState,
)
from pfdem.dem.kernels.step import CHUNKS, advance, overlaps

__all__ = [
    "GRAIN_GRAIN",
    "GRAIN_WALL",
    "LAW",
    "CELLS_PER_GRAIN",
    "CHUNKS",
    "NOT_FINITE",
    "OK",
    "SHARP_TURN",
    "TOO_MANY_PAIRS",
    "Body",
    "Boundary",
    "Motion",
    "Outline",
    "PairState",
    "Params",
    "Series",
    "WallState",
    "advance",
    "build_pairs",
    "cache_folders",
    "cached",
    "contact_law",
    "disk_polygon",
    "hertz_constant",
    "hertz_contact",
    "hertz_energy",
    "hertz_force",
    "hertz_stiffness",
    "overlaps",
    "polygon_pair",
]

_MODULES = (algebra, disks, law, neighbours, polygons, records, step, walls)


def cache_folders() -> list[Path]:
    """The folders numba caches the compiled kernels in (:func:`jit.cache_folders`)."""
    return jit.cache_folders(_MODULES)


def cached() -> bool:
    """Whether numba's cache holds the compiled kernels (an index file of one of them)."""
    return jit.cached(cache_folders())


# before any kernel is loaded from the cache or compiled: a cache filled under other sources
# of any kernel module goes (pfdem.dem.kernels.jit)
jit.refresh(cache_folders())
