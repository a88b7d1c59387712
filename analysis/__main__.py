"""``python -m analysis COMMAND``: the analysis steps the campaign rules call.

=================  =====================================================================
command            what it writes
=================  =====================================================================
``gather``         one netCDF of all runs of a campaign (dims run × iteration) with the
                   run-sheet columns as coordinates on ``run``
``figure``         one campaign figure from a gathered dataset and its spec (JSON, the
                   ``figures:`` entry of a campaign.yaml; kinds in :data:`FIGURES`)
``summary``        the conclusions of a campaign (JSON + HTML, :mod:`analysis.summary`)
``configuration``  grain outlines and force chains of one snapshot of a run
``movie``          every snapshot of a run as mp4 (ffmpeg) or GIF, by the file suffix
``andrade``        Andrade fits of a run's vertical strain (JSON, and a log-log figure)
``reproduction``   the claims of analysis/claims.yaml judged on the gathered campaigns of a
                   results folder (the whole Markdown document, :mod:`analysis.reproduction`)
=================  =====================================================================
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import asdict
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from analysis import andrade, figures, reproduction, summary
from analysis.gather import common_axis, gather
from pfdem.io.netcdf import open_run


def _on_axis(path: str, spec: dict) -> xr.Dataset:
    return common_axis(
        xr.load_dataset(path), spec.get("axis", "dissolved_fraction"), spec.get("step", 0.01)
    )


def _window(spec: dict) -> tuple[float, float]:
    return spec.get("start", 0.0), spec.get("stop", np.inf)


FIGURES = {
    "curves": lambda path, s, out: figures.curves(
        _on_axis(path, s),
        s["variables"],
        s.get("axis", "dissolved_fraction"),
        s.get("by", []),
        out,
        s.get("panels", "variable"),
    ),
    "runs": lambda path, s, out: figures.runs(
        _on_axis(path, s),
        s["variable"],
        s.get("axis", "dissolved_fraction"),
        s.get("by", []),
        out,
    ),
    "spread": lambda path, s, out: figures.spread(
        _on_axis(path, s),
        s["variable"],
        s["parameter"],
        out,
        _window(s),
        s.get("tolerance"),
        s.get("by", []),
    ),
    "deviation": lambda path, s, out: figures.deviation(
        summary.time_step(xr.load_dataset(path), s), out
    ),
    "compare": lambda path, s, out: figures.compare(
        _on_axis(path, s),
        s["variables"],
        s.get("axis", "dissolved_fraction"),
        s.get("by", []),
        s["hue"],
        out,
        s.get("dashed"),
    ),
    "quartiles": lambda path, s, out: figures.quartiles(
        xr.load_dataset(path), s["variables"], s["x"], s["hue"], out
    ),
    "noise": lambda path, s, out: figures.noise(
        xr.load_dataset(path),
        s["variables"],
        s["x"],
        out,
        s.get("late", 0.5),
        s.get("statistic", "iqr"),
        s.get("log", False),
        s.get("by", []),
    ),
    "trace": lambda path, s, out: figures.trace(
        xr.load_dataset(path), s["variables"], s["x"], s["hue"], out, s.get("run")
    ),
}
"""Figure kinds: each draws from the gathered file (on the common axis for the first three)."""


def cmd_gather(args) -> int:
    sheet = pd.read_csv(args.sheet, sep="\t")
    if len(sheet) != len(args.runs):
        raise ValueError(f"the run sheet has {len(sheet)} rows but {len(args.runs)} run files")
    columns = json.loads(args.columns) if args.columns else None
    ds = gather(args.runs, {c: sheet[c].tolist() for c in sheet.columns}, columns, args.title)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(args.out)
    return 0


def cmd_figure(args) -> int:
    spec = json.loads(args.spec)
    if spec.get("kind") not in FIGURES:
        raise ValueError(f"unknown figure kind {spec.get('kind')!r}; known: {sorted(FIGURES)}")
    FIGURES[spec["kind"]](args.gathered, spec, args.out)
    return 0


def cmd_summary(args) -> int:
    spec = json.loads(args.spec)
    kind = spec.get("kind")
    if kind not in summary.KINDS:
        raise ValueError(f"unknown summary kind {kind!r}; known: {sorted(summary.KINDS)}")
    data = (
        _on_axis(args.gathered, spec)
        if kind == "representative"
        else xr.load_dataset(args.gathered)
    )
    result = summary.KINDS[kind](data, spec)
    Path(args.json).parent.mkdir(parents=True, exist_ok=True)
    Path(args.json).write_text(json.dumps(result, indent=2) + "\n")
    Path(args.html).write_text(summary.to_html(result, args.title or kind))
    print(result["conclusion"])
    return 0


def cmd_configuration(args) -> int:
    figures.configuration(open_run(args.run), args.out, args.snapshot)
    return 0


def cmd_movie(args) -> int:
    figures.movie(open_run(args.run), args.out)
    return 0


def cmd_andrade(args) -> int:
    run = open_run(args.run)
    t, eps = run["time"].values, run["vertical_strain"].values
    result = {
        "paper": asdict(andrade.paper(t, eps, skip_fraction=args.skip)),
        "loglog": asdict(andrade.loglog(t, eps, skip_fraction=args.skip)),
        "free": asdict(andrade.free(t, eps, late_fraction=args.late)),
    }
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(result, indent=2, ensure_ascii=False) + "\n")
    if args.figure:
        figures.creep(run, result, args.figure)
    return 0


def _about(results: Path, profile: str | None) -> dict:
    """The commit, profile and date the document names."""
    import datetime as dt

    from pfdem.version import source_commit

    commit = source_commit()
    if profile is None:
        sheets = [pd.read_csv(p, sep="\t") for p in sorted(results.glob("*/runs.tsv"))]
        found = {v for s in sheets if "profile" in s for v in s["profile"].unique()}
        profile = ", ".join(sorted(found)) or "unknown"
    return {
        "commit": commit,
        "profile": profile,
        "date": dt.datetime.now(dt.UTC).strftime("%Y-%m-%d"),
    }


def cmd_reproduction(args) -> int:
    results = Path(args.results)
    if not results.is_dir():
        raise ValueError(f"no results folder at {results}")
    doc = reproduction.load_claims(Path(args.claims))
    gathered = reproduction.Results(results)
    rows = reproduction.evaluate(doc, gathered)
    figs = reproduction.figures(results)
    against = None
    if args.against:
        try:
            against = reproduction.load_rows(Path(args.against))
        except ValueError as err:  # a table stored before the claims file: nothing to match
            print(f"analysis: not compared with {args.against}: {err}", file=sys.stderr)
    if args.figures:
        figs = reproduction.write_small(figs, Path(args.figures))
    base = Path(args.out).parent if args.out else Path.cwd()
    text = reproduction.markdown(
        rows, doc, _about(results, args.profile), gathered, figs, base, against
    )
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(text)
    else:
        sys.stdout.write(text)
    if args.html:
        title = f"the paper's claims against {results}"
        Path(args.html).write_text(reproduction.html(rows, title))
    if args.json:
        Path(args.json).write_text(reproduction.dump_rows(rows))
    return 0


RUN_HELP = "run file written by 'pfdem run'"


def parser() -> argparse.ArgumentParser:
    top = argparse.ArgumentParser(prog="python -m analysis", description=__doc__.splitlines()[0])
    sub = top.add_subparsers(dest="command", required=True)

    g = sub.add_parser("gather", help="stack the runs of a campaign")
    g.add_argument("sheet", help="run sheet (TSV), one row per run, in the order of RUNS")
    g.add_argument("out", help="gathered netCDF to write")
    g.add_argument("runs", nargs="+", help="run files")
    g.add_argument(
        "--columns",
        help="JSON object: the config key each run-sheet column sets (a campaign's 'columns'), "
        "for the units and meanings of the coordinates",
    )
    g.add_argument("--title", help="title of the gathered file (CF global attribute)")
    g.set_defaults(func=cmd_gather)

    f = sub.add_parser("figure", help="one figure of a campaign from its spec")
    f.add_argument("spec", help="the figure spec as JSON (an entry of 'figures:')")
    f.add_argument("gathered", help="gathered netCDF of the campaign")
    f.add_argument("out", help="PNG to write")
    f.set_defaults(func=cmd_figure)

    y = sub.add_parser("summary", help="the conclusions of a campaign from its spec")
    y.add_argument("spec", help="the summary spec as JSON ('summary:' of a campaign)")
    y.add_argument("gathered", help="gathered netCDF of the campaign")
    y.add_argument("json", help="JSON to write")
    y.add_argument("html", help="HTML page to write")
    y.add_argument("--title", default="", help="title of the HTML page")
    y.set_defaults(func=cmd_summary)

    s = sub.add_parser("configuration", help="outlines and force chains of snapshots")
    s.add_argument("run", help=RUN_HELP)
    s.add_argument("out", help="PNG to write")
    s.add_argument(
        "--snapshot",
        type=int,
        nargs="+",
        default=[0, -1],
        help="snapshot numbers, one panel each: 0 the built sample, negative from the end "
        "(default 0 -1: before and after); 'pfdem info RUN' gives how many the run holds",
    )
    s.set_defaults(func=cmd_configuration)

    m = sub.add_parser("movie", help="all snapshots as a movie")
    m.add_argument("run", help=RUN_HELP)
    m.add_argument("out", help="movie to write: .mp4 (needs ffmpeg on the PATH) or .gif")
    m.set_defaults(func=cmd_movie)

    a = sub.add_parser(
        "andrade", help="the paper, loglog and free Andrade estimators of the vertical strain"
    )
    a.add_argument("run", help=f"{RUN_HELP} with the series time and vertical_strain")
    a.add_argument("out", help="JSON to write, keys paper, loglog and free")
    a.add_argument(
        "--skip",
        type=float,
        default=0.2,
        help="paper and loglog window: the records after the first SKIP of the run (0.2)",
    )
    a.add_argument(
        "--late",
        type=float,
        default=0.5,
        help="free fit window: t >= (1 - LATE)·t_max, the late part of the time span (0.5)",
    )
    a.add_argument("--figure", help="also draw the three laws and the normalised quantities (PNG)")
    a.set_defaults(func=cmd_andrade)

    r = sub.add_parser("reproduction", help="the paper's claims against the gathered campaigns")
    r.add_argument("results", help="results folder of a campaign set (e.g. results/)")
    r.add_argument("--out", help="Markdown document to write (default: standard output)")
    r.add_argument(
        "--claims",
        default=str(reproduction.CLAIMS),
        help="the claims file (default: analysis/claims.yaml)",
    )
    r.add_argument(
        "--profile",
        help="the profile the document names (default: the profiles "
        "of the run sheets under RESULTS)",
    )
    r.add_argument("--html", help="also an HTML page of the claim table (for the report)")
    r.add_argument(
        "--figures",
        help="write the figures, at most 900 px wide, to this folder and "
        "link those (e.g. docs/figures)",
    )
    r.add_argument("--json", help="also the rows as JSON (e.g. docs/reproduction.json)")
    r.add_argument(
        "--against",
        help="rows stored by --json (the paper profile's, "
        "docs/reproduction.json): shown beside these, with how many verdicts "
        "agree",
    )
    r.set_defaults(func=cmd_reproduction)
    return top


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, KeyError, OSError) as err:
        print(f"analysis: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
