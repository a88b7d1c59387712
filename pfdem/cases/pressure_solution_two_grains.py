"""Pressure solution between two equal disks held at a constant overlap (paper §4, Table 2).

Two grains of radius R sit one above the other on the line x = 0, their outlines overlapping
by δ (10 % of R). One iteration is :func:`pfdem.coupling.pressure_solution.iterate` with the
analytic contact as mechanics (:func:`~pfdem.coupling.pressure_solution.held_contact`, the
"analytic DEM"): ``pf_steps`` phase-field steps, then the overlap δ_m of the η = ½ outlines
is measured along the line of centres and the grains move back to δ (only closer unless
``separation``), their fields with them.

How the original code ran this case, the calibration of α, why the grains only approach by
default, the creep exponent to expect and how Table 2 maps to SI:
``docs/case_notes/pressure_solution_two_grains.rst`` (shown with the case in the
documentation).

======  ==============================================================
symbol  meaning
======  ==============================================================
R       initial grain radius, m
δ       imposed overlap of the outlines along the line of centres, m
δ_m     measured overlap after the phase-field interval, m
U       elastic energy (2/5)kδ^{5/2} of the contact (Hertz stiffness k), J
α       E_mec normalisation (calibrated at build)
c       solute concentration, 1
======  ==============================================================
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from pfdem import dem
from pfdem.cases import iteration_progress, no_criterion, width_length_param
from pfdem.config import Config, ConfigError, param
from pfdem.coupling import pressure_solution as ps
from pfdem.geometry import polygon
from pfdem.geometry.sphericity import WidthLength, sphericity_indices, sphericity_record
from pfdem.state import DISSOLVABLE, Grains
from pfdem.timing import UNTIMED, Clock

_TABLE_2 = {
    "phasefield.mode": "pressure_solution",
    "phasefield.mobility": 1.0,
    "phasefield.gradient_coefficient": 1e-14,
    "phasefield.barrier_height": 6.3e-5,
    "phasefield.chemical_coefficient": 0.5,
    "phasefield.solute_diffusivity": 5e-11,
    "phasefield.dt": 0.2,
    "phasefield.dt_control": "levels",
    "phasefield.level_thresholds": [0.025, 0.05, 0.075],
}
DEFAULTS = {**_TABLE_2, "phasefield.nodes_per_width": 8.0, "run.max_iterations": 200}
PROFILES = {
    "quick": {"phasefield.nodes_per_width": 4.0, "run.max_iterations": 20},
    "paper": {},
}


@dataclass(frozen=True, slots=True)
class Params:
    """Two equal disks at a held overlap (paper §4, Table 2)."""

    radius: float = param(100e-6, "m", "initial radius R of both grains", gt=0.0)
    overlap: float = param(
        0.1, "1", "imposed overlap δ along the line of centres / R", gt=0.0, lt=1.0
    )
    domain: tuple[float, float] = param(
        (1.3, 2.1),
        "1",
        "half-sizes of the mesh rectangle / R: across (x) and along (y) the line of centres",
        gt=0.0,
    )
    vertices: int = param(80, "1", "vertices of each grain outline", ge=8)
    pf_steps: int = param(6, "1", "phase-field steps per iteration (Table 2: 6)", ge=1)
    dilation: tuple[float, float] = param(
        (24e-6, 12e-6),
        "m",
        "extent of the κ_c structuring element along and across the "
        "contact plane (the original's 10 × 6 nodes)",
        ge=0.0,
    )
    separation: bool = param(
        False,
        "-",
        "also move the grains apart when the measured overlap exceeds δ (the original code)",
    )
    calibration_level: float = param(
        0.2, "J/m3", "peak E_mec of the initial contact, which fixes α (stability level)", gt=0.0
    )
    move_out: bool = param(
        True, "-", "move the solute out of nodes the grains come to cover (false: the original)"
    )
    width_length: WidthLength = width_length_param()


@dataclass(frozen=True, slots=True)
class Measures:
    """What one iteration records besides the conserved quantities (SI)."""

    vertical_strain: float  # 1
    overlap_measured: float  # m, before the grains were moved
    contact_area: float  # m, chord between the outline crossings
    energy_mechanical_centre: float  # J/m³
    energy_chemical_centre: float  # J/m³
    sphericity: np.ndarray  # (5,) 1, grain 0, indices in sphericity.INDICES order


@dataclass(frozen=True, slots=True)
class State:
    """Checkpointed state: the two grains, their fields and sources, what was measured."""

    iteration: int
    radius: float  # m, initial radius R
    time: float  # s
    approach: float  # m, cumulative rigid approach of the grains
    alpha: float  # E_mec normalisation
    elastic_energy: float  # J, U of the imposed contact
    grains: Grains  # the two grains at their last positions
    sources: ps.Sources  # eta (2, N), c (N,) and the maps of the next interval
    outlines: np.ndarray  # (2, V, 2) m  world frame, as extracted and moved
    balance: ps.Balance
    measures: Measures


def mesh(config: Config) -> ps.Mesh:
    """The mesh rectangle ±``domain``·R around the contact, probed at its centre."""
    p = config.case_params
    r = p.radius
    extent = (-p.domain[0] * r, p.domain[0] * r, -p.domain[1] * r, p.domain[1] * r)
    return ps.mesh(extent, config.phasefield, tuple(p.dilation), probes=((0.0, 0.0),))


def _check(config: Config, width: float) -> None:
    p = config.case_params
    ps.check_mode(config, "pressure_solution_two_grains")
    half = 0.5 * width
    reach_along = (1.0 - 0.5 * p.overlap) + 1.0 + half / p.radius
    reach_across = 1.0 + half / p.radius
    if p.domain[1] <= reach_along or p.domain[0] <= reach_across:
        raise ConfigError(
            f"case_params.domain = {list(p.domain)} does not hold the grains and their "
            f"interfaces; needs more than [{reach_across:.3g}, {reach_along:.3g}]"
        )


def _measures(
    m: ps.Mesh,
    config: Config,
    sources: ps.Sources,
    outlines: np.ndarray,
    approach: float,
    overlap: float,
) -> Measures:
    p = config.case_params
    d0 = (2.0 - p.overlap) * p.radius
    centre_c = float((m.ctx.probes @ sources.fields.c)[0])
    return Measures(
        vertical_strain=approach / (d0 + 2.0 * p.radius),
        overlap_measured=overlap,
        contact_area=polygon.crossing_chord(outlines[0], outlines[1]),
        energy_mechanical_centre=float((m.ctx.probes @ sources.mechanical)[0]),
        energy_chemical_centre=config.phasefield.chemical_coefficient * centre_c,
        sphericity=sphericity_indices(outlines[0], p.width_length),
    )


def build(config: Config, clock: Clock = UNTIMED) -> State:
    """Two cosine-profile disks overlapping by δ on the line x = 0, no solute; α calibrated
    on them."""
    p = config.case_params
    m = mesh(config)
    _check(config, m.width)
    with clock("coupling"):
        cal = ps.calibration(
            m,
            config.material,
            p.radius,
            p.overlap * p.radius,
            np.zeros(2),
            p.vertices,
            p.calibration_level,
        )
        sigma = 4.0 / 3.0 * config.material.density * p.radius
        grains = dem.polygons(cal.outlines, sigma, np.full(2, DISSOLVABLE))
        pairs = (np.array([0]), np.array([1]), np.array([cal.energy]))
        sources = ps.sources(
            m,
            cal.eta,
            ps.colour(m, grains, None),
            np.zeros(m.ctx.n_nodes),
            pairs,
            cal.alpha,
            config.phasefield,
            move_out=False,
        )
    overlap, _ = ps.centre_line_overlap(cal.outlines)
    measures = _measures(m, config, sources, cal.outlines, 0.0, overlap)
    return State(
        0,
        p.radius,
        0.0,
        0.0,
        cal.alpha,
        cal.energy,
        grains,
        sources,
        cal.outlines,
        ps.balance(m, sources),
        measures,
    )


def step(state: State, config: Config, clock: Clock = UNTIMED) -> State:
    """One pressure-solution iteration with the contact held at δ as mechanics
    (:func:`pfdem.coupling.pressure_solution.iterate`)."""
    p = config.case_params
    m = mesh(config)
    it = ps.iterate(
        m,
        state.sources,
        state.grains,
        ps.held_contact(p.overlap * p.radius, state.elastic_energy, p.separation),
        config.phasefield,
        n_steps=p.pf_steps,
        vertices=p.vertices,
        convex=False,
        margin=None,
        alpha=state.alpha,
        move_out=p.move_out,
        iteration=state.iteration + 1,
        clock=clock,
    )
    held = it.motion.report
    approach = state.approach + held.approach
    return replace(
        state,
        iteration=state.iteration + 1,
        time=state.time + it.elapsed,
        approach=approach,
        grains=it.motion.grains,
        sources=it.sources,
        outlines=held.outlines,
        balance=ps.balance(m, it.sources, it),
        measures=_measures(m, config, it.sources, held.outlines, approach, held.overlap),
    )


done, progress = no_criterion, iteration_progress


def record(state: State) -> dict[str, float]:
    m = state.measures
    return {
        "iteration": state.iteration,
        "time": state.time,
        "vertical_strain": m.vertical_strain,
        "overlap_measured": m.overlap_measured,
        "contact_area": m.contact_area,
        **state.balance.record(),
        "energy_mechanical_centre": m.energy_mechanical_centre,
        "energy_chemical_centre": m.energy_chemical_centre,
        "energy_total_centre": m.energy_mechanical_centre - m.energy_chemical_centre,
        **sphericity_record("sphericity_", m.sphericity),
    }


def snapshot(state: State) -> dict[str, np.ndarray]:
    return {
        "grain_id": np.arange(2),
        "snapshot_iteration": state.iteration,
        "position": polygon.centroid(state.outlines),
        "vertices": state.outlines,
    }


def fields(state: State, config: Config) -> dict[str, np.ndarray]:
    """The lattice ``x`` (nx,) m, ``y`` (ny,) m, both grains' η (2, ny, nx) (phase variable
    j holds grain j) and the solute c (ny, nx) of the state."""
    return ps.pictures(mesh(config), state.sources.fields)


def static(state: State) -> dict[str, np.ndarray]:
    return {"kind": np.ones(2, dtype=int), "initial_radius": np.full(2, state.radius)}
