"""Contact geometry and laws of the DEM kernels (closed forms and invariants)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pfdem.dem import kernels
from pfdem.dem.engine import _corners
from pfdem.geometry import polygon


def _raw_pair(shapes, pos, ang, trial, tau, warm=(-1, -1), kept=(-1, 0.0)):
    """kernels.polygon_pair of grains 0 and 1: shapes (2, V, 2), pos (2, 2), ang (2,), the
    trial normal (2,), smoothing length tau (m), warm-start supports and the kept plane."""
    shape = np.ascontiguousarray(shapes, dtype=float)
    edge = np.roll(shape, -1, axis=1) - shape
    enorm = np.stack([edge[..., 1], -edge[..., 0]], axis=-1)
    enorm /= np.linalg.norm(enorm, axis=-1, keepdims=True)
    c, s = np.cos(ang), np.sin(ang)
    turns = polygon.turning(shape)
    wide = bool((turns > kernels.SHARP_TURN).any())
    return kernels.polygon_pair(
        shape,
        enorm,
        _corners(turns),
        np.empty((14 + shape.shape[1], 8)),
        0,
        1,
        pos[0, 0],
        pos[0, 1],
        c[0],
        s[0],
        pos[1, 0],
        pos[1, 1],
        c[1],
        s[1],
        trial[0],
        trial[1],
        warm[0],
        warm[1],
        kept[0],
        kept[1],
        tau,
        wide,
    )


def _pair(shapes, pos, ang, trial=None, tau=0.0, warm=(-1, -1)):
    """:func:`_raw_pair` from the centre line (or ``trial``); returns (δ, n, P, s, supports)."""
    u = pos[1] - pos[0]
    n = u / np.linalg.norm(u) if trial is None else trial
    out = _raw_pair(shapes, pos, ang, n, tau, warm)
    return out[0], np.array(out[1:3]), np.array(out[3:5]), out[7], out[5:7]


def _random_pair(rng, kind):
    r = rng.uniform(0.5, 1.5, 2)
    if kind == "disk":
        shapes = polygon.disk(r, 80, rng.uniform(0, 2 * np.pi, 2))
    else:
        shapes = polygon.square(2 * r, 80)
    ang = rng.uniform(0, 2 * np.pi, 2)
    direction = rng.uniform(0, 2 * np.pi)
    dist = (r.sum() if kind == "disk" else 1.2 * r.sum()) * (1 - rng.uniform(0.01, 0.1))
    pos = np.array([[0.0, 0.0], dist * np.array([np.cos(direction), np.sin(direction)])])
    pos += rng.normal(size=2)
    return shapes, pos, ang, r


@pytest.mark.parametrize("tau", [0.0, 1e-3])
@pytest.mark.parametrize("kind", ["disk", "square"])
def test_polygon_contact_symmetric_under_swap(kind, tau):
    """Swapping i and j gives the same overlap and point and the opposite normal."""
    rng = np.random.default_rng(3)
    checked = 0
    for _ in range(200):
        shapes, pos, ang, _ = _random_pair(rng, kind)
        d1, n1, p1, *_ = _pair(shapes, pos, ang, tau=tau)
        d2, n2, p2, *_ = _pair(shapes[::-1], pos[::-1], ang[::-1], tau=tau)
        if d1 <= 0.0 and d2 <= 0.0:
            continue
        checked += 1
        assert d2 == pytest.approx(d1, rel=1e-9, abs=1e-12)
        np.testing.assert_allclose(n2, -n1, atol=1e-9)
        np.testing.assert_allclose(p2, p1, atol=1e-9)
    assert checked > 100


@pytest.mark.parametrize("tau", [0.0, 1e-3])
@pytest.mark.parametrize("kind", ["disk", "square"])
def test_polygon_contact_invariant_under_rotation(kind, tau):
    """Rotating the whole system by α leaves δ unchanged and rotates n and the point by α."""
    rng = np.random.default_rng(4)
    for _ in range(200):
        shapes, pos, ang, _ = _random_pair(rng, kind)
        alpha = rng.uniform(0, 2 * np.pi)
        rot = np.array([[np.cos(alpha), -np.sin(alpha)], [np.sin(alpha), np.cos(alpha)]])
        d1, n1, p1, *_ = _pair(shapes, pos, ang, tau=tau)
        d2, n2, p2, *_ = _pair(shapes, pos @ rot.T, ang + alpha, tau=tau)
        assert d2 == pytest.approx(d1, rel=1e-9, abs=1e-12)
        if d1 > 0.0:
            np.testing.assert_allclose(n2, rot @ n1, atol=1e-9)
            np.testing.assert_allclose(p2, rot @ p1, atol=1e-9)


def _sat_overlap(shapes, pos, ang):
    """Exact overlap of two convex polygons (m): the smallest over all edge normals of
    max_i x·n − min_j x·n (separating-axis theorem)."""
    c, s = np.cos(ang), np.sin(ang)
    rot = np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)  # (2, 2, 2)
    world = np.einsum("gab,gvb->gva", rot, shapes) + pos[:, None, :]
    edge = np.roll(world, -1, axis=1) - world
    normal = np.concatenate([edge[..., ::-1].reshape(-1, 2) * [1, -1]] * 2)
    normal[len(normal) // 2 :] *= -1
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    return ((world[0] @ normal.T).max(0) - (world[1] @ normal.T).min(0)).min()


def test_square_corner_against_80gon_tracks_the_common_plane():
    """A square and an 80-gon approach from 5 µm apart to 3 µm of overlap while turning,
    the plane and supports carried from step to step as in a run: δ equals the exact
    overlap at every step in contact (with two candidate edges per grain the search stuck
    at a neighbouring 80-gon edge in 12 % of these steps, δ off by up to 4 µm)."""
    rng = np.random.default_rng(2)
    shapes = np.concatenate(
        [
            polygon.square(np.array([350e-6 * math.sqrt(2)]), 80, 0.0),
            polygon.disk(np.array([350e-6]), 80, 0.0),
        ]
    )
    checked, worst = 0, 0.0
    for _ in range(15):
        th0, th1, phi = rng.uniform(0, 2 * np.pi, 3)
        turn0, turn1, swing = rng.normal(0, 0.05, 3)
        e0 = np.array([math.cos(phi), math.sin(phi)])
        lo, hi = 0.0, 1.4e-3  # distance of first touch along e0
        for _ in range(50):
            mid = 0.5 * (lo + hi)
            pos = np.array([[0.0, 0.0], mid * e0])
            lo, hi = (mid, hi) if _sat_overlap(shapes, pos, np.array([th0, th1])) > 0 else (lo, mid)
        trial, warm = e0, (-1, -1)
        for t in np.linspace(0.0, 1.0, 150):
            ang = np.array([th0 + turn0 * t, th1 + turn1 * t])
            e = np.array([math.cos(phi + swing * t), math.sin(phi + swing * t)])
            pos = np.array([[0.0, 0.0], (hi + 5e-6 - 8e-6 * t) * e])
            delta, trial, _, _, warm = _pair(shapes, pos, ang, trial=trial, warm=warm)
            exact = _sat_overlap(shapes, pos, ang)
            if exact > 0.0:
                checked += 1
                worst = max(worst, abs(delta - exact))
    assert checked > 1000
    assert worst < 1e-15


@pytest.mark.parametrize("kinds", [("square", "disk"), ("square", "square"), ("disk", "disk")])
def test_contact_from_a_stale_normal_finds_the_exact_overlap(kinds):
    """A trial normal up to 0.7 rad off (a pair back in reach after having moved apart, or a
    step of violent motion): the search runs to the common plane, δ equals the exact
    overlap in contact and is ≤ 0 when apart (when it stopped after four rounds, or when
    the supports stayed although the plane had changed, it gave a separated square and
    80-gon up to 10 µm of overlap, a one-step jump of their energy)."""
    rng = np.random.default_rng(11)
    r = 350e-6
    make = {
        "square": lambda a: polygon.square(np.array([r * math.sqrt(2)]), 80, a),
        "disk": lambda a: polygon.disk(np.array([r]), 80, a),
    }
    checked = apart = 0
    worst = 0.0
    for _ in range(400):
        shapes = np.concatenate([make[k](rng.uniform(0, np.pi)) for k in kinds])
        ang, phi = rng.uniform(0, 2 * np.pi, 2), rng.uniform(0, 2 * np.pi)
        e = np.array([math.cos(phi), math.sin(phi)])
        lo, hi = 0.0, 3 * r  # distance of first touch along e
        for _ in range(50):
            mid = 0.5 * (lo + hi)
            lo, hi = (
                (mid, hi)
                if _sat_overlap(shapes, np.array([[0, 0], mid * e]), ang) > 0
                else (lo, mid)
            )
        pos = np.array([[0.0, 0.0], (hi + rng.uniform(-10e-6, 5e-6)) * e])
        off = phi + rng.uniform(-0.7, 0.7)
        delta = _pair(shapes, pos, ang, trial=np.array([math.cos(off), math.sin(off)]))[0]
        exact = _sat_overlap(shapes, pos, ang)
        if exact > 0.0:
            checked += 1
            worst = max(worst, abs(delta - exact))
        else:
            apart += 1
            assert delta <= 0.0
    assert checked > 200 and apart > 50
    assert worst < 1e-15


def test_kept_plane_gives_the_result_of_the_full_search():
    """80-gon contacts sliding and turning in small random steps, as in a run: while the gap
    of the kept plane, lowered each step by twice the bound of the move, stays above τ,
    the plane is scored alone, and δ, n, P, s and σ² equal those of the full search bit for
    bit, also where the slide carries the contact onto the next edge."""
    rng = np.random.default_rng(12)
    kept = steps = 0
    for _ in range(100):
        shapes, pos, ang, r = _random_pair(rng, "disk")
        tau = 5e-4 * r.prod() / r.sum()
        reach = np.linalg.norm(shapes, axis=-1).max(axis=-1).sum()
        u = (pos[1] - pos[0]) / np.linalg.norm(pos[1] - pos[0])
        slide = rng.choice([-1.0, 1.0]) * rng.uniform(0.0, 3e-4) * np.array([-u[1], u[0]])
        out = _raw_pair(shapes, pos, ang, u, tau)
        for _ in range(150):
            if out[0] <= 0.0:
                break
            move, turn = slide + rng.normal(0.0, 3e-5, 2), rng.normal(0.0, 3e-6, 2)
            pos, ang = pos + np.array([[0.0, 0.0], move]), ang + turn
            gap = out[10] - 2.0 * (np.abs(move).sum() + 2.0 * np.abs(turn).sum() * reach)
            trial, warm = out[1:3], out[5:7]
            fast = _raw_pair(shapes, pos, ang, trial, tau, warm, (out[9], gap))
            full = _raw_pair(shapes, pos, ang, trial, tau, warm)
            assert fast[:5] + fast[7:9] == full[:5] + full[7:9]
            kept += out[9] >= 0 and gap > tau
            steps += 1
            out = fast
    assert steps > 5000 and kept > 0.1 * steps


def test_80gon_overlap_matches_circles_within_discretisation_bound():
    """Inscribed 80-gons: δ_circle − (R1+R2)(1 − cos π/80) ≤ δ_poly ≤ δ_circle (+ round-off)."""
    rng = np.random.default_rng(5)
    worst = 0.0
    for _ in range(500):
        shapes, pos, ang, r = _random_pair(rng, "disk")
        delta_circle = r.sum() - np.linalg.norm(pos[1] - pos[0])
        d, n, _, *_ = _pair(shapes, pos, ang)
        bound = r.sum() * (1 - math.cos(math.pi / 80))
        assert delta_circle - bound - 1e-12 <= d <= delta_circle + 1e-12
        u = (pos[1] - pos[0]) / np.linalg.norm(pos[1] - pos[0])
        assert n @ u > math.cos(2 * math.pi / 80)
        worst = max(worst, (delta_circle - d) / bound)
    assert worst <= 1.0


@pytest.mark.parametrize("tau", [0.0, 1e-3])
@pytest.mark.parametrize("kind", ["disk", "square"])
def test_polygon_contact_force_is_the_gradient_of_the_overlap(kind, tau):
    """Conservative force: moving j by dx changes δ by −n·dx and rotating it by dθ changes δ
    by −((P − p_j) × n) dθ, so F = k δ^{3/2} n at P is −∇U of U = ⅖kδ^{5/2} (central
    differences, 200 random overlapping pairs)."""
    rng = np.random.default_rng(7)
    checked, h = 0, 1e-7
    for _ in range(200):
        shapes, pos, ang, _ = _random_pair(rng, kind)
        d, n, p, scale, _ = _pair(shapes, pos, ang, tau=tau)
        if d <= 1e-3:
            continue
        checked += 1
        slope = []
        for k in range(3):
            step_pos, step_ang = np.zeros((2, 2)), np.zeros(2)
            if k < 2:
                step_pos[1, k] = h
            else:
                step_ang[1] = h
            up = _pair(shapes, pos + step_pos, ang + step_ang, trial=n, tau=tau)[0]
            down = _pair(shapes, pos - step_pos, ang - step_ang, trial=n, tau=tau)[0]
            slope.append((up - down) / (2 * h))
        arm = p - pos[1]
        want = -scale * np.array([n[0], n[1], arm[0] * n[1] - arm[1] * n[0]])
        np.testing.assert_allclose(slope, want, atol=1e-6)
    assert checked > 50


def test_square_face_contact_normal_is_face_normal():
    """Two aligned squares pressed face to face: n is the face normal, δ the face overlap."""
    shapes = polygon.square(np.array([1.0, 1.0]), 80)
    pos = np.array([[0.0, 0.0], [0.98, 0.1]])
    d, n, p, *_ = _pair(shapes, pos, np.zeros(2))
    assert d == pytest.approx(0.02, rel=1e-12)
    np.testing.assert_allclose(n, [1.0, 0.0], atol=1e-12)
    assert p[0] == pytest.approx(0.49, rel=1e-12)


def test_hertz_law_forms_agree_and_follow_from_the_energy():
    """The Hertz law from k = 4/3·Y*·√R* and at a contact from a = √(R*δ) agree to
    round-off; S_n = dF_n/dδ and F_n = dU/dδ (central differences); no energy apart."""
    ystar, rstar = 3.8e10, 1.75e-4
    k = kernels.hertz_constant(ystar, rstar)
    assert k == pytest.approx(4 / 3 * ystar * math.sqrt(rstar), rel=1e-15)
    for delta in (1e-8, 1e-6, 3e-5):
        a, force, stiffness, energy = kernels.hertz_contact(ystar, rstar, delta)
        assert a == pytest.approx(math.sqrt(rstar * delta), rel=1e-15)
        assert force == pytest.approx(kernels.hertz_force(k, delta), rel=1e-14)
        assert stiffness == pytest.approx(kernels.hertz_stiffness(k, delta), rel=1e-14)
        assert energy == pytest.approx(float(kernels.hertz_energy(k, delta)), rel=1e-14)
        up, down = 1.0001 * delta, 0.9999 * delta
        slope = (kernels.hertz_force(k, up) - kernels.hertz_force(k, down)) / (up - down)
        assert stiffness == pytest.approx(slope, rel=1e-7)
        work = kernels.hertz_energy(k, up) - kernels.hertz_energy(k, down)
        assert force == pytest.approx(float(work) / (up - down), rel=1e-7)
    np.testing.assert_array_equal(kernels.hertz_energy(k, np.array([-1e-6, 0.0])), 0.0)


def test_hertz_normal_force_and_damping_closed_form():
    """F_n = 4/3 Y* √R* δ^{3/2} − c √(m* 2Y*√(R*δ)) v_n, clipped at zero."""
    ystar, rstar, mstar, delta, c = 3.8e10, 1.75e-4, 2e-7, 1e-6, 0.7
    law = np.array((ystar, 1e10, 0.0, 0.0), dtype=kernels.LAW)[()]
    fn, ft, _, energy = kernels.contact_law(delta, rstar, mstar, law, 0.0, 0.0, 0.0, 1e-8)
    k = 4 / 3 * ystar * math.sqrt(rstar)
    assert fn == pytest.approx(k * delta**1.5, rel=1e-14)
    assert energy == pytest.approx(0.4 * k * delta**2.5, rel=1e-14)
    assert ft == 0.0
    vn = -0.3
    law["damping"] = c
    fn, *_ = kernels.contact_law(delta, rstar, mstar, law, vn, 0.0, 0.0, 1e-8)
    sn = 2 * ystar * math.sqrt(rstar * delta)
    assert fn == pytest.approx(k * delta**1.5 - c * math.sqrt(mstar * sn) * vn, rel=1e-14)
    fn, *_ = kernels.contact_law(delta, rstar, mstar, law, 1e3, 0.0, 0.0, 1e-8)
    assert fn == 0.0


def test_mindlin_tangential_increment_softening_and_coulomb_cap():
    """Small slip: ΔF_t = −k_t0 Δδ_t (k_t0 = 8G*√(R*δ)); softening (1 − F_t/μF_n)^{1/3};
    large slip: |F_t| = μ F_n exactly, and the spring is reset to the cap."""
    ystar, gstar, rstar, mstar, delta, mu, dt = 3.8e10, 1.5e10, 1.75e-4, 2e-7, 1e-6, 0.5, 1e-8
    fns = 4 / 3 * ystar * math.sqrt(rstar) * delta**1.5
    kt0 = 8 * gstar * math.sqrt(rstar * delta)
    vt = 1e-6
    law = np.array((ystar, gstar, mu, 0.0), dtype=kernels.LAW)[()]
    _, ft, fs, _ = kernels.contact_law(delta, rstar, mstar, law, 0.0, vt, 0.0, dt)
    assert fs == pytest.approx(-kt0 * vt * dt, rel=1e-14) and ft == fs
    half = -0.5 * mu * fns
    _, _, fs, _ = kernels.contact_law(delta, rstar, mstar, law, 0.0, vt, half, dt)
    assert fs - half == pytest.approx(-kt0 * 0.5 ** (1 / 3) * vt * dt, rel=1e-12)
    law["damping"] = 0.7
    _, ft, fs, _ = kernels.contact_law(delta, rstar, mstar, law, 0.0, 10.0, half, dt)
    assert ft == pytest.approx(-mu * fns, rel=1e-14) and fs == ft
