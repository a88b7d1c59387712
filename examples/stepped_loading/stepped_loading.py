"""Stepped oedometer loading: a DEM-only case that lives outside pfdem.

Disks of the paper's size classes are generated and loaded as in every oedometer case, then
each iteration multiplies the top wall's force by ``load_factor`` and relaxes the sample to
equilibrium, so the run records k0 and the strain along a loading path. It is the smallest
complete case: parameters, a sample, one step, a stop criterion and the observables.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from pfdem import dem
from pfdem.cases import iteration_progress, no_criterion, oedometer
from pfdem.config import Config, SampleParams, param, section
from pfdem.state import Packing
from pfdem.timing import UNTIMED, Clock


@dataclass(frozen=True, slots=True)
class Params:
    """Sample and loading path."""

    sample: SampleParams = section(SampleParams(grains=60), "the disks and their loading")
    load_factor: float = param(2.0, "1", "top force multiplier per iteration", gt=1.0)


DEFAULTS = {"run.max_iterations": 3}


State = oedometer.Equilibrium  # the equilibrium and its relaxation's report: all it keeps


def build(config: Config, clock: Clock = UNTIMED) -> State:
    """Generate and load the disks (no dissolvable ones), relax with friction."""
    with clock("dem"):
        stage, built = oedometer.relaxed_sample(config, config.case_params.sample)
    return State.built(stage, built)


def step(state: State, config: Config, clock: Clock = UNTIMED) -> State:
    """Raise the top force by ``load_factor`` and relax."""
    walls = replace(
        state.walls, target_force=state.walls.target_force * config.case_params.load_factor
    )
    with clock("dem"):
        stage = dem.relax(Packing(state.grains, walls, state.contacts), config.material, config.dem)
    return state.relaxed(stage)


done, progress = no_criterion, iteration_progress  # the driver stops at run.max_iterations


def record(state: State) -> dict[str, float]:
    return {
        "iteration": state.iteration,
        **state.observables(),  # k0, stresses, strain, ...; steps, converged, residual, dt
    }


snapshot = State.snapshot


def static(state: State) -> dict[str, np.ndarray]:
    return {"kind": state.grains.kind, "initial_radius": state.grains.radius}
