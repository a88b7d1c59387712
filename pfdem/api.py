"""The Python API: a case's config, a run, its file, and the pieces of a sample, in a script or
a notebook. Everything here is also reachable as ``pfdem.NAME`` (``from pfdem import ...``).

>>> import pfdem
>>> config = pfdem.defaults("disk_dissolution", "quick", {"case_params.sample.grains": 60})
>>> run = pfdem.run(config, "runs/disks.nc")        # build, iterate, record; an xarray.Dataset
>>> run.k0.plot()

or step by step, with the case's own functions::

    case = pfdem.case("disk_dissolution")
    state = case.build(config)
    state = case.step(state, config)
    case.record(state)["k0"]
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
import xarray as xr

from pfdem import driver, resolution
from pfdem.cases import Case, get
from pfdem.cases.oedometer import build_sample
from pfdem.config import Config, ConfigError, SampleParams, dumps
from pfdem.dem import Stage, measure, relax
from pfdem.dem.sample import Sample
from pfdem.io.netcdf import open_run, open_runs
from pfdem.state import Packing

__all__ = [
    "Case",
    "Config",
    "ConfigError",
    "Packing",
    "SampleParams",
    "Sample",
    "Stage",
    "case",
    "defaults",
    "dumps",
    "load_config",
    "measure",
    "open_run",
    "open_runs",
    "relax",
    "resume",
    "run",
    "sample",
]


def defaults(
    case_name: str, profile: str | None = None, changes: Mapping[str, object] | None = None
) -> Config:
    """The config ``pfdem defaults CASE [--profile PROFILE]`` writes, with ``changes``
    (``{"section.key": value}``, nested sections as ``case_params.sample.grains``)."""
    return resolution.resolve(case_name, profile, changes=changes)


def load_config(text: str) -> Config:
    """A config from its YAML text (what ``pfdem run`` reads; errors are :class:`ConfigError`)."""
    return resolution.load_config(text)


def case(name: str) -> Case:
    """The module of case ``name`` (built-in or registered by another package)."""
    return get(name)


def run(config: Config, path: str | Path, *, force: bool = False, quiet: bool = True) -> xr.Dataset:
    """Build and run ``config`` to its end into the run file ``path`` (with its checkpoint
    beside it, resumable by ``pfdem resume``), and open it. ``quiet``: log lines instead of a
    progress bar."""
    return open_run(driver.run(config, Path(path), force=force, quiet=quiet))


def resume(path: str | Path, *, quiet: bool = True) -> xr.Dataset:
    """Continue the run file ``path`` from its checkpoint to its end, as ``pfdem resume``
    does (a finished run is left as it is), and open it."""
    driver.resume(Path(path), quiet=quiet)
    return open_run(path)


def sample(config: Config) -> Sample:
    """The loaded oedometer sample of ``config.case_params.sample`` as its case builds it
    (drawn with the run's seed, or read from ``sample.file``), disks discretised into
    80-gons: the starting point of a custom study."""
    params = getattr(config.case_params, "sample", None)
    if not isinstance(params, SampleParams):
        raise ConfigError(f"case {config.case} builds no oedometer sample")
    vertices = getattr(config.case_params, "vertices", 80)
    return build_sample(
        config,
        params,
        np.random.default_rng([config.run.seed, 0]),
        discretise=True,
        n_vertices=vertices,
    )
