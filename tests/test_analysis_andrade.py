"""Andrade estimators (paper, loglog, free): they recover known creep laws from synthetic data,
the paper's window is the one of its post-processing, and the free fit warns when it should."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr
from PIL import Image

from analysis import andrade
from analysis.__main__ import main

K_TRUE = 2e-3  # 1/s^m


def creep_curve(m: float, seed: int = 0, noise: float = 0.005):
    """ε = k·t^m on 200 log-spaced times over 3 decades, multiplicative Gaussian noise."""
    rng = np.random.default_rng(seed)
    t = np.geomspace(1.0, 1e3, 200)
    return t, K_TRUE * t**m * (1 + noise * rng.standard_normal(t.size))


@pytest.mark.parametrize("m_true", [1 / 3, 2 / 5, 2 / 3])
def test_loglog_recovers_the_exponent(m_true):
    """0.5 % noise, the paper's window (last 80 % of the records, 2.4 decades): m within
    0.005 absolute, the 95 % interval contains the true m, k within 2 %, no warning."""
    t, eps = creep_curve(m_true)
    fit = andrade.loglog(t, eps)
    print(f"loglog m_true = {m_true:.4f}: m = {fit.m:.4f} [{fit.m_low:.4f}, {fit.m_high:.4f}]")
    assert fit.name == "loglog"
    assert fit.m == pytest.approx(m_true, abs=0.005)
    assert fit.m_low < m_true < fit.m_high
    assert fit.k == pytest.approx(K_TRUE, rel=0.02)
    assert fit.eps0 == 0.0
    assert fit.points == np.count_nonzero(np.arange(t.size) > 0.2 * t.size)
    assert fit.warnings == ()


@pytest.mark.parametrize("m_true", [1 / 3, 2 / 5, 2 / 3])
def test_free_recovers_the_exponent(m_true):
    """0.5 % noise, window t ≥ 10 s (late_fraction 0.99, 2 decades): m within 0.01 absolute,
    the 95 % intervals contain the true m and k, |ε₀| below 1 % of the final strain, and no
    warning."""
    t, eps = creep_curve(m_true)
    fit = andrade.free(t, eps, late_fraction=0.99)
    print(f"free m_true = {m_true:.4f}: m = {fit.m:.4f} [{fit.m_low:.4f}, {fit.m_high:.4f}]")
    assert fit.name == "free"
    assert fit.m == pytest.approx(m_true, abs=0.01)
    assert fit.m_low < m_true < fit.m_high
    assert fit.k_low < K_TRUE < fit.k_high
    assert abs(fit.eps0) < 0.01 * eps[-1]
    assert fit.t_start >= 10.0 and fit.t_end == t[-1]
    assert fit.warnings == ()


@pytest.mark.parametrize("m_true", [1 / 3, 2 / 3])
def test_intervals_have_their_level(m_true):
    """Over 200 seeds the 95 % intervals on m of loglog and free contain the true m in 90 % to
    99 % of the draws (± 3 binomial standard deviations around 95 %)."""
    inside = np.zeros((2, 200), dtype=bool)
    for seed in range(200):
        t, eps = creep_curve(m_true, seed)
        for row, fit in enumerate((andrade.loglog(t, eps), andrade.free(t, eps, 0.99))):
            inside[row, seed] = fit.m_low < m_true < fit.m_high
    coverage = inside.mean(axis=1)
    print(f"m_true = {m_true:.4f}: coverage loglog {coverage[0]:.3f}, free {coverage[1]:.3f}")
    assert np.all((coverage >= 0.90) & (coverage <= 0.99))


def test_the_local_slope_follows_a_drifting_exponent():
    """ε = t^(1/3) gives 1/3 everywhere; ε = t^(1/3)·exp(−t^(−1/2)), whose exact slope
    1/3 + ½·t^(−1/2) falls towards 1/3, gives a slope that falls with time to within the
    exact one's value across the window."""
    t = np.geomspace(1.0, 1e4, 400)
    ends, slopes = andrade.local_slope(t, K_TRUE * t ** (1 / 3))
    assert ends[0] >= 10**0.3 and ends[-1] == pytest.approx(1e4)
    np.testing.assert_allclose(slopes, 1 / 3, rtol=1e-9)
    ends, slopes = andrade.local_slope(t, K_TRUE * t ** (1 / 3) * np.exp(-(t**-0.5)))
    assert np.all(np.diff(slopes) < 0)
    exact = 1 / 3 + 0.5 * np.stack([ends, ends / 10**0.3]) ** -0.5  # at the window's ends
    assert np.all((exact[0] <= slopes) & (slopes <= exact[1]))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_free_recovers_an_offset_law(seed):
    """ε = ε₀ + k t^{1/3} with ε₀ = 1e-3 and additive noise of 0.2 % of the mean strain on
    t ≥ 100 s: m within ±0.01; the intervals contain the true m and k."""
    rng = np.random.default_rng(seed)
    t = np.linspace(1.0, 2000.0, 400)
    clean = 1e-3 + K_TRUE * t ** (1 / 3)
    eps = clean + rng.normal(0, 0.002 * clean.mean(), t.size)
    fit = andrade.free(t, eps, late_fraction=0.95)
    assert fit.m == pytest.approx(1 / 3, abs=0.01)
    assert fit.m_low < 1 / 3 < fit.m_high
    assert fit.k_low < K_TRUE < fit.k_high
    assert fit.eps0 == pytest.approx(1e-3, abs=3 * fit.residual_rms)


def test_free_finds_another_exponent():
    """The free fit is not biased towards 1/3: a noise-free m = 0.5 law is recovered as 0.5."""
    t = np.linspace(1.0, 100.0, 200)
    fit = andrade.free(t, 0.01 * t**0.5, late_fraction=1.0)
    assert fit.m == pytest.approx(0.5, abs=1e-6)
    assert fit.k == pytest.approx(0.01, rel=1e-6)


def test_paper_gives_the_exact_k():
    """A noise-free ε = k t^{1/3} starting at t = 0: k to 1e-12 relative, m = 1/3."""
    t = np.concatenate([[0.0], np.geomspace(0.1, 1e4, 120)])
    k = 3.7e-3
    fit = andrade.paper(t, k * t ** (1 / 3))
    assert fit.name == "paper"
    assert fit.k == pytest.approx(k, rel=1e-12)
    assert fit.m == fit.m_low == fit.m_high == 1 / 3
    assert fit.k_low == pytest.approx(k, rel=1e-12) and fit.k_high == pytest.approx(k, rel=1e-12)
    assert fit.residual_rms < 1e-15


def test_paper_window_is_by_records():
    """As in the original loop (``i > 0.2*len(L_t)``): of 10 records, indices 3..9 are used;
    the first ones do not matter, and samples with ε ≤ 0 are left out."""
    t = np.arange(10.0)
    eps = 1e-3 * t ** (1 / 3)
    eps[:3] = 1.0  # outside the window
    eps[5] = -1.0  # in the window but not positive
    fit = andrade.paper(t, eps)
    assert fit.k == pytest.approx(1e-3, rel=1e-12)
    assert (fit.points, fit.t_start, fit.t_end) == (6, 3.0, 9.0)


def test_free_warns_for_less_than_a_decade():
    """The late half of 3 log-spaced decades is 0.3 decade: a warning, also in the result, and
    the interval on m (0.57 wide) is wider than m."""
    t, eps = creep_curve(1 / 3)
    with pytest.warns(andrade.AndradeWarning) as record:
        fit = andrade.free(t, eps, late_fraction=0.5)
    assert [str(w.message) for w in record] == [f"Andrade free: {w}" for w in fit.warnings]
    assert any("decade" in w for w in fit.warnings)
    assert any("interval on m" in w for w in fit.warnings)
    assert fit.t_start >= 500.0


def test_free_keeps_m_in_its_bounds():
    """ε ∝ t² cannot be matched with m ≤ 1: the fit stops at m = 1 and says so."""
    t = np.linspace(1.0, 100.0, 200)
    with pytest.warns(andrade.AndradeWarning) as record:
        fit = andrade.free(t, 1e-3 * t**2, late_fraction=1.0)
    assert fit.m == pytest.approx(1.0) and fit.m <= 1
    assert any("bound" in w for w in fit.warnings)
    assert any("bound" in str(w.message) for w in record)


@pytest.mark.parametrize(
    ("estimator", "needed"), [(andrade.paper, 2), (andrade.loglog, 3), (andrade.free, 4)]
)
def test_too_few_points_is_a_clear_error(estimator, needed):
    with pytest.raises(ValueError, match=f"at least {needed} samples"):
        estimator([0.0, 1.0], [0.0, 0.1])


def test_cli_writes_the_three_fits_and_the_figure(tmp_path):
    """``python -m analysis andrade RUN OUT --figure PNG --late 0.99`` on a t^{2/5} run."""
    t, eps = creep_curve(2 / 5)
    t, eps = np.concatenate([[0.0], t]), np.concatenate([[0.0], eps])
    one = np.ones_like(t)
    run = xr.Dataset(
        {
            "time": ("iteration", t, {"long_name": "time", "units": "s"}),
            "vertical_strain": ("iteration", eps, {"long_name": "vertical strain", "units": "1"}),
            "eta_integral": ("iteration", 0.9 * one),
            "solute_integral": ("iteration", 0.1 * one),
            "mass_total": ("iteration", one),
        }
    )
    path, out, png = tmp_path / "run.nc", tmp_path / "andrade.json", tmp_path / "andrade.png"
    run.to_netcdf(path)
    assert main(["andrade", str(path), str(out), "--figure", str(png), "--late", "0.99"]) == 0
    fits = json.loads(out.read_text())
    assert set(fits) == {"paper", "loglog", "free"}
    for name, fit in fits.items():
        assert fit["name"] == name
        assert {"t_start", "t_end", "points", "window", "warnings"} <= set(fit)
    assert fits["paper"]["m"] == pytest.approx(1 / 3)
    assert fits["loglog"]["m"] == pytest.approx(2 / 5, abs=0.005)
    assert fits["free"]["m"] == pytest.approx(2 / 5, abs=0.01)
    assert fits["free"]["t_start"] >= 10.0
    with Image.open(png) as image:  # the creep figure, 10 × 4 in at 120 dpi
        assert image.format == "PNG" and image.size == (1800, 480)
