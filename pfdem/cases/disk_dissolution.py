"""DEM-only dissolution of disks in an oedometer (paper appendix D: REV and time-step studies).

All grains are exact disks drawn from one PSD; a random ``dissolvable_fraction`` of them (by
number, as in the paper) is dissolvable. Each iteration shrinks every dissolvable radius by
``radius_step``·R̄₀ (R̄₀ the initial mean radius of all grains), never below that step
(the original code's floor), and relaxes the oedometer to equilibrium under the constant top
force. No phase field. The run stops once ``target_dissolved`` of the initial dissolvable
surface is gone. ``dissolve: false`` is the no-dissolution control: the same iterations and
relaxations with no radius lost, stopped when the schedule (ΔR per iteration) would have
reached ``target_dissolved``, so that what the relaxations alone do is a curve beside what
dissolution does (recorded against ``scheduled_fraction``, the same for both).

=========  ==================================================================
symbol     meaning
=========  ==================================================================
R̄₀         initial mean radius of all grains, m
ΔR         radius_step·R̄₀, radius lost per iteration by each dissolvable disk, m
f_d        dissolved fraction 1 − Σ R_d²/Σ R_d,0² of the dissolvable surface
f_s        the f_d of the schedule, radii max(R_d,0 − n·ΔR, ΔR) after n iterations
H₀         box height of the built (iteration 0) equilibrium, m
=========  ==================================================================
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from pfdem import dem
from pfdem.cases import oedometer
from pfdem.config import Config, SampleParams, param
from pfdem.state import DISSOLVABLE, Packing
from pfdem.timing import UNTIMED, Clock


@dataclass(frozen=True, slots=True)
class Params:
    """Sample, dissolution step and stop criterion of the DEM-only dissolution case."""

    sample: SampleParams = oedometer.sample_section()
    dissolvable_fraction: float = param(
        0.15, "1", "fraction of the grains (by number) that dissolve", gt=0.0, le=1.0
    )
    radius_step: float = param(
        0.005, "1", "radius lost per iteration / initial mean radius", gt=0.0, lt=1.0
    )
    target_dissolved: float = param(
        0.6, "1", "stop at this dissolved fraction of the dissolvable surface", gt=0.0, lt=1.0
    )
    dissolve: bool = param(
        True, "-", "false: the no-dissolution control (same iterations, no radius lost)"
    )


PROFILES = {
    "quick": {
        "case_params.sample.grains": 100,
        "case_params.radius_step": 0.01,
        "case_params.target_dissolved": 0.3,
        "run.max_iterations": 200,
    },
    "paper": {"run.max_iterations": 2000, "run.snapshot_every": 10},
}
"""quick: one run of the ``rev`` campaign's quick profile (N = 100, a radius step of 1 %,
dissolved to 30 %); paper: the paper's sample and its representative radius step (0.5 %, the
``rts`` campaign's paper profile at that step), dissolved to 60 %."""


@dataclass(frozen=True, slots=True)
class State(oedometer.Equilibrium):
    """Checkpointed state: the equilibrium, the initial radii and the schedule's f_s."""

    initial_radius: np.ndarray  # (G,) m
    scheduled: float  # 1, f_s


def build(config: Config, clock: Clock = UNTIMED) -> State:
    """Generate and load the disks, draw the dissolvable ones, relax with friction."""
    p = config.case_params
    oedometer.check_sample(
        p.sample,
        "this case draws its dissolvable disks among the "
        "sample's, by number (case_params.dissolvable_fraction)",
    )
    rng = np.random.default_rng([config.run.seed, 0])
    with clock("dem"):
        made = oedometer.build_sample(config, p.sample, rng, discretise=False)
        n = made.grains.count
        kind = np.zeros(n, int)
        chosen = rng.choice(n, int(round(p.dissolvable_fraction * n)), replace=False)
        kind[chosen] = DISSOLVABLE
        grains = dataclasses.replace(made.grains, kind=kind)
        stage = dem.relax(Packing(grains, made.walls, made.contacts), config.material, config.dem)
    return State.built(stage, made.converged, initial_radius=grains.radius.copy(), scheduled=0.0)


def step(state: State, config: Config, clock: Clock = UNTIMED) -> State:
    """Shrink the dissolvable disks by ΔR (not in the control) and relax."""
    p = config.case_params
    loss = p.radius_step * float(state.initial_radius.mean())
    diss = state.grains.kind == DISSOLVABLE
    grains = state.grains
    if p.dissolve:
        radius = np.where(diss, np.maximum(grains.radius - loss, loss), grains.radius)
        grains = dem.with_disk_radii(grains, radius)
    with clock("dem"):
        packing = Packing(grains, state.walls, state.contacts)
        stage = dem.relax(packing, config.material, config.dem)
    n = state.iteration + 1
    r0 = state.initial_radius[diss]
    scheduled = oedometer.scheduled_fraction(r0, np.maximum(r0 - n * loss, loss))
    return state.relaxed(stage, scheduled=scheduled)


def _dissolved(state: State) -> float:
    diss = state.grains.kind == DISSOLVABLE
    a0 = float((state.initial_radius[diss] ** 2).sum())
    return 1.0 - float((state.grains.radius[diss] ** 2).sum()) / a0 if a0 > 0 else 0.0


done, progress = oedometer.until_dissolved(_dissolved)


def record(state: State) -> dict[str, float]:
    """Per-iteration scalars (names and units of :mod:`pfdem.io.schema`)."""
    g = state.grains
    diss = g.kind == DISSOLVABLE
    area0 = np.pi * float((state.initial_radius**2).sum())
    lost = np.pi * float((state.initial_radius[diss] ** 2 - g.radius[diss] ** 2).sum())
    return {
        "iteration": state.iteration,
        "mean_radius": float(g.radius[diss].mean()),
        "dissolved_fraction": _dissolved(state),
        "scheduled_fraction": state.scheduled,
        "dissolved_fraction_total": lost / area0,
        "dissolved_area": lost,
        **state.observables(),
    }


snapshot = State.snapshot


def static(state: State) -> dict[str, np.ndarray]:
    return {"kind": state.grains.kind, "initial_radius": state.initial_radius}
