"""The records the kernels take: named tuples of arrays, and the status codes of a step.

:mod:`pfdem.dem.engine` packs them once per stage; their arrays are mutated in place, and the
:class:`PairState` is rebuilt (and returned by :func:`~pfdem.dem.kernels.step.advance`) when
a grain has moved more than half the skin.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

# The constants of the contact law of one kind of contact, SI: a row of Params.laws, which
# pfdem.dem.engine.contact_laws fills and the law reads by name (law.young). A structured row,
# not a named tuple: numba passes no tuple of floats into a prange body.
LAW = np.dtype(
    [
        ("young", np.float64),  # Pa, Y*
        ("shear", np.float64),  # Pa, G*
        ("friction", np.float64),  # 1, μ
        ("damping", np.float64),  # 1, c of the normal and tangential damping (pfdem.dem.laws)
    ]
)
GRAIN_GRAIN, GRAIN_WALL = 0, 1  # the rows of Params.laws


class Params(NamedTuple):
    """Constants of one stage, SI (:class:`pfdem.dem.engine._Work` fills them)."""

    dt: float  # s, time step
    laws: np.ndarray  # (2,) LAW, the laws of grain–grain and grain–wall contacts
    gravity_x: float  # m/s²
    gravity_y: float  # m/s²
    skin: float  # m, Verlet skin between bounding circles
    servo_step: float  # m, largest move of a force-controlled wall in one step
    contact_smoothing: float  # 1, τ ≥ contact_smoothing·R* (pfdem.dem.kernels.polygons)
    overlap_smoothing: float  # 1, τ ≥ overlap_smoothing·f·δ (pfdem.dem.kernels.polygons)
    rotate: bool  # grains rotate; False: rotation blocked (ω ≡ 0, torques ignored)
    pair_limit: int  # most Verlet neighbours of one grain (pfdem.dem.engine.pair_limit)


class Outline(NamedTuple):
    """The grains' outlines in their body frames (G grains of V vertices)."""

    shape: np.ndarray  # (G, V, 2) m, vertices ccw about the centroid
    edge_normal: np.ndarray  # (G, V, 2) 1, unit outward normal of edge (k, k + 1)
    corner: np.ndarray  # (G, V, 2) int, previous and next corner of each vertex (_crest)
    facet: np.ndarray  # (G,) 1, f = (L/ρ)²/6 (pfdem.dem.kernels.polygons)
    sharp: np.ndarray  # (G,) int, 1 with a corner sharper than SHARP_TURN (polygon_pair)
    tag: np.ndarray  # (G,) int, DISK or a polygon's shape tag


class Body(NamedTuple):
    """What the contact laws and the integrator need of each grain besides its outline."""

    radius: np.ndarray  # (G,) m, Hertz radius
    bounding_radius: np.ndarray  # (G,) m, of the outline about the centroid
    mass: np.ndarray  # (G,) kg
    inertia: np.ndarray  # (G,) kg m²


class Motion(NamedTuple):
    """The grains' motion, advanced in place."""

    position: np.ndarray  # (G, 2) m, centroid
    angle: np.ndarray  # (G,) rad
    velocity: np.ndarray  # (G, 2) m/s
    spin: np.ndarray  # (G,) rad/s
    position_at_build: np.ndarray  # (G, 2) m, position at the last Verlet build


class Boundary(NamedTuple):
    """The walls x·n = offset (W of them); a force-controlled one is moved by the servo."""

    normal: np.ndarray  # (W, 2) 1, inward unit normal (grains stay on its side)
    offset: np.ndarray  # (W,) m
    controlled: np.ndarray  # (W,) bool, force-controlled
    target: np.ndarray  # (W,) N, target force of a force-controlled wall


class PairState(NamedTuple):
    """The Verlet pairs i < j (P of them, sorted by i·G + j) and their contacts, carried from
    step to step (the history) or written by the last one."""

    first: np.ndarray  # (P,) int, grain i
    second: np.ndarray  # (P,) int, grain j
    spring: np.ndarray  # (P,) N, tangential spring F_t (history)
    normal: np.ndarray  # (P, 2) 1, contact normal n from i towards j (0: none yet)
    support_first: np.ndarray  # (P,) int, support of i along n (−1: none yet)
    support_second: np.ndarray  # (P,) int, support of j along −n (−1: none yet)
    active: np.ndarray  # (P,) int, 1 in contact
    overlap: np.ndarray  # (P,) m, δ (it sets τ at the next step)
    kept_plane: np.ndarray  # (P,) int, the kept plane of polygon_pair (−1: none)
    kept_gap: np.ndarray  # (P,) m, how far above it the planes that could take over are
    normal_force: np.ndarray  # (P,) N, F_n
    point: np.ndarray  # (P, 2) m, contact point


class WallState(NamedTuple):
    """The contact of every grain with every wall (G, W), as :class:`PairState`."""

    spring: np.ndarray  # (G, W) N, tangential spring F_t (history)
    support: np.ndarray  # (G, W) int, deepest vertex (−1: none yet)
    active: np.ndarray  # (G, W) int, 1 in contact
    overlap: np.ndarray  # (G, W) m, δ
    normal_force: np.ndarray  # (G, W) N, F_n
    point: np.ndarray  # (G, W, 2) m, contact point


class Series(NamedTuple):
    """Per-step series written by :func:`advance` (S steps, W walls)."""

    kinetic: np.ndarray  # (S,) J, translational kinetic energy
    rotational: np.ndarray  # (S,) J, rotational kinetic energy
    elastic: np.ndarray  # (S,) J, elastic energy of the contacts
    wall_force: np.ndarray  # (S, W) N, normal force on each wall
    wall_offset: np.ndarray  # (S, W) m
    unbalanced: np.ndarray  # (S,) 1, mean |net force| on a grain / mean |contact force|


# status codes returned by :func:`~pfdem.dem.kernels.step.advance`
OK, NOT_FINITE, TOO_MANY_PAIRS = 0, 1, 2
