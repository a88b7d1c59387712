"""One netCDF4 file per run: created through xarray, then appended record by record.

The file is created by :func:`create` (xarray writes the static variables and the global
attributes: the CF ones — ``Conventions``, ``title``, ``history``, ``source``,
``references`` — the resolved config as YAML text, pfdem version, seed, creation time, and
every run parameter as an attribute of its own, ``case_params_sample_grains`` for
``case_params.sample.grains``; a scalar variable ``parameters`` holds the unit and meaning of each,
as its attributes ``NAME_units`` and ``NAME_long_name``). Each iteration
record and each snapshot is then written at its own index along an unlimited dimension by
re-opening the file in append mode and closing it again, so that

- nothing already written is rewritten (an append costs the record, not the file);
- a process killed between two writes leaves a closed, readable file with every record
  written before the kill;
- writing a record twice at the same index (a resumed run redoing an iteration) overwrites it
  with the same values instead of duplicating it.

HDF5 locks a file while any process has it open, so opening it for writing fails with
``NetCDF: HDF error`` while a reader (``pfdem info``, a gather, a viewer) holds it, and a read
fails while an append holds it: every append (:func:`_append`) and every read
(:func:`open_run`, :func:`inspect_run`) waits for the other to close it and tries again.

:func:`open_run` reads a whole run into memory as an :class:`xarray.Dataset`;
:func:`open_runs` opens several lazily as one dataset along a new ``run`` dimension.
Snapshots may hold the phase-field lattice and fields of the case (``x``, ``y``, ``eta``,
``solute``): float32, zlib-compressed, one chunk per snapshot and phase variable (pictures,
not restarts: the checkpoint keeps them in full precision).
"""

from __future__ import annotations

import datetime as _dt
import importlib.util
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TypeVar

import netCDF4
import numpy as np
import xarray as xr

from pfdem.io.schema import (
    CONTACT,
    FIELD_GRID,
    GRAIN,
    INDEXED,
    PHASE,
    SNAPSHOT,
    SNAPSHOT_CONTACT_FIELDS,
    UNLIMITED,
    VERTEX,
    XY,
    X,
    Y,
    var,
)
from pfdem.version import __version__, provenance

REFERENCES = (
    "Sac-Morane A., Veveakis M., Rattez H. (2024) A Phase-Field Discrete Element Method to "
    "study chemo-mechanical coupling in granular materials. Computer Methods in Applied "
    "Mechanics and Engineering 424, 116900. https://doi.org/10.1016/j.cma.2024.116900"
)
CONVENTIONS = "CF-1.8"
"""The CF version the files follow (the last that the cfchecker of PyPI checks; nothing of
later versions is used)."""
SNAPSHOT_COORDINATES = ("snapshot_time", "snapshot_iteration")
"""Per-snapshot variables that the others name in their ``coordinates`` attribute."""

FILL = {"f8": np.nan, "f4": np.float32(np.nan), "i8": -1, "i4": -1, "i1": -1}
"""Fill of missing values in memory; integers get no ``_FillValue`` on disk so that xarray keeps
them integers (a gap in an integer variable reads as -1 only where the writer put it)."""
FIXED_DIMS = {XY: 2, "wall_edge": 4}


def _attrs(name: str) -> dict[str, object]:
    v = var(name)
    out = {"units": v.units, "long_name": v.long_name, **dict(v.attrs)}
    if "flag_values" in out:  # CF: of the variable's own type
        out["flag_values"] = np.asarray(out["flag_values"], dtype=v.dtype)
    return out


def cf_attributes(title: str, history: str) -> dict[str, str]:
    """The CF global attributes of a pfdem file (run file or gathered file)."""
    return {
        "Conventions": CONVENTIONS,
        "title": title,
        "history": history,
        "source": f"pfdem {__version__}",
        "references": REFERENCES,
    }


def _attribute_value(value: object) -> object | None:
    """A parameter value as a netCDF attribute: numbers (bools as 0/1), text, numeric
    tuples as arrays, tuples of text joined by spaces; None (unset) is not stored."""
    if value is None:
        return None
    if isinstance(value, tuple):
        if all(isinstance(v, str) for v in value):
            return " ".join(value)
        return np.asarray(value, dtype=float if any(isinstance(v, float) for v in value) else int)
    if isinstance(value, bool):
        return int(value)
    return value


APPEND_PATIENCE = 120.0
"""Seconds an append waits for readers to close the run file before it fails."""
READ_PATIENCE = 10.0
"""Seconds a read waits for an append (a few ms each) to close the run file."""
T = TypeVar("T")
_HDF_ERROR = -101
"""netCDF's NC_EHDFERR, the errno of an open that HDF5 refused (its file lock among others)."""


def _patiently(opening: Callable[[], T], patience: float) -> T:
    """``opening()`` once HDF5 lets it open the file: an open it refuses (the file locked by
    another process) is tried again, 10 ms later then up to 1 s apart, for ``patience``
    seconds (the refusal comes before anything is read or written, so trying again is safe)."""
    deadline, pause = time.monotonic() + patience, 0.01
    while True:
        try:
            return opening()
        except OSError as err:
            if err.errno != _HDF_ERROR or time.monotonic() + pause > deadline:
                raise
            time.sleep(pause)
            pause = min(2 * pause, 1.0)


@contextmanager
def _append(path: str | Path) -> Iterator[netCDF4.Dataset]:
    """The file opened for appending, once no reader holds it (:data:`APPEND_PATIENCE`)."""
    with _patiently(lambda: netCDF4.Dataset(path, "a"), APPEND_PATIENCE) as nc:
        yield nc


def create(
    path: str | Path,
    *,
    case: str,
    config_yaml: str,
    seed: int,
    static: Mapping[str, np.ndarray],
    parameters: Mapping[str, tuple[object, str, str]] | None = None,
) -> Path:
    """Create the run file with its global attributes and static per-grain variables.

    Parameters
    ----------
    path : the run file to create (overwritten if it exists; the caller decides).
    case, config_yaml, seed : stored as global attributes ``case``, ``config``, ``seed``.
    static : per-grain arrays ``(G,)`` named in the schema (``kind``, ``initial_radius``).
    parameters : ``{name: (value, unit, meaning)}`` of every run parameter
        (:func:`pfdem.config.parameters`): each value a global attribute ``name``, its unit
        (spelt as UDUNITS and the schema do, ``kg/m3`` for ``kg/m^3``) and meaning attributes
        ``name_units`` and ``name_long_name`` of the variable ``parameters``.
    """
    path = Path(path)
    data_vars = {
        name: xr.Variable(var(name).dims, np.asarray(value, dtype=var(name).dtype), _attrs(name))
        for name, value in static.items()
    }
    created = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    attrs = {
        **cf_attributes(
            f"pfdem run of case {case}", f"{created} created by pfdem {__version__} (pfdem run)"
        ),
        "case": case,
        "pfdem_version": __version__,
        "seed": int(seed),
        "created": created,
        **provenance(),
        "config": config_yaml,
    }
    about = _attrs("parameters")
    for name, (value, unit, doc) in (parameters or {}).items():
        stored = _attribute_value(value)
        if stored is not None:
            attrs[name] = stored
            about[f"{name}_units"] = unit.replace("^", "")  # UDUNITS' m3, as the schema's
            about[f"{name}_long_name"] = doc
    if parameters:
        data_vars["parameters"] = xr.Variable((), np.int8(0), about)
    coords = {}
    if static:
        n_grains = len(next(iter(static.values())))
        coords[GRAIN] = xr.Variable(GRAIN, np.arange(n_grains), _attrs(GRAIN))
    xr.Dataset(data_vars, coords, attrs=attrs).to_netcdf(path, engine="netcdf4", format="NETCDF4")
    with _append(path) as nc:
        for dim in UNLIMITED:
            nc.createDimension(dim, None)
    return path


def _variable(
    nc: netCDF4.Dataset, name: str, shape: tuple[int, ...], coordinates: str = ""
) -> netCDF4.Variable:
    """The netCDF variable ``name``, created from the schema on first use (with the index
    variable of each new dimension of :data:`~pfdem.io.schema.INDEXED` of fixed size, and
    ``coordinates`` as its CF attribute if given)."""
    if name in nc.variables:
        return nc.variables[name]
    v = var(name)
    for dim, size in zip(v.dims, shape, strict=True):
        if dim not in nc.dimensions:
            nc.createDimension(dim, None if dim in UNLIMITED else FIXED_DIMS.get(dim, size))
            if dim in INDEXED and dim not in UNLIMITED and dim != name:
                _variable(nc, dim, (size,))[:] = np.arange(size)
    big = len(v.dims) >= 3
    fill = FILL[v.dtype] if v.dtype.startswith("f") else False
    chunks = None
    if v.dims[-2:] == (Y, X):  # one chunk per lattice picture
        chunks = [1] * (len(v.dims) - 2) + list(shape[-2:])
    out = nc.createVariable(
        name,
        v.dtype,
        v.dims,
        fill_value=fill,
        zlib=big,
        complevel=4 if big else None,
        chunksizes=chunks,
    )
    out.setncatts(_attrs(name))
    if coordinates:
        out.coordinates = coordinates
    return out


def _index(nc: netCDF4.Dataset, dim: str, where: slice) -> None:
    """Write the index coordinate of unlimited ``dim`` at the positions ``where``."""
    _variable(nc, dim, (1,))[where] = np.arange(where.start, where.stop)


def add_history(path: str | Path, what: str) -> None:
    """Append a dated line ``what`` to the CF ``history`` attribute of a file."""
    stamp = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    with _append(path) as nc:
        before = nc.getncattr("history") if "history" in nc.ncattrs() else ""
        nc.history = f"{before}\n{stamp} {what}".lstrip("\n")


def write_record(path: str | Path, index: int, values: Mapping[str, float]) -> None:
    """Write one iteration's scalars at position ``index`` of the ``iteration`` dimension."""
    with _append(path) as nc:
        for name, value in values.items():
            _variable(nc, name, (1,))[index] = value


def write_snapshot(path: str | Path, index: int, values: Mapping[str, np.ndarray]) -> None:
    """Write snapshot ``index``: per-grain arrays (scattered by ``grain_id``), contacts and
    phase-field pictures.

    ``values`` holds ``grain_id`` (G,) int, per-grain arrays named in the schema with leading
    dimension G, the contact arrays ``contact_*`` (C, ...), optional scalars such as
    ``snapshot_iteration``, ``snapshot_time`` s or ``walls`` (4,) m, and optionally a case's
    fields: the lattice ``x`` (nx,) m and ``y`` (ny,) m (written with the first snapshot),
    ``eta`` (P, ny, nx) and ``solute`` (ny, nx), stored as float32.
    """
    values = dict(values)
    grain_id = np.asarray(values.pop("grain_id"), dtype=int)
    contacts = {k: np.asarray(values.pop(k)) for k in SNAPSHOT_CONTACT_FIELDS if k in values}
    grid = {k: np.asarray(values.pop(k), dtype=float) for k in FIELD_GRID if k in values}
    coordinates = " ".join(n for n in SNAPSHOT_COORDINATES if n in values)
    with _append(path) as nc:
        _index(nc, SNAPSHOT, slice(index, index + 1))
        for name, value in grid.items():
            if name not in nc.variables:
                _variable(nc, name, value.shape)[:] = value
        n_grains = len(nc.dimensions[GRAIN]) if GRAIN in nc.dimensions else None
        for name, value in values.items():
            value = np.asarray(value)
            dims = var(name).dims
            tie = "" if name in SNAPSHOT_COORDINATES else coordinates
            if GRAIN in dims:
                full = np.full((n_grains, *value.shape[1:]), FILL[var(name).dtype], var(name).dtype)
                full[grain_id] = value
                if VERTEX in dims and VERTEX in nc.dimensions:
                    if value.shape[1] != len(nc.dimensions[VERTEX]):
                        raise ValueError(
                            f"'{name}' has {value.shape[1]} vertices per grain, the file "
                            f"{len(nc.dimensions[VERTEX])}"
                        )
                _variable(nc, name, (1, *full.shape), tie)[index] = full
            elif PHASE in dims:
                _variable(nc, name, (1, *value.shape), tie)[index, : len(value)] = value
                _index(nc, PHASE, slice(0, len(value)))
            else:
                _variable(nc, name, (1, *value.shape), tie)[index] = value
        if contacts:
            count = len(next(iter(contacts.values())))
            start = 0
            if index > 0:
                start_var, count_var = nc.variables["contact_start"], nc.variables["contact_count"]
                start = int(start_var[index - 1]) + int(count_var[index - 1])
            _variable(nc, "contact_start", (1,), coordinates)[index] = start
            _variable(nc, "contact_count", (1,), coordinates)[index] = count
            for name, value in contacts.items():
                target = _variable(nc, name, (count, *value.shape[1:]))
                if count:
                    target[start : start + count] = value
            if count:
                _index(nc, CONTACT, slice(start, start + count))


def open_run(path: str | Path) -> xr.Dataset:
    """The whole run file as an in-memory :class:`xarray.Dataset` (the file is closed)."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"no run file at {path}")
    with _patiently(lambda: xr.open_dataset(path, engine="netcdf4"), READ_PATIENCE) as ds:
        return ds.load()


def parameter(run: xr.Dataset, name: str) -> xr.Variable:
    """Run parameter ``name`` (e.g. ``case_params_grains``) of an opened run file as a scalar
    variable with the ``units`` and ``long_name`` the file stores for it; KeyError if the
    file has no such parameter."""
    about = run["parameters"].attrs if "parameters" in run.variables else {}
    if name not in run.attrs or f"{name}_units" not in about:
        raise KeyError(f"the run file has no run parameter {name!r}")
    attrs = {"long_name": about[f"{name}_long_name"]}
    if about[f"{name}_units"] != "-":  # text and switches have no unit
        attrs["units"] = about[f"{name}_units"]
    return xr.Variable((), run.attrs[name], attrs)


def _parameters_as_coordinates(run: xr.Dataset) -> xr.Dataset:
    """The scalar run parameters of ``run`` as scalar coordinates (array-valued ones, e.g. a
    size distribution, stay attributes)."""
    if "parameters" not in run.variables:
        return run
    names = [k.removesuffix("_units") for k in run["parameters"].attrs if k.endswith("_units")]
    scalar = {n: parameter(run, n) for n in names if np.ndim(run.attrs[n]) == 0}
    return run.drop_vars("parameters").assign_coords(scalar)


def open_runs(paths: Sequence[str | Path]) -> xr.Dataset:
    """Several run files as one lazily read dataset along a new ``run`` dimension (needs
    dask: ``pip install -e ".[dask]"``).

    It is :func:`xarray.open_mfdataset` with ``combine="nested", concat_dim="run",
    join="outer"``: every dimension has an index, so runs with different numbers of
    iterations, snapshots, contacts or grains line up and are padded with NaN. The scalar run
    parameters become coordinates (along ``run`` where the runs differ, e.g. ``run_seed``),
    with their units and long names; attributes the runs share are kept. Runs of different
    cases, or that xarray cannot combine, are a one-line ValueError naming the difference.
    """
    paths = [Path(p) for p in paths]
    missing = [str(p) for p in paths if not p.is_file()]
    if missing:
        raise FileNotFoundError(f"no run file at {', '.join(missing)}")
    if importlib.util.find_spec("dask") is None:
        raise ValueError('open_runs needs dask: pip install "pfdem[dask]"')
    cases = {}
    for path in paths:
        cases.setdefault(str(attributes(path).get("case", "no case")), path)
    if len(cases) > 1:
        (one, first), (other, second) = list(cases.items())[:2]
        raise ValueError(
            f"cannot open runs of different cases as one dataset: {first} is a run of {one}, "
            f"{second} of {other}"
        )
    try:
        return xr.open_mfdataset(
            paths,
            combine="nested",
            concat_dim="run",
            join="outer",
            engine="netcdf4",
            preprocess=_parameters_as_coordinates,
            combine_attrs="drop_conflicts",
        )
    except ValueError as err:
        raise ValueError(
            f"cannot open {len(paths)} runs as one dataset: {str(err).splitlines()[0]}"
        ) from None


@contextmanager
def inspect_run(path: str | Path) -> Iterator[xr.Dataset]:
    """A run file opened lazily (nothing is read until indexed) for a quick look at a file
    that may come from anyone; ValueError in one line for a file that is not netCDF or not a
    pfdem run file (no ``config`` and ``case`` attributes)."""
    path = Path(path)
    if path.is_dir():
        raise ValueError(f"{path} is a directory, not a run file")
    if not path.is_file():
        raise FileNotFoundError(f"no run file at {path}")
    try:
        ds = _patiently(lambda: xr.open_dataset(path, engine="netcdf4", cache=False), READ_PATIENCE)
    except (OSError, ValueError):
        hint = "; it is a checkpoint: name its run file" if path.name.endswith(".ckpt.npz") else ""
        raise ValueError(f"{path} is not a netCDF file pfdem can read{hint}") from None
    try:
        if not {"config", "case"} <= set(ds.attrs):
            raise ValueError(f"{path} is not a pfdem run file (no 'config' and 'case' attributes)")
        yield ds
    finally:
        ds.close()


def snapshot_contacts(run: xr.Dataset, snapshot: int) -> xr.Dataset:
    """The contacts of one snapshot, as a Dataset along ``contact``."""
    start = int(run["contact_start"][snapshot])
    count = int(run["contact_count"][snapshot])
    names = [n for n in SNAPSHOT_CONTACT_FIELDS if n in run]
    return run[names].isel({CONTACT: slice(start, start + count)})


def attributes(path: str | Path) -> dict[str, object]:
    """The global attributes of a run file, without reading its data."""
    with netCDF4.Dataset(path, "r") as nc:
        return {k: nc.getncattr(k) for k in nc.ncattrs()}
