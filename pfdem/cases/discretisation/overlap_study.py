"""The overlap study of the ``discretisation`` case: how well the narrow phase estimates the
overlap δ of two disks, or of a disk and a wall, when each disk is an inscribed n-gon."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pfdem import dem
from pfdem.dem.walls import BOTTOM
from pfdem.dem.walls import oedometer as oedometer_box
from pfdem.geometry import polygon
from pfdem.state import UNDISSOLVABLE, Grains, Walls

SPACING = 5.0  # distance between neighbouring test set-ups / R: they never touch


@dataclass(frozen=True, slots=True)
class OverlapTest:
    """One (n, δ) test: the set-ups and the estimated overlaps of each rotation."""

    n_vertices: int
    overlap: float  # δ/R
    grain_grain: np.ndarray  # (K,) m   δ̂ of each grain–grain pair (0: not detected)
    grain_wall: np.ndarray  # (K,) m    δ̂ of each grain–wall set-up
    grains: Grains  # the 3K test grains (pair grains first, then the wall grains)
    walls: Walls


def overlap_test(
    n_vertices: int, overlap: float, radius: float, rng: np.random.Generator, rotations: int
) -> OverlapTest:
    """Estimate δ = ``overlap``·``radius`` (m) on ``rotations`` randomly rotated n-gon set-ups,
    all in one state, so that one call of :func:`pfdem.dem.overlaps` measures them all.

    Pair k: grains 2k, 2k+1 at x_k ∓ (R − δ/2), y = SPACING·R; wall set-up k: grain 2K + k
    at (x_k, R − δ) above the bottom wall y = 0; x_k = SPACING·R·k.
    """
    k = rotations
    r, delta = radius, overlap * radius
    x = SPACING * r * np.arange(k)
    half = r - 0.5 * delta
    centres = np.concatenate(
        [
            np.stack(
                [np.stack([x - half, x + half], axis=1).ravel(), np.full(2 * k, SPACING * r)], 1
            ),
            np.stack([x, np.full(k, r - delta)], axis=1),
        ]
    )
    phase = rng.uniform(0.0, 2 * np.pi / n_vertices, 3 * k)
    outline = polygon.disk(np.full(3 * k, r), n_vertices, phase) + centres[:, None, :]
    grains = dem.polygons(outline, np.ones(3 * k), np.full(3 * k, UNDISSOLVABLE))
    walls = oedometer_box(-SPACING * r, x[-1] + SPACING * r, 0.0, 2 * SPACING * r, 0.0)
    i, j, d = dem.overlaps(grains, walls)
    pair = np.zeros(k)
    pair_hit = (j == i + 1) & (i < 2 * k) & (i % 2 == 0)
    pair[i[pair_hit] // 2] = d[pair_hit]
    wall = np.zeros(k)
    wall_hit = (i >= 2 * k) & (j == -1 - BOTTOM)
    wall[i[wall_hit] - 2 * k] = d[wall_hit]
    return OverlapTest(n_vertices, float(overlap), pair, wall, grains, walls)


def record(test: OverlapTest) -> dict[str, float]:
    """Quartiles of e = δ̂/δ − 1 and the undetected fraction, for both contact types (an
    undetected contact counts as an estimate of 0, e = −1)."""
    delta = test.overlap * float(test.grains.radius.mean())
    out = {"n_vertices": test.n_vertices, "overlap_true": test.overlap}
    for name, est in (("gg", test.grain_grain), ("gw", test.grain_wall)):
        q1, q2, q3 = np.quantile(est / delta - 1.0, [0.25, 0.5, 0.75])
        out |= {
            f"overlap_error_{name}_q1": float(q1),
            f"overlap_error_{name}_median": float(q2),
            f"overlap_error_{name}_q3": float(q3),
            f"overlap_missed_{name}": float(np.mean(est <= 0.0)),
        }
    return out
