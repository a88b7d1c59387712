"""Allen–Cahn + solute advance against closed forms and invariants (pfdem.phasefield.solver)."""

from __future__ import annotations

import dataclasses
import math

import numba
import numpy as np
import pytest
from scipy.ndimage import binary_dilation, binary_erosion
from scipy.optimize import curve_fit

import pfdem.phasefield as pf
from pfdem.config import PhaseFieldParams
from pfdem.state import Fields

# dimensionless-looking SI set: w_slope = √(κ/2h) ≈ 0.71 µm, relaxation time 1/(32Lh) = 1/32 s
UNIT = PhaseFieldParams(mobility=1.0, gradient_coefficient=1e-12, barrier_height=1.0)
W = pf.slope_width(UNIT.gradient_coefficient, UNIT.barrier_height)


def _strip(npw: float, params: PhaseFieldParams, length: float = 40.0):
    """Quasi-1D strip (3 node rows, zero flux), node spacing w_slope/npw."""
    dx = W / npw
    nx = int(round(length * W / dx)) + 1
    return pf.setup((0.0, (nx - 1) * dx, 0.0, 2 * dx), params, shape=(3, nx))


def _one(eta: np.ndarray, ctx) -> Fields:
    return Fields(eta=eta[None], c=np.zeros(ctx.n_nodes), owner=np.array([0]))


def _front(npw: float, tilt_over_h: float = 1.0, dt_factor: float = 0.2):
    """Planar front: measured velocity / exact − 1 and the profile-shape error."""
    params = dataclasses.replace(UNIT, dt_factor=dt_factor)
    k, h, lm = params.gradient_coefficient, params.barrier_height, params.mobility
    e = tilt_over_h * h
    v = pf.front_velocity(lm, k, h, e)
    ctx = _strip(npw, params)
    x0 = 0.7 * ctx.xs[-1]
    fields = _one(pf.profile(ctx.x[:, 0] - x0, k, h), ctx)
    sources = pf.Sources(tilt=e)
    settle, travel = 2 * W / abs(v), 8 * W / abs(v)
    fields, d0 = pf.advance(fields, sources, ctx, params, duration=settle)
    fields, d1 = pf.advance(fields, sources, ctx, params, duration=travel)
    height = ctx.ys[-1]
    measured = (d1.eta_integral[0] - d0.eta_integral[0]) / height / travel
    row = pf.to_image(ctx, fields.eta[0])[1]
    x_half = np.interp(0.5, row[::-1], ctx.xs[::-1])
    shape_error = np.max(np.abs(row - pf.profile(ctx.xs - x_half, k, h)))
    return measured / v - 1.0, shape_error


@pytest.mark.parametrize(("npw", "bound"), [(4, 0.03), (8, 0.01)])
def test_planar_front_velocity_at_default_step(npw, bound):
    """Travelling wave v = −(3/(2√2))·L·e·√(κ/h) (e = h < 16h/3) at the default time step:
    within 3 % at 4 nodes per w_slope, 1 % at 8 (measured −2.66 %, −0.66 %); the profile keeps
    the exact shape ½[1 − tanh(√(8h/κ)(x − x_f))]."""
    error, shape = _front(npw)
    assert abs(error) < bound
    assert shape < {4: 0.02, 8: 0.005}[npw]


def test_planar_front_converges_at_second_order():
    """Refining space and time together (dt ∝ dx), the velocity error falls as O(dx²)."""
    errors = [abs(_front(npw, dt_factor=0.8 / npw)[0]) for npw in (4, 8, 16)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders > 1.8), orders


def test_equilibrium_profile_stays_and_has_the_slope_width():
    """Without source the tanh profile is stationary (front drift < 1e-6 w over 400 relaxation
    times) and its fitted w_slope is √(κ/2h) within 1 % (8 nodes per w_slope)."""
    ctx = _strip(8, UNIT, length=30.0)
    k, h = UNIT.gradient_coefficient, UNIT.barrier_height
    x0 = 0.5 * ctx.xs[-1] + 0.3 * ctx.spacing[0]
    fields = _one(pf.profile(ctx.x[:, 0] - x0, k, h), ctx)
    height = ctx.ys[-1]
    start = fields.eta[0] @ ctx.mass / height
    fields, diag = pf.advance(fields, pf.Sources(tilt=0.0), ctx, UNIT, duration=400 / (32 * h))
    assert abs(diag.eta_integral[0] / height - start) < 1e-6 * W
    row = pf.to_image(ctx, fields.eta[0])[1]
    (_, width), _ = curve_fit(
        lambda x, a, w: 0.5 * (1 - np.tanh(2 * (x - a) / w)), ctx.xs, row, p0=(x0, W)
    )
    assert width == pytest.approx(W, rel=0.01)


def test_dissolving_disc_area_rate_includes_curvature():
    """A disc dissolves at dA/dt = −2π(R|v| + Lκ) within 2 % at 201² (quarter disc with
    zero-flux symmetry); without the curvature term Lκ the rate would be off by > 30 %."""
    k, h, lm = UNIT.gradient_coefficient, UNIT.barrier_height, UNIT.mobility
    radius = 20 * W
    e = 2.85 * lm * k / radius / (1.5 / math.sqrt(2) * lm * math.sqrt(k / h))  # R|v| ≈ 2.85 Lκ
    v = abs(pf.front_velocity(lm, k, h, e))
    side = radius + 8 * W
    ctx = pf.setup((0.0, side, 0.0, side), UNIT, shape=(201, 201))
    r = np.hypot(ctx.x[:, 0], ctx.x[:, 1])
    fields = _one(pf.profile(r - radius, k, h), ctx)
    sources = pf.Sources(tilt=e)
    span = W / (v + lm * k / radius)
    fields, d0 = pf.advance(fields, sources, ctx, UNIT, duration=0.3 * span)
    fields, d1 = pf.advance(fields, sources, ctx, UNIT, duration=span)
    a0, a1 = 4 * d0.eta_integral[0], 4 * d1.eta_integral[0]
    rate = (a1 - a0) / span
    mean_radius = math.sqrt(0.5 * (a0 + a1) / math.pi)
    assert rate == pytest.approx(-2 * math.pi * (mean_radius * v + lm * k), rel=0.02)
    assert abs(rate / (-2 * math.pi * mean_radius * v) - 1) > 0.3


def _two_grains(n: int, params: PhaseFieldParams, tilt_scale: float):
    """Two discs overlapping at the centre; κ_c map by the paper's rule (pore or contact,
    dilated by 3×3), so κ_c = 0 inside each single grain."""
    side = (n - 1) * W / 5
    ctx = pf.setup((0.0, side, 0.0, side), params, shape=(n, n), probes=[[side / 2, side / 2]])
    radius = 0.2 * side
    centres = np.array([[side / 2 - 0.9 * radius, side / 2], [side / 2 + 0.9 * radius, side / 2]])
    dist = np.linalg.norm(ctx.x[None] - centres[:, None], axis=-1)
    k, h = params.gradient_coefficient, params.barrier_height
    eta = pf.profile(dist - radius, k, h)
    above = np.count_nonzero(eta > 0.5, axis=0)
    on = binary_dilation(pf.to_image(ctx, above != 1), np.ones((3, 3), bool))
    kappa_c = params.solute_diffusivity * pf.to_nodal(ctx, on.astype(float))
    tilt = tilt_scale * h * (0.2 + np.minimum(eta[0], eta[1]))
    sources = pf.Sources(tilt=tilt, diffusion=pf.assemble_diffusion(ctx, kappa_c))
    fields = Fields(eta=eta, c=np.zeros(ctx.n_nodes), owner=np.array([3, 7]))
    return ctx, fields, sources, on


def test_mass_is_conserved_to_round_off_and_solute_stays_out_of_grains(readonly):
    """Σ∫η_j + ∫c drifts < 1e-10 (relative) over 200 steps with zero flux and a heterogeneous
    κ_c, while the grains lose > 20 % of their mass. Where κ_c = 0 all around a node (grain
    interiors), no solute diffuses in or out: there c = c₀ − ΣΔη_j exactly, whereas with a
    uniform κ_c the same nodes fill with diffused solute."""
    params = dataclasses.replace(
        UNIT, mode="pressure_solution", solute_diffusivity=2e-11, chemical_coefficient=0.5
    )
    ctx, fields, sources, on = _two_grains(101, params, tilt_scale=4.0)
    readonly(fields.eta, fields.c)
    start = fields.eta @ ctx.mass
    new, diag = pf.advance(fields, sources, ctx, params, n_steps=200)
    assert abs(diag.mass_drift) < 1e-10
    assert np.all(diag.eta_integral < 0.8 * start)
    assert diag.solute_integral > 0.2 * start.sum()
    assert np.array_equal(new.owner, fields.owner)

    closed = np.ones(ctx.n_nodes, bool)
    closed[sources.diffusion.active] = False
    assert np.all(pf.to_image(ctx, closed)[binary_erosion(~on, np.ones((3, 3), bool))])
    assert np.count_nonzero(closed & (new.eta.max(0) > 0.99)) > 200  # grain interiors
    local = fields.c - (new.eta - fields.eta).sum(axis=0)
    assert np.max(np.abs(new.c - local)[closed]) < 1e-12
    uniform = pf.assemble_diffusion(ctx, np.full(ctx.n_nodes, params.solute_diffusivity))
    leaky, _ = pf.advance(
        fields, dataclasses.replace(sources, diffusion=uniform), ctx, params, n_steps=200
    )
    local = fields.c - (leaky.eta - fields.eta).sum(axis=0)
    assert np.max(np.abs(leaky.c - local)[closed]) > 0.1 * leaky.c.max()


def test_solute_cosine_mode_decays_at_the_diffusion_rate():
    """With uniform κ_c and no grains, c = 1 + cos(πx/ℓ) decays as exp(−κ_c(π/ℓ)²t) (within
    0.1 %) while ∫c stays fixed: the RKC solute diffusion and the Q1 operator are consistent."""
    params = dataclasses.replace(UNIT, mode="pressure_solution", solute_diffusivity=1e-10)
    ell = 20 * W
    ctx = pf.setup((0.0, ell, 0.0, 3 * W), params)
    c0 = 1.0 + np.cos(np.pi * ctx.x[:, 0] / ell)
    fields = Fields(eta=np.zeros((1, ctx.n_nodes)), c=c0, owner=np.array([-1]))
    op = pf.assemble_diffusion(ctx, np.full(ctx.n_nodes, params.solute_diffusivity))
    rate = params.solute_diffusivity * (np.pi / ell) ** 2
    new, diag = pf.advance(
        fields, pf.Sources(tilt=0.0, diffusion=op), ctx, params, duration=1.0 / rate
    )
    amplitude = np.polyfit(np.cos(np.pi * ctx.x[:, 0] / ell), new.c, 1)[0]
    assert amplitude == pytest.approx(math.exp(-1.0), rel=1e-3)
    assert abs(diag.mass_drift) < 1e-12
    assert diag.solute_stages.max() > 2  # the stiff case: several Chebyshev stages


def test_paper_levels_halve_the_step_with_the_contact_energy():
    """dt = dt₀, dt₀/2, dt₀/4, dt₀/8 as the mean |E_d| on contact nodes passes the thresholds
    (E_d is linear in the tilt while c = 0, so scaling the tilt walks through the levels)."""
    base = dataclasses.replace(UNIT, mode="pressure_solution", solute_diffusivity=1e-11)
    ctx, fields, sources, _ = _two_grains(61, base, tilt_scale=0.0)
    unit_energy = pf.contact_energy(fields, dataclasses.replace(sources, tilt=1.0), base)
    twice = pf.contact_energy(fields, dataclasses.replace(sources, tilt=2.0), base)
    eta = fields.eta
    contact = np.count_nonzero(eta > 0.5, axis=0) >= 2  # both grains' η above ½
    assert contact.sum() > 0
    # E_d = Σ_j tilt·η_j²(3 − 2η_j) with c = 0 (paper §4), averaged over the contact nodes
    expected = np.mean(np.sum(eta**2 * (3 - 2 * eta), axis=0)[contact])
    assert unit_energy == pytest.approx(expected, rel=1e-12)
    assert twice == pytest.approx(2 * unit_energy, rel=1e-12)
    dt0 = 1e-3
    params = dataclasses.replace(
        base,
        dt=dt0,
        dt_control="levels",
        level_thresholds=tuple(unit_energy * np.array([0.05, 0.2, 0.5])),
    )
    for level, scale in enumerate((0.01, 0.1, 0.3, 1.0)):
        src = dataclasses.replace(sources, tilt=scale)
        _, diag = pf.advance(fields, src, ctx, params, n_steps=1)
        assert diag.dt[0] == pytest.approx(dt0 / 2**level)


def test_change_control_limits_the_largest_update():
    """The "change" control keeps max |Δη| ≤ max_change on every accepted step, shrinking the
    step below dt₀ where the fronts move fast."""
    params = dataclasses.replace(UNIT, dt=0.02, dt_control="change", max_change=0.01)
    ctx = _strip(8, params, length=20.0)
    fields = _one(pf.profile(ctx.x[:, 0] - 10 * W, 1e-12, 1.0), ctx)
    _, diag = pf.advance(fields, pf.Sources(tilt=4.0), ctx, params, duration=0.5)
    assert np.all(diag.max_change <= 0.01)
    assert diag.dt.max() <= 0.02 and diag.dt.min() < 0.01
    assert diag.time[-1] == pytest.approx(0.5)


def test_acid_mode_leaves_the_solute_untouched():
    """Mode acid has no solute equation: c comes back unchanged, η still dissolves."""
    ctx = _strip(8, UNIT, length=20.0)
    fields = _one(pf.profile(ctx.x[:, 0] - 10 * W, 1e-12, 1.0), ctx)
    fields = dataclasses.replace(fields, c=np.full(ctx.n_nodes, 0.25))
    new, diag = pf.advance(fields, pf.Sources(tilt=1.0), ctx, UNIT, n_steps=50)
    assert np.array_equal(new.c, fields.c)
    assert diag.eta_integral[0] < fields.eta[0] @ ctx.mass


def test_a_step_beyond_the_stability_limit_is_taken_at_it_and_bad_input_is_refused():
    """A given dt beyond the reaction half-steps' limit 5/r is capped at it: the same fields
    bit for bit as that dt given, and still a front. Non-finite or misshaped input and a
    mode/source mismatch are refused before any step."""
    ctx = _strip(8, UNIT, length=10.0)
    fields = _one(pf.profile(ctx.x[:, 0] - 5 * W, 1e-12, 1.0), ctx)
    too_big = dataclasses.replace(UNIT, dt=1.0)
    capped, diag = pf.advance(fields, pf.Sources(tilt=0.0), ctx, too_big, n_steps=3)
    limit = 5.0 / (UNIT.mobility * 32.0 * UNIT.barrier_height)  # r of one η, no tilt, no c
    np.testing.assert_array_equal(diag.dt, [limit] * 3)
    given, _ = pf.advance(
        fields, pf.Sources(tilt=0.0), ctx, dataclasses.replace(UNIT, dt=limit), n_steps=3
    )
    np.testing.assert_array_equal(capped.eta, given.eta)
    assert capped.eta.min() < 0.01 and capped.eta.max() > 0.99
    bad = dataclasses.replace(fields, eta=np.where(ctx.x[:, 0] > 5 * W, np.nan, 1.0)[None])
    with pytest.raises(pf.PhaseFieldError, match="fields.eta contains non-finite"):
        pf.advance(bad, pf.Sources(tilt=0.0), ctx, UNIT, n_steps=1)
    with pytest.raises(pf.PhaseFieldError, match="sources.tilt contains non-finite"):
        pf.advance(fields, pf.Sources(tilt=np.inf), ctx, UNIT, n_steps=1)
    with pytest.raises(pf.PhaseFieldError, match="sources.tilt has shape"):
        pf.advance(fields, pf.Sources(tilt=np.ones(5)), ctx, UNIT, n_steps=1)
    solute = dataclasses.replace(UNIT, mode="pressure_solution")
    with pytest.raises(pf.PhaseFieldError, match="needs sources.diffusion"):
        pf.advance(fields, pf.Sources(tilt=0.0), ctx, solute, n_steps=1)
    with pytest.raises(pf.PhaseFieldError, match="exactly one of"):
        pf.advance(fields, pf.Sources(tilt=0.0), ctx, UNIT)


def test_diagnostics_probe_energies_and_contact_nodes():
    """Probe values of E_d and its parts equal the nodal formulas sampled at the point;
    contact nodes are where both η exceed ½."""
    params = dataclasses.replace(UNIT, mode="pressure_solution", solute_diffusivity=1e-11)
    ctx, fields, sources, _ = _two_grains(61, params, tilt_scale=1.0)
    fields = dataclasses.replace(fields, c=np.full(ctx.n_nodes, 0.1))
    new, diag = pf.advance(fields, sources, ctx, params, n_steps=1)
    e_d, mech, chem = pf.energies(new, sources, params)
    assert np.allclose(diag.probe_energy, ctx.probes @ e_d)
    assert np.allclose(e_d, mech - chem)
    assert np.allclose(diag.probe_mechanical - diag.probe_chemical, diag.probe_energy)
    mask = pf.contact_nodes(new.eta)
    assert np.array_equal(mask, (new.eta[0] > 0.5) & (new.eta[1] > 0.5))
    assert diag.contact_energy[-1] == pytest.approx(np.mean(np.abs(e_d[mask])))


def test_one_and_two_threads_give_the_same_fields_bit_for_bit(monkeypatch):
    """The reaction chunks and the DCT's 1-D transforms shared among threads: η and c after
    20 pressure-solution steps on a 101² mesh (three reaction chunks; threads forced on this
    small problem) are the same bits on one and on two threads."""
    import numba

    from pfdem.phasefield import solver

    monkeypatch.setattr(solver, "PARALLEL_VALUES", 0)
    params = dataclasses.replace(
        UNIT, mode="pressure_solution", solute_diffusivity=2e-11, chemical_coefficient=0.5
    )
    ctx, fields, sources, _ = _two_grains(101, params, tilt_scale=4.0)
    before, out = numba.get_num_threads(), []
    try:
        for threads in (1, min(2, numba.config.NUMBA_NUM_THREADS)):
            numba.set_num_threads(threads)
            new, _ = pf.advance(fields, sources, ctx, params, n_steps=20)
            out.append((new.eta.tobytes(), new.c.tobytes()))
    finally:
        numba.set_num_threads(before)
    assert out[0] == out[1]


def test_largest_change_is_numpys_maximum_and_sees_non_finite_values():
    """The step's max |Δη| (the "change" control) and its finiteness check run on numba's
    threads; a maximum taken in chunks must be numpy's to the bit, for 1 and 2 threads."""
    from pfdem.phasefield.integrators import largest_change

    rng = np.random.default_rng(5)
    old = rng.random((3, 10_001))
    new = old + rng.normal(0.0, 1e-3, old.shape)
    try:
        for threads in (1, 2):
            numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
            change, finite = largest_change(new, old)
            assert finite and change == np.max(np.abs(new - old))
    finally:
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    new[2, 9_999] = np.nan
    assert not largest_change(new, old)[1]
