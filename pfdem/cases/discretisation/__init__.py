"""How many vertices a grain outline needs (paper appendix A): two DEM-only studies.

``study: overlap`` measures how well the narrow phase estimates the overlap of two disks, or
of a disk and a wall, when each disk is replaced by an inscribed regular n-gon with a random
rotation. Iteration k tests one pair (n, δ) of ``overlap_vertices`` × ``overlaps``: ``rotations``
grain–grain pairs with centres 2R − δ apart and as many grains with their centre R − δ above
the bottom wall, all in one state, so one call of :func:`pfdem.dem.overlaps` measures them all.
An undetected contact counts as an estimate of 0 (relative error −1).

``study: sample`` loads a disk sample (as :func:`pfdem.dem.sample.generate` does), then, for
each n of ``sample_vertices``, replaces every disk by an inscribed n-gon with a random phase and
loads it again for ``polygon_steps`` DEM steps under ``config.dem``, recording k0 and the
kinetic energy every ``trace_every`` steps (one iteration per record): coarse outlines keep
the sample agitated and k0 noisy.

Each study is a module of this package (:mod:`~pfdem.cases.discretisation.overlap_study`,
:mod:`~pfdem.cases.discretisation.sample_study`); this one holds the parameters, the state and
which study an iteration runs.

=========  ==================================================================
symbol     meaning
=========  ==================================================================
R          radius of the tested disks (number mean of the PSD), m
δ          true overlap of the disks, m (``overlaps`` gives δ/R)
δ̂          overlap estimated by the narrow phase on the n-gons, m
e          relative error δ̂/δ − 1
E_k, E_el  translational kinetic and elastic contact energy at a record, J
=========  ==================================================================
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Literal

import numpy as np

from pfdem.cases import oedometer
from pfdem.cases.discretisation import overlap_study, sample_study
from pfdem.cases.discretisation.overlap_study import OverlapTest
from pfdem.cases.discretisation.sample_study import Loading
from pfdem.config import Config, ConfigError, SampleParams, param
from pfdem.state import Contacts, Grains, Walls
from pfdem.timing import UNTIMED, Clock

DEFAULTS = {"dem.contact_smoothing": 0.0, "dem.overlap_smoothing": 0.0}
"""Appendix A measures the plain common plane: both smoothing lengths (a pfdem addition)
are 0 here; the ``discretisation`` campaign runs the smoothed variant beside it."""
PROFILES = {
    "quick": {
        "case_params.sample.grains": 100,
        "case_params.polygon_steps": 4500,
        "dem.friction_grain_grain": 0.0,
        "run.max_iterations": 1000,
        "run.snapshot_every": 1000,
        "run.checkpoint_every": 20,
    },
    "paper": {
        "dem.friction_grain_grain": 0.0,
        "run.max_iterations": 1000,
        "run.snapshot_every": 1000,
        "run.checkpoint_every": 20,
    },
}
"""The ``discretisation`` campaign's profiles: frictionless loadings, room for every record
of the sample study (4 loadings of ``polygon_steps``/``trace_every`` records, 160 at the
paper's 6000 steps), one snapshot per run; quick: 100 grains, 4500 steps per loading."""


@dataclass(frozen=True, slots=True)
class Params:
    """Which study, its outlines, and the sample of the loading study."""

    study: Literal["overlap", "sample"] = param(
        "overlap", "-", "overlap: n-gon overlap estimates; sample: loading of an n-gon sample"
    )
    overlap_vertices: tuple[int, ...] = param(
        tuple(range(10, 61, 5)), "1", "outline vertex counts n of the overlap study", ge=3
    )
    overlaps: tuple[float, ...] = param(
        (0.05, 0.10, 0.15, 0.20), "1", "true overlaps δ/R of the overlap study", gt=0.0, lt=1.0
    )
    rotations: int = param(100, "1", "random rotations per (n, δ) of the overlap study", ge=1)
    sample_vertices: tuple[int, ...] = param(
        (20, 30, 40, 60), "1", "outline vertex counts n of the sample study", ge=3
    )
    sample: SampleParams = oedometer.sample_section()
    polygon_steps: int = param(6000, "1", "DEM steps of each n-gon loading", ge=1)
    trace_every: int = param(150, "1", "DEM steps between two records of a loading", ge=1)


@dataclass(frozen=True, slots=True)
class State:
    """Checkpointed state: one of the two studies is set."""

    iteration: int
    output_vertices: int  # outlines are stored with this many vertices (repeated ones)
    overlap: OverlapTest | None
    loading: Loading | None


def _radius(p: Params) -> float:
    return float(
        np.sum(np.multiply(p.sample.radii, p.sample.fractions)) / np.sum(p.sample.fractions)
    )


def _check(p: Params) -> None:
    oedometer.check_sample(p.sample, "the study loads one kind of grain")
    vertices = p.overlap_vertices if p.study == "overlap" else p.sample_vertices
    if not vertices:
        raise ConfigError(f"case_params.{p.study}_vertices is empty")
    if p.study == "overlap" and not p.overlaps:
        raise ConfigError("case_params.overlaps is empty")


def _overlap_state(iteration: int, config: Config) -> State:
    p = config.case_params
    n, delta = divmod(iteration, len(p.overlaps))
    rng = np.random.default_rng([config.run.seed, iteration])
    test = overlap_study.overlap_test(
        p.overlap_vertices[n], p.overlaps[delta], _radius(p), rng, p.rotations
    )
    return State(iteration, max(p.overlap_vertices), test, None)


def build(config: Config, clock: Clock = UNTIMED) -> State:
    """Overlap study: the first (n, δ) test. Sample study: load the disks, discretise them
    into the first n and run the first ``trace_every`` steps."""
    p = config.case_params
    _check(p)
    with clock("dem"):
        if p.study == "overlap":
            return _overlap_state(0, config)
        rng = np.random.default_rng([config.run.seed, 0])
        disks = sample_study.loaded_disks(config, rng)
        loading = sample_study.advance(
            sample_study.discretised(disks, p.sample_vertices[0], rng), config
        )
    return State(0, max(p.sample_vertices), None, loading)


def _records_per_loading(p: Params) -> int:
    return -(-p.polygon_steps // p.trace_every)


def step(state: State, config: Config, clock: Clock = UNTIMED) -> State:
    """Next (n, δ) test, or the next ``trace_every`` steps of the loading (next n once the
    current loading has run ``polygon_steps``)."""
    p = config.case_params
    it = state.iteration + 1
    with clock("dem"):
        if state.overlap is not None:
            return _overlap_state(it, config)
        loading = state.loading
        n, chunk = divmod(it, _records_per_loading(p))
        if chunk == 0:
            rng = np.random.default_rng([config.run.seed, it])
            loading = sample_study.discretised(loading, p.sample_vertices[n], rng)
        loading = sample_study.advance(loading, config)
    return dataclasses.replace(state, iteration=it, loading=loading)


def _iterations(p: Params) -> int:
    if p.study == "overlap":
        return len(p.overlap_vertices) * len(p.overlaps)
    return len(p.sample_vertices) * _records_per_loading(p)


def done(state: State, config: Config) -> bool:
    return state.iteration + 1 >= _iterations(config.case_params)


def progress(state: State, config: Config) -> float:
    return min(1.0, (state.iteration + 1) / _iterations(config.case_params))


def record(state: State) -> dict[str, float]:
    """Overlap study: quartiles of e and the undetected fraction for both contact types.
    Sample study: the oedometer observables, E_k and E_el of the loading."""
    if state.overlap is not None:
        return {"iteration": state.iteration, **overlap_study.record(state.overlap)}
    return {"iteration": state.iteration, **sample_study.record(state.loading)}


def _current(state: State) -> tuple[Grains, Walls, Contacts]:
    if state.overlap is not None:
        return state.overlap.grains, state.overlap.walls, Contacts.empty()
    s = state.loading
    return s.grains, s.walls, s.contacts


def snapshot(state: State) -> dict[str, np.ndarray]:
    """Outlines (each vertex repeated up to ``output_vertices``, same shape) and contacts."""
    grains, walls, contacts = _current(state)
    out = oedometer.snapshot(state.iteration, grains, walls, contacts)
    n, m = out["vertices"].shape[1], state.output_vertices
    out["vertices"] = out["vertices"][:, np.arange(m) * n // m]
    return out


def static(state: State) -> dict[str, np.ndarray]:
    grains = _current(state)[0]
    return {"kind": grains.kind, "initial_radius": grains.radius}
