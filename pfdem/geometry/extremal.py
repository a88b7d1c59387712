"""Extremal figures of polygons: convex hull, minimum enclosing circle, minimum-area bounding
rectangle and largest inscribed circle — the lengths behind the sphericity indices.

All work on one polygon ``(V, 2)`` or a batch ``(G, V, 2)`` in metres, either orientation;
per-polygon work is compiled (numba), the algorithms being sequential.

- convex hull: Andrew's monotone chain on the lexicographically sorted vertices; vertices
  within a round-off tolerance of a hull edge are dropped (they change no extremal length).
- minimum enclosing circle: Welzl's algorithm in its iterative move-to-front-free form
  (incremental with three nested loops over a fixed pseudo-random order of the hull
  vertices; expected O(H), exact up to round-off).
- minimum-area bounding rectangle: one side lies on a hull edge (Freeman & Shapira 1975), so
  rotating calipers over the H hull edges find it exactly in O(H).
- Feret extents: the maximum Feret length (the largest vertex-to-vertex distance) and the
  extent of the polygon perpendicular to it, vectorised over the V² vertex pairs.
- largest inscribed circle: the maximum over the polygon of the distance to the nearest EDGE,
  found by a quadtree branch and bound (as in Mapbox's polylabel): a cell of half-size h
  around c can hold no point farther than d(c) + √2·h from the boundary, so cells that
  cannot beat the best radius by more than ``rtol`` are pruned. The result is within the
  relative tolerance ``rtol`` of the exact radius (a guarantee, not an estimate).

======  ======================================================
symbol  meaning
======  ======================================================
H       number of convex hull vertices
R_circ  radius of the minimum enclosing circle, m
R_in    radius of the largest inscribed circle, m
d1, d2  length and width (long and short sides of the minimum-area bounding rectangle, or
        the maximum Feret length and the extent across it), m
======  ======================================================
"""

from __future__ import annotations

import heapq
import warnings

import numpy as np
from numba import njit

from pfdem.geometry.inside import crossing_and_distance
from pfdem.geometry.polygon import as_batch, centroid

HULL_RTOL = 1e-12
"""Hull vertices closer than this × extent to the line of their neighbours are dropped."""

INSCRIBED_RTOL = 1e-3
"""Default relative tolerance of the largest inscribed circle radius (5× finer than the 0.5 %
the sphericity indices need; the cost grows as 1/rtol along ridges of equal distance, e.g.
between two parallel flat sides)."""

MAX_CELLS = 1_000_000
"""Cell budget of the inscribed-circle search per polygon (a warning reports the bound
reached if it runs out)."""


def _check(vertices: np.ndarray) -> np.ndarray:
    if np.ndim(vertices) not in (2, 3):
        raise ValueError(f"vertices must have shape (V, 2) or (G, V, 2), got {np.shape(vertices)}")
    return as_batch(vertices)


def _unbatch(x: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    return x[0] if np.ndim(vertices) == 2 else x


@njit(cache=True)
def _hull(p: np.ndarray) -> np.ndarray:
    """Counter-clockwise hull vertices (H, 2) of points ``p`` (V, 2) (monotone chain)."""
    n = p.shape[0]
    order = np.argsort(p[:, 1], kind="mergesort")
    order = order[np.argsort(p[order, 0], kind="mergesort")]  # lexicographic (x, y)
    extent = max(p[:, 0].max() - p[:, 0].min(), p[:, 1].max() - p[:, 1].min())
    tol = HULL_RTOL * extent * extent
    h = np.empty((2 * n, 2))
    k = 0
    for sweep in range(2):
        start = k
        for m in range(n):
            i = order[m] if sweep == 0 else order[n - 1 - m]
            x, y = p[i, 0], p[i, 1]
            while k >= start + 2:
                ux, uy = h[k - 1, 0] - h[k - 2, 0], h[k - 1, 1] - h[k - 2, 1]
                if ux * (y - h[k - 2, 1]) - uy * (x - h[k - 2, 0]) > tol:
                    break
                k -= 1
            h[k, 0] = x
            h[k, 1] = y
            k += 1
        k -= 1  # the last point of each chain starts the other
    return h[: max(k, 1)].copy()


@njit(cache=True)
def _circle2(ax: float, ay: float, bx: float, by: float) -> tuple[float, float, float]:
    return 0.5 * (ax + bx), 0.5 * (ay + by), 0.5 * np.hypot(bx - ax, by - ay)


@njit(cache=True)
def _circle3(
    ax: float, ay: float, bx: float, by: float, cx: float, cy: float
) -> tuple[float, float, float]:
    """Circumcircle of three points; for (nearly) collinear ones, the circle on the farthest
    pair as diameter."""
    ux, uy, wx, wy = bx - ax, by - ay, cx - ax, cy - ay
    d = 2.0 * (ux * wy - uy * wx)
    u2, w2 = ux * ux + uy * uy, wx * wx + wy * wy
    if abs(d) <= 1e-14 * (u2 + w2):
        best = _circle2(ax, ay, bx, by)
        for cand in (_circle2(ax, ay, cx, cy), _circle2(bx, by, cx, cy)):
            if cand[2] > best[2]:
                best = cand
        return best
    ox = (wy * u2 - uy * w2) / d
    oy = (ux * w2 - wx * u2) / d
    return ax + ox, ay + oy, np.hypot(ox, oy)


@njit(cache=True)
def _min_circle_one(p: np.ndarray) -> tuple[float, float, float]:
    """Minimum enclosing circle (x, y, r) of hull points ``p`` (H, 2) (Welzl, iterative)."""
    h = p.shape[0]
    order = np.arange(h)
    state = np.uint64(0x9E3779B97F4A7C15)  # fixed xorshift seed: deterministic order
    for i in range(h - 1, 0, -1):
        state ^= state << np.uint64(13)
        state ^= state >> np.uint64(7)
        state ^= state << np.uint64(17)
        j = int(state % np.uint64(i + 1))
        order[i], order[j] = order[j], order[i]
    q = p[order]
    extent = max(q[:, 0].max() - q[:, 0].min(), q[:, 1].max() - q[:, 1].min())
    eps = 1e-12 * extent
    cx, cy, r = q[0, 0], q[0, 1], 0.0
    for i in range(1, h):
        if np.hypot(q[i, 0] - cx, q[i, 1] - cy) <= r + eps:
            continue
        cx, cy, r = q[i, 0], q[i, 1], 0.0
        for j in range(i):
            if np.hypot(q[j, 0] - cx, q[j, 1] - cy) <= r + eps:
                continue
            cx, cy, r = _circle2(q[i, 0], q[i, 1], q[j, 0], q[j, 1])
            for k in range(j):
                if np.hypot(q[k, 0] - cx, q[k, 1] - cy) <= r + eps:
                    continue
                cx, cy, r = _circle3(q[i, 0], q[i, 1], q[j, 0], q[j, 1], q[k, 0], q[k, 1])
    return cx, cy, r


@njit(cache=True)
def _min_circle_batch(v: np.ndarray) -> np.ndarray:
    out = np.empty((v.shape[0], 3))
    for g in range(v.shape[0]):
        out[g, 0], out[g, 1], out[g, 2] = _min_circle_one(_hull(v[g]))
    return out


@njit(cache=True)
def _rectangle_one(p: np.ndarray) -> tuple[float, float, float]:
    """(side along the hull edge, side across it, edge angle) of the minimum-area bounding
    rectangle of hull points ``p`` (H, 2), ccw, by rotating calipers."""
    h = p.shape[0]
    if h < 3:
        return np.hypot(p[-1, 0] - p[0, 0], p[-1, 1] - p[0, 1]), 0.0, 0.0
    best_area = np.inf
    best = (0.0, 0.0, 0.0)
    far = hi = lo = 0  # calipers: farthest across, extreme forward, extreme backward
    for e in range(h):
        ax, ay = p[e, 0], p[e, 1]
        bx, by = p[(e + 1) % h, 0], p[(e + 1) % h, 1]
        length = np.hypot(bx - ax, by - ay)
        ux, uy = (bx - ax) / length, (by - ay) / length  # along the edge; inward normal (-uy, ux)
        if e == 0:
            for m in range(h):  # first edge: place the calipers by a full scan
                if -uy * (p[m, 0] - ax) + ux * (p[m, 1] - ay) > -uy * (p[far, 0] - ax) + ux * (
                    p[far, 1] - ay
                ):
                    far = m
                if ux * p[m, 0] + uy * p[m, 1] > ux * p[hi, 0] + uy * p[hi, 1]:
                    hi = m
                if ux * p[m, 0] + uy * p[m, 1] < ux * p[lo, 0] + uy * p[lo, 1]:
                    lo = m
        else:  # the calipers only turn forward as the edge direction turns ccw
            for _ in range(h):
                nxt = (far + 1) % h
                if -uy * (p[nxt, 0] - p[far, 0]) + ux * (p[nxt, 1] - p[far, 1]) <= 0.0:
                    break
                far = nxt
            for _ in range(h):
                nxt = (hi + 1) % h
                if ux * (p[nxt, 0] - p[hi, 0]) + uy * (p[nxt, 1] - p[hi, 1]) <= 0.0:
                    break
                hi = nxt
            for _ in range(h):
                nxt = (lo + 1) % h
                if ux * (p[nxt, 0] - p[lo, 0]) + uy * (p[nxt, 1] - p[lo, 1]) >= 0.0:
                    break
                lo = nxt
        across = -uy * (p[far, 0] - ax) + ux * (p[far, 1] - ay)
        along = ux * (p[hi, 0] - p[lo, 0]) + uy * (p[hi, 1] - p[lo, 1])
        if along * across < best_area:
            best_area = along * across
            best = (along, across, np.arctan2(uy, ux))
    return best


@njit(cache=True)
def _rectangle_batch(v: np.ndarray) -> np.ndarray:
    out = np.empty((v.shape[0], 3))
    for g in range(v.shape[0]):
        out[g, 0], out[g, 1], out[g, 2] = _rectangle_one(_hull(v[g]))
    return out


@njit(cache=True)
def _signed_distance(v: np.ndarray, x: float, y: float) -> float:
    odd, d2 = crossing_and_distance(v, x, y)
    return np.sqrt(d2) if odd else -np.sqrt(d2)


@njit(cache=True)
def _inscribed_one(
    v: np.ndarray, x0: float, y0: float, rtol: float, max_cells: int
) -> tuple[float, float, float, float]:
    """Largest inscribed circle (x, y, r) of polygon ``v`` (V, 2), starting from (x0, y0),
    and the proven upper bound on r (≤ r (1 + rtol) unless the cell budget ran out)."""
    xmin, xmax = v[:, 0].min(), v[:, 0].max()
    ymin, ymax = v[:, 1].min(), v[:, 1].max()
    size = min(xmax - xmin, ymax - ymin)
    best_x, best_y = x0, y0
    best_d = _signed_distance(v, x0, y0)
    cx, cy = 0.5 * (xmin + xmax), 0.5 * (ymin + ymax)
    d = _signed_distance(v, cx, cy)
    if d > best_d:
        best_x, best_y, best_d = cx, cy, d
    half = 0.5 * size
    heap = [(-np.inf, 0.0, 0.0, 0.0, 0.0)]  # (−upper bound, x, y, half-size, distance)
    heap.pop()
    x = xmin
    while x < xmax:
        y = ymin
        while y < ymax:
            d = _signed_distance(v, x + half, y + half)
            heapq.heappush(heap, (-(d + half * np.sqrt(2.0)), x + half, y + half, half, d))
            y += size
        x += size
    n_cells = len(heap)
    upper = best_d
    while len(heap) > 0:
        bound, x, y, h, d = heapq.heappop(heap)
        upper = max(-bound, best_d)
        if d > best_d:
            best_x, best_y, best_d = x, y, d
        if -bound - best_d <= rtol * max(best_d, 0.0):
            break  # the best remaining cell cannot beat the best point by more than rtol
        if n_cells > max_cells:
            break
        h *= 0.5
        for sx in (-1.0, 1.0):
            for sy in (-1.0, 1.0):
                px, py = x + sx * h, y + sy * h
                dp = _signed_distance(v, px, py)
                heapq.heappush(heap, (-(dp + h * np.sqrt(2.0)), px, py, h, dp))
        n_cells += 4
    return best_x, best_y, best_d, upper


@njit(cache=True)
def _inscribed_batch(v: np.ndarray, start: np.ndarray, rtol: float, max_cells: int) -> np.ndarray:
    out = np.empty((v.shape[0], 4))
    for g in range(v.shape[0]):
        out[g, 0], out[g, 1], out[g, 2], out[g, 3] = _inscribed_one(
            v[g], start[g, 0], start[g, 1], rtol, max_cells
        )
    return out


def convex_hull(vertices: np.ndarray) -> np.ndarray:
    """Convex hull ``(H, 2)`` m, counter-clockwise, of one polygon or point set ``(V, 2)`` m."""
    if np.ndim(vertices) != 2:
        raise ValueError(f"convex_hull takes one (V, 2) array, got shape {np.shape(vertices)}")
    return _hull(as_batch(vertices)[0])


def min_enclosing_circle(vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Minimum enclosing circle of polygons ``(V, 2)`` or ``(G, V, 2)`` m.

    Returns centre ``(2,)`` / ``(G, 2)`` m and radius ``()`` / ``(G,)`` m.
    """
    out = _min_circle_batch(_check(vertices))
    return _unbatch(out[:, :2], vertices), _unbatch(out[:, 2], vertices)


def bounding_rectangle(vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Minimum-area bounding rectangle of polygons ``(V, 2)`` or ``(G, V, 2)`` m.

    Returns length d1 ≥ width d2 (m) and the direction of the length side (rad, in [0, π)),
    each ``()`` / ``(G,)``.
    """
    out = _rectangle_batch(_check(vertices))
    along_is_long = out[:, 0] >= out[:, 1]
    length = np.where(along_is_long, out[:, 0], out[:, 1])
    width = np.where(along_is_long, out[:, 1], out[:, 0])
    angle = np.mod(out[:, 2] + np.where(along_is_long, 0.0, 0.5 * np.pi), np.pi)
    return (
        _unbatch(length, vertices),
        _unbatch(width, vertices),
        _unbatch(angle, vertices),
    )


def feret_extents(vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Maximum Feret length d1 (the largest distance between two vertices) and the extent d2
    of the polygon perpendicular to that pair, of polygons ``(V, 2)`` or ``(G, V, 2)`` m;
    each ``()`` / ``(G,)`` m. (The original code's length and width: a 2:1 rectangle has
    d2/d1 = 4/5, against 1/2 for the minimum-area bounding rectangle.)"""
    v = _check(vertices)
    gap = v[:, :, None, :] - v[:, None, :, :]  # (G, V, V, 2)
    squared = (gap**2).sum(axis=-1).reshape(v.shape[0], -1)
    far = squared.argmax(axis=1)
    pair = gap.reshape(v.shape[0], -1, 2)[np.arange(v.shape[0]), far]  # (G, 2)
    length = np.sqrt(squared[np.arange(v.shape[0]), far])
    across = np.stack([-pair[:, 1], pair[:, 0]], axis=-1) / length[:, None]
    projection = (v * across[:, None, :]).sum(axis=-1)
    width = projection.max(axis=1) - projection.min(axis=1)
    return _unbatch(length, vertices), _unbatch(width, vertices)


def max_inscribed_circle(
    vertices: np.ndarray, rtol: float = INSCRIBED_RTOL
) -> tuple[np.ndarray, np.ndarray]:
    """Largest circle inside polygons ``(V, 2)`` or ``(G, V, 2)`` m (distance to the edges).

    The radius is proven within the relative tolerance ``rtol`` below the exact one (a
    RuntimeWarning gives the bound reached if ``MAX_CELLS`` cells did not suffice). Returns
    centre ``(2,)`` / ``(G, 2)`` m and radius ``()`` / ``(G,)`` m; ValueError for a polygon
    of zero area.
    """
    if not 0 < rtol < 1:
        raise ValueError(f"rtol must be in (0, 1), got {rtol}")
    v = _check(vertices)
    out = _inscribed_batch(v, centroid(v), rtol, MAX_CELLS)
    if (out[:, 2] <= 0).any():
        bad = np.nonzero(out[:, 2] <= 0)[0]
        raise ValueError(f"no interior point found in polygon(s) {bad[:10].tolist()}")
    gap = out[:, 3] / out[:, 2] - 1
    if (gap > rtol).any():
        bad = np.nonzero(gap > rtol)[0]
        warnings.warn(
            f"inscribed circle of polygon(s) {bad[:10].tolist()} only within relative "
            f"{gap[bad].max():.2e} of exact after {MAX_CELLS} cells",
            RuntimeWarning,
            stacklevel=2,
        )
    return _unbatch(out[:, :2], vertices), _unbatch(out[:, 2], vertices)
