"""What every oedometer case records: the measured observables, the report of the last
relaxation and the snapshot of a state.

Shared by the DEM-only and the PFDEM oedometer cases so that their run files hold the same
variables under the same names (:mod:`pfdem.io.schema`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pfdem import dem
from pfdem.config import Config, ConfigError, SampleParams, section
from pfdem.dem import sample
from pfdem.dem.walls import box
from pfdem.io import samples
from pfdem.state import DISSOLVABLE, Contacts, Grains, Walls


def sample_section(**defaults):
    """The ``case_params.sample`` section of a case, with the case's own ``defaults``."""
    return section(SampleParams(**defaults), "the oedometer sample: grains, size classes, box, "
                   "load and loadings (paper §3.1)")  # fmt: skip


def build_sample(
    config: Config, params: SampleParams, rng: np.random.Generator, *, discretise: bool,
    n_vertices: int = 80,
) -> sample.Sample:  # fmt: skip
    """The loaded sample of ``params``: drawn (:func:`pfdem.dem.sample.generate`), or the
    grains of ``params.file`` (:func:`pfdem.dem.sample.from_grains`)."""
    if params.file:
        given = samples.read(params.file)
        return sample.from_grains(config.material, config.dem, rng, params, given,
                                  discretise=discretise, n_vertices=n_vertices)  # fmt: skip
    return sample.generate(config.material, config.dem, rng, params, discretise=discretise,
                           n_vertices=n_vertices)  # fmt: skip


def check_sample(p: SampleParams) -> None:
    """One-line errors for a sample whose size classes and fractions do not pair up."""
    psds = (("radii", p.radii, p.fractions),
            ("dissolvable sizes", p.dissolvable_sizes, p.dissolvable_fractions))  # fmt: skip
    for name, sizes, fractions in psds:
        if len(sizes) != len(fractions):
            raise ConfigError(
                f"case_params.sample: the {name} and their fractions need the same length "
                f"({len(sizes)} and {len(fractions)})"
            )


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
        return Relaxation(stage.steps, stage.converged and built, stage.unbalanced, stage.dt,
                          stage.dt_ratio)  # fmt: skip

    def record(self) -> dict[str, float]:
        """Its variables of the run file (:mod:`pfdem.io.schema`)."""
        return {"dem_steps": self.steps, "converged": int(self.converged),
                "unbalanced_force": self.unbalanced, "dt_dem": self.dt,
                "dt_ratio": self.dt_ratio}  # fmt: skip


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
