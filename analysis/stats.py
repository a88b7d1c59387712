"""Campaign statistics: spread over seeds, representative parameters, noise of series.

Pure functions of gathered datasets (:mod:`analysis.gather`): dims ``run`` × ``iteration``, or
``run`` × a common axis after :func:`analysis.gather.on_axis`, with the run-sheet columns as
coordinates on ``run``.

==========  ==========================================================================
name        meaning
==========  ==========================================================================
spread      Q3 − Q1 over the runs of one parameter value, averaged over the common axis
            (where all those runs are defined), with a bootstrap interval over the runs
bias        mean over the axis of |mean curve − mean curve of the reference parameter|
noise       Q3 − Q1 over the late iterations of one run that share a value of ``x``
reference   the most demanding parameter value (largest N, smallest step): the best estimate
at          the mean of a variable at given values of the axis, with a Student-t
            confidence interval over the runs of a group (and of paired differences)
deviation   of a run from its paired reference run (same seed, the most demanding
            parameter value): the largest |difference| of a variable at the run's own
            records over the early part of the axis (the paper's "initial fast decrease")
==========  ==========================================================================
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np
import xarray as xr
from scipy import stats as scipy_stats

from analysis.gather import band, groups, on_axis

STATISTICS = ("iqr", "median")


def _window(ds: xr.Dataset, var: str, window: tuple[float, float]) -> xr.Dataset:
    axis = [d for d in ds[var].dims if d != "run"][0]
    inside = (ds[axis] >= window[0]) & (ds[axis] <= window[1])
    if not bool(inside.any()):
        raise ValueError(f"no point of {axis} lies in [{window[0]}, {window[1]}]")
    return ds.isel({axis: np.nonzero(inside.values)[0]})


def _nanmean(da: xr.DataArray, dim: str) -> xr.DataArray:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return da.mean(dim, skipna=True)


def _complete(stats: xr.Dataset, axis: str) -> xr.Dataset:
    """The band statistics only where every run of the group is defined (a run that stopped
    earlier than the others would narrow the band at the end of the axis)."""
    full = stats["count"] == stats["count"].max(axis)
    return stats[["mean", "q1", "q3"]].where(full)


def spread(
    ds: xr.Dataset, var: str, parameter: str, window: tuple[float, float] = (0.0, np.inf)
) -> xr.DataArray:
    """Q3 − Q1 of ``var`` over the runs of each ``parameter`` value, averaged over the part
    of the common axis inside ``window``; indexed by the parameter, sorted."""
    inner = _window(ds, var, window)
    axis = [d for d in inner[var].dims if d != "run"][0]
    stats = _complete(band(inner, var, [parameter]), axis)
    width = _nanmean(stats["q3"] - stats["q1"], axis)
    out = xr.DataArray(
        width.values,
        dims=(parameter,),
        coords={parameter: stats[parameter].values},
        name=f"spread_{var}",
    )
    return out.sortby(parameter)


def spread_interval(
    ds: xr.Dataset,
    var: str,
    parameter: str,
    window: tuple[float, float] = (0.0, np.inf),
    confidence: float = 0.95,
    resamples: int = 2000,
    seed: int = 0,
) -> dict:
    """:func:`spread` of each ``parameter`` value with its bootstrap ``confidence`` interval
    (the runs of the value resampled with replacement ``resamples`` times, the statistic
    recomputed on the same axis points) and the number of runs n; lists sorted by value."""
    inner = _window(ds, var, window)
    axis = [d for d in inner[var].dims if d != "run"][0]
    rng = np.random.default_rng(seed)
    rows = []
    for (value,), members in groups(inner, [parameter]):
        grid = inner[var].isel(run=members).transpose("run", axis).values.astype(float)
        grid = grid[:, np.isfinite(grid).all(axis=0)]  # where every run of the value is
        n = len(members)
        if grid.shape[1] == 0:
            rows.append((value, n, np.nan, np.nan, np.nan))
            continue
        q1, q3 = np.quantile(grid, [0.25, 0.75], axis=0)
        picks = grid[rng.integers(0, n, (resamples, n))]  # (resamples, n, axis)
        b1, b3 = np.quantile(picks, [0.25, 0.75], axis=1)
        boot = (b3 - b1).mean(axis=-1)
        low, high = np.quantile(boot, [(1 - confidence) / 2, (1 + confidence) / 2])
        rows.append((value, n, float((q3 - q1).mean()), float(low), float(high)))
    rows.sort(key=lambda r: r[0])
    names = ("values", "n", "spread", "low", "high")
    return {
        "confidence": confidence,
        "resamples": resamples,
        **{k: [r[c] for r in rows] for c, k in enumerate(names)},
    }


def _first_from(order: list, ok: dict) -> object:
    """The last value of ``order`` (most demanding first) before the first that fails."""
    chosen = None
    for v in order:
        if not ok[v]:
            break
        chosen = v
    return chosen


def deviation(
    gathered: xr.Dataset,
    var: str,
    axis: str,
    parameter: str,
    reference,
    match: Sequence[str],
    early: float,
) -> xr.Dataset:
    """For every run with a paired reference run (``parameter`` = ``reference`` and the same
    ``match`` columns, e.g. the seed: the same sample): the largest |``var`` − the reference
    run's ``var``| at the run's own records with ``axis`` ≤ ``early``, the reference
    interpolated linearly on ``axis``. A (run,) Dataset ``deviation`` with the run-sheet
    coordinates; runs without a pair, and the reference runs, are left out."""
    key = list(zip(*(gathered[m].values.tolist() for m in match), strict=True))
    flag = [same(v, reference) for v in gathered[parameter].values.tolist()]
    base = {key[r]: r for r in range(len(flag)) if flag[r]}
    out, runs = [], []
    for r in range(len(flag)):
        if flag[r] or key[r] not in base:
            continue
        x, y = gathered[axis].values[r], gathered[var].values[r].astype(float)
        xr_, yr = gathered[axis].values[base[key[r]]], gathered[var].values[base[key[r]]]
        ok, ok_r = np.isfinite(x) & np.isfinite(y), np.isfinite(xr_) & np.isfinite(yr)
        inside = ok & (x <= early) & (x <= xr_[ok_r].max())
        if not inside.any():
            continue
        order = np.argsort(xr_[ok_r], kind="stable")
        ref = np.interp(x[inside], xr_[ok_r][order], yr[ok_r].astype(float)[order])
        out.append(float(np.abs(y[inside] - ref).max()))
        runs.append(r)
    if not runs:
        raise ValueError(f"no run has a paired {parameter} = {reference} run")
    coords = {k: ("run", v.values[runs]) for k, v in gathered.coords.items() if v.dims == ("run",)}
    return xr.Dataset({"deviation": ("run", np.array(out))}, coords=coords)


def bias(
    ds: xr.Dataset,
    var: str,
    parameter: str,
    reference,
    window: tuple[float, float] = (0.0, np.inf),
) -> xr.DataArray:
    """Mean over the axis of |mean curve of each parameter value − that of ``reference``|,
    where both are defined; indexed by the parameter, sorted."""
    inner = _window(ds, var, window)
    axis = [d for d in inner[var].dims if d != "run"][0]
    stats = _complete(band(inner, var, [parameter]), axis)
    values = stats[parameter].values
    if reference not in values.tolist():
        raise ValueError(f"reference {parameter}={reference!r} is not in the runs: {values}")
    ref = stats["mean"].isel(group=values.tolist().index(reference))
    dev = _nanmean(np.abs(stats["mean"] - ref), axis)
    out = xr.DataArray(dev.values, dims=(parameter,), coords={parameter: values}, name="bias")
    return out.sortby(parameter)


def representative(
    ds: xr.Dataset,
    var: str,
    parameter: str,
    better: str,
    tolerance: float,
    window: tuple[float, float] = (0.0, np.inf),
    confidence: float = 0.95,
) -> dict:
    """The least demanding parameter value from which every more demanding one has a spread
    and a bias (against the most demanding value) within ``tolerance``.

    ``better`` is ``"larger"`` (e.g. grain count: more is more representative) or
    ``"smaller"`` (e.g. radius step). Returns the per-value n, spread with its bootstrap
    interval (:func:`spread_interval`), spread·√value (constant where the spread is the
    sampling noise of averages over a representative sample), bias, the reference, and
    ``representative`` (None if even the reference fails), also decided on the upper
    (``representative_upper``: conservative) and lower ends of the intervals: where the three
    differ, the runs cannot tell those values apart at that confidence.
    """
    if better not in ("larger", "smaller"):
        raise ValueError(f"better must be 'larger' or 'smaller', got {better!r}")
    width = spread_interval(ds, var, parameter, window, confidence)
    values = width["values"]
    order = values[::-1] if better == "larger" else values  # most demanding first
    dev = bias(ds, var, parameter, order[0], window)
    deviation_of = {v: float(dev.sel({parameter: v})) for v in values}

    def decide(spreads: list[float]) -> object:
        ok = {
            v: bool(s <= tolerance and deviation_of[v] <= tolerance)
            for v, s in zip(values, spreads, strict=True)
        }
        return _first_from(order, ok)

    return {
        "variable": var,
        "parameter": parameter,
        "better": better,
        "tolerance": tolerance,
        "confidence": confidence,
        "reference": order[0],
        "values": values,
        "n": width["n"],
        "spread": width["spread"],
        "spread_low": width["low"],
        "spread_high": width["high"],
        "spread_sqrt": [
            s * float(np.sqrt(v)) for v, s in zip(values, width["spread"], strict=True)
        ],
        "bias": [deviation_of[v] for v in values],
        "within_tolerance": [
            bool(s <= tolerance and deviation_of[v] <= tolerance)
            for v, s in zip(values, width["spread"], strict=True)
        ],
        "representative": decide(width["spread"]),
        "representative_upper": decide(width["high"]),
        "representative_lower": decide(width["low"]),
    }


def time_step(
    gathered: xr.Dataset,
    ds_on_axis: xr.Dataset,
    var: str,
    axis: str,
    parameter: str,
    match: Sequence[str],
    tolerance: float,
    early: float = 0.1,
    window: tuple[float, float] = (0.0, np.inf),
    confidence: float = 0.95,
) -> dict:
    """The representative step: the largest ``parameter`` value from which every smaller one
    follows the smallest value's runs on the same samples (:func:`deviation` over ``axis`` ≤
    ``early``: its mean over the pairs, and the upper end of its Student-t interval, ≤
    ``tolerance``), with the spread over independent samples (:func:`spread_interval`) of
    each value beside it. ``gathered`` holds the per-iteration series, ``ds_on_axis`` the
    same runs on the common axis."""
    values = sorted(set(gathered[parameter].values.tolist()))
    reference = values[0]
    dev = deviation(gathered, var, axis, parameter, reference, match, early)
    rows = {
        v: mean_interval(
            dev["deviation"].values[[same(p, v) for p in dev[parameter].values.tolist()]],
            confidence,
        )
        for v in values[1:]
    }
    order = values[1:]

    def decide(key: str) -> object:
        ok = {v: bool(np.isfinite(rows[v][key]) and rows[v][key] <= tolerance) for v in order}
        chosen = _first_from(order, ok)
        return reference if chosen is None else chosen

    width = spread_interval(ds_on_axis, var, parameter, window, confidence)
    return {
        "variable": var,
        "parameter": parameter,
        "tolerance": tolerance,
        "early": early,
        "confidence": confidence,
        "reference": reference,
        "match": list(match),
        "values": order,
        "pairs": [rows[v]["n"] for v in order],
        "deviation": [rows[v]["mean"] for v in order],
        "deviation_low": [rows[v]["low"] for v in order],
        "deviation_high": [rows[v]["high"] for v in order],
        "spread": dict(
            zip(
                ("values", "n", "spread", "low", "high"),
                (width[k] for k in ("values", "n", "spread", "low", "high")),
                strict=True,
            )
        ),
        "representative": decide("mean"),
        "representative_upper": decide("high"),
    }


def series_table(gathered: xr.Dataset, variables: Sequence[str], x: str, hue: str | None = None):
    """Mean over runs and iterations of ``variables`` for each (hue, x) pair of values of the
    series ``hue`` and ``x``; a Dataset with dims (``hue``,) ``x`` (NaN where a pair is absent)."""
    frame = gathered[[x, *([hue] if hue else []), *variables]].to_dataframe().dropna(subset=[x])
    keys = [hue, x] if hue else [x]
    if frame.empty:
        raise ValueError(f"no run records the series {x!r}")
    table = frame.groupby(keys)[list(variables)].mean()
    out = xr.Dataset.from_dataframe(table)
    for name in variables:
        out[name].attrs = gathered[name].attrs
    for name in keys:
        out[name].attrs = gathered[name].attrs
    return out


def noise(
    gathered: xr.Dataset, var: str, x: str, late: float = 0.5, statistic: str = "iqr"
) -> xr.DataArray:
    """Per run and value of the series ``x``: Q3 − Q1 (``iqr``) or the median of ``var`` over
    the last ``late`` fraction of the iterations having that value; dims (run, ``x``)."""
    if statistic not in STATISTICS:
        raise ValueError(f"statistic must be one of {STATISTICS}, got {statistic!r}")
    if not 0 < late <= 1:
        raise ValueError(f"late must be in (0, 1], got {late}")
    both = np.isfinite(gathered[x].values) & np.isfinite(gathered[var].values.astype(float))
    xs = np.unique(gathered[x].values[both])
    if not len(xs):
        raise ValueError(f"no run records both {x!r} and {var!r}")
    out = np.full((gathered.sizes["run"], len(xs)), np.nan)
    for r in range(gathered.sizes["run"]):
        xr_, yr = gathered[x].values[r], gathered[var].values[r].astype(float)
        for k, value in enumerate(xs):
            y = yr[(xr_ == value) & np.isfinite(yr)]
            y = y[len(y) - max(1, int(round(late * len(y)))) :] if len(y) else y
            if len(y):
                q1, q2, q3 = np.quantile(y, [0.25, 0.5, 0.75])
                out[r, k] = q3 - q1 if statistic == "iqr" else q2
    coords = {x: xs, **{k: v for k, v in gathered.coords.items() if v.dims == ("run",)}}
    da = xr.DataArray(out, dims=("run", x), coords=coords, name=f"{statistic}_{var}")
    da[x].attrs = gathered[x].attrs
    return da


def same(value, reference) -> bool:
    """Run-sheet values compared as text (``false`` in a sheet, False or 0 once gathered)."""

    def text(v) -> str:
        return {"0": "false", "1": "true"}.get(str(v).lower(), str(v).lower())

    return text(value) == text(reference)


def mean_interval(values: np.ndarray, confidence: float = 0.95) -> dict:
    """n, mean and the Student-t ``confidence`` interval of the mean of the finite
    ``values`` (1-D); the interval is NaN below two values."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    n = len(v)
    if n == 0:
        return {"n": 0, "mean": np.nan, "low": np.nan, "high": np.nan}
    mean = float(v.mean())
    if n < 2:
        return {"n": 1, "mean": mean, "low": np.nan, "high": np.nan}
    half = float(scipy_stats.t.ppf(0.5 + confidence / 2, n - 1) * v.std(ddof=1) / np.sqrt(n))
    return {"n": n, "mean": mean, "low": mean - half, "high": mean + half}


def slope_interval(x: np.ndarray, y: np.ndarray, confidence: float = 0.95) -> dict:
    """n, the least-squares slope of ``y`` on ``x`` (1-D, same length) and its ``confidence``
    interval from the Newey–West (HAC) standard error: Bartlett weights with Andrews' (1991)
    AR(1) plug-in bandwidth 1.1447·(α·n)^(1/3), α = 4ρ²/((1 − ρ)²(1 + ρ)²), ρ the lag-one
    correlation of the slope's scores (at most 0.97), Student t with n − 2 degrees of
    freedom. The residuals of a creep curve about a straight line are serially correlated
    (they drift together), and the plain standard error of the slope would then be far too
    small. NaN bounds below four points."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    n = len(x)
    if n < 2:
        return {"n": n, "mean": np.nan, "low": np.nan, "high": np.nan}
    dx = x - x.mean()
    slope = float(dx @ (y - y.mean()) / (dx @ dx))
    if n < 4:
        return {"n": n, "mean": slope, "low": np.nan, "high": np.nan}
    score = dx * (y - y.mean() - slope * dx)  # the slope's estimating equation, per point
    rho = min(float(score[1:] @ score[:-1] / (score[:-1] @ score[:-1])), 0.97)
    alpha = 4 * rho**2 / ((1 - rho) ** 2 * (1 + rho) ** 2)
    lags = min(int(1.1447 * (alpha * n) ** (1 / 3)), n - 1)
    long_run = score @ score
    for lag in range(1, lags + 1):
        long_run += 2 * (1 - lag / (lags + 1)) * (score[lag:] @ score[:-lag])
    half = float(scipy_stats.t.ppf(0.5 + confidence / 2, n - 2) * np.sqrt(long_run) / (dx @ dx))
    return {"n": n, "mean": slope, "low": slope - half, "high": slope + half}


def difference_interval(a: np.ndarray, b: np.ndarray, confidence: float = 0.95) -> dict:
    """n of each, the difference of the means mean(b) − mean(a) of the finite values and its
    Welch ``confidence`` interval (unequal variances, Welch–Satterthwaite degrees of
    freedom); NaN bounds below two values in either. Two groups' intervals that overlap can
    still differ: this interval, not their overlap, says whether they do."""
    a, b = (np.asarray(v, float) for v in (a, b))
    a, b = a[np.isfinite(a)], b[np.isfinite(b)]
    out = {"n_a": len(a), "n_b": len(b), "mean": np.nan, "low": np.nan, "high": np.nan}
    if len(a) == 0 or len(b) == 0:
        return out
    out["mean"] = float(b.mean() - a.mean())
    if len(a) < 2 or len(b) < 2:
        return out
    if a.std() == 0.0 and b.std() == 0.0:
        return out | {"low": out["mean"], "high": out["mean"]}
    welch = scipy_stats.ttest_ind(b, a, equal_var=False).confidence_interval(confidence)
    return out | {"low": float(welch.low), "high": float(welch.high)}


def _at_table(
    values: np.ndarray,
    ds: xr.Dataset,
    names: list[str],
    axis: str,
    at_values: Sequence[float],
    confidence: float,
) -> list[dict]:
    """One row per (group of ``names`` in ``ds``, axis value): the group's ``names``, n,
    mean and interval of ``values`` (run, axis value), one row of ``values`` per run."""
    out = []
    for key, members in groups(ds, names):
        for j, x in enumerate(at_values):
            out.append(
                {
                    **dict(zip(names, key, strict=True)),
                    axis: float(x),
                    **mean_interval(values[members, j], confidence),
                }
            )
    return out


def at(
    gathered: xr.Dataset,
    var: str,
    axis: str,
    values: Sequence[float],
    by: Sequence[str],
    confidence: float = 0.95,
    difference: dict | None = None,
) -> dict:
    """``var`` of every run at the ``values`` of the monotonic series ``axis`` (linear
    interpolation; a run that did not reach a value does not count), summarised per group of
    ``by`` as n, mean and a Student-t ``confidence`` interval over runs.

    ``difference`` = {``column``, ``reference``, ``match``}: also the paired differences of
    every run to its reference run, the one with ``column`` = ``reference`` and the same
    ``match`` columns (e.g. a dissolution run and its no-dissolution control of the same
    seed), summarised per group of the ``by`` columns other than ``column``."""
    grid = on_axis(gathered, axis, np.asarray(values, float))[var].values  # (run, value)
    rows = _at_table(grid, gathered, list(by), axis, values, confidence)
    result = {
        "variable": var,
        "axis": axis,
        "at": list(map(float, values)),
        "confidence": confidence,
        "rows": rows,
    }
    if difference:
        column, reference, match = (
            difference["column"],
            difference["reference"],
            list(difference["match"]),
        )
        flag = [same(v, reference) for v in gathered[column].values.tolist()]
        key_of = list(zip(*(gathered[m].values.tolist() for m in match), strict=True))
        base = {key_of[r]: r for r in range(len(flag)) if flag[r]}
        pairs = [
            (r, base[key_of[r]]) for r in range(len(flag)) if not flag[r] and key_of[r] in base
        ]
        if not pairs:
            raise ValueError(f"no run has a reference run with {column} = {reference}")
        names = [b for b in by if b != column]
        diffs = np.array([grid[r] - grid[c] for r, c in pairs])
        runs = gathered.isel(run=[r for r, _ in pairs])
        rows = _at_table(diffs, runs, names, axis, values, confidence)
        result["difference"] = {
            "column": column,
            "reference": reference,
            "match": match,
            "rows": rows,
        }
    return result


# The verdict rules of the claims file (analysis/claims.yaml): every verdict word is here.
REPRODUCED, DIFFERS, NOT_SEPARATED, NOT_RUN = "reproduced", "differs", "not separated", "not run"
EQUIVALENT, DIFFERENT, INCONCLUSIVE = "equivalent", "different", "inconclusive"
AGREES, DEPARTS, NOT_RECORDED = "agrees", "departs", "not recorded"


def ordering(interval: dict) -> str:
    """An ordering the paper states as "the difference is positive", judged on ``interval``
    (a :func:`difference_interval` or :func:`mean_interval`): reproduced when its 95 % bounds
    lie above 0, differs when below, not separated when they hold 0 or are missing."""
    if not np.isfinite(interval["mean"]):
        return NOT_RUN
    if interval["low"] > 0:
        return REPRODUCED
    if interval["high"] < 0:
        return DIFFERS
    return NOT_SEPARATED


def tost(a: np.ndarray, b: np.ndarray | None, margin: float, alpha: float = 0.05) -> dict:
    """Equivalence of mean(b) − mean(a) (or of mean(a) when ``b`` is None) to 0 within
    ±``margin`` by two one-sided Welch t-tests at ``alpha``: the 1 − 2·alpha interval
    inside (−margin, margin). n, mean, that interval (``low``, ``high``), the 95 % interval
    (``low95``, ``high95``), the margin and the outcome: equivalent, else different when the
    95 % interval excludes 0, else inconclusive."""
    inner = (
        mean_interval(a, 1 - 2 * alpha) if b is None else difference_interval(a, b, 1 - 2 * alpha)
    )
    outer = mean_interval(a, 0.95) if b is None else difference_interval(a, b, 0.95)
    out = inner | {"low95": outer["low"], "high95": outer["high"], "margin": float(margin)}
    if not np.isfinite(inner["mean"]):
        return out | {"outcome": NOT_RUN}
    if -margin < inner["low"] and inner["high"] < margin:
        return out | {"outcome": EQUIVALENT}
    if outer["low"] > 0 or outer["high"] < 0:
        return out | {"outcome": DIFFERENT}
    return out | {"outcome": INCONCLUSIVE}


def number(values: np.ndarray, expect: float, margin: float, interval: dict | None = None) -> dict:
    """The paper's number ``expect`` against ``values``: :func:`mean_interval` (or the given
    ``interval``, e.g. :func:`slope_interval` of a single run) and the outcome, reproduced
    when ``expect`` lies in the 95 % interval or within ``margin`` of the mean, else differs."""
    row = (interval if interval is not None else mean_interval(values)) | {
        "expect": float(expect),
        "margin": float(margin),
    }
    if not row["n"]:
        return row | {"outcome": NOT_RUN}
    inside = bool(row["low"] <= expect <= row["high"])
    near = abs(row["mean"] - expect) <= margin
    return row | {"outcome": REPRODUCED if inside or near else DIFFERS}


def parameter(value, expect, margin: float) -> str:
    """A run's parameter against the paper's: agrees within ``margin`` (element-wise for
    lists, equal for text), else departs; not recorded when the run file has none."""
    if value is None:
        return NOT_RECORDED
    if isinstance(expect, str) or isinstance(value, str):
        return AGREES if str(value).lower() == str(expect).lower() else DEPARTS
    v, e = np.atleast_1d(np.asarray(value, float)), np.atleast_1d(np.asarray(expect, float))
    if v.shape != e.shape:
        return DEPARTS
    return AGREES if bool(np.all(np.abs(v - e) <= margin)) else DEPARTS
