"""Advance the multi-phase Allen–Cahn fields (and the solute) over a phase-field interval.

Equations (paper §2.2, design §3), on the Q1 mesh of :mod:`pfdem.phasefield.mesh`:

    ∂η_j/∂t = −L(∂(f_loc + E_d)/∂η_j − κ∇²η_j),   f_loc = 16h·Σ_j η_j²(1−η_j)²,
    E_d = Σ_j (e_j − χc)·η_j²(3−2η_j),             ∂c/∂t = −Σ_j ∂η_j/∂t + ∇·(κ_c∇c),

zero-flux boundaries. e_j is the caller's tilt map: the acid dissolution energy (mode "acid":
no solute equation, χc absent, the solute being evacuated) or E_mec (mode
"pressure_solution").

Scheme: Strang splitting R(τ/2) D(τ) R(τ/2). R integrates the nodal (lumped-mass) reaction
ODEs by RK4 with c = c₀ − ΣΔη held exactly; D is the exact η diffusion flow (DCT-I of the
lumped Q1 operator) together with the solute diffusion (RKC2), the η-diffusion part of
−Σ∂η/∂t added half before and half after it. Why: every sub-flow is exact or of order ≥ 2, so
the step is second order without the front slow-down ~1/(1 + L·S·τ) of the stabilised
semi-implicit scheme, and nothing needs a linear solve (its measured accuracy on the planar
front: docs/measurements.md). Every sub-step changes c
by exactly −Σ of its Δη at each node, η diffusion keeps Σ M_L η and the RKC stages keep
Σ M_L c, so Σ∫η_j + ∫c is conserved to round-off by the step.

Default step τ = dt_factor / r with r = L(32h + 6(max|e_j| + χ·max|c|) + 1.5·P·χ) a bound
on the fastest local rate; a step with τ·r > 5 (the RK4 limit of the half-step) is taken
at τ = 5/r, so a given dt is capped once the solute makes r grow. Controls: "fixed";
"levels" (paper §4: dt₀, dt₀/2, /4, /8 as the mean |E_d| on contact nodes crosses the three
thresholds); "change" (step rejected and shrunk when max|Δη| exceeds ``max_change``, grown
back towards dt₀ otherwise).

=======  ======================================================
symbol   meaning
=======  ======================================================
P, N, Q  phase variables, nodes, probe points
η_j      order parameters, 1;  c  solute, 1
e_j      tilt (Sources.tilt), J/m³
E_d      source energy density, J/m³
τ, r     step s; local rate bound 1/s
=======  ======================================================
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numba
import numpy as np

from pfdem.config import PhaseFieldParams
from pfdem.phasefield.integrators import (
    diffuse_eta,
    diffuse_solute,
    diffusion_factor,
    largest_change,
    react,
)
from pfdem.phasefield.mesh import Context, Diffusion
from pfdem.state import Fields

STABLE_RATE_STEP = 5.0  # τ·r above which the RK4 reaction half-steps are unstable
MAX_REJECTIONS = 30
# below this many nodal values (variables × nodes) the fields advance on one thread: waking a
# second costs more than it saves (45 acid patches of 136², 8.3e5 values: 0.22 s on one
# thread and on two; 450 patches: 3.1 s and 2.3 s; a 101² two-grain mesh: 1.4 ms and 4.0 ms
# a step); the result is the same bit for bit either way
PARALLEL_VALUES = 2_000_000


class PhaseFieldError(ValueError):
    """Bad phase-field input or a step that cannot be taken; the message names the step."""


@dataclass(frozen=True, slots=True)
class Sources:
    """What drives the fields during one interval (fixed over it).

    tilt : (P, N), (N,), (P,) or scalar, J/m³ — e_j, the coefficient of η_j²(3−2η_j) in E_d:
        the dissolution energy (acid) or E_mec (pressure solution) map.
    diffusion : the solute operator of the κ_c map (:func:`assemble_diffusion`); required in
        mode "pressure_solution", None in mode "acid".
    """

    tilt: np.ndarray
    diffusion: Diffusion | None = None


@dataclass(frozen=True, slots=True)
class Diagnostics:
    """Per-step series (S accepted steps) and end-of-interval integrals and probe values."""

    time: np.ndarray  # (S,) s      elapsed time at the end of each step
    dt: np.ndarray  # (S,) s
    max_change: np.ndarray  # (S,) 1   max |Δη| over nodes and variables in the step
    contact_energy: np.ndarray  # (S,) J/m³  mean |E_d| on contact nodes (0 if none); empty
    # in mode "acid" unless the control is "levels"
    solute_stages: np.ndarray  # (S,) int  RKC stages of the solute diffusion
    rejected: int  # steps rejected by the "change" control
    eta_integral: np.ndarray  # (P,) m²  ∫η_j
    solute_integral: float  # m²  ∫c
    total_integral: float  # m²  Σ∫η_j + ∫c (conserved in mode pressure_solution)
    mass_drift: float  # 1  relative change of total_integral over the interval
    probe_energy: np.ndarray  # (Q,) J/m³  E_d at the probe points
    probe_mechanical: np.ndarray  # (Q,) J/m³  Σ_j e_j η_j²(3−2η_j)
    probe_chemical: np.ndarray  # (Q,) J/m³  χ c Σ_j η_j²(3−2η_j)


def _interp(eta: np.ndarray) -> np.ndarray:
    return eta * eta * (3.0 - 2.0 * eta)


def energies(
    fields: Fields, sources: Sources, params: PhaseFieldParams
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Nodal E_d, its mechanical/acid part Σ e_j p(η_j) and chemical part χ c Σ p(η_j), J/m³.

    p(η) = η²(3−2η); E_d = mechanical − chemical; each (N,).
    """
    eta = np.asarray(fields.eta, float)
    tilt = _tilt(sources.tilt, eta.shape, "sources.tilt")
    p = _interp(eta)
    mech = np.einsum("jn,jn->n", tilt, p)
    chi = params.chemical_coefficient if params.mode == "pressure_solution" else 0.0
    chem = chi * np.asarray(fields.c, float) * p.sum(axis=0)
    return mech - chem, mech, chem


def contact_nodes(eta: np.ndarray) -> np.ndarray:
    """(N,) bool: nodes where at least two order parameters exceed ½ (eta (P, N))."""
    return np.count_nonzero(np.asarray(eta) > 0.5, axis=0) >= 2


def _contact_energy(eta, c, tilt, chi) -> float:
    mask = contact_nodes(eta)
    if not mask.any():
        return 0.0
    p = _interp(eta[:, mask])
    ed = np.einsum("jn,jn->n", tilt[:, mask], p) - chi * c[mask] * p.sum(axis=0)
    return float(np.mean(np.abs(ed)))


def contact_energy(fields: Fields, sources: Sources, params: PhaseFieldParams) -> float:
    """Mean |E_d| over the contact nodes (paper §4 indicator), J/m³; 0 without contact."""
    eta = np.asarray(fields.eta, float)
    tilt = _tilt(sources.tilt, eta.shape, "sources.tilt")
    chi = params.chemical_coefficient if params.mode == "pressure_solution" else 0.0
    return _contact_energy(eta, np.asarray(fields.c, float), tilt, chi)


def _tilt(tilt, shape: tuple[int, int], name: str) -> np.ndarray:
    p, n = shape
    t = np.asarray(tilt, dtype=float)
    if t.ndim == 1 and t.size == p and p != n:
        t = t[:, None]
    try:
        out = np.broadcast_to(t, (p, n))
    except ValueError:
        raise PhaseFieldError(
            f"{name} has shape {t.shape}; expected ({p}, {n}), ({n},), ({p},) or a scalar"
        ) from None
    if not np.all(np.isfinite(out)):
        raise PhaseFieldError(f"{name} contains non-finite values")
    return np.ascontiguousarray(out)


def _rate(params: PhaseFieldParams, n_var: int, tilt_max: float, c_max: float) -> float:
    """Bound r on |∂(dη/dt)/∂η| of the local terms, 1/s."""
    chi = params.chemical_coefficient if params.mode == "pressure_solution" else 0.0
    return params.mobility * (
        32.0 * params.barrier_height + 6.0 * (tilt_max + chi * c_max) + 1.5 * n_var * chi
    )


def time_step(fields: Fields, sources: Sources, params: PhaseFieldParams) -> float:
    """The automatic step dt_factor / r for these fields and sources, s."""
    eta = np.asarray(fields.eta, float)
    tilt = _tilt(sources.tilt, eta.shape, "sources.tilt")
    c_max = float(np.max(np.abs(fields.c))) if np.size(fields.c) else 0.0
    return params.dt_factor / _rate(params, eta.shape[0], float(np.max(np.abs(tilt))), c_max)


def _check_inputs(fields: Fields, sources: Sources, ctx: Context, params: PhaseFieldParams):
    eta = np.asarray(fields.eta, dtype=float)
    if eta.ndim != 2 or eta.shape[1] != ctx.n_nodes or eta.shape[0] < 1:
        raise PhaseFieldError(f"fields.eta must have shape (P, {ctx.n_nodes}), got {eta.shape}")
    c = np.asarray(fields.c, dtype=float)
    if c.shape != (ctx.n_nodes,):
        raise PhaseFieldError(f"fields.c must have shape ({ctx.n_nodes},), got {c.shape}")
    for name, a in (("fields.eta", eta), ("fields.c", c)):
        if not np.all(np.isfinite(a)):
            raise PhaseFieldError(f"{name} contains non-finite values")
    solute = params.mode == "pressure_solution"
    if solute and sources.diffusion is None:
        raise PhaseFieldError("mode 'pressure_solution' needs sources.diffusion (the κ_c map)")
    if not solute and sources.diffusion is not None:
        raise PhaseFieldError("mode 'acid' has no solute equation: sources.diffusion must be None")
    if solute and sources.diffusion.n_nodes != ctx.n_nodes:
        raise PhaseFieldError("sources.diffusion was assembled on another mesh")
    tilt = _tilt(sources.tilt, eta.shape, "sources.tilt")
    return np.array(eta, order="C"), np.array(c), tilt, solute


def _total(ctx: Context, eta: np.ndarray, c: np.ndarray, solute: bool) -> float:
    nodal = eta.sum(axis=0) + c if solute else eta.sum(axis=0)
    return float((ctx.mass * nodal).sum())


def advance(
    fields: Fields,
    sources: Sources,
    ctx: Context,
    params: PhaseFieldParams,
    *,
    duration: float | None = None,
    n_steps: int | None = None,
) -> tuple[Fields, Diagnostics]:
    """Advance the fields over ``duration`` (s) or ``n_steps`` accepted steps.

    Parameters
    ----------
    fields : eta (P, N), c (N,) on ``ctx``'s nodes (image order); c is returned unchanged in
        mode "acid".
    sources : tilt map and (pressure solution) solute operator, fixed over the interval.

    Returns the new :class:`Fields` (owner carried over) and the :class:`Diagnostics`.
    A step longer than the reaction half-steps' stability limit 5/r is taken at that limit.
    Raises :class:`PhaseFieldError` naming the step when a result is not finite or the
    "change" control cannot find an acceptable step.
    """
    if (duration is None) == (n_steps is None):
        raise PhaseFieldError("give exactly one of duration (s) and n_steps")
    if duration is not None and not (math.isfinite(duration) and duration > 0.0):
        raise PhaseFieldError(f"duration must be a positive finite time, got {duration}")
    if n_steps is not None and int(n_steps) < 1:
        raise PhaseFieldError(f"n_steps must be at least 1, got {n_steps}")
    threads = numba.get_num_threads()
    numba.set_num_threads(threads if np.size(fields.eta) >= PARALLEL_VALUES else 1)
    try:
        return _advance(fields, sources, ctx, params, duration, n_steps)
    finally:
        numba.set_num_threads(threads)


def _advance(fields, sources, ctx, params, duration, n_steps):
    eta, c, tilt, solute = _check_inputs(fields, sources, ctx, params)
    n_var = eta.shape[0]
    chi = params.chemical_coefficient if solute else 0.0
    tilt_max = float(np.max(np.abs(tilt)))
    dt0 = params.dt or params.dt_factor / _rate(params, n_var, tilt_max, float(np.abs(c).max()))
    if params.dt_control == "fixed" and duration is not None:
        dt0 = duration / math.ceil(duration / dt0 * (1.0 - 1e-12))
    total0 = _total(ctx, eta, c, solute)
    lk = params.mobility * params.gradient_coefficient
    cached: dict[float, np.ndarray] = {}
    record: dict[str, list] = {k: [] for k in ("time", "dt", "change", "energy", "stages")}
    rejected, t, step, dt_next = 0, 0.0, 0, dt0
    # the paper's §4 indicator, on the nodes that two grains share: of use in mode
    # pressure_solution and to the "levels" control; acid patches lay every grain on one lattice
    # without contact, where it would cost a pass over all their values every step
    indicator = solute or params.dt_control == "levels"

    while (step < n_steps) if n_steps is not None else (t < duration * (1.0 - 1e-12)):
        step += 1
        if params.dt_control == "levels":
            indicator = record["energy"][-1] if step > 1 else _contact_energy(eta, c, tilt, chi)
            level = np.searchsorted(params.level_thresholds, indicator, side="right")
            dt = dt0 / 2.0 ** int(level)
        else:
            dt = dt_next
        if duration is not None:
            dt = min(dt, duration - t)
        for _ in range(MAX_REJECTIONS + 1):
            rate = _rate(params, n_var, tilt_max, float(np.abs(c).max()) if solute else 0.0)
            # the bound follows the fields (it grows with the solute): a step beyond it is
            # taken at it, so a run outlives the moment its fixed dt stops being stable; the
            # steps before are the same bit for bit, and the records' dt show the ones capped
            dt = min(dt, STABLE_RATE_STEP / rate)
            if dt not in cached:
                cached.clear()
                cached[dt] = diffusion_factor(ctx.eigenvalues, lk, dt)
            new_eta, new_c, stages = _step(
                eta, c, tilt, ctx, params, sources.diffusion, dt, cached[dt], solute
            )
            change, finite = largest_change(new_eta, eta)
            if not (finite and np.isfinite(new_c.sum())):
                raise PhaseFieldError(
                    f"step {step}: the fields became non-finite (dt = {dt:.4g} s)"
                )
            change = float(change)
            if params.dt_control != "change" or change <= params.max_change:
                break
            rejected += 1
            dt *= max(0.1, 0.9 * params.max_change / change)
        else:
            raise PhaseFieldError(
                f"step {step}: no step keeps max |Δη| ≤ {params.max_change} after "
                f"{MAX_REJECTIONS} reductions (last dt = {dt:.4g} s)"
            )
        if params.dt_control == "change":
            grow = 2.0 if change == 0.0 else min(2.0, 0.9 * params.max_change / change)
            dt_next = min(dt0, dt * grow)
        eta, c, t = new_eta, new_c, t + dt
        record["time"].append(t)
        record["dt"].append(dt)
        record["change"].append(change)
        if indicator:
            record["energy"].append(_contact_energy(eta, c, tilt, chi))
        record["stages"].append(stages)

    new_fields = dataclasses.replace(fields, eta=eta, c=c if solute else np.array(fields.c))
    return new_fields, _diagnostics(new_fields, sources, ctx, params, record, rejected, total0)


def _step(eta, c, tilt, ctx, params, op, dt, factor, solute):
    """One Strang step R(τ/2) D(τ) R(τ/2) on copies of (eta, c); returns them and RKC stages."""
    eta = eta.copy()
    c = c.copy()
    chi, lm, h = params.chemical_coefficient, params.mobility, params.barrier_height
    react(eta, c, tilt, chi, lm, h, 0.5 * dt, solute)
    before = eta.sum(axis=0) if solute else None
    eta = diffuse_eta(eta.reshape(eta.shape[0], *ctx.shape), factor).reshape(eta.shape)
    stages = 0
    if solute:
        half = 0.5 * (eta.sum(axis=0) - before)
        c -= half
        stages = diffuse_solute(c, op, dt)
        c -= half
    react(eta, c, tilt, chi, lm, h, 0.5 * dt, solute)
    return eta, c, stages


def _diagnostics(fields, sources, ctx, params, record, rejected, total0) -> Diagnostics:
    solute = params.mode == "pressure_solution"
    eta, c = fields.eta, fields.c
    eta_int = (eta * ctx.mass).sum(axis=1)
    c_int = float((ctx.mass * c).sum()) if solute else 0.0
    total = float(eta_int.sum() + c_int)
    e_d, mech, chem = energies(fields, sources, params)
    return Diagnostics(
        time=np.array(record["time"]),
        dt=np.array(record["dt"]),
        max_change=np.array(record["change"]),
        contact_energy=np.array(record["energy"]),
        solute_stages=np.array(record["stages"], dtype=int),
        rejected=rejected,
        eta_integral=eta_int,
        solute_integral=c_int,
        total_integral=total,
        mass_drift=(total - total0) / total0 if total0 != 0.0 else total - total0,
        probe_energy=ctx.probes @ e_d,
        probe_mechanical=ctx.probes @ mech,
        probe_chemical=ctx.probes @ chem,
    )
