"""The three sub-flows of one phase-field step: local reaction, η diffusion, solute diffusion.

* :func:`react` — the nodal ODEs dη_j/dt = −L(32h·η_j(1−η_j)(1−2η_j) + 6e_j·η_j(1−η_j)),
  e_j = tilt_j − χc, with c = c₀ − Σ_j(η_j − η_j0) held exactly (solute mode), by classical
  RK4 (numba, in place). Written as the lumped-mass FEM of the local terms.
* :func:`diffuse_eta` — the exact flow exp(−τLκ M_L⁻¹K) of the Q1 η diffusion, by DCT-I.
* :func:`diffuse_solute` — τ of M_L dc/dt = −K_c c by second-order Runge–Kutta–Chebyshev
  (RKC2, Sommeijer–Shampine–Verwer 1998, damping ε = 2/13) with the fewest stages whose real
  stability interval [−β(s), 0] covers τ·ρ. Every stage adds multiples of M_L⁻¹K_c c, whose
  M_L-weighted sum is zero, so ∫c is conserved to round-off; no factorisation, so a new κ_c
  map or a new τ costs nothing.

======  ======================================================
symbol  meaning
======  ======================================================
P, N    phase variables, nodes
τ       sub-step, s
L, κ, h mobility 1/(Pa s), gradient energy J/m, barrier J/m³
e       tilt (coefficient of η²(3−2η) in E_d), J/m³
χ       chemical coefficient, J/m³
s       RKC stages
======  ======================================================
"""

from __future__ import annotations

import math
from functools import lru_cache

import numba
import numpy as np
import scipy.fft
from numba import njit, prange

from pfdem.geometry import libm
from pfdem.phasefield.mesh import Diffusion

RKC_DAMPING = 2.0 / 13.0


# nodes per chunk of the reaction loop when it runs on several threads (each node is
# independent, so the result is the same bit for bit for any number)
REACT_CHUNK = 4096


def react(eta, c, tilt, chi, mobility, h, tau, solute):
    """Advance the nodal reaction ODEs over τ by one RK4 step, in place.

    eta (P, N) and c (N,) are work arrays; tilt (P, N) J/m³; ``solute`` couples e_j to
    c = c₀ − Σ(η − η₀) and writes that c back (so solute + Σ η is unchanged at each node).
    Chunks of nodes run on numba's threads when there are several.
    """
    if numba.get_num_threads() > 1:
        _react_chunks(eta, c, tilt, chi, mobility, h, tau, solute)
    else:
        _react_nodes(eta, c, tilt, chi, mobility, h, tau, solute)


@njit(cache=True, parallel=True)
def _react_chunks(eta, c, tilt, chi, mobility, h, tau, solute):
    n = eta.shape[1]
    for chunk in prange((n + REACT_CHUNK - 1) // REACT_CHUNK):
        a, b = chunk * REACT_CHUNK, min(n, (chunk + 1) * REACT_CHUNK)
        _react_nodes(eta[:, a:b], c[a:b], tilt[:, a:b], chi, mobility, h, tau, solute)


@njit(cache=True)
def _react_nodes(eta, c, tilt, chi, mobility, h, tau, solute):
    """:func:`react` on one thread (on every node of the arrays given, views included)."""
    p, n = eta.shape
    y0 = np.empty(p)
    y = np.empty(p)
    k = np.empty((4, p))
    b32 = 32.0 * h
    for i in range(n):
        s0 = 0.0
        for j in range(p):
            y0[j] = eta[j, i]
            s0 += y0[j]
        c0 = c[i] if solute else 0.0
        for stage in range(4):
            a = 0.0 if stage == 0 else (0.5 if stage < 3 else 1.0)
            sy = 0.0
            for j in range(p):
                y[j] = y0[j] + a * tau * k[stage - 1, j] if stage > 0 else y0[j]
                sy += y[j]
            cc = c0 - (sy - s0) if solute else 0.0
            for j in range(p):
                u = y[j]
                e = tilt[j, i] - chi * cc
                k[stage, j] = -mobility * u * (1.0 - u) * (b32 * (1.0 - 2.0 * u) + 6.0 * e)
        s1 = 0.0
        for j in range(p):
            v = y0[j] + tau / 6.0 * (k[0, j] + 2.0 * k[1, j] + 2.0 * k[2, j] + k[3, j])
            eta[j, i] = v
            s1 += v
        if solute:
            c[i] = c0 - (s1 - s0)


@njit(cache=True, parallel=True)
def largest_change(new, old):
    """(max |new − old|, whether every value of ``new`` is finite) of two (P, N) arrays, by
    chunks of nodes on numba's threads: a maximum does not depend on the order it is taken
    in, so it is the same number for any count (numpy's takes one thread)."""
    p, n = new.shape
    chunks = (n + REACT_CHUNK - 1) // REACT_CHUNK
    largest = np.zeros(chunks)
    finite = np.ones(chunks, np.bool_)
    for chunk in prange(chunks):
        top, ok = 0.0, True
        for j in range(p):
            for i in range(chunk * REACT_CHUNK, min(n, (chunk + 1) * REACT_CHUNK)):
                ok = ok and math.isfinite(new[j, i])
                top = max(top, abs(new[j, i] - old[j, i]))
        largest[chunk], finite[chunk] = top, ok
    return largest.max(), finite.all()


def diffusion_factor(eigenvalues: np.ndarray, rate: float, tau: float) -> np.ndarray:
    """exp(−τ·Lκ·λ) for the DCT-I modes; ``rate`` = Lκ (m²/s), eigenvalues (ny, nx) 1/m²."""
    return libm.exp(-tau * rate * eigenvalues)


def diffuse_eta(eta_image: np.ndarray, factor: np.ndarray) -> np.ndarray:
    """Exact Q1 (lumped) diffusion flow of every η image (P, ny, nx) by the DCT-I factor; the
    1-D transforms are shared among numba's threads (each done whole by one: the same bits)."""
    workers = numba.get_num_threads()
    modes = scipy.fft.dctn(eta_image, type=1, axes=(-2, -1), workers=workers)
    modes *= factor
    return scipy.fft.idctn(modes, type=1, axes=(-2, -1), overwrite_x=True, workers=workers)


@lru_cache(maxsize=64)
def rkc_coefficients(s: int) -> tuple[float, np.ndarray, np.ndarray, np.ndarray, np.ndarray, float]:
    """RKC2 coefficients (μ̃₁, μ_j, ν_j, μ̃_j, γ̃_j for j = 2..s, β(s)) for s ≥ 2 stages."""
    if s < 2:
        raise ValueError(f"RKC2 needs at least 2 stages, got {s}")
    w0 = 1.0 + RKC_DAMPING / s**2
    t, dt, ddt = np.zeros(s + 1), np.zeros(s + 1), np.zeros(s + 1)
    t[0], t[1], dt[1] = 1.0, w0, 1.0
    for j in range(2, s + 1):
        t[j] = 2.0 * w0 * t[j - 1] - t[j - 2]
        dt[j] = 2.0 * t[j - 1] + 2.0 * w0 * dt[j - 1] - dt[j - 2]
        ddt[j] = 4.0 * dt[j - 1] + 2.0 * w0 * ddt[j - 1] - ddt[j - 2]
    w1 = dt[s] / ddt[s]
    b = np.empty(s + 1)
    b[2:] = ddt[2:] / dt[2:] ** 2
    b[0] = b[1] = b[2]
    a = 1.0 - b * t
    j = np.arange(2, s + 1)
    mu = 2.0 * b[j] * w0 / b[j - 1]
    nu = -b[j] / b[j - 2]
    mut = 2.0 * b[j] * w1 / b[j - 1]
    gam = -a[j - 1] * mut
    return b[1] * w1, mu, nu, mut, gam, (1.0 + w0) / w1


def rkc_stages(stiffness: float) -> int:
    """Fewest RKC2 stages whose stability interval covers τ·ρ = ``stiffness`` (≥ 2)."""
    s = max(2, math.ceil(math.sqrt(stiffness / 0.65)))
    while rkc_coefficients(s)[-1] < stiffness:
        s += 1
    return s


def diffuse_solute(c: np.ndarray, op: Diffusion, tau: float) -> int:
    """τ of M_L dc/dt = −K_c c on the active nodes by RKC2, in place on c (N,); returns s."""
    if op.active.size == 0 or op.rho == 0.0:
        return 0
    s = rkc_stages(tau * op.rho)
    mut1, mu, nu, mut, gam, _ = rkc_coefficients(s)
    y0 = c[op.active]
    scale = -tau / op.mass
    f0 = scale * (op.matrix @ y0)
    prev, cur = y0, y0 + mut1 * f0
    for j in range(s - 1):
        nxt = (1.0 - mu[j] - nu[j]) * y0 + mu[j] * cur + nu[j] * prev
        nxt += mut[j] * (scale * (op.matrix @ cur)) + gam[j] * f0
        prev, cur = cur, nxt
    c[op.active] = cur
    return s
