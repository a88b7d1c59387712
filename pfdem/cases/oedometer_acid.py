"""Acid dissolution of disk or square grains in an oedometer under constant load (paper §3).

Sample (paper Table 1): undissolvable disks and a population of dissolvable disks or squares
(by surface fraction, with their own size distribution), generated as circumscribed disks,
loaded, discretised into polygons (squares replace their circumscribed disks) and loaded
again; the top wall holds the line force 4·Y·R̄/2000 N/m.

One iteration is :func:`pfdem.coupling.acid.iterate`: every dissolvable grain dissolves by
``size_step``·R̄_d,0 of equivalent radius, those below ``min_size`` of their initial one are
removed, the oedometer relaxes to equilibrium. Why the default acid energy keeps squares
square: ``docs/case_notes/oedometer_acid.rst`` (shown with the case in the documentation).

The run stops when ``target_dissolved`` of the initial dissolvable surface has dissolved.
``dissolve: false`` is the no-dissolution control: the same relaxations with nothing
dissolved, stopped when the schedule would have dissolved ``target_dissolved``. Both record
the scheduled fraction f_s, so the control is a curve beside the dissolution run.

=========  ==================================================================
symbol     meaning
=========  ==================================================================
R_eq       equivalent radius √(A/π) of a grain, m
R̄_d,0      initial mean equivalent radius of the dissolvable grains, m
f_d        dissolved fraction of the initial dissolvable surface
f_s        the f_d of the schedule: each R_eq,0 less n·size_step·R̄_d,0 after n iterations,
           0 below ``min_size``·R_eq,0
H₀         box height of the built (iteration 0) equilibrium, m
=========  ==================================================================
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from pfdem import dem
from pfdem.cases import oedometer
from pfdem.config import Config, ConfigError, SampleParams, param
from pfdem.coupling import acid
from pfdem.geometry import polygon
from pfdem.state import DISSOLVABLE
from pfdem.timing import UNTIMED, Clock


@dataclass(frozen=True, slots=True)
class Params:
    """Sample, acid dissolution and stop criterion of the acid oedometer (paper Table 1)."""

    sample: SampleParams = oedometer.sample_section(
        dissolvable_fraction=0.15, dissolvable_shape="square"
    )
    vertices: int = param(80, "1", "vertices per grain outline (a multiple of 4)", ge=8)
    size_step: float = param(
        0.005,
        "1",
        "equivalent radius dissolved per iteration / R̄_d,0 (paper: 0.5 %)",
        gt=0.0,
        lt=0.5,
    )
    tilt_fraction: float = param(
        96.0,
        "1",
        "acid energy e / (16h/3), the limit of a stable grain interior (96: the "
        "original code's e = 32·16h, where squares erode as squares; below 1 curvature rounds "
        "them)",
        gt=0.0,
    )
    extraction: Literal["track", "contour"] = param(
        "track",
        "-",
        "new outlines: the polygon moved onto the η = ½ front edge by edge "
        "(keeps corners), or the resampled contour (rounds them a little every iteration)",
    )
    rebuild: Literal["signed_distance", "radial"] = param(
        "signed_distance", "-", "η rebuild profile: true distance, or the paper's radial one"
    )
    min_size: float = param(
        0.2,
        "1",
        "remove a grain below this fraction of its initial equivalent radius",
        gt=0.0,
        lt=1.0,
    )
    target_dissolved: float = param(
        0.6, "1", "stop at this dissolved fraction of the dissolvable surface", gt=0.0, lt=1.0
    )
    dissolve: bool = param(
        True, "-", "false: the no-dissolution control (same iterations, no material removed)"
    )


PROFILES = {
    "quick": {
        "case_params.sample.grains": 60,
        "case_params.size_step": 0.02,
        "case_params.target_dissolved": 0.4,
        "phasefield.nodes_per_width": 4.0,
        "run.max_iterations": 40,
    },
    "paper": {"run.max_iterations": 120},
}


@dataclass(frozen=True, slots=True)
class State(oedometer.Equilibrium):
    """Checkpointed state: the equilibrium and the dissolution book-keeping."""

    time: float  # s, phase-field time
    initial_area: np.ndarray  # (G₀,) m², by original grain id
    dissolvable_ids: np.ndarray  # (D₀,) int, original ids of the dissolvable grains
    patch_radius: float  # m, largest dissolvable outline radius at the start
    gain: float  # running correction of the dissolution interval
    size_reduction: float  # 1, achieved mean R_eq drop / R̄_d,0 in the last iteration
    removed: int  # grains removed in the last iteration
    lost_area: float  # m², detached pieces dropped so far (counted as dissolved)
    scheduled: float  # 1, f_s


_r_eq = polygon.equivalent_radius


def build(config: Config, clock: Clock = UNTIMED) -> State:
    """Generate the sample (paper procedure) and relax it with friction."""
    p = config.case_params
    if config.phasefield.mode != "acid":
        raise ConfigError("oedometer_acid needs phasefield.mode: acid")
    oedometer.check_sample(p.sample)
    if not (p.sample.dissolvable_fraction > 0.0 or p.sample.file):
        raise ConfigError(
            "case_params.sample.dissolvable_fraction must be > 0: the acid "
            "dissolves the dissolvable grains"
        )
    if p.sample.dissolvable_shape == "square" and p.vertices % 4:
        raise ConfigError(f"case_params.vertices = {p.vertices}: squares need a multiple of 4")
    with clock("dem"):
        stage, built = oedometer.relaxed_sample(config, p.sample, p.vertices)
    g = stage.grains
    diss = g.kind == DISSOLVABLE
    if not diss.any():
        raise ConfigError(f"the sample file {p.sample.file} has no dissolvable grain (kind 1)")
    initial_area = np.zeros(int(g.ident.max()) + 1)
    initial_area[g.ident] = polygon.area(g.shape)
    return State.built(
        stage,
        built,
        time=0.0,
        initial_area=initial_area,
        dissolvable_ids=g.ident[diss],
        patch_radius=float(polygon.lengths(g.shape[diss]).max()),
        gain=1.0,
        size_reduction=0.0,
        removed=0,
        lost_area=0.0,
        scheduled=0.0,
    )


def _scheduled(state: State, config: Config) -> float:
    """f_s after the next iteration."""
    p = config.case_params
    r0 = _r_eq(state.initial_area[state.dissolvable_ids])
    now = r0 - (state.iteration + 1) * p.size_step * _initial_dissolvable_radius(state)
    return oedometer.scheduled_fraction(r0, np.where(now < p.min_size * r0, 0.0, now))


def step(state: State, config: Config, clock: Clock = UNTIMED) -> State:
    """One PFDEM iteration (:func:`pfdem.coupling.acid.iterate`), or in the control one
    relaxation of the oedometer with nothing removed."""
    p = config.case_params
    if not p.dissolve:
        with clock("dem"):
            relaxed = dem.relax(state.packing, config.material, config.dem)
        return state.relaxed(
            relaxed, scheduled=_scheduled(state, config), size_reduction=0.0, removed=0
        )
    g = state.grains
    r0 = _initial_dissolvable_radius(state)
    depth = p.size_step * r0
    initial = _r_eq(state.initial_area[g.ident[g.kind == DISSOLVABLE]])
    control = acid.Control(
        e=acid.tilt(config.phasefield, p.tilt_fraction),
        depth=depth,
        gain=state.gain,
        method=p.rebuild,
        extraction=p.extraction,
    )
    outcome = acid.iterate(
        state.packing,
        config.material,
        config.dem,
        config.phasefield,
        control,
        smallest=p.min_size * initial,
        patch_radius=state.patch_radius,
        clock=clock,
    )
    result = outcome.dissolution
    return state.relaxed(
        outcome.relaxed,
        scheduled=_scheduled(state, config),
        time=state.time + result.interval,
        gain=control.corrected(outcome.achieved).gain,
        size_reduction=outcome.achieved / r0,
        removed=outcome.removed,
        lost_area=state.lost_area + float(result.lost_area.sum()),
    )


def _initial_dissolvable_radius(state: State) -> float:
    return float(_r_eq(state.initial_area[state.dissolvable_ids]).mean())


def _areas(state: State) -> tuple[float, float, float]:
    """(initial dissolvable area, dissolved area, initial total area), m²."""
    g = state.grains
    a0_diss = float(state.initial_area[state.dissolvable_ids].sum())
    present = g.kind == DISSOLVABLE
    now = float(polygon.area(g.shape[present]).sum()) if present.any() else 0.0
    return a0_diss, a0_diss - now, float(state.initial_area.sum())


def _dissolved(state: State) -> float:
    a0, lost, _ = _areas(state)
    return lost / a0 if a0 > 0 else 0.0


done, progress = oedometer.until_dissolved(_dissolved)


def record(state: State) -> dict[str, float]:
    """Per-iteration scalars (names and units of :mod:`pfdem.io.schema`)."""
    a0, lost, total = _areas(state)
    diss = state.grains.kind == DISSOLVABLE
    return {
        "iteration": state.iteration,
        "time": state.time,
        "dissolved_fraction": lost / a0,
        "scheduled_fraction": state.scheduled,
        "dissolved_fraction_total": lost / total,
        "dissolved_area": lost,
        "mean_radius": float(_r_eq(polygon.area(state.grains.shape[diss])).mean())
        if diss.any()
        else 0.0,
        "size_reduction": state.size_reduction,
        "grains_removed": state.removed,
        **state.observables(),
    }


snapshot = State.snapshot


def static(state: State) -> dict[str, np.ndarray]:
    kind = np.zeros(len(state.initial_area), int)
    kind[state.grains.ident] = state.grains.kind
    return {"kind": kind, "initial_radius": _r_eq(state.initial_area)}
