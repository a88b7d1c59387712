"""The reproduction table: rows computed from synthetic campaigns with known answers."""

from __future__ import annotations

import numpy as np
import xarray as xr

from analysis import reproduction

F = np.linspace(0.0, 0.6, 61)


def _acid() -> xr.Dataset:
    """3 seeds × (disk, square) × (5 %, 15 %): ud contacts of the 15 % disks lose 5 per % up
    to 15 % then 1 per %, the squares' 1.5 per % throughout; k0 falls by 0.1 at 5 % and by
    0.3 at 15 %; the strain depends on the fraction only."""
    runs, coords = [], {"shape": [], "fraction": [], "seed": []}
    for shape in ("disk", "square"):
        for fraction in (0.05, 0.15):
            for seed in range(3):
                pct = 100 * F
                if shape == "disk":
                    ud = 200 - np.where(pct <= 15, 5 * pct, 75 + (pct - 15))
                else:
                    ud = 200 - 1.5 * pct
                runs.append({
                    "dissolved_fraction": F,
                    "k0": 0.9 - (0.1 if fraction == 0.05 else 0.3) * F / 0.6 + 0.001 * seed,
                    "vertical_strain": fraction * F + 1e-4 * seed,
                    "contacts_ud": ud + seed, "contacts_uu": 300 - 10 * F,
                    "dissolvable_left": np.full(F.size, 58 if shape == "disk" else 83),
                })  # fmt: skip
                for k, v in (("shape", shape), ("fraction", fraction), ("seed", seed)):
                    coords[k].append(v)
    data = {k: (("run", "iteration"), np.array([r[k] for r in runs])) for k in runs[0]}
    return xr.Dataset(data, coords={k: ("run", v) for k, v in coords.items()})


def test_acid_rows_find_the_paper_slopes_and_orders():
    rows = {r.claim: r for r in reproduction.acid(_acid())}
    disks = rows["ud contacts lost per % dissolved (disks, 15 %)"]
    assert disks.verdict == "reproduced" and "0–15 %: 5 " in disks.pfdem
    assert rows["ud contacts lost per % dissolved (squares, 15 %)"].verdict == "reproduced"
    assert rows["k0 falls more when more of the surface dissolves (disks)"].verdict == "reproduced"
    assert rows["the strain depends on the dissolvable fraction only (15 %)"].verdict == "reproduced"
    assert rows["dissolvable grains at 15 % of 300 grains"].verdict == "reproduced"


def test_a_missing_campaign_is_a_not_run_row_and_differences_name_their_cause(tmp_path):
    rows = reproduction.report(tmp_path)
    assert {r.verdict for r in rows} == {"not run"}
    table = reproduction.markdown([reproduction.Row("x", "a | b", "1", "2", "differs", "")])
    assert "a \\| b" in table and "not yet established by a run" in table


def test_the_discretisation_row_finds_the_falling_noise_and_names_the_smoothing():
    summary = {"noise": {"k0": {
        "contact_smoothing=0.0, overlap_smoothing=0.0": {
            "n_vertices": [20, 40, 60], "iqr_mean": [0.013, 0.005, 0.0035], "runs": 3},
        "contact_smoothing=0.0005, overlap_smoothing=0.25": {
            "n_vertices": [20, 40, 60], "iqr_mean": [0.0011, 0.0005, 0.0012], "runs": 3},
    }}}  # fmt: skip
    plain, smoothed = reproduction.discretisation(summary)
    assert plain.verdict == "reproduced" and smoothed.verdict == "differs"
    assert "0.0011 at 20 vertices, against 0.013 without" in smoothed.cause


def test_figures_come_with_the_paper_captions_and_a_stored_table_is_compared(tmp_path):
    """The acid rows name the acid figures; each is found under the results with pfdem's and
    the paper's captions (from the campaign definition), linked from the Markdown, embedded in
    the HTML; against a stored table the verdicts that differ are named."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = reproduction.acid(_acid())
    assert {r.figure for r in rows} == {"acid/k0", "acid/contacts", ""}
    for name in ("k0", "contacts"):
        (tmp_path / "acid" / "figures").mkdir(parents=True, exist_ok=True)
        plt.figure(figsize=(4, 3)).savefig(tmp_path / "acid" / "figures" / f"{name}.png", dpi=100)
    figs = reproduction.figures(rows, tmp_path)
    assert [f.key for f in figs] == ["acid/k0", "acid/contacts"]
    assert figs[0].paper_figure == "Fig. 11" and figs[0].paper_caption.startswith("Mean evolution")
    assert "k0 falls more when more of the surface dissolves (disks)" in figs[0].claims
    small = reproduction.write_small(figs, tmp_path / "docs" / "figures", width=200)
    assert matplotlib.image.imread(small[0].path).shape[1] == 200
    stored = reproduction.load_rows_text(reproduction.dump_rows(
        [reproduction.replace(r, verdict="differs") if "squares" in r.claim else r for r in rows]))
    text = reproduction.markdown(rows, small, tmp_path / "docs", stored)
    assert "](figures/acid_k0.png)" in text and "**The paper, Fig. 11:** Mean evolution" in text
    assert text.startswith(f"This table gives the stored paper profile's verdict on {len(rows) - 2}")
    assert "(reproduced here, differs there)" in text
    page = reproduction.html(rows, "t", figs, stored)
    assert page.count("data:image/png;base64,") == 2


def test_an_ordering_is_judged_on_the_interval_of_the_difference():
    """Groups whose own 95 % intervals overlap can still be ordered: 10 values each, means 0
    and 1, standard deviations 1 (own half-widths 0.72, Welch difference interval ±0.94)."""
    from analysis.stats import difference_interval, mean_interval

    base = np.linspace(-1.0, 1.0, 10)
    a, b = base / base.std(ddof=1), 1.0 + base / base.std(ddof=1)
    assert mean_interval(a)["high"] > mean_interval(b)["low"]  # the own intervals overlap
    difference = difference_interval(a, b)
    assert abs(difference["mean"] - 1.0) < 1e-12 and 0.0 < difference["low"] < 0.1
    assert reproduction._order_verdict(difference) == "reproduced"
    assert reproduction._order_verdict(difference_interval(b, a)) == "differs"
    assert reproduction._order_verdict(difference_interval(a, a + 0.1)) == "not separated"


def test_a_strain_difference_by_shape_is_traced_through_both_preparations():
    """Squares compacting 20 % less than disks in the acid runs and after both preparations:
    the row differs and its cause gives the difference after each preparation."""
    acid = _acid()
    squares = (acid["shape"] == "square").values[:, None]
    acid["vertical_strain"] = acid["vertical_strain"] * np.where(squares, 0.8, 1.0)
    prepared = xr.concat([acid.assign_coords(preparation=("run", [p] * acid.sizes["run"]),
                                             dissolve=("run", [True] * acid.sizes["run"]))
                          for p in ("frictionless", "frictional")], dim="run")  # fmt: skip
    row = next(r for r in reproduction.acid(acid) if r.claim.endswith("only (15 %)"))
    assert row.verdict == "differs"
    cause = reproduction.strain_by_preparation(prepared, acid, 0.15)
    assert "frictionless: -0.018" in cause and "frictional: -0.018" in cause
