"""The campaigns the Snakemake workflow runs: each ``campaigns/<name>/campaign.yaml`` checked
against ``campaigns/campaign.schema.yaml``, its run sheet ``runs.tsv`` against
``campaigns/runs.schema.yaml``, and its runs named ``column~value_...`` (Paramspace) from the
cells as written, so a run's folder keeps its name as long as its row does.

A campaign is a mapping: ``definition`` (the campaign.yaml), ``rows`` (the profile's rows of the
sheet, without the profile column, as text) and ``runs`` (run name -> its row). Anything that
cannot be run raises :class:`CampaignError`, one line naming the campaign, row and column.
The rules of ``campaigns/rules/`` call these through the glue of ``common.smk``.
"""

from __future__ import annotations

import functools
import json
import math
import shlex
from pathlib import Path

import jsonschema
import pandas as pd
import yaml
from snakemake.utils import Paramspace

ROOT = Path(__file__).resolve().parents[1] / "campaigns"


class CampaignError(ValueError):
    """A campaign definition or run sheet that cannot be run (one line: where and why)."""


@functools.cache
def _validator(schema: str, root: Path) -> jsonschema.Draft202012Validator:
    return jsonschema.Draft202012Validator(yaml.safe_load((root / schema).read_text()))


def _error(schema: str, data, root: Path) -> jsonschema.ValidationError | None:
    """The most relevant way ``data`` breaks ``root/schema``, or None."""
    return jsonschema.exceptions.best_match(_validator(schema, root).iter_errors(data))


def _cell(text: str):
    """A sheet cell as the type it reads as: integer, finite number, true/false, else the text."""
    for kind in (int, float):
        try:
            value = kind(text)
        except ValueError:
            continue
        if math.isfinite(value):
            return value
    return {"true": True, "false": False}.get(text, text)


def definition(name: str, root: Path = ROOT) -> dict:
    """campaigns/<name>/campaign.yaml, validated against campaign.schema.yaml."""
    path = root / name / "campaign.yaml"
    if not path.is_file():
        raise CampaignError(f"campaign {name!r} has no definition at {path}")
    data = yaml.safe_load(path.read_text())
    error = _error("campaign.schema.yaml", data, root)
    if error is not None:
        where = "/".join(str(p) for p in error.absolute_path) or "top level"
        raise CampaignError(f"campaign {name!r}: campaign.yaml at {where}: {error.message}")
    return data


def sheet(name: str, spec: dict, root: Path = ROOT) -> pd.DataFrame:
    """The whole run sheet of campaign ``name`` (every profile, as text), validated: its
    columns are 'profile' and columns of ``spec['columns']`` that runs.schema.yaml declares,
    each row's cells have the schema's types, every profile of ``spec`` has rows, no other
    profile has, and no run is written twice."""
    frame = pd.read_csv(root / name / "runs.tsv", sep="\t", dtype=str, keep_default_na=False)
    where = f"campaign {name!r}: runs.tsv"
    unknown = [c for c in frame.columns if c != "profile" and c not in spec["columns"]]
    if unknown:
        raise CampaignError(
            f"{where} has columns {unknown} that are not in campaign.yaml's 'columns'"
        )
    if "profile" not in frame.columns:
        raise CampaignError(f"{where} has no 'profile' column")
    declared = _validator("runs.schema.yaml", root).schema["properties"]
    undeclared = [c for c in frame.columns if c not in declared]
    if undeclared:
        raise CampaignError(
            f"{where} has columns {undeclared} whose type "
            "campaigns/runs.schema.yaml does not declare"
        )
    for i, row in enumerate(frame.to_dict("records"), start=1):
        error = _error("runs.schema.yaml", {k: _cell(v) for k, v in row.items()}, root)
        if error is not None:
            column = f", column {error.absolute_path[0]!r}" if error.absolute_path else ""
            raise CampaignError(f"{where} row {i} (line {i + 1}){column}: {error.message}")
    undefined = sorted(set(frame["profile"]) - set(spec["profiles"]))
    if undefined:
        raise CampaignError(
            f"{where} has rows of profiles {undefined}, which campaign.yaml's "
            "'profiles' does not define"
        )
    for profile in spec["profiles"]:
        if not (frame["profile"] == profile).any():
            raise CampaignError(f"{where} has no row for profile {profile!r}")
    twice = frame[frame.duplicated(keep=False)]
    if not twice.empty:
        rows = [i + 1 for i in twice.index]
        raise CampaignError(f"{where} rows {rows} are the same run written twice")
    return frame


def load(name: str, profile: str, root: Path = ROOT) -> dict:
    """Campaign ``name`` for ``profile``: its definition, its rows and its runs by name."""
    spec = definition(name, root)
    if profile not in spec["profiles"]:
        raise CampaignError(f"campaign {name!r} has no profile {profile!r}")
    frame = sheet(name, spec, root)
    rows = frame[frame["profile"] == profile].drop(columns="profile").reset_index(drop=True)
    space = Paramspace(rows, filename_params="*", filename_sep="_")
    runs = dict(zip(space.instance_patterns, rows.to_dict("records"), strict=True))
    return {"definition": spec, "rows": rows, "runs": runs}


def set_arguments(campaign: dict, profile: str, run: str) -> str:
    """The ``pfdem run --case`` options of one run (the case profile, the campaign profile's
    overrides, then the run's row), each shell-quoted: sheet values never reach a shell raw."""
    spec, row = campaign["definition"], campaign["runs"][run]
    settings = spec["profiles"][profile]
    words = ["--profile", settings["case_profile"]] if "case_profile" in settings else []
    for key, value in settings.get("set", {}).items():
        words += ["--set", f"{key}={value}"]
    for column, value in row.items():
        words += ["--set", f"{spec['columns'][column]}={value}"]
    return shlex.join(words)


def figure_spec(campaign: dict, figure: str) -> str:
    """The figure's entry of 'figures:' as JSON, for ``python -m analysis figure``."""
    spec = _figure(campaign, figure)
    return json.dumps({k: v for k, v in spec.items() if k not in ("name", "caption", "paper")})


def _figure(campaign: dict, figure: str) -> dict:
    return next(f for f in campaign["definition"].get("figures", []) if f["name"] == figure)


def caption(campaign: dict, figure: str) -> str:
    """The figure's caption, and the paper's caption of the figure it reproduces beside it."""
    spec = _figure(campaign, figure)
    return spec["caption"] + paper_caption(spec)


def paper_caption(spec: dict) -> str:
    paper = spec.get("paper")
    return f"\n\n**The paper, {paper['figure']}:** {paper['caption']}" if paper else ""


def reproduction_inputs(campaign: dict) -> list[str]:
    """What the reproduction table reads of a campaign: its gathered runs, its summary, its
    Andrade fit and the figures that reproduce one of the paper's, where it has them."""
    spec = campaign["definition"]
    return (
        ["gathered.nc"]
        + (["summary.json"] if "summary" in spec else [])
        + (["andrade.json", "pictures/andrade.png"] if "andrade" in spec else [])
        + (["pictures/configuration.png"] if "configuration" in spec else [])
        + [f"figures/{f['name']}.png" for f in spec.get("figures", []) if "paper" in f]
    )


def targets(name: str, campaign: dict, results: str, movie_suffix: str) -> list[str]:
    """Every file campaign ``name`` ends in, below ``results``."""
    spec, out = campaign["definition"], f"{results}/{name}"
    files = [f"{out}/gathered.nc", f"{out}/runs.tsv"]
    files += [f"{out}/figures/{f['name']}.png" for f in spec.get("figures", [])]
    if "summary" in spec:
        files += [f"{out}/summary.json", f"{out}/summary.html"]
    if "andrade" in spec:
        files += [f"{out}/pictures/andrade.png"]
    if spec.get("pictures"):
        files += [f"{out}/pictures/configuration.png", f"{out}/pictures/movie.{movie_suffix}"]
    return files
