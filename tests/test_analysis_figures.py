"""Every figure kind a campaign spec can name draws a PNG from a synthetic gathered file, and
the summary command writes its JSON and HTML with the conclusion."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr
from PIL import Image

from analysis.__main__ import FIGURES, main

SPECS = {
    "curves": {"variables": ["k0", "contacts_uu"], "by": ["grains"], "step": 0.05},
    "runs": {"variable": "k0", "by": ["grains"], "step": 0.05},
    "compare": {
        "variables": ["k0", "contacts_uu"],
        "by": ["grains"],
        "hue": "preparation",
        "dashed": {"column": "dissolve", "value": False},
        "step": 0.05,
    },
    "spread": {
        "variable": "k0",
        "parameter": "grains",
        "step": 0.05,
        "tolerance": 0.05,
        "by": ["preparation"],
    },
    "deviation": {
        "variable": "k0",
        "parameter": "grains",
        "tolerance": 0.05,
        "early": 0.2,
        "match": ["preparation"],
        "step": 0.05,
    },
    "quartiles": {"variables": ["overlap_error_gg"], "x": "n_vertices", "hue": "overlap_true"},
    "noise": {"variables": ["kinetic_energy"], "x": "n_vertices", "log": True, "by": ["grains"]},
    "trace": {"variables": ["kinetic_energy"], "x": "dem_time", "hue": "n_vertices"},
}


@pytest.fixture(scope="module")
def gathered(tmp_path_factory):
    """4 runs × 20 iterations holding both dissolution and discretisation series."""
    rng = np.random.default_rng(0)
    it = np.arange(20)
    frac = np.tile(np.linspace(0.0, 0.4, 20), (4, 1))
    n = np.tile(np.repeat([20.0, 40.0], 10), (4, 1))
    ds = xr.Dataset(
        {
            "dissolved_fraction": (("run", "iteration"), frac, {"long_name": "dissolved"}),
            "k0": (
                ("run", "iteration"),
                0.8 - frac + 0.02 * rng.standard_normal((4, 20)),
                {"long_name": "k0", "units": "1"},
            ),
            "contacts_uu": (("run", "iteration"), 100.0 - 10 * frac),
            "n_vertices": (("run", "iteration"), n),
            "overlap_true": (("run", "iteration"), np.full((4, 20), 0.1)),
            "overlap_error_gg_q1": (("run", "iteration"), -2.0 / n**2 * 40),
            "overlap_error_gg_median": (("run", "iteration"), -1.0 / n**2 * 40),
            "overlap_error_gg_q3": (("run", "iteration"), -0.5 / n**2 * 40),
            "kinetic_energy": (("run", "iteration"), np.exp(-it / 5.0)[None, :] / n),
            "dem_time": (("run", "iteration"), np.tile(np.tile(np.arange(10.0), 2), (4, 1))),
        },
        coords={
            "run": np.arange(4),
            "iteration": it,
            "grains": ("run", [50, 50, 100, 100]),
            "preparation": ("run", ["a", "b", "a", "b"]),
            "dissolve": ("run", [True, False, True, False]),
        },
    )
    path = tmp_path_factory.mktemp("g") / "gathered.nc"
    ds.to_netcdf(path)
    return path


# inches of each kind's figure for SPECS on the gathered file (2 variables or 2 groups of
# grains where a kind has a panel or column each; a figure legend below adds 0.22 a row of
# entries or title and 0.1), written at 120 dpi and truncated to whole pixels
INCHES = {
    "curves": (2 * 4.2, 3.4 + 0.22 * 2 + 0.1),
    "runs": (2 * 3.6, 3.0),
    "compare": (2 * 4.4, 2 * 3.0 + 0.22 + 0.1),
    "spread": (5.5, 4),
    "deviation": (5.0, 3.8),
    "quartiles": (5, 4),
    "noise": (5, 4),
    "trace": (4.2, 3.4),
}


@pytest.mark.parametrize("kind", sorted(FIGURES))
def test_every_figure_kind_draws_its_panels(kind, gathered, tmp_path):
    out = tmp_path / f"{kind}.png"
    assert main(["figure", json.dumps({"kind": kind, **SPECS[kind]}), str(gathered), str(out)]) == 0
    with Image.open(out) as png:
        assert png.format == "PNG"
        assert png.size == tuple(int(120 * x + 1e-6) for x in INCHES[kind])


def test_unknown_kind_is_a_clear_error(gathered, tmp_path, capsys):
    assert main(["figure", '{"kind": "pie"}', str(gathered), str(tmp_path / "x.png")]) == 2
    assert "unknown figure kind 'pie'" in capsys.readouterr().err


def test_summary_writes_json_and_html(gathered, tmp_path):
    """The noise of 1/n·e^(−i/5) over the late half: smaller for n = 40 than for n = 20."""
    spec = {
        "kind": "convergence",
        "x": "n_vertices",
        "noise": ["kinetic_energy"],
        "tolerance": 0.05,
    }
    out_json, out_html = tmp_path / "s.json", tmp_path / "s.html"
    assert main(["summary", json.dumps(spec), str(gathered), str(out_json), str(out_html)]) == 0
    result = json.loads(out_json.read_text())
    iqr = result["noise"]["kinetic_energy"]["iqr_mean"]
    assert iqr[1] < iqr[0]
    assert result["conclusion"] in out_html.read_text()
    spec["by"] = ["grains"]  # one table per grain count, same curves (2 runs each)
    assert main(["summary", json.dumps(spec), str(gathered), str(out_json), str(out_html)]) == 0
    groups = json.loads(out_json.read_text())["noise"]["kinetic_energy"]
    assert sorted(groups) == ["grains=100", "grains=50"]
    assert [g["runs"] for g in groups.values()] == [2, 2]
    assert groups["grains=50"]["iqr_mean"] == pytest.approx(iqr, rel=1e-12)


def test_table_summary_writes_html_tables(gathered, tmp_path):
    """kind table: one HTML table of k0 at the axis values per group, one of the paired
    differences to the dissolve = false runs (n per cell; — where no run reached)."""
    spec = {
        "kind": "table",
        "variable": "k0",
        "axis": "dissolved_fraction",
        "at": [0.0, 0.9],
        "by": ["grains", "dissolve"],
        "difference": {"column": "dissolve", "reference": False, "match": ["grains"]},
    }
    out_json, out_html = tmp_path / "t.json", tmp_path / "t.html"
    assert main(["summary", json.dumps(spec), str(gathered), str(out_json), str(out_html)]) == 0
    result = json.loads(out_json.read_text())
    page = out_html.read_text()
    assert page.count("<table") == 2 and "(n = 1)" in page and "<td>—</td>" in page
    assert {r["n"] for r in result["rows"] if r["dissolved_fraction"] == 0.9} == {0}
    assert len(result["difference"]["rows"]) == 4  # 2 grain counts × 2 axis values


def test_curves_say_how_many_runs_each_line_rests_on_and_what_the_band_is(
    gathered, tmp_path, monkeypatch
):
    from analysis import figures

    seen, save = {}, figures._save

    def keep(fig, out, **kw):
        seen["texts"] = [t.get_text() for legend in fig.legends for t in legend.get_texts()]
        seen["title"] = fig.legends[0].get_title().get_text()
        return save(fig, out, **kw)

    monkeypatch.setattr(figures, "_save", keep)
    spec = json.dumps({"kind": "curves", **SPECS["curves"]})
    assert main(["figure", spec, str(gathered), str(tmp_path / "c.png")]) == 0
    assert seen["texts"] == ["grains=50 (2 runs)", "grains=100 (2 runs)"]
    assert "Q1–Q3" in seen["title"]


def test_compare_titles_give_each_columns_run_counts(tmp_path, monkeypatch):
    """The legend is the figure's, so the run counts go in the column titles: 10 seeds in one
    group and 5 in another may not read as one count."""
    from analysis import figures

    frac = np.tile(np.linspace(0.0, 0.4, 5), (7, 1))
    ds = xr.Dataset(
        {
            "dissolved_fraction": (("run", "iteration"), frac),
            "k0": (("run", "iteration"), 0.8 - frac, {"units": "1"}),
        },
        coords={
            "run": np.arange(7),
            "iteration": np.arange(5),
            "shape": ("run", ["disk"] * 4 + ["square"] * 3),
            "kind": ("run", ["p", "q", "p", "q", "p", "p", "q"]),
        },
    )
    path = tmp_path / "gathered.nc"
    ds.to_netcdf(path)
    seen, save = {}, figures._save

    def keep(fig, out, **kw):
        seen["titles"] = [ax.get_title() for ax in fig.axes if ax.get_title()]
        seen["legend"] = [t.get_text() for legend in fig.legends for t in legend.get_texts()]
        return save(fig, out, **kw)

    monkeypatch.setattr(figures, "_save", keep)
    spec = {"kind": "compare", "variables": ["k0"], "by": ["shape"], "hue": "kind", "step": 0.1}
    assert main(["figure", json.dumps(spec), str(path), str(tmp_path / "c.png")]) == 0
    assert seen["titles"] == [
        "shape=disk\n(2 runs each)",
        "shape=square\n(kind=p: 2 runs, kind=q: 1 run)",
    ]
    assert seen["legend"] == ["kind=p", "kind=q"]


def test_every_argument_of_every_command_has_help():
    import argparse

    from analysis.__main__ import parser

    commands = next(a for a in parser()._actions if isinstance(a, argparse._SubParsersAction))
    for name, command in commands.choices.items():
        for action in command._actions:
            assert action.help, f"{name} {action.dest}"


@pytest.mark.parametrize("snapshot", ["3", "-4", "100"])
def test_a_snapshot_the_run_does_not_hold_is_refused(snapshot, tmp_path, capsys):
    """Three snapshots: 0 to 2 or -3 to -1; another number draws nothing and says so."""
    run = tmp_path / "run.nc"
    xr.Dataset({"contact_count": ("snapshot", [0, 0, 0])}).to_netcdf(run)
    out = tmp_path / "c.png"
    assert main(["configuration", str(run), str(out), "--snapshot", snapshot]) == 2
    assert capsys.readouterr().err == (
        f"analysis: error: no snapshot {snapshot}: the run holds 3 snapshots (0 to 2, or -3 "
        "to -1 from the end)\n"
    )
    assert not out.exists()


def test_a_run_the_gathered_file_does_not_hold_is_refused(gathered, tmp_path, capsys):
    spec = json.dumps({"kind": "trace", **SPECS["trace"], "run": 4})
    assert main(["figure", spec, str(gathered), str(tmp_path / "t.png")]) == 2
    assert "no run 4: the gathered file holds 4 runs" in capsys.readouterr().err


def test_axis_symbols_put_every_subscript_in_mathtext():
    """A plain "ε_v" shows its underscore: every subscript of the short labels lies between
    $ signs, and matplotlib parses each label."""
    import re

    from matplotlib.mathtext import MathTextParser

    from analysis.figures import SYMBOLS

    parser = MathTextParser("agg")
    for name, text in SYMBOLS.items():
        assert "_" not in re.sub(r"\$[^$]*\$", "", text), name
        for math in re.findall(r"\$[^$]*\$", text):
            parser.parse(math)
