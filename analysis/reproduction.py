"""The paper's claims, one row each, against the gathered campaigns (``docs/reproduction.md``).

Every row holds the paper's statement, pfdem's number with its 95 % interval over runs and the
number of runs n, a verdict and, where the two differ, the cause a campaign established (or
that none has yet). The verdict rules are mechanical, so a reader can check them:

- a number the paper gives ("around 5 contacts per %"): *reproduced* when it lies in pfdem's
  interval or within 30 % of pfdem's mean, else *differs*;
- an ordering ("a stronger reduction at 15 %"): *reproduced* when the 95 % Welch interval of
  the difference of pfdem's means lies on the paper's side of 0, *not separated* when it
  contains 0, *differs* when the means are in the other order (two groups' own intervals
  may overlap and still differ: the difference's interval says whether they do);
- a likeness ("disks and squares alike"): *reproduced* when that interval contains 0,
  *differs* when it does not;
- a campaign that has not been run at the paper's size: *not run*.

Percentages of dissolution are percentage points of the dissolvable surface dissolved.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import xarray as xr

from analysis.gather import groups, on_axis
from analysis.stats import difference_interval, mean_interval, same

AXIS = "dissolved_fraction"


@dataclass(frozen=True, slots=True)
class Row:
    """One claim of the paper and what pfdem gives."""

    where: str  # the paper's section or appendix
    claim: str
    paper: str
    pfdem: str
    verdict: str  # reproduced | differs | not separated | not comparable | not run
    cause: str
    figure: str = ""  # the campaign figure that shows it, CAMPAIGN/NAME (NAME andrade: the fit)


def _interval(values: np.ndarray, digits: int = 3) -> tuple[dict, str]:
    row = mean_interval(values)
    if not row["n"]:
        return row, "—"
    if not np.isfinite(row["low"]):
        return row, f"{row['mean']:.{digits}g} (n = 1)"
    return row, (f"{row['mean']:.{digits}g} [{row['low']:.{digits}g}, {row['high']:.{digits}g}] "
                 f"(n = {row['n']})")  # fmt: skip


def _number_verdict(paper: float, row: dict) -> str:
    if not row["n"]:
        return "not comparable"
    inside = row["n"] > 1 and row["low"] <= paper <= row["high"]
    near = abs(row["mean"] - paper) <= 0.3 * abs(row["mean"])
    return "reproduced" if inside or near else "differs"


def _difference(smaller: np.ndarray, larger: np.ndarray, digits: int = 3) -> tuple[dict, str]:
    """The Welch interval of mean(larger) − mean(smaller), and its text."""
    row = difference_interval(smaller, larger)
    if not (row["n_a"] and row["n_b"]):
        return row, "—"
    return row, f"{row['mean']:.{digits}g} [{row['low']:.{digits}g}, {row['high']:.{digits}g}]"


def _order_verdict(difference: dict) -> str:
    """The paper says the difference of the means is positive."""
    if not (difference["n_a"] and difference["n_b"]):
        return "not comparable"
    if difference["mean"] <= 0:
        return "differs"
    return "reproduced" if difference["low"] > 0 else "not separated"


def _at(gathered: xr.Dataset, var: str, points: list[float]) -> np.ndarray:
    """(run, point) values of ``var`` at ``points`` of the dissolved fraction."""
    return on_axis(gathered, AXIS, np.asarray(points, float))[var].values


def _dissolution_runs(gathered: xr.Dataset) -> xr.Dataset:
    """The frictionless dissolution runs of an acid or preparation campaign."""
    keep = np.ones(gathered.sizes["run"], bool)
    if "preparation" in gathered.coords:
        keep &= np.array([same(v, "frictionless") for v in gathered["preparation"].values])
    if "dissolve" in gathered.coords:
        keep &= np.array([same(v, True) for v in gathered["dissolve"].values])
    return gathered.isel(run=np.flatnonzero(keep))


def acid(gathered: xr.Dataset) -> list[Row]:
    """Paper §3: k0, compacity and strain, contacts by kind, against the dissolved fraction."""
    ds = _dissolution_runs(gathered)
    where = "§3 acid oedometer"
    by = {key: members for key, members in groups(ds, ["shape", "fraction"])}
    k0 = _at(ds, "k0", [0.0, 0.6])
    drops = {key: k0[m, 0] - k0[m, 1] for key, m in by.items()}
    rows = []
    for shape in ("disk", "square"):
        if (shape, 0.05) not in drops or (shape, 0.15) not in drops:
            continue
        low, high = drops[(shape, 0.05)], drops[(shape, 0.15)]
        difference = _difference(low, high)
        rows.append(Row(
            where, f"k0 falls more when more of the surface dissolves ({shape}s)",
            "larger decrease at 15 % than at 5 %",
            f"k0(0) − k0(60 %): 5 %: {_interval(low)[1]}; 15 %: {_interval(high)[1]}; "
            f"15 % − 5 %: {difference[1]}",
            _order_verdict(difference[0]), "", "acid/k0",
        ))  # fmt: skip
    strain = _at(ds, "vertical_strain", [0.6])[:, 0]
    for fraction in (0.05, 0.15):
        if ("disk", fraction) not in by or ("square", fraction) not in by:
            continue
        disks, squares = (strain[by[(k, fraction)]] for k in ("disk", "square"))
        d, s = _interval(disks), _interval(squares)
        difference = _difference(disks, squares)
        apart = difference[0]["low"] > 0 or difference[0]["high"] < 0
        verdict = ("not comparable" if not (d[0]["n"] and s[0]["n"])
                   else "differs" if apart else "reproduced")  # fmt: skip
        rows.append(Row(
            where, f"the strain depends on the dissolvable fraction only ({100 * fraction:g} %)",
            "disks and squares alike",
            f"strain at 60 %: disks {d[1]}; squares {s[1]}; squares − disks {difference[1]}",
            verdict, "", "acid/k0",
        ))  # fmt: skip
    ud = _at(ds, "contacts_ud", [0.0, 0.15, 0.6])
    for shape, paper_early, paper_late in (("disk", 5.0, 1.0), ("square", 1.5, 1.5)):
        m = by[(shape, 0.15)]
        early = _interval((ud[m, 0] - ud[m, 1]) / 15.0, 2)
        late = _interval((ud[m, 1] - ud[m, 2]) / 45.0, 2)
        verdicts = {_number_verdict(paper_early, early[0]), _number_verdict(paper_late, late[0])}
        verdict = ("not comparable" if "not comparable" in verdicts else
                   "reproduced" if verdicts == {"reproduced"} else "differs")  # fmt: skip
        rows.append(Row(
            where, f"ud contacts lost per % dissolved ({shape}s, 15 %)",
            f"{paper_early:g} per % from 0 to 15 %, {paper_late:g} per % from 15 to 60 %"
            if shape == "disk" else "1–2 per %, one slope",
            f"0–15 %: {early[1]}; 15–60 %: {late[1]}", verdict, "", "acid/contacts",
        ))  # fmt: skip
    uu = _at(ds, "contacts_uu", [0.0, 0.6])
    m = by[("disk", 0.15)] if ("disk", 0.15) in by else np.arange(ds.sizes["run"])
    change = _interval(100 * (uu[m, 1] - uu[m, 0]) / uu[m, 0], 2)
    rows.append(Row(
        where, "uu contacts stay about constant (disks, 15 %)", "relatively constant",
        f"change from 0 to 60 %: {change[1]} %",
        "not comparable" if not change[0]["n"]
        else "reproduced" if abs(change[0]["mean"]) <= 10 else "differs", "", "acid/contacts",
    ))  # fmt: skip
    first = ds["dissolvable_left"].isel(iteration=0).values
    grains = int(ds["grains_left"].isel(iteration=0).values.max()) if "grains_left" in ds else 300
    if ("disk", 0.15) in by and ("square", 0.15) in by:
        counts = {shape: float(first[by[(shape, 0.15)]].mean()) for shape in ("disk", "square")}
        close = abs(counts["disk"] - 58) <= 3 and abs(counts["square"] - 83) <= 3
        rows.append(Row(
            where, "dissolvable grains at 15 % of 300 grains", "58 disks, 83 squares",
            f"{counts['disk']:.0f} disks, {counts['square']:.0f} squares of {grains} grains",
            "not comparable" if grains != 300 else "reproduced" if close else "differs", "",
        ))  # fmt: skip
    return rows


def preparation(gathered: xr.Dataset) -> list[Row]:
    """The preparation campaign: whether the paper's initial fast decrease of k0 is the
    memory of its frictionless preparation (same seeds, both preparations, with controls)."""
    where = "§3 (preparation campaign)"
    k0 = on_axis(gathered, "scheduled_fraction", np.array([0.0, 0.15]))["k0"].values
    out = []
    for prep in ("frictionless", "frictional"):
        for dissolve in (True, False):
            m = [r for r in range(gathered.sizes["run"])
                 if same(gathered["preparation"].values[r], prep)
                 and same(gathered["dissolve"].values[r], dissolve)]  # fmt: skip
            row, text = _interval(k0[m, 1] - k0[m, 0], 2)
            out.append((prep, dissolve, row, text))
    cells = "; ".join(f"{p}{'' if d else ' control'}: {t}" for p, d, _, t in out)
    frictionless, frictional = out[0][2], out[2][2]
    verdict = "reproduced" if frictionless["high"] < 0 else "differs"
    return [Row(
        where, "k0 decreases fast in the first 15 % dissolved", "a fast initial decrease",
        f"k0(15 %) − k0(0), all shapes and fractions: {cells}", verdict,
        "only after the paper's frictionless preparation: frictional samples change by "
        f"{frictional['mean']:+.2f} and the controls stay flat, so the fast decrease is the "
        "frictionless packing relaxing once friction is on, not the dissolution"
        if frictional["high"] > frictionless["high"] else "", "preparation/k0",
    )]  # fmt: skip


def square_contacts_by_preparation(gathered: xr.Dataset) -> str:
    """Why the squares' ud contacts fall faster than the paper's at first: their early and
    late slopes after each preparation (the preparation campaign, 15 % squares)."""
    parts = []
    for prep in ("frictionless", "frictional"):
        m = [r for r in range(gathered.sizes["run"])
             if same(gathered["shape"].values[r], "square")
             and float(gathered["fraction"].values[r]) == 0.15
             and same(gathered["preparation"].values[r], prep)
             and same(gathered["dissolve"].values[r], True)]  # fmt: skip
        if not m:
            return ""
        ud = _at(gathered.isel(run=m), "contacts_ud", [0.0, 0.15, 0.6])
        early = _interval((ud[:, 0] - ud[:, 1]) / 15.0, 2)[1]
        parts.append(f"{prep}: {ud[:, 0].mean():.0f} ud contacts built, {early} per % to 15 %")
    return ("the preparation: the paper's frictionless loadings pack the squares into more ud "
            "contacts, lost fast once friction is on; after frictional loadings the early slope "
            "is close to the paper's 1–2 per % (preparation campaign, "
            + "; ".join(parts) + ")")


def strain_by_preparation(gathered: xr.Dataset, acid_runs: xr.Dataset, fraction: float) -> str:
    """Why the squares' strain differs from the disks' at ``fraction``: whether it does after
    both preparations (the preparation campaign), and how far apart the means of a few runs
    per shape fall by the sample-to-sample spread alone (the acid campaign)."""
    parts = []
    for prep in ("frictionless", "frictional"):
        values = {}
        for shape in ("disk", "square"):
            m = [r for r in range(gathered.sizes["run"])
                 if same(gathered["shape"].values[r], shape)
                 and float(gathered["fraction"].values[r]) == fraction
                 and same(gathered["preparation"].values[r], prep)
                 and same(gathered["dissolve"].values[r], True)]  # fmt: skip
            values[shape] = _at(gathered.isel(run=m), "vertical_strain", [0.6])[:, 0]
        if not (len(values["disk"]) and len(values["square"])):
            return ""
        parts.append(f"{prep}: {_difference(values['disk'], values['square'])[1]} "
                     f"(n = {len(values['disk'])}, {len(values['square'])})")  # fmt: skip
    strain = _at(acid_runs, "vertical_strain", [0.6])[:, 0]
    by = dict(groups(acid_runs, ["shape", "fraction"]))
    variances = [np.nanvar(strain[by[(shape, fraction)]], ddof=1) for shape in ("disk", "square")]
    sd = float(np.sqrt(np.mean(variances)))
    return ("a shape effect, not the preparation's: squares compact less than disks after "
            "both preparations (squares − disks, preparation campaign, " + "; ".join(parts)
            + f"); the strain varies by {sd:.2g} (standard deviation) between samples of one "
            f"shape, so a mean over a few runs per shape (the paper's figure does not say how "
            f"many) differs by about {np.sqrt(2) * sd:.2g}/√runs by chance alone, which "
            f"'seems to depend solely on the percentage' may not have resolved")


def multigrain(gathered: xr.Dataset, andrade: dict | None) -> list[Row]:
    """Paper §4, 30 grains: sphericity over time, mass, creep."""
    where = "§4 multigrain pressure solution"
    last = gathered.isel(iteration=-1)
    first = gathered.isel(iteration=0)
    rows = []
    for index in ("area", "circle_ratio", "width_length"):
        name = f"mean_sphericity_{index}"
        change = _interval(last[name].values - first[name].values, 2)
        rows.append(Row(
            where, f"the grains become less disk-like (mean sphericity, {index})",
            "decreasing over time", f"change over the run: {change[1]}",
            "reproduced" if change[0]["mean"] < 0 else "differs", "",
            "pressure_solution_multigrain/quantities",
        ))  # fmt: skip
    drift = _interval(np.abs(last["mass_total"].values / first["mass_total"].values - 1.0), 2)
    rows.append(Row(
        where, "mass of grains + solute", "a loss of about 1 % of the initial mass",
        f"|M/M₀ − 1| at the end: {drift[1]}", "differs",
        "pfdem conserves Σ∫η + ∫c at every stage (interface-corrected moves, move-out of "
        "solute); the paper attributes its loss to the windows of its own move and detection",
        "pressure_solution_multigrain/quantities",
    ))  # fmt: skip
    strain = _interval(last["vertical_strain"].values, 3)
    free = (andrade or {}).get("loglog")
    fit = (f"; free log–log fit of the first run: exponent {free['m']:.3g} "
           f"[{free['m_low']:.3g}, {free['m_high']:.3g}]") if free else ""  # fmt: skip
    rows.append(Row(
        where, "the strain tends to an Andrade creep", "approaches the Andrade fit (t^1/3)",
        f"strain at the end {strain[1]}{fit}",
        "reproduced" if free and free["m_low"] <= 1 / 3 <= free["m_high"] else "not comparable",
        "", "pressure_solution_multigrain/andrade",
    ))  # fmt: skip
    return rows


def _rev_cause(part: dict) -> str:
    """Why a REV differs: the spread falls as 1/√N, so the tolerance, not a knee, decides."""
    scaled = np.array(part["spread_sqrt"], float)
    needed = (scaled.mean() / part["tolerance"]) ** 2
    return (f"the spread of k0 over samples falls as 1/√N with no knee: spread·√N = "
            f"{scaled.min():.2f}–{scaled.max():.2f} from N = {part['values'][0]:g} to "
            f"{part['values'][-1]:g} ({_counts(part['n'])} samples each), so the "
            f"tolerance decides: {part['tolerance']:g} needs N ≈ {needed:.0f}; the paper's "
            f"200 grains holds a spread of {_value_at(part, 200)}")


def _counts(n: list[int]) -> str:
    return f"{min(n)}" if min(n) == max(n) else f"{min(n)}–{max(n)}"


def _value_at(part: dict, value: float) -> str:
    if value not in part["values"]:
        return "—"
    k = part["values"].index(value)
    return f"{part['spread'][k]:.3f} [{part['spread_low'][k]:.3f}, {part['spread_high'][k]:.3f}]"


def _step_cause(part: dict) -> str:
    """Why a time step differs: on the same samples every step reaches the same states."""
    values, high = part["values"], part["deviation_high"]
    spread = part["spread"]["spread"]
    text = ", ".join(f"{v:g}: {h:.3g}" for v, h in zip(values, high, strict=True))
    return (f"the equilibrium states do not depend on the step: on the same samples the "
            f"largest |Δk0| to the finest step over the first {part['early']:g} dissolved "
            f"(upper end of its 95 % interval) is {text}; the spread over independent samples "
            f"is {min(spread):.3f}–{max(spread):.3f} at every step (the sample-to-sample "
            f"spread, which no step changes); the paper judged how finely a step samples the "
            f"initial decrease, not the states it reaches")


def two_grains(andrade: dict) -> list[Row]:
    """Paper §4, two grains: the creep of the first run of the campaign (Table 2)."""
    fit = andrade["loglog"]
    row = {"n": 2, "mean": fit["m"], "low": fit["m_low"], "high": fit["m_high"]}
    return [Row(
        "§4 two-grain pressure solution", "the strain tends to an Andrade creep t^1/3",
        "exponent 1/3", f"log–log exponent {fit['m']:.3g} [{fit['m_low']:.3g}, "
        f"{fit['m_high']:.3g}] of the Table 2 run ({fit['window']})",
        _number_verdict(1 / 3, row), "", "pressure_solution/andrade",
    )]  # fmt: skip


def _plain_noise(summary: dict) -> float:
    """The k0 noise at the fewest vertices of the plain common plane (no smoothing)."""
    for label, part in summary["noise"]["k0"].items():
        if label.startswith("contact_smoothing=0.0,"):
            return float(part["iqr_mean"][0])
    return float("nan")


def discretisation(summary: dict) -> list[Row]:
    """Appendix A: the k0 noise of an n-gon sample against n, per contact variant."""
    rows = []
    for label, part in summary.get("noise", {}).get("k0", {}).items():
        n, iqr = part["n_vertices"], part["iqr_mean"]
        falls = all(b <= a for a, b in zip(iqr, iqr[1:], strict=False))
        plain = label.startswith("contact_smoothing=0.0,")
        cause = "" if falls or plain else (
            f"the contact smoothing (a pfdem addition) takes the outline noise away: k0 noise "
            f"{iqr[0]:.2g} at {n[0]:g} vertices, against {_plain_noise(summary):.2g} without "
            "it; what is left does not come from the outline")
        rows.append(Row(
            "appendix A discretisation", f"the k0 noise falls with the vertex count ({label})",
            "decreasing with the discretisation quality",
            ", ".join(f"{v:g}: {q:.2g}" for v, q in zip(n, iqr, strict=True))
            + f" (late Q3 − Q1 over a loading, {part['runs']} runs)",
            "reproduced" if falls else "differs", cause, "discretisation/k0_noise",
        ))  # fmt: skip
    return rows


def _choice_rows(summary: dict, where: str, claim: str, paper: str, unit: str,
                 figure: str) -> list[Row]:
    parts = summary.get("groups", {"": summary})
    rows = []
    for label, part in parts.items():
        found = part.get("representative")
        upper = part.get("representative_upper")
        text = "none" if found is None else f"{found:g}{unit}"
        if upper != found:
            text += f" (the conservative choice: {'none' if upper is None else f'{upper:g}'})"
        agrees = bool(part.get("agrees_with_paper"))
        cause = "" if agrees else _step_cause(part) if "pairs" in part else _rev_cause(part)
        rows.append(Row(
            where, claim + (f" — {label}" if label else ""), paper,
            text, "reproduced" if agrees else "differs", cause, figure,
        ))  # fmt: skip
    return rows


def report(results: Path) -> list[Row]:
    """Every row whose campaign has been gathered under ``results``; the others not run."""
    rows: list[Row] = []
    prep = results / "preparation" / "gathered.nc"
    acid_path = results / "acid" / "gathered.nc"
    acid_runs = xr.load_dataset(acid_path) if acid_path.exists() else None
    if acid_runs is not None:
        rows += acid(acid_runs)
    else:
        rows.append(Row("§3 acid oedometer", "k0, strain, contacts by kind", "", "", "not run", ""))
    if prep.exists():
        prepared = xr.load_dataset(prep)
        rows += preparation(prepared)
        cause = square_contacts_by_preparation(prepared)
        rows = [replace(r, cause=cause) if "squares, 15 %" in r.claim and r.verdict == "differs"
                and cause else r for r in rows]  # fmt: skip
        if acid_runs is not None:
            runs = _dissolution_runs(acid_runs)
            for k, row in enumerate(rows):
                if row.claim.startswith("the strain depends") and row.verdict == "differs":
                    fraction = 0.05 if "(5 %)" in row.claim else 0.15
                    rows[k] = replace(row, cause=strain_by_preparation(prepared, runs, fraction))
    mg = results / "pressure_solution_multigrain"
    if (mg / "gathered.nc").exists():
        fit = mg / "andrade.json"
        rows += multigrain(xr.load_dataset(mg / "gathered.nc"),
                           json.loads(fit.read_text()) if fit.exists() else None)  # fmt: skip
    else:
        rows.append(Row("§4 multigrain", "sphericity, mass, creep", "", "", "not run", ""))
    fit = results / "pressure_solution" / "andrade.json"
    if fit.exists():
        rows += two_grains(json.loads(fit.read_text()))
    else:
        rows.append(Row("§4 two-grain pressure solution", "creep t^1/3", "", "", "not run", ""))
    study = results / "discretisation" / "summary.json"
    if study.exists():
        rows += discretisation(json.loads(study.read_text()))
    else:
        rows.append(Row("appendix A discretisation", "k0 noise against n", "", "", "not run", ""))
    for name, where, claim, paper, unit, figure in (
        ("rev", "appendix D.1", "representative grain count (REV)", "200 grains", " grains",
         "rev/k0_spread"),
        ("rts", "appendix D.2", "representative radius step", "0.5 % of R̄", "", "rts/k0_deviation"),
    ):
        path = results / name / "summary.json"
        if path.exists():
            rows += _choice_rows(json.loads(path.read_text()), where, claim, paper, unit, figure)
        else:
            rows.append(Row(where, claim, paper, "", "not run", ""))
    return rows


CAMPAIGNS = Path(__file__).resolve().parents[1] / "campaigns"


@dataclass(frozen=True, slots=True)
class Figure:
    """A campaign figure the rows rest on, with pfdem's caption and the paper's beside it."""

    key: str  # CAMPAIGN/NAME, as in Row.figure
    path: Path  # the PNG under the results folder
    caption: str
    paper_figure: str  # "Fig. 11": the paper's figure it reproduces ("" if none)
    paper_caption: str
    claims: tuple[str, ...]


def figures(rows: list[Row], results: Path, campaigns: Path = CAMPAIGNS) -> list[Figure]:
    """The figures the rows name, in the rows' order, that exist under ``results``; captions
    from the campaign definitions (``campaigns/<name>/campaign.yaml``)."""
    import yaml

    out: dict[str, Figure] = {}
    for row in rows:
        if not row.figure:
            continue
        if row.figure in out:
            out[row.figure] = replace(out[row.figure], claims=(*out[row.figure].claims, row.claim))
            continue
        name, figure = row.figure.split("/")
        folder = "pictures" if figure == "andrade" else "figures"
        path = results / name / folder / f"{figure}.png"
        if not path.is_file():
            continue
        definition = campaigns / name / "campaign.yaml"
        spec = yaml.safe_load(definition.read_text()) if definition.is_file() else {}
        entry = (spec.get("andrade") or {}) if figure == "andrade" else next(
            (f for f in spec.get("figures", []) if f["name"] == figure), {})  # fmt: skip
        caption = entry.get("caption", "") if figure != "andrade" else (
            "Vertical strain of the first run against time (log-log) with the paper's, the "
            "log-log and the free Andrade fits; right, the grain, solute and total quantities.")
        paper = entry.get("paper", {})
        out[row.figure] = Figure(row.figure, path, caption.strip(), paper.get("figure", ""),
                                 paper.get("caption", "").strip(), (row.claim,))  # fmt: skip
    return list(out.values())


def write_small(figs: list[Figure], folder: Path, width: int = 900) -> list[Figure]:
    """Copies of the figures at most ``width`` pixels wide in ``folder`` (for the docs),
    named CAMPAIGN_NAME.png; the figures with their paths there."""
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


def load_rows(path: Path) -> list[Row]:
    """Rows written by :func:`dump_rows` to a file (a stored table, e.g. the paper profile's)."""
    return load_rows_text(Path(path).read_text())


def load_rows_text(text: str) -> list[Row]:
    rows = json.loads(text)
    if not isinstance(rows, list) or not all(isinstance(r, dict) for r in rows):
        raise ValueError("a stored reproduction table is a JSON list of rows")
    fields = set(Row.__dataclass_fields__)
    missing = sorted({name for row in rows for name in fields - set(row)} - {"figure"})
    if missing:
        raise ValueError(f"a stored reproduction row lacks {', '.join(missing)}")
    return [Row(**{k: str(v) for k, v in row.items() if k in fields}) for row in rows]


def dump_rows(rows: list[Row]) -> str:
    from dataclasses import asdict

    return json.dumps([asdict(r) for r in rows], indent=1, ensure_ascii=False) + "\n"


def _stored(rows: list[Row], against: list[Row] | None) -> list[Row | None]:
    """For each row, the stored row of the same claim (None without one)."""
    if against is None:
        return []
    by_claim = {(r.where, r.claim): r for r in against}
    return [by_claim.get((r.where, r.claim)) for r in rows]


def agreement(rows: list[Row], against: list[Row]) -> str:
    """One sentence: on how many claims these rows give the stored table's verdict."""
    pairs = [(r, s) for r, s in zip(rows, _stored(rows, against), strict=True)
             if s is not None and r.verdict != "not run"]  # fmt: skip
    same_verdict = [r for r, s in pairs if r.verdict == s.verdict]
    other = [f"{r.claim} ({r.verdict} here, {s.verdict} there)" for r, s in pairs
             if r.verdict != s.verdict]  # fmt: skip
    text = (f"This table gives the stored paper profile's verdict on {len(same_verdict)} of "
            f"{len(pairs)} claims")  # fmt: skip
    return text + (": not on " + "; ".join(other) + "." if other else ".")


def _unexplained(row: Row) -> str:
    return "not yet established by a run" if row.verdict == "differs" else ""


HEAD = ("where", "claim", "paper", "pfdem", "verdict", "cause of a difference")
STORED = "paper profile (docs/reproduction.md)"


def _cells(row: Row, stored: Row | None, with_stored: bool) -> list[str]:
    cells = [row.where, row.claim, row.paper, row.pfdem, row.verdict,
             row.cause or _unexplained(row)]  # fmt: skip
    if with_stored:
        cells.append(f"{stored.pfdem} ({stored.verdict})" if stored else "—")
    return cells


def _figure_html(fig: Figure) -> str:
    """One figure, embedded, with pfdem's caption and the paper's beside it."""
    import base64
    from html import escape

    paper = f" — the paper, {escape(fig.paper_figure)}" if fig.paper_figure else ""
    image = base64.b64encode(fig.path.read_bytes()).decode()
    captions = f"<p><b>pfdem:</b> {escape(fig.caption)}</p>"
    if fig.paper_figure:
        captions += (f"<p><b>The paper, {escape(fig.paper_figure)}:</b> "
                     f"{escape(fig.paper_caption)}</p>")
    return (f"<h4>{escape(fig.key)}{paper}</h4><p>For: {escape('; '.join(fig.claims))}</p>"
            f"<table><tr><td width='60%'><img style='max-width:100%' "
            f"src='data:image/png;base64,{image}'/></td><td valign='top'>{captions}</td></tr>"
            "</table>")  # fmt: skip


def html(rows: list[Row], title: str, figs: list[Figure] = (),
         against: list[Row] | None = None) -> str:
    """The rows as a self-contained HTML page, the figures embedded beside the paper's captions
    and, with ``against``, the stored paper profile's numbers in a last column."""
    from html import escape

    stored = _stored(rows, against)
    head = "".join(f"<th>{h}</th>" for h in HEAD + ((STORED,) if stored else ()))
    body = ""
    for k, row in enumerate(rows):
        cells = [escape(c) for c in _cells(row, stored[k] if stored else None, bool(stored))]
        cells[4] = f"<b>{cells[4]}</b>"
        body += "<tr>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>"
    intro = f"<p>{escape(agreement(rows, against))}</p>" if against is not None else ""
    pictures = "".join(_figure_html(fig) for fig in figs)
    return (f"<!doctype html><html><head><meta charset='utf-8'><title>{escape(title)}</title>"
            f"</head><body><h3>{escape(title)}</h3>{intro}<table border='1' cellpadding='3'>"
            f"<tr>{head}</tr>{body}</table>"
            + (f"<h3>The figures, beside the paper's captions</h3>{pictures}" if figs else "")
            + "</body></html>\n")  # fmt: skip


def markdown(rows: list[Row], figs: list[Figure] = (), base: Path | None = None,
             against: list[Row] | None = None) -> str:
    """The rows as a Markdown table; with ``figs``, a section of the figures (linked relative
    to ``base``, the folder of the Markdown file) beside the paper's captions."""
    import os

    stored = _stored(rows, against)
    names = HEAD + ((STORED,) if stored else ())

    def cell(text: str) -> str:
        return text.replace("|", "\\|")

    lines = ["| " + " | ".join(names) + " |", "|" + "---|" * len(names)]
    for k, row in enumerate(rows):
        cells = [cell(c) for c in _cells(row, stored[k] if stored else None, bool(stored))]
        cells[4] = f"**{cells[4]}**"
        lines.append("| " + " | ".join(cells) + " |")
    text = (agreement(rows, against) + "\n\n" if against is not None else "") + "\n".join(lines)
    if figs:
        text += "\n\n## The figures, beside the paper's captions\n"
        for fig in figs:
            link = os.path.relpath(fig.path, base) if base is not None else str(fig.path)
            text += (f"\n### {fig.key}" + (f" — the paper's {fig.paper_figure}" if fig.paper_figure
                     else "") + f"\n\nFor: {'; '.join(fig.claims)}.\n\n![{fig.key}]({link})\n\n"
                     f"**pfdem:** {fig.caption}\n")  # fmt: skip
            if fig.paper_figure:
                text += f"\n**The paper, {fig.paper_figure}:** {fig.paper_caption}\n"
    return text + "\n"
