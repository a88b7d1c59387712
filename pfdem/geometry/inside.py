"""Point-in-polygon (which points lie in which polygons, boundary included) and the signed
distance to a polygon's edges.

The test is Franklin's crossing number (a ray from the point towards +x switches inside/outside
at each edge it crosses) with the half-open rule: an edge counts when exactly one of its ends
lies strictly above the point's y. A ray through a vertex then crosses once where the boundary
passes and zero or two times at a local extremum, so points level with a vertex are classified
correctly (the strict rule (y_a − y)(y_b − y) < 0 drops both edges there). Points within
``tol`` of an edge or vertex count as inside, whatever the orientation of the polygon.

======  ======================================================
symbol  meaning
======  ======================================================
G       number of polygons
V       vertices per polygon (closed implicitly)
P       points tested per polygon
tol     boundary tolerance, m (default 1e-12 × polygon extent)
======  ======================================================
"""

from __future__ import annotations

import numpy as np
from numba import njit

from pfdem.geometry.polygon import as_batch

BOUNDARY_RTOL = 1e-12
"""Default boundary tolerance relative to the polygon's bounding-box extent."""


@njit(cache=True)
def crossing_and_distance(v: np.ndarray, x: float, y: float) -> tuple[bool, float]:
    """(odd crossing number, squared distance to the nearest edge) of point (x, y) for one
    polygon ``v`` (V, 2); shared by :func:`contains` and the inscribed-circle search."""
    n_vert = v.shape[0]
    odd = False
    d2 = np.inf
    ax = v[n_vert - 1, 0]
    ay = v[n_vert - 1, 1]
    for i in range(n_vert):
        bx = v[i, 0]
        by = v[i, 1]
        dx = bx - ax
        dy = by - ay
        if (ay > y) != (by > y):
            if x < ax + (y - ay) * dx / dy:
                odd = not odd
        len2 = dx * dx + dy * dy
        t = 0.0
        if len2 > 0.0:
            t = min(1.0, max(0.0, ((x - ax) * dx + (y - ay) * dy) / len2))
        ex = ax + t * dx - x
        ey = ay + t * dy - y
        d2 = min(d2, ex * ex + ey * ey)
        ax = bx
        ay = by
    return odd, d2


@njit(cache=True)
def _contains_kernel(v: np.ndarray, pts: np.ndarray, tol: np.ndarray) -> np.ndarray:
    n_poly, n_pts = v.shape[0], pts.shape[1]
    shared = pts.shape[0] == 1
    out = np.empty((n_poly, n_pts), dtype=np.bool_)
    for g in range(n_poly):
        gp = 0 if shared else g
        tol2 = tol[g] * tol[g]
        for p in range(n_pts):
            odd, d2 = crossing_and_distance(v[g], pts[gp, p, 0], pts[gp, p, 1])
            out[g, p] = odd or d2 <= tol2
    return out


@njit(cache=True)
def _signed_distance_kernel(v: np.ndarray, pts: np.ndarray) -> np.ndarray:
    out = np.empty(pts.shape[0])
    for p in range(pts.shape[0]):
        odd, d2 = crossing_and_distance(v, pts[p, 0], pts[p, 1])
        out[p] = -np.sqrt(d2) if odd else np.sqrt(d2)
    return out


def signed_distance(vertices: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Distance ``(P,)`` m from ``points`` (P, 2) m to the edges of one polygon ``(V, 2)`` m,
    negative inside (level-set sign), in one compiled pass without (P, V) temporaries."""
    if np.ndim(vertices) != 2:
        raise ValueError(f"vertices must have shape (V, 2), got {np.shape(vertices)}")
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or not np.isfinite(pts).all():
        raise ValueError(f"points must be finite with shape (P, 2), got {pts.shape}")
    return _signed_distance_kernel(as_batch(vertices)[0], np.ascontiguousarray(pts))


@njit(cache=True)
def _lattice_kernel(v, xs, ys, limit):
    n_vert, nx, ny = v.shape[0], xs.shape[0], ys.shape[0]
    x0, y0 = xs[0], ys[0]
    hx, hy = xs[1] - xs[0], ys[1] - ys[0]
    d2 = np.full((ny, nx), limit * limit)
    # the distance near each edge: only the nodes of the edge's box grown by ``limit``
    for i in range(n_vert):
        ax, ay = v[i - 1, 0], v[i - 1, 1]
        bx, by = v[i, 0], v[i, 1]
        dx, dy = bx - ax, by - ay
        len2 = dx * dx + dy * dy
        c0 = max(0, int(np.floor((min(ax, bx) - limit - x0) / hx)))
        c1 = min(nx - 1, int(np.ceil((max(ax, bx) + limit - x0) / hx)))
        r0 = max(0, int(np.floor((min(ay, by) - limit - y0) / hy)))
        r1 = min(ny - 1, int(np.ceil((max(ay, by) + limit - y0) / hy)))
        for r in range(r0, r1 + 1):
            y = ys[r]
            for c in range(c0, c1 + 1):
                x = xs[c]
                t = 0.0
                if len2 > 0.0:
                    t = min(1.0, max(0.0, ((x - ax) * dx + (y - ay) * dy) / len2))
                ex = ax + t * dx - x
                ey = ay + t * dy - y
                d2[r, c] = min(d2[r, c], ex * ex + ey * ey)
    # the sign: the crossing number of every node of a row from that row's edge crossings
    out = np.empty((ny, nx))
    cross = np.empty(n_vert)
    for r in range(ny):
        y = ys[r]
        k = 0
        for i in range(n_vert):
            ax, ay = v[i - 1, 0], v[i - 1, 1]
            bx, by = v[i, 0], v[i, 1]
            if (ay > y) != (by > y):
                cross[k] = ax + (y - ay) * (bx - ax) / (by - ay)
                k += 1
        for c in range(nx):
            x = xs[c]
            odd = False
            for j in range(k):
                if x < cross[j]:
                    odd = not odd
            dist = np.sqrt(d2[r, c])
            out[r, c] = -dist if odd else dist
    return out


def signed_distance_lattice(
    vertices: np.ndarray, xs: np.ndarray, ys: np.ndarray, limit: float
) -> np.ndarray:
    """:func:`signed_distance` at the nodes of a lattice, ``(ny, nx)`` m, clipped to
    ±``limit`` m: the same numbers within ``limit`` of the polygon ``(V, 2)`` m, found only in
    the band around its edges (a cosine rebuild needs no more), so the cost grows with the
    perimeter, not with the lattice.

    Parameters
    ----------
    vertices : (V, 2) float, m — one polygon.
    xs, ys : (nx,), (ny,) float, m — evenly spaced, increasing node coordinates.
    limit : float, m — distances beyond it are returned as ±limit.
    """
    if not limit > 0:
        raise ValueError(f"limit must be > 0 m, got {limit}")
    xs, ys = np.asarray(xs, dtype=float), np.asarray(ys, dtype=float)
    return _lattice_kernel(as_batch(vertices)[0], xs, ys, float(limit))


def contains(vertices: np.ndarray, points: np.ndarray, tol: float | None = None) -> np.ndarray:
    """Whether each point lies inside (or on the boundary of) each polygon.

    Parameters
    ----------
    vertices : (V, 2) or (G, V, 2) float, m — polygons, either orientation.
    points : (P, 2) float, m, tested against every polygon, or (G, P, 2), one set per polygon.
    tol : float, m, optional — points within ``tol`` of an edge or vertex count as inside;
        default ``1e-12`` × the polygon's bounding-box extent (absorbs round-off of points
        constructed on an edge).

    Returns
    -------
    (P,) bool for one polygon, (G, P) bool for a batch.
    """
    if np.ndim(vertices) not in (2, 3):
        raise ValueError(f"vertices must have shape (V, 2) or (G, V, 2), got {np.shape(vertices)}")
    v = as_batch(vertices)
    pts = np.asarray(points, dtype=float)
    if pts.ndim not in (2, 3) or pts.shape[-1] != 2:
        raise ValueError(f"points must have shape (P, 2) or (G, P, 2), got {pts.shape}")
    if pts.ndim == 3 and pts.shape[0] != v.shape[0]:
        raise ValueError(f"points {pts.shape} do not match {v.shape[0]} polygons")
    if not np.isfinite(pts).all():
        raise ValueError("points has non-finite coordinates")
    if tol is None:
        tols = BOUNDARY_RTOL * np.ptp(v, axis=1).max(axis=1)
    elif tol >= 0:
        tols = np.full(v.shape[0], float(tol))
    else:
        raise ValueError(f"tol must be >= 0 m, got {tol}")
    pts3 = np.ascontiguousarray(pts.reshape((-1,) + pts.shape[-2:]))
    out = _contains_kernel(v, pts3, tols)
    return out[0] if np.ndim(vertices) == 2 else out
