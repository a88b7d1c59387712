"""The registry of cases, and the small pieces they share. A case is data plus a few
functions; it contains no solver code.

A case is a module that provides what :class:`Case` lists: its parameters, its checkpointed
state, how to build the sample, the choice of coupling strategy in ``step``, a stop criterion
and the observables it records. The five built-in cases are below; a case from another
package registers itself under the entry-point group ``pfdem.cases`` (name = module), and is
then listed, run, resumed and used in campaigns like a built-in one
(``docs/adding_a_case.md`` shows the smallest complete example).
"""

from __future__ import annotations

import importlib
from importlib.metadata import entry_points
from types import ModuleType
from typing import Any, Protocol

import numpy as np

from pfdem.config import Config, ConfigError, param
from pfdem.timing import Clock

BUILT_IN: dict[str, str] = {
    "discretisation": "pfdem.cases.discretisation",
    "disk_dissolution": "pfdem.cases.disk_dissolution",
    "oedometer_acid": "pfdem.cases.oedometer_acid",
    "pressure_solution_multigrain": "pfdem.cases.pressure_solution_multigrain",
    "pressure_solution_two_grains": "pfdem.cases.pressure_solution_two_grains",
}
GROUP = "pfdem.cases"


class Case(Protocol):
    """What a case module provides (``DEFAULTS`` and ``PROFILES`` are optional)."""

    Params: type
    """Frozen dataclass of the case's own parameters (fields made with
    :func:`pfdem.config.param`), the ``case_params`` section of its configs."""
    State: type
    """Frozen dataclass saved in checkpoints, a tree of frozen dataclasses, numpy arrays,
    ints, floats, bools and strings, with a field ``iteration: int`` (0 for the built state)."""

    def build(self, config: Config, clock: Clock = ...) -> Any:
        """The initial, measured state (iteration 0). All randomness is drawn from
        ``numpy.random.default_rng([config.run.seed, iteration])``, so that a resumed run draws
        exactly what an uninterrupted one would. ``clock`` times the stages
        (:mod:`pfdem.timing`)."""

    def step(self, state: Any, config: Config, clock: Clock = ...) -> Any:
        """One iteration (iteration + 1), usually one call of a coupling strategy."""

    def done(self, state: Any, config: Config) -> bool:
        """The case's stop criterion (``run.max_iterations`` is applied by the driver)."""

    def progress(self, state: Any, config: Config) -> float:
        """Fraction of the run done, in [0, 1], for the progress bar."""

    def record(self, state: Any) -> dict[str, float]:
        """Per-iteration scalars, names and units from :mod:`pfdem.io.schema`."""

    def snapshot(self, state: Any) -> dict[str, np.ndarray]:
        """Sparser per-grain arrays and the contact list (names from :mod:`pfdem.io.schema`);
        per-grain arrays are indexed by ``grain_id`` (original grain numbers), so removed grains
        leave gaps."""

    def static(self, state: Any) -> dict[str, np.ndarray]:
        """Per-grain arrays that never change (``kind``, ``initial_radius``), stored once."""


# ``fields(state, config) -> dict`` (optional): the phase-field pictures stored with each
# snapshot every ``run.fields_every`` iterations: the lattice ``x`` (nx,) and ``y`` (ny,) in m,
# the order parameters ``eta`` (P, ny, nx), one per phase variable, and the solute ``solute``
# (ny, nx) (written as float32; the checkpoint keeps full precision). The two
# pressure-solution cases have it. ``oedometer_acid`` has not: its η exists only during a step,
# on per-grain body-frame patches rebuilt from each polygon and dropped once the new polygons
# are extracted, and its acid solute is evacuated, so between steps the state holds no field
# the outlines do not already give. The DEM-only cases have no field.
# ``DEFAULTS`` and ``PROFILES``: ``{"section.key": value}`` overrides of the shared defaults
# that make the case's own default config, and named variants on top of it (``quick``,
# ``paper``, which every built-in case has), applied by ``pfdem defaults CASE [--profile NAME]``.
MEMBERS = ("Params", "State", "build", "step", "done", "progress", "record", "snapshot", "static")


def no_criterion(state: Any, config: Config) -> bool:
    """The ``done`` of a case that runs for ``run.max_iterations``."""
    return False


def iteration_progress(state: Any, config: Config) -> float:
    """The ``progress`` of a case that runs for ``run.max_iterations``."""
    return min(1.0, state.iteration / config.run.max_iterations)


def width_length_param():
    """The ``width_length`` parameter of a case that records sphericities."""
    return param(
        "feret",
        "-",
        "length and width of the width-to-length sphericity: maximum "
        "Feret length and the extent across it (the original code) or the "
        "minimum-area bounding rectangle",
    )


def available() -> dict[str, str]:
    """Every case name and its module: the built-in ones and those of installed packages."""
    found = {e.name: e.value for e in entry_points(group=GROUP)}
    return {**found, **BUILT_IN}


def get(name: object) -> Case:
    """The module of case ``name``; a one-line :class:`ConfigError` for an unknown one or a
    module that lacks part of :class:`Case`."""
    names = available()
    if not isinstance(name, str) or name not in names:
        raise ConfigError(f"unknown case {name!r}; available: {', '.join(sorted(names))}")
    try:
        module: ModuleType = importlib.import_module(names[name])
    except ImportError as err:
        raise ConfigError(
            f"case {name!r}: its module {names[name]!r} does not import: {err}"
        ) from None
    missing = [m for m in MEMBERS if not hasattr(module, m)]
    if missing:
        raise ConfigError(f"case {name!r} ({names[name]}) lacks {', '.join(missing)}")
    return module


def params_type(name: object) -> type:
    """The ``Params`` dataclass of case ``name`` (what :func:`pfdem.config.loads` needs)."""
    return get(name).Params
