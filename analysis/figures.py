"""Figures: the only module that imports matplotlib.

Each function draws one kind of figure from gathered or single-run datasets and writes a PNG
(or a movie); axes carry the variable's long name and units from the run file. Figures are
built with the object API (no pyplot state, no display needed).
"""

from __future__ import annotations

import json
import shutil
import textwrap
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr
from matplotlib import animation
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.ticker import FixedLocator, NullFormatter, NullLocator

from analysis import stats
from analysis.gather import band, group_label, groups
from pfdem.io.netcdf import snapshot_contacts

KIND_COLOURS = ("#b8b8b8", "#d9822b")  # undissolvable, dissolvable


CONSERVED = ("mass_total",)
"""Conserved series: drawn as the relative drift (M − M₀)/M₀ of each run, never as an axis
that only an offset would show."""


def _drift(da: xr.DataArray) -> xr.DataArray:
    """(M − M₀)/M₀ of every run of ``da`` (run, axis), M₀ its first finite value."""
    values = da.values.astype(float)
    first = np.argmax(np.isfinite(values), axis=1)
    start = values[np.arange(values.shape[0]), first][:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        drift = (values - start) / start
    name = da.attrs.get("long_name", da.name)
    return da.copy(data=drift).assign_attrs(
        long_name=f"relative drift (M − M₀)/M₀ of {name}", units="1"
    )


SYMBOLS = {
    "k0": "$k_0$",
    "sigma_I": r"$\sigma_I$",
    "sigma_II": r"$\sigma_{II}$",
    "vertical_strain": r"$\varepsilon_v$",
    "compacity": "compacity",
    "compacity_net": "net compacity",
    "coordination": "coordination $Z$",
    "dissolved_fraction": "dissolved fraction $f_d$",
    "scheduled_fraction": "scheduled fraction $f_s$",
    "contacts_uu": "uu contacts",
    "contacts_ud": "ud contacts",
    "contacts_dd": "dd contacts",
    "contacts_gw": "grain–wall contacts",
    "time": "$t$",
    "energy_mechanical_centre": r"$E_\mathrm{mec}$, centre",
    "energy_chemical_centre": r"$\chi{}c$, centre",
    "energy_total_centre": r"$E_\mathrm{mec}-\chi{}c$, centre",
}
"""Short axis labels of the common series, symbols in mathtext (a plain "ε_v" shows its
underscore); their long names are in the run files and the captions."""


def _runs(n: int) -> str:
    return f"{n} run" if n == 1 else f"{n} runs"


def _counts(counts: dict[str, int]) -> str:
    """'5 runs each' when every line of a panel has as many runs, else each line's."""
    if len(set(counts.values())) == 1:
        return f"{_runs(next(iter(counts.values())))} each"
    return ", ".join(f"{name}: {_runs(n)}" for name, n in counts.items())


def label(da: xr.DataArray, fallback: str = "", width: int = 45) -> str:
    """'symbol [units]' of a common series, else 'long name [units]', for an axis, wrapped
    to ``width`` characters."""
    name = SYMBOLS.get(str(da.name)) or da.attrs.get("long_name", fallback or da.name or "")
    units = da.attrs.get("units", "")
    return textwrap.fill(f"{name} [{units}]" if units else name, width)


def _groups(ds: xr.Dataset, by: Sequence[str]) -> list[tuple[str, np.ndarray]]:
    """(label, run indices) of each group of equal ``by`` values, in sorted order."""
    return [(group_label(by, key), members) for key, members in groups(ds, by)]


def _grid(count: int, width: float = 4.2, height: float = 3.4):
    """A figure with ``count`` panels on rows of at most four; the unused panels hidden."""
    cols = min(4, count)
    rows = -(-count // cols)
    fig = Figure(figsize=(width * cols, height * rows))
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    for ax in axes[count:]:
        ax.set_visible(False)
    return fig, axes[:count]


def _band(ax, x, da: xr.DataArray, label_text: str, colour=None, converged=None, ls="-"):
    """Mean line and Q1–Q3 band over ``run`` of ``da`` (run, axis) where every run reaches;
    beyond, where only some do, the mean of those as a thin dotted line without band. Where
    ``converged`` (run, axis) is below 1 for any run, the mean is marked with a cross."""
    stats = band(da.to_dataset(name="v"), "v")
    full = (stats["count"] == da.sizes["run"]).values  # bins every run of the group reaches
    mean = stats["mean"].values
    line = ax.plot(x, np.where(full, mean, np.nan), label=label_text, color=colour, ls=ls)[0]
    ax.plot(x, np.where(full, np.nan, mean), color=line.get_color(), ls=":", lw=0.8)
    ax.fill_between(
        x,
        stats["q1"].where(full),
        stats["q3"].where(full),
        color=line.get_color(),
        alpha=0.25,
        lw=0,
    )
    _mark_not_converged(ax, x, mean, converged, line.get_color())


def _mark_not_converged(ax, x, y, converged, colour):
    """Crosses on ``y`` where a relaxation behind the point did not converge (an
    interpolated record between a converged and a not converged one counts as not)."""
    if converged is None:
        return
    bad = np.asarray(converged) < 1.0
    if bad.ndim == 2:  # (run, axis): any run of the group
        bad = bad.any(axis=0)
    if bad.any():
        ax.plot(
            np.asarray(x)[bad],
            np.asarray(y)[bad],
            "x",
            color=colour,
            ms=6,
            mew=1.5,
            label=f"not converged ({int(bad.sum())})",
        )


def _converged(ds: xr.Dataset, members, like: str):
    """The ``converged`` records of ``members`` on the axis of ``like``, or None."""
    if "converged" not in ds or ds["converged"].dims != ds[like].dims:
        return None
    return ds["converged"].isel(run=members).values


def curves(
    ds: xr.Dataset,
    variables: Sequence[str],
    axis: str,
    by: Sequence[str],
    out: str | Path,
    panels: str = "variable",
) -> Path:
    """Mean and inter-quartile band over runs vs ``axis``. ``panels="variable"``: one panel
    per variable, one line per group of the ``by`` parameters; ``"group"``: one panel per
    group, one line per variable (e.g. the contact counts by kind). Crosses mark the points
    behind which a relaxation did not converge (``converged`` = 0 in a run)."""
    if panels not in ("variable", "group"):
        raise ValueError(f"panels must be 'variable' or 'group', got {panels!r}")
    groups = [(f"{text} ({_runs(len(members))})", members) for text, members in _groups(ds, by)]
    ds = ds.assign({v: _drift(ds[v]) for v in variables if v in CONSERVED})
    outer = variables if panels == "variable" else groups
    fig, axes = _grid(len(outer))
    x = ds[axis].values
    for ax, item in zip(axes, outer, strict=True):
        if panels == "variable":
            for text, members in groups:
                _band(
                    ax, x, ds[item].isel(run=members), text, converged=_converged(ds, members, item)
                )
            ax.set_ylabel(label(ds[item], item, 35))
        else:
            text, members = item
            for var in variables:
                _band(
                    ax,
                    x,
                    ds[var].isel(run=members),
                    ds[var].attrs.get("long_name", var),
                    converged=_converged(ds, members, var),
                )
            ax.set_title(text, fontsize="small")
            ax.set_ylabel(
                label(ds[variables[0]], variables[0])
                if len(variables) == 1
                else f"{variables[0].split('_')[0]} [{ds[variables[0]].attrs.get('units', '')}]"
            )
        ax.set_xlabel(label(ds[axis], axis), fontsize="small")
        ax.grid(alpha=0.3)
        ax.ticklabel_format(axis="y", useOffset=False)
        if panels == "group":
            ax.legend(fontsize="x-small")
        elif any(t.startswith("not converged") for t in ax.get_legend_handles_labels()[1]):
            crosses = [
                (h, t)
                for h, t in zip(*ax.get_legend_handles_labels(), strict=True)
                if t.startswith("not converged")
            ]
            ax.legend(*zip(*crosses, strict=True), fontsize="x-small")
    if panels == "group":
        fig.suptitle("lines: mean over runs; bands: Q1–Q3 over runs", fontsize="small")
        return _save(fig, out)
    title = "lines: mean over runs; bands: Q1–Q3 over runs"
    return _save(fig, out, rect=_figure_legend(fig, axes[0], 2, title))


def _figure_legend(fig, ax, columns: int, title: str | None = None):
    """One legend for the whole figure, below the panels, from the lines of ``ax`` (the
    groups, drawn alike in every panel; the 'not converged' crosses left to the panels),
    under ``title``. Returns the rect the panels are laid out in."""
    handles, labels = ax.get_legend_handles_labels()
    keep = [k for k, t in enumerate(labels) if not t.startswith("not converged")]
    ncol = max(1, min(columns, len(keep)))
    fig.legend(
        [handles[k] for k in keep],
        [labels[k] for k in keep],
        loc="lower center",
        ncol=ncol,
        fontsize="small",
        bbox_to_anchor=(0.5, 0.0),
        title=title,
        title_fontsize="small",
    )
    extra = 0.22 * (-(-len(keep) // ncol) + (title is not None)) + 0.1  # inches it needs
    fig.set_figheight(fig.get_figheight() + extra)
    return (0.0, extra / fig.get_figheight(), 1.0, 1.0)


def compare(
    ds: xr.Dataset,
    variables: Sequence[str],
    axis: str,
    by: Sequence[str],
    hue: str,
    out: str | Path,
    dashed: dict | None = None,
) -> Path:
    """One row of panels per variable, one column per group of ``by``; in each panel one
    colour per value of the run-sheet column ``hue`` and, with ``dashed`` = {``column``,
    ``value``}, the runs having that value dashed (e.g. no-dissolution controls). Lines are
    the mean over runs, bands Q1–Q3, both only where every run of the line is defined; the
    title of each column gives its lines' numbers of runs (groups may differ: the legend is
    the figure's), crosses mark records not in equilibrium."""
    groups = _groups(ds, by)
    fig = Figure(figsize=(4.4 * len(groups), 3.0 * len(variables)))
    grid = fig.subplots(len(variables), len(groups), squeeze=False, sharex="col")
    x = ds[axis].values
    hues = sorted(set(ds[hue].values.tolist()), key=str)
    colours = {h: f"C{k}" for k, h in enumerate(hues)}
    control = (
        np.array([stats.same(v, dashed["value"]) for v in ds[dashed["column"]].values])
        if dashed
        else np.zeros(ds.sizes["run"], bool)
    )
    for col, (text, members) in enumerate(groups):
        counts = {}
        for row, var in enumerate(variables):
            ax = grid[row, col]
            for h in hues:
                for is_control in (False, True):
                    chosen = [
                        r for r in members if ds[hue].values[r] == h and control[r] == is_control
                    ]
                    if not chosen:
                        continue
                    name = f"{hue}={h}{', control' if is_control else ''}"
                    counts[name] = len(chosen)
                    sub = ds[var].isel(run=chosen)
                    full = sub.notnull().all("run")
                    _band(
                        ax,
                        x,
                        sub.where(full),
                        name,
                        colours[h],
                        _converged(ds, chosen, var),
                        "--" if is_control else "-",
                    )
            if row == 0:
                ax.set_title(f"{text}\n({_counts(counts)})", fontsize="small")
            if row == len(variables) - 1:
                ax.set_xlabel(label(ds[axis], axis), fontsize="small")
            ax.set_ylabel(label(ds[var], var, 30), fontsize="small")
            ax.grid(alpha=0.3)
    return _save(fig, out, rect=_figure_legend(fig, grid[0, 0], 4))


def runs(ds: xr.Dataset, var: str, axis: str, by: Sequence[str], out: str | Path) -> Path:
    """Every run's curve of ``var`` vs ``axis``, one panel per group of ``by`` (shared y)."""
    groups = _groups(ds, by)
    fig, axes = _grid(len(groups), 3.6, 3.0)
    x = ds[axis].values
    y = ds[var].values
    low, high = np.nanmin(y), np.nanmax(y)
    for ax, (text, members) in zip(axes, groups, strict=True):
        for r in members:
            line = ax.plot(x, y[r], lw=0.8)[0]
            ok = _converged(ds, [r], var)
            _mark_not_converged(ax, x, y[r], None if ok is None else ok[0], line.get_color())
        ax.set_ylim(low - 0.05 * (high - low), high + 0.05 * (high - low))
        ax.set_title(f"{text} ({_runs(len(members))})", fontsize="small")
        ax.grid(alpha=0.3)
    fig.supxlabel(label(ds[axis], axis), fontsize="small")
    fig.supylabel(label(ds[var], var), fontsize="small")
    return _save(fig, out)


def spread(
    ds: xr.Dataset,
    var: str,
    parameter: str,
    out: str | Path,
    window: tuple[float, float],
    tolerance: float | None = None,
    by: Sequence[str] = (),
) -> Path:
    """Inter-quartile spread (Q3 − Q1) over runs of ``var``, averaged over the ``window`` of the
    common axis, against a run-sheet ``parameter``, with its 95 % bootstrap interval and the
    number of runs of each point; one line per group of ``by``; ``tolerance`` dashed."""
    axis = [d for d in ds[var].dims if d != "run"][0]
    fig = Figure(figsize=(5.5, 4))
    ax = fig.subplots()
    for k, (text, members) in enumerate(_groups(ds, by)):
        width = stats.spread_interval(ds.isel(run=members), var, parameter, window)
        x, y = np.array(width["values"], float), np.array(width["spread"])
        err = np.abs(np.array([y - np.array(width["low"]), np.array(width["high"]) - y]))
        counts = sorted(set(width["n"]))
        each = f", n = {counts[0]} each" if len(counts) == 1 else ""
        line = ax.errorbar(
            x,
            y,
            yerr=err,
            fmt="o-",
            capsize=3,
            label=f"Q3 − Q1 over runs{'' if not by else f', {text}'}{each}",
        )
        for xi, yi, n in zip(x, y, width["n"], strict=True) if not each else ():
            ax.annotate(
                f"n={n}",
                (xi, yi),
                textcoords="offset points",
                xytext=(4, 4 + 9 * k),
                fontsize="x-small",
                color=line[0].get_color(),
            )
    if tolerance is not None:
        ax.axhline(tolerance, color="k", ls="--", lw=1, label=f"tolerance {tolerance:g}")
    ax.legend(fontsize="small", title="bars: 95 % bootstrap interval", title_fontsize="x-small")
    ax.set_xlabel(parameter)
    ax.set_ylabel(label(ds[var].rename(None).assign_attrs(long_name=f"Q3 − Q1 of {var}"), var))
    span = (
        f"{axis} ≥ {window[0]:g}"
        if not np.isfinite(window[1])
        else f"{window[0]:g} ≤ {axis} ≤ {window[1]:g}"
    )
    ax.set_title(f"spread of {var}, mean over {span}", fontsize="small")
    ax.grid(alpha=0.3)
    return _save(fig, out)


def deviation(summary: dict, out: str | Path) -> Path:
    """The paired deviations of a time-step summary (:func:`analysis.summary.time_step`):
    mean over pairs and its interval against the step, the spread over independent samples
    beside it, the tolerance dashed; one panel per group of the summary's ``by``."""
    parts = summary.get("groups", {"": summary})
    fig, axes = _grid(len(parts), 5.0, 3.8)
    for ax, (text, part) in zip(axes, parts.items(), strict=True):
        x, y = np.array(part["values"], float), np.array(part["deviation"], float)
        low = np.array([np.nan if v is None else v for v in part["deviation_low"]], float)
        high = np.array([np.nan if v is None else v for v in part["deviation_high"]], float)
        err = np.nan_to_num(np.abs(np.array([y - low, high - y])))
        counts = sorted(set(part["pairs"]))
        each = f", n = {counts[0]} pairs each" if len(counts) == 1 else ""
        ax.errorbar(
            x,
            y,
            yerr=err,
            fmt="o-",
            capsize=3,
            label=f"largest |Δ{part['variable']}| to step {part['reference']:g} on the "
            f"same samples, {part['early']:g} first{each}",
        )
        for xi, yi, n in zip(x, y, part["pairs"], strict=True) if not each else ():
            ax.annotate(
                f"n={n}", (xi, yi), textcoords="offset points", xytext=(4, 4), fontsize="x-small"
            )
        sp = part["spread"]
        ax.plot(
            sp["values"],
            sp["spread"],
            "s--",
            color="grey",
            ms=4,
            label="Q3 − Q1 over independent samples",
        )
        ax.axhline(
            part["tolerance"], color="k", ls="--", lw=1, label=f"tolerance {part['tolerance']:g}"
        )
        ax.set_xscale("log")
        ticks = sp["values"]
        ax.xaxis.set_major_locator(FixedLocator(ticks))
        ax.xaxis.set_minor_locator(NullLocator())
        ax.set_xticks(ticks, [f"{t:g}" for t in ticks], rotation=45, fontsize="x-small")
        ax.set_xlabel(part["parameter"])
        symbol = SYMBOLS.get(part["variable"], part["variable"])
        ax.set_ylabel(f"|Δ{symbol}|, Q3 − Q1 of {symbol}")
        ax.set_title(text or f"chosen: {part['representative']:g}", fontsize="small")
        ax.grid(alpha=0.3)
        ax.legend(
            fontsize="x-small", title="bars: 95 % interval over pairs", title_fontsize="x-small"
        )
    return _save(fig, out)


def quartiles(
    gathered: xr.Dataset, prefixes: Sequence[str], x: str, hue: str, out: str | Path
) -> Path:
    """For each prefix, the recorded ``<prefix>_q1``–``<prefix>_q3`` band and the median vs the
    series ``x``, one colour per value of the series ``hue`` (mean over runs)."""
    names = [f"{p}_{q}" for p in prefixes for q in ("q1", "median", "q3")]
    table = stats.series_table(gathered, names, x, hue)
    fig = Figure(figsize=(5 * len(prefixes), 4))
    axes = fig.subplots(1, len(prefixes), squeeze=False)[0]
    xs = table[x].values
    for ax, prefix in zip(axes, prefixes, strict=True):
        for h in table[hue].values:
            row = table.sel({hue: h})
            line = ax.plot(xs, row[f"{prefix}_median"], "o-", ms=3, label=f"{hue}={h:g}")[0]
            ax.fill_between(
                xs,
                row[f"{prefix}_q1"],
                row[f"{prefix}_q3"],
                color=line.get_color(),
                alpha=0.25,
                lw=0,
            )
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xlabel(label(table[x], x))
        ax.set_ylabel(
            gathered[f"{prefix}_median"].attrs.get("long_name", prefix).replace("median of ", ""),
            fontsize="small",
        )
        ax.set_title(f"{prefix}: median and Q1–Q3", fontsize="small")
        ax.grid(alpha=0.3)
        ax.legend(fontsize="x-small")
    return _save(fig, out)


def noise(
    gathered: xr.Dataset,
    variables: Sequence[str],
    x: str,
    out: str | Path,
    late: float = 0.5,
    statistic: str = "iqr",
    log: bool = False,
    by: Sequence[str] = (),
) -> Path:
    """Per variable: the ``statistic`` (Q3 − Q1 or median) of each run's late series for each
    value of the series ``x``, mean and inter-quartile band over runs, one colour per group
    of the run-sheet columns ``by``."""
    fig = Figure(figsize=(5 * len(variables), 4))
    axes = fig.subplots(1, len(variables), squeeze=False)[0]
    for ax, var in zip(axes, variables, strict=True):
        da = stats.noise(gathered, var, x, late, statistic)
        da = da.isel(run=np.nonzero(np.isfinite(da.values).any(axis=1))[0])
        for k, (text, members) in enumerate(_groups(da.to_dataset(name=var), by)):
            group = da.isel(run=members)
            colour = f"C{k}"
            _band(ax, da[x].values, group, f"{text} ({_runs(len(members))})", colour)
            ax.plot(da[x].values, group.mean("run"), "o", color=colour, ms=3)
        what = "Q3 − Q1" if statistic == "iqr" else "median"
        ax.set_ylabel(
            label(gathered[var].rename(None).assign_attrs(long_name=f"{what} of {var}"), var)
        )
        ax.set_xlabel(label(gathered[x], x))
        ax.set_title(f"{what} over the last {late:.0%} of each {x}", fontsize="small")
        if log:
            ax.set_yscale("log")
        ax.grid(alpha=0.3)
        ax.legend(fontsize="x-small")
    return _save(fig, out)


def trace(
    gathered: xr.Dataset,
    variables: Sequence[str],
    x: str,
    hue: str,
    out: str | Path,
    run: int | None = None,
) -> Path:
    """One run's ``variables`` against the series ``x``, one line per value of ``hue``; by
    default the first run that records all of them."""
    if run is None:
        has = np.all([np.isfinite(gathered[v].values).any(axis=1) for v in variables], axis=0)
        if not has.any():
            raise ValueError(f"no run records all of {list(variables)}")
        run = int(np.argmax(has))
    if not -gathered.sizes["run"] <= run < gathered.sizes["run"]:
        raise ValueError(f"no run {run}: the gathered file holds {gathered.sizes['run']} runs")
    one = gathered.isel(run=run)
    hues = np.unique(one[hue].values[np.isfinite(one[hue].values)])
    fig, axes = _grid(len(variables))
    for ax, var in zip(axes, variables, strict=True):
        for h in hues:
            keep = one[hue].values == h
            ax.plot(one[x].values[keep], one[var].values[keep], lw=1, label=f"{hue}={h:g}")
        ax.set_xlabel(label(one[x], x), fontsize="small")
        ax.set_ylabel(label(one[var], var), fontsize="small")
        ax.ticklabel_format(style="sci", scilimits=(-2, 3), useMathText=True)
        ax.grid(alpha=0.3)
        ax.legend(fontsize="x-small")
    fig.suptitle(
        f"run {run}: {one['path'].item() if 'path' in one.coords else ''}", fontsize="x-small"
    )
    return _save(fig, out)


def _outlines(run: xr.Dataset, s: int):
    vertices = run["vertices"].isel(snapshot=s).values
    present = np.isfinite(vertices[:, 0, 0])
    return vertices[present], run["kind"].values[present]


def _limits(run: xr.Dataset) -> tuple[float, float, float, float]:
    """(x0, x1, y0, y1) mm holding every snapshot's walls (or outlines): a movie's frame."""
    if "walls" in run:
        w = 1e3 * run["walls"].values
        return (
            float(np.nanmin(w[:, 0])),
            float(np.nanmax(w[:, 1])),
            float(np.nanmin(w[:, 2])),
            float(np.nanmax(w[:, 3])),
        )
    v = 1e3 * run["vertices"].values
    return (
        float(np.nanmin(v[..., 0])),
        float(np.nanmax(v[..., 0])),
        float(np.nanmin(v[..., 1])),
        float(np.nanmax(v[..., 1])),
    )


def _title(run: xr.Dataset, s: int) -> str:
    """The run (case, seed), the iteration, and the dissolved fraction or the time there."""
    it = int(run["snapshot_iteration"].values[s]) if "snapshot_iteration" in run else s
    text = f"{run.attrs.get('case', 'run')}, seed {run.attrs.get('seed', '?')}: iteration {it}"
    if "dissolved_fraction" in run and it < run.sizes.get("iteration", 0):
        text += f", {100 * float(run['dissolved_fraction'][it]):.0f} % dissolved"
    elif "time" in run and it < run.sizes.get("iteration", 0):
        text += f", t = {float(run['time'][it]):.3g} s"
    return text


def _fields(ax, run: xr.Dataset, s: int, top: float | None = None) -> bool:
    """The solute c as the background (colours up to ``top``, the largest c of the run by
    default) and every η = ½ line, where the snapshot holds the fields (the pressure-solution
    cases, every ``run.fields_every`` iterations)."""
    if "solute" not in run or not np.isfinite(run["solute"].isel(snapshot=s).values).any():
        return False
    x, y = 1e3 * run["x"].values, 1e3 * run["y"].values
    c = run["solute"].isel(snapshot=s).values
    image = ax.imshow(
        c,
        origin="lower",
        extent=(x[0], x[-1], y[0], y[-1]),
        cmap="Blues",
        vmin=0.0,
        vmax=top or max(float(np.nanmax(run["solute"].values)), 1e-12),
        zorder=0,
    )
    for eta in run["eta"].isel(snapshot=s).values:
        if np.isfinite(eta).any():
            ax.contour(x, y, eta, levels=[0.5], colors="#d9822b", linewidths=0.8, zorder=2)
    ax.figure.colorbar(image, ax=ax, shrink=0.7, label="solute c [1]")
    return True


def _largest_force(run: xr.Dataset, snapshots: Sequence[int]) -> float:
    """The largest contact normal force (N) of the given snapshots: one width scale."""
    if "contact_count" not in run:
        return 0.0
    return max(
        (
            float(np.max(snapshot_contacts(run, s)["contact_fn"].values, initial=0.0))
            for s in snapshots
        ),
        default=0.0,
    )


def _draw_snapshot(
    ax, run: xr.Dataset, s: int, forces: bool = True, limits=None, top: float | None = None
) -> list:
    """Grains (or, with fields, the solute and the η = ½ lines), force chains between
    centroids and to the walls' contact points (width 4 pt at the normal force ``top`` N, the
    snapshot's largest by default), walls; lengths in mm. Returns the legend handles."""
    ax.clear()
    vertices, kind = _outlines(run, s)
    with_fields = _fields(ax, run, s)
    faces = "none" if with_fields else [KIND_COLOURS[k] for k in kind]
    ax.add_collection(
        PolyCollection(1e3 * vertices, facecolors=faces, edgecolors="k", linewidths=0.3, zorder=1)
    )
    handles = [
        Patch(facecolor=c, edgecolor="k", lw=0.3, label=t)
        for c, t in zip(KIND_COLOURS, ("undissolvable", "dissolvable"), strict=True)
        if not with_fields
    ]
    if forces and "contact_count" in run:
        contacts = snapshot_contacts(run, s)
        position = 1e3 * run["position"].isel(snapshot=s).values
        i, j = contacts["contact_i"].values, contacts["contact_j"].values
        fn = contacts["contact_fn"].values
        point = 1e3 * contacts["contact_point"].values
        if len(fn):
            ends = np.where((j >= 0)[:, None], position[np.maximum(j, 0)], point)
            seg = np.stack([position[i], ends], axis=1)
            top = max(top or float(fn.max()), 1e-300)
            ax.add_collection(
                LineCollection(seg, linewidths=4.0 * fn / top, colors="#1f3b73", zorder=3)
            )
            handles.append(
                Line2D(
                    [],
                    [],
                    color="#1f3b73",
                    lw=4.0,
                    label=f"normal force {top:.3g} N (width ∝ force)",
                )
            )
    if "walls" in run:
        x0, x1, y0, y1 = 1e3 * run["walls"].isel(snapshot=s).values
        ax.plot([x0, x1, x1, x0, x0], [y0, y0, y1, y1, y0], "k-", lw=1)
    ax.set_aspect("equal")
    if limits is None:
        ax.autoscale_view()
    else:
        pad = 0.02 * max(limits[1] - limits[0], limits[3] - limits[2])
        ax.set_xlim(limits[0] - pad, limits[1] + pad)
        ax.set_ylim(limits[2] - pad, limits[3] + pad)
    ax.set_title(_title(run, s), fontsize="small")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    return handles


def _legend(fig, handles: list) -> tuple[float, float, float, float]:
    """The legend of a configuration figure below its panels; the panels' rect."""
    if not handles:
        return (0, 0, 1, 1)
    fig.legend(
        handles=handles, fontsize="small", loc="lower center", ncol=len(handles), frameon=False
    )
    return (0, 0.07, 1, 1)


def configuration(run: xr.Dataset, out: str | Path, snapshots: Sequence[int] = (0, -1)) -> Path:
    """Grain outlines (grey undissolvable, orange dissolvable; with the fields of the
    pressure-solution cases, the solute and the η = ½ lines) and the normal-force chains
    (segments between contacting centroids and to the walls' contact points, width ∝ normal
    force), one panel per snapshot on the same axes: by default the built sample and the
    last snapshot, before and after. A snapshot counts from 0 (the built sample), or from the
    end when negative; another number is a ValueError."""
    count = run.sizes.get("snapshot", 0)
    for snapshot in snapshots:
        if not -count <= snapshot < count:
            held = f"0 to {count - 1}, or -{count} to -1 from the end" if count else "none"
            raise ValueError(f"no snapshot {snapshot}: the run holds {count} snapshots ({held})")
    fig = Figure(figsize=(7.5 * len(snapshots), 5.6))
    axes = np.atleast_1d(fig.subplots(1, len(snapshots)))
    chosen = [snapshot % count for snapshot in snapshots]
    top, handles = _largest_force(run, chosen), []
    for ax, snapshot in zip(axes, chosen, strict=True):
        handles = _draw_snapshot(ax, run, snapshot, limits=_limits(run), top=top)
    return _save(fig, out, rect=_legend(fig, handles))


def movie(run: xr.Dataset, out: str | Path, fps: int = 8) -> Path:
    """The snapshots of a run as a movie (fixed axes: the largest box of the run): ``.mp4``
    through ffmpeg, ``.gif`` through Pillow."""
    out = Path(out)
    if out.suffix == ".mp4" and not shutil.which("ffmpeg"):
        raise ValueError("an mp4 movie needs ffmpeg on the PATH; ask for a .gif instead")
    fig = Figure(figsize=(8, 5.6))
    ax = fig.subplots()
    frames, limits = run.sizes["snapshot"], _limits(run)
    top = _largest_force(run, range(frames))
    fig.subplots_adjust(left=0.08, right=0.85, bottom=0.16, top=0.92)

    def draw(s):
        for extra in fig.axes[1:]:  # a colour bar of the previous frame
            extra.remove()
        for old in fig.legends:
            old.remove()
        _legend(fig, _draw_snapshot(ax, run, s, limits=limits, top=top))

    anim = animation.FuncAnimation(fig, draw, frames=frames)
    writer = (
        animation.FFMpegWriter(fps=fps) if out.suffix == ".mp4" else animation.PillowWriter(fps=fps)
    )
    out.parent.mkdir(parents=True, exist_ok=True)
    anim.save(out, writer=writer)
    return out


def _drawn(fig) -> str:
    """What ``fig`` shows, as JSON for the PNG's Description: per visible panel its title and
    the label of each line that has a finite point ('' unlabelled, marker-only lines such as
    the not-converged crosses and error-bar caps left out), and the figure legend's labels;
    a reader (or a test) can check a figure's content without looking at its pixels."""

    def named(ax, line) -> str:
        for bars in ax.containers:  # an error bar's line: its container has the label
            if line in getattr(bars, "lines", ())[:1]:
                line = bars
        return "" if line.get_label().startswith("_") else line.get_label()

    panels = [
        {
            "title": ax.get_title(),
            "lines": [
                named(ax, line)
                for line in ax.get_lines()
                if line.get_linestyle() not in ("None", "")
                and np.isfinite(np.asarray(line.get_ydata(), float)).any()
            ],
        }
        for ax in fig.axes
        if ax.get_visible()
    ]
    legend = [t.get_text() for lg in fig.legends for t in lg.get_texts()]
    return json.dumps({"panels": panels, "legend": legend})


def _save(fig, out: str | Path, rect=(0, 0, 1, 1)) -> Path:
    """Write ``fig`` to ``out`` (PNG), its panels laid out inside ``rect`` (figure fraction);
    the PNG's Description says what it draws (:func:`_drawn`)."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout(rect=rect)
    fig.savefig(out, dpi=120, metadata={"Description": _drawn(fig)})
    return out


def creep(run: xr.Dataset, fits: dict, out: str | Path) -> Path:
    """Vertical strain against time in log-log with the three Andrade laws of
    :mod:`analysis.andrade` on their windows, values in the legend (left), the local
    log–log slope against time beside 1/3 and 2/5 (middle), and the grain, solute and total
    quantities normalised by the initial total (right).

    ``fits`` maps ``paper``, ``loglog`` and ``free`` to :class:`~analysis.andrade.AndradeFit`
    fields as a dict (the JSON of ``python -m analysis andrade``)."""
    from analysis.andrade import local_slope

    fig = Figure(figsize=(15, 4))
    left, middle, right = fig.subplots(1, 3)
    t, eps = run["time"].values, run["vertical_strain"].values
    ends, slopes = local_slope(t, eps, decades=0.3)
    middle.semilogx(ends, slopes, color="k", lw=1.5, label="over the last 0.3 decade")
    for value, text, style in ((1 / 3, "1/3 (Andrade)", "--"), (2 / 5, "2/5", ":")):
        middle.axhline(value, ls=style, color="0.4", lw=1, label=text)
    middle.xaxis.set_minor_formatter(NullFormatter())  # decade labels only, as on the left
    middle.set_xlabel(label(run["time"]))
    middle.set_ylabel("local slope d log ε / d log t [1]")
    middle.set_title("local exponent against time")
    middle.legend(fontsize="small")
    middle.grid(alpha=0.3)
    ok = (t > 0) & (eps > 0)
    left.loglog(t[ok], eps[ok], "o", ms=3, color="0.6", label="run")
    laws = (("paper", "k·t^(1/3)", "--"), ("loglog", "k·t^m", "-"), ("free", "ε₀ + k·t^m", ":"))
    for key, law_text, style in laws:
        f = fits[key]
        tt = np.geomspace(f["t_start"], f["t_end"], 50)
        law = f["eps0"] + f["k"] * tt ** f["m"]
        values = f"k = {f['k']:.3g} s^-{f['m']:.3g}"
        if key != "paper":
            values = f"m = {f['m']:.3f} [{f['m_low']:.3f}, {f['m_high']:.3f}], {values}"
        if key == "free":
            values += f", ε₀ = {f['eps0']:.2g}" + (" (warnings)" if f["warnings"] else "")
        text = f"{key}, {law_text}: {values}"
        left.loglog(tt[law > 0], law[law > 0], style, lw=2, label=textwrap.fill(text, 60))
    for axis in (left.xaxis, left.yaxis):  # decade labels only: minor ones overlap
        axis.set_minor_formatter(NullFormatter())
    left.set_xlabel(label(run["time"]))
    left.set_ylabel(label(run["vertical_strain"]))
    left.legend(fontsize="x-small", loc="upper left")  # creep curves rise to the right
    left.set_title("Andrade laws on their windows")
    total0 = float(run["mass_total"].values[0])
    for name in ("eta_integral", "solute_integral", "mass_total"):
        right.plot(t, run[name].values / total0, label=run[name].attrs.get("long_name", name))
    right.set_xlabel(label(run["time"]))
    right.set_ylabel("quantity / initial total [1]")
    right.legend(fontsize="small")
    right.grid(alpha=0.3)
    return _save(fig, out)
