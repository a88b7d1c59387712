"""Exact polygon properties, generators, point-in-polygon and the Monte Carlo estimator
against closed forms."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from pfdem import geometry as geo
from pfdem.geometry import polygon


def _regular(n: int, r: float) -> tuple[float, float, float]:
    """Closed forms of the regular n-gon of circumradius r: A, J (about the centre), P."""
    a = 0.5 * n * r**2 * np.sin(2 * np.pi / n)
    return a, a * r**2 / 6 * (2 + np.cos(2 * np.pi / n)), 2 * n * r * np.sin(np.pi / n)


def _random_polygons(rng: np.random.Generator, g: int, v: int) -> np.ndarray:
    """Star-shaped (simple) random polygons, ccw, radii in [0.5, 1.5] mm."""
    theta = np.sort(rng.uniform(0, 2 * np.pi, (g, v)), axis=1)
    r = 1e-3 * rng.uniform(0.5, 1.5, (g, v))
    return np.stack([r * np.cos(theta), r * np.sin(theta)], axis=-1)


@pytest.mark.parametrize("n", [3, 4, 7, 80])
def test_regular_ngon_closed_forms(n):
    """A = n r²/2 sin(2π/n), J = A r²/6 (2 + cos(2π/n)), P = 2 n r sin(π/n), c = centre."""
    r = 2e-4
    shift = np.array([3e-3, -1e-3])
    v = geo.disk(r, n, phase=0.3) + shift
    a, j, p = _regular(n, r)
    props = geo.properties(v)
    assert props.area == pytest.approx(a, rel=1e-13)
    assert props.polar_moment == pytest.approx(j, rel=1e-11)
    assert props.perimeter == pytest.approx(p, rel=1e-13)
    np.testing.assert_allclose(props.centroid, shift, rtol=0, atol=1e-15)
    assert geo.area(v) == props.area and geo.polar_moment(v) == props.polar_moment


def test_ngon_converges_to_circle_at_second_order():
    """n-gon → circle: A → πr², J → πr⁴/2, P → 2πr with error ∝ 1/n² (ratio 4 per doubling)."""
    r = 1.0
    errs = []
    for n in (64, 128, 256):
        p = geo.properties(geo.disk(r, n))
        errs.append(
            [
                np.pi - p.area,
                np.pi / 2 - p.polar_moment,
                2 * np.pi - p.perimeter,
            ]
        )
    errs = np.array(errs)
    assert (errs > 0).all()
    np.testing.assert_allclose(errs[:-1] / errs[1:], 4.0, rtol=0.01)
    assert errs[-1, 1] / (np.pi / 2) < 1e-3


def test_rectangle_square_triangle_closed_forms():
    """Rectangle a×b: A = ab, J = ab(a²+b²)/12; square (with edge vertices): J = L⁴/6;
    triangle: c = mean of the vertices, J = A (a²+b²+c²)/36 with a, b, c the sides."""
    a, b = 3e-4, 1e-4
    rect = np.array([[0, 0], [a, 0], [a, b], [0, b]]) + [1e-3, 2e-3]
    p = geo.properties(rect)
    assert p.area == pytest.approx(a * b, rel=1e-12)
    assert p.polar_moment == pytest.approx(a * b * (a**2 + b**2) / 12, rel=1e-10)
    np.testing.assert_allclose(p.centroid, [1e-3 + a / 2, 2e-3 + b / 2], rtol=1e-13)

    side = 2e-4
    sq = geo.square(side, 40, angle=0.7)
    p = geo.properties(sq)
    assert p.area == pytest.approx(side**2, rel=1e-12)
    assert p.polar_moment == pytest.approx(side**4 / 6, rel=1e-11)
    assert p.perimeter == pytest.approx(4 * side, rel=1e-12)

    tri = np.array([[0.0, 0.0], [4.0, 0.5], [1.0, 3.0]])
    sides2 = (np.diff(np.vstack([tri, tri[:1]]), axis=0) ** 2).sum(axis=1)
    (ux, uy), (wx, wy) = tri[1] - tri[0], tri[2] - tri[0]
    area = 0.5 * abs(ux * wy - uy * wx)
    p = geo.properties(tri)
    assert p.area == pytest.approx(area, rel=1e-14)
    np.testing.assert_allclose(p.centroid, tri.mean(axis=0), rtol=1e-14)
    assert p.polar_moment == pytest.approx(area * sides2.sum() / 36, rel=1e-13)


def test_orientation_sign():
    """Clockwise vertices give A < 0 and J < 0 with the same centroid (documented sign)."""
    v = geo.disk(1.0, 9) + [0.2, 0.1]
    p, q = geo.properties(v), geo.properties(v[::-1])
    assert q.area == pytest.approx(-p.area) and q.polar_moment == pytest.approx(-p.polar_moment)
    np.testing.assert_allclose(q.centroid, p.centroid)


def test_properties_invariant_under_rigid_motion_and_batched():
    """A, J, P invariant and c covariant under rotation + translation far from the origin;
    the batch (G, V, 2) equals the polygon-by-polygon result."""
    rng = np.random.default_rng(3)
    v = _random_polygons(rng, 20, 50)
    angle = rng.uniform(0, 2 * np.pi, 20)
    shift = rng.uniform(-1.0, 1.0, (20, 2))  # 1 m away from 1 mm grains
    w = geo.rotate(v, angle) + shift[:, None, :]
    p, q = geo.properties(v), geo.properties(w)
    np.testing.assert_allclose(q.area, p.area, rtol=1e-9)
    np.testing.assert_allclose(q.polar_moment, p.polar_moment, rtol=1e-7)
    np.testing.assert_allclose(q.perimeter, p.perimeter, rtol=1e-9)
    np.testing.assert_allclose(
        q.centroid, geo.rotate(p.centroid[:, None, :], angle)[:, 0] + shift, rtol=0, atol=1e-15
    )
    one = [geo.properties(x) for x in v]
    np.testing.assert_array_equal(p.area, [o.area for o in one])
    assert geo.centroid(v.reshape(4, 5, 50, 2)).shape == (4, 5, 2)


def test_bad_input_raises():
    """Wrong shapes, too few vertices, NaN and zero area give ValueErrors, not NaN."""
    with pytest.raises(ValueError, match="shape"):
        geo.area(np.zeros((5, 3)))
    with pytest.raises(ValueError, match="at least 3"):
        geo.area(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="non-finite"):
        geo.area(np.array([[0, 0], [1, 0], [np.nan, 1]]))
    with pytest.raises(ValueError, match="zero area"):
        geo.centroid(np.array([[0, 0], [1, 0], [2, 0]]))


def test_square_generator_corners_and_boundary():
    """square(): n vertices on the boundary, the four corners among them, ccw, evenly spaced."""
    side, n = 3.0, 24
    v = geo.square(side, n)
    assert np.allclose(np.abs(v).max(axis=1), side / 2)  # every vertex on a side
    for corner in itertools.product((-1.5, 1.5), repeat=2):
        assert np.isclose(np.linalg.norm(v - corner, axis=1), 0).any()
    assert geo.area(v) > 0
    np.testing.assert_allclose(np.linalg.norm(np.roll(v, -1, 0) - v, axis=1), 4 * side / n)
    with pytest.raises(ValueError, match="multiple of 4"):
        geo.square(1.0, 10)


def test_resample_arc_length_ccw():
    """resample(): ccw output, equal arc-length spacing, shape kept (area error ∝ 1/V²)."""
    t = np.linspace(0, 2 * np.pi, 2000, endpoint=False)
    ellipse = np.stack([2 * np.cos(t), np.sin(t)], axis=1)[::-1]  # clockwise input
    v = geo.resample(ellipse, 200)
    assert geo.area(v) > 0
    seg = np.linalg.norm(np.roll(v, -1, 0) - v, axis=1)
    assert seg.std() / seg.mean() < 1e-2  # chords of equal arcs, curvature varies
    assert geo.area(v) == pytest.approx(2 * np.pi, rel=2e-3)


# ---- point in polygon ------------------------------------------------------------------


def test_contains_vertex_level_points():
    """Franklin's test with the half-open rule: points whose y equals a vertex's y are
    classified correctly (the original strict rule called the centre of this diamond and of
    an 8-vertex square 'outside')."""
    diamond = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
    pts = np.array([[0.0, 0.0], [0.9, 0.0], [-0.9, 0.0], [2.0, 0.0], [-2.0, 0.0], [0.0, 1.5]])
    np.testing.assert_array_equal(geo.contains(diamond, pts), [1, 1, 1, 0, 0, 0])
    sq = geo.square(1.0, 8)  # vertices at (±0.5, 0) and (0, ±0.5)
    pts = np.array([[0.0, 0.0], [0.0, 0.25], [0.0, -0.5 + 1e-9], [-0.7, 0.0], [0.0, 0.7]])
    np.testing.assert_array_equal(geo.contains(sq, pts), [1, 1, 1, 0, 0])


def test_contains_boundary_counts_as_inside():
    """Points on an edge or at a vertex count as inside (documented rule), for both
    orientations; just outside (1e-9 of 1) is outside."""
    sq = geo.square(1.0, 4, angle=0.3)
    mid = 0.5 * (sq + np.roll(sq, -1, axis=0))
    outward = mid / np.linalg.norm(mid, axis=1, keepdims=True)
    pts = np.vstack([sq, mid, mid + 1e-9 * outward, mid - 1e-9 * outward])
    expect = np.r_[np.ones(8, bool), np.zeros(4, bool), np.ones(4, bool)]
    np.testing.assert_array_equal(geo.contains(sq, pts), expect)
    np.testing.assert_array_equal(geo.contains(sq[::-1], pts), expect)


def test_contains_batch_matches_area_fraction():
    """(G, V, 2) against shared (P, 2) points; the inside fraction of a uniform grid over a
    disk's box tends to A/A_box (grid error ∝ h), and concave shapes work."""
    polys = np.stack([geo.disk(1.0, 60), geo.square(1.5, 60), geo.disk(0.5, 60) + [0.3, 0]])
    x = (np.arange(400) + 0.5) / 400 * 2 - 1
    grid = np.stack(np.meshgrid(x, x), axis=-1).reshape(-1, 2)
    inside = geo.contains(polys, grid)
    assert inside.shape == (3, grid.shape[0])
    np.testing.assert_allclose(inside.mean(axis=1) * 4, geo.area(polys), rtol=5e-3)
    # concave "C": the notch is outside
    c_shape = np.array([[0, 0], [3, 0], [3, 1], [1, 1], [1, 2], [3, 2], [3, 3], [0, 3.0]])
    np.testing.assert_array_equal(
        geo.contains(c_shape, np.array([[2.0, 1.5], [0.5, 1.5], [2.0, 0.5]])), [0, 1, 1]
    )
    with pytest.raises(ValueError, match="points"):
        geo.contains(polys, np.zeros((2, 5, 2)))


def test_signed_distance_square():
    """Signed distance to a square of half-side 1: −(1 − max|x|) inside, Euclidean distance
    to the nearest edge or corner outside."""
    sq = geo.square(2.0, 16)
    pts = np.array([[0.0, 0.0], [0.5, 0.2], [3.0, 0.0], [2.0, 2.0], [1.0, 0.3]])
    np.testing.assert_allclose(
        geo.signed_distance(sq, pts), [-1.0, -0.5, 2.0, np.sqrt(2.0), 0.0], atol=1e-15
    )


# ---- Monte Carlo -----------------------------------------------------------------------


def test_monte_carlo_within_four_standard_errors():
    """Paper appendix B estimator: m, r, I within 4 standard errors of the exact values."""
    rng = np.random.default_rng(11)
    polys = np.concatenate([_random_polygons(rng, 4, 40), geo.square(1e-3, 40, 0.4)[None]])
    sigma = 2650.0 * 1e-3  # kg/m² (ρ L for a 1 mm thick grain)
    est = geo.monte_carlo(polys, sigma, n_points=20000, seed=5)
    exact = geo.properties(polys)
    assert (np.abs(est.mass - sigma * exact.area) < 4 * est.mass_se).all()
    assert (np.abs(est.centre - exact.centroid) < 4 * est.centre_se).all()
    assert (np.abs(est.inertia - sigma * exact.polar_moment) < 4 * est.inertia_se).all()
    assert (est.mass_se / est.mass < 0.01).all()


def test_monte_carlo_standard_errors_are_honest():
    """Over 400 independent estimates of one grain, (estimate − exact)/SE has mean ≈ 0 and
    standard deviation ≈ 1 (bounds: 4 sampling standard deviations, 4/√400 and 4/√800)."""
    v = np.broadcast_to(geo.disk(1.0, 30, phase=0.1) + [0.5, 0.0], (400, 30, 2))
    est = geo.monte_carlo(v, 1.0, n_points=3000, seed=np.random.default_rng(7))
    exact = geo.properties(v[0])
    for z in (
        (est.mass - exact.area) / est.mass_se,
        (est.centre[:, 0] - exact.centroid[0]) / est.centre_se[:, 0],
        (est.inertia - exact.polar_moment) / est.inertia_se,
    ):
        assert abs(z.mean()) < 4 / np.sqrt(400)
        assert abs(z.std() - 1) < 4 / np.sqrt(800)


def test_monte_carlo_reproducible_and_checked():
    """The same seed gives the same estimate; bad density or n_points are errors."""
    v = geo.disk(1.0, 12)
    a = geo.monte_carlo(v, 1.0, n_points=500, seed=3)
    b = geo.monte_carlo(v, 1.0, n_points=500, seed=3)
    assert a.mass == b.mass and a.mass.shape == () and a.centre.shape == (2,)
    with pytest.raises(ValueError, match="surface_density"):
        geo.monte_carlo(v, -1.0, seed=1)
    with pytest.raises(ValueError, match="n_points"):
        geo.monte_carlo(v, 1.0, n_points=1, seed=1)


def test_redistribute_keeps_corners_and_spreads_the_sides_evenly():
    """A square whose side vertices have slid along the sides gets them back evenly spaced,
    its corners untouched and its area exact; a regular polygon without corners is left as
    it is."""
    square = polygon.square(2.0, 40, angle=0.2)
    slid = square.copy()
    side = square[1] - square[0]
    slid[1:10] += 0.04 * np.sin(np.arange(1, 10))[:, None] * side  # still on the first side
    got = polygon.redistribute(slid, corner_turn=0.2)
    shift = np.argmin(np.linalg.norm(got - square[0], axis=1))
    np.testing.assert_allclose(np.roll(got, -shift, axis=0), square, atol=1e-12)
    assert polygon.area(got) == pytest.approx(4.0, rel=1e-12)
    ngon = polygon.disk(1.0, 30)
    np.testing.assert_allclose(polygon.redistribute(ngon, corner_turn=0.3), ngon, atol=1e-12)
    np.testing.assert_allclose(polygon.turning(ngon), 2 * np.pi / 30, rtol=1e-12)


@pytest.mark.parametrize("angle", [0.0, 0.3])
def test_lattice_signed_distance_equals_the_full_one_in_its_band(angle):
    """The banded lattice distance gives the full signed distance bit for bit within its
    limit (nodes level with vertices and edges on lattice lines included, angle 0) and ±limit
    with the right sign beyond it."""
    from pfdem.geometry import inside

    xs = np.linspace(-3e-4, 3e-4, 61)
    ys = np.linspace(-3.2e-4, 2.8e-4, 61)
    X, Y = np.meshgrid(xs, ys)
    for outline in (polygon.square(3e-4, 40, angle=angle), polygon.disk(2e-4, 30, angle)):
        full = inside.signed_distance(outline, np.column_stack([X.ravel(), Y.ravel()]))
        full = full.reshape(X.shape)
        band = inside.signed_distance_lattice(outline, xs, ys, limit=4e-5)
        near = np.abs(full) < 4e-5
        assert near.sum() > 100 and (~near).sum() > 100
        np.testing.assert_array_equal(band[near], full[near])
        np.testing.assert_array_equal(band[~near], np.sign(full[~near]) * 4e-5)


def test_redistribute_straightens_sides_within_the_tolerance_only():
    """Side vertices 1e-4 off their chord are laid on it with a 1e-3 tolerance (the four
    corners stay, every other vertex turns by 0) and left where they are with 1e-6."""
    square = polygon.square(2.0, 40, angle=0.2)
    noisy = square + 1e-4 * np.random.default_rng(0).standard_normal(square.shape)
    noisy[::10] = square[::10]
    flat = polygon.redistribute(noisy, corner_turn=0.2, straighten=1e-3)
    shift = np.argmin(np.linalg.norm(flat - square[0], axis=1))
    np.testing.assert_allclose(np.roll(flat, -shift, axis=0), square, atol=1e-12)
    kept = polygon.redistribute(noisy, corner_turn=0.2, straighten=1e-6)
    assert np.sort(np.abs(polygon.turning(kept)))[-5] > 1e-4


def test_crossing_chord_of_two_circles_is_their_common_chord():
    """Two unit circles (2000-gons) at centre distance d cross on the chord 2√(1 − d²/4)."""
    d = 1.2
    a = polygon.disk(np.ones(1), 2000)[0]
    b = a + np.array([d, 0.0])
    assert polygon.crossing_chord(a, b) == pytest.approx(2 * np.sqrt(1 - d * d / 4), rel=1e-5)
    assert polygon.crossing_chord(a, a + np.array([2.5, 0.0])) == 0.0


def test_lengths_are_numpys_norm_bit_for_bit():
    """The DEM's outline records (edge normals, Hertz radii) use lengths; numpy's norm made
    them before, so the numbers of every run stay the same only if these agree exactly."""
    rng = np.random.default_rng(3)
    v = rng.normal(size=(500, 80, 2)) * rng.lognormal(0.0, 8.0, size=(500, 1, 1))
    assert np.array_equal(polygon.lengths(v), np.linalg.norm(v, axis=-1))
    assert polygon.lengths(np.array([3.0, 4.0])) == 5.0
