"""Campaign statistics on synthetic runs with known answers (spread, bias, REV/RTS choice,
noise, series tables) and the summaries built on them."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from scipy import stats as scipy_stats

from analysis import stats, summary

AXIS = np.linspace(0.0, 0.6, 31)


def _on_axis(curves: dict) -> xr.Dataset:
    """A dataset on the common axis: ``curves`` maps a parameter value to (R, X) run curves."""
    params, rows = [], []
    for p, block in curves.items():
        params += [p] * len(block)
        rows += list(block)
    ds = xr.Dataset(
        {"k0": (("run", "dissolved_fraction"), np.array(rows))},
        coords={"dissolved_fraction": AXIS, "grains": ("run", params)},
    )
    return ds


def _seeds(level: float, width: float, runs: int = 4) -> np.ndarray:
    """Runs level + s·width/(runs-1)·k (k = 0..runs-1): Q3 − Q1 = width/2 exactly (linear
    quantiles of equally spaced values)."""
    offsets = np.arange(runs) * width / (runs - 1)
    return level - 0.5 * AXIS[None, :] + offsets[:, None]


def test_spread_is_half_the_range_of_equally_spaced_seeds():
    """Q3 − Q1 of 4 equally spaced values a, a+h, a+2h, a+3h is 1.5h, at every axis point."""
    ds = _on_axis({50: _seeds(0.9, 0.3), 200: _seeds(0.8, 0.06)})
    width = stats.spread(ds, "k0", "grains")
    np.testing.assert_allclose(width.sel(grains=50), 0.15, rtol=1e-12)
    np.testing.assert_allclose(width.sel(grains=200), 0.03, rtol=1e-12)
    assert width["grains"].values.tolist() == [50, 200]


def test_spread_ignores_the_end_where_a_run_stopped_early():
    """A run missing beyond x = 0.3 must not shrink the band there (points with fewer runs are
    left out of the mean over the axis)."""
    block = _seeds(0.9, 0.3)
    block[0, AXIS > 0.3] = np.nan
    width = stats.spread(_on_axis({50: block}), "k0", "grains")
    np.testing.assert_allclose(width.sel(grains=50), 0.15, rtol=1e-12)


def test_bias_is_the_mean_distance_between_mean_curves():
    """Mean curves shifted by a constant d are at bias |d|; the reference is at 0."""
    ds = _on_axis({50: _seeds(0.9, 0.1), 700: _seeds(0.8, 0.1)})
    dev = stats.bias(ds, "k0", "grains", 700)
    np.testing.assert_allclose(dev.sel(grains=50), 0.1, rtol=1e-12)
    assert dev.sel(grains=700) == 0.0
    with pytest.raises(ValueError, match="reference"):
        stats.bias(ds, "k0", "grains", 300)


def test_representative_grain_count_is_the_first_from_which_all_larger_pass():
    """Spreads 0.2, 0.04 (pass), 0.08 (fail), 0.03, 0.02 for N = 50..400: the REV is 300, the
    first N after the last failing one, not the isolated pass at 100."""
    widths = {50: 0.4, 100: 0.08, 200: 0.16, 300: 0.06, 400: 0.04}  # Q3 − Q1 = width / 2
    ds = _on_axis({n: _seeds(0.8, w) for n, w in widths.items()})
    out = stats.representative(ds, "k0", "grains", "larger", 0.05)
    assert out["representative"] == 300
    assert out["reference"] == 400
    np.testing.assert_allclose(out["spread"], [w / 2 for w in widths.values()], rtol=1e-12)
    assert out["within_tolerance"] == [False, True, False, True, True]


def test_representative_step_needs_the_mean_curve_of_the_finest_step():
    """Radius steps (smaller is better): equal small spreads, but the mean curve of step 0.02
    is shifted by 0.1 from the finest one, so the representative step is 0.01."""
    curves = {0.005: _seeds(0.8, 0.02), 0.01: _seeds(0.82, 0.02), 0.02: _seeds(0.9, 0.02)}
    ds = _on_axis(curves).rename(grains="radius_step")
    out = stats.representative(ds, "k0", "radius_step", "smaller", 0.05)
    assert out["representative"] == 0.01
    np.testing.assert_allclose(out["bias"], [0.0, 0.02, 0.1], rtol=1e-12)
    text = summary.representative(
        ds,
        {
            "variable": "k0",
            "parameter": "radius_step",
            "better": "smaller",
            "tolerance": 0.05,
            "paper": 0.005,
        },
    )
    assert text["agrees_with_paper"] is False
    assert "radius_step = 0.01 is representative" in text["conclusion"]


def test_representative_none_when_even_the_reference_is_too_noisy():
    ds = _on_axis({50: _seeds(0.8, 0.4), 100: _seeds(0.8, 0.2)})
    assert stats.representative(ds, "k0", "grains", "larger", 0.05)["representative"] is None
    with pytest.raises(ValueError, match="better"):
        stats.representative(ds, "k0", "grains", "up", 0.05)


def _loading_runs() -> xr.Dataset:
    """Two runs of two loadings (n = 20, 40) of 8 records each: the first half is a transient
    (100), the second half is level + [0, 1, 2, 3]·amplitude."""
    n = np.repeat([20.0, 40.0], 8)
    rows = []
    for level in (1.0, 2.0):
        y = []
        for amp in (1.0, 0.1):
            y += [100.0] * 4 + list(level + amp * np.arange(4))
        rows.append(y)
    return xr.Dataset(
        {
            "k0": (("run", "iteration"), np.array(rows)),
            "n_vertices": (("run", "iteration"), np.array([n, n])),
        },
        coords={"seed": ("run", [0, 1])},
    )


def test_noise_is_the_iqr_of_the_late_part_of_each_loading():
    """IQR of level + amp·[0, 1, 2, 3] is 1.5·amp and its median level + 1.5·amp; the transient
    first half is left out by late = 0.5."""
    g = _loading_runs()
    iqr = stats.noise(g, "k0", "n_vertices", late=0.5)
    np.testing.assert_allclose(iqr.values, [[1.5, 0.15], [1.5, 0.15]], rtol=1e-12)
    med = stats.noise(g, "k0", "n_vertices", late=0.5, statistic="median")
    np.testing.assert_allclose(med.values, [[2.5, 1.15], [3.5, 2.15]], rtol=1e-12)
    everything = stats.noise(g, "k0", "n_vertices", late=1.0)
    assert everything.values[0, 0] > 10  # the transient is in
    out = summary.convergence(g, {"x": "n_vertices", "noise": ["k0"], "tolerance": 0.05})
    np.testing.assert_allclose(out["noise"]["k0"]["iqr_mean"], [1.5, 0.15], rtol=1e-12)
    assert out["noise"]["k0"]["runs"] == 2


def test_series_table_and_convergence_threshold():
    """Quartiles recorded per (n, δ): mean over runs, and the smallest n from which
    max(|Q1|, |Q3|) stays within the tolerance (an early pass followed by a fail is ignored)."""
    n = np.array([10.0, 20.0, 30.0, 40.0])
    q1 = np.array([-0.3, -0.04, -0.06, -0.02])
    g = xr.Dataset(
        {
            "n_vertices": (("run", "iteration"), np.array([n, n])),
            "overlap_true": (("run", "iteration"), np.full((2, 4), 0.1)),
            "e_q1": (("run", "iteration"), np.array([q1, q1])),
            "e_median": (("run", "iteration"), np.array([q1, q1]) / 2),
            "e_q3": (("run", "iteration"), np.zeros((2, 4))),
        },
    )
    table = stats.series_table(g, ["e_q1"], "n_vertices", "overlap_true")
    np.testing.assert_allclose(table["e_q1"].sel(overlap_true=0.1), q1)
    out = summary.convergence(
        g, {"x": "n_vertices", "hue": "overlap_true", "quartiles": ["e"], "tolerance": 0.05}
    )
    assert out["quartiles"]["e"]["0.1"]["within_tolerance_from"] == 40.0
    out = summary.convergence(
        g, {"x": "n_vertices", "hue": "overlap_true", "quartiles": ["e"], "tolerance": 0.01}
    )
    assert out["quartiles"]["e"]["0.1"]["within_tolerance_from"] is None


def test_at_values_mean_student_interval_and_paired_differences():
    """k0 = level − slope·f per run, read at f = 0.1 and 0.3 (between records: linear
    interpolation), n, mean and the t interval mean ± t₀.₉₇₅,ₙ₋₁·s/√n per group; the paired
    differences run − control of the same seed; a value no run reached has n = 0."""
    f = np.linspace(0.0, 0.4, 5)  # 0, 0.1, ..., 0.4
    level = np.array([0.9, 1.0, 1.1, 0.9, 1.0, 1.1])
    slope = np.array([1.0, 1.0, 1.0, 0.0, 0.0, 0.0])  # runs 0–2 dissolve, 3–5 are controls
    ds = xr.Dataset(
        {
            "f": (("run", "iteration"), np.tile(f, (6, 1))),
            "k0": (("run", "iteration"), level[:, None] - slope[:, None] * f[None, :]),
        },
        coords={"dissolve": ("run", [True] * 3 + [False] * 3), "seed": ("run", [0, 1, 2] * 2)},
    )
    out = stats.at(
        ds,
        "k0",
        "f",
        [0.1, 0.3, 0.5],
        ["dissolve"],
        difference={"column": "dissolve", "reference": False, "match": ["seed"]},
    )
    rows = {(r["dissolve"], r["f"]): r for r in out["rows"]}
    half = 4.302652729911275 * 0.1 / np.sqrt(3)  # t(0.975, 2)·s/√3 with s = 0.1
    r = rows[(True, 0.3)]
    assert r["n"] == 3 and r["mean"] == pytest.approx(0.7, abs=1e-12)
    assert (r["low"], r["high"]) == pytest.approx((0.7 - half, 0.7 + half), abs=1e-9)
    assert rows[(False, 0.1)]["mean"] == pytest.approx(1.0, abs=1e-12)
    assert rows[(True, 0.5)]["n"] == 0
    diff = {d["f"]: d for d in out["difference"]["rows"]}
    assert diff[0.3]["n"] == 3 and diff[0.3]["mean"] == pytest.approx(-0.3, abs=1e-12)
    assert diff[0.3]["high"] - diff[0.3]["low"] == pytest.approx(0.0, abs=1e-9)


def test_bootstrap_interval_of_the_spread_covers_the_normal_iqr_and_shrinks_with_runs():
    """Runs level + σ·z (z standard normal, one per run): the spread over runs estimates the
    normal IQR 1.349σ; over 100 repeated campaigns of 40 runs its 95 % bootstrap interval
    covers it about 95 % of the time, and with 4 times the runs it is about half as wide."""
    rng = np.random.default_rng(1)
    sigma, truth = 0.05, 1.349 * 0.05

    def interval(n: int) -> dict:
        block = 0.8 + sigma * rng.standard_normal(n)[:, None] + 0.0 * AXIS[None, :]
        out = stats.spread_interval(_on_axis({n: block}), "k0", "grains", resamples=500)
        assert out["n"] == [n]
        np.testing.assert_allclose(
            out["spread"], stats.spread(_on_axis({n: block}), "k0", "grains").values, rtol=1e-12
        )
        return out

    runs = [interval(40) for _ in range(100)]
    covered = np.mean([r["low"][0] < truth < r["high"][0] for r in runs])
    assert 0.85 <= covered <= 1.0, covered
    width = {
        n: np.mean([r["high"][0] - r["low"][0] for r in (interval(n) for _ in range(10))])
        for n in (40, 160)
    }
    assert 0.35 < width[160] / width[40] < 0.7, width  # 1/√4 = 0.5


def test_representative_says_when_the_intervals_cannot_decide():
    """Four runs per value: the spread at N = 200 (0.08) passes a tolerance of 0.1 but the
    upper end of its interval does not, so the conservative choice is 300 and the summary
    says the decision is not firm."""
    widths = {100: 0.6, 200: 0.16, 300: 0.04}  # Q3 − Q1 = width / 2
    out = summary.representative(
        _on_axis({n: _seeds(0.8, w) for n, w in widths.items()}),
        {
            "variable": "k0",
            "parameter": "grains",
            "better": "larger",
            "tolerance": 0.1,
            "paper": 200,
        },
    )
    assert out["n"] == [4, 4, 4]
    assert out["spread"][1] == pytest.approx(0.08)
    assert out["spread_low"][1] < 0.08 and out["spread_high"][1] > 0.1
    assert (out["representative"], out["representative_upper"]) == (200, 300)
    assert "not firm at this confidence: grains = 300 on the upper ends" in out["conclusion"]
    assert np.allclose(out["spread_sqrt"], np.array(out["spread"]) * np.sqrt([100, 200, 300]))


def _stepped(step: float, seed: int, offset: float, late: float) -> dict:
    """A run of ``step``: records every ``step`` of the dissolved fraction f up to 0.3, k0 =
    1 − f + seed/100, plus ``offset`` for f ≤ 0.1 and ``late`` beyond."""
    f = np.arange(0.0, 0.3 + step / 2, step)
    k0 = 1.0 - f + seed / 100 + np.where(f <= 0.1, offset, late)
    k0[0] = 1.0 + seed / 100  # the same sample at f = 0
    return {"f": f, "k0": k0, "radius_step": step, "seed": seed}


def _gathered(runs: list[dict]) -> xr.Dataset:
    n = max(len(r["f"]) for r in runs)
    pad = [np.pad(r[k], (0, n - len(r[k])), constant_values=np.nan) for r in runs for k in "f"]
    k0 = [np.pad(r["k0"], (0, n - len(r["k0"])), constant_values=np.nan) for r in runs]
    return xr.Dataset(
        {
            "dissolved_fraction": (("run", "iteration"), np.array(pad)),
            "k0": (("run", "iteration"), np.array(k0)),
        },
        coords={
            "radius_step": ("run", [r["radius_step"] for r in runs]),
            "seed": ("run", [r["seed"] for r in runs]),
        },
    )


def test_time_step_compares_each_step_with_the_finest_on_the_same_samples():
    """Per seed the finest step (0.002) is the reference; step 0.005 deviates by 0.01 early,
    0.01 by 0.03 (and by 0.3 only after f = 0.1, outside the early window), 0.02 by 0.08: with
    a tolerance of 0.05 the representative step is 0.01, whatever the seed-to-seed offsets."""
    runs = []
    for seed in range(5):
        runs += [
            _stepped(0.002, seed, 0.0, 0.0),
            _stepped(0.005, seed, 0.01, 0.0),
            _stepped(0.01, seed, 0.03, 0.3),
            _stepped(0.02, seed, 0.08, 0.0),
        ]
    gathered = _gathered(runs)
    dev = stats.deviation(gathered, "k0", "dissolved_fraction", "radius_step", 0.002, ["seed"], 0.1)
    assert dev.sizes["run"] == 15
    np.testing.assert_allclose(
        dev["deviation"].values[dev["radius_step"].values == 0.01], 0.03, rtol=1e-9
    )
    out = summary.time_step(
        gathered,
        {
            "variable": "k0",
            "parameter": "radius_step",
            "tolerance": 0.05,
            "paper": 0.005,
            "step": 0.01,
        },
    )
    assert out["values"] == [0.005, 0.01, 0.02] and out["pairs"] == [5, 5, 5]
    np.testing.assert_allclose(out["deviation"], [0.01, 0.03, 0.08], rtol=1e-9)
    assert out["representative"] == 0.01 and out["agrees_with_paper"] is False
    assert out["spread"]["n"] == [5, 5, 5, 5]


def test_tost_on_two_known_samples():
    """a = 0, 1, 2 and b = a + 1: difference 1, Welch standard error √(2/3), 4 degrees of
    freedom; the 90 % interval is 1 ± t(0.95, 4)·√(2/3) = 1 ± 1.7407, the 95 % one 1 ± 2.2669."""
    from analysis.stats import tost

    a = np.array([0.0, 1.0, 2.0])
    half90 = 2.131846786 * np.sqrt(2 / 3)
    row = tost(a, a + 1.0, margin=3.0)
    assert abs(row["low"] - (1 - half90)) < 1e-6 and abs(row["high"] - (1 + half90)) < 1e-6
    assert abs(row["high95"] - (1 + 2.776445105 * np.sqrt(2 / 3))) < 1e-6
    assert row["outcome"] == "equivalent"
    assert tost(a, a + 1.0, margin=2.0)["outcome"] == "inconclusive"  # 2.74 > 2, 0 inside 95 %
    assert tost(a, a + 5.0, margin=2.0)["outcome"] == "different"  # 95 %: [2.73, 7.27]
    assert tost(a, a + 5.0, margin=10.0)["outcome"] == "equivalent"  # smaller than the margin
    one = tost(a - 1.0, None, margin=3.0)  # one sample, mean 0, t(0.95, 2)·1/√3 = 1.6860
    assert abs(one["high"] - 2.91998558 / np.sqrt(3)) < 1e-6 and one["outcome"] == "equivalent"


def test_ordering_number_and_parameter_rules():
    from analysis.stats import difference_interval, mean_interval, number, ordering, parameter

    a = np.array([0.0, 1.0, 2.0])
    assert ordering(difference_interval(a, a + 5.0)) == "reproduced"
    assert ordering(difference_interval(a + 5.0, a)) == "differs"
    assert ordering(difference_interval(a, a + 1.0)) == "not separated"
    assert ordering(mean_interval(np.array([]))) == "not run"
    # mean 1, 95 % interval 1 ± 4.303/√3 = [-1.48, 3.48]: 3 inside, 4 within a margin of 3
    assert number(a, 3.0, 0.0)["outcome"] == "reproduced"
    assert number(a, 4.0, 0.0)["outcome"] == "differs"
    assert number(a, 4.0, 3.0)["outcome"] == "reproduced"
    assert number(np.array([1.0]), 1.2, 0.1)["outcome"] == "differs"  # no interval at n = 1
    assert parameter([1.0, 2.0], [1.0, 2.0 + 1e-12], 1e-9) == "agrees"
    assert parameter(0.5, 0.4, 0.0) == "departs" and parameter(None, 1, 0) == "not recorded"
    assert parameter("fixed", "levels", 0) == "departs"


def test_the_hac_slope_interval_keeps_its_level_under_correlated_residuals():
    """Residuals that drift together (AR(1), φ = 0.8): the plain least-squares interval of
    a slope covers the true slope far less often than 95 %, the HAC interval close to it."""
    rng = np.random.default_rng(11)
    x = np.linspace(0.0, 1.0, 200)
    covered = {"hac": 0, "plain": 0}
    trials = 400
    for _ in range(trials):
        shock = rng.normal(0.0, 1.0, x.size)
        noise = np.empty_like(x)
        noise[0] = shock[0]
        for k in range(1, x.size):
            noise[k] = 0.8 * noise[k - 1] + shock[k]
        y = 0.5 * x + 0.05 * noise
        hac = stats.slope_interval(x, y)
        covered["hac"] += hac["low"] <= 0.5 <= hac["high"]
        fit = scipy_stats.linregress(x, y)
        half = scipy_stats.t.ppf(0.975, x.size - 2) * fit.stderr
        covered["plain"] += fit.slope - half <= 0.5 <= fit.slope + half
    assert covered["plain"] / trials < 0.75 and covered["hac"] / trials > 0.8, covered
