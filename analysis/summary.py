"""Campaign summaries: the conclusions a campaign checks, as JSON and as a small HTML page.

A summary spec (``summary:`` of a campaign.yaml) has a ``kind``:

``representative``
    :func:`analysis.stats.representative` of ``variable`` over the run-sheet ``parameter``
    on the common ``axis`` (spread with bootstrap intervals, runs per value), compared with
    the paper's value ``paper``; per group of ``by``.
``time_step``
    :func:`analysis.stats.time_step`: the largest step whose runs follow those of the
    smallest step on the same samples (paired by ``match``) within ``tolerance`` over the
    first ``early`` of the axis, with the spread over independent samples; per group of
    ``by``.
``convergence``
    for each recorded quartile prefix, the median and Q1–Q3 against the series ``x`` per
    ``hue`` value and the smallest ``x`` from which max(|Q1|, |Q3|) ≤ ``tolerance``; for each
    ``noise`` variable, the mean over runs of its late Q3 − Q1 and median against ``x``
    (per group of the run-sheet columns ``by``, if given).
``table``
    :func:`analysis.stats.at`: ``variable`` at the ``at`` values of ``axis`` per group of
    ``by``, mean and Student-t ``confidence`` interval over runs, and with ``difference`` the
    paired differences to reference runs (a dissolution run less its control).
"""

from __future__ import annotations

import html
import json

import numpy as np
import xarray as xr

from analysis import stats
from analysis.gather import common_axis, group_label, groups


def _plain(value):
    """JSON-ready value (numpy scalars to Python, NaN to None)."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple | np.ndarray):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


def _per_group(ds: xr.Dataset, by: list[str], check) -> dict:
    """``check(subset)`` for every group of the run-sheet columns ``by`` (the whole dataset
    without ``by``): the result itself, or {"groups": {label: result}, "conclusion": ...}."""
    if not by:
        return check(ds)
    parts = {group_label(by, key): check(ds.isel(run=members)) for key, members in groups(ds, by)}
    text = " | ".join(f"{label}: {part['conclusion']}" for label, part in parts.items())
    return {"by": by, "groups": parts, "conclusion": text}


def _decision(found, upper, lower, parameter: str) -> str:
    """Whether the point estimate's decision survives the ends of the intervals."""
    if found == upper == lower:
        return "the same on either end of the intervals"

    def text(v):
        return "none" if v is None else f"{v:g}"

    return (
        f"not firm at this confidence: {parameter} = {text(upper)} on the upper ends of "
        f"the intervals, {text(lower)} on the lower ends"
    )


def _concluded(out: dict, text: str, paper) -> dict:
    """``out`` with its conclusion ``text`` and the comparison with the paper's value."""
    found = out["representative"]
    out["paper"] = paper
    out["agrees_with_paper"] = None if paper is None else found == paper
    if paper is not None:
        text += f"; paper: {paper:g} ({'agrees' if found == paper else 'differs'})"
    out["conclusion"] = text
    return _plain(out)


def representative(ds_on_axis: xr.Dataset, spec: dict) -> dict:
    """The representative-parameter check of ``spec`` on a dataset on the common axis, per
    group of ``by`` (e.g. rotation free or blocked)."""
    window = (spec.get("start", 0.0), spec.get("stop", np.inf))

    def check(ds: xr.Dataset) -> dict:
        out = stats.representative(
            ds,
            spec["variable"],
            spec["parameter"],
            spec["better"],
            spec["tolerance"],
            window,
            spec.get("confidence", 0.95),
        )
        found = out["representative"]
        word = "largest" if spec["better"] == "larger" else "smallest"
        runs = ", ".join(f"{v:g}: {n}" for v, n in zip(out["values"], out["n"], strict=True))
        if found is None:
            text = (
                f"no {spec['parameter']} value reaches Q3 − Q1 and mean-curve deviation ≤ "
                f"{spec['tolerance']:g} in {spec['variable']}"
            )
        else:
            text = (
                f"{spec['parameter']} = {found:g} is representative: from it to the {word} "
                f"value, the spread over seeds of {spec['variable']} and the deviation of "
                f"its mean curve from that of {spec['parameter']} = {out['reference']:g} "
                f"are ≤ {spec['tolerance']:g}"
            )
        firm = _decision(
            found, out["representative_upper"], out["representative_lower"], spec["parameter"]
        )
        return _concluded(out, f"{text} ({firm}; runs per value {runs})", spec.get("paper"))

    return _per_group(ds_on_axis, list(spec.get("by", [])), check)


def time_step(gathered: xr.Dataset, spec: dict) -> dict:
    """The representative-step check of ``spec`` (:func:`analysis.stats.time_step`) on a
    gathered dataset, per group of ``by``."""
    axis = spec.get("axis", "dissolved_fraction")
    window = (spec.get("start", 0.0), spec.get("stop", np.inf))

    def check(ds: xr.Dataset) -> dict:
        on = common_axis(ds, axis, spec.get("step", 0.01))
        out = stats.time_step(
            ds,
            on,
            spec["variable"],
            axis,
            spec["parameter"],
            spec.get("match", ["seed"]),
            spec["tolerance"],
            spec.get("early", 0.1),
            window,
            spec.get("confidence", 0.95),
        )
        found = out["representative"]
        pairs = ", ".join(f"{v:g}: {n}" for v, n in zip(out["values"], out["pairs"], strict=True))
        text = (
            f"{spec['parameter']} = {found:g} is representative: up to it, the runs follow "
            f"those of {spec['parameter']} = {out['reference']:g} on the same samples "
            f"within {spec['tolerance']:g} in {spec['variable']} (largest deviation over "
            f"{axis} ≤ {out['early']:g}, mean over pairs; on the upper end of its "
            f"{100 * out['confidence']:g} % interval: "
            f"{out['representative_upper']:g}; pairs per value {pairs})"
        )
        return _concluded(out, text, spec.get("paper"))

    return _per_group(gathered, list(spec.get("by", [])), check)


def convergence(gathered: xr.Dataset, spec: dict) -> dict:
    """The discretisation-style convergence tables of ``spec`` on a gathered dataset."""
    x, hue, tol = spec["x"], spec.get("hue"), spec["tolerance"]
    out: dict = {"x": x, "hue": hue, "tolerance": tol, "quartiles": {}, "noise": {}}
    lines = []
    if spec.get("quartiles") and not hue:
        raise ValueError("a convergence summary of quartiles needs 'hue' (one table per value)")
    for prefix in spec.get("quartiles", []):
        names = [f"{prefix}_{q}" for q in ("q1", "median", "q3")]
        table = stats.series_table(gathered, names, x, hue)
        per_hue = {}
        for h in table[hue].values:
            row = table.sel({hue: h})
            xs = row[x].values
            worst = np.maximum(np.abs(row[names[0]].values), np.abs(row[names[2]].values))
            bad = np.nonzero(~(worst <= tol))[0]
            first = (
                None
                if len(bad) and bad[-1] == len(xs) - 1
                else (xs[bad[-1] + 1] if len(bad) else xs[0])
            )
            per_hue[f"{h:g}"] = {
                x: xs.tolist(),
                **{n.removeprefix(prefix + "_"): row[n].values.tolist() for n in names},
                "within_tolerance_from": first,
            }
            lines.append(
                f"{prefix}, {hue} = {h:g}: |Q1|, |Q3| ≤ {tol:g} from {x} = "
                f"{'never' if first is None else f'{first:g}'}"
            )
        out["quartiles"][prefix] = per_hue
    by = spec.get("by", [])
    for var in spec.get("noise", []):
        iqr_all = stats.noise(gathered, var, x, spec.get("late", 0.5), "iqr")
        med_all = stats.noise(gathered, var, x, spec.get("late", 0.5), "median")
        runs = np.nonzero(np.isfinite(iqr_all.values).any(axis=1))[0]
        iqr_all, med_all = iqr_all.isel(run=runs), med_all.isel(run=runs)
        per_group = {}
        for key, members in groups(iqr_all.to_dataset(name=var), by):
            iqr, med = iqr_all.isel(run=members), med_all.isel(run=members)
            mean_iqr = iqr.mean("run", skipna=True).values
            text = group_label(by, key)
            per_group[text] = {
                x: iqr[x].values.tolist(),
                "iqr_mean": mean_iqr.tolist(),
                "median_mean": med.mean("run", skipna=True).values.tolist(),
                "runs": len(members),
            }
            ratio = mean_iqr[-1] / mean_iqr[0] if mean_iqr[0] > 0 else np.nan
            xs = iqr[x].values
            lines.append(
                f"late Q3 − Q1 of {var}{f' ({text})' if by else ''}: "
                f"{mean_iqr[0]:.3g} at {x} = {xs[0]:g}, "
                f"{mean_iqr[-1]:.3g} at {xs[-1]:g} (ratio {ratio:.2g})"
            )
        out["noise"][var] = per_group if by else per_group["all runs"]
    out["conclusion"] = "; ".join(lines)
    return _plain(out)


def _interval(row: dict) -> str:
    if not row["n"]:
        return "—"
    if row["low"] is None or not np.isfinite(row["low"]):  # NaN, or None once JSON-ready
        return f"{row['mean']:.3f} (n = 1)"
    return f"{row['mean']:.3f} [{row['low']:.3f}, {row['high']:.3f}]"


def table(gathered: xr.Dataset, spec: dict) -> dict:
    """The at-values table of ``spec`` on a gathered dataset (:func:`analysis.stats.at`)."""
    out = stats.at(
        gathered,
        spec["variable"],
        spec["axis"],
        spec["at"],
        spec.get("by", []),
        spec.get("confidence", 0.95),
        spec.get("difference"),
    )
    part = out.get("difference")
    lines = []
    for rows, what in ((out["rows"], spec["variable"]),) + (
        ((part["rows"], f"{spec['variable']} − its {part['column']} = {part['reference']} run"),)
        if part
        else ()
    ):
        groups: dict = {}
        for row in rows:
            key = ", ".join(
                f"{k}={row[k]}" for k in row if k not in (spec["axis"], "n", "mean", "low", "high")
            )
            groups.setdefault(key, []).append(f"{row[spec['axis']]:g}: {_interval(row)}")
        lines += [f"{what} ({key}) at {spec['axis']} " + "; ".join(v) for key, v in groups.items()]
    conf = f"{100 * out['confidence']:g} %"
    out["conclusion"] = f"mean [{conf} interval over runs] — " + " | ".join(lines)
    return _plain(out)


KINDS = {
    "representative": representative,
    "time_step": time_step,
    "convergence": convergence,
    "table": table,
}


def _html_table(rows: list[dict], axis: str) -> str:
    """Rows of an at-values table as an HTML table, one line per group, one column per
    axis value (mean, interval and n in each cell)."""
    keys = [k for k in rows[0] if k not in (axis, "n", "mean", "low", "high")]
    at = sorted({r[axis] for r in rows})
    head = "".join(f"<th>{html.escape(k)}</th>" for k in keys) + "".join(
        f"<th>{html.escape(axis)} = {a:g}</th>" for a in at
    )
    lines, seen = [], {}
    for r in rows:
        seen.setdefault(tuple(r[k] for k in keys), {})[r[axis]] = r
    for key, cells in seen.items():
        tds = "".join(f"<td>{html.escape(str(v))}</td>" for v in key)
        tds += "".join(
            f"<td>{html.escape(_interval(cells[a]))} (n = {cells[a]['n']})</td>"
            if a in cells and cells[a]["n"]
            else "<td>—</td>"
            for a in at
        )
        lines.append(f"<tr>{tds}</tr>")
    return f"<table border='1' cellpadding='3'><tr>{head}</tr>{''.join(lines)}</table>"


def _number(value) -> str:
    return "—" if value is None else f"{value:.3g}" if isinstance(value, float) else str(value)


def _choice_table(part: dict) -> str:
    """The per-value table of a representative or time-step summary (3 significant digits)."""
    if "pairs" in part:  # time_step
        columns = {
            "n pairs": part["pairs"],
            "deviation": part["deviation"],
            "low": part["deviation_low"],
            "high": part["deviation_high"],
        }
    else:
        columns = {
            "n": part["n"],
            "spread": part["spread"],
            "low": part["spread_low"],
            "high": part["spread_high"],
            "spread·√value": part["spread_sqrt"],
            "bias": part["bias"],
        }
    head = f"<th>{html.escape(part['parameter'])}</th>" + "".join(
        f"<th>{html.escape(k)}</th>" for k in columns
    )
    rows = "".join(
        "<tr>"
        + f"<td>{_number(v)}</td>"
        + "".join(f"<td>{_number(c[k])}</td>" for c in columns.values())
        + "</tr>"
        for k, v in enumerate(part["values"])
    )
    return f"<table border='1' cellpadding='3'><tr>{head}</tr>{rows}</table>"


def to_html(summary: dict, title: str) -> str:
    """A small self-contained HTML page: the conclusion, the tables, then the JSON."""
    body = json.dumps(summary, indent=1)
    tables = ""
    parts = summary.get("groups", {"": summary})
    if all("values" in p and "parameter" in p for p in parts.values()):
        tables = "".join(
            f"<p>{html.escape(label)}</p>{_choice_table(p)}" for label, p in parts.items()
        )
    if "rows" in summary:  # an at-values table (kind table)
        conf = f"{100 * summary['confidence']:g} %"
        tables = (
            f"<p>{html.escape(summary['variable'])}: mean over runs and its {conf} "
            f"Student-t interval</p>{_html_table(summary['rows'], summary['axis'])}"
        )
        if "difference" in summary:
            d = summary["difference"]
            tables += (
                f"<p>paired difference to the {html.escape(d['column'])} = "
                f"{html.escape(str(d['reference']))} run of the same "
                f"{html.escape(', '.join(d['match']))}</p>"
                f"{_html_table(d['rows'], summary['axis'])}"
            )
    return (
        f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
        f"</head><body><h3>{html.escape(title)}</h3><p>{html.escape(summary['conclusion'])}</p>"
        f"{tables}<pre>{html.escape(body)}</pre></body></html>\n"
    )
