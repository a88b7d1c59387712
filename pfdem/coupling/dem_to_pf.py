"""DEM → phase field: build each grain's η from its polygon, or move it with the grain.

- :func:`rebuild` — the Deconstruction–Rebuild cosine profile from the polygon (acid case);
- :func:`follow` — the existing field carried by the grain's rigid motion (pressure solution);
- :func:`assign_variables` — grains that can never touch share a phase variable.

The paper's Deconstruction–Rebuild profile (§2.3): with s the signed distance of a node to the
grain boundary along the ray from the centroid (s < 0 inside) and w the interface width,

    η = 1                                     for s ≤ −w/2
    η = ½ [1 + cos(π (s + w/2) / w)]          for |s| < w/2
    η = 0                                     for s ≥ w/2.

Its mid-slope equals that of the Allen–Cahn equilibrium profile when w = (π/2)·w_slope,
w_slope = √(κ/2h) (:func:`pfdem.phasefield.cosine_width`), so a rebuilt grain does not relax
on its own. The boundary radius along a ray, r(θ), is the exact intersection of the ray
with the polygon edge that spans θ (linear between vertices, wrapping round at 2π), not the
radius of the nearest vertex. Grains that are not star-shaped about their centroid use the
true signed distance to the polygon instead.

======  ==============================================================
symbol  meaning
======  ==============================================================
w       cosine-profile width, m
r(θ)    boundary distance from the centroid along polar angle θ, m
s       signed distance to the boundary (negative inside), m
======  ==============================================================
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage, spatial

from pfdem.geometry import libm, polygon
from pfdem.geometry.inside import signed_distance, signed_distance_lattice


def cosine_profile(s: np.ndarray, width: float) -> np.ndarray:
    """η of signed distances ``s`` (any shape, m; negative inside) for a profile ``width`` m."""
    t = np.clip((s + 0.5 * width) / width, 0.0, 1.0)
    return 0.5 * (1.0 + np.cos(np.pi * t))


def star_shaped(vertices: np.ndarray) -> bool:
    """True when every ray from the origin crosses the polygon ``(V, 2)`` m exactly once,
    i.e. the vertex polar angles increase monotonically round one turn."""
    theta = libm.arctan2(vertices[:, 1], vertices[:, 0])
    step = np.mod(np.diff(np.append(theta, theta[0])), 2 * np.pi)
    return bool(np.all(step > 0) and np.all(step < np.pi) and abs(step.sum() - 2 * np.pi) < 1e-9)


def boundary_radius(vertices: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """r(θ): distance from the origin to the boundary of a star-shaped polygon.

    Parameters
    ----------
    vertices : (V, 2) float, m — counter-clockwise, star-shaped about the origin.
    theta : (...) float, rad — polar angles of the rays.

    Returns
    -------
    (...) float, m — the exact ray–edge intersection distance.
    """
    angles = np.mod(libm.arctan2(vertices[:, 1], vertices[:, 0]), 2 * np.pi)
    start = int(np.argmin(angles))
    ring = np.roll(vertices, -start, axis=0)
    ring_angles = np.roll(angles, -start)
    query = np.mod(np.asarray(theta, dtype=float), 2 * np.pi)
    k = np.searchsorted(ring_angles, query, side="right") - 1  # -1: before the first vertex
    a = ring[k % len(ring)]
    b = ring[(k + 1) % len(ring)]
    ux, uy = np.cos(query), np.sin(query)
    ex, ey = b[..., 0] - a[..., 0], b[..., 1] - a[..., 1]
    return (a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]) / (ux * ey - uy * ex)


def rebuild(
    vertices: np.ndarray,
    points: np.ndarray,
    width: float,
    method: str = "radial",
    lattice: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """η of each grain at the mesh nodes.

    Parameters
    ----------
    vertices : (P, V, 2) float, m — grain outlines in the frame of ``points``, each
        counter-clockwise about its own centroid.
    points : (N, 2) float, m — node coordinates.
    width : float, m — cosine-profile width w (:func:`pfdem.phasefield.cosine_width`).
    method : "radial" (the paper's ray distance; grains that are not star-shaped fall back to
        the signed distance) or "signed_distance" (the true distance to the outline).

    Returns
    -------
    (P, N) float — η in [0, 1].
    """
    if method not in ("radial", "signed_distance"):
        raise ValueError(f"rebuild method {method!r} unknown; use 'radial' or 'signed_distance'")
    vertices = np.asarray(vertices, dtype=float)
    centres = polygon.centroid(vertices)
    eta = np.empty((len(vertices), len(points)))
    for p, (outline, centre) in enumerate(zip(vertices, centres, strict=True)):
        body = outline - centre
        if method == "radial" and star_shaped(body):
            rel = points - centre
            theta = libm.arctan2(rel[:, 1], rel[:, 0])
            s = np.hypot(rel[:, 0], rel[:, 1]) - boundary_radius(body, theta)
        elif lattice is not None:
            s = signed_distance_lattice(outline, *lattice, limit=0.5 * width).ravel()
        else:
            s = signed_distance(outline, points)
        eta[p] = cosine_profile(s, width)
    return eta


def follow(
    eta: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    centre_old: np.ndarray,
    centre_new: np.ndarray,
    rotation: float,
    weights: np.ndarray | None = None,
) -> tuple[np.ndarray, float]:
    """Move one grain's field with its rigid motion (interpolation mode).

    Each node p samples the old field at the pre-image of the motion,
    R(−Δθ)·(p − C_new) + C_old, by bilinear interpolation over the whole lattice (0 outside),
    so no window cuts material. Bilinear interpolation changes ∫η slightly; that defect is
    put back on the interface, η ← η + λ·η(1 − η), which leaves the bulk values 0 and 1
    untouched and restores ∫η to round-off.

    Parameters
    ----------
    eta : (ny, nx) float — the grain's field; row k at ``y[k]``, column i at ``x[i]``.
    x, y : (nx,), (ny,) float, m — evenly spaced lattice coordinates.
    centre_old, centre_new : (2,) float, m — the grain's centroid before and after the motion.
    rotation : float, rad — the grain's rotation Δθ (counter-clockwise positive).
    weights : (ny, nx) float, m², optional — nodal quadrature weights (default uniform).

    Returns
    -------
    (ny, nx) float — the moved field, and the relative ∫η change bilinear interpolation made
    before the correction.
    """
    eta = np.asarray(eta, dtype=float)
    w = np.ones_like(eta) if weights is None else weights
    X, Y = np.meshgrid(x, y)
    c, s = np.cos(rotation), np.sin(rotation)
    dx, dy = X - centre_new[0], Y - centre_new[1]
    sx = c * dx + s * dy + centre_old[0]
    sy = -s * dx + c * dy + centre_old[1]
    cols = (sx - x[0]) / (x[1] - x[0])
    rows = (sy - y[0]) / (y[1] - y[0])
    moved = ndimage.map_coordinates(eta, [rows, cols], order=1, mode="constant", cval=0.0)
    before, after = float((eta * w).sum()), float((moved * w).sum())
    interface = moved * (1.0 - moved)
    room = float((interface * w).sum())
    if room > 0.0:
        moved = moved + (before - after) / room * interface
    change = (after - before) / before if before else 0.0
    return moved, change


def assign_variables(position: np.ndarray, reach: np.ndarray, margin: float) -> np.ndarray:
    """Share phase variables between grains that cannot touch (greedy graph colouring).

    Grains i and j conflict when |C_i − C_j| < reach_i + reach_j + margin; each grain gets the
    lowest variable not used by a conflicting grain, so the number of variables grows with
    the local coordination, not with the number of grains.

    Parameters
    ----------
    position : (G, 2) float, m — centroids.
    reach : (G,) float, m — bounding radius of each grain plus its interface half-width.
    margin : float, m — extra clearance for the motion expected before the next assignment.

    Returns
    -------
    (G,) int — the phase variable of each grain.
    """
    tree = spatial.cKDTree(position)
    pairs = tree.query_pairs(2 * float(np.max(reach)) + margin, output_type="ndarray")
    gap = np.linalg.norm(position[pairs[:, 0]] - position[pairs[:, 1]], axis=1)
    pairs = pairs[gap < reach[pairs[:, 0]] + reach[pairs[:, 1]] + margin]
    neighbours = [[] for _ in range(len(position))]
    for i, j in pairs:
        neighbours[i].append(j)
        neighbours[j].append(i)
    colour = np.full(len(position), -1)
    for g in np.argsort(-np.array([len(n) for n in neighbours]), kind="stable"):
        used = {colour[n] for n in neighbours[g]}
        colour[g] = next(k for k in range(len(position)) if k not in used)
    return colour
