"""The paper's claims (``analysis/claims.yaml``) judged on the gathered campaigns.

Every verdict is computed: each claim names its statistic, abscissae, runs, rule and margin
in the claims file, the rules are the functions of :mod:`analysis.stats` (ordering, TOST
likeness, number, parameter check), and a claim no campaign runs, or whose statistic has no
implementation here yet, comes out *not run*. Percentages of dissolution are percentage
points of the dissolvable surface dissolved.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import asdict, dataclass, fields
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from analysis import stats
from analysis.gather import group_label, groups, on_axis
from analysis.stats import difference_interval, mean_interval, same

AXIS = "dissolved_fraction"
CLAIMS = Path(__file__).with_name("claims.yaml")
CAMPAIGNS = Path(__file__).resolve().parents[1] / "campaigns"
GRID = np.round(np.arange(0.0, 0.6 + 1e-9, 0.01), 2)


@dataclass(frozen=True, slots=True)
class Row:
    """One claim at one source and abscissa, and what pfdem gives."""

    id: str
    where: str
    paper: str
    kind: str
    statistic: str
    source: str  # the campaign (and preparation) the row rests on
    at: str  # the abscissa it is read at
    n: str
    value: str  # pfdem's mean and 95 % interval (TOST: also the 90 % interval)
    rule: str
    margin: str
    verdict: str
    runs: str  # the runs the claim rests on, as the claims file names them


def load_claims(path: Path = CLAIMS) -> dict:
    """The claims file: its claims, abscissae, sources, departures and inconsistencies."""
    return yaml.safe_load(Path(path).read_text())


class Results:
    """The gathered campaigns of a results folder (or given datasets, for tests)."""

    def __init__(
        self, folder: Path | None = None, data: dict | None = None, attrs: dict | None = None
    ):
        self.folder, self._data, self._attrs = folder, dict(data or {}), dict(attrs or {})

    def gathered(self, campaign: str) -> xr.Dataset | None:
        if campaign not in self._data and self.folder is not None:
            path = self.folder / campaign / "gathered.nc"
            self._data[campaign] = xr.load_dataset(path) if path.is_file() else None
        return self._data.get(campaign)

    def parameters(self, campaign: str) -> dict | None:
        """The run parameters (file attributes) of the campaign's first run, found in this
        results folder (the gathered path is relative to where the workflow ran)."""
        if campaign not in self._attrs:
            ds = self.gathered(campaign)
            path = Path(str(ds["path"].values[0])) if ds is not None and "path" in ds else None
            if path is not None and not path.is_file() and self.folder is not None:
                path = self.folder / campaign / Path(*path.parts[-3:])  # runs/<run>/run.nc
            if path is None or not path.is_file():
                return None
            with xr.open_dataset(path) as run:
                self._attrs[campaign] = dict(run.attrs)
        return self._attrs[campaign]

    def platforms(self) -> dict[str, list[str]]:
        """Each platform the gathered runs were computed on (a line of the gathered files'
        ``platforms``) and the campaigns whose runs it computed."""
        names = (
            sorted(p.parent.name for p in self.folder.glob("*/gathered.nc")) if self.folder else []
        )
        out: dict[str, list[str]] = {}
        for name in sorted(set(names) | set(self._data)):
            ds = self.gathered(name)
            lines = str(ds.attrs.get("platforms", "unrecorded")) if ds is not None else ""
            for line in filter(None, lines.split("\n")):
                out.setdefault(line, []).append(name)
        return out


def _select(ds: xr.Dataset, select: dict | None) -> xr.Dataset:
    keep = np.ones(ds.sizes["run"], bool)
    for key, value in (select or {}).items():
        if key not in ds.coords:
            return ds.isel(run=[])
        values = ds[key].values
        keep &= np.array(
            [
                float(v) == float(value) if isinstance(value, float) else same(v, value)
                for v in values
            ],
            bool,
        )
    return ds.isel(run=np.flatnonzero(keep))


def _text(row: dict, digits: int = 3) -> str:
    if not row.get("n", row.get("n_a", 0)):
        return "—"
    if not np.isfinite(row["mean"]):
        return "none"
    text = f"{row['mean']:.{digits}g}"
    if np.isfinite(row.get("low", np.nan)):
        text += f" [{row['low']:.{digits}g}, {row['high']:.{digits}g}]"
    if "low95" in row and np.isfinite(row["low95"]):
        text += f" (95 %: [{row['low95']:.{digits}g}, {row['high95']:.{digits}g}])"
    return text


def _n(row: dict) -> str:
    return f"{row['n_a']}, {row['n_b']}" if "n_a" in row else str(row.get("n", 0))


def _grid(ds: xr.Dataset, var: str) -> np.ndarray:
    return on_axis(ds, AXIS, GRID)[var].values if ds.sizes["run"] else np.empty((0, GRID.size))


def _abscissae(ds: xr.Dataset, at: list) -> list[tuple[str, float]]:
    """The declared abscissae; ``minimum`` where the mean k0 curve of ``ds`` is lowest."""
    out = []
    for x in at:
        if x == "minimum":
            grid = _grid(ds, "k0")
            finite = np.isfinite(grid).any(axis=0)
            curve = np.where(
                finite,
                np.nansum(grid, axis=0) / np.maximum(np.isfinite(grid).sum(axis=0), 1),
                np.inf,
            )  # the mean where any run is
            x = float(GRID[np.argmin(curve)]) if finite.any() else np.nan
            out.append((f"minimum ({x:g})", x))
        else:
            out.append((f"{float(x):g}", float(x)))
    return out


def _at(ds: xr.Dataset, var: str, x, axis: str = AXIS) -> np.ndarray:
    """``var`` of every run at ``x`` of ``axis`` (``first``: its first record)."""
    if not ds.sizes["run"]:
        return np.array([])
    if x == "first":
        return ds[var].isel(iteration=0).values.astype(float)
    return on_axis(ds, axis, np.array([float(x)]))[var].values[:, 0]


def _groups(ds: xr.Dataset, by: list) -> list[tuple[str, xr.Dataset]]:
    if not by:
        return [("", ds)]
    return [
        (", ".join(f"{b} {k}" for b, k in zip(by, key, strict=True)), ds.isel(run=m))
        for key, m in groups(ds, by)
    ]


def _split(ds: xr.Dataset, c: dict) -> tuple[xr.Dataset, xr.Dataset]:
    return _select(ds, {c["column"]: c["low"]}), _select(ds, {c["column"]: c["high"]})


# Statistics: each takes (dataset of the source, compute spec, claim, results) and returns
# (label, summary, verdict) rows; the verdict always comes from a rule of analysis.stats.
Found = list[tuple[str, dict, str]]


def _ordered(values_or_pair, label: str = "") -> tuple[str, dict, str]:
    row = (
        difference_interval(*values_or_pair)
        if isinstance(values_or_pair, tuple)
        else mean_interval(values_or_pair)
    )
    return label, row, stats.ordering(row)


def _drop(ds, var, x, change=True, axis=AXIS):
    first = _at(ds, var, 0.0, axis)
    return first - _at(ds, var, x, axis) if change else _at(ds, var, x, axis)


def drop(ds, c, claim, results) -> Found:
    """var(0) − var(x) of the selected runs: positive, the paper's reduction."""
    ds = _select(ds, c.get("select"))
    out = []
    for label, part in _groups(ds, c.get("by", [])):
        for name, x in _abscissae(part, c.get("at") or claim["_at"]):
            out.append(_ordered(_drop(part, c["var"], x), _join(label, name)))
    return out


def rise(ds, c, claim, results) -> Found:
    """var(x) − var(0): positive, a rise."""
    return [_ordered(-_drop(ds, c["var"], c["at"]), f"{c['at']:g}")]


def drop_order(ds, c, claim, results) -> Found:
    """[var(0) − var(x)] of the ``high`` group minus of the ``low`` group."""
    ds = _select(ds, c.get("select"))
    low, high = _split(ds, c)
    out = []
    for name, x in _abscissae(ds, c.get("at") or claim["_at"]):
        out.append(_ordered((_drop(low, c["var"], x), _drop(high, c["var"], x)), name))
    return out


def value_order(ds, c, claim, results) -> Found:
    """var(x) (or its first record) of the ``high`` group minus the ``low`` group's."""
    out = []
    points = [(f"{c['at']}", c["at"])] if "at" in c else _abscissae(ds, claim["_at"])
    for label, part in _groups(_select(ds, c.get("select")), c.get("by", [])):
        low, high = _split(part, c)
        for name, x in points:
            pair = (_at(low, c["var"], x), _at(high, c["var"], x))
            out.append(_ordered(pair, _join(label, name)))
    return out


def control(ds, c, claim, results) -> Found:
    """[var(0) − var(x)] of each dissolution run minus its control's (same shape, fraction,
    preparation and seed), per preparation; x on the scheduled fraction, which the controls
    follow without dissolving."""
    out = []
    for (prep,), members in groups(ds, ["preparation"]):
        part = ds.isel(run=members)
        d = _drop(part, c["var"], c["at"], axis="scheduled_fraction")
        key = [
            tuple(str(part[k].values[r]) for k in ("shape", "fraction", "seed"))
            for r in range(part.sizes["run"])
        ]
        flag = [same(v, True) for v in part["dissolve"].values]
        base = {key[r]: d[r] for r in range(len(key)) if not flag[r]}
        paired = [d[r] - base[key[r]] for r in range(len(key)) if flag[r] and key[r] in base]
        out.append(_ordered(np.array(paired), f"{prep}, {c['at']:g}"))
    return out


def change_percent(ds, c, claim, results) -> Found:
    """100·(var(x) − var(0))/var(0), equivalent to 0 within the margin (TOST)."""
    out = []
    for label, part in _groups(ds, c.get("by", [])):
        first = _at(part, c["var"], 0.0)
        change = 100 * (_at(part, c["var"], c["at"]) - first) / first
        row = stats.tost(change, None, claim["margin"])
        out.append((_join(label, f"{c['at']:g}"), row, row["outcome"]))
    return out


def setup_count(ds, c, claim, results) -> Found:
    """The mean first record of ``var`` per shape against the paper's count."""
    ds = _select(ds, c.get("select"))
    out = []
    for shape, expect in c["expect"].items():
        values = _at(_select(ds, {"shape": shape}), c["var"], "first")
        row = mean_interval(values)
        verdict = stats.parameter(row["mean"] if row["n"] else None, expect, claim["margin"])
        out.append((f"{shape}, paper {expect}", row, verdict))
    return out


def run_mean_order(ds, c, claim, results) -> Found:
    """The per-run mean of ``var`` over its iterations, ``high`` group minus ``low``."""
    out = []
    for label, part in _groups(ds, c.get("by", [])):
        low, high = _split(part, c)
        with np.errstate(all="ignore"):
            pair = tuple(np.nanmean(g[c["var"]].values.astype(float), axis=1) for g in (low, high))
        out.append(_ordered(pair, label))
    return out


def _slopes(ds, var, a, b) -> np.ndarray:
    return (_at(ds, var, a) - _at(ds, var, b)) / (100 * (b - a))


def slope(ds, c, claim, results) -> Found:
    """Contacts lost per percent dissolved between ``from`` and ``to`` (and ``also``)."""
    ds = _select(ds, c.get("select"))
    spans = [(c["from"], c["to"])] + ([tuple(c["also"])] if "also" in c else [])
    out = []
    for a, b in spans:
        row = stats.number(_slopes(ds, c["var"], a, b), c["expect"], claim["margin"])
        out.append((f"{a:g}–{b:g}", row, row["outcome"]))
    return out


def slope_change(ds, c, claim, results) -> Found:
    """Early (0–15 %) minus late (15–60 %) slope, equivalent to 0 within the margin."""
    ds = _select(ds, c.get("select"))
    change = _slopes(ds, c["var"], 0.0, 0.15) - _slopes(ds, c["var"], 0.15, 0.6)
    row = stats.tost(change, None, claim["margin"])
    return [("0–15 % against 15–60 %", row, row["outcome"])]


def alike(ds, c, claim, results) -> Found:
    """``high`` minus ``low`` group of var(x) (or of its change from 0), equivalent within
    the margin (relative: times the mean of both groups)."""
    ds = _select(ds, c.get("select"))
    low, high = _split(ds, c)
    out = []
    for name, x in _abscissae(ds, claim["_at"]):
        a, b = (_drop(g, c["var"], x, c.get("change", False)) for g in (low, high))
        both = np.concatenate([a, b])
        both = both[np.isfinite(both)]
        scale = (abs(both.mean()) if len(both) else np.nan) if c.get("relative") else 1.0
        row = stats.tost(a, b, claim["margin"] * scale)
        out.append((name, row, row["outcome"]))
    return out


def paired_alike(ds, c, claim, results) -> Found:
    """``high`` minus ``low`` run of var(x) (or of its change from 0) on the same ``match``
    columns (the seed), per group of ``by``: the paired differences equivalent to 0 within
    the margin (relative: times the mean of both runs' values)."""
    match = c.get("match", ["seed"])
    out = []
    for label, part in _groups(_select(ds, c.get("select")), c.get("by", [])):
        low, high = _split(part, c)
        keys = [
            {tuple(str(g[k].values[r]) for k in match): r for r in range(g.sizes["run"])}
            for g in (low, high)
        ]
        both = sorted(set(keys[0]) & set(keys[1]))
        for name, x in _abscissae(part, claim["_at"]):
            a, b = (_drop(g, c["var"], x, c.get("change", False)) for g in (low, high))
            a = np.array([a[keys[0][k]] for k in both])
            b = np.array([b[keys[1][k]] for k in both])
            pooled = np.concatenate([a, b])
            pooled = pooled[np.isfinite(pooled)]
            scale = (abs(pooled.mean()) if len(pooled) else np.nan) if c.get("relative") else 1.0
            row = stats.tost(b - a, None, claim["margin"] * scale)
            out.append((_join(label, name), row, row["outcome"]))
    return out


def _join(*parts: str) -> str:
    return ", ".join(p for p in parts if p)


def _series(ds: xr.Dataset, r: int, var: str) -> tuple[np.ndarray, np.ndarray]:
    """(time, var) of run ``r`` where both are finite."""
    t, y = ds["time"].values[r].astype(float), ds[var].values[r].astype(float)
    ok = np.isfinite(t) & np.isfinite(y)
    return t[ok], y[ok]


def _per_run(ds, var, f, many: bool = False) -> np.ndarray | list:
    """``f(t, y)`` of every run with two records or more: an array of numbers (NaN for the
    others), or with ``many`` the list of what ``f`` returned."""
    values = []
    for r in range(ds.sizes["run"]):
        t, y = _series(ds, r, var)
        if len(y) > 1 or not many:
            values.append(f(t, y) if len(y) > 1 else np.nan)
    return values if many else np.array(values, float)


def run_change(ds, c, claim, results) -> Found:
    """sign·(last − first, or last − max with ``from: max``) of ``var`` per run: positive,
    the paper's direction."""
    ds = _select(ds, c.get("select"))
    start = (lambda y: np.max(y)) if c.get("from") == "max" else (lambda y: y[0])
    values = c.get("sign", 1) * _per_run(ds, c["var"], lambda t, y: y[-1] - start(y))
    return [_ordered(values, "the end of the run")]


def run_end(ds, c, claim, results) -> Found:
    """sign·(last record of ``var``) per run: positive, the paper's sign."""
    values = c.get("sign", 1) * _per_run(_select(ds, c.get("select")), c["var"], lambda t, y: y[-1])
    return [_ordered(values, "the end of the run")]


def creep(ds, c, claim, results) -> Found:
    """The mean strain rate over the first half of each run's time minus the second half's."""

    def slowing(t, y):
        mid = np.interp(0.5 * (t[0] + t[-1]), t, y)
        return (mid - y[0]) - (y[-1] - mid)

    return [_ordered(_per_run(ds, c["var"], slowing), "first half against second half")]


def andrade(ds, c, claim, results) -> Found:
    """The local log–log slope of the strain over the last ``decades`` of time, per run (the
    least-squares slope of log ε on log t there); not run when a run spans less. Over
    several runs the interval is that of their mean; a single run's is its slope's HAC
    interval (:func:`analysis.stats.slope_interval`: its residuals are serially correlated)."""
    ds = _select(ds, c.get("select"))

    def local(t, y):
        start = t[-1] / 10 ** c["decades"]
        positive = (t > 0) & (y > 0)
        if not positive.any() or t[positive][0] > start:  # the run spans less
            return {"n": 0, "mean": np.nan, "low": np.nan, "high": np.nan}
        inside = positive & (t >= start)
        return stats.slope_interval(np.log(t[inside]), np.log(y[inside]))

    fits = [f for f in _per_run(ds, "vertical_strain", local, many=True) if f["n"]]
    slopes = np.array([f["mean"] for f in fits], float)
    one = fits[0] | {"n": 1} if len(fits) == 1 else None
    row = stats.number(slopes, c["expect"], claim["margin"], interval=one)
    where = f"last {c['decades']:g} decade of time" + (", HAC interval" if one else "")
    return [(where, row, row["outcome"])]


def _mass(ds) -> np.ndarray:
    return _per_run(ds, "mass_total", lambda t, y: y[-1] / y[0] - 1.0)


def mass(ds, c, claim, results) -> Found:
    """|M/M₀ − 1| at the end of every run against the paper's number."""
    row = stats.number(np.abs(_mass(ds)), c["expect"], claim["margin"])
    return [("the end of the run", row, row["outcome"])]


def mass_loss(ds, c, claim, results) -> Found:
    """1 − M/M₀ at the end of every run against the paper's loss."""
    row = stats.number(-_mass(ds), c["expect"], claim["margin"])
    return [("the end of the run", row, row["outcome"])]


def late_change(ds, c, claim, results) -> Found:
    """Relative change of ``var`` over the last ``late`` of each run's time, equivalent to 0
    within the margin."""

    def change(t, y):
        start = np.interp(t[-1] - c["late"] * (t[-1] - t[0]), t, y)
        return (y[-1] - start) / abs(y[-1]) if y[-1] else np.nan

    row = stats.tost(_per_run(ds, c["var"], change), None, claim["margin"])
    return [(f"last {c['late']:g} of the time", row, row["outcome"])]


def rate_order(ds, c, claim, results) -> Found:
    """The rate of ``var`` over the first ``part`` of each run's time minus the last's."""

    def order(t, y):
        span = c["part"] * (t[-1] - t[0])
        early = np.interp(t[0] + span, t, y) - y[0]
        late = y[-1] - np.interp(t[-1] - span, t, y)
        return early - late

    return [_ordered(_per_run(ds, c["var"], order), f"first against last {c['part']:g}")]


def mirror(ds, c, claim, results) -> Found:
    """The largest |η^n + c^n − 1| over each run, v^n = (v − v_min)/(v_max − v_min)."""
    ds = _select(ds, c.get("select"))
    values = []
    for r in range(ds.sizes["run"]):
        (_, eta), (_, sol) = _series(ds, r, "eta_integral"), _series(ds, r, "solute_integral")
        k = min(len(eta), len(sol))
        if k < 2:
            values.append(np.nan)
            continue
        norm = [(v[:k] - v[:k].min()) / (np.ptp(v[:k]) or np.nan) for v in (eta, sol)]
        values.append(float(np.nanmax(np.abs(norm[0] + norm[1] - 1.0))))
    row = stats.number(np.array(values), c["expect"], claim["margin"])
    return [("over the run", row, row["outcome"])]


def variant_order(ds, c, claim, results) -> Found:
    """sign·(var at the end of the variant run minus of the base run)."""
    base = _select(ds, c["base"])
    variant = _select(ds, {**c["base"], **c["variant"]})
    ends = [_per_run(g, c["var"], lambda t, y: y[-1]) for g in (base, variant)]
    sign = c.get("sign", 1) or 1
    return [
        _ordered(
            (sign * ends[0], sign * ends[1]), ", ".join(f"{k} {v}" for k, v in c["variant"].items())
        )
    ]


def pattern(ds, c, claim, results) -> Found:
    """The signs of the changes of ``var`` over the thirds of the run's time."""
    ds = _select(ds, c.get("select"))
    out = []
    for r in range(ds.sizes["run"]):
        t, y = _series(ds, r, c["var"])
        cuts = np.interp(np.linspace(t[0], t[-1], 4), t, y)
        signs = np.sign(np.diff(cuts)).astype(int).tolist()
        row = {
            "n": 1,
            "mean": float(cuts[-1] - cuts[0]),
            "low": np.nan,
            "high": np.nan,
            "signs": signs,
        }
        verdict = stats.parameter(signs, c["expect"], 0)
        out.append(
            (
                f"signs {signs} (paper {c['expect']})",
                row,
                stats.REPRODUCED if verdict == stats.AGREES else stats.DIFFERS,
            )
        )
    return out


def _r2(x, y) -> float:
    ok = np.isfinite(x) & np.isfinite(y)
    return float(np.corrcoef(x[ok], y[ok])[0, 1] ** 2) if ok.sum() > 2 else np.nan


def linearity(ds, c, claim, results) -> Found:
    """1 − R² of ``y`` against ``x`` per run, minus the margin: positive, not linear."""
    values = np.array(
        [
            1 - _r2(ds[c["x"]].values[r], ds[c["y"]].values[r]) - claim["margin"]
            for r in range(ds.sizes["run"])
        ]
    )
    return [_ordered(values, "1 − R² − margin")]


def linearity_gain(ds, c, claim, results) -> Found:
    """R² of the corrected ``y`` against ``x`` minus that of the plain one, per run."""
    values = np.array(
        [
            _r2(ds[c["x"]].values[r], ds[c["y_corrected"]].values[r])
            - _r2(ds[c["x"]].values[r], ds[c["y"]].values[r])
            for r in range(ds.sizes["run"])
        ]
    )
    return [_ordered(values, "R² corrected − plain")]


def _noise(ds, var) -> xr.DataArray:
    return stats.noise(_select(ds, {"study": "sample"}), var, "n_vertices")


def noise_order(ds, c, claim, results) -> Found:
    """Late Q3 − Q1 of ``var`` per run at the fewer vertices minus at the more (pairs)."""
    noise = _noise(_select(ds, c["select"]), c["var"])
    out = []
    for few, many in c["pairs"]:
        pair = tuple(noise.sel(n_vertices=n).values for n in (many, few))
        out.append(_ordered(pair, f"{few} against {many} vertices"))
    return out


def noise_variant(ds, c, claim, results) -> Found:
    """Late Q3 − Q1 of ``var`` at ``at`` vertices, plain minus variant."""
    pair = tuple(
        _noise(_select(ds, s), c["var"]).sel(n_vertices=c["at"]).values
        for s in (c["variant"], c["plain"])
    )
    return [_ordered(pair, f"{c['at']} vertices")]


def overlap_spread(ds, c, claim, results) -> Found:
    """Q3 − Q1 of the overlap error at the fewest vertices minus at the most, per run."""
    ds = _select(ds, {"study": "overlap"})
    values = []
    for r in range(ds.sizes["run"]):
        n = ds["n_vertices"].values[r]
        iqr = ds[f"{c['var']}_q3"].values[r] - ds[f"{c['var']}_q1"].values[r]
        ok = np.isfinite(n) & np.isfinite(iqr)
        values.append(iqr[ok][np.argmin(n[ok])] - iqr[ok][np.argmax(n[ok])] if ok.any() else np.nan)
    return [_ordered(np.array(values), "fewest against most vertices")]


def _campaign_spec(name: str) -> dict:
    path = CAMPAIGNS / name / "campaign.yaml"
    return yaml.safe_load(path.read_text()) if path.is_file() else {}


def _choice(ds, c, claim, kind: str) -> Found:
    from analysis import summary
    from analysis.gather import common_axis

    spec = {**_campaign_spec(c["campaign"])["summary"], "tolerance": c["tolerance"]}
    data = (
        common_axis(ds, spec.get("axis", AXIS), spec.get("step", 0.01))
        if kind == "representative"
        else ds
    )
    result = summary.KINDS[kind](data, spec)
    out = []
    for label, part in result.get("groups", {"": result}).items():
        found = part.get("representative")
        row = {
            "n": int(sum(part.get("n", part.get("pairs", [0])))),
            "mean": np.nan if found is None else found,
            "low": np.nan,
            "high": np.nan,
        }
        verdict = stats.parameter(found, c["expect"], claim["margin"])
        out.append(
            (
                f"{label}, tolerance {c['tolerance']:g}",
                row,
                stats.REPRODUCED if verdict == stats.AGREES else stats.DIFFERS,
            )
        )
    return out


def representative(ds, c, claim, results) -> Found:
    """The REV at the claim's tolerance (:func:`analysis.stats.representative`)."""
    return _choice(ds, c, claim, "representative")


def time_step(ds, c, claim, results) -> Found:
    """The representative step at the claim's tolerance (:func:`analysis.stats.time_step`)."""
    return _choice(ds, c, claim, "time_step")


def _deviations(ds) -> dict:
    """Per rotation: {step: largest |Δk0| to the finest step's run of the same seed over the
    first 10 % dissolved}."""
    out = {}
    for (rotation,), members in groups(ds, ["rotation"]):
        part = ds.isel(run=members)
        finest = min(part["radius_step"].values.tolist())
        dev = stats.deviation(part, "k0", AXIS, "radius_step", finest, ["seed"], 0.1)
        out[rotation] = {v: dev["deviation"].values[m] for (v,), m in groups(dev, ["radius_step"])}
    return out


def deviation_order(ds, c, claim, results) -> Found:
    """The deviation at the ``high`` step minus at the ``low`` step, per rotation."""
    return [
        _ordered((d[c["low"]], d[c["high"]]), rotation)
        for rotation, d in _deviations(ds).items()
        if c["low"] in d and c["high"] in d
    ]


def deviation_alike(ds, c, claim, results) -> Found:
    """The deviation of every step up to ``upto``: equivalent to 0 within the margin."""
    out = []
    for rotation, d in _deviations(ds).items():
        for step, values in d.items():
            if step <= c["upto"]:
                row = stats.tost(values, None, claim["margin"])
                out.append((f"{rotation}, step {step:g}", row, row["outcome"]))
    return out


def rev_alike(ds, c, claim, results) -> Found:
    """k0 at ``at`` of each N minus of the largest N, equivalent within the margin."""
    out = []
    for (rotation,), members in groups(ds, ["rotation"]):
        part = ds.isel(run=members)
        largest = max(part["grains"].values.tolist())
        ref = _at(_select(part, {"grains": largest}), "k0", c["at"])
        for (n,), m in groups(part, ["grains"]):
            if n != largest:
                row = stats.tost(ref, _at(part.isel(run=m), "k0", c["at"]), claim["margin"])
                out.append((f"{rotation}, {n} against {largest} grains", row, row["outcome"]))
    return out


def _count_verdict(count: int, expect: int) -> str:
    return stats.AGREES if count >= expect else stats.DEPARTS


def runs_per_group(ds, c, claim, results) -> Found:
    """Runs of each group of ``by`` against the paper's count (at least as many agrees)."""
    return [
        (
            label,
            {"n": part.sizes["run"], "mean": part.sizes["run"], "low": np.nan, "high": np.nan},
            _count_verdict(part.sizes["run"], c["expect"]),
        )
        for label, part in _groups(_select(ds, c.get("select")), c.get("by", []))
    ]


def runs_per_value(ds, c, claim, results) -> Found:
    """Runs of each value of ``column`` (per rotation) against the paper's table."""
    out = []
    for label, part in _groups(ds, ["rotation"] if "rotation" in ds.coords else []):
        for value, expect in c["expect"].items():
            n = _select(part, {c["column"]: value}).sizes["run"]
            out.append(
                (
                    _join(label, f"{c['column']} {value:g}, paper {expect}"),
                    {"n": n, "mean": n, "low": np.nan, "high": np.nan},
                    _count_verdict(n, expect),
                )
            )
    return out


STATISTICS: dict[str, Callable] = {
    f.__name__: f
    for f in (
        drop,
        rise,
        drop_order,
        value_order,
        control,
        change_percent,
        setup_count,
        run_mean_order,
        slope,
        slope_change,
        alike,
        paired_alike,
        run_change,
        run_end,
        creep,
        andrade,
        mass,
        mass_loss,
        late_change,
        rate_order,
        mirror,
        variant_order,
        pattern,
        linearity,
        linearity_gain,
        noise_order,
        noise_variant,
        overlap_spread,
        representative,
        time_step,
        deviation_order,
        deviation_alike,
        rev_alike,
        runs_per_group,
        runs_per_value,
    )
}
"""The statistics a claim's ``compute`` names; each returns (label, summary, verdict)."""


def spread_order(ds, c, claim, results, resamples: int = 2000) -> Found:
    """Q3 − Q1 of k0 over samples (mean over the axis where every sample is defined) at the
    ``high`` grain count minus at ``low``, per rotation; bootstrap 95 % interval over the
    samples of each count."""
    rng = np.random.default_rng(0)
    out = []
    for (rotation,), members in groups(ds, ["rotation"]):
        part = ds.isel(run=members)
        grids = [_grid(_select(part, {"grains": v}), "k0") for v in (c["low"], c["high"])]
        if not all(len(g) > 1 for g in grids):
            continue
        keep = np.isfinite(grids[0]).all(0) & np.isfinite(grids[1]).all(0)
        grids = [g[:, keep] for g in grids]

        def width(g):
            q1, q3 = np.quantile(g, [0.25, 0.75], axis=-2)
            return (q3 - q1).mean(axis=-1)

        boot = [width(g[rng.integers(0, len(g), (resamples, len(g)))]) for g in grids]
        low, high = np.quantile(boot[1] - boot[0], [0.025, 0.975])
        row = {
            "n_a": len(grids[0]),
            "n_b": len(grids[1]),
            "mean": float(width(grids[1]) - width(grids[0])),
            "low": low,
            "high": high,
        }
        out.append((f"{rotation}, {c['high']} against {c['low']} grains", row, stats.ordering(row)))
    return out


STATISTICS["spread_order"] = spread_order
STATISTICS["series_change"] = run_change  # the same statistic on the selected runs


def _sources(claim: dict, c: dict, doc: dict, results: Results) -> list[tuple[str, object]]:
    """(label, dataset or None) of every source the claim is read on."""
    named = doc.get("sources", {})
    if "source" in c:
        keys = [c["source"]]
    elif "campaign" not in c and "acid" in claim["campaign"] and "preparation" in claim["campaign"]:
        keys = list(named)
    else:
        keys = []
    if not keys:
        name = c.get("campaign", claim["campaign"].split(",")[0].strip())
        return [(name, results.gathered(name))]
    out = []
    for key in keys:
        spec = dict(named[key])
        ds = results.gathered(spec.pop("campaign"))
        if ds is not None:
            ds = _select(ds, {k: v for k, v in spec.items() if k in ds.coords})
        out.append((key.replace("_", " "), ds))
    return out


def _margin(claim: dict, summary: dict) -> str:
    """The claim's margin; a relative one with the absolute margin it came to."""
    margin = claim["margin"]
    text = f"{margin:g}" if isinstance(margin, int | float) else str(margin)
    used = summary.get("margin") if summary else None
    if used is not None and np.isfinite(used) and used != margin:
        text += f" of the mean = {used:.3g}"
    return text


def _row(claim: dict, source: str, at: str, summary: dict, verdict: str, note: str = "") -> Row:
    return Row(
        claim["id"],
        claim["where"],
        str(claim["paper"]),
        claim["kind"],
        note or str(claim.get("statistic", "")),
        source,
        at,
        _n(summary) if summary else "0",
        _text(summary) if summary else "—",
        claim["rule"],
        _margin(claim, summary),
        verdict,
        str(claim["runs"]),
    )


def _parameter_row(claim: dict, results: Results) -> Row:
    """A parameter or set-up check of a run file's parameter (or run-sheet column)."""
    from dataclasses import replace

    campaign = claim["campaign"]
    if "column" in claim:
        ds = results.gathered(campaign)
        value = None if ds is None else sorted({float(v) for v in ds[claim["column"]].values})
    else:
        attrs = results.parameters(campaign)
        value = None if attrs is None else attrs.get(claim["key"].replace(".", "_"))
    verdict = (
        stats.NOT_RUN
        if results.gathered(campaign) is None
        else stats.parameter(value, claim["expect"], claim["margin"])
    )
    row = _row(
        claim,
        campaign,
        "",
        {},
        verdict,
        f"{claim.get('key', claim.get('column'))} of the runs, paper {claim['expect']}",
    )
    return row if value is None else replace(row, n="1", value=str(np.asarray(value).tolist()))


UNREADABLE = (KeyError, ValueError, IndexError)
"""What a statistic raises when the runs lack a variable or a group it needs."""


def evaluate(doc: dict, results: Results) -> list[Row]:
    """Every claim of the claims file ``doc`` judged on ``results``: one row per source
    and abscissa (or group) the claim is read at."""
    rows = []
    for claim in doc["claims"]:
        c = claim.get("compute")
        claim = {**claim, "_at": doc.get("abscissae", {}).get(claim.get("at"), [])}
        if claim["campaign"].startswith("none"):
            rows.append(_row(claim, "none yet", "", {}, stats.NOT_RUN, str(claim["runs"])))
            continue
        if c is None and ("key" in claim or "column" in claim):
            rows.append(_parameter_row(claim, results))
            continue
        if c is None or c["name"] not in STATISTICS:
            rows.append(
                _row(
                    claim,
                    claim["campaign"],
                    "",
                    {},
                    stats.NOT_RUN,
                    f"{claim.get('statistic', '')} (no implementation yet)",
                )
            )
            continue
        for source, ds in _sources(claim, c, doc, results):
            if ds is None or not ds.sizes.get("run", 0):
                rows.append(_row(claim, source, "", {}, stats.NOT_RUN))
                continue
            try:
                found = STATISTICS[c["name"]](ds, c, claim, results)
            except UNREADABLE as err:
                note = f"{claim.get('statistic', '')} (not computable on these runs: {err})"
                rows.append(_row(claim, source, "", {}, stats.NOT_RUN, note))
                continue
            rows += [_row(claim, source, at, summary, verdict) for at, summary, verdict in found]
    return rows


def report(results: Path, claims: Path = CLAIMS) -> list[Row]:
    """Every claim of ``claims`` judged on the gathered campaigns under ``results``."""
    return evaluate(load_claims(claims), Results(Path(results)))


def counts(rows: list[Row]) -> dict[str, int]:
    """How many rows have each verdict, and how many claims (ids)."""
    out: dict[str, int] = {}
    for row in rows:
        out[row.verdict] = out.get(row.verdict, 0) + 1
    return out


def claim_verdicts(rows: list[Row]) -> dict[str, set[str]]:
    """The verdicts of each claim's rows."""
    out: dict[str, set[str]] = {}
    for row in rows:
        out.setdefault(row.id, set()).add(row.verdict)
    return out


# ------------------------------------------------------------------------------ findings
def _first(rows: list[Row], claim: str, verdict: str, sign: float = 0.0) -> list[Row]:
    """The rows of ``claim`` when every one of them the runs could judge has ``verdict``
    (and a mean of that sign, when given); none otherwise: a finding holds at every
    declared abscissa and source, or it is not stated."""

    def mean(row: Row) -> float:
        return float(row.value.split(" ")[0]) if row.value not in ("—", "none") else np.nan

    judged = [r for r in rows if r.id == claim and r.verdict != stats.NOT_RUN]
    holds = all(r.verdict == verdict and (not sign or np.sign(mean(r)) == sign) for r in judged)
    return judged if judged and holds else []


def _rev_slopes(results: Results) -> list[dict]:
    """Per group of the REV summary's ``by`` (the rotation, as the REV claims): the
    least-squares slope of log spread(k0) on log N, with its 95 % Student-t interval (−1/2:
    the spread of an average over independent grains, no knee), and the N at which the fit
    reaches the tolerance 0.02. One spread over both rotations would measure the gap between
    their mean k0 (0.17 on the paper profile), which does not fall with N."""
    from scipy import stats as scipy_stats

    ds = results.gathered("rev")
    if ds is None:
        return []
    by = [b for b in _campaign_spec("rev").get("summary", {}).get("by", []) if b in ds.coords]
    out = []
    for key, part in groups(ds, by):
        sample = ds.isel(run=part)
        n, width = [], []
        for (value,), members in groups(sample, ["grains"]):
            grid = _grid(sample.isel(run=members), "k0")
            grid = grid[:, np.isfinite(grid).all(0)]
            if len(grid) > 1 and grid.shape[1]:
                q1, q3 = np.quantile(grid, [0.25, 0.75], axis=0)
                n.append(float(value))
                width.append(float((q3 - q1).mean()))
        if len(n) < 3:
            continue
        fit = scipy_stats.linregress(np.log(n), np.log(width))
        half = scipy_stats.t.ppf(0.975, len(n) - 2) * fit.stderr
        tolerance = 0.02  # the k0 effects §3 rests on (the claims file's REV tolerance)
        out.append(
            {
                "group": group_label(by, key),
                "slope": fit.slope,
                "low": fit.slope - half,
                "high": fit.slope + half,
                "values": n,
                "tolerance": tolerance,
                "needed": float(np.exp((np.log(tolerance) - fit.intercept) / fit.slope)),
            }
        )
    return out


def _evidence(rows: list[Row], what: str) -> str:
    """``what`` at each row's abscissa, with its interval, n and sources (the sources that
    hold the same runs, e.g. the acid campaign and the preparation campaign's frictionless
    runs of the same seeds, named together)."""
    sources: dict[tuple[str, str, str], list[str]] = {}
    for r in rows:
        sources.setdefault((r.at, r.value, r.n), []).append(r.source)
    return "; ".join(
        f"{what} at {at or 'the end'} = {value} (n = {n}, {' = '.join(names)})"
        for (at, value, n), names in sources.items()
    )


def findings(rows: list[Row], results: Results) -> list[str]:
    """pfdem's own findings, each only when its rows (or runs) show it, with its evidence."""
    out = []
    rise = _first(rows, "acid.k0_rise_frictional", stats.REPRODUCED)
    if rise:
        out.append(
            "**k0 rises with dissolution after a frictional build**, where the paper's "
            "frictionless build gives a fall: " + _evidence(rise, "k0(x) − k0(0)")
        )
    less = _first(rows, "acid.strain_shape_alike.15", stats.DIFFERENT, -1.0)
    if less:
        out.append(
            "**Squares compact less than disks at 15 %**: "
            + _evidence(less, "strain of squares − disks")
        )
    kept = [
        r
        for claim in ("ps2.mass_conserved", "F.move_out_conserves")
        for r in _first(rows, claim, stats.REPRODUCED)
    ]
    if kept:
        out.append("**Mass is conserved**: " + _evidence(kept, "|M/M₀ − 1|"))
    slopes = _rev_slopes(results)
    if slopes and all(
        s["low"] <= -0.5 <= s["high"] and -1 < s["low"] and s["high"] < 0 for s in slopes
    ):  # 1/√N inside every interval, which keeps out both no fall (0) and 1/N (−1)
        each = "; ".join(
            f"N^{s['slope']:.2f} [{s['low']:.2f}, {s['high']:.2f}] ({s['group']})" for s in slopes
        )
        needed = ", ".join(
            f"{float(format(s['needed'], '.2g')):.0f} grains ({s['group']})" for s in slopes
        )
        out.append(
            f"**The REV has no knee**: the spread of k0 over samples falls as {each}, from "
            f"N = {slopes[0]['values'][0]:g} to {slopes[0]['values'][-1]:g}, the 1/√N of an "
            f"average over independent grains; the tolerance, not the material, chooses the "
            f"size: a spread of {slopes[0]['tolerance']:g} needs about {needed} on these fits."
        )
    return out


# ------------------------------------------------------------------------------ figures
@dataclass(frozen=True, slots=True)
class Figure:
    """A campaign figure with pfdem's caption and the paper's figure it stands for."""

    key: str  # CAMPAIGN/NAME
    path: Path
    caption: str
    paper_figure: str
    paper_caption: str


#: pfdem's captions of the pictures of a campaign's first run (``pictures/NAME.png``)
PICTURES = {
    "configuration": "The first run of the campaign (1 run): grain outlines, solute and η = ½ "
    "lines and normal-force chains of the built sample (left) and of the last snapshot "
    "(right), on the same axes.",
    "andrade": "The first run of the campaign (1 run): vertical strain against time (log–log) "
    "with the three Andrade estimators of `analysis.andrade` (paper: m held at 1/3; loglog; "
    "free: ε₀ + k·t^m), each drawn over its own window with its values and 95 % interval in "
    "the legend; middle, the local log–log slope over the last 0.3 decade against time, "
    "beside 1/3 and 2/5; right, the grain (Σ∫η), solute (∫c) and total quantities over the "
    "initial total.",
}


def figures(results: Path, campaigns: Path = CAMPAIGNS) -> list[Figure]:
    """Every campaign figure and first-run picture with a paper counterpart that exists
    under ``results``."""
    out = []
    for definition in sorted(campaigns.glob("*/campaign.yaml")):
        spec = yaml.safe_load(definition.read_text())
        name = definition.parent.name
        pictures = [
            {"name": key, "caption": caption, "paper": spec[key]["paper"], "folder": "pictures"}
            for key, caption in PICTURES.items()
            if (spec.get(key) or {}).get("paper")
        ]
        for entry in spec.get("figures", []) + pictures:
            path = results / name / entry.get("folder", "figures") / f"{entry['name']}.png"
            paper = entry.get("paper") or {}
            if paper and path.is_file():
                out.append(
                    Figure(
                        f"{name}/{entry['name']}",
                        path,
                        entry.get("caption", "").strip(),
                        paper.get("figure", ""),
                        paper.get("caption", "").strip(),
                    )
                )
    return out


def write_small(figs: list[Figure], folder: Path, width: int = 900) -> list[Figure]:
    """Copies of the figures at most ``width`` pixels wide in ``folder`` (for the docs)."""
    from dataclasses import replace

    from PIL import Image

    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for fig in figs:
        target = folder / (fig.key.replace("/", "_") + ".png")
        with Image.open(fig.path) as image:
            image.thumbnail((width, 10 * width))
            image.save(target, optimize=True)
        out.append(replace(fig, path=target))
    return out


# ------------------------------------------------------------------------------ storage
def dump_rows(rows: list[Row]) -> str:
    return json.dumps([asdict(r) for r in rows], indent=1, ensure_ascii=False) + "\n"


def load_rows_text(text: str) -> list[Row]:
    rows = json.loads(text)
    names = {f.name for f in fields(Row)}
    if not isinstance(rows, list) or not all(isinstance(r, dict) and names <= set(r) for r in rows):
        raise ValueError(
            "a stored reproduction table is a JSON list of rows with the fields "
            + ", ".join(sorted(names))
        )
    return [Row(**{k: str(r[k]) for k in names}) for r in rows]


def load_rows(path: Path) -> list[Row]:
    return load_rows_text(Path(path).read_text())


def _key(row: Row) -> tuple[str, str, str]:
    return row.id, row.source, row.at


def changed(rows: list[Row], against: list[Row]) -> list[tuple[Row, Row]]:
    """(row, stored row) of every row whose verdict differs from the stored table's."""
    stored = {_key(r): r for r in against}
    return [
        (r, stored[_key(r)])
        for r in rows
        if _key(r) in stored and stored[_key(r)].verdict != r.verdict
    ]


# ------------------------------------------------------------------------------ document
HEAD = (
    "claim",
    "where",
    "paper",
    "statistic",
    "runs",
    "source",
    "at",
    "n",
    "pfdem",
    "rule",
    "margin",
    "verdict",
)


def _cells(row: Row) -> list[str]:
    return [
        row.id,
        row.where,
        row.paper,
        row.statistic,
        row.runs,
        row.source,
        row.at,
        row.n,
        row.value,
        row.rule,
        row.margin,
        row.verdict,
    ]


def markdown(
    rows: list[Row],
    doc: dict,
    about: dict,
    results: Results,
    figs: list[Figure] = (),
    base: Path | None = None,
    against: list[Row] | None = None,
) -> str:
    """The whole reproduction document: what it was computed from, pfdem's findings, the
    claim table, the paper's inconsistencies, the model's departures, the figures and a
    closing note with the counts."""
    import os

    def cell(text: str) -> str:
        return str(text).replace("|", "\\|").replace("\n", " ")

    lines = [
        "# Reproduction of the paper, claim by claim",
        "",
        f"Computed by `python -m analysis reproduction` from the gathered campaigns of the "
        f"**{about['profile']}** profile, pfdem commit `{about['commit']}`, on "
        f"{about['date']}. Every verdict below comes from the rule the claims file "
        f"(`analysis/claims.yaml`) fixed for it; no verdict is written by hand."
        + (
            ""
            if about["profile"] == "paper"
            else " Only the paper profile runs the paper's sizes and seeds: on these smaller "
            "runs the verdicts show what the rules give, not a reproduction."
        ),
        "",
        "The runs were computed on (runs agree bit for bit only on one platform: "
        "`docs/campaigns.md`, *Reproducibility*):",
        "",
    ]
    lines += [
        f"- {cell(line)} ({', '.join(names)})" for line, names in results.platforms().items()
    ] or ["- no gathered campaign"]
    lines += ["", "## pfdem's findings", ""]
    found = findings(rows, results)
    lines += [f"- {f}" for f in found] or ["- None of pfdem's findings shows in these runs."]
    lines += ["", "## The claims", "", "| " + " | ".join(HEAD) + " |", "|" + "---|" * len(HEAD)]
    lines += ["| " + " | ".join(cell(c) for c in _cells(r)) + " |" for r in rows]
    lines += ["", "## The paper's own inconsistencies", ""]
    lines += [f"- **{i['where']}.** {i['text']}" for i in doc.get("inconsistencies", [])]
    lines += [
        "",
        "## Where pfdem's model departs from the paper's (candidate causes)",
        "",
        "| departure | the paper | pfdem | could change | run without it |",
        "|---|---|---|---|---|",
    ]
    lines += [
        f"| {cell(d['name'])} | {cell(d['paper'])} | {cell(d['pfdem'])} | "
        f"{cell(d['could_flip'])} | {cell(d['control'])} |"
        for d in doc.get("departures", [])
    ]
    if figs:
        lines += ["", "## The figures, beside the paper's captions"]
        for fig in figs:
            link = os.path.relpath(fig.path, base) if base is not None else str(fig.path)
            lines += [
                "",
                f"### {fig.key} — the paper's {fig.paper_figure}",
                "",
                f"![{fig.key}]({link})",
                "",
                f"**pfdem:** {fig.caption}",
                "",
                f"**The paper, {fig.paper_figure}:** {fig.paper_caption}",
            ]
    verdicts = counts(rows)
    claims = {r.id for r in rows}
    own = sum(c["kind"] == "choice" for c in doc["claims"])
    lines += [
        "",
        "## Closing note",
        "",
        f"The claims file holds {len(doc['claims']) - own} claims of the paper, counted "
        f"section by section as its header says, and {own} rules for pfdem's own choices; "
        f"this table has {len(rows)} rows for {len(claims)} of them (a "
        f"claim has one row per source, abscissa and group it is read at). Rows per "
        f"verdict: " + ", ".join(f"{k} {v}" for k, v in sorted(verdicts.items())) + ".",
    ]
    if against is not None:
        moved = changed(rows, against)
        lines += [
            "",
            f"Against the stored table, {len(moved)} rows changed verdict"
            + (
                ": "
                + "; ".join(
                    f"{r.id} at {r.at} ({r.source}): {s.verdict} → {r.verdict}" for r, s in moved
                )
                if moved
                else ""
            )
            + ".",
        ]
    return "\n".join(lines) + "\n"


def html(rows: list[Row], title: str) -> str:
    """The claim table as a self-contained HTML page (for report.html)."""
    from html import escape

    head = "".join(f"<th>{h}</th>" for h in HEAD)
    body = "".join(
        "<tr>" + "".join(f"<td>{escape(c)}</td>" for c in _cells(r)) + "</tr>" for r in rows
    )
    return (
        f"<!doctype html><html><head><meta charset='utf-8'><title>{escape(title)}</title>"
        f"</head><body><h3>{escape(title)}</h3><table border='1' cellpadding='3'>"
        f"<tr>{head}</tr>{body}</table></body></html>\n"
    )
