"""DEM stages: :func:`run` a fixed number of steps and :func:`relax` to equilibrium.

Both take the frozen (Grains, Walls, Contacts), copy them into work arrays, call the compiled
loop :func:`pfdem.dem.kernels.advance` in chunks and return a :class:`Stage` with the new
frozen state. Python runs once per chunk, never per step.

==========  ==================================================================
symbol      meaning
==========  ==================================================================
dt          time step = dt_fraction·Δt_crit, s
E_k, E_el   translational kinetic energy and elastic contact energy, J
k0          σ_II/σ_I = (mean of left and right wall forces / height)/(top force / width)
R̄           mean Hertz radius of the grains, m
t_c         wave-crossing time of the box (:func:`crossing_time`), s
u           unbalanced force: mean |net force| on a grain / mean |contact force|
==========  ==================================================================

Equilibrium holds when, at every step of the last window: E_k < kinetic_tolerance·E_el,
u < unbalanced_tolerance (the force-balance measure of established DEM codes), every
force-controlled wall within force_tolerance of its target; and over the window the range
of k0 (oedometer boxes with a servo top wall only) is below k0_tolerance and the range of
the servo-wall positions below wall_tolerance·R̄. The window is window_crossings·t_c (at
least stability_window steps) and is checked every quarter of it, so a stage stops neither
on a transient nor later than a quarter window after equilibrium; the step cap is
max_crossings·t_c, so both grow with the box. Rotation is left out of E_k as in the original
code: a frictionless grain spinning in its cage does not load the packing (and keeps its
spin); u still sees a grain that rocks. A stage that reaches its cap first ends with
``converged=False`` and a warning (or a DEMError with ``on_not_converged: fail``). A stage
still running after :data:`PROGRESS_SECONDS` logs how far it is (logger ``pfdem.dem.engine``),
and again after each such interval.
"""

from __future__ import annotations

import logging
import math
import time
import warnings
from dataclasses import dataclass, fields, replace

import numba
import numpy as np

from pfdem.config import DEMParams, MaterialParams
from pfdem.dem import kernels
from pfdem.dem.laws import critical_time_step, damping_coefficient, effective_moduli
from pfdem.dem.walls import BOTTOM, LEFT, RIGHT, TOP, box
from pfdem.geometry import polygon
from pfdem.state import DISK, Contacts, Grains, Packing, Walls


class DEMError(ValueError):
    """Bad DEM input or a state that stopped being finite; the message names the grain."""


@dataclass(frozen=True, slots=True)
class Trace:
    """Per-step series of the last window of a stage (S steps, W walls)."""

    kinetic: np.ndarray  # (S,) J      translational kinetic energy
    rotational: np.ndarray  # (S,) J   rotational kinetic energy
    elastic: np.ndarray  # (S,) J      elastic energy stored in the contacts
    wall_force: np.ndarray  # (S, W) N total normal force on each wall
    wall_offset: np.ndarray  # (S, W) m wall offsets (x·n = offset)
    unbalanced: np.ndarray  # (S,) 1   mean net force on a grain / mean contact force

    def tail(self, n: int) -> Trace:
        """The last ``n`` steps."""
        return Trace(*(getattr(self, f.name)[-n:] for f in fields(self)))

    @staticmethod
    def join(first: Trace | None, second: Trace) -> Trace:
        """``first`` followed by ``second`` (``first`` may be None)."""
        if first is None:
            return second
        return Trace(
            *(
                np.concatenate([getattr(first, f.name), getattr(second, f.name)])
                for f in fields(second)
            )
        )


@dataclass(frozen=True, slots=True)
class Stage:
    """What a DEM stage returns: the new packing and how it got there."""

    packing: Packing
    steps: int  # steps run
    converged: bool  # the equilibrium criteria hold at the end
    dt: float  # s
    dt_critical: float  # s
    rebuilds: int  # Verlet-list builds
    trace: Trace  # last window

    @property
    def grains(self) -> Grains:
        return self.packing.grains

    @property
    def walls(self) -> Walls:
        return self.packing.walls

    @property
    def contacts(self) -> Contacts:
        return self.packing.contacts

    @property
    def unbalanced(self) -> float:
        """Largest unbalanced-force ratio over the last window (the residual of the stage)."""
        return float(self.trace.unbalanced.max())

    @property
    def dt_ratio(self) -> float:
        """dt/Δt_crit."""
        return self.dt / self.dt_critical


def _is_box(walls: Walls) -> bool:
    want = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
    return walls.normal.shape == (4, 2) and np.allclose(walls.normal, want)


def k0_series(walls: Walls, wall_force: np.ndarray, wall_offset: np.ndarray) -> np.ndarray:
    """k0 = σ_II/σ_I per row of (S, 4) wall forces (N) and offsets (m) of an oedometer box."""
    width = -wall_offset[:, RIGHT] - wall_offset[:, LEFT]
    height = -wall_offset[:, TOP] - wall_offset[:, BOTTOM]
    s1 = wall_force[:, TOP] / width
    s2 = 0.5 * (wall_force[:, LEFT] + wall_force[:, RIGHT]) / height
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(s1 > 0.0, s2 / np.where(s1 > 0.0, s1, 1.0), np.nan)


def _corners(turns: np.ndarray) -> np.ndarray:
    """Previous and next corner of every vertex of outlines that turn by (G, V) rad at their
    vertices (:func:`pfdem.geometry.polygon.turning`), (G, V, 2) int.

    Corners are the vertices where the outline turns (by more than 1e-6 rad); the others
    lie inside a straight side (a square given with many vertices).
    """
    is_corner = turns > 1e-6
    v = turns.shape[1]
    index = np.arange(2 * v)
    twice = np.concatenate([is_corner, is_corner], axis=1)
    # next: the first corner after k in the doubled outline (suffix minimum)
    ahead = np.where(twice, index, 4 * v)
    ahead = np.minimum.accumulate(ahead[:, ::-1], axis=1)[:, ::-1]
    nxt = ahead[:, 1 : v + 1]
    # previous: the last corner before V + k (prefix maximum)
    behind = np.maximum.accumulate(np.where(twice, index, -1), axis=1)
    prev = behind[:, v - 1 : 2 * v - 1]
    return np.stack([prev % v, nxt % v], axis=-1).astype(np.int64)


# below this many grains the DEM runs on one thread: waking a second costs more than it saves
# (300 grains: 7.2e6 disk grain-steps/s on one thread, 6.0e6 on two; 3 000 80-gons: 1.7e6
# and 2.8e6); the result is the same bit for bit either way
PARALLEL_GRAINS = 1000

FLAT_TURN = 0.02  # rad: a run of vertices turning by less than this in all is one face

# the Verlet neighbours a grain may have, as a multiple of the most that fit (pair_limit): the
# bodies of touching grains overlap at their contacts, and bodies that cover half of every
# grain with overlaps are far past any state the contact law holds (overlap_limit is 0.2 of a
# radius, a contact's overlap a percent of it under load)
PACKING_MARGIN = 2.0


def pair_limit(grains: Grains, skin: float) -> int:
    """Most Verlet neighbours (grain pairs closer than ``skin``, m, between bounding circles)
    one grain can have in a valid state of these grains, at most G − 1.

    A neighbour b of a grain a has its centre within ρ_a + ρ_b + skin of a's centre and its
    body within ρ_b of its own (ρ the bounding radius), so the bodies of all of a's neighbours
    lie in the disk of radius 3·ρ_max + skin about a's centre. Bodies do not overlap but at
    their contacts, so there are at most π(3·ρ_max + skin)²/A_min of them, A_min the area of
    the smallest grain: as many of the smallest grains as the area around the largest holds,
    set by the size ratio of the sample. PACKING_MARGIN times that. Equal disks: 19 (a disk
    touches 6); the paper's acid sample of disks and squares (radii 280–420 µm, sides
    340–500 µm): 90 (the disks it is made from: 57).
    """
    outline = polygon.lengths(grains.shape).max(axis=-1)
    rho = np.where(grains.tag == DISK, grains.radius, outline)
    outline_area = np.abs(polygon.area(grains.shape))
    area = np.where(grains.tag == DISK, np.pi * grains.radius**2, outline_area)
    with np.errstate(divide="ignore"):
        fit = PACKING_MARGIN * np.pi * (3.0 * rho.max() + skin) ** 2 / area.min()
    return int(min(fit + 1e-9, grains.count - 1))  # a whole bound (18: disks, no skin) stays


def _longest_face(shape: np.ndarray, turning: np.ndarray) -> np.ndarray:
    """Longest face (m) of each of the (G, V, 2) outlines that turn by (G, V) rad at their
    vertices: the longest chord between two vertices whose outline turns by less than
    FLAT_TURN in all between them, (G,).

    A square's side, however many vertices it has, and also the side of a dissolved square,
    whose contour turns a little at every vertex; an edge of an 80-gon (0.079 rad a vertex).
    The face length sets how stiffly a grain pressed on it rocks
    (:mod:`pfdem.dem.kernels.polygons`).
    """
    turns = np.abs(turning)
    v = shape.shape[1]
    longest = polygon.lengths(np.roll(shape, -1, axis=1) - shape).max(axis=-1)
    bent = np.zeros(turns.shape)  # turning inside the run from vertex k to k + d
    for d in range(2, v // 2 + 1):
        bent = bent + np.roll(turns, -(d - 1), axis=1)
        flat = bent < FLAT_TURN
        if not flat.any():
            break
        chord = polygon.lengths(np.roll(shape, -d, axis=1) - shape)
        longest = np.maximum(longest, np.where(flat, chord, 0.0).max(axis=-1))
    return longest


def contact_laws(material: MaterialParams, dem: DEMParams) -> np.ndarray:
    """The constants of the grain–grain and grain–wall contact laws, (2,) of
    :data:`kernels.LAW` (rows ``kernels.GRAIN_GRAIN``, ``kernels.GRAIN_WALL``): a constant of
    the law is a field of ``LAW`` and its values here, nowhere else."""
    ygg, ggg, ygw, ggw = effective_moduli(material)
    damping = damping_coefficient(dem.restitution)
    laws = np.zeros(2, dtype=kernels.LAW)
    laws[kernels.GRAIN_GRAIN] = (ygg, ggg, dem.friction_grain_grain, damping)
    laws[kernels.GRAIN_WALL] = (ygw, ggw, dem.friction_grain_wall, damping)
    return laws


class _Work:
    """The records of one stage that the kernels advance in place (the only mutable object of
    the DEM)."""

    def __init__(self, grains, walls, contacts, material, dem, dt):
        g, w = grains.count, walls.offset.shape[0]
        self.grains, self.walls = grains, walls
        r_mean = float(grains.radius.mean())
        skin = float(dem.skin * r_mean)
        self.params = kernels.Params(
            dt=float(dt),
            laws=contact_laws(material, dem),
            gravity_x=float(dem.gravity[0]),
            gravity_y=float(dem.gravity[1]),
            skin=skin,
            servo_step=float(dem.servo_step * r_mean),
            contact_smoothing=float(dem.contact_smoothing),
            overlap_smoothing=float(dem.overlap_smoothing),
            rotate=dem.rotation == "free",
            pair_limit=pair_limit(grains, skin),
        )
        shape = np.ascontiguousarray(grains.shape, dtype=float)
        edge = np.roll(shape, -1, axis=1) - shape
        normal = np.stack([edge[..., 1], -edge[..., 0]], axis=-1)
        turns = polygon.turning(shape)  # (G, V) rad
        self.concave = -turns.min(axis=-1)  # (G,) rad, largest turn back of each outline
        longest2 = _longest_face(shape, turns) ** 2
        sharp = turns.max(axis=-1) > kernels.SHARP_TURN
        self.outline = kernels.Outline(
            shape=shape,
            edge_normal=normal / polygon.lengths(normal)[..., None],
            corner=_corners(turns),
            facet=longest2 * grains.mass / (6.0 * grains.inertia),  # (L/ρ)²/6, kernels.polygons
            sharp=sharp.astype(np.int64),
            tag=np.ascontiguousarray(grains.tag, dtype=np.int64),
        )
        farthest = polygon.lengths(grains.shape).max(axis=-1)
        self.body = kernels.Body(
            radius=np.ascontiguousarray(grains.radius, dtype=float),
            bounding_radius=np.where(grains.tag == DISK, grains.radius, farthest).astype(float),
            mass=np.ascontiguousarray(grains.mass, dtype=float),
            inertia=np.ascontiguousarray(grains.inertia, dtype=float),
        )
        position = np.array(grains.position, dtype=float)
        self.motion = kernels.Motion(
            position=position,
            angle=np.array(grains.angle, dtype=float),
            velocity=np.array(grains.velocity, dtype=float),
            spin=np.array(grains.spin, dtype=float) * (1.0 if self.params.rotate else 0.0),
            position_at_build=position.copy(),
        )
        self.boundary = kernels.Boundary(
            normal=np.ascontiguousarray(walls.normal, dtype=float),
            offset=np.array(walls.offset, dtype=float),
            controlled=np.ascontiguousarray(walls.force_controlled, dtype=np.bool_),
            target=np.ascontiguousarray(walls.target_force, dtype=float),
        )
        pair = contacts.j >= 0
        order = np.lexsort((contacts.j[pair], contacts.i[pair]))
        first = contacts.i[pair][order].astype(np.int64)
        second = contacts.j[pair][order].astype(np.int64)
        if np.any(first >= second):
            raise DEMError("grain–grain contacts must have i < j")
        n = first.shape[0]
        self.pairs = kernels.PairState(
            first=first,
            second=second,
            spring=contacts.tangential[pair][order].astype(float),
            normal=contacts.normal[pair][order].astype(float),
            support_first=-np.ones(n, np.int64),
            support_second=-np.ones(n, np.int64),
            active=np.ones(n, np.int64),
            overlap=contacts.overlap[pair][order].astype(float),
            kept_plane=-np.ones(n, np.int64),
            kept_gap=np.zeros(n),
            normal_force=np.zeros(n),
            point=np.zeros((n, 2)),
        )
        wall = ~pair
        gi, wi = contacts.i[wall], -1 - contacts.j[wall]
        self.wall_contacts = kernels.WallState(
            spring=np.zeros((g, w)),
            support=-np.ones((g, w), np.int64),
            active=np.zeros((g, w), np.int64),
            overlap=np.zeros((g, w)),
            normal_force=np.zeros((g, w)),
            point=np.zeros((g, w, 2)),
        )
        self.wall_contacts.spring[gi, wi] = contacts.tangential[wall]
        self.wall_contacts.active[gi, wi] = 1
        self.wall_contacts.overlap[gi, wi] = contacts.overlap[wall]
        self.wforce = np.array(walls.force, dtype=float)
        self.rebuilds = 0
        self.steps = 0

    def advance(self, n: int) -> Trace:
        threads = numba.get_num_threads()
        numba.set_num_threads(threads if self.grains.count >= PARALLEL_GRAINS else 1)
        try:
            return self._advance(n)
        finally:
            numba.set_num_threads(threads)

    def _advance(self, n: int) -> Trace:
        w = self.boundary.offset.shape[0]
        series = kernels.Series(
            np.zeros(n), np.zeros(n), np.zeros(n), np.zeros((n, w)), np.zeros((n, w)), np.zeros(n)
        )
        status, step, grain, neighbours, builds, self.pairs = kernels.advance(
            n,
            self.params,
            self.outline,
            self.body,
            self.motion,
            self.boundary,
            self.pairs,
            self.wall_contacts,
            True,
            series,
        )
        self.rebuilds += builds
        if status == kernels.TOO_MANY_PAIRS:
            raise DEMError(
                f"grain {int(self.grains.ident[grain])} has {neighbours} neighbours at step "
                f"{self.steps + step + 1} of the stage, more than the "
                f"{self.params.pair_limit} a packing of these sizes allows: the "
                f"time step or the load is too large (dt = {self.params.dt:.3e} s)"
            )
        if status == kernels.NOT_FINITE:
            ident = int(self.grains.ident[grain])
            raise DEMError(
                f"grain {ident} (index {grain}) stopped being finite at step "
                f"{self.steps + step + 1} of the stage (dt = {self.params.dt:.3e} s): "
                "the load is too large for the contact law or the time step for the contacts"
            )
        self.steps += n
        tr = Trace(*series)
        self.wforce = tr.wall_force[-1].copy()
        return tr

    def state(self) -> tuple[Grains, Walls, Contacts]:
        motion, pairs, walls = self.motion, self.pairs, self.wall_contacts
        grains = replace(
            self.grains,
            position=motion.position.copy(),
            angle=motion.angle.copy(),
            velocity=motion.velocity.copy(),
            spin=motion.spin.copy(),
        )
        offset = self.boundary.offset.copy()
        p = pairs.active == 1
        gi, wi = np.nonzero(walls.active == 1)
        contacts = Contacts(
            i=np.concatenate([pairs.first[p], gi]).astype(int),
            j=np.concatenate([pairs.second[p], -1 - wi]).astype(int),
            normal=np.concatenate([pairs.normal[p], -self.boundary.normal[wi]]),
            point=np.concatenate([pairs.point[p], walls.point[gi, wi]]),
            overlap=np.concatenate([pairs.overlap[p], walls.overlap[gi, wi]]),
            tangential=np.concatenate([pairs.spring[p], walls.spring[gi, wi]]),
            fn=np.concatenate([pairs.normal_force[p], walls.normal_force[gi, wi]]),
        )
        return grains, replace(self.walls, offset=offset, force=self.wforce.copy()), contacts


# an outline turning back by more than this (rad) at a vertex is concave, not convex with
# noise (contours of the lattice turn back by at most ~0.035); the supports the contact
# detection climbs to then stall, and a grain may sink through a wall unseen
CONCAVE_TURN = 0.1


def _check_state(grains: Grains) -> None:
    """Finite positions, angles and velocities; positive masses, inertias and radii."""
    for name in ("position", "angle", "velocity", "spin"):
        arr = getattr(grains, name).reshape(grains.count, -1)
        bad = ~np.isfinite(arr).all(axis=1)
        if bad.any():
            g = int(np.argmax(bad))
            raise DEMError(f"grain {int(grains.ident[g])} (index {g}): {name} is not finite")
    for name in ("mass", "inertia", "radius"):
        arr = getattr(grains, name)
        bad = ~(np.isfinite(arr) & (arr > 0.0))
        if bad.any():
            g = int(np.argmax(bad))
            raise DEMError(f"grain {int(grains.ident[g])} (index {g}): {name} must be > 0")


def _check_geometry(work: _Work, known: Contacts, dem: DEMParams) -> None:
    """Convex outlines; no overlap deeper than ``overlap_limit`` × the smaller radius between
    grains (or a grain and a wall) that are not in ``known``: a contact carried over from an
    earlier relaxation is the DEM's own equilibrium (a small dissolving grain in a force
    chain, or a frictional packing's heaviest chain, can reach 0.2 R legitimately), a new one
    that deep is an input error."""
    grains, back = work.grains, work.concave
    if back.max() > CONCAVE_TURN:
        g = int(np.argmax(back))
        raise DEMError(
            f"grain {int(grains.ident[g])} (index {g}) is not convex: its outline turns back by "
            f"{back[g]:.3g} rad at a vertex; the contact detection climbs to supports and "
            "needs convex outlines"
        )
    i, j, delta = _overlaps(work)
    r = grains.radius
    limit = dem.overlap_limit * np.where(j >= 0, np.minimum(r[i], r[np.maximum(j, 0)]), r[i])
    known = np.isin(_pair_key(i, j, grains.count), _pair_key(known.i, known.j, grains.count))
    bad = (delta > limit) & ~known
    if bad.any():
        k = int(np.argmax(delta / limit))
        a, b = int(i[k]), int(j[k])
        other = f"grain {int(grains.ident[b])}" if b >= 0 else f"wall {-1 - b}"
        raise DEMError(
            f"initial overlap {delta[k]:.3e} m between grain {int(grains.ident[a])} and {other} "
            f"exceeds overlap_limit × radius = {limit[k]:.3e} m"
        )


def _pair_key(i: np.ndarray, j: np.ndarray, count: int) -> np.ndarray:
    """One integer per unordered grain pair, or per grain and wall (j < 0)."""
    low, high = np.where(j >= 0, np.minimum(i, j), i), np.where(j >= 0, np.maximum(i, j), j)
    return low.astype(np.int64) * (count + 8) + (high + 4)


def overlaps(grains: Grains, walls: Walls) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """All overlapping pairs of the state as (i, j, δ) arrays; j < 0 is the wall −1−j.

    A grain whose bounding circle overlaps more others than :func:`pair_limit` allows is a
    DEMError (grains piled onto each other), found before the pairs are listed."""
    return _overlaps(_Work(grains, walls, Contacts.empty(), MaterialParams(), DEMParams(), 0.0))


def _overlaps(w: _Work) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`overlaps` of the state a stage starts from (its records are not advanced yet)."""
    grains = w.grains
    limit = pair_limit(grains, 0.0)
    i, j, delta, worst, pairs = kernels.overlaps(w.outline, w.body, w.motion, w.boundary, limit)
    if worst >= 0:
        raise DEMError(
            f"grain {int(grains.ident[worst])} overlaps {pairs} grains, more than the {limit} "
            f"a packing of these sizes allows: grains are piled onto each other"
        )
    return i, j, delta


def time_step(grains: Grains, material: MaterialParams, dem: DEMParams) -> tuple[float, float]:
    """(dt, Δt_crit) s for these grains."""
    crit = critical_time_step(grains, material)
    return dem.dt_fraction * crit, crit


def crossing_time(grains: Grains, walls: Walls, material: MaterialParams) -> float | None:
    """Time (s) a compression wave at the target stress takes to cross the larger side of an
    oedometer box; None for other walls (no force-controlled top wall, no target).

    A chain of grains of mean radius R̄ and mass m̄ with the Hertz tangent stiffness S at the
    mean contact force f = σ_I·2R̄ carries waves at c = 2R̄·√(S/m̄), S = 3f/(2δ),
    f = k·δ^{3/2}, k = 4/3·Y*·√(R̄/2). The equilibrium window and the step cap are counted in
    this time, so they grow with the box (a 150-step window was a fraction of one crossing at
    3 000 grains).
    """
    if not (_is_box(walls) and walls.force_controlled[TOP] and walls.target_force[TOP] > 0.0):
        return None
    x0, x1, y0, y1 = box(walls)
    r, m = float(grains.radius.mean()), float(grains.mass.mean())
    force = walls.target_force[TOP] / (x1 - x0) * 2.0 * r
    k = kernels.hertz_constant(effective_moduli(material)[0], 0.5 * r)
    stiffness = 1.5 * force / (force / k) ** (2.0 / 3.0)
    return max(x1 - x0, y1 - y0) / (2.0 * r * math.sqrt(stiffness / m))


def _criteria(tr: Trace, walls: Walls, dem: DEMParams, r_mean: float) -> dict[str, bool]:
    """Which equilibrium criteria hold over the whole window ``tr``."""
    with np.errstate(invalid="ignore", divide="ignore"):
        kin = bool(np.all(tr.kinetic < dem.kinetic_tolerance * tr.elastic))
    balance = bool(np.all(tr.unbalanced < dem.unbalanced_tolerance))
    ctrl = walls.force_controlled
    target = walls.target_force[ctrl]
    force = bool(np.all(np.abs(tr.wall_force[:, ctrl] - target) <= dem.force_tolerance * target))
    off = tr.wall_offset[:, ctrl]
    wall = bool(np.all(off.max(axis=0) - off.min(axis=0) <= dem.wall_tolerance * r_mean))
    k0_ok = True
    if _is_box(walls) and walls.force_controlled[TOP]:
        k0 = k0_series(walls, tr.wall_force, tr.wall_offset)
        k0_ok = bool(np.isfinite(k0).all() and k0.max() - k0.min() <= dem.k0_tolerance)
    return {
        "kinetic energy": kin,
        "force balance": balance,
        "top force": force,
        "wall position": wall,
        "k0": k0_ok,
    }


log = logging.getLogger(__name__)

PROGRESS_SECONDS = 60.0
"""Wall time between two progress lines of one long stage, s."""


def _log_progress(steps: int, cap: int, walls: Walls, tr: Trace, ok: dict[str, bool]) -> None:
    """Where a long stage is: its steps, the last k0 of an oedometer box, the criteria unmet."""
    k0 = ""
    if _is_box(walls) and walls.force_controlled[TOP]:
        k0 = f", k0 {k0_series(walls, tr.wall_force[-1:], tr.wall_offset[-1:])[0]:.3g}"
    waiting = ", ".join(k for k, v in ok.items() if not v) if ok else "the first window"
    log.info("DEM relaxation: %d steps of at most %d%s; waiting for %s", steps, cap, k0, waiting)


def _limits(grains, walls, material, dem, dt, n_max) -> tuple[int, int]:
    """(window, cap) in steps: ``window_crossings`` wave-crossing times of the box (at least
    ``stability_window``) and, unless the caller set ``n_max``, ``max_crossings`` of them (at
    most ``max_steps``); without an oedometer box ``stability_window`` and ``max_steps``. A
    cap shorter than the window ends the stage not converged: equilibrium is judged over a
    whole window or not at all."""
    crossing = crossing_time(grains, walls, material)
    cap = dem.max_steps if n_max is None else n_max
    if crossing is None:
        return dem.stability_window, cap
    steps = crossing / dt
    window = max(dem.stability_window, math.ceil(dem.window_crossings * steps))
    if n_max is None:
        cap = min(cap, max(window, math.ceil(dem.max_crossings * steps)))
    return window, cap


def _stage(packing, material, dem, *, n_max, dt, until_equilibrium, known=None) -> Stage:
    grains, walls, contacts = packing.grains, packing.walls, packing.contacts
    if grains.count == 0:
        raise DEMError("no grains")
    crit = critical_time_step(grains, material)
    dt = dem.dt_fraction * crit if dt is None else float(dt)
    if not (math.isfinite(dt) and 0.0 < dt <= crit):
        raise DEMError(f"dt = {dt:.3e} s must be in (0, Δt_crit = {crit:.3e} s]")
    _check_state(grains)
    work = _Work(grains, walls, contacts, material, dem, dt)
    _check_geometry(work, contacts if known is None else known, dem)
    r_mean = float(grains.radius.mean())
    if until_equilibrium:
        window, n_max = _limits(grains, walls, material, dem, dt, n_max)
    else:
        window = min(dem.stability_window, n_max)
    # the criteria are checked every quarter window over the last whole window
    chunk = max(1, window // 4) if until_equilibrium else window
    ok, tr = {}, None
    shown = time.perf_counter()
    while work.steps < n_max:
        tr = Trace.join(tr, work.advance(min(chunk, n_max - work.steps))).tail(window)
        if until_equilibrium and time.perf_counter() - shown >= PROGRESS_SECONDS:
            shown = time.perf_counter()
            _log_progress(work.steps, n_max, walls, tr, ok)
        if until_equilibrium and work.steps < window:
            continue
        ok = _criteria(tr, walls, dem, r_mean)
        if until_equilibrium and all(ok.values()):
            break
    converged = bool(ok) and all(ok.values())
    if until_equilibrium and not converged:
        failed = ", ".join(k for k, v in ok.items() if not v)
        message = f"DEM relaxation not converged after {work.steps} steps " + (
            f"({failed} not met over the last {window} steps; unbalanced force "
            f"{tr.unbalanced.max():.2e})"
            if ok
            else f"(the cap is shorter than the equilibrium window of {window} steps)"
        )
        if dem.on_not_converged == "fail":
            raise DEMError(f"{message}; dem.on_not_converged is 'fail'")
        warnings.warn(message, RuntimeWarning, stacklevel=3)
    return Stage(Packing(*work.state()), work.steps, converged, dt, crit, work.rebuilds, tr)


def run(
    packing: Packing,
    material: MaterialParams,
    dem: DEMParams,
    n_steps: int,
    dt: float | None = None,
) -> Stage:
    """Exactly ``n_steps`` steps (dt defaults to dt_fraction·Δt_crit, s); ``converged``
    reports the equilibrium criteria on the last window."""
    if n_steps < 1:
        raise DEMError(f"n_steps must be ≥ 1, got {n_steps}")
    return _stage(packing, material, dem, n_max=int(n_steps), dt=dt, until_equilibrium=False)


def relax(
    packing: Packing,
    material: MaterialParams,
    dem: DEMParams,
    max_steps: int | None = None,
    known: Contacts | None = None,
) -> Stage:
    """Steps until equilibrium (module docstring) or ``max_steps`` (default: dem.max_crossings
    wave-crossing times of an oedometer box, at most dem.max_steps); not converging is
    reported by ``Stage.converged`` and a RuntimeWarning, or with dem.on_not_converged =
    'fail' raised as a DEMError. ``known``: the pairs whose overlaps are the DEM's own, exempt
    from the input check (default ``packing.contacts``; the build's second loading starts
    without contacts but from the first loading's overlaps)."""
    n_max = None if max_steps is None else int(max_steps)
    return _stage(packing, material, dem, n_max=n_max, dt=None, until_equilibrium=True, known=known)
