"""The paper's initial oedometer sample: random disks, loaded, then discretised and reloaded.

=========  ==================================================================
symbol     meaning
=========  ==================================================================
N, N_d     number of grains, of dissolvable grains
f          dissolvable surface fraction S_d/(S_d + S_u)
Ā_u, Ā_d   mean grain area of the undissolvable / dissolvable PSD, m²
L̄          number mean of R (disks) and L/2 (squares), m
W          box width 2·L̄·√(N/a) with a = ``box_factor`` (the paper's rule, H/W ≈ 0.55–0.6)
F_top      line force 4·Y·R̄_u/2000 (N/m) times W, N
σ          areal density 4/3·ρ·R̄ (disk population) or ρ·L̄ (squares), kg/m²
=========  ==================================================================

Procedure (paper §3.1): N_d = round(f·N·Ā_u/(f·Ā_u + (1 − f)·Ā_d)); class counts by the
number fractions (largest remainder); every grain is a disk, squares as their circumscribed
disk; random sequential addition in a loose box of height N·``loose_factor``·(2L̄)²/W, largest
first, the box growing by 5 % whenever a grain finds no place in 5000 draws; a first
frictionless loading to equilibrium under F_top; then (``discretise``) each disk becomes an
``n_vertices``-gon inscribed in it with a random phase and each square replaces its disk with a
random orientation, and a second frictionless loading. Every draw comes from ``rng``.
``undissolvable_shape: disk`` keeps the undissolvable grains exact disks through the second
loading and after (the same draws; the inscribed polygon is their outline for output only):
they never change shape, and their contacts are then exact and cheaper.

Loading frictionless locks in a k0 near 0.8–1 (a frictionless packing keeps a macroscopic
friction angle of ~5°) that the first rearrangements with friction relax; ``preparation:
frictional`` loads with the run's friction instead, for a sample that starts near the at-rest
state of a frictional packing.

The top wall moves at most ``dem.loading_servo_step``·R̄ per step while loading: that sets
the cost of a build, not its packing (docs/measurements.md, *Sample build*).
"""

from __future__ import annotations

import dataclasses
import logging
import time
from dataclasses import dataclass
from typing import get_args

import numpy as np

from pfdem.config import DEMParams, MaterialParams, Preparation, SampleParams
from pfdem.dem.engine import Stage, relax
from pfdem.dem.grains import as_disks, disks, polygons
from pfdem.dem.measure import measure
from pfdem.dem.walls import oedometer
from pfdem.geometry import polygon
from pfdem.resources import GRAIN_BYTES_PER_VERTEX, check_fits
from pfdem.state import DISSOLVABLE, UNDISSOLVABLE, Contacts, Given, Grains, Packing, Walls

log = logging.getLogger(__name__)


@dataclass(frozen=True, slots=True)
class Sample:
    """A loaded oedometer sample and the stages that made it."""

    grains: Grains
    walls: Walls
    contacts: Contacts
    square: np.ndarray  # (G,) bool   grains generated as squares (side = size)
    size: np.ndarray  # (G,) m        drawn radius (disks) or side (squares)
    stages: tuple[Stage, ...]  # first loading, then (if discretised) the second

    @property
    def converged(self) -> bool:
        """Every loading reached equilibrium."""
        return all(s.converged for s in self.stages)

    @property
    def packing(self) -> Packing:
        return Packing(self.grains, self.walls, self.contacts)


def class_counts(n: int, fractions: np.ndarray) -> np.ndarray:
    """Integer counts summing to n, closest to n·fractions (largest remainder)."""
    fractions = np.asarray(fractions, float)
    if n < 0 or np.any(fractions < 0.0) or not np.isclose(fractions.sum(), 1.0):
        raise ValueError(f"class fractions must be ≥ 0 and sum to 1, got {fractions.tolist()}")
    exact = n * fractions
    counts = np.floor(exact).astype(int)
    counts[np.argsort(counts - exact, kind="stable")[: n - counts.sum()]] += 1  # ties: first class
    return counts


def dissolvable_count(
    n: int, fraction: float, mean_area_undissolvable: float, mean_area_dissolvable: float
) -> int:
    """N_d such that the dissolvable grains hold ``fraction`` of the grain surface."""
    au, ad = mean_area_undissolvable, mean_area_dissolvable
    return int(round(fraction * n * au / (fraction * au + (1.0 - fraction) * ad)))


def _place(radius: np.ndarray, width: float, height: float, rng: np.random.Generator):
    """Random sequential addition of disks (largest first) in [0, W] × [0, H]."""
    centres = np.zeros((radius.shape[0], 2))
    placed = np.zeros(radius.shape[0], bool)
    for g in np.argsort(-radius, kind="stable"):
        r = radius[g]
        while True:
            lo = np.array([r, r])
            hi = np.array([width - r, height - r])
            if np.any(hi <= lo):
                height *= 1.05
                continue
            trial = lo + rng.random((5000, 2)) * (hi - lo)
            others, rad = centres[placed], radius[placed]
            for c in trial:
                if not np.any(((others - c) ** 2).sum(axis=1) < (rad + r) ** 2):
                    break
            else:
                height *= 1.05
                continue
            centres[g], placed[g] = c, True
            break
    return centres, height


def _load(what: str, grains: Grains, walls: Walls, material, loading, steps, known=None):
    """One loading of the build (:func:`pfdem.dem.engine.relax`), logged as it starts and
    with its steps, k0 and convergence when it ends."""
    log.info("sample: %s, at most %d steps", what, steps)
    started = time.perf_counter()
    stage = relax(Packing(grains, walls, Contacts.empty()), material, loading, steps, known)
    log.info(
        "sample: %s done: %d steps, k0 %.3g, %s, %.1f s",
        what.partition(" (")[0],
        stage.steps,
        measure(stage.grains, stage.walls, stage.contacts).k0,
        "converged" if stage.converged else "NOT converged",
        time.perf_counter() - started,
    )
    return stage


def _loading_params(dem: DEMParams, preparation: str) -> DEMParams:
    """The DEM parameters of the build's loadings: the loading servo step, and no friction
    for the paper's ``frictionless`` preparation."""
    if preparation not in get_args(Preparation):
        raise ValueError(f"preparation must be one of {get_args(Preparation)}, got {preparation!r}")
    loading = dataclasses.replace(dem, servo_step=dem.loading_servo_step)
    if preparation == "frictionless":
        loading = dataclasses.replace(loading, friction_grain_grain=0.0, friction_grain_wall=0.0)
    return loading


def from_grains(
    material: MaterialParams,
    dem: DEMParams,
    rng: np.random.Generator,
    params: SampleParams,
    given: Given,
    *,
    discretise: bool = True,
    n_vertices: int = 80,
) -> Sample:
    """Load the ``given`` grains instead of drawing them: the box is their extent, the top
    line force ``line_force_factor``·Y·R̄_u N/m with R̄_u the mean (equivalent) radius of the
    undissolvable grains (of all, if none), the areal density 4/3·ρ·R̄ of each kind. Disks
    are loaded, then (``discretise``) turned into inscribed ``n_vertices``-gons with random
    phases and loaded again; outlines are loaded once as they are. The size classes and the
    dissolvable population of ``params`` are not used (the kinds are the file's)."""
    loading = _loading_params(dem, params.preparation)
    if given.outlines is not None:
        vertices = given.outlines
        radius = polygon.equivalent_radius(polygon.area(vertices))
        lo, hi = vertices.min(axis=(0, 1)), vertices.max(axis=(0, 1))
    else:
        radius = given.radius
        lo = (given.position - radius[:, None]).min(axis=0)
        hi = (given.position + radius[:, None]).max(axis=0)
    check_fits(
        given.count * n_vertices * GRAIN_BYTES_PER_VERTEX, f"a sample of {given.count} grains"
    )
    undissolvable = given.kind == UNDISSOLVABLE
    r_u = float(radius[undissolvable].mean() if undissolvable.any() else radius.mean())
    sigma = np.zeros(given.count)
    for k in (UNDISSOLVABLE, DISSOLVABLE):
        if np.any(given.kind == k):
            sigma[given.kind == k] = 4.0 / 3.0 * material.density * radius[given.kind == k].mean()
    width = float(hi[0] - lo[0])
    top_force = params.line_force_factor * material.young_modulus * r_u * width
    walls = oedometer(float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1]), top_force)
    log.info(
        "sample: %d grains read (%d dissolvable) in a box of %.3g × %.3g mm, top force %.3g N",
        given.count,
        int((~undissolvable).sum()),
        1e3 * width,
        1e3 * float(hi[1] - lo[1]),
        top_force,
    )
    none = np.zeros(given.count, bool)
    if given.outlines is not None:
        grains = polygons(given.outlines, sigma, given.kind)
        only = _load(
            f"loading 1 of 1 (outlines, {params.preparation})",
            grains,
            walls,
            material,
            loading,
            params.loading_steps,
        )
        return Sample(only.grains, only.walls, only.contacts, none, radius, (only,))
    loadings = 2 if discretise else 1
    first = _load(
        f"loading 1 of {loadings} (disks, {params.preparation})",
        disks(given.position, radius, sigma, given.kind),
        walls,
        material,
        loading,
        params.loading_steps,
    )
    if not discretise:
        return Sample(first.grains, first.walls, first.contacts, none, radius, (first,))
    phase = rng.uniform(0.0, 2 * np.pi / n_vertices, given.count)
    outline = polygon.disk(radius, n_vertices, phase) + first.grains.position[:, None, :]
    grains = polygons(outline, sigma, given.kind, first.grains.ident)
    exact = params.undissolvable_shape == "disk"
    if exact:
        grains = as_disks(grains, undissolvable, radius)
    shapes = f"{n_vertices}-gons" + (", the undissolvable as exact disks" if exact else "")
    second = _load(
        f"loading 2 of 2 ({shapes}, {params.preparation})",
        grains,
        first.walls,
        material,
        loading,
        params.loading_steps,
        first.contacts,
    )
    return Sample(second.grains, second.walls, second.contacts, none, radius, (first, second))


def generate(
    material: MaterialParams,
    dem: DEMParams,
    rng: np.random.Generator,
    params: SampleParams,
    *,
    discretise: bool = True,
    n_vertices: int = 80,
) -> Sample:
    """Generate and load a sample (module docstring) of ``params`` (sizes in m; the line
    force on the top wall is ``line_force_factor``·Y·R̄_u N/m). Without ``discretise`` the grains
    stay exact disks after the first loading (squares are then not allowed); with it they
    become ``n_vertices``-gons. ``loading_steps`` caps each loading (the first one compacts the
    loose packing by about half its height). ``preparation``: the paper's ``frictionless``
    loadings (friction switched on afterwards by the case), or ``frictional`` ones with the
    run's own grain–grain and grain–wall friction."""
    p = params
    n_grains, dissolvable_fraction, shape = p.grains, p.dissolvable_fraction, p.dissolvable_shape
    loading = _loading_params(dem, p.preparation)
    if shape not in ("disk", "square"):
        raise ValueError(f"dissolvable_shape must be 'disk' or 'square', got {shape!r}")
    if shape == "square" and not discretise:
        raise ValueError("square grains need discretise=True")
    if not 0.0 <= dissolvable_fraction < 1.0:
        raise ValueError(f"dissolvable_fraction must be in [0, 1), got {dissolvable_fraction}")
    check_fits(n_grains * n_vertices * GRAIN_BYTES_PER_VERTEX, f"a sample of {n_grains} grains")
    ru, pu = np.asarray(p.radii, float), np.asarray(p.fractions, float)
    sd, pd = np.asarray(p.dissolvable_sizes, float), np.asarray(p.dissolvable_fractions, float)
    if ru.shape != pu.shape or sd.shape != pd.shape or np.any(ru <= 0) or np.any(sd <= 0):
        raise ValueError("each PSD needs as many positive sizes as fractions")
    square = shape == "square"
    area_u = float(np.pi * (pu * ru**2).sum())
    area_d = float((pd * sd**2).sum() * (1.0 if square else np.pi))
    n_d = dissolvable_count(n_grains, dissolvable_fraction, area_u, area_d)
    size = np.concatenate(
        [np.repeat(ru, class_counts(n_grains - n_d, pu)), np.repeat(sd, class_counts(n_d, pd))]
    )
    kind = np.where(np.arange(n_grains) < n_grains - n_d, UNDISSOLVABLE, DISSOLVABLE)
    is_square = (kind == DISSOLVABLE) & square
    radius = np.where(is_square, size / np.sqrt(2.0), size)
    rho = material.density
    sigma_u = 4.0 / 3.0 * rho * float((pu * ru).sum())
    sigma_d = rho * float((pd * sd).sum()) * (1.0 if square else 4.0 / 3.0)
    sigma = np.where(kind == DISSOLVABLE, sigma_d, sigma_u)
    length = np.where(is_square, size / 2.0, size).mean()
    width = 2.0 * length * np.sqrt(n_grains / p.box_factor)
    loose_height = n_grains * p.loose_factor * (2 * length) ** 2 / width
    centres, height = _place(radius, width, loose_height, rng)
    top_force = p.line_force_factor * material.young_modulus * float((pu * ru).sum()) * width
    log.info(
        "sample: %d grains%s placed in a loose box of %.3g × %.3g mm, top force %.3g N",
        n_grains,
        f" ({n_d} dissolvable)" if n_d else "",
        1e3 * width,
        1e3 * height,
        top_force,
    )
    walls = oedometer(0.0, width, 0.0, height, top_force)
    loadings = 2 if discretise else 1
    first = _load(
        f"loading 1 of {loadings} (disks, {p.preparation})",
        disks(centres, radius, sigma, kind),
        walls,
        material,
        loading,
        p.loading_steps,
    )
    if not discretise:
        return Sample(first.grains, first.walls, first.contacts, is_square, size, (first,))
    pos = first.grains.position
    outline = np.where(
        is_square[:, None, None],
        polygon.square(size, n_vertices, rng.uniform(0.0, np.pi / 2, n_grains)),
        polygon.disk(radius, n_vertices, rng.uniform(0.0, 2 * np.pi / n_vertices, n_grains)),
    )
    grains = polygons(outline + pos[:, None, :], sigma, kind, first.grains.ident)
    exact = p.undissolvable_shape == "disk"
    if exact:
        grains = as_disks(grains, kind == UNDISSOLVABLE, radius)
    # the polygons start without contact history; their overlaps are the first loading's own
    shapes = f"{n_vertices}-gons" + (" and squares" if square else "")
    shapes += ", the undissolvable as exact disks" if exact else ""
    second = _load(
        f"loading 2 of 2 ({shapes}, {p.preparation})",
        grains,
        first.walls,
        material,
        loading,
        p.loading_steps,
        first.contacts,
    )
    return Sample(second.grains, second.walls, second.contacts, is_square, size, (first, second))
