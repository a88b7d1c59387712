"""Gather the runs of a campaign into one dataset, and summarise them across seeds.

:func:`gather` stacks the per-iteration series of several run files along a new ``run``
dimension, with the run-sheet parameters as coordinates on ``run`` (shorter runs are padded
with NaN). :func:`on_axis` re-samples every run onto a common axis (typically the dissolved
fraction), and :func:`band` gives the mean and inter-quartile band over the runs of each group.

======================  =====================================================
name                    meaning
======================  =====================================================
``run``                 one run of the campaign (a row of its run sheet)
``iteration``           the iteration of each run
``axis`` (e.g. ``dissolved``)  a common abscissa the runs are interpolated onto
======================  =====================================================
"""

from __future__ import annotations

import datetime as _dt
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from pfdem.io import netcdf
from pfdem.io.netcdf import open_run
from pfdem.version import __version__, provenance


def series(run: xr.Dataset) -> xr.Dataset:
    """The per-iteration variables of an opened run."""
    names = [n for n, da in run.data_vars.items() if da.dims == ("iteration",)]
    return run[names]


def gather(
    paths: Sequence[str | Path],
    parameters: Mapping[str, Sequence],
    columns: Mapping[str, str] | None = None,
    title: str | None = None,
) -> xr.Dataset:
    """Stack the series of ``paths`` along ``run``; ``parameters`` maps a run-sheet column to
    one value per path and becomes a coordinate on ``run``.

    ``columns`` maps a column to the config key it sets (``fraction`` →
    ``case_params.sample.dissolvable_fraction``, a campaign's ``columns``): the coordinate takes the
    unit and meaning the run files store for that parameter. The dataset carries the CF
    global attributes (``title``, default "pfdem runs of case CASE").
    """
    if not paths:
        raise ValueError("gather needs at least one run file")
    for name, values in parameters.items():
        if len(values) != len(paths):
            raise ValueError(f"parameter {name!r} has {len(values)} values for {len(paths)} runs")
    runs, first, run_attrs = [], None, []
    for path in paths:
        run = open_run(path)
        first = first if first is not None else run
        run_attrs.append(dict(run.attrs))
        runs.append(series(run).assign_coords(iteration=np.arange(run.sizes["iteration"])))
    out = xr.concat(runs, dim="run", join="outer", combine_attrs="drop")
    out = out.assign_coords(run=np.arange(len(paths)))
    for name, values in parameters.items():
        out = out.assign_coords({name: ("run", np.asarray(values))})
    out = out.assign_coords(path=("run", [str(p) for p in paths]))
    out["run"].attrs = {"units": "1", "long_name": "run number (row of the run sheet)"}
    out["iteration"].attrs = {"units": "1", "long_name": "iteration number"}
    out["path"].attrs = {"long_name": "run file"}
    for name, key in (columns or {}).items():
        if name in parameters:
            about = netcdf.parameter(first, key.replace(".", "_")).attrs
            out[name].attrs = {**about, "long_name": f"{about['long_name']} ({key})"}
    case = first.attrs.get("case", "unknown")
    created = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    out.attrs = {
        **netcdf.cf_attributes(
            title or f"pfdem runs of case {case}",
            f"{created} {len(paths)} run files gathered by pfdem {__version__} (analysis gather)",
        ),
        "platforms": "\n".join(platforms(run_attrs)),
    }
    out.encoding = {}
    for coord in out.coords.values():
        if coord.dtype.kind in "OU":  # text as CF character arrays, not netCDF-4 strings
            coord.encoding = {"dtype": "S1"}
        if coord.dtype.kind == "b":  # stored as int8 0/1: a number, CF wants its unit
            coord.attrs["units"] = "1"
    for name in out.data_vars:
        # attributes from the first run holding the variable; the on-disk encoding of the run
        # files (integer dtypes without a fill value) would turn the NaN padding into garbage
        out[name].attrs = next(r[name].attrs for r in runs if name in r)
        out[name].encoding = {}
    return out


def platforms(attrs: Sequence[Mapping]) -> list[str]:
    """The distinct platforms (sources, system, CPU, compile target, libraries) that run files
    with global attributes ``attrs`` were computed on, one line each; a run file older than
    this record counts as "unrecorded"."""
    keys = tuple(provenance())
    return sorted(
        {
            "; ".join(f"{k} {a[k]}" for k in keys) if all(k in a for k in keys) else "unrecorded"
            for a in attrs
        }
    )


def on_axis(
    gathered: xr.Dataset, axis: str, grid: np.ndarray, name: str | None = None
) -> xr.Dataset:
    """Interpolate every series onto ``grid`` values of the monotonic series ``axis``.

    Each run contributes only inside the range it reached (NaN beyond), so a run that stopped
    early does not extend its last value.
    """
    name = name or axis
    out = {}
    x_all = gathered[axis].values
    for var, da in gathered.data_vars.items():
        if var == axis or da.dims != ("run", "iteration"):
            continue
        rows = []
        for x, y in zip(x_all, da.values.astype(float), strict=True):
            ok = np.isfinite(x) & np.isfinite(y)
            if ok.sum() < 2:
                rows.append(np.full(len(grid), np.nan))
                continue
            xs, ys = x[ok], y[ok]
            order = np.argsort(xs, kind="stable")
            rows.append(np.interp(grid, xs[order], ys[order], left=np.nan, right=np.nan))
        out[var] = xr.DataArray(np.array(rows), dims=("run", name), attrs=da.attrs)
    coords = {k: v for k, v in gathered.coords.items() if v.dims == ("run",)}
    ds = xr.Dataset(out, coords={**coords, name: grid})
    ds[name].attrs = gathered[axis].attrs
    return ds


def common_axis(gathered: xr.Dataset, axis: str, step: float) -> xr.Dataset:
    """``gathered`` on the grid 0, ``step``, … up to the largest value of the series ``axis``
    any run reached (:func:`on_axis`); ``axis = "iteration"`` leaves it as it is."""
    if axis == "iteration":
        return gathered
    top = float(np.nanmax(gathered[axis].values))
    return on_axis(gathered, axis, np.arange(0.0, top + 0.5 * step, step))


def groups(ds: xr.Dataset, by: Sequence[str]) -> list[tuple[tuple, np.ndarray]]:
    """(``by`` values, run indices) of each group of runs with equal ``by`` coordinates, in
    sorted order; one group of every run without ``by``."""
    keys = list(zip(*(ds[b].values.tolist() for b in by), strict=True)) or [()] * ds.sizes["run"]
    return [
        (key, np.array([k for k, other in enumerate(keys) if other == key]))
        for key in sorted(set(keys))
    ]


def group_label(by: Sequence[str], key: tuple) -> str:
    """'b=v, ...' of a group of :func:`groups`, or 'all runs'."""
    return ", ".join(f"{b}={v}" for b, v in zip(by, key, strict=True)) or "all runs"


def band(ds: xr.Dataset, var: str, by: Sequence[str] = ()) -> xr.Dataset:
    """Mean, first and third quartile of ``var`` over the runs, per group of ``by`` values.

    Returns a Dataset with ``mean``, ``q1``, ``q3`` and ``count``; with ``by`` each has a
    ``group`` dimension whose coordinates are the ``by`` values.
    """
    da = ds[var]
    parts = []
    for key, members in groups(ds, by):
        sub = da.isel(run=members)
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            part = xr.Dataset(
                {
                    "mean": sub.mean("run", skipna=True),
                    "q1": sub.quantile(0.25, "run", skipna=True).drop_vars("quantile"),
                    "q3": sub.quantile(0.75, "run", skipna=True).drop_vars("quantile"),
                    "count": sub.notnull().sum("run"),
                }
            )
        part = part.expand_dims(group=[len(parts)])
        for b, value in zip(by, key, strict=True):
            part = part.assign_coords({b: ("group", [value])})
        parts.append(part)
    out = xr.concat(parts, dim="group")
    return out.isel(group=0, drop=True) if not by else out
