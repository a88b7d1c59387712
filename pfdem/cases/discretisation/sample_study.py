"""The sample study of the ``discretisation`` case: a loaded disk sample, each disk replaced
by an inscribed n-gon, loaded again and traced."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from pfdem import dem
from pfdem.cases import oedometer
from pfdem.config import Config
from pfdem.dem.walls import box
from pfdem.geometry import polygon
from pfdem.state import Contacts, Grains, Packing, Walls


@dataclass(frozen=True, slots=True)
class Loading:
    """The loading of the n-gon sample in progress, and the disk sample it started from."""

    n_vertices: int
    grains: Grains
    walls: Walls
    contacts: Contacts
    disks: Grains  # loaded disk sample
    disk_walls: Walls
    reference_height: float  # m, height of the loaded disk sample
    steps: int  # DEM steps since the start of this n-gon loading
    dt: float  # s
    kinetic: float  # J
    elastic: float  # J
    converged: bool


def loaded_disks(config: Config, rng: np.random.Generator) -> Loading:
    """The loaded disk sample (:func:`pfdem.dem.sample.generate`), before any n-gon."""
    made = oedometer.build_sample(config, config.case_params.sample, rng, discretise=False)
    y0, y1 = box(made.walls)[2:]
    return Loading(
        0,
        made.grains,
        made.walls,
        made.contacts,
        made.grains,
        made.walls,
        y1 - y0,
        0,
        0.0,
        0.0,
        0.0,
        False,
    )


def discretised(loading: Loading, n_vertices: int, rng: np.random.Generator) -> Loading:
    """The loaded disks as inscribed n-gons with random phases, at rest, without contacts."""
    disks = loading.disks
    phase = rng.uniform(0.0, 2 * np.pi / n_vertices, disks.count)
    outline = polygon.disk(disks.radius, n_vertices, phase) + disks.position[:, None, :]
    grains = dem.polygons(outline, disks.density, disks.kind, disks.ident)
    return dataclasses.replace(
        loading,
        n_vertices=n_vertices,
        grains=grains,
        walls=loading.disk_walls,
        contacts=Contacts.empty(),
        steps=0,
    )


def advance(loading: Loading, config: Config) -> Loading:
    """The next ``trace_every`` DEM steps of the loading, E_k and E_el at their end."""
    packing = Packing(loading.grains, loading.walls, loading.contacts)
    stage = dem.run(packing, config.material, config.dem, config.case_params.trace_every)
    return dataclasses.replace(
        loading,
        grains=stage.grains,
        walls=stage.walls,
        contacts=stage.contacts,
        steps=loading.steps + stage.steps,
        dt=stage.dt,
        kinetic=float(stage.trace.kinetic[-1]),
        elastic=float(stage.trace.elastic[-1]),
        converged=stage.converged,
    )


def record(s: Loading) -> dict[str, float]:
    """The oedometer observables, E_k and E_el of the loading."""
    return {
        "n_vertices": s.n_vertices,
        "dem_time": s.steps * s.dt,
        **oedometer.observables(s.grains, s.walls, s.contacts, s.reference_height),
        "kinetic_energy": s.kinetic,
        "elastic_energy": s.elastic,
        "dem_steps": s.steps,
        "converged": int(s.converged),
        "dt_dem": s.dt,
    }
