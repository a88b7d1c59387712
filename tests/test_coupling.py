"""DEM ↔ phase-field geometry: cosine rebuild and η = ½ extraction."""

from __future__ import annotations

import numpy as np
import pytest

from pfdem import phasefield
from pfdem.coupling import dem_to_pf, pf_to_dem
from pfdem.geometry import polygon


def lattice(half: float, n: int):
    x = np.linspace(-half, half, n)
    X, Y = np.meshgrid(x, x)
    return x, x, np.column_stack([X.ravel(), Y.ravel()])


def test_boundary_radius_is_the_exact_ray_edge_intersection():
    """r(θ) of a square is (L/2)/cos(φ) for every angle, across the 0/2π wrap-around."""
    L = 2.0
    sq = polygon.square(L, 8, angle=0.3)
    theta = np.linspace(-np.pi, 3 * np.pi, 1001)
    phi = np.mod(theta - 0.3 + np.pi / 4, np.pi / 2) - np.pi / 4
    np.testing.assert_allclose(
        dem_to_pf.boundary_radius(sq, theta), (L / 2) / np.cos(phi), rtol=1e-12
    )


def test_cosine_profile_mid_slope_matches_allen_cahn():
    """w = (π/2)·w_slope gives the tanh profile's mid-slope −1/w_slope at η = ½."""
    kappa, h = 3e-12, 0.1
    w_slope = phasefield.slope_width(kappa, h)
    w = phasefield.cosine_width(kappa, h)
    s = np.array([-1e-12, 1e-12])
    slope = np.diff(dem_to_pf.cosine_profile(s, w))[0] / 2e-12
    assert slope == pytest.approx(-1 / w_slope, rel=1e-6)
    assert dem_to_pf.cosine_profile(np.array([0.0]), w)[0] == pytest.approx(0.5)


@pytest.mark.parametrize("method", ["radial", "signed_distance"])
@pytest.mark.parametrize("shape", ["disk", "square"])
def test_rebuild_then_extract_returns_the_polygon(shape, method):
    """extract(rebuild(polygon)) has the polygon's area and centroid to O(dx²)."""
    size = 400e-6
    x, y, pts = lattice(400e-6, 161)  # dx = 5 µm
    dx = x[1] - x[0]
    if shape == "disk":
        outline = polygon.disk(size / 2, 80)
    else:
        outline = polygon.square(size, 80, angle=0.4)
    outline = outline + np.array([20e-6, -15e-6])
    eta = dem_to_pf.rebuild(outline[None], pts, width=4 * dx, method=method)[0]
    got = pf_to_dem.extract(eta.reshape(len(y), len(x)), x, y, 80)
    exact = polygon.properties(outline)
    assert got.pieces == 1 and got.lost_area == 0.0
    assert got.area == pytest.approx(exact.area, rel=5e-4)
    np.testing.assert_allclose(got.centroid, exact.centroid, atol=0.05 * dx)


def test_extract_keeps_the_largest_piece_and_reports_the_rest():
    x, y, pts = lattice(500e-6, 201)
    big = polygon.disk(200e-6, 60) + np.array([-150e-6, 0.0])
    speck = polygon.disk(40e-6, 60) + np.array([350e-6, 0.0])
    eta = dem_to_pf.rebuild(np.stack([big, speck]), pts, width=20e-6).max(axis=0)
    got = pf_to_dem.extract(eta.reshape(len(y), len(x)), x, y, 60)
    assert got.pieces == 2
    assert got.area == pytest.approx(float(polygon.area(big)), rel=0.01)
    assert got.lost_area == pytest.approx(float(polygon.area(speck)), rel=0.05)


def test_extract_returns_none_when_the_grain_is_gone_and_rejects_nan():
    x = y = np.linspace(0, 1e-3, 11)
    assert pf_to_dem.extract(np.full((11, 11), 0.4), x, y, 20) is None
    bad = np.zeros((11, 11))
    bad[3, 3] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        pf_to_dem.extract(bad, x, y, 20)


def test_non_star_shaped_grain_uses_the_signed_distance():
    """An L-shaped grain, not star-shaped about its centroid, is rebuilt without artefacts."""
    L = np.array([[0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]], float) * 100e-6
    L = polygon.resample(np.vstack([L, L[:1]]), 120)
    x, y, pts = lattice(400e-6, 161)
    eta = dem_to_pf.rebuild(L[None], pts, width=20e-6)[0]
    got = pf_to_dem.extract(eta.reshape(len(y), len(x)), x, y, 120)
    assert got.area == pytest.approx(5e-8, rel=0.02)


@pytest.mark.parametrize("shape", ["disk", "square"])
def test_track_of_a_rebuilt_field_returns_the_polygon_itself(shape):
    """The η = ½ level of a rebuild is the polygon: tracking it moves no vertex by more than
    a hundredth of a node spacing, and a square keeps its four exact corners."""
    x, y, pts = lattice(400e-6, 161)  # dx = 5 µm
    dx = x[1] - x[0]
    if shape == "disk":
        outline = polygon.disk(180e-6, 80)
    else:
        outline = polygon.square(300e-6, 80, angle=0.4)
    outline = outline + np.array([20e-6, -15e-6])
    eta = dem_to_pf.rebuild(outline[None], pts, width=12 * dx, method="signed_distance")[0]
    got = pf_to_dem.track(eta.reshape(len(y), len(x)), x, y, outline, reach=12 * dx)
    shift = np.argmin(np.linalg.norm(got.vertices - outline[0], axis=1))
    np.testing.assert_allclose(np.roll(got.vertices, -shift, axis=0), outline, atol=0.01 * dx)
    assert got.pieces == 1 and got.lost_area == 0.0


def test_track_moves_a_square_by_a_uniform_offset_and_keeps_it_square():
    """A field rebuilt from the square's inward offset by d (a smaller square) tracked from
    the old square: the new polygon is the offset square, corners and all."""
    x, y, pts = lattice(400e-6, 161)
    dx = x[1] - x[0]
    old = polygon.square(300e-6, 80, angle=0.3)
    d = 0.7 * dx
    new = polygon.square(300e-6 - 2 * d, 80, angle=0.3)
    eta = dem_to_pf.rebuild(new[None], pts, width=12 * dx, method="signed_distance")[0]
    got = pf_to_dem.track(eta.reshape(len(y), len(x)), x, y, old, reach=12 * dx)
    shift = np.argmin(np.linalg.norm(got.vertices - new[0], axis=1))
    np.testing.assert_allclose(np.roll(got.vertices, -shift, axis=0), new, atol=0.02 * dx)


def test_track_falls_back_to_the_contour_when_the_front_is_out_of_reach():
    """A previous polygon far from the field's front cannot be followed: the contour's
    outline is returned, the same as extract's."""
    x, y, pts = lattice(400e-6, 161)
    dx = x[1] - x[0]
    grain = polygon.disk(150e-6, 60)
    eta = dem_to_pf.rebuild(grain[None], pts, width=8 * dx)[0].reshape(len(y), len(x))
    got = pf_to_dem.track(eta, x, y, polygon.disk(300e-6, 60), reach=8 * dx)
    np.testing.assert_array_equal(got.vertices, pf_to_dem.extract(eta, x, y, 60).vertices)
    assert pf_to_dem.track(np.full((161, 161), 0.4), x, y, grain, reach=8 * dx) is None


def test_convex_extraction_is_the_hull_at_the_contours_area():
    """An L-shaped field's convex outline turns left at every vertex (no reflex corner for the
    DEM's support climbing) and keeps the contour's area."""
    L = np.array([[0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]], float) * 100e-6
    L = polygon.resample(np.vstack([L, L[:1]]), 120)
    x, y, pts = lattice(400e-6, 161)
    eta = dem_to_pf.rebuild(L[None], pts, width=20e-6)[0].reshape(len(y), len(x))
    plain = pf_to_dem.extract(eta, x, y, 120)
    hull = pf_to_dem.extract(eta, x, y, 120, convex=True)
    assert polygon.turning(plain.vertices).min() < -1.0
    assert polygon.turning(hull.vertices).min() > -1e-9
    assert hull.area == pytest.approx(plain.area, rel=1e-12)
