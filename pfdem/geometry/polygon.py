"""Exact properties and generators of simple polygons, vectorised over any leading axes.

Vertices are arrays ``(..., V, 2)`` in metres, the polygon closed implicitly (the last vertex
joins the first); grains are listed counter-clockwise. Every function here works on one polygon
``(V, 2)`` or on a batch ``(G, V, 2)`` alike. The exact properties come from one compiled pass
over the edges (Green's theorem), done about the vertex mean so that grains far from the origin
keep their digits.

======  ======================================================
symbol  meaning
======  ======================================================
A       signed area (positive for counter-clockwise), m²
c       centroid, m
J       polar second moment of area about the centroid, m⁴
P       perimeter, m
======  ======================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from pfdem.geometry import libm


def as_batch(vertices: np.ndarray, name: str = "vertices") -> np.ndarray:
    """Check polygons ``(..., V, 2)`` m and return them as a contiguous float ``(G, V, 2)`` batch.

    Raises ValueError (naming ``name``) for a wrong shape, fewer than 3 vertices or a
    non-finite coordinate.
    """
    v = np.asarray(vertices, dtype=float)
    if v.ndim < 2 or v.shape[-1] != 2:
        raise ValueError(f"{name} must have shape (..., V, 2), got {v.shape}")
    if v.shape[-2] < 3:
        raise ValueError(f"{name} needs at least 3 vertices per polygon, got {v.shape[-2]}")
    batch = np.ascontiguousarray(v.reshape(-1, v.shape[-2], 2))
    if not np.isfinite(batch).all():
        bad = np.unique(np.nonzero(~np.isfinite(batch))[0])
        raise ValueError(f"{name} has non-finite coordinates in polygon(s) {bad[:10].tolist()}")
    return batch


@njit(cache=True, error_model="numpy")
def _edge_sums(v: np.ndarray) -> np.ndarray:
    """(G, 5): A, c_x, c_y, J, P of each polygon of ``v`` (G, V, 2)."""
    n_poly, n_vert = v.shape[0], v.shape[1]
    out = np.empty((n_poly, 5))
    for g in range(n_poly):
        ox = 0.0
        oy = 0.0
        for i in range(n_vert):
            ox += v[g, i, 0]
            oy += v[g, i, 1]
        ox /= n_vert
        oy /= n_vert
        a = sx = sy = j = per = 0.0
        x0 = v[g, n_vert - 1, 0] - ox
        y0 = v[g, n_vert - 1, 1] - oy
        for i in range(n_vert):
            x1 = v[g, i, 0] - ox
            y1 = v[g, i, 1] - oy
            cr = x0 * y1 - x1 * y0
            a += cr
            sx += (x0 + x1) * cr
            sy += (y0 + y1) * cr
            j += cr * (x0 * x0 + x0 * x1 + x1 * x1 + y0 * y0 + y0 * y1 + y1 * y1)
            per += np.sqrt((x1 - x0) ** 2 + (y1 - y0) ** 2)
            x0 = x1
            y0 = y1
        a *= 0.5
        cx = sx / (6.0 * a)
        cy = sy / (6.0 * a)
        out[g, 0] = a
        out[g, 1] = cx + ox
        out[g, 2] = cy + oy
        out[g, 3] = j / 12.0 - a * (cx * cx + cy * cy)
        out[g, 4] = per
    return out


def _sums(vertices: np.ndarray, need_area: bool) -> tuple[np.ndarray, tuple[int, ...]]:
    """Edge sums of ``vertices`` (..., V, 2) and the leading shape; ``need_area`` rejects
    zero-area polygons (their centroid and second moment are undefined)."""
    batch = as_batch(vertices)
    out = _edge_sums(batch)
    if need_area and (out[:, 0] == 0).any():
        bad = np.nonzero(out[:, 0] == 0)[0]
        raise ValueError(f"polygon(s) {bad[:10].tolist()} have zero area: no centroid")
    return out, np.shape(vertices)[:-2]


@dataclass(frozen=True, slots=True)
class Properties:
    """Exact properties of polygons with leading shape ``(...)``."""

    area: np.ndarray  # (...) m²   signed, > 0 counter-clockwise
    centroid: np.ndarray  # (..., 2) m
    polar_moment: np.ndarray  # (...) m⁴  about the centroid, sign of the area
    perimeter: np.ndarray  # (...) m


def properties(vertices: np.ndarray) -> Properties:
    """A, c, J and P of polygons ``(..., V, 2)`` m in one pass (what a grain update needs)."""
    out, lead = _sums(vertices, need_area=True)
    return Properties(
        area=out[:, 0].reshape(lead),
        centroid=out[:, 1:3].reshape(lead + (2,)),
        polar_moment=out[:, 3].reshape(lead),
        perimeter=out[:, 4].reshape(lead),
    )


def area(vertices: np.ndarray) -> np.ndarray:
    """Signed area by the shoelace formula.

    Parameters
    ----------
    vertices : (..., V, 2) float, m

    Returns
    -------
    (...,) float, m² — positive for counter-clockwise vertices.
    """
    out, lead = _sums(vertices, need_area=False)
    return out[:, 0].reshape(lead)


def equivalent_radius(area: np.ndarray) -> np.ndarray:
    """R_eq = √(A/π) (m) of areas ``area`` (...,) m², 0 for a non-positive area."""
    return np.sqrt(np.maximum(area, 0.0) / np.pi)


def centroid(vertices: np.ndarray) -> np.ndarray:
    """Area centroid, ``(..., 2)`` m, of polygons ``(..., V, 2)`` m (ValueError if A = 0)."""
    out, lead = _sums(vertices, need_area=True)
    return out[:, 1:3].reshape(lead + (2,))


def polar_moment(vertices: np.ndarray) -> np.ndarray:
    """Polar second moment of area about the centroid, ``(...,)`` m⁴.

    Multiplied by a surface density σ (kg/m²) it is the moment of inertia (kg m²) of the
    grain; the sign follows the orientation, so counter-clockwise polygons give J > 0.
    """
    out, lead = _sums(vertices, need_area=True)
    return out[:, 3].reshape(lead)


def perimeter(vertices: np.ndarray) -> np.ndarray:
    """Perimeter, ``(...,)`` m, of polygons ``(..., V, 2)`` m."""
    out, lead = _sums(vertices, need_area=False)
    return out[:, 4].reshape(lead)


def lengths(vectors: np.ndarray) -> np.ndarray:
    """Euclidean length of ``(..., 2)`` vectors (m), ``(...)``: the numbers of
    ``np.linalg.norm(vectors, axis=-1)`` bit for bit, eight times faster on grain outlines
    (numpy's reduction over an axis of two is slow)."""
    v = np.asarray(vectors, dtype=float)
    return np.sqrt(v[..., 0] * v[..., 0] + v[..., 1] * v[..., 1])


def rotate(vertices: np.ndarray, angle: np.ndarray | float) -> np.ndarray:
    """Rotate ``(..., V, 2)`` m about the origin by ``angle`` rad (scalar or ``(...,)``)."""
    angle = np.asarray(angle, dtype=float)
    c, s = np.cos(angle)[..., None], np.sin(angle)[..., None]
    x, y = vertices[..., 0], vertices[..., 1]
    return np.stack([c * x - s * y, s * x + c * y], axis=-1)


def disk(
    radius: np.ndarray | float, n_vertices: int, phase: np.ndarray | float = 0.0
) -> np.ndarray:
    """Regular ``n_vertices``-gon inscribed in circles of ``radius`` m, centred at the origin.

    Returns ``(..., n_vertices, 2)`` m, counter-clockwise, first vertex at polar angle
    ``phase`` rad.
    """
    radius = np.asarray(radius, dtype=float)
    step = 2 * np.pi * np.arange(n_vertices) / n_vertices
    theta = np.asarray(phase, dtype=float)[..., None] + step
    return radius[..., None, None] * np.stack([np.cos(theta), np.sin(theta)], axis=-1)


def square(
    side: np.ndarray | float, n_vertices: int, angle: np.ndarray | float = 0.0
) -> np.ndarray:
    """Squares of ``side`` m with ``n_vertices`` on the boundary, the four corners included.

    The remaining vertices are spread evenly by arc length along the sides; ``n_vertices``
    must be a multiple of 4. The square is rotated by ``angle`` rad and centred at the origin.
    Returns ``(..., n_vertices, 2)`` m, counter-clockwise.
    """
    if n_vertices % 4:
        raise ValueError(f"a square needs a multiple of 4 vertices, got {n_vertices}")
    side = np.asarray(side, dtype=float)
    per_side = n_vertices // 4
    u = np.arange(per_side) / per_side  # position along a side, corner first
    corners = np.array([[0.5, -0.5], [0.5, 0.5], [-0.5, 0.5], [-0.5, -0.5]])
    nxt = np.roll(corners, -1, axis=0)
    unit = (corners[:, None, :] + u[None, :, None] * (nxt - corners)[:, None, :]).reshape(-1, 2)
    return rotate(side[..., None, None] * unit, angle)


def turning(vertices: np.ndarray) -> np.ndarray:
    """Exterior angle (rad, positive where a counter-clockwise outline turns left) at every
    vertex of polygons ``(..., V, 2)`` m, ``(..., V)``."""
    v = np.asarray(vertices, dtype=float)
    before = v - np.roll(v, 1, axis=-2)
    after = np.roll(v, -1, axis=-2) - v
    cross = before[..., 0] * after[..., 1] - before[..., 1] * after[..., 0]
    return libm.arctan2(cross, (before * after).sum(axis=-1))


def resample(contour: np.ndarray, n_vertices: int) -> np.ndarray:
    """Resample one closed contour ``(M, 2)`` m to ``n_vertices`` points evenly spaced by arc
    length, counter-clockwise, starting at the point of smallest polar angle about its
    centroid (so that successive resamplings of a slowly changing shape stay aligned).
    """
    pts = np.asarray(contour, dtype=float)
    if len(pts) > 1 and np.allclose(pts[0], pts[-1]):
        pts = pts[:-1]
    if len(pts) < 3:
        raise ValueError(f"a contour needs at least 3 distinct points, got {len(pts)}")
    if area(pts) < 0:
        pts = pts[::-1]
    closed = np.vstack([pts, pts[:1]])
    seg = np.linalg.norm(np.diff(closed, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    c = centroid(pts)
    start_angle = libm.arctan2(pts[:, 1] - c[1], pts[:, 0] - c[0])
    start = s[np.argmin(np.mod(start_angle, 2 * np.pi))]
    targets = np.mod(start + s[-1] * np.arange(n_vertices) / n_vertices, s[-1])
    x = np.interp(targets, s, closed[:, 0])
    y = np.interp(targets, s, closed[:, 1])
    return np.stack([x, y], axis=-1)


def redistribute(vertices: np.ndarray, corner_turn: float, straighten: float = 0.0) -> np.ndarray:
    """Spread the vertices of one polygon ``(V, 2)`` m evenly by arc length between its
    corners, keeping every corner where it is.

    Corners are the vertices turning by at least ``corner_turn`` rad; each run of the outline
    between two corners gets a share of the other vertices in proportion to its length, so
    straight sides stay exactly straight and sharp corners stay sharp. A run whose vertices
    all lie within ``straighten`` (m) of the chord between its corners is laid on that chord
    (a side straight to within the resolution of what measured it). Without corners the
    vertices are spread along the whole outline from vertex 0.
    """
    v = np.asarray(vertices, dtype=float)
    n = len(v)
    corners = np.flatnonzero(np.abs(turning(v)) >= corner_turn)
    if len(corners) == 0:
        corners = np.array([0])
    if len(corners) == n:
        return v.copy()
    closed = np.vstack([v, v[:1]])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(closed, axis=0), axis=1))])
    start = s[corners]
    length = np.diff(np.append(start, start[0] + s[-1]))
    share = (n - len(corners)) * length / length.sum()
    count = np.floor(share).astype(int)
    extra = n - len(corners) - count.sum()
    count[np.argsort(count - share, kind="stable")[:extra]] += 1
    runs = zip(start, length, count, strict=True)
    targets = np.mod(
        np.concatenate([a + ell * np.arange(k + 1) / (k + 1) for a, ell, k in runs]), s[-1]
    )
    out = np.stack(
        [np.interp(targets, s, closed[:, 0]), np.interp(targets, s, closed[:, 1])], axis=-1
    )
    if straighten > 0.0 and len(corners) > 1:
        first = 0  # the run's corner in ``out``
        for q, (c, k) in enumerate(zip(corners, count, strict=True)):
            d = corners[(q + 1) % len(corners)]
            a, chord = v[c], v[d] - v[c]
            between = v[(c + 1 + np.arange((d - c - 1) % n)) % n]
            off = np.abs(chord[0] * (between[:, 1] - a[1]) - chord[1] * (between[:, 0] - a[0]))
            if np.all(off <= straighten * np.hypot(chord[0], chord[1])):
                out[first + 1 : first + k + 1] = a + np.arange(1, k + 1)[:, None] / (k + 1) * chord
            first += k + 1
    return out


def crossing_chord(a: np.ndarray, b: np.ndarray) -> float:
    """Largest distance (m) between crossings of the closed outlines ``a`` and ``b`` (V, 2) m:
    the chord of their contact zone in 2D, 0 when they do not cross twice."""
    r = np.roll(a, -1, axis=0) - a
    s = np.roll(b, -1, axis=0) - b
    denom = r[:, None, 0] * s[None, :, 1] - r[:, None, 1] * s[None, :, 0]
    qp = b[None, :, :] - a[:, None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (qp[..., 0] * s[None, :, 1] - qp[..., 1] * s[None, :, 0]) / denom
        v = (qp[..., 0] * r[:, None, 1] - qp[..., 1] * r[:, None, 0]) / denom
    hit = (denom != 0) & (t >= 0) & (t < 1) & (v >= 0) & (v < 1)
    points = (a[:, None, :] + t[..., None] * r[:, None, :])[hit]
    if len(points) < 2:
        return 0.0
    return float(np.max(np.linalg.norm(points[:, None] - points[None], axis=-1)))
