"""Acid dissolution on the grain patch: prescribed rate, squares that erode as squares (or
round, in the old regime), fixed centroid."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.distance import directed_hausdorff

from pfdem.config import PhaseFieldParams
from pfdem.coupling import acid
from pfdem.geometry import polygon, sphericity

PARAMS = PhaseFieldParams()


def dissolve_iterations(
    shape, n, gain=1.0, method="signed_distance", tilt=96.0, extraction="track"
):
    ctx = acid.patch(float(np.linalg.norm(shape, axis=-1).max()), PARAMS)
    depth = 0.005 * float(np.sqrt(polygon.area(shape) / np.pi).mean())
    control = acid.Control(acid.tilt(PARAMS, tilt), depth, gain, method, extraction)
    history = [shape]
    for _ in range(n):
        d = acid.dissolve(history[-1], ctx, PARAMS, control)
        history.append(d.shape)
        shifts = d.shift
    return np.stack(history), depth, shifts


def erode_square(tilt, extraction, left=0.4, side=420e-6, angle=0.3):
    """A lone square dissolved with the case's rate control until ``left`` of its area is
    left: (outline about the original centre, Hausdorff distance to the square of the same
    area / its side, smallest interior η, iterations)."""
    shape = polygon.square(side, 80, angle=angle)[None]
    a0 = float(polygon.area(shape)[0])
    depth = 0.005 * np.sqrt(a0 / np.pi)
    ctx = acid.patch(float(np.linalg.norm(shape, axis=-1).max()), PARAMS)
    control = acid.Control(acid.tilt(PARAMS, tilt), depth, extraction=extraction)
    centre, interior, n = np.zeros(2), 1.0, 0
    while polygon.area(shape)[0] > left * a0:
        before = np.sqrt(polygon.area(shape)[0] / np.pi)
        d = acid.dissolve(shape, ctx, PARAMS, control)
        shape, centre, interior, n = d.shape, centre + d.shift[0], min(interior, d.interior), n + 1
        control = control.corrected(before - np.sqrt(d.area[0] / np.pi))
    outline = shape[0] + centre
    ideal = polygon.square(np.sqrt(polygon.area(outline)), 4, angle=angle)
    a, b = polygon.resample(outline, 4000), polygon.resample(ideal, 4000)
    far = max(directed_hausdorff(a, b)[0], directed_hausdorff(b, a)[0])
    return outline, far / np.sqrt(polygon.area(outline)), interior, n


def test_square_dissolved_to_60_percent_stays_a_square():
    """The default regime (tilt 96·16h/3, tracked outlines) erodes a 420 µm square to 40 % of
    its area as uniform erosion would: within 3 % of the side of the square of the same area
    (measured 1.3 %), its interior at η = 1, in the schedule's 74 iterations. The old regime
    (tilt 0.5·16h/3, resampled contours) rounds it: 11.9 % measured."""
    _, far, interior, n = erode_square(96.0, "track")
    assert far <= 0.03 and interior >= 0.99 and 70 <= n <= 78
    _, far_old, _, _ = erode_square(0.5, "contour")
    assert far_old > 0.08


def test_lone_square_dissolves_at_the_prescribed_rate_and_the_contour_rounds_it():
    """Equivalent radius falls by the target depth per iteration (within 10 %), the area
    sphericity rises as the corners round (old regime: low tilt, resampled contours), the
    centroid stays put."""
    square = polygon.square(450e-6, 80, angle=0.3)[None]
    history, depth, shift = dissolve_iterations(square, 6, tilt=0.5, extraction="contour")
    r_eq = np.sqrt(polygon.area(history[:, 0]) / np.pi)
    per_iteration = -np.diff(r_eq) / depth
    assert np.all(np.abs(per_iteration - 1) < 0.10), per_iteration
    s = sphericity(history[:, 0]).area
    assert np.all(np.diff(s) > 0) and s[-1] > s[0] + 0.03
    assert np.abs(shift).max() < 1e-3 * depth


@pytest.mark.parametrize("method", ["radial", "signed_distance"])
def test_disk_stays_a_disk(method):
    disk = polygon.disk(300e-6, 80)[None]
    history, depth, _ = dissolve_iterations(disk, 6, method=method)
    assert sphericity(history[-1, 0]).circle_ratio >= 0.98
    r_eq = np.sqrt(polygon.area(history[:, 0]) / np.pi)
    assert np.all(np.abs(-np.diff(r_eq) / depth - 1) < 0.10)


def test_gain_corrects_the_interval():
    """A gain equal to target/achieved brings the achieved reduction onto the target."""
    disk = polygon.disk(300e-6, 80)[None]
    history, depth, _ = dissolve_iterations(disk, 1)
    achieved = (
        np.sqrt(polygon.area(history[0]) / np.pi) - np.sqrt(polygon.area(history[1]) / np.pi)
    )[0]
    corrected, _, _ = dissolve_iterations(disk, 1, gain=depth / achieved)
    drop = (
        np.sqrt(polygon.area(corrected[0]) / np.pi) - np.sqrt(polygon.area(corrected[1]) / np.pi)
    )[0]
    assert drop == pytest.approx(depth, rel=0.01)


@pytest.mark.parametrize("fraction", [0.0, -1.0])
def test_a_tilt_that_would_not_dissolve_is_refused(fraction):
    with pytest.raises(ValueError, match="tilt fraction"):
        acid.tilt(PARAMS, fraction)
