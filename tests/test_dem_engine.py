"""DEM stages: collisions, statics, friction, energy, Verlet rebuilds and bad input."""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest

from pfdem import dem
from pfdem.config import DEMParams, MaterialParams, SampleParams
from pfdem.dem import engine, kernels, sample
from pfdem.dem.laws import damping_coefficient, effective_moduli
from pfdem.geometry import polygon
from pfdem.state import Contacts, Packing, Walls

MAT = MaterialParams()
R = 350e-6
SIGMA = 4 / 3 * MAT.density * R
NO_WALLS = Walls(np.zeros((0, 2)), np.zeros(0), np.zeros(0, bool), np.zeros(0), np.zeros(0))


@pytest.fixture(scope="module")
def disk_packing():
    """A loaded 60-disk oedometer sample (first equilibrium only)."""
    return sample.generate(
        MAT,
        DEMParams(),
        np.random.default_rng(0),
        SampleParams(grains=60, dissolvable_fraction=0.15),
        discretise=False,
    ).stages[0]


def _two(kind, gap, v, rng=None):
    pos = np.array([[0.0, 0.0], [2 * R + gap, 0.0]])
    if kind == "disk":
        g = dem.disks(pos, np.array([R, R]), SIGMA, np.zeros(2, int))
    else:
        phase = (rng or np.random.default_rng(0)).uniform(0, 2 * np.pi / 80, 2)
        g = dem.polygons(polygon.disk(np.array([R, R]), 80, phase) + pos[:, None], SIGMA, [0, 0])
    return dataclasses.replace(g, velocity=np.array([[v / 2, 0.0], [-v / 2, 0.0]]))


def _collision_steps(g, v, params):
    """Steps for approach over the gap plus ten Hertz contact durations."""
    ystar = effective_moduli(MAT)[0]
    tc = 2.87 * ((g.mass[0] / 2) ** 2 / (R / 2 * ystar**2 * v)) ** 0.2
    dt = dem.time_step(g, MAT, params)[0]
    return int(10 * tc / dt) + 50


@pytest.mark.parametrize("e", [0.2, 0.5, 0.9])
@pytest.mark.parametrize("v", [0.01, 0.1, 1.0])
def test_restitution_of_head_on_disk_collision(e, v):
    """Binary head-on collision: −Δv_after/Δv_before = e within ±0.02 at any impact speed."""
    params = DEMParams(restitution=e, friction_grain_grain=0.0)
    g = _two("disk", 1e-9, v)
    s = dem.run(Packing(g, NO_WALLS, Contacts.empty()), MAT, params, _collision_steps(g, v, params))
    assert s.contacts.count == 0
    measured = (s.grains.velocity[1, 0] - s.grains.velocity[0, 0]) / v
    assert measured == pytest.approx(e, abs=0.02)


@pytest.mark.parametrize("e", [0.2, 0.5, 0.9])
def test_restitution_of_head_on_80gon_collision(e):
    """The same for 80-gons (random phases), normal component of the relative velocity."""
    params = DEMParams(restitution=e, friction_grain_grain=0.0)
    rng = np.random.default_rng(7)
    for v in (0.01, 1.0):
        g = _two("poly", 1e-9, v, rng)
        s = dem.run(
            Packing(g, NO_WALLS, Contacts.empty()), MAT, params, _collision_steps(g, v, params)
        )
        measured = (s.grains.velocity[1, 0] - s.grains.velocity[0, 0]) / v
        assert measured == pytest.approx(e, abs=0.02)


def test_far_grains_collide_after_verlet_rebuilds():
    """Grains starting 10 R apart still collide: the list is rebuilt as they move."""
    params = DEMParams(restitution=0.9, friction_grain_grain=0.0)
    g = _two("disk", 10 * R, 20.0)
    s = dem.run(Packing(g, NO_WALLS, Contacts.empty()), MAT, params, 6000)
    assert s.grains.velocity[1, 0] > 0.0 > s.grains.velocity[0, 0]
    assert s.rebuilds > 6000 // params.stability_window


def _stack(kind, gravity):
    """One grain on the bottom wall and one on top of it, under gravity (0, −g)."""
    pos = np.array([[0.0, R], [0.0, 3 * R]])
    if kind == "disk":
        g = dem.disks(pos, np.array([R, R]), SIGMA, [0, 0])
    else:  # a face at the bottom and the top of both 80-gons
        g = dem.polygons(
            polygon.disk(np.array([R, R]), 80, math.pi / 80) + pos[:, None], SIGMA, [0, 0]
        )
    walls = dem.oedometer(-2 * R, 2 * R, 0.0, 10 * R, 0.0)
    walls = dataclasses.replace(walls, force_controlled=np.zeros(4, bool))
    params = DEMParams(gravity=(0.0, -gravity), restitution=0.5, kinetic_tolerance=1e-12)
    return g, walls, params


@pytest.mark.parametrize("kind", ["disk", "polygon"])
def test_static_hertz_overlaps_of_a_two_grain_stack(kind):
    """At rest: wall overlap (m₁+m₂)g = k_w δ^{3/2}, pair overlap m₂g = k δ^{3/2}; for 80-gons
    the circle overlaps differ from these by at most the discretisation bound. Both come to
    rest (E_k < 1e-12 E_el): an 80-gon does not rock on its face."""
    g, walls, params = _stack(kind, 1e4)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        s = dem.relax(Packing(g, walls, Contacts.empty()), MAT, params, max_steps=100000)
    assert s.converged
    ygg, _, ygw, _ = effective_moduli(MAT)
    m = s.grains.mass
    k_pair = 4 / 3 * ygg * math.sqrt(R / 2)
    k_wall = 4 / 3 * ygw * math.sqrt(R)
    d_pair = (m[1] * 1e4 / k_pair) ** (2 / 3)
    d_wall = ((m[0] + m[1]) * 1e4 / k_wall) ** (2 / 3)
    y = s.grains.position[:, 1]
    geo_wall, geo_pair = R - y[0], 2 * R - (y[1] - y[0])
    if kind == "disk":
        assert geo_wall == pytest.approx(d_wall, rel=0.01)
        assert geo_pair == pytest.approx(d_pair, rel=0.01)
    else:  # faces of inscribed 80-gons lie R(1 − cos π/80) inside the circles
        flat = R * (1 - math.cos(math.pi / 80))
        assert 0.0 <= geo_wall - d_wall <= flat * 1.01
        assert 0.0 <= geo_pair - d_pair <= 2 * flat * 1.01
        assert np.sort(s.contacts.overlap) == pytest.approx(np.sort([d_pair, d_wall]), rel=0.01)


@pytest.mark.parametrize("tilt", [0.02, 0.3])
def test_tilted_square_lands_flat_and_comes_to_rest(tilt):
    """A square of 80 vertices (20 collinear per side) set down on a corner with a tilt
    settles on its face: relax converges (E_k < 1e-12 E_el), the face is flat and the wall
    carries the weight m·g."""
    side = R * math.sqrt(math.pi)
    lift = 0.5 * side * (math.cos(tilt) + math.sin(tilt)) * 1.001
    g = dem.polygons(
        polygon.square(np.array([side]), 80, tilt) + np.array([[0.0, lift]]), SIGMA, [0]
    )
    walls = dem.oedometer(-2 * R, 2 * R, 0.0, 10 * R, 0.0)
    walls = dataclasses.replace(walls, force_controlled=np.zeros(4, bool))
    params = DEMParams(gravity=(0.0, -1e4), restitution=0.5, kinetic_tolerance=1e-12)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        s = dem.relax(Packing(g, walls, Contacts.empty()), MAT, params, max_steps=50000)
    assert s.converged
    assert s.grains.angle[0] + tilt == pytest.approx(0.0, abs=1e-6)
    assert s.walls.force[2] == pytest.approx(g.mass[0] * 1e4, rel=1e-4)


def test_square_pressed_flat_on_a_wall_comes_to_rest():
    """An 80-vertex square pressed onto a wall to δ ≈ 2.7 % of its side (as under the
    oedometer load) settles flat with a steady wall force m·g. With the smoothing length a
    fixed fraction of R* only (overlap_smoothing 0) the force jumps between the two corners of
    the face: the square rocks at the stability limit of the integrator and never settles."""
    tilt, g_acc = 0.01, 3e8
    side = R * math.sqrt(math.pi)
    lift = 0.5 * side * (math.cos(tilt) + math.sin(tilt)) * 1.001
    g = dem.polygons(
        polygon.square(np.array([side]), 80, tilt) + np.array([[0.0, lift]]), SIGMA, [0]
    )
    walls = dataclasses.replace(
        dem.oedometer(-2 * R, 2 * R, 0.0, 10 * R, 0.0), force_controlled=np.zeros(4, bool)
    )
    motion = {}
    for smoothing in (DEMParams().overlap_smoothing, 0.0):
        params = DEMParams(gravity=(0.0, -g_acc), overlap_smoothing=smoothing)
        s = dem.run(Packing(g, walls, Contacts.empty()), MAT, params, 20000)
        tr = s.trace
        motion[smoothing] = ((tr.kinetic + tr.rotational) / tr.elastic).max()
        if smoothing > 0.0:
            assert s.contacts.overlap.max() / side == pytest.approx(0.027, rel=0.05)
            assert s.grains.angle[0] + tilt == pytest.approx(0.0, abs=1e-9)
            assert np.ptp(tr.wall_force[:, 2]) == pytest.approx(0.0, abs=1e-9 * g.mass[0] * g_acc)
            assert tr.wall_force[-1, 2] == pytest.approx(g.mass[0] * g_acc, rel=1e-6)
    assert motion[DEMParams().overlap_smoothing] < 1e-12
    assert motion[0.0] > 1e-3


def test_sliding_on_a_frictional_wall_decelerates_at_mu_g():
    """A disk sliding on the bottom wall under gravity g decelerates at μ_gw·g (Coulomb)."""
    g_acc, mu, v0 = 1000.0, 0.4, 0.5
    params = DEMParams(gravity=(0.0, -g_acc), friction_grain_wall=mu)
    ygw = effective_moduli(MAT)[2]
    grains = dem.disks(np.array([[0.0, R]]), np.array([R]), SIGMA, [0])
    delta = (grains.mass[0] * g_acc / (4 / 3 * ygw * math.sqrt(R))) ** (2 / 3)
    grains = dataclasses.replace(
        grains, position=np.array([[0.0, R - delta]]), velocity=np.array([[v0, 0.0]])
    )
    walls = dataclasses.replace(
        dem.oedometer(-1.0, 1.0, 0.0, 1.0, 0.0), force_controlled=np.zeros(4, bool)
    )
    n = 4000
    s = dem.run(Packing(grains, walls, Contacts.empty()), MAT, params, n)
    decel = (v0 - s.grains.velocity[0, 0]) / (n * s.dt)
    assert decel == pytest.approx(mu * g_acc, rel=0.01)
    # still sliding; the friction torque μmgR spins it up clockwise at 2μg/R
    assert -s.grains.spin[0] * R == pytest.approx(2 * mu * g_acc * n * s.dt, rel=0.01)


def test_frictionless_elastic_packing_conserves_energy(disk_packing):
    """e = 1, μ = 0, fixed walls, disks: |E(10⁴ steps) − E(0)|/E(0) < 1e-3."""
    params = DEMParams(restitution=1.0, friction_grain_grain=0.0)
    g, w = _agitated(disk_packing)
    s0 = dem.run(Packing(g, w, Contacts.empty()), MAT, params, 1)
    e0 = s0.trace.kinetic[-1] + s0.trace.rotational[-1] + s0.trace.elastic[-1]
    s = dem.run(s0.packing, MAT, params, 10000)
    e1 = s.trace.kinetic[-1] + s.trace.rotational[-1] + s.trace.elastic[-1]
    assert abs(e1 - e0) / e0 < 1e-3


def test_frictionless_elastic_80gon_packing_conserves_energy(disk_packing):
    """The same packing as 80-gons (rotation free, torques from every contact):
    |E(10⁴ steps) − E(0)|/E(0) < 1e-3; the C¹ blend of the contact planes keeps the rotations
    from heating up where the penetrating vertex or the winning edge changes."""
    g, w = _agitated(disk_packing)
    phase = np.random.default_rng(2).uniform(0, 2 * np.pi / 80, g.count)
    outline = polygon.disk(g.radius, 80, phase) + g.position[:, None, :]
    pg = dataclasses.replace(dem.polygons(outline, g.density, g.kind), velocity=g.velocity)
    params = DEMParams(restitution=1.0, friction_grain_grain=0.0)
    s0 = dem.run(Packing(pg, w, Contacts.empty()), MAT, params, 1)
    e0 = s0.trace.kinetic[-1] + s0.trace.rotational[-1] + s0.trace.elastic[-1]
    s = dem.run(s0.packing, MAT, params, 10000)
    e1 = s.trace.kinetic[-1] + s.trace.rotational[-1] + s.trace.elastic[-1]
    assert abs(e1 - e0) / e0 < 1e-3
    assert s.trace.rotational[-1] > 1e-6 * e0  # the grains do turn


def _agitated(stage):
    rng = np.random.default_rng(1)
    g = dataclasses.replace(stage.grains, velocity=rng.normal(0, 0.05, (stage.grains.count, 2)))
    w = dataclasses.replace(stage.walls, force_controlled=np.zeros(4, bool))
    return g, w


def test_initial_overlap_above_limit_is_an_error_naming_the_grains():
    """Overlap of 0.5 R between grains 0 and 1 (limit 0.2 R) → DEMError naming both."""
    g = _two("disk", -0.5 * R, 0.0)
    with pytest.raises(dem.DEMError, match=r"grain 0 and grain 1"):
        dem.run(Packing(g, NO_WALLS, Contacts.empty()), MAT, DEMParams(), 1)


def test_a_deep_overlap_carried_by_a_contact_is_not_an_input_error():
    """The same 0.5 R overlap in the incoming contact list (the DEM's own state, e.g. a small
    dissolving grain in a force chain) is accepted and pushed apart."""
    g = _two("disk", -0.5 * R, 0.0)
    made = dem.run(
        Packing(g, NO_WALLS, Contacts.empty()),
        MAT,
        dataclasses.replace(DEMParams(), overlap_limit=1.0),
        1,
    )
    assert made.contacts.overlap[0] == pytest.approx(0.5 * R, rel=1e-2)
    after = dem.run(Packing(made.grains, NO_WALLS, made.contacts), MAT, DEMParams(), 3)
    assert after.contacts.overlap[0] < made.contacts.overlap[0]
    with pytest.raises(dem.DEMError, match=r"grain 0 and grain 1"):  # without the contact
        dem.run(Packing(made.grains, NO_WALLS, Contacts.empty()), MAT, DEMParams(), 3)


def test_time_step_above_critical_is_an_error():
    """dt > Δt_crit = π L_min/(0.1631ν + 0.8766)·√(ρ/G) → DEMError."""
    g = _two("disk", 1e-6, 0.0)
    crit = dem.critical_time_step(g, MAT)
    nu, gmod = MAT.poisson_ratio, MAT.young_modulus / (2 * (1 + MAT.poisson_ratio))
    assert crit == pytest.approx(
        math.pi * R / (0.1631 * nu + 0.8766) * math.sqrt(MAT.density / gmod)
    )
    with pytest.raises(dem.DEMError, match="Δt_crit"):
        dem.run(Packing(g, NO_WALLS, Contacts.empty()), MAT, DEMParams(), 1, dt=1.01 * crit)


def test_state_that_stops_being_finite_is_an_error_naming_grain_and_step():
    """Grain 1 thrown into a wall at 1e300 m/s: its wall force overflows at step 2 → DEMError
    naming grain 1 and step 2; a NaN in the input is named before any step."""
    walls = dataclasses.replace(
        dem.oedometer(-2 * R, 3 * R + 1.001e-3, -2 * R, 2 * R, 0.0),
        force_controlled=np.zeros(4, bool),
    )
    g = dataclasses.replace(_two("disk", 1e-3, 0.0), velocity=np.array([[0.0, 0.0], [1e300, 0.0]]))
    with pytest.raises(dem.DEMError, match=r"grain 1 .* at step 2 "):
        dem.run(Packing(g, walls, Contacts.empty()), MAT, DEMParams(), 5)
    g = dataclasses.replace(g, velocity=np.array([[0.0, np.nan], [0.0, 0.0]]))
    with pytest.raises(dem.DEMError, match="grain 0 .*velocity"):
        dem.run(Packing(g, NO_WALLS, Contacts.empty()), MAT, DEMParams(), 5)


def test_step_cap_warns_and_flags_not_converged():
    """Reaching max_steps ends the stage with converged=False and a warning, no exception."""
    g, walls, params = _stack("disk", 1e4)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        s = dem.relax(Packing(g, walls, Contacts.empty()), MAT, params, max_steps=10)
    assert not s.converged and s.steps == 10
    assert any("not converged" in str(w.message) for w in caught)


def _ring(n, spacing):
    """n disks of radius R at rest on a circle, ``spacing`` R between neighbouring centres."""
    angle = 2 * np.pi * np.arange(n) / n
    ring = n * spacing * R / (2 * np.pi)
    pos = ring * np.stack([np.cos(angle), np.sin(angle)], axis=1)
    return dem.disks(pos, np.full(n, R), SIGMA, np.zeros(n, int))


def test_pair_limit_is_the_packing_bound_of_the_size_ratio():
    """π(3ρ_max + skin)²/A_min times the margin: 19 for equal disks (skin 0.1 R), 4× as many
    when the smallest grain has half the radius, never more than G − 1."""
    g = _ring(40, 3.0)
    assert engine.pair_limit(g, 0.1 * R) == 19
    many = _ring(100, 3.0)
    small = dataclasses.replace(many, radius=np.where(np.arange(100) == 7, R / 2, R))
    assert engine.pair_limit(small, 0.1 * R) == int(2 * 3.1**2 * 4)
    assert engine.pair_limit(_ring(8, 3.0), 0.1 * R) == 7
    outline = polygon.square(np.full(40, 2 * R), 4, np.zeros(40)) + g.position[:, None]
    square = dem.polygons(outline, SIGMA, np.zeros(40, int))
    assert engine.pair_limit(square, 0.0) == int(
        2 * np.pi * (3 * np.sqrt(2) * R) ** 2 / (2 * R) ** 2
    )


def test_grains_piled_by_one_step_are_an_error_naming_grain_and_step():
    """40 disks on a ring thrown at its centre, landing within 0.4 R of it in one step: at the
    Verlet build of step 2 every disk has 39 neighbours, more than the 19 of equal disks →
    one-line DEMError naming grain 0 and step 2; the pair list never holds more than 19 per
    grain."""
    g = _ring(40, 3.0)
    params = DEMParams(gravity=(0.0, 0.0))
    dt = dem.time_step(g, MAT, params)[0]
    g = dataclasses.replace(g, velocity=-0.99 * g.position / dt)
    with pytest.raises(
        dem.DEMError,
        match=r"^grain 0 has 39 neighbours at step 2 of the "
        r"stage, more than the 19 a packing .* load is too large",
    ) as err:
        dem.run(Packing(g, NO_WALLS, Contacts.empty()), MAT, params, 5)
    assert "\n" not in str(err.value)


def test_grains_piled_in_the_input_are_an_error_naming_the_grain():
    """40 disks within 0.4 R of one point: found by the input check, before any step (the
    limit without skin: 18)."""
    g = _ring(40, 3.0)
    g = dataclasses.replace(g, position=0.01 * g.position)
    with pytest.raises(dem.DEMError, match=r"^grain 0 overlaps 39 grains, more than the 18 "):
        dem.run(Packing(g, NO_WALLS, Contacts.empty()), MAT, DEMParams(), 1)


@pytest.mark.parametrize("far", [1e3, 1e300, -1e300])
def test_verlet_grid_stays_bounded_with_a_grain_flung_far_away(far):
    """A grain 1e300 m away asked for ~1e600 cells of 2R: the grid stays within
    CELLS_PER_GRAIN cells a grain and finds the same pairs as without that grain."""
    g = _ring(40, 2.02)
    pos = np.array(g.position)
    rb = np.full(40, R)
    e, f = np.zeros(0, np.int64), np.zeros(0)
    empty = kernels.PairState(e, e, f, np.zeros((0, 2)), e, e, e, f, e, f, f, np.zeros((0, 2)))
    near, _, _ = kernels.build_pairs(pos[1:], rb[1:], 0.1 * R, 39, empty)
    pos[0] = [far, -far]
    built, worst, _ = kernels.build_pairs(pos, rb, 0.1 * R, 39, empty)
    assert worst == -1 and built.first.shape[0] == near.first.shape[0] == 38
    np.testing.assert_array_equal(built.first, near.first + 1)
    np.testing.assert_array_equal(built.second, near.second + 1)


def test_a_concave_outline_is_refused_naming_the_grain():
    """An L-shaped grain (turning back by π/2 at its inner corner): the support climbing of
    the contact detection needs convex outlines, so the input is refused in one line; a
    square with lattice-like noise (turning back by 0.03 rad) is accepted."""
    ell = np.array([[0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]], float) * 1e-4
    square = polygon.square(3e-4, 40)
    noisy = square.copy()
    noisy[5] += np.array([-5e-7, 0.0])  # a side vertex nudged in off its line: ±0.03 rad
    assert -0.05 < polygon.turning(noisy).min() < -0.01
    for outline, ok in ((polygon.resample(np.vstack([ell, ell[:1]]), 40), False), (noisy, True)):
        g = dem.polygons(outline[None] - outline.mean(axis=0), SIGMA, [0])
        if ok:
            dem.run(Packing(g, NO_WALLS, Contacts.empty()), MAT, DEMParams(), 1)
        else:
            with pytest.raises(dem.DEMError, match=r"^grain 0 \(index 0\) is not convex"):
                dem.run(Packing(g, NO_WALLS, Contacts.empty()), MAT, DEMParams(), 1)


def test_contact_laws_take_each_kind_of_contact_its_own_constants():
    """Grain–grain: Y*, G* of two grains and μ_gg; grain–wall: of a grain and a rigid wall and
    μ_gw; both the damping calibrated for the restitution (pfdem.dem.laws)."""
    params = DEMParams(friction_grain_grain=0.3, friction_grain_wall=0.2, restitution=0.5)
    laws = engine.contact_laws(MAT, params)
    ygg, ggg, ygw, ggw = effective_moduli(MAT)
    damping = damping_coefficient(0.5)
    assert laws[kernels.GRAIN_GRAIN].item() == (ygg, ggg, 0.3, damping)
    assert laws[kernels.GRAIN_WALL].item() == (ygw, ggw, 0.2, damping)
    assert ygw == 2.0 * ygg  # a rigid wall: 1/Y* of one grain
