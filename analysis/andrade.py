"""Andrade creep estimators for a strain series ε(t): ``paper``, ``loglog`` and ``free``.

Pressure solution compacts a granular sample like Andrade creep, ε ∝ t^{1/3} in the long run
(paper §4). The paper never fitted an exponent, so three estimators are offered, each returning
an :class:`AndradeFit` (name, values, 95 % intervals, window, warnings): :func:`paper` holds
m = 1/3 as the paper's post-processing does, :func:`loglog` fits a line in log–log, and
:func:`free` fits ε₀ + k·t^m. Logarithms are natural; the paper's log₁₀ gives the same k.
``residual_rms`` is the rms of ε − law(t) over the window for all three, so they compare in
strain units.

===========  ===================================================================
symbol       meaning
===========  ===================================================================
ε            vertical strain, 1
t            time, s
k            creep coefficient, 1/s^m
m            creep exponent, 1 (1/3 held fixed by ``paper``)
ε₀           strain offset of ``free``, 1 (0 for ``paper`` and ``loglog``)
N, N_w       records in the series, samples in the window
skip         fraction of the records skipped at the start (``paper``, ``loglog``), 1
late         fraction of the time span [0, t_max] fitted, from the end (``free``), 1
t_start/end  first and last time of the window, s
===========  ===================================================================
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from scipy import optimize, stats

M_MIN = 1e-6
"""Lower bound of m in :func:`free` (the bound is 0 < m ≤ 1)."""


class AndradeWarning(UserWarning):
    """An Andrade fit whose value should not be trusted as it stands."""


@dataclass(frozen=True, slots=True)
class AndradeFit:
    """ε(t) = ε₀ + k·t^m from one estimator, its intervals and the window it used."""

    name: str  # "paper", "loglog" or "free"
    k: float  # 1/s^m
    m: float  # 1
    eps0: float  # 1, 0 unless name == "free"
    k_low: float  # 1/s^m, bounds of the interval on k
    k_high: float
    m_low: float  # 1, bounds of the interval on m (both m for "paper")
    m_high: float
    confidence: float  # level of the intervals
    residual_rms: float  # 1, rms of ε − law(t) over the window
    window: str  # the rule that chose the samples
    t_start: float  # s, first time in the window
    t_end: float  # s, last time in the window
    points: int  # samples in the window
    warnings: tuple[str, ...]  # also emitted as AndradeWarning; a JSON list in andrade.json


def _series(t, eps) -> tuple[np.ndarray, np.ndarray]:
    t = np.asarray(t, dtype=float)
    eps = np.asarray(eps, dtype=float)
    if t.shape != eps.shape or t.ndim != 1:
        raise ValueError(f"t and eps must be 1-D of the same length, got {t.shape} and {eps.shape}")
    return t, eps


def _check_fraction(name: str, value: float, low_open: bool) -> None:
    ok = (0 < value <= 1) if low_open else (0 <= value < 1)
    if not ok:
        raise ValueError(f"{name} must be in {'(0, 1]' if low_open else '[0, 1)'}, got {value}")


def _after_skip(t, eps, skip_fraction: float, needed: int):
    """The samples of index i > skip·N with ε > 0 and t > 0 (finite), and the rule."""
    t, eps = _series(t, eps)
    _check_fraction("skip_fraction", skip_fraction, low_open=False)
    index = np.arange(t.size)
    keep = (index > skip_fraction * t.size) & np.isfinite(t) & np.isfinite(eps)
    keep &= (t > 0) & (eps > 0)
    rule = f"records i > {skip_fraction:g}·N (N = {t.size}) with ε > 0, t > 0"
    return _enough(t[keep], eps[keep], needed, rule)


def _late(t, eps, late_fraction: float, needed: int):
    """The samples with t ≥ (1 − late)·t_max and t > 0 (finite), and the rule."""
    t, eps = _series(t, eps)
    _check_fraction("late_fraction", late_fraction, low_open=True)
    ok = np.isfinite(t) & np.isfinite(eps) & (t > 0)
    t_max = t[ok].max() if ok.any() else 0.0
    keep = ok & (t >= (1 - late_fraction) * t_max)
    rule = f"t ≥ (1 − {late_fraction:g})·t_max (t_max = {t_max:g} s), t > 0"
    return _enough(t[keep], eps[keep], needed, rule)


def _enough(t, eps, needed: int, rule: str):
    if t.size < needed:
        raise ValueError(
            f"this Andrade fit needs at least {needed} samples in its window ({rule}), got {t.size}"
        )
    return t, eps, rule


def _student(confidence: float, dof: int) -> float:
    if not 0 < confidence < 1:
        raise ValueError(f"confidence must be in (0, 1), got {confidence}")
    return float(stats.t.ppf(0.5 + confidence / 2, dof))


def _span_warning(t: np.ndarray) -> list[str]:
    decades = np.log10(t.max() / t.min())
    if decades < 1:
        return [
            f"the window spans {decades:.3g} decade(s) of t (< 1): the exponent is poorly "
            "constrained"
        ]
    return []


def _result(name, t, eps, k, m, eps0, k_bounds, m_bounds, confidence, rule, notes) -> AndradeFit:
    for note in notes:
        warnings.warn(f"Andrade {name}: {note}", AndradeWarning, stacklevel=3)
    law = eps0 + k * t**m
    return AndradeFit(
        name=name,
        k=float(k),
        m=float(m),
        eps0=float(eps0),
        k_low=float(k_bounds[0]),
        k_high=float(k_bounds[1]),
        m_low=float(m_bounds[0]),
        m_high=float(m_bounds[1]),
        confidence=confidence,
        residual_rms=float(np.sqrt(np.mean((law - eps) ** 2))),
        window=rule,
        t_start=float(t.min()),
        t_end=float(t.max()),
        points=int(t.size),
        warnings=tuple(notes),
    )


def paper(t, eps, skip_fraction: float = 0.2, confidence: float = 0.95) -> AndradeFit:
    """The paper's estimator (PFDEM_ACS ``PostProcess/postprocess.py``): m = 1/3 and
    log k = mean(log ε − ⅓ log t), so ε = k·t^{1/3}, over a window by **records**, as in the
    original loop ``if i > 0.2*len(L_t)``: the samples of index i > skip·N with ε > 0, t > 0.
    The interval on k is the Student-t interval of that mean (N_w − 1 degrees of freedom).

    Parameters
    ----------
    t : (N,) float, s
    eps : (N,) float, 1
    skip_fraction : part of the records, counted from the start, left out (index i ≤ skip·N).
    confidence : level of the Student-t interval on log k (the mean).
    """
    t, eps, rule = _after_skip(t, eps, skip_fraction, needed=2)
    log_k = np.log(eps) - np.log(t) / 3
    mean = log_k.mean()
    half = _student(confidence, log_k.size - 1) * log_k.std(ddof=1) / np.sqrt(log_k.size)
    k_bounds = np.exp([mean - half, mean + half])
    return _result(
        "paper", t, eps, np.exp(mean), 1 / 3, 0.0, k_bounds, (1 / 3, 1 / 3), confidence, rule, []
    )


def loglog(t, eps, skip_fraction: float = 0.2, confidence: float = 0.95) -> AndradeFit:
    """Least-squares slope m and intercept log k of log ε against log t after the first
    ``skip_fraction`` of the records (the paper's window by default), no ε₀; warns when the
    window spans less than a decade in t.

    Parameters are those of :func:`paper`; ``confidence`` is the level of the Student-t
    intervals (N_w − 2 degrees of freedom) on the slope m and the intercept log k.
    """
    t, eps, rule = _after_skip(t, eps, skip_fraction, needed=3)
    line = stats.linregress(np.log(t), np.log(eps))
    q = _student(confidence, t.size - 2)
    m_bounds = (line.slope - q * line.stderr, line.slope + q * line.stderr)
    k_bounds = np.exp(
        [line.intercept - q * line.intercept_stderr, line.intercept + q * line.intercept_stderr]
    )
    return _result(
        "loglog",
        t,
        eps,
        np.exp(line.intercept),
        line.slope,
        0.0,
        k_bounds,
        m_bounds,
        confidence,
        rule,
        _span_warning(t),
    )


def _sandwich(tau: np.ndarray, residual: np.ndarray, kk: float, m: float) -> np.ndarray:
    """Covariance of (ε₀, kk, m) of ε₀ + kk·τ^m robust to a noise that grows with ε
    (White's sandwich with the n/(n − 3) correction, HC1); inf if the Jacobian is singular."""
    power = tau**m
    jac = np.column_stack([np.ones_like(tau), power, kk * power * np.log(tau)])
    try:
        bread = np.linalg.inv(jac.T @ jac)
    except np.linalg.LinAlgError:
        return np.full((3, 3), np.inf)
    meat = (jac.T * residual**2) @ jac
    return bread @ meat @ bread * tau.size / max(tau.size - 3, 1)


def free(t, eps, late_fraction: float = 0.5, confidence: float = 0.95) -> AndradeFit:
    """ε₀, k and m of ε = ε₀ + k·t^m, 0 < m ≤ 1 (:func:`scipy.optimize.curve_fit` with
    bounds), fitted to the samples with t ≥ (1 − late_fraction)·t_max: a window by **time span**.

    The intervals are Student t (N_w − 3 degrees of freedom) on a sandwich (HC1) estimate of
    the parameter covariance, which keeps its level when the noise grows with ε as a
    multiplicative one does (the delta method carries it to k). ε₀ trades off against m, so
    the fit warns (:class:`AndradeWarning`, also listed in ``warnings``) when its window spans
    less than a decade in t, when an interval is wider (high − low) than its value, when m
    ends on a bound, or when the covariance is not finite.

    Parameters
    ----------
    t : (N,) float, s
    eps : (N,) float, 1
    late_fraction : part of the time span [0, t_max], counted from the end, used in the fit.
    confidence : level of the intervals on m and k (Student t on the sandwich covariance).
    """
    t, eps, rule = _late(t, eps, late_fraction, needed=4)
    scale = t.max()
    tau = t / scale

    def model(x, e0, kk, m):
        return e0 + kk * x**m

    design = np.column_stack([np.ones_like(tau), tau ** (1 / 3)])
    (e0_guess, kk_guess), *_ = np.linalg.lstsq(design, eps, rcond=None)
    with warnings.catch_warnings():  # curve_fit's own covariance is not used
        warnings.simplefilter("ignore", optimize.OptimizeWarning)
        (e0, kk, m), _ = optimize.curve_fit(
            model,
            tau,
            eps,
            p0=(e0_guess, kk_guess, 1 / 3),
            bounds=([-np.inf, -np.inf, M_MIN], [np.inf, np.inf, 1.0]),
            x_scale="jac",
            max_nfev=20000,
        )
    cov = _sandwich(tau, eps - model(tau, e0, kk, m), kk, m)
    q = _student(confidence, max(t.size - 3, 1))
    k = kk / scale**m
    # delta method: k = kk·scale^(−m) depends on m too
    grad = np.array([0.0, 1.0, -kk * np.log(scale)]) / scale**m
    finite = bool(np.isfinite(cov).all())
    m_half = q * np.sqrt(cov[2, 2]) if finite else np.inf
    k_half = q * np.sqrt(grad @ cov @ grad) if finite else np.inf
    notes = _span_warning(t)
    if not finite:
        notes.append("the parameter covariance is not finite: no interval")
    if m <= M_MIN * (1 + 1e-6) or m >= 1 - 1e-9:
        notes.append(f"m = {m:.3g} ends on a bound of 0 < m ≤ 1")
    for symbol, value, half in (("m", m, m_half), ("k", k, k_half)):
        if finite and 2 * half > abs(value):
            notes.append(
                f"the {confidence:.0%} interval on {symbol} ({2 * half:.3g}) is wider "
                f"than {symbol} = {value:.3g}"
            )
    return _result(
        "free",
        t,
        eps,
        k,
        m,
        e0,
        (k - k_half, k + k_half),
        (m - m_half, m + m_half),
        confidence,
        rule,
        notes,
    )


def local_slope(t, eps, decades: float = 0.3) -> tuple[np.ndarray, np.ndarray]:
    """The local log–log slope d log ε / d log t: the least-squares slope over the samples in
    the ``decades`` of time that end at each sample (ε > 0, t > 0; from the first sample
    whose window is full). An exponent read as one number hides its drift: a creep curve
    that is not yet Andrade's shows a slope that still falls with time.

    Parameters
    ----------
    t : (N,) float, s
    eps : (N,) float, 1
    decades : width of the window in decades of time.

    Returns the window ends (M,) in s and the slopes (M,) in 1.
    """
    t, eps = _series(t, eps)
    keep = (t > 0) & (eps > 0)
    x, y = np.log(t[keep]), np.log(eps[keep])
    width = decades * np.log(10.0)
    first = np.searchsorted(x, x - width, side="left")  # each window's first sample
    full = (x - width >= x[0]) & (np.arange(x.size) - first >= 2)
    sums = [np.concatenate([[0.0], np.cumsum(v)]) for v in (np.ones_like(x), x, y, x * x, x * y)]
    n, sx, sy, sxx, sxy = (c[1:][full] - c[first[full]] for c in sums)
    return np.exp(x[full]), (n * sxy - sx * sy) / (n * sxx - sx * sx)
