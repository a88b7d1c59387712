"""Extremal figures (hull, enclosing/inscribed circles, bounding rectangle) and the five
sphericity indices of Zheng & Hryciw (2015) against closed forms and brute force."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.spatial import ConvexHull
from scipy.special import ellipe

from pfdem import geometry as geo

RTOL_IN = 1e-4  # the inscribed-circle tolerance used below (a guarantee of the algorithm)


def _ellipse(a: float, b: float, n: int) -> np.ndarray:
    t = 2 * np.pi * np.arange(n) / n
    return np.stack([a * np.cos(t), b * np.sin(t)], axis=1)


def _rectangle(a: float, b: float, per_side: int) -> np.ndarray:
    """a × b rectangle with per_side vertices on each side (corners included), ccw."""
    u = np.arange(per_side) / per_side
    corners = np.array([[a, -b], [a, b], [-a, b], [-a, -b]]) / 2
    nxt = np.roll(corners, -1, axis=0)
    return (corners[:, None] + u[None, :, None] * (nxt - corners)[:, None]).reshape(-1, 2)


def _random_polygons(rng: np.random.Generator, g: int, v: int) -> np.ndarray:
    theta = np.sort(rng.uniform(0, 2 * np.pi, (g, v)), axis=1)
    r = rng.uniform(0.4, 1.0, (g, v))
    return np.stack([r * np.cos(theta), r * np.sin(theta)], axis=-1)


def _edge_distance(v: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Distance (P,) from points to the nearest edge of polygon v, by brute force."""
    a, b = v, np.roll(v, -1, axis=0)
    d = b - a
    t = np.clip(((pts[:, None] - a) * d).sum(-1) / (d * d).sum(-1), 0, 1)
    return np.linalg.norm(a + t[..., None] * d - pts[:, None], axis=-1).min(axis=1)


# ---- extremal figures ------------------------------------------------------------------


def test_convex_hull_matches_scipy():
    """Monotone-chain hull = scipy (Qhull) hull: same vertex set, ccw, same area."""
    rng = np.random.default_rng(0)
    for poly in _random_polygons(rng, 10, 40):
        h = geo.convex_hull(poly)
        ref = poly[ConvexHull(poly).vertices]
        assert geo.area(h) > 0
        assert geo.area(h) == pytest.approx(ConvexHull(poly).volume, rel=1e-12)
        assert sorted(map(tuple, h.round(12))) == sorted(map(tuple, ref.round(12)))
    # collinear vertices of a square with 20 vertices per side are dropped
    assert len(geo.convex_hull(geo.square(1.0, 80, angle=0.3))) == 4


def test_min_enclosing_circle_matches_brute_force():
    """Welzl's circle = the smallest of all 2- and 3-point circles containing every point."""
    rng = np.random.default_rng(1)
    polys = _random_polygons(rng, 6, 9)
    centre, radius = geo.min_enclosing_circle(polys)
    for poly, c, r in zip(polys, centre, radius, strict=True):
        best = np.inf
        for i, j in itertools.combinations(range(len(poly)), 2):
            cc, rr = 0.5 * (poly[i] + poly[j]), 0.5 * np.linalg.norm(poly[i] - poly[j])
            if (np.linalg.norm(poly - cc, axis=1) <= rr * (1 + 1e-12)).all():
                best = min(best, rr)
        for i, j, k in itertools.combinations(range(len(poly)), 3):
            m = 2 * np.array([poly[j] - poly[i], poly[k] - poly[i]])
            rhs = np.array(
                [(poly[j] ** 2 - poly[i] ** 2).sum(), (poly[k] ** 2 - poly[i] ** 2).sum()]
            )
            cc = np.linalg.solve(m, rhs)
            rr = np.linalg.norm(poly[i] - cc)
            if (np.linalg.norm(poly - cc, axis=1) <= rr * (1 + 1e-12)).all():
                best = min(best, rr)
        assert r == pytest.approx(best, rel=1e-12)
        assert (np.linalg.norm(poly - c, axis=1) <= r * (1 + 1e-12)).all()


def test_bounding_rectangle_matches_brute_force():
    """Rotating calipers = the minimum over every hull-edge direction of the bounding box
    area (brute force); length ≥ width; rectangle a × b gives (a, b) at any angle."""
    rng = np.random.default_rng(2)
    polys = _random_polygons(rng, 20, 30)
    length, width, angle = geo.bounding_rectangle(polys)
    for poly, d1, d2 in zip(polys, length, width, strict=True):
        h = geo.convex_hull(poly)
        e = np.roll(h, -1, axis=0) - h
        u = e / np.linalg.norm(e, axis=1, keepdims=True)
        n = np.stack([-u[:, 1], u[:, 0]], axis=1)
        along, across = np.ptp(h @ u.T, axis=0), np.ptp(h @ n.T, axis=0)
        k = np.argmin(along * across)
        assert d1 * d2 == pytest.approx(along[k] * across[k], rel=1e-12)
        assert d1 >= d2
    for theta in (0.0, 0.4, 2.0):
        rect = geo.rotate(_rectangle(3.0, 1.0, 10), theta) + [5.0, -2.0]
        d1, d2, ang = geo.bounding_rectangle(rect)
        assert (d1, d2) == pytest.approx((3.0, 1.0), rel=1e-12)
        assert ang == pytest.approx(theta % np.pi, abs=1e-12)


def test_inscribed_circle_closed_forms():
    """Largest inscribed circle (distance to the EDGES): square L/2 (the nearest-vertex
    estimate would give L/√2), regular n-gon r cos(π/n), a×b rectangle b/2, and the L-junction
    of a C shape with unit arms 2 − √2 (circle touching two walls and the reflex corner)."""
    for sq in (geo.square(2.0, 4, 0.3), geo.square(2.0, 80, 1.0) + [7.0, 3.0]):
        _, r = geo.max_inscribed_circle(sq, RTOL_IN)
        assert 1.0 / (1 + RTOL_IN) <= r <= 1.0 * (1 + 1e-12)
    for n in (5, 6, 17):
        _, r = geo.max_inscribed_circle(geo.disk(1.0, n, phase=0.2), RTOL_IN)
        assert r == pytest.approx(np.cos(np.pi / n), rel=RTOL_IN)
    _, r = geo.max_inscribed_circle(geo.rotate(_rectangle(2.0, 1.0, 20), 0.5), RTOL_IN)
    assert r == pytest.approx(0.5, rel=RTOL_IN)
    c_shape = np.array([[0, 0], [3, 0], [3, 1], [1, 1], [1, 2], [3, 2], [3, 3], [0, 3.0]])
    centre, r = geo.max_inscribed_circle(c_shape, RTOL_IN)
    assert r == pytest.approx(2 - np.sqrt(2), rel=RTOL_IN)
    assert geo.contains(c_shape, centre[None])[0]


def test_inscribed_circle_beats_dense_search():
    """On random star polygons the circle is valid (centre inside, every edge ≥ r away) and
    no point of a dense grid inside is farther from the edges than r (1 + rtol)."""
    rng = np.random.default_rng(4)
    polys = _random_polygons(rng, 5, 25)
    centre, radius = geo.max_inscribed_circle(polys, RTOL_IN)
    x = np.linspace(-1, 1, 300)
    grid = np.stack(np.meshgrid(x, x), axis=-1).reshape(-1, 2)
    for poly, c, r in zip(polys, centre, radius, strict=True):
        assert geo.contains(poly, c[None])[0]
        assert _edge_distance(poly, c[None])[0] == pytest.approx(r, rel=1e-12)
        inside = grid[geo.contains(poly, grid)]
        assert _edge_distance(poly, inside).max() <= r * (1 + RTOL_IN)


# ---- sphericity ------------------------------------------------------------------------


def test_sphericity_regular_polygon_tends_to_circle():
    """Regular n-gon (n ≡ 0 mod 4) closed forms: S_area = n sin(2π/n)/(2π), S_diam = √S_area,
    S_circle = cos(π/n), S_perim = 2√(πA)/(2 n sin(π/n)), S_WL = 1; all → 1 as n → ∞."""
    for n in (8, 80, 720):
        s = geo.sphericity(geo.disk(1e-4, n, phase=0.1) + [1e-3, 0.0], RTOL_IN)
        s_area = n * np.sin(2 * np.pi / n) / (2 * np.pi)
        assert s.area == pytest.approx(s_area, rel=1e-12)
        assert s.diameter == pytest.approx(np.sqrt(s_area), rel=1e-12)
        assert s.circle_ratio == pytest.approx(np.cos(np.pi / n), rel=RTOL_IN)
        a = 0.5 * n * np.sin(2 * np.pi / n)
        assert s.perimeter == pytest.approx(2 * np.sqrt(np.pi * a) / (2 * n * np.sin(np.pi / n)))
        assert s.width_to_length == pytest.approx(1.0, rel=1e-12)
    for index in (s.area, s.diameter, s.circle_ratio, s.perimeter, s.width_to_length):
        assert 1 - 1e-4 < index <= 1 + 1e-12


def test_sphericity_square():
    """Square: S_area = 2/π, S_diam = √(2/π), S_circle = 1/√2, S_perim = √π/2, S_WL = 1."""
    s = geo.sphericity(geo.square(3e-4, 80, angle=0.6) + [2e-3, 1e-3], RTOL_IN)
    assert s.area == pytest.approx(2 / np.pi, rel=1e-12)
    assert s.diameter == pytest.approx(np.sqrt(2 / np.pi), rel=1e-12)
    assert s.circle_ratio == pytest.approx(1 / np.sqrt(2), rel=RTOL_IN)
    assert s.perimeter == pytest.approx(np.sqrt(np.pi) / 2, rel=1e-12)
    assert s.width_to_length == pytest.approx(1.0, rel=1e-12)


def test_sphericity_rectangle_2_to_1():
    """a × b rectangle: R_circ = √(a²+b²)/2, R_in = b/2, S_perim = 2√(πab)/(2(a+b)),
    S_WL = b/a with the minimum bounding rectangle; with the Feret extents the length is the
    diagonal d = √(a²+b²) and the width the extent across it, 2ab/d, so S_WL = 2ab/d² = 0.8."""
    a, b = 2.0, 1.0
    rectangle = geo.rotate(_rectangle(a, b, 12), 1.1)
    feret = geo.sphericity(rectangle, RTOL_IN)
    d = np.hypot(a, b)
    assert (feret.length, feret.width) == pytest.approx((d, 2 * a * b / d), rel=1e-12)
    assert feret.width_to_length == pytest.approx(0.8, rel=1e-12)
    s = geo.sphericity(rectangle, RTOL_IN, "min_rectangle")
    r_circ = np.hypot(a, b) / 2
    assert s.area == pytest.approx(a * b / (np.pi * r_circ**2), rel=1e-12)
    assert s.diameter == pytest.approx(np.sqrt(a * b / np.pi) / r_circ, rel=1e-12)
    assert s.circle_ratio == pytest.approx(b / 2 / r_circ, rel=RTOL_IN)
    assert s.perimeter == pytest.approx(np.sqrt(np.pi * a * b) / (a + b), rel=1e-12)
    assert s.width_to_length == pytest.approx(b / a, rel=1e-12)


def test_sphericity_ellipse():
    """Fine polygon on an ellipse (a, b), step Δ = 2π/N in the parameter: it is the affine
    image of a regular N-gon, so A = πab sin Δ/Δ exactly, it contains the ellipse scaled by
    cos(Δ/2), hence b cos(Δ/2) ≤ R_in ≤ b and P_ell cos(Δ/2) ≤ P ≤ P_ell (P_ell = 4a E(e²));
    R_circ = a (axis ends are vertices), and the minimum bounding-rectangle area d1·d2 lies
    between those of the scaled and the full ellipse, 4ab cos²(Δ/2) and 4ab; S_WL = b/a to
    the discretisation order Δ² ≈ 1e-5."""
    a, b, n = 3e-4, 1.2e-4, 2000
    delta = 2 * np.pi / n
    s = geo.sphericity(geo.rotate(_ellipse(a, b, n), 0.3) + [1e-3, 4e-3], RTOL_IN)
    area = np.pi * a * b * np.sin(delta) / delta
    assert s.circumscribed_radius == pytest.approx(a, rel=1e-12)
    assert s.area == pytest.approx(area / (np.pi * a**2), rel=1e-12)
    assert s.diameter == pytest.approx(np.sqrt(area / np.pi) / a, rel=1e-12)
    assert b * np.cos(delta / 2) * (1 - RTOL_IN) <= s.inscribed_radius <= b * (1 + 1e-12)
    p_ell = 4 * a * ellipe(1 - (b / a) ** 2)
    p_low, p_high = p_ell * np.cos(delta / 2), p_ell
    s_perim = 2 * np.sqrt(np.pi * area)
    assert s_perim / p_high <= s.perimeter <= s_perim / p_low
    assert 4 * a * b * np.cos(delta / 2) ** 2 <= s.length * s.width <= 4 * a * b * (1 + 1e-12)
    assert s.width_to_length == pytest.approx(b / a, rel=delta**2)


@pytest.mark.parametrize("n", [3, 5, 6, 8, 80])
def test_both_width_lengths_on_regular_polygons(n):
    """Regular n-gon of circumradius R: Feret length 2R (n even) or 2R sin((n−1)π/(2n))
    (n odd, the longest diagonal), and the extent across it 2R cos(π/n) (n ≡ 2 mod 4),
    R(1 + cos(π/n)) (n odd) or 2R (n ≡ 0 mod 4); the minimum bounding rectangle gives the
    same ratio for these polygons."""
    r = 1e-4
    poly = geo.disk(r, n, phase=0.37) + [1e-3, 2e-3]
    length, width = geo.feret_extents(poly)
    if n % 2:
        expected = (2 * r * np.sin((n - 1) * np.pi / (2 * n)), r * (1 + np.cos(np.pi / n)))
    elif n % 4:
        expected = (2 * r, 2 * r * np.cos(np.pi / n))
    else:
        expected = (2 * r, 2 * r)
    assert (length, width) == pytest.approx(expected, rel=1e-12)
    feret = geo.sphericity(poly, RTOL_IN, "feret").width_to_length
    rect = geo.sphericity(poly, RTOL_IN, "min_rectangle").width_to_length
    assert feret == pytest.approx(expected[1] / expected[0], rel=1e-12)
    assert rect == pytest.approx(feret, rel=1e-9)


def test_unknown_width_length_is_a_clear_error():
    with pytest.raises(ValueError, match="width_length must be one of"):
        geo.sphericity(geo.disk(1e-4, 8), RTOL_IN, "caliper")


def test_sphericity_invariant_and_batched():
    """Indices are invariant under rotation, translation, cyclic relabelling and reversal of
    the vertices (R_in within its tolerance), and a batch equals the grain-by-grain result."""
    rng = np.random.default_rng(6)
    polys = _random_polygons(rng, 8, 40) * 1e-4
    s = geo.sphericity(polys, RTOL_IN)
    moved = geo.rotate(np.roll(polys, 7, axis=1), 2.3)[:, ::-1] + [0.1, -0.2]
    t = geo.sphericity(moved, RTOL_IN)
    for name in ("area", "diameter", "perimeter", "width_to_length"):
        np.testing.assert_allclose(getattr(t, name), getattr(s, name), rtol=1e-8)
    np.testing.assert_allclose(t.circle_ratio, s.circle_ratio, rtol=2 * RTOL_IN)
    one = geo.sphericity(polys[3], RTOL_IN)
    assert one.area == s.area[3] and one.width_to_length == s.width_to_length[3]
    for index in (s.area, s.diameter, s.circle_ratio, s.perimeter, s.width_to_length):
        assert ((index > 0) & (index <= 1)).all()


def test_sphericity_bad_input():
    """Zero-area polygons and wrong shapes raise ValueError."""
    with pytest.raises(ValueError, match="zero area"):
        geo.sphericity(np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]))
    with pytest.raises(ValueError, match="shape"):
        geo.sphericity(np.zeros((2, 2, 5, 2)))
