"""Pressure solution in a 30-grain oedometer under a constant top force (paper §4, Table 3).

Sample: disks of the paper's PSD (R̄ = 350 µm) in a box of width W = 2R̄√(0.6·N), generated
and loaded as in the acid case (:func:`pfdem.dem.sample.generate`), turned into 80-gons, then
relaxed with friction under the top line force ``line_force_factor``·Y·R̄ N/m (Table 3's
4·Y·R̄/1000; the original code applied five times more). Every grain takes part in pressure
solution (kind DISSOLVABLE). The phase-field mesh is the box ± ``mesh_margin``·R̄, fixed for
the run.

One iteration is :func:`pfdem.coupling.pressure_solution.iterate` with the DEM as mechanics:
``pf_steps`` phase-field steps, then the DEM relaxes the new polygons under the
force-controlled top wall; E_mec comes from every grain–grain contact (the walls carry none,
as in the paper). So a record holds one instant: the time after the interval, the strain,
stresses and compacities of the equilibrium that followed it, the sphericities of its
outlines.

The load of the original code, the overlaps the phase field makes, the calibration of α and
how Table 3 maps to SI:
``docs/case_notes/pressure_solution_multigrain.rst`` (shown with the case in the
documentation).

=========  ==================================================================
symbol     meaning
=========  ==================================================================
R̄          number-mean radius of the PSD, m
W, H₀      box width, box height of the built equilibrium, m
σ_I        top line force, N/m
ρ_g        reach of grain g: bounding radius + half the cosine width, m
α          E_mec normalisation (calibrated at build)
η_g        grain g's own field, cut from its shared phase variable
=========  ==================================================================
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from pfdem import dem
from pfdem.cases import iteration_progress, no_criterion, oedometer, width_length_param
from pfdem.config import Config, SampleParams, param
from pfdem.coupling import pressure_solution as ps
from pfdem.dem.walls import box
from pfdem.geometry import polygon
from pfdem.geometry.sphericity import INDICES, WidthLength, sphericity_indices, sphericity_record
from pfdem.state import DISSOLVABLE
from pfdem.timing import UNTIMED, Clock

_TABLE_3 = {
    "phasefield.mode": "pressure_solution",
    "phasefield.mobility": 1.0,
    "phasefield.gradient_coefficient": 1e-14,
    "phasefield.barrier_height": 1.25e-6,
    "phasefield.chemical_coefficient": 0.5,
    "phasefield.solute_diffusivity": 5e-11,
    "phasefield.dt": 0.01,
    "phasefield.dt_control": "levels",
    "phasefield.level_thresholds": [0.07, 0.15, 0.25],
    "phasefield.nodes_per_width": 4.0,
    "dem.overlap_limit": 0.6,
}
DEFAULTS = {**_TABLE_3, "run.max_iterations": 50}
PROFILES = {
    "quick": {"case_params.sample.grains": 8, "run.max_iterations": 10},
    "paper": {},
}


@dataclass(frozen=True, slots=True)
class Params:
    """Sample, load, coupling and calibration of the multigrain pressure solution (Table 3)."""

    sample: SampleParams = oedometer.sample_section(
        grains=30, box_factor=1.0 / 0.6, line_force_factor=0.004
    )
    vertices: int = param(80, "1", "vertices per grain outline", ge=8)
    mesh_margin: float = param(
        0.1, "1", "phase-field mesh = box ± mesh_margin·R̄ (Table 3: 0.1)", ge=0.0
    )
    pf_steps: int = param(8, "1", "phase-field steps per iteration (Table 3: 8)", ge=1)
    dilation: float = param(
        48e-6,
        "m",
        "side of the square κ_c structuring element (the original's 3 × 3 nodes at 24 µm)",
        ge=0.0,
    )
    colouring_margin: float = param(
        0.5,
        "1",
        "extra clearance / R̄ between the reaches of grains that may share a phase variable",
        gt=0.0,
    )
    calibration_level: float = param(
        0.06, "J/m3", "peak E_mec of the calibration contact, which fixes α (Table 3)", gt=0.0
    )
    width_length: WidthLength = width_length_param()


@dataclass(frozen=True, slots=True)
class State(oedometer.Equilibrium):
    """Checkpointed state: the equilibrium, the fields on it (shared phase variables,
    ``sources.colouring`` says which grains each holds) and the maps of the next interval."""

    time: float  # s, phase-field time
    sources: ps.Sources
    extent: np.ndarray  # (4,) m   mesh x_min, x_max, y_min, y_max
    alpha: float
    calibration_overlap: float  # m
    sphericity: np.ndarray  # (G, 5) 1, of the outlines, indices in INDICES order
    balance: ps.Balance


def mesh(state: State, config: Config) -> ps.Mesh:
    """The run's phase-field mesh (the box of the built sample ± the margin)."""
    d = config.case_params.dilation
    return ps.mesh(tuple(float(v) for v in state.extent), config.phasefield, (d, d))


def _mean_radius(p: Params) -> float:
    return float(np.sum(np.multiply(p.sample.radii, p.sample.fractions)))


def _check(config: Config) -> None:
    p = config.case_params
    ps.check_mode(config, "pressure_solution_multigrain")
    oedometer.check_sample(p.sample, "every grain of this case takes part in pressure solution")


def build(config: Config, clock: Clock = UNTIMED) -> State:
    """Generate, load and relax the sample; rebuild the grain fields; calibrate α; colour
    and make the source maps of the first interval."""
    _check(config)
    p = config.case_params
    with clock("dem"):
        stage, built = oedometer.relaxed_sample(config, p.sample, p.vertices)
    g = stage.grains
    grains = replace(
        g,
        kind=np.full(g.count, DISSOLVABLE),
        velocity=np.zeros_like(g.velocity),
        spin=np.zeros_like(g.spin),
    )
    x0, x1, y0, y1 = box(stage.walls)
    r = _mean_radius(p)
    margin = p.mesh_margin * r
    extent = np.array([x0 - margin, x1 + margin, y0 - margin, y1 + margin])
    with clock("coupling"):
        m = ps.mesh(tuple(extent.tolist()), config.phasefield, (p.dilation, p.dilation))
        outlines = dem.world_vertices(grains)
        force = p.sample.line_force_factor * config.material.young_modulus * r * 2.0 * r
        cal = ps.pressed_calibration(m, config.material, r, force, p.vertices, p.calibration_level)
        pairs = ps.contact_energies(grains, stage.contacts, config.material)
        colouring = ps.colour(m, grains, p.colouring_margin * r)
        sources = ps.sources(
            m,
            ps.rebuild(m, outlines),
            colouring,
            np.zeros(m.ctx.n_nodes),
            pairs,
            cal.alpha,
            config.phasefield,
        )
    return State.built(
        replace(stage, packing=replace(stage.packing, grains=grains)),
        built,
        time=0.0,
        sources=sources,
        extent=extent,
        alpha=cal.alpha,
        calibration_overlap=cal.overlap,
        sphericity=sphericity_indices(outlines, p.width_length),
        balance=ps.balance(m, sources),
    )


def step(state: State, config: Config, clock: Clock = UNTIMED) -> State:
    """One pressure-solution iteration with the DEM as mechanics
    (:func:`pfdem.coupling.pressure_solution.iterate`)."""
    p = config.case_params
    m = mesh(state, config)
    it = ps.iterate(
        m,
        state.sources,
        state.grains,
        ps.relaxation(state.walls, state.contacts, config.material, config.dem, clock),
        config.phasefield,
        n_steps=p.pf_steps,
        vertices=p.vertices,
        convex=True,
        margin=p.colouring_margin * _mean_radius(p),
        alpha=state.alpha,
        iteration=state.iteration + 1,
        clock=clock,
    )
    return state.relaxed(
        it.motion.report,
        time=state.time + it.elapsed,
        sources=it.sources,
        sphericity=sphericity_indices(dem.world_vertices(it.shaped), p.width_length),
        balance=ps.balance(m, it.sources, it),
    )


done, progress = no_criterion, iteration_progress


def record(state: State) -> dict[str, float]:
    """Per-iteration scalars (names and units of :mod:`pfdem.io.schema`)."""
    mean = state.sphericity.mean(axis=0)
    return {
        "iteration": state.iteration,
        "time": state.time,
        **state.observables(),
        **state.balance.record(),
        "phase_variables": len(state.sources.fields.eta),
        **sphericity_record("mean_sphericity_", mean),
    }


def snapshot(state: State) -> dict[str, np.ndarray]:
    out = state.snapshot()
    out["phase_variable"] = state.sources.colouring.variable
    for k, name in enumerate(INDICES):
        out[f"grain_sphericity_{name}"] = state.sphericity[:, k]
    return out


def fields(state: State, config: Config) -> dict[str, np.ndarray]:
    """The lattice ``x`` (nx,) m, ``y`` (ny,) m, the shared phase variables' η (P, ny, nx)
    (grain g is held by variable ``phase_variable[g]`` of the snapshot) and the solute c
    (ny, nx) of the state."""
    return ps.pictures(mesh(state, config), state.sources.fields)


def static(state: State) -> dict[str, np.ndarray]:
    g = state.grains
    return {"kind": g.kind, "initial_radius": polygon.equivalent_radius(polygon.area(g.shape))}
