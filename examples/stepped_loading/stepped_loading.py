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
from pfdem.dem.walls import box
from pfdem.state import Contacts, Grains, Walls
from pfdem.timing import UNTIMED, Clock


@dataclass(frozen=True, slots=True)
class Params:
    """Sample and loading path."""

    sample: SampleParams = section(SampleParams(grains=60), "the disks and their loading")
    load_factor: float = param(2.0, "1", "top force multiplier per iteration", gt=1.0)


DEFAULTS = {"run.max_iterations": 3}


@dataclass(frozen=True, slots=True)
class State:
    """Checkpointed state: the DEM equilibrium and what its relaxation reported."""

    iteration: int
    grains: Grains
    walls: Walls
    contacts: Contacts
    reference_height: float  # m, box height of the built sample
    relaxation: oedometer.Relaxation


def _state(iteration: int, stage: dem.Stage, height: float, built: bool = True) -> State:
    return State(iteration, stage.grains, stage.walls, stage.contacts, height,
                 oedometer.Relaxation.of(stage, built))  # fmt: skip


def build(config: Config, clock: Clock = UNTIMED) -> State:
    """Generate and load the disks (no dissolvable ones), relax with friction."""
    with clock("dem"):
        stage, built = oedometer.relaxed_sample(config, config.case_params.sample)
    _, _, y0, y1 = box(stage.walls)
    return _state(0, stage, float(y1 - y0), built)


def step(state: State, config: Config, clock: Clock = UNTIMED) -> State:
    """Raise the top force by ``load_factor`` and relax."""
    walls = replace(state.walls, target_force=state.walls.target_force
                    * config.case_params.load_factor)  # fmt: skip
    with clock("dem"):
        stage = dem.relax(state.grains, walls, state.contacts, config.material, config.dem)
    return _state(state.iteration + 1, stage, state.reference_height)


done, progress = no_criterion, iteration_progress  # the driver stops at run.max_iterations


def record(state: State) -> dict[str, float]:
    return {
        "iteration": state.iteration,
        **oedometer.observables(state.grains, state.walls, state.contacts, state.reference_height),
        **state.relaxation.record(),  # steps, converged, residual, dt
    }


def snapshot(state: State) -> dict[str, np.ndarray]:
    return oedometer.snapshot(state.iteration, state.grains, state.walls, state.contacts)


def static(state: State) -> dict[str, np.ndarray]:
    return {"kind": state.grains.kind, "initial_radius": state.grains.radius}
