"""The reproduction document: claims judged on synthetic campaigns with known answers, a
verdict that follows the data of every rule family, and no verdict written in the module."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from analysis import reproduction, stats

F = np.linspace(0.0, 0.6, 61)


def _acid(k0_fall=(0.1, 0.3), square_strain=1.0, seeds=4) -> xr.Dataset:
    """seeds × (disk, square) × (5 %, 15 %), frictionless: k0 falls linearly by k0_fall at
    5 % and 15 %, plus a seed offset; the 15 % disks lose 5 ud contacts per % up to 15 %
    then 1 per %, the squares 1.5 per %; the strain is fraction·F (squares × square_strain)."""
    runs, coords = [], {"shape": [], "fraction": [], "seed": []}
    for shape in ("disk", "square"):
        for fraction in (0.05, 0.15):
            for seed in range(seeds):
                pct = 100 * F
                ud = (
                    200 - np.where(pct <= 15, 5 * pct, 75 + (pct - 15))
                    if shape == "disk"
                    else 200 - 1.5 * pct
                )
                fall = k0_fall[0] if fraction == 0.05 else k0_fall[1]
                runs.append(
                    {
                        "dissolved_fraction": F,
                        "k0": 0.9 - fall * F / 0.6 + 0.003 * seed * F,
                        "vertical_strain": fraction
                        * F
                        * (square_strain if shape == "square" else 1)
                        + 1e-4 * seed * F,
                        "compacity": 0.8 - fraction * F,
                        "contacts_ud": ud + seed,
                        "contacts_uu": 300 - 10 * F + seed,
                        "dissolvable_left": np.full(F.size, 58.0 if shape == "disk" else 83.0),
                        "dem_steps": np.full(F.size, 1000.0 if shape == "disk" else 1500.0) + seed,
                    }
                )
                for k, v in (("shape", shape), ("fraction", fraction), ("seed", seed)):
                    coords[k].append(v)
    data = {k: (("run", "iteration"), np.array([r[k] for r in runs])) for k in runs[0]}
    return xr.Dataset(data, coords={k: ("run", v) for k, v in coords.items()})


def _multigrain(loss=0.0, runs=3) -> xr.Dataset:
    """Runs whose sphericities fall, whose strain grows as t^(1/3) and whose grains + solute
    lose ``loss`` of their mass linearly over time."""
    t = np.linspace(0.0, 1000.0, 201)
    data = {}
    for r in range(runs):
        row = {
            "time": t,
            "vertical_strain": 1e-3 * (1 + 0.01 * r) * t ** (1 / 3),
            "mass_total": 1.0 - loss * t / t[-1],
            "eta_integral": 1.0 - 0.1 * t / t[-1],
            "solute_integral": 0.1 * t / t[-1],
        }
        for name in ("area", "diameter", "circle_ratio", "perimeter", "width_length"):
            row[f"mean_sphericity_{name}"] = 0.95 - 0.01 * (1 + 0.1 * r) * t / t[-1]
        for k, v in row.items():
            data.setdefault(k, []).append(v)
    return xr.Dataset(
        {k: (("run", "iteration"), np.array(v)) for k, v in data.items()},
        coords={"seed": ("run", list(range(runs)))},
    )


def _rows(claim_id: str, **data) -> list[reproduction.Row]:
    doc = reproduction.load_claims()
    doc = {**doc, "claims": [c for c in doc["claims"] if c["id"] == claim_id]}
    assert doc["claims"], claim_id
    return reproduction.evaluate(doc, reproduction.Results(data=data))


def _verdicts(claim_id: str, **data) -> list[str]:
    return [r.verdict for r in _rows(claim_id, **data)]


def test_the_claims_file_is_complete_and_every_claim_has_its_rule_and_margin():
    doc = reproduction.load_claims()
    ids = [c["id"] for c in doc["claims"]]
    assert len(ids) == len(set(ids))
    assert sum(not c["where"].startswith("pfdem") for c in doc["claims"]) == 123  # the paper's
    for claim in doc["claims"]:
        assert {
            "where",
            "paper",
            "kind",
            "campaign",
            "runs",
            "rule",
            "margin",
            "margin_reason",
        } <= set(claim), claim["id"]
        assert claim["rule"] in (
            "number",
            "ordering",
            "likeness",
            "parameter-check",
            "set-up check",
        ), claim["id"]
        name = (claim.get("compute") or {}).get("name")
        assert name is None or name in reproduction.STATISTICS, claim["id"]
    andrade = next(c for c in doc["claims"] if c["id"] == "ps2.andrade")
    assert andrade["margin"] < 2 / 5 - 1 / 3  # 2/5 stays outside the margin of 1/3


def test_a_claim_no_campaign_runs_is_not_run_and_missing_campaigns_too():
    assert _verdicts("ps2.lu_limits") == [stats.NOT_RUN]
    assert set(_verdicts("acid.k0_order_shape.15")) == {stats.NOT_RUN}


def test_ordering_flips_with_the_order_of_the_groups():
    """k0 falls by 0.3 at 15 % against 0.1 at 5 %: ordered at 15 % and 60 %; swapping the
    falls reverses it."""
    rows = _rows("acid.k0_order_fraction.disk", acid=_acid())
    by_at = {r.at: r.verdict for r in rows if r.source == "acid"}
    assert by_at["0.15"] == by_at["0.6"] == stats.REPRODUCED
    swapped = _rows("acid.k0_order_fraction.disk", acid=_acid(k0_fall=(0.3, 0.1)))
    assert {r.verdict for r in swapped if r.source == "acid" and r.at != "0"} == {stats.DIFFERS}


def test_likeness_flips_when_squares_compact_less():
    """Equal strains are equivalent within 10 %; squares compacting 30 % less are different."""
    alike = [r for r in _rows("acid.strain_shape_alike.15", acid=_acid()) if r.at == "0.6"]
    assert [r.verdict for r in alike] == [stats.EQUIVALENT]
    apart = [
        r
        for r in _rows("acid.strain_shape_alike.15", acid=_acid(square_strain=0.7))
        if r.at == "0.6"
    ]
    assert [r.verdict for r in apart] == [stats.DIFFERENT]


def test_numbers_flip_when_the_slope_moves():
    """The disks' ud contacts lose 5 per % to 15 %: reproduced; with 8 per % it differs."""
    assert _verdicts("acid.ud_disk_early", acid=_acid())[0] == stats.REPRODUCED
    steep = _acid()
    disks = (steep["shape"] == "disk").values[:, None]
    pct = 100 * steep["dissolved_fraction"]
    steep["contacts_ud"] = steep["contacts_ud"] - xr.where(disks & (pct <= 15), 3 * pct, 0)
    assert _verdicts("acid.ud_disk_early", acid=steep)[0] == stats.DIFFERS


def test_the_mass_row_turns_with_a_one_percent_loss():
    assert _verdicts("F.move_out_conserves", pressure_solution_multigrain=_multigrain()) == [
        stats.REPRODUCED
    ]
    lost = _multigrain(loss=0.01)
    assert _verdicts("F.move_out_conserves", pressure_solution_multigrain=lost) == [stats.DIFFERS]
    assert _verdicts("psm.mass_loss", pressure_solution_multigrain=lost) == [stats.REPRODUCED]


def test_the_exponent_row_moves_with_the_exponent():
    """Strain ∝ t^(1/3) gives 1/3 over the last decade; t^(2/5) is outside the margin."""
    assert _verdicts("psm.andrade", pressure_solution_multigrain=_multigrain()) == [
        stats.REPRODUCED
    ]
    faster = _multigrain()
    faster["vertical_strain"] = faster["vertical_strain"] ** (6 / 5)  # t^(2/5)
    assert _verdicts("psm.andrade", pressure_solution_multigrain=faster) == [stats.DIFFERS]


def test_one_run_s_exponent_has_its_hac_interval():
    """With one run, the exponent's interval is its slope's HAC interval: it holds 1/3 for a
    noisy t^(1/3) and not 2/5, and an exact t^(2/5) differs."""
    one = _multigrain(runs=1)
    noise = np.random.default_rng(3).normal(0.0, 0.01, one.sizes["iteration"])
    one["vertical_strain"] = one["vertical_strain"] * np.exp(noise)
    (row,) = _rows("psm.andrade", pressure_solution_multigrain=one)
    assert row.verdict == stats.REPRODUCED and row.n == "1" and "HAC" in row.at
    low, high = (float(v) for v in row.value.split("[")[1].rstrip("]").split(", "))
    assert low < 1 / 3 < high < 2 / 5
    one["vertical_strain"] = one["vertical_strain"] ** (6 / 5)
    assert _verdicts("psm.andrade", pressure_solution_multigrain=one) == [stats.DIFFERS]


def test_set_up_and_parameter_checks_follow_the_runs():
    assert set(_verdicts("acid.dissolvable_counts", acid=_acid())) == {stats.AGREES}
    more = _acid()
    more["dissolvable_left"] = more["dissolvable_left"] + 3
    assert set(_verdicts("acid.dissolvable_counts", acid=more)) == {stats.DEPARTS}
    doc = reproduction.load_claims()
    doc = {**doc, "claims": [c for c in doc["claims"] if c["id"] == "table1.friction_gg"]}
    for value, verdict in ((0.5, stats.AGREES), (0.3, stats.DEPARTS)):
        results = reproduction.Results(
            data={"acid": _acid()}, attrs={"acid": {"dem_friction_grain_grain": value}}
        )
        assert [r.verdict for r in reproduction.evaluate(doc, results)] == [verdict]


def test_the_module_writes_no_verdict_and_no_cause():
    """No string literal of analysis/reproduction.py is a verdict word of the rules, and no
    cause sentence is written there: verdicts come from analysis.stats, causes from claims."""
    words = {v for k, v in vars(stats).items() if k.isupper() and isinstance(v, str)}
    tree = ast.parse(Path(reproduction.__file__).read_text())
    literals = [
        n.value for n in ast.walk(tree) if isinstance(n, ast.Constant) and isinstance(n.value, str)
    ]
    assert not [s for s in literals if s.strip().lower() in words]
    for phrase in (
        "not the dissolution",
        "a shape effect",
        "the preparation:",
        "attributes its loss",
    ):
        assert not [s for s in literals if phrase in s], phrase


def test_the_document_names_its_source_and_counts_its_verdicts():
    doc = reproduction.load_claims()
    acid = _acid(square_strain=0.7)
    acid.attrs["platforms"] = "cpu A\ncpu B"  # runs from two machines
    results = reproduction.Results(data={"acid": acid})
    rows = reproduction.evaluate(doc, results)
    about = {"commit": "abc1234", "profile": "quick", "date": "2026-12-22"}
    text = reproduction.markdown(rows, doc, about, results)
    assert "pfdem commit `abc1234`" in text and "**quick** profile" in text
    assert "- cpu A (acid)\n- cpu B (acid)" in text
    assert "**Squares compact less than disks at 15 %**" in text
    assert "440 µm" in text and "200 grains" in text and "G*" in text
    total = sum(reproduction.counts(rows).values())
    own = sum(c["kind"] == "choice" for c in doc["claims"])
    assert total == len(rows) and f"holds {len(doc['claims']) - own} claims of the paper" in text
    alike = reproduction.Results(data={"acid": _acid()})
    assert not any(
        "compact less" in f for f in reproduction.findings(reproduction.evaluate(doc, alike), alike)
    )
    stored = reproduction.load_rows_text(reproduction.dump_rows(rows))
    assert stored == rows and reproduction.changed(rows, stored) == []


def _preparation(control_fall: float) -> xr.Dataset:
    """3 seeds × both preparations × dissolution runs and their controls (disk, 15 %): the
    dissolution runs' k0 falls by 0.2 over the schedule, the controls' by ``control_fall``."""
    runs, coords = [], {k: [] for k in ("shape", "fraction", "preparation", "dissolve", "seed")}
    for prep in ("frictionless", "frictional"):
        for dissolve in (True, False):
            for seed in range(3):
                fall = 0.2 if dissolve else control_fall
                runs.append(
                    {
                        "scheduled_fraction": F,
                        "dissolved_fraction": F if dissolve else 0 * F,
                        "k0": 0.9 - fall * F / 0.6 + 0.01 * seed * F,
                    }
                )
                for k, v in zip(coords, ("disk", 0.15, prep, dissolve, seed), strict=True):
                    coords[k].append(v)
    data = {k: (("run", "iteration"), np.array([r[k] for r in runs])) for k in runs[0]}
    return xr.Dataset(data, coords={k: ("run", v) for k, v in coords.items()})


def test_a_cause_turns_when_its_control_does_what_the_runs_do():
    """Dissolution drops k0 against flat controls: the cause holds; controls that drop as
    much leave nothing to dissolution."""
    assert set(_verdicts("acid.k0_cause_dissolution", preparation=_preparation(0.0))) == {
        stats.REPRODUCED
    }
    assert set(_verdicts("acid.k0_cause_dissolution", preparation=_preparation(0.2))) == {
        stats.NOT_SEPARATED
    }


def _rev(power: float) -> xr.Dataset:
    """10 samples per N of 50–700 grains and per rotation, whose k0 spreads as N^power around
    0.55 (rotation blocked) and 0.72 (free), the spread of every other N 10 % above or below
    the law (the REV campaign's means on the paper profile)."""
    z = np.linspace(-1.0, 1.0, 10)
    values = [
        (k, n, s, rotation)
        for rotation in ("blocked", "free")
        for k, n in enumerate((50, 100, 200, 300, 400, 500, 700))
        for s in range(10)
    ]
    centre = {"blocked": 0.55, "free": 0.72}
    k0 = np.array(
        [centre[r] + z[s] * n**power * (1.1 if k % 2 else 0.9) + 0 * F for k, n, s, r in values]
    )
    return xr.Dataset(
        {
            "k0": (("run", "iteration"), k0),
            "dissolved_fraction": (("run", "iteration"), np.tile(F, (len(values), 1))),
        },
        coords={
            "grains": ("run", [n for _, n, _, _ in values]),
            "seed": ("run", [s for _, _, s, _ in values]),
            "rotation": ("run", [r for *_, r in values]),
        },
    )


def test_the_rev_finding_needs_a_spread_falling_as_one_over_root_n_in_each_rotation():
    """Spread ∝ N^−1/2 (±10 %) in each rotation: no knee, with the N that reaches 0.02 on
    each fit; a spread that does not fall shows no such finding. The two rotations' means
    0.17 apart do not enter: one spread over both would barely fall with N."""
    falling = reproduction.Results(data={"rev": _rev(-0.5)})
    slopes = reproduction._rev_slopes(falling)
    assert [s["group"] for s in slopes] == ["rotation=blocked", "rotation=free"]
    for slope in slopes:
        assert slope["low"] < -0.5 < slope["high"] and -1 < slope["low"] and slope["high"] < 0
        # the quartiles of the 10 z values are ∓1/2: spread N^−1/2, 0.02 at N = 2500
        assert slope["needed"] == pytest.approx(0.02**-2, rel=0.1)
    text = " ".join(reproduction.findings([], falling))
    assert "The REV has no knee" in text and "(rotation=free)" in text
    assert not reproduction.findings([], reproduction.Results(data={"rev": _rev(0.0)}))
    pooled = _rev(-0.5).drop_vars("rotation")
    (one,) = reproduction._rev_slopes(reproduction.Results(data={"rev": pooled}))
    assert one["low"] > -0.1, one  # pooled, the 0.17 gap dominates every N's spread


def test_the_exponent_needs_a_run_spanning_the_decade():
    """Records from t = 200 s to 1000 s span less than a decade: the exponent is not read."""
    short = _multigrain().isel(iteration=slice(40, None))
    assert _verdicts("psm.andrade", pressure_solution_multigrain=short) == [stats.NOT_RUN]


def test_run_parameters_are_found_in_a_results_folder_moved_elsewhere(tmp_path):
    run = tmp_path / "elsewhere" / "acid" / "runs" / "seed~0" / "run.nc"
    run.parent.mkdir(parents=True)
    xr.Dataset(attrs={"case_params_sample_grains": 300}).to_netcdf(run)
    gathered = xr.Dataset({"path": ("run", ["results/acid/runs/seed~0/run.nc"])})
    found = reproduction.Results(tmp_path / "elsewhere", data={"acid": gathered})
    assert found.parameters("acid") == {"case_params_sample_grains": 300}


def _undissolvable(offset: float, seeds: int = 6) -> xr.Dataset:
    """The acid runs of :func:`_acid` as polygons, and as disks whose k0 is ``offset`` higher
    on the same seeds; the seeds' k0 differ by 0.05 (ten times the k0 margin's half)."""
    base = _acid(seeds=seeds).assign_coords(preparation=("run", ["frictionless"] * 4 * seeds))
    base["k0"] = base["k0"] + 0.05 * base["seed"]
    parts = []
    for shape, shift in (("polygon", 0.0), ("disk", offset)):
        part = base.assign_coords(undissolvable=("run", [shape] * base.sizes["run"]))
        part["k0"] = part["k0"] + shift * part["dissolved_fraction"] / 0.6
        parts.append(part)
    return xr.concat(parts, "run")


def test_the_exact_disk_choice_pairs_seeds_and_turns_with_the_offset():
    claim = "choice.exact_disks.k0"
    rows = _rows(claim, undissolvable=_undissolvable(0.0))
    # the seeds' spread (0.05 per seed) hides no offset once the same seeds are paired
    assert len(rows) == 4 * 3 and {r.verdict for r in rows} == {stats.EQUIVALENT}
    rows = _rows(claim, undissolvable=_undissolvable(0.06))
    at15 = [r.verdict for r in rows if r.at.endswith("0.15")]
    assert at15 == [stats.EQUIVALENT] * 4  # 0.015 at 15 %, inside the margin of 0.02
    for x in ("0.3", "0.6"):  # 0.03 and 0.06, beyond the margin
        assert [r.verdict for r in rows if r.at.endswith(x)] == [stats.DIFFERENT] * 4


def test_the_figures_are_the_campaigns_with_a_paper_counterpart_that_exist(tmp_path):
    """A campaign figure or first-run picture stands for a paper figure when its campaign
    says which; only the files that exist are shown."""
    for part in ("figures/strain.png", "pictures/andrade.png", "pictures/configuration.png"):
        (tmp_path / "pressure_solution" / part).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / "pressure_solution" / part).touch()
    (tmp_path / "pressure_solution_multigrain" / "pictures").mkdir(parents=True)
    (tmp_path / "pressure_solution_multigrain" / "pictures" / "configuration.png").touch()
    shown = {f.key: f.paper_figure for f in reproduction.figures(tmp_path)}
    assert shown == {
        "pressure_solution/strain": "Figs. 15, 17 and 18",
        "pressure_solution/andrade": "Figs. 15 and 18",
        "pressure_solution/configuration": "Fig. 14",
        "pressure_solution_multigrain/configuration": "Fig. 19",
    }
