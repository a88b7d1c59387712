"""Acid dissolution of the dissolvable grains: rebuild η, advance the phase field, re-extract.

Without solute (the dissolved material is evacuated, paper §3) the grains' phase variables do
not interact, so every dissolvable grain is dissolved on the same local lattice (a *patch*
centred on its centroid, in its body frame): one :class:`~pfdem.phasefield.Context` and one
batched :func:`~pfdem.phasefield.advance` serve all of them, and the cost grows with the
number of dissolvable grains times the patch size, never with the size of the box. Rotation
needs no interpolation: the body frame turns with the grain.

Dissolution control. A uniform tilt e moves a front with normal speed
v_n = |v| + L·κ·K (planar speed |v| = (3/(2√2))·L·e·√(κ/h), curvature K), so the area of any
closed grain falls at exactly dA/dt = −(|v|·P + 2π·L·κ) (the total curvature of a closed curve
is 2π). Each iteration asks every grain's equivalent radius to drop by ``depth`` (the paper:
0.5 % of the mean size): the interval τ is the target area loss over that rate, summed over
the grains, times a gain the caller adapts from the achieved reduction of the previous
iterations (measured on the new outlines).

======  ==============================================================
symbol  meaning
======  ==============================================================
D       dissolvable grains dissolved together
R_eq    equivalent radius √(A/π), m
τ       phase-field interval of the iteration, s
======  ==============================================================
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass, replace

import numpy as np
from scipy import ndimage

from pfdem import dem, phasefield
from pfdem.config import DEMParams, MaterialParams, PhaseFieldParams
from pfdem.coupling import dem_to_pf, pf_to_dem
from pfdem.geometry import polygon
from pfdem.state import DISSOLVABLE, Fields, Packing
from pfdem.timing import UNTIMED, Clock


@dataclass(frozen=True, slots=True)
class Control:
    """The rate control of one iteration: how deep the grains dissolve, and how the interval
    that does it is found and its outlines read back."""

    e: float  # J/m³, acid energy (:func:`tilt`)
    depth: float  # m, target mean drop of the equivalent radius
    # correction of the interval predicted from the front speed, the running ratio of target
    # to achieved reduction (the rebuilt cosine profile relaxes towards the tanh profile at
    # the start of every interval, which the speed does not account for)
    gain: float = 1.0
    # the rebuild profile (:func:`pfdem.coupling.dem_to_pf.rebuild`): the paper's "radial"
    # profile is too wide where the boundary is oblique to its rays, relaxes and lags the
    # prescribed rate; "signed_distance" keeps the equilibrium width (docs/measurements.md,
    # acid rebuild profile)
    method: str = "signed_distance"
    # "track" moves each polygon onto the new front edge by edge, keeping its corners
    # (:func:`pfdem.coupling.pf_to_dem.track`); "contour" resamples the η = ½ contour, which
    # rounds corners a little at every iteration (:func:`pfdem.coupling.pf_to_dem.extract`)
    extraction: str = "track"

    def corrected(self, achieved: float) -> Control:
        """The control of the next iteration after this one lowered R_eq by ``achieved`` (m)
        on average: the gain corrected by depth/achieved (at most ×2 a step), kept within
        [¼, 4]."""
        if achieved <= 0:
            return self
        ratio = np.clip(self.depth / achieved, 0.5, 2.0)
        return replace(self, gain=float(np.clip(self.gain * ratio, 0.25, 4.0)))


@dataclass(frozen=True, slots=True)
class Dissolution:
    """What one dissolution stage did to D grains (body frames)."""

    shape: np.ndarray  # (D, V, 2) m   new body-frame outlines (centroid at the origin)
    shift: np.ndarray  # (D, 2) m      centroid displacement in the body frame
    area: np.ndarray  # (D,) m²        new areas (0 for a grain that vanished)
    polar_moment: np.ndarray  # (D,) m⁴
    gone: np.ndarray  # (D,) bool       nothing left above η = ½
    lost_area: np.ndarray  # (D,) m²   detached pieces dropped by the extraction
    interior: float  # smallest η after the advance more than one width inside the outlines
    interval: float  # s              phase-field time τ
    steps: int  # phase-field steps taken


@dataclass(frozen=True, slots=True)
class Iteration:
    """One acid PFDEM iteration: the relaxed oedometer and what its stages did."""

    relaxed: dem.Stage  # the DEM equilibrium after the new outlines and the removals
    dissolution: Dissolution  # of the dissolvable grains present at the start, in order
    removed: int  # grains removed (vanished, or below their smallest radius)
    achieved: float  # m, mean drop of R_eq of the dissolvable grains that are left


@functools.lru_cache(maxsize=4)
def patch(max_radius: float, params: PhaseFieldParams) -> phasefield.Context:
    """The lattice every dissolvable grain is dissolved on: a square of half-side
    ``max_radius`` (the largest centroid-to-vertex distance, m) plus one and a half cosine
    widths, spaced by ``params.nodes_per_width``. Built once per process and reused (the same
    inputs give the same lattice)."""
    half = max_radius + 1.5 * phasefield.cosine_width(
        params.gradient_coefficient, params.barrier_height
    )
    return phasefield.setup((-half, half, -half, half), params)


def tilt(params: PhaseFieldParams, fraction: float) -> float:
    """Acid energy e = ``fraction``·16h/3 (J/m³).

    16h/3 is where η = 1 stops being a minimum of f_loc + E_d. Below it the planar front
    speed is exact, but the curvature term rounds a square's corners at a rate of the order
    of the tilt's own (at ``fraction`` 0.5 a square dissolved to 60 % has corners of radius
    0.46 of its half-side). Far above it (the original code's e = 32·16h, ``fraction`` 96)
    the front moves by a small fraction of its width per iteration and the rebuilt profile
    keeps the same speed (:func:`rate`), the interior stays at η = 1 within the interval, and
    curvature is a ~1/200 correction: squares erode as squares.
    """
    if not fraction > 0.0:
        raise ValueError(f"the tilt fraction must be > 0, got {fraction}")
    return fraction * 16.0 * params.barrier_height / 3.0


def rate(shape: np.ndarray, params: PhaseFieldParams, e: float) -> np.ndarray:
    """−dA/dt (m²/s) of outlines ``shape`` (D, V, 2) m under the tilt ``e`` (J/m³).

    Beyond e = 16h/3 the travelling-wave speed no longer exists, but for the interval of one
    iteration the rebuilt profile moves at the same speed: its η = ½ level falls at
    L·6e·¼ = 1.5·L·e against a slope 1/w_slope, i.e. (3/(2√2))·L·e·√(κ/h), while the profile
    itself barely changes (docs/measurements.md, the front speed).
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        speed = -phasefield.front_velocity(
            params.mobility, params.gradient_coefficient, params.barrier_height, e
        )
    return (
        speed * polygon.perimeter(shape)
        + 2.0 * math.pi * params.mobility * params.gradient_coefficient
    )


def dissolve(
    shape: np.ndarray,
    ctx: phasefield.Context,
    params: PhaseFieldParams,
    control: Control,
    clock: Clock = UNTIMED,
) -> Dissolution:
    """Dissolve D grains until their equivalent radii have dropped by ``control.depth`` (m)
    on average.

    Parameters
    ----------
    shape : (D, V, 2) float, m — body-frame outlines, centroid at the origin.
    ctx : the patch (:func:`patch`).
    params : phase-field parameters (mode "acid").
    control : the tilt, depth, gain, rebuild profile and extraction (:class:`Control`).
    clock : where the rebuild and extraction (``coupling``) and the advance (``pf``) are
        timed.
    """
    e, depth, method, extraction = control.e, control.depth, control.method, control.extraction
    if extraction not in ("track", "contour"):
        raise ValueError(f"extraction {extraction!r} unknown; use 'track' or 'contour'")
    shape = np.asarray(shape, dtype=float)
    area0 = polygon.area(shape)
    r_eq = polygon.equivalent_radius(area0)
    target = area0 - np.pi * np.maximum(r_eq - depth, 0.0) ** 2
    interval = control.gain * float(target.sum() / rate(shape, params, e).sum())
    width = phasefield.cosine_width(params.gradient_coefficient, params.barrier_height)
    with clock("coupling"):
        eta = dem_to_pf.rebuild(shape, ctx.x, width, method, lattice=(ctx.xs, ctx.ys))
        fields = Fields(eta=eta, c=np.zeros(len(ctx.x)), owner=np.arange(len(shape)))
    with clock("pf"):
        fields, diagnostics = phasefield.advance(
            fields, phasefield.Sources(tilt=e), ctx, params, duration=interval
        )
    with clock("coupling"):
        return _extracted(
            shape, ctx, eta, fields.eta, width, extraction, interval, len(diagnostics.dt)
        )


def _extracted(shape, ctx, rebuilt, eta, width, extraction, interval, steps) -> Dissolution:
    """The new outlines of the advanced fields ``eta`` (D, N) and the interior check."""
    ny, nx = ctx.shape
    # nodes farther than one width inside the η = 1 core of the rebuild: the interior
    reach = 2 * math.ceil(width / (ctx.xs[1] - ctx.xs[0])) + 1
    core = ndimage.minimum_filter(rebuilt.reshape(-1, ny, nx), size=(1, reach, reach)) == 1.0
    interior = eta.reshape(-1, ny, nx)[core]
    n_vertices = shape.shape[1]
    new_shape = np.zeros_like(shape)
    shift = np.zeros((len(shape), 2))
    area = np.zeros(len(shape))
    moment = np.zeros(len(shape))
    lost = np.zeros(len(shape))
    gone = np.zeros(len(shape), dtype=bool)
    for d, field in enumerate(eta):
        image = field.reshape(ny, nx)
        if extraction == "track":
            outline = pf_to_dem.track(image, ctx.xs, ctx.ys, shape[d], width)
        else:
            outline = pf_to_dem.extract(image, ctx.xs, ctx.ys, n_vertices)
        if outline is None:
            gone[d] = True
            continue
        new_shape[d] = outline.vertices - outline.centroid
        shift[d] = outline.centroid
        area[d], moment[d], lost[d] = outline.area, outline.polar_moment, outline.lost_area
    return Dissolution(
        new_shape,
        shift,
        area,
        moment,
        gone,
        lost,
        float(interior.min()) if interior.size else 1.0,
        interval,
        steps,
    )


def iterate(
    packing: Packing,
    material: MaterialParams,
    dem_params: DEMParams,
    params: PhaseFieldParams,
    control: Control,
    *,
    smallest: np.ndarray,
    patch_radius: float,
    clock: Clock = UNTIMED,
) -> Iteration:
    """One PFDEM iteration of acid dissolution (paper §3).

    1. the dissolvable grains are dissolved on the shared patch (:func:`dissolve`: η rebuilt
       from each polygon, the phase field advanced for the interval that lowers R_eq by
       ``control.depth`` m on average, the new outlines read from the fields);
    2. each grain takes its new outline in its body frame (:func:`pfdem.dem.reshaped`: σ
       kept, the centroid shift turned into the world frame);
    3. grains that vanished or whose R_eq fell below ``smallest`` (D,) m are removed with
       their contacts (:func:`pfdem.dem.kept`);
    4. the DEM relaxes the oedometer to equilibrium.

    ``control`` is that of :func:`dissolve`; ``patch_radius`` (m) sizes the patch
    (:func:`patch`).
    """
    grains, contacts = packing.grains, packing.contacts
    diss = np.flatnonzero(grains.kind == DISSOLVABLE)
    before = polygon.equivalent_radius(polygon.area(grains.shape[diss]))
    result = dissolve(grains.shape[diss], patch(patch_radius, params), params, control, clock)
    with clock("coupling"):
        alive = ~result.gone
        idx = diss[alive]
        turned = polygon.rotate(result.shift[alive][:, None, :], grains.angle[idx])[:, 0]
        grains = dem.reshaped(
            grains,
            idx,
            result.shape[alive],
            grains.position[idx] + turned,
            result.area[alive],
            result.polar_moment[alive],
        )
        after = polygon.equivalent_radius(result.area)
        achieved = float((before - after)[alive].mean()) if alive.any() else control.depth
        keep = np.ones(grains.count, dtype=bool)
        keep[diss[(after < smallest) | result.gone]] = False
        grains, contacts = dem.kept(grains, contacts, keep)
    with clock("dem"):
        relaxed = dem.relax(Packing(grains, packing.walls, contacts), material, dem_params)
    return Iteration(relaxed, result, int((~keep).sum()), achieved)
