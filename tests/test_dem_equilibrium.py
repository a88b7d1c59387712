"""Equilibrium of a relaxation: force balance, windows that scale with the box, a stage that
stays at rest after it stopped, and failing on request."""

from __future__ import annotations

import dataclasses
import math
import warnings

import numba
import numpy as np
import pytest

from pfdem import dem
from pfdem.config import DEMParams, MaterialParams, SampleParams
from pfdem.dem import engine, sample
from pfdem.dem.walls import box
from pfdem.geometry import polygon
from pfdem.state import DISK, Contacts, Packing

MAT = MaterialParams()
SQUARES_40 = SampleParams(grains=40, dissolvable_fraction=0.15, dissolvable_shape="square")
R = 350e-6
SIGMA = 4 / 3 * MAT.density * R


@pytest.fixture(scope="module")
def relaxed():
    """A 60-disk sample loaded frictionless, then relaxed with friction (μ = 0.5)."""
    made = sample.generate(
        MAT,
        DEMParams(),
        np.random.default_rng(3),
        SampleParams(grains=60, dissolvable_fraction=0.15),
        discretise=False,
    )
    return dem.relax(made.packing, MAT, DEMParams())


def test_unbalanced_force_is_mean_net_force_over_mean_contact_force(relaxed):
    """The kernel's measure against the net forces m·Δv/dt of one step and the contact list of
    the step (normal and tangential force magnitudes; the list holds the tangential spring
    force, the kernel the force with its damping, hence 1e-5 and not round-off)."""
    g, w, c = relaxed.grains, relaxed.walls, relaxed.contacts
    s = dem.run(Packing(g, w, c), MAT, DEMParams(), 1)
    net = np.linalg.norm(g.mass[:, None] * (s.grains.velocity - g.velocity) / s.dt, axis=1)
    contact = np.hypot(s.contacts.fn, s.contacts.tangential).mean()
    assert s.trace.unbalanced[-1] == pytest.approx(net.mean() / contact, rel=1e-5)


def test_a_converged_relaxation_stays_at_rest(relaxed):
    """Three more windows after the stage stopped: k0 moves by less than its tolerance, the top
    wall by less than its tolerance, and the force balance still holds at every step."""
    p = DEMParams()
    assert relaxed.converged and relaxed.unbalanced < p.unbalanced_tolerance
    window = len(relaxed.trace.kinetic)
    after = dem.run(relaxed.packing, MAT, p, 3 * window)
    before = dem.measure(relaxed.grains, relaxed.walls, relaxed.contacts)
    later = dem.measure(after.grains, after.walls, after.contacts)
    assert abs(later.k0 - before.k0) < p.k0_tolerance
    top = abs(after.walls.offset[3] - relaxed.walls.offset[3])
    assert top < p.wall_tolerance * relaxed.grains.radius.mean()
    assert after.trace.unbalanced.max() < p.unbalanced_tolerance


def test_window_and_cap_are_counted_in_wave_crossing_times(relaxed):
    """The crossing time is the larger side of the box over c = 2R̄√(S/m̄) at the target
    stress; the stage's window is window_crossings of it, so a box twice as large (same
    grains, same stress) gets a window twice as long."""
    g, w = relaxed.grains, relaxed.walls
    x0, x1, y0, y1 = box(w)
    t = engine.crossing_time(g, w, MAT)
    r, m = g.radius.mean(), g.mass.mean()
    ystar = 0.5 * MAT.young_modulus / (1 - MAT.poisson_ratio**2)
    f = w.target_force[3] / (x1 - x0) * 2 * r
    delta = (f / (4 / 3 * ystar * math.sqrt(r / 2))) ** (2 / 3)
    assert t == pytest.approx(max(x1 - x0, y1 - y0) / (2 * r * math.sqrt(1.5 * f / delta / m)))
    p = DEMParams()
    dt = relaxed.dt
    window, cap = engine._limits(g, w, MAT, p, dt, None)
    assert window == max(p.stability_window, math.ceil(p.window_crossings * t / dt))
    assert cap == math.ceil(p.max_crossings * t / dt)
    wide = dem.oedometer(x0, x0 + 2 * (x1 - x0), y0, y0 + 2 * (y1 - y0), 2 * w.target_force[3])
    assert engine.crossing_time(g, wide, MAT) == pytest.approx(2 * t)
    free = dataclasses.replace(w, force_controlled=np.zeros(4, bool))
    assert engine.crossing_time(g, free, MAT) is None
    assert engine._limits(g, free, MAT, p, dt, None) == (p.stability_window, p.max_steps)


def test_not_converged_fails_the_stage_on_request(relaxed):
    """A cap of one window after a jolt: with on_not_converged 'warn' a RuntimeWarning and
    converged False; with 'fail' a DEMError that names the criteria not met."""
    jolt = np.random.default_rng(0).normal(0.0, 50.0, relaxed.grains.velocity.shape)
    g = dataclasses.replace(relaxed.grains, velocity=jolt)
    args = (Packing(g, relaxed.walls, relaxed.contacts), MAT)
    with pytest.warns(RuntimeWarning, match="not converged"):
        s = dem.relax(*args, DEMParams(), max_steps=200)
    assert not s.converged and s.steps == 200
    with pytest.raises(dem.DEMError, match=r"not converged .*kinetic energy.*'fail'"):
        dem.relax(*args, DEMParams(on_not_converged="fail"), max_steps=200)


def _bulged_square(side, tilt):
    """An 80-vertex square whose sides bulge out by 1e-4·side at their middle (as on the
    contour of a dissolved square): every vertex is a corner, each side nearly straight."""
    outline = polygon.square(np.array([side]), 80, 0.0)[0]
    along = np.abs(outline).max(axis=1) / (side / 2)  # 1 on the sides
    across = np.abs(outline).min(axis=1) / (side / 2)  # position along the side, 0 mid-side
    bulge = 1.0 + 1e-4 * (1.0 - across**2) / along
    c, s = math.cos(tilt), math.sin(tilt)
    return (outline * bulge[:, None]) @ np.array([[c, s], [-s, c]])


def test_square_with_a_bulged_face_pressed_on_a_wall_comes_to_rest():
    """A square whose face is many nearly collinear corners, pressed on a wall to δ ≈ 3 % of
    its side: every corner within the smoothing length shares the force, so it settles
    (rotational energy below 1e-12 of the elastic). With the blend cut at two corners on each
    side of the support the force is not the gradient of the energy and the square rocked
    for ever, at any time step."""
    side, tilt, g_acc = R * math.sqrt(math.pi), 0.002, 3e8
    outline = _bulged_square(side, tilt)
    lift = -outline[:, 1].min() * 1.0005
    g = dem.polygons(outline[None] + np.array([[[0.0, lift]]]), SIGMA, [0])
    assert (polygon.turning(g.shape) > 1e-6).all()  # corners everywhere, convex
    walls = dataclasses.replace(
        dem.oedometer(-2 * R, 2 * R, 0.0, 10 * R, 0.0), force_controlled=np.zeros(4, bool)
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        s = dem.run(
            Packing(g, walls, Contacts.empty()), MAT, DEMParams(gravity=(0.0, -g_acc)), 30000
        )
    tail = s.trace.tail(5000)
    assert (tail.rotational / tail.elastic).max() < 1e-12
    assert tail.wall_force[-1, 2] == pytest.approx(g.mass[0] * g_acc, rel=1e-6)


@pytest.mark.parametrize("undissolvable", ["polygon", "disk"])
def test_one_and_two_threads_give_the_same_state_bit_for_bit(monkeypatch, undissolvable):
    """Squares and 80-gons (or exact disks) under load, 600 steps run in parallel (the grain
    threshold set to zero) on one and on two threads: every position, angle, velocity, spin,
    contact force and traced energy is the same to the last bit (forces are summed in pair
    order)."""
    monkeypatch.setattr(engine, "PARALLEL_GRAINS", 0)
    params = dataclasses.replace(SQUARES_40, undissolvable_shape=undissolvable)
    made = sample.generate(MAT, DEMParams(), np.random.default_rng(2), params, n_vertices=40)
    assert (made.grains.tag == DISK).any() == (undissolvable == "disk")
    states = []
    before = numba.get_num_threads()
    for threads in (1, min(2, numba.config.NUMBA_NUM_THREADS)):
        numba.set_num_threads(threads)
        try:
            s = dem.run(made.packing, MAT, DEMParams(), 600)
        finally:
            numba.set_num_threads(before)
        states.append(
            b"".join(
                np.ascontiguousarray(a).tobytes()
                for a in (
                    s.grains.position,
                    s.grains.angle,
                    s.grains.velocity,
                    s.grains.spin,
                    s.walls.offset,
                    s.contacts.fn,
                    s.contacts.tangential,
                    s.trace.elastic,
                    s.trace.unbalanced,
                )
            )
        )
    assert states[0] == states[1]


def test_blocked_rotation_keeps_every_angle_over_a_relaxation():
    """dem.rotation 'blocked': a square sample relaxed with friction keeps every angle to the
    last bit and every spin at zero (the torques are ignored), and still reaches equilibrium;
    with 'free' the same relaxation turns the grains."""
    made = sample.generate(MAT, DEMParams(), np.random.default_rng(4), SQUARES_40, n_vertices=40)
    spun = dataclasses.replace(made.grains, spin=np.full(made.grains.count, 50.0))
    args = (Packing(spun, made.walls, made.contacts), MAT)
    blocked = dem.relax(*args, DEMParams(rotation="blocked"))
    assert blocked.converged
    assert np.array_equal(blocked.grains.angle, made.grains.angle)
    assert not blocked.grains.spin.any() and not blocked.trace.rotational.any()
    free = dem.relax(*args, DEMParams())
    assert np.abs(free.grains.angle - made.grains.angle).max() > 1e-6


def test_a_long_stage_logs_its_progress_and_ends_where_it_would_have(relaxed, monkeypatch, caplog):
    """With the interval at 0 s every chunk after the first logs its steps, k0 and the
    criteria not yet met; the stage ends in the same state bit for bit."""
    jolt = np.random.default_rng(0).normal(0.0, 50.0, relaxed.grains.velocity.shape)
    packing = Packing(
        dataclasses.replace(relaxed.grains, velocity=jolt), relaxed.walls, relaxed.contacts
    )
    args = (packing, MAT, DEMParams())
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        quiet = dem.relax(*args, max_steps=200)
        monkeypatch.setattr(engine, "PROGRESS_SECONDS", 0.0)
        with caplog.at_level("INFO", logger="pfdem.dem.engine"):
            logged = dem.relax(*args, max_steps=200)
    lines = [r.getMessage() for r in caplog.records]
    assert lines and all(line.startswith("DEM relaxation: ") for line in lines), lines
    assert lines[-1].startswith("DEM relaxation: 200 steps of at most 200, k0 ")
    assert "waiting for kinetic energy" in lines[-1]
    for name in ("position", "angle", "velocity", "spin"):
        np.testing.assert_array_equal(getattr(quiet.grains, name), getattr(logged.grains, name))
