"""What every oedometer case shares: its sample section, the built and relaxed sample, the
state at an equilibrium (with the report of its relaxation), the measured observables, the
snapshot and the stop criterion of a dissolution run.

Shared by the DEM-only and the PFDEM oedometer cases so that their run files hold the same
variables under the same names (:mod:`pfdem.io.schema`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Self

import numpy as np

from pfdem import dem
from pfdem.config import Config, ConfigError, SampleParams, section
from pfdem.dem import sample
from pfdem.dem.walls import box
from pfdem.io import samples
from pfdem.state import DISSOLVABLE, Contacts, Grains, Packing, Walls


def sample_section(**defaults):
    """The ``case_params.sample`` section of a case, with the case's own ``defaults``."""
    return section(
        SampleParams(**defaults),
        "the oedometer sample: grains, size classes, box, load and loadings (paper §3.1)",
    )


def build_sample(
    config: Config,
    params: SampleParams,
    rng: np.random.Generator,
    *,
    discretise: bool,
    n_vertices: int = 80,
) -> sample.Sample:
    """The loaded sample of ``params``: drawn (:func:`pfdem.dem.sample.generate`), or the
    grains of ``params.file`` (:func:`pfdem.dem.sample.from_grains`)."""
    if params.file:
        given = samples.read(params.file)
        return sample.from_grains(
            config.material,
            config.dem,
            rng,
            params,
            given,
            discretise=discretise,
            n_vertices=n_vertices,
        )
    return sample.generate(
        config.material, config.dem, rng, params, discretise=discretise, n_vertices=n_vertices
    )


def relaxed_sample(
    config: Config, params: SampleParams, n_vertices: int | None = None
) -> tuple[dem.Stage, bool]:
    """The loaded sample of ``params`` (disks, or ``n_vertices``-gons), drawn from the run's
    generator of iteration 0 and relaxed with friction; and whether the sample's loadings
    converged."""
    rng = np.random.default_rng([config.run.seed, 0])
    shape = {} if n_vertices is None else {"n_vertices": n_vertices}
    made = build_sample(config, params, rng, discretise=n_vertices is not None, **shape)
    stage = dem.relax(made.packing, config.material, config.dem)
    return stage, made.converged


def check_sample(p: SampleParams, no_dissolvable: str | None = None) -> None:
    """One-line errors for a sample whose size classes and fractions do not pair up, or that
    has a dissolvable population where the case says why it must have none
    (``no_dissolvable``)."""
    psds = (
        ("radii", p.radii, p.fractions),
        ("dissolvable sizes", p.dissolvable_sizes, p.dissolvable_fractions),
    )
    for name, sizes, fractions in psds:
        if len(sizes) != len(fractions):
            raise ConfigError(
                f"case_params.sample: the {name} and their fractions need the same length "
                f"({len(sizes)} and {len(fractions)})"
            )
    if no_dissolvable and p.dissolvable_fraction != 0.0:
        raise ConfigError(f"case_params.sample.dissolvable_fraction must be 0: {no_dissolvable}")


@dataclass(frozen=True, slots=True)
class Relaxation:
    """What the relaxation of an iteration reported; recorded with the iteration, so that a
    record taken out of equilibrium says so."""

    steps: int
    converged: bool  # False: it (or the loadings of the sample it follows) stopped at its cap
    unbalanced: float  # 1, residual of its force balance
    dt: float  # s
    dt_ratio: float  # 1, dt / critical time step

    @staticmethod
    def of(stage: dem.Stage, built: bool = True) -> Relaxation:
        """The report of ``stage``; ``built`` False: the sample's loadings did not converge."""
        return Relaxation(
            stage.steps, stage.converged and built, stage.unbalanced, stage.dt, stage.dt_ratio
        )

    def record(self) -> dict[str, float]:
        """Its variables of the run file (:mod:`pfdem.io.schema`)."""
        return {
            "dem_steps": self.steps,
            "converged": int(self.converged),
            "unbalanced_force": self.unbalanced,
            "dt_dem": self.dt,
            "dt_ratio": self.dt_ratio,
        }


@dataclass(frozen=True, slots=True)
class Equilibrium:
    """The state every oedometer case keeps: the DEM equilibrium its last iteration relaxed to,
    H₀ and what that relaxation reported. A case's ``State`` extends it with its own
    book-keeping (``class State(oedometer.Equilibrium)``; checkpoints name the fields alike)."""

    iteration: int
    grains: Grains
    walls: Walls
    contacts: Contacts
    reference_height: float  # m, H₀, box height of the built (iteration 0) equilibrium
    relaxation: Relaxation

    @property
    def packing(self) -> Packing:
        return Packing(self.grains, self.walls, self.contacts)

    @classmethod
    def built(cls, stage: dem.Stage, converged: bool, **own: Any) -> Self:
        """Iteration 0 at the relaxed built sample ``stage`` (``converged`` False: its
        loadings did not converge), with the case's ``own`` fields."""
        _, _, y0, y1 = box(stage.walls)
        return cls(
            iteration=0,
            grains=stage.grains,
            walls=stage.walls,
            contacts=stage.contacts,
            reference_height=float(y1 - y0),
            relaxation=Relaxation.of(stage, converged),
            **own,
        )

    def relaxed(self, stage: dem.Stage, **changes: Any) -> Self:
        """The next iteration at the equilibrium ``stage``, with the case's ``changes``."""
        return dataclasses.replace(
            self,
            iteration=self.iteration + 1,
            grains=stage.grains,
            walls=stage.walls,
            contacts=stage.contacts,
            relaxation=Relaxation.of(stage),
            **changes,
        )

    def observables(self) -> dict[str, float]:
        """The :func:`observables` of the equilibrium and the report of its relaxation."""
        measured = observables(self.grains, self.walls, self.contacts, self.reference_height)
        return {**measured, **self.relaxation.record()}

    def snapshot(self) -> dict[str, np.ndarray]:
        """The :func:`snapshot` of the equilibrium."""
        return snapshot(self.iteration, self.grains, self.walls, self.contacts)


def observables(
    grains: Grains, walls: Walls, contacts: Contacts, reference_height: float
) -> dict[str, float]:
    """k0, stresses, box, strain, compacities, contacts by kind and coordination."""
    m = dem.measure(grains, walls, contacts, reference_height)
    return {
        "k0": m.k0,
        "sigma_I": m.sigma_1,
        "sigma_II": m.sigma_2,
        "box_height": m.height,
        "box_width": m.width,
        "vertical_strain": m.vertical_strain,
        "compacity": m.compacity,
        "compacity_net": m.compacity_net,
        "contacts_uu": m.contacts_uu,
        "contacts_ud": m.contacts_ud,
        "contacts_dd": m.contacts_dd,
        "contacts_gw": m.contacts_wall,
        "coordination": m.coordination,
        "grains_left": grains.count,
        "dissolvable_left": int((grains.kind == DISSOLVABLE).sum()),
    }


def scheduled_fraction(initial: np.ndarray, now: np.ndarray) -> float:
    """1 − Σ now²/Σ initial²: the surface fraction a schedule of radii ``now`` (D,) m has
    taken from the dissolvable radii ``initial`` (D,) m. Dissolution runs and their
    no-dissolution controls share it, so the two are compared iteration by iteration."""
    total = float((initial**2).sum())
    return 1.0 - float((now**2).sum()) / total if total > 0 else 0.0


def until_dissolved(
    dissolved: Callable[[Any], float],
) -> tuple[Callable[[Any, Config], bool], Callable[[Any, Config], float]]:
    """``done`` and ``progress`` of a dissolution run: it stops once the fraction
    ``dissolved(state)`` reaches ``case_params.target_dissolved``, or in the no-dissolution
    control (``case_params.dissolve`` false) once the state's scheduled fraction f_s does."""

    def reached(state: Any, config: Config) -> float:
        return dissolved(state) if config.case_params.dissolve else state.scheduled

    def done(state: Any, config: Config) -> bool:
        return reached(state, config) >= config.case_params.target_dissolved

    def progress(state: Any, config: Config) -> float:
        return min(1.0, reached(state, config) / config.case_params.target_dissolved)

    return done, progress


def snapshot(iteration: int, grains: Grains, walls: Walls, contacts: Contacts) -> dict:
    """Grain outlines, positions, velocities and the contact list, grains named by their
    original id."""
    ident = grains.ident
    return {
        "grain_id": ident,
        "snapshot_iteration": iteration,
        "position": grains.position,
        "angle": grains.angle,
        "radius": grains.radius,
        "velocity": grains.velocity,
        "spin": grains.spin,
        "vertices": dem.world_vertices(grains),
        "walls": np.array(box(walls)),
        "contact_i": ident[contacts.i],
        "contact_j": np.where(contacts.j >= 0, ident[np.maximum(contacts.j, 0)], contacts.j),
        "contact_point": contacts.point,
        "contact_normal": contacts.normal,
        "contact_fn": contacts.fn,
        "contact_ft": contacts.tangential,
    }
