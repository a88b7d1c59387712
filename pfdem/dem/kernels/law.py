"""The contact law: Hertz normal force, calibrated damping, Mindlin tangential spring, Coulomb.

One contact at a time, given its overlap and relative velocity; the pair and wall stages
(:mod:`~pfdem.dem.kernels.step`, :mod:`~pfdem.dem.kernels.walls`) call it, and the servo,
:mod:`pfdem.coupling.energy` and :mod:`pfdem.coupling.pressure` use the Hertz forms.
"""

from __future__ import annotations

import math

import numpy as np

from pfdem.dem.kernels.jit import compiled, inlined

# ---------------------------------------------------------------------- the Hertz normal law
# F_n = k·δ^{3/2}, k = 4/3·Y*·√R*, in two forms: from k (the servo, pfdem.coupling.energy)
# and, at one contact, from Y* and the contact radius a = √(R*·δ), the one square root that
# the force, its tangent stiffness and the Mindlin stiffness 8·G*·a of contact_law share


@inlined
def hertz_constant(ystar, rstar):
    """k = 4/3·Y*·√R* (N/m^{3/2}) of the moduli Y* (Pa) and radius R* (m) of a contact;
    floats or numpy arrays (R* of shape (P,) gives k of shape (P,))."""
    return 4.0 / 3.0 * ystar * np.sqrt(rstar)


@inlined
def hertz_force(k, delta):
    """F_n = k·δ^{3/2} (N) at the overlap δ ≥ 0 (m); its energy is :func:`hertz_energy`."""
    return k * delta * math.sqrt(delta)


@inlined
def hertz_stiffness(k, delta):
    """Tangent stiffness S_n = dF_n/dδ = 3/2·k·√δ (N/m) at the overlap δ ≥ 0 (m)."""
    return 1.5 * k * math.sqrt(delta)


def hertz_energy(k, delta):
    """U = ⅖·k·δ^{5/2} = ∫F_n dδ (J) of Hertz constants k and overlaps δ (m; 0 where δ ≤ 0),
    numpy arrays or floats: the energy pfdem.coupling.energy turns into E_mec."""
    return 0.4 * np.asarray(k) * np.maximum(np.asarray(delta, dtype=float), 0.0) ** 2.5


@inlined
def hertz_contact(ystar, rstar, delta):
    """(a, F_n, S_n, U) of one contact of moduli Y* (Pa) and radius R* (m) at the overlap
    δ > 0 (m), from its contact radius a = √(R*·δ) (m): F_n = 4/3·Y*·a·δ (N),
    S_n = 2·Y*·a (N/m), U = ⅖·F_n·δ (J)."""
    a = math.sqrt(rstar * delta)
    force = 4.0 / 3.0 * ystar * a * delta
    return a, force, 2.0 * ystar * a, 0.4 * force * delta


@compiled
def contact_law(delta, rstar, mstar, law, vn, vt, fs_t, dt):
    """Hertz–Mindlin force of one contact of the constants ``law`` (a row of
    :data:`~pfdem.dem.kernels.records.LAW`); returns (F_n, F_t, new spring F_t, energy).

    F_n = k δ^{3/2} − c √(m* S_n) v_n, no tension; tangential spring increment −k_t v_t dt
    with the Mindlin–Deresiewicz softening k_t = k_t0 (1 − |F_t|/(μ F_n,s))^{1/3} while
    loading (the paper's k_t0 √(1 − 2k_t0 δ_t/(3μF_n,s)) written with the force, k_t0 when
    unloading), damping −c √(m* k_t) v_t, and the Coulomb cap |F_t| ≤ μ F_n,s which also
    resets the spring. v_n, v_t: velocity of j's contact point relative to i's along n, t.
    """
    ystar, gstar, mu, damp = law.young, law.shear, law.friction, law.damping
    sq, fns, sn, energy = hertz_contact(ystar, rstar, delta)
    fn = fns - damp * math.sqrt(mstar * sn) * vn
    if fn < 0.0:
        fn = 0.0
    cap = mu * fns
    if cap <= 0.0:
        return fn, 0.0, 0.0, energy
    kt0 = 8.0 * gstar * sq
    ddt = vt * dt
    kt = kt0
    if fs_t * ddt <= 0.0:
        ratio = abs(fs_t) / cap
        kt = kt0 * np.cbrt(1.0 - ratio) if ratio < 1.0 else 0.0
    fs_t = fs_t - kt * ddt
    ft = fs_t - damp * math.sqrt(mstar * kt) * vt
    if abs(ft) > cap:
        ft = cap if ft > 0.0 else -cap
        fs_t = ft
    energy += 0.5 * fs_t * fs_t / kt0
    return fn, ft, fs_t, energy


@compiled
def _rocking(delta, rstar, mstar, law, spread):
    """Damping torque per unit relative spin (N·m·s) of a force shared by points of variance
    ``spread`` (m²) across n: the normal damping c √(m* S_n) of each point, summed, brakes
    their relative normal motion, which a single point would not see."""
    # m*·S_n: S_n is linear in Y*, so it is the S_n of the modulus m*·Y*
    return law.damping * math.sqrt(hertz_contact(mstar * law.young, rstar, delta)[2]) * spread
