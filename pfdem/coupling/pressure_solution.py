"""The pressure-solution PFDEM iteration, shared by the two-grain and the multigrain cases.

The grains' order parameters live on one fixed mesh (shared phase variables, a few grains
per variable) with the solute; the DEM, or an analytic contact, moves the grains between
phase-field intervals and the fields follow them. One iteration (:func:`iterate`), from a
state whose fields sit on the grains' last positions, with the source maps of the interval:

1. ``n_steps`` phase-field steps with the state's E_mec and κ_c maps (:func:`interval`);
2. each grain's field is cut from its variable (:func:`pfdem.coupling.pressure.split`) and
   its η = ½ outline becomes the grain's polygon, at rest, angle 0 (:func:`reshape`);
3. the *mechanics* moves the grains: the DEM to equilibrium (:func:`relaxation`) or the
   contact held at a fixed overlap (:func:`held_contact`); it names the contacts that carry
   E_mec and their elastic energies;
4. every grain's field follows its grain's rigid motion (:func:`follow`);
5. the grains are coloured on their new positions (or keep a variable each), the variables
   are summed back, and the sources of the next interval are made (:func:`sources`): the κ_c
   map (appendix E), the solute moved out of the nodes it cannot stay on (appendix F), the
   E_mec map of the contacts.

Every stage conserves Σ∫η + ∫c to round-off, so the iteration does.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from pfdem import dem
from pfdem import phasefield as pf
from pfdem.config import Config, ConfigError, DEMParams, MaterialParams, PhaseFieldParams
from pfdem.coupling import dem_to_pf, energy, pf_to_dem, pressure
from pfdem.geometry import polygon
from pfdem.state import Contacts, Fields, Grains, Packing, Walls
from pfdem.timing import UNTIMED, Clock


@dataclass(frozen=True)
class Mesh:
    """The fixed phase-field mesh of a run and what is assembled on it once."""

    ctx: pf.Context
    mass_image: np.ndarray  # (ny, nx) m², nodal areas as an image
    structure: np.ndarray  # (ky, kx) bool, the κ_c structuring element
    diffusion: pressure.DiffusionCache  # solute operator of the last κ_c map
    width: float  # m, cosine width of the rebuilt profiles


@functools.lru_cache(maxsize=2)
def mesh(
    extent: tuple[float, float, float, float],
    params: PhaseFieldParams,
    dilation: tuple[float, float],
    probes: tuple[tuple[float, float], ...] | None = None,
) -> Mesh:
    """The mesh of ``extent`` (x₀, x₁, y₀, y₁) m, built once per process (a pure cache: the
    same inputs give the same mesh). ``dilation`` (along x, along y) m is the extent of the
    κ_c structuring element, ``probes`` points (m) where fields are read."""
    ctx = pf.setup(extent, params, probes=None if probes is None else np.array(probes))
    return Mesh(
        ctx,
        pf.to_image(ctx, ctx.mass),
        pressure.structure(ctx, dilation),
        pressure.DiffusionCache(ctx),
        pf.cosine_width(params.gradient_coefficient, params.barrier_height),
    )


@dataclass(frozen=True, slots=True)
class Colouring:
    """Which phase variable holds each grain, and the centres and reaches that split them."""

    variable: np.ndarray  # (G,) int
    centre: np.ndarray  # (G, 2) m
    reach: np.ndarray  # (G,) m, bounding radius + half the cosine width


@dataclass(frozen=True, slots=True)
class Sources:
    """The fields of a state and the source maps of its next interval."""

    fields: Fields  # eta (P, N) shared variables, c (N,)
    colouring: Colouring
    mechanical: np.ndarray  # (N,) J/m³, E_mec
    kappa_c: np.ndarray  # (N,) m²/s
    solute_moved: float  # m², solute moved out of the grains in making them


@dataclass(frozen=True, slots=True)
class Motion:
    """What the mechanics did to the grains."""

    grains: Grains  # after the motion
    pairs: tuple[np.ndarray, np.ndarray, np.ndarray]  # (C,) i, j, U (J): contacts with E_mec
    report: object  # the mechanics' own account (a dem.Stage, or a HeldContact)


Mechanics = Callable[[Grains, np.ndarray], Motion]


@dataclass(frozen=True, slots=True)
class Iteration:
    """One pressure-solution iteration."""

    sources: Sources  # of the moved grains, for the next interval
    shaped: Grains  # the new polygons, before the mechanics moved them
    motion: Motion
    elapsed: float  # s, phase-field time of the interval
    mean_step: float  # s
    interpolation_change: float  # 1, largest relative ∫η change of a move before correction


@dataclass(frozen=True, slots=True)
class Balance:
    """What a state holds of the conserved Σ∫η + ∫c, and what the interval that made it
    changed on the way (SI; recorded every iteration)."""

    eta_integral: float  # m², Σ∫η of the grains
    solute_integral: float  # m², ∫c
    dt_pf: float  # s, mean phase-field step of the interval (0 at build)
    interpolation_change: float  # 1, largest relative ∫η change of a move before correction
    solute_moved: float  # m², solute moved out of the grains

    def record(self) -> dict[str, float]:
        """Its variables of the run file, with ``mass_total`` = Σ∫η + ∫c."""
        return {
            "eta_integral": self.eta_integral,
            "solute_integral": self.solute_integral,
            "mass_total": self.eta_integral + self.solute_integral,
            "dt_pf": self.dt_pf,
            "interpolation_change": self.interpolation_change,
            "solute_moved": self.solute_moved,
        }


def balance(m: Mesh, sources: Sources, it: Iteration | None = None) -> Balance:
    """The :class:`Balance` of ``sources`` after iteration ``it`` (None: the built state)."""
    ctx, fields = m.ctx, sources.fields
    return Balance(
        eta_integral=float((fields.eta * ctx.mass).sum(axis=1).sum()),
        solute_integral=float((ctx.mass * fields.c).sum()),
        dt_pf=it.mean_step if it else 0.0,
        interpolation_change=it.interpolation_change if it else 0.0,
        solute_moved=sources.solute_moved,
    )


def check_mode(config: Config, case: str) -> None:
    """A one-line error unless ``config`` runs the phase field in pressure-solution mode."""
    if config.phasefield.mode != "pressure_solution":
        raise ConfigError(
            f"phasefield.mode must be 'pressure_solution' for this case (start from "
            f"'pfdem defaults {case}')"
        )


def pictures(m: Mesh, fields: Fields) -> dict[str, np.ndarray]:
    """The fields as pictures on the lattice: ``x`` (nx,) m, ``y`` (ny,) m, ``eta``
    (P, ny, nx), one per phase variable, ``solute`` (ny, nx)."""
    ctx = m.ctx
    return {
        "x": ctx.xs,
        "y": ctx.ys,
        "eta": np.stack([pf.to_image(ctx, e) for e in fields.eta]),
        "solute": pf.to_image(ctx, fields.c),
    }


def rebuild(m: Mesh, outlines: np.ndarray) -> np.ndarray:
    """Grain fields (G, N) of world-frame outlines (G, V, 2) m: cosine profiles."""
    return dem_to_pf.rebuild(outlines, m.ctx.x, m.width)


@dataclass(frozen=True, slots=True)
class Calibration:
    """The reference contact that fixes α: two equal disks, one above the other."""

    alpha: float  # E_mec normalisation
    overlap: float  # m, δ
    energy: float  # J, elastic energy U of the contact
    outlines: np.ndarray  # (2, V, 2) m, lower disk first
    eta: np.ndarray  # (2, N) their rebuilt fields


def calibration(
    m: Mesh,
    material: MaterialParams,
    radius: float,
    overlap: float,
    centre: np.ndarray,
    vertices: int,
    level: float,
) -> Calibration:
    """Two ``vertices``-gons of ``radius`` m centred at ``centre`` (2,) m ± (R − δ/2) along
    y, overlapping by δ = ``overlap`` m: their fields on ``m``, the Hertz energy U of the
    contact and the α that gives it the peak E_mec ``level`` J/m³."""
    half = radius - 0.5 * overlap
    centres = np.asarray(centre, dtype=float) + np.array([[0.0, -half], [0.0, half]])
    outlines = polygon.disk(np.full(2, radius), vertices) + centres[:, None, :]
    eta = rebuild(m, outlines)
    u = float(energy.elastic_energy(pressure.hertz_stiffness(material, radius, radius), overlap))
    alpha = energy.calibrate(eta[0], eta[1], u, m.ctx.mass, level=level)
    return Calibration(alpha, overlap, u, outlines, eta)


def pressed_calibration(
    m: Mesh, material: MaterialParams, radius: float, force: float, vertices: int, level: float
) -> Calibration:
    """The :func:`calibration` of two disks of ``radius`` m pressed together by ``force`` N
    (δ = (F/k)^{2/3}), centred on the mesh; a one-line error if they do not fit in it."""
    delta = pressure.calibration_overlap(material, radius, force)
    xs, ys = m.ctx.xs, m.ctx.ys
    height = 2 * (radius - 0.5 * delta + radius + m.width)
    if height > ys[-1] - ys[0] or 2 * radius > xs[-1] - xs[0]:
        raise ConfigError(
            f"the calibration pair of two grains of radius {radius:.3g} m does not fit in the "
            "phase-field mesh of this sample; use a larger sample"
        )
    centre = np.array([0.5 * (xs[0] + xs[-1]), 0.5 * (ys[0] + ys[-1])])
    return calibration(m, material, radius, delta, centre, vertices, level)


def colour(m: Mesh, grains: Grains, margin: float | None) -> Colouring:
    """Variables of ``grains`` on their positions: no two grains within reach (+ ``margin``
    m) share one (:func:`pfdem.coupling.dem_to_pf.assign_variables`); a variable per grain
    when ``margin`` is None."""
    centre = grains.position.copy()
    reach = polygon.lengths(grains.shape).max(axis=-1) + 0.5 * m.width
    if margin is None:
        return Colouring(np.arange(grains.count), centre, reach)
    return Colouring(dem_to_pf.assign_variables(centre, reach, margin), centre, reach)


def sources(
    m: Mesh,
    eta_grains: np.ndarray,
    colouring: Colouring,
    c: np.ndarray,
    pairs: tuple[np.ndarray, np.ndarray, np.ndarray],
    alpha: float,
    params: PhaseFieldParams,
    move_out: bool = True,
) -> Sources:
    """Shared variables of the grain fields ``eta_grains`` (G, N), the κ_c map, the solute
    ``c`` (N,) moved out of the grains (unless ``move_out`` is false) and the E_mec map of the
    contacts ``pairs`` = (i, j, U) (C,) with the run's normalisation ``alpha``."""
    ctx = m.ctx
    shared = pressure.merge(eta_grains, colouring.variable)
    kappa = pressure.kappa_map(ctx, shared, params.solute_diffusivity, m.structure)
    c, moved = pressure.move_solute(ctx, c, kappa, m.mass_image) if move_out else (c, 0.0)
    mech = pressure.mechanical_map(eta_grains, *pairs, alpha, ctx.mass)
    owner = _owner(colouring.variable, len(shared))
    return Sources(Fields(eta=shared, c=c, owner=owner), colouring, mech, kappa, moved)


def _owner(variable: np.ndarray, count: int) -> np.ndarray:
    """The grain of each of ``count`` variables that holds exactly one, −1 for the others."""
    members = np.bincount(variable, minlength=count)
    owner = np.full(count, -1)
    alone = members[variable] == 1
    owner[variable[alone]] = np.flatnonzero(alone)
    return owner


def interval(
    m: Mesh, state: Sources, params: PhaseFieldParams, n_steps: int
) -> tuple[Fields, float, float]:
    """The fields after ``n_steps`` phase-field steps with the state's source maps, the
    elapsed time and the mean step (s)."""
    diffusion = m.diffusion(state.kappa_c)
    tilt = np.broadcast_to(state.mechanical, state.fields.eta.shape)
    fields, diag = pf.advance(
        state.fields, pf.Sources(tilt=tilt, diffusion=diffusion), m.ctx, params, n_steps=n_steps
    )
    elapsed = float(diag.time[-1])
    return fields, elapsed, elapsed / len(diag.dt)


def reshape(
    m: Mesh, grains: Grains, eta_grains: np.ndarray, vertices: int, convex: bool, iteration: int
) -> tuple[Grains, np.ndarray]:
    """The grains whose polygons are the η = ½ outlines of their fields (G, N), at rest,
    angle 0, σ kept; and those outlines (G, V, 2) m in the world frame. ``convex`` takes each
    outline's convex hull at its area (a reflex vertex, e.g. at a neck, would stall the DEM's
    support climbing)."""
    ctx = m.ctx
    found = [
        pf_to_dem.extract(pf.to_image(ctx, e), ctx.xs, ctx.ys, vertices, convex=convex)
        for e in eta_grains
    ]
    for g, outline in enumerate(found):
        if outline is None:
            raise ValueError(
                f"iteration {iteration}: grain {int(grains.ident[g])} has dissolved completely"
            )
    centroid = np.array([o.centroid for o in found])
    outlines = np.stack([o.vertices for o in found])
    at_rest = replace(
        grains,
        angle=np.zeros(grains.count),
        velocity=np.zeros((grains.count, 2)),
        spin=np.zeros(grains.count),
    )
    shaped = dem.reshaped(
        at_rest,
        np.arange(grains.count),
        np.stack([o.vertices - o.centroid for o in found]),
        centroid,
        np.array([o.area for o in found]),
        np.array([o.polar_moment for o in found]),
    )
    return shaped, outlines


def follow(
    m: Mesh, eta_grains: np.ndarray, before: Grains, after: Grains
) -> tuple[np.ndarray, float]:
    """Grain fields (G, N) moved with the rigid motions ``before`` → ``after``
    (:func:`pfdem.coupling.dem_to_pf.follow`, ∫η restored); the largest relative ∫η change of
    the interpolation before its correction."""
    ctx = m.ctx
    moved, worst = np.empty_like(eta_grains), 0.0
    for g in range(len(eta_grains)):
        image, change = dem_to_pf.follow(
            pf.to_image(ctx, eta_grains[g]),
            ctx.xs,
            ctx.ys,
            before.position[g],
            after.position[g],
            float(after.angle[g] - before.angle[g]),
            weights=m.mass_image,
        )
        moved[g] = pf.to_nodal(ctx, image)
        worst = max(worst, change, key=abs)
    return moved, worst


def contact_energies(
    grains: Grains, contacts: Contacts, material: MaterialParams
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(i, j, U) of the grain–grain contacts: U = (2/5)·k·δ^{5/2} J with the Hertz constant of
    the grains' radii (grain–wall contacts carry no E_mec, as in the paper)."""
    pair = contacts.j >= 0
    i, j = contacts.i[pair], contacts.j[pair]
    r = grains.radius
    k = pressure.hertz_stiffness(material, r[i], r[j])
    return i, j, energy.elastic_energy(k, contacts.overlap[pair])


def relaxation(
    walls: Walls,
    contacts: Contacts,
    material: MaterialParams,
    params: DEMParams,
    clock: Clock = UNTIMED,
) -> Mechanics:
    """The DEM as mechanics: the grains relaxed to equilibrium in ``walls`` from the last
    equilibrium's ``contacts`` (its report: the :class:`pfdem.dem.Stage`)."""

    def relax(grains: Grains, outlines: np.ndarray) -> Motion:
        with clock("dem"):
            stage = dem.relax(Packing(grains, walls, contacts), material, params)
        return Motion(stage.grains, contact_energies(stage.grains, stage.contacts, material), stage)

    return relax


@dataclass(frozen=True, slots=True)
class HeldContact:
    """What the held contact measured and did."""

    overlap: float  # m, measured along the line of centres before the move
    approach: float  # m, how much closer the grains were moved
    outlines: np.ndarray  # (2, V, 2) m, the outlines after the move


def centre_line_overlap(outlines: np.ndarray) -> tuple[float, np.ndarray]:
    """Overlap (m) of two outlines (2, V, 2) along their line of centres, and the unit vector
    u from grain 0 to grain 1.

    The overlap is the extent of grain 0 along u beyond the extent of grain 1 along −u,
    max(x₀·u) − min(x₁·u) over the vertices (the original code's measure): it needs no
    star-shaped outline, which the flattened, rough contact of a long run is not.
    """
    c0, c1 = polygon.centroid(outlines)
    u = (c1 - c0) / np.hypot(*(c1 - c0))
    along = outlines[..., 0] * u[0] + outlines[..., 1] * u[1]  # (2, V) m
    return float(np.max(along[0]) - np.min(along[1])), u


def held_contact(overlap: float, elastic_energy: float, separation: bool) -> Mechanics:
    """The analytic contact of two grains as mechanics: each is moved by half the lost
    overlap along the line of centres, so the contact is held at ``overlap`` m (moved apart
    too when it exceeds it, if ``separation``); the contact carries the fixed elastic energy
    ``elastic_energy`` J."""
    pairs = (np.array([0]), np.array([1]), np.array([elastic_energy]))

    def hold(grains: Grains, outlines: np.ndarray) -> Motion:
        measured, u = centre_line_overlap(outlines)
        gain = overlap - measured
        if not separation:
            gain = max(gain, 0.0)
        shift = np.array([0.5 * gain * u, -0.5 * gain * u])  # grain 0 along +u, 1 along −u
        moved = replace(grains, position=grains.position + shift)
        return Motion(moved, pairs, HeldContact(measured, gain, outlines + shift[:, None, :]))

    return hold


def iterate(
    m: Mesh,
    state: Sources,
    grains: Grains,
    mechanics: Mechanics,
    params: PhaseFieldParams,
    *,
    n_steps: int,
    vertices: int,
    convex: bool,
    margin: float | None,
    alpha: float,
    move_out: bool = True,
    iteration: int = 0,
    clock: Clock = UNTIMED,
) -> Iteration:
    """One pressure-solution iteration (module docstring) of the ``grains`` whose fields and
    source maps are ``state``. ``vertices`` per new outline, ``convex`` hulls or not,
    ``margin`` of the colouring (:func:`colour`), ``alpha`` the E_mec normalisation,
    ``move_out`` the solute move-out, ``iteration`` the number of the iteration (messages)."""
    with clock("pf"):
        fields, elapsed, mean_step = interval(m, state, params, n_steps)
    with clock("coupling"):
        c = state.colouring
        eta_grains = pressure.split(fields.eta, c.variable, c.centre, c.reach, m.ctx.x)
        shaped, outlines = reshape(m, grains, eta_grains, vertices, convex, iteration)
    motion = mechanics(shaped, outlines)
    with clock("coupling"):
        eta_grains, change = follow(m, eta_grains, shaped, motion.grains)
        made = sources(
            m,
            eta_grains,
            colour(m, motion.grains, margin),
            fields.c,
            motion.pairs,
            alpha,
            params,
            move_out,
        )
    return Iteration(made, shaped, motion, elapsed, mean_step, change)
