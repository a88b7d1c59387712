# Campaign definitions: validate, read run sheets, name every run with Paramspace.
import json
import shlex
import shutil
from pathlib import Path

import pandas as pd
import yaml
from snakemake.utils import Paramspace, validate

validate(config, "../schema.yaml")
PROFILE = config["profile"]
RESULTS = config.get("results", "results")
CAMPAIGN_DIR = Path(workflow.basedir) / "campaigns"
MOVIE_SUFFIX = "mp4" if shutil.which("ffmpeg") else "gif"


def _load_campaign(name):
    path = CAMPAIGN_DIR / name / "campaign.yaml"
    if not path.is_file():
        raise ValueError(f"campaign {name!r} has no definition at {path}")
    definition = yaml.safe_load(path.read_text())
    validate(definition, str(CAMPAIGN_DIR / "campaign.schema.yaml"))
    if PROFILE not in definition["profiles"]:
        raise ValueError(f"campaign {name!r} has no profile {PROFILE!r}")
    sheet = pd.read_csv(CAMPAIGN_DIR / name / "runs.tsv", sep="\t", dtype=str)
    unknown = set(sheet.columns) - set(definition["columns"]) - {"profile"}
    if unknown:
        raise ValueError(f"run sheet of {name!r} has columns {sorted(unknown)} not in 'columns'")
    rows = sheet[sheet["profile"] == PROFILE].drop(columns="profile").reset_index(drop=True)
    if rows.empty:
        raise ValueError(f"run sheet of {name!r} has no row for profile {PROFILE!r}")
    space = Paramspace(rows, filename_params="*", filename_sep="_")
    runs = dict(zip(space.instance_patterns, rows.to_dict("records")))
    return {"definition": definition, "rows": rows, "runs": runs}


CAMPAIGNS = {name: _load_campaign(name) for name in config["campaigns"]}


def campaign(wildcards):
    return CAMPAIGNS[wildcards.campaign]


def run_ids(name):
    return list(CAMPAIGNS[name]["runs"])


def set_arguments(wildcards):
    """The --set options of one run, each shell-quoted: sheet values never reach a shell raw."""
    c = campaign(wildcards)
    definition, row = c["definition"], c["runs"][wildcards.run]
    profile = definition["profiles"][PROFILE]
    words = []
    if "case_profile" in profile:
        words += ["--profile", profile["case_profile"]]
    for key, value in profile.get("set", {}).items():
        words += ["--set", f"{key}={value}"]
    for column, value in row.items():
        words += ["--set", f"{definition['columns'][column]}={value}"]
    return shlex.join(words)


def profile_resource(name, default):
    return lambda wildcards: campaign(wildcards)["definition"]["profiles"][PROFILE].get(name, default)


def figure_spec(wildcards):
    """The figure's spec (its entry of 'figures:') as JSON, for ``python -m analysis figure``."""
    spec = next(f for f in campaign(wildcards)["definition"].get("figures", [])
                if f["name"] == wildcards.figure)
    return json.dumps({k: v for k, v in spec.items() if k not in ("name", "caption", "paper")})


def summary_spec(wildcards):
    """The campaign's 'summary:' spec as JSON, for ``python -m analysis summary``."""
    return json.dumps(campaign(wildcards)["definition"]["summary"])


def caption(name, figure):
    """The figure's caption, and the paper's caption of the figure it reproduces beside it."""
    spec = next(f for f in CAMPAIGNS[name]["definition"]["figures"] if f["name"] == figure)
    return spec["caption"] + paper_caption(spec)


def paper_caption(spec):
    paper = spec.get("paper")
    return f"\n\n**The paper, {paper['figure']}:** {paper['caption']}" if paper else ""


def reproduction_inputs(name):
    """What the reproduction table reads of campaign ``name``: its gathered runs, its summary,
    its Andrade fit and the figures that reproduce one of the paper's, where it has them."""
    definition = CAMPAIGNS[name]["definition"]
    return (["gathered.nc"] + (["summary.json"] if "summary" in definition else [])
            + (["andrade.json", "pictures/andrade.png"] if "andrade" in definition else [])
            + [f"figures/{f['name']}.png" for f in definition.get("figures", []) if "paper" in f])


# the paper profile's reproduction rows of this version, shown beside another profile's
STORED_REPRODUCTION = Path(workflow.basedir) / "docs" / "reproduction.json"


def campaign_targets(name):
    definition = CAMPAIGNS[name]["definition"]
    out = [f"{RESULTS}/{name}/gathered.nc", f"{RESULTS}/{name}/runs.tsv"]
    out += [f"{RESULTS}/{name}/figures/{f['name']}.png" for f in definition.get("figures", [])]
    if "summary" in definition:
        out += [f"{RESULTS}/{name}/summary.json", f"{RESULTS}/{name}/summary.html"]
    if "andrade" in definition:
        out += [f"{RESULTS}/{name}/pictures/andrade.png"]
    if definition.get("pictures"):
        out += [f"{RESULTS}/{name}/pictures/configuration.png",
                f"{RESULTS}/{name}/pictures/movie.{MOVIE_SUFFIX}"]
    return out
