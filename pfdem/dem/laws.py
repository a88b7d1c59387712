"""Material constants of the contact laws, the damping calibration and the critical time step.

=========  ==================================================================
symbol     meaning
=========  ==================================================================
Y*, G*     effective moduli, 1/Y* = Σ(1−ν²)/Y, 1/G* = Σ(2−ν)/G, Pa
e          restitution coefficient of a binary head-on collision
c          normal damping coefficient, F_d = −c·√(m*·S_n)·v_n, S_n = dF_n/dδ = 3/2·k·√δ
γ          the same in reduced units, γ = c·√(3/2)
Δt_crit    π·L_min/(0.1631ν + 0.8766)·√(ρ/G), s (Rayleigh time of the smallest grain)
=========  ==================================================================

The normal law is the DEM's Hertz law F_n = kδ^{3/2} with the tangent stiffness S_n
(:func:`pfdem.dem.kernels.hertz_force`, :func:`~pfdem.dem.kernels.hertz_stiffness`), so
√(m*·S_n) = √(3/2)·√(m*k)·δ^{1/4}.

Why a calibration: with F = kδ^{3/2} + γ√(m*k)·δ^{1/4}·δ̇ the scalings δ = δ₀x,
t = (δ₀/v₀)τ with δ₀ = (m*v₀²/k)^{2/5} reduce a collision to x'' = −x^{3/2} − γx^{1/4}x',
x(0) = 0, x'(0) = 1, whatever the impact speed v₀, masses and stiffness: e depends on γ only.
The usual closed form c = 2√(5/6)·|ln e|/√(ln²e + π²) (Tsuji; Antypov & Elliott 2011) is
close only for e → 1 because the force is also clipped at zero (no tension), so γ(e) is
solved here once per e from that reduced equation.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from pfdem.config import MaterialParams
from pfdem.geometry import polygon
from pfdem.state import DISK, Grains


def effective_moduli(material: MaterialParams) -> tuple[float, float, float, float]:
    """(Y*, G*) between two grains and (Y*, G*) between a grain and a rigid wall, Pa."""
    y, nu = material.young_modulus, material.poisson_ratio
    g = y / (2.0 * (1.0 + nu))
    y_one, g_one = y / (1.0 - nu * nu), g / (2.0 - nu)
    return 0.5 * y_one, 0.5 * g_one, y_one, g_one


def _restitution(gamma: float) -> float:
    """e of the reduced collision x'' = −x^{3/2} − γx^{1/4}x', ended when the force is zero."""
    if gamma == 0.0:
        return 1.0

    def rhs(_, u):
        x = max(u[0], 0.0)
        return [u[1], -(x**1.5) - gamma * x**0.25 * u[1]]

    def released(_, u):  # force/x^{1/4} = x^{5/4} + γ x'; positive while in contact
        return max(u[0], 0.0) ** 1.25 + gamma * u[1]

    released.terminal, released.direction = True, -1
    sol = solve_ivp(rhs, (0.0, 50.0), [0.0, 1.0], events=released, rtol=1e-10, atol=1e-12)
    return float(-sol.y_events[0][0][1])


@functools.lru_cache(maxsize=64)
def damping_coefficient(restitution: float) -> float:
    """Coefficient c of F_d = −c·√(m*·S_n)·v_n that gives restitution ``restitution``.

    Exact for the Hertz contact law of :func:`pfdem.dem.kernels.contact_law` at any impact
    speed (see the module docstring); 0 for e = 1.
    """
    if not 0.0 < restitution <= 1.0:
        raise ValueError(f"restitution must be in (0, 1], got {restitution}")
    if restitution == 1.0:
        return 0.0
    gamma = brentq(lambda g: _restitution(g) - restitution, 0.0, 1e3, xtol=1e-12)
    # to the solution's accuracy (rtol 1e-10): scipy's solver takes its last bits from the
    # machine's BLAS kernels, which differ by CPU type and thread count, and a last bit of c
    # is enough to change every relaxation after it
    return float(f"{gamma / math.sqrt(1.5):.10g}")


def smallest_length(grains: Grains) -> float:
    """L_min: smallest disk radius or smallest centroid-to-vertex distance of a polygon, m."""
    dist = polygon.lengths(grains.shape).min(axis=-1)
    return float(np.where(grains.tag == DISK, grains.radius, dist).min())


def critical_time_step(grains: Grains, material: MaterialParams) -> float:
    """Δt_crit = π·L_min/(0.1631ν + 0.8766)·√(ρ/G), s."""
    nu = material.poisson_ratio
    g = material.young_modulus / (2.0 * (1.0 + nu))
    return (
        math.pi * smallest_length(grains) / (0.1631 * nu + 0.8766) * math.sqrt(material.density / g)
    )
