"""Disk–polygon contacts: the polygon's feature nearest the disk's centre (:func:`disk_polygon`).

Disk contacts (tag DISK) are exact: against a disk or a wall from the centre's distance,
against a polygon from its feature nearest the disk's centre, a face or a vertex
(:func:`disk_polygon`, warm-started from the last step's), δ = R − distance along the normal
from that feature to the centre; no smoothing is needed (the normal turns continuously
around a vertex), and the disk's force passes through its centre.
"""

from __future__ import annotations

import math

import numpy as np

from pfdem.dem.kernels.jit import compiled


@compiled
def _feature_walk(shape, enorm, g, cx, cy, k):
    """Walk the edges of grain g from edge k (vertex k to k + 1) to the feature nearest the
    body-frame point (cx, cy) whose Voronoi region holds it: (d, u_x, u_y, q_x, q_y, k), d
    the distance to the nearest point q, u the unit normal from q towards the point.

    A vertex or a face with d ≥ 0 is the projection onto the convex outline (the point minus
    q lies in the normal cone at q), hence exact; a face with d < 0 is a local answer only
    (the point inside, or a face on the far side): :func:`disk_polygon` then scans.
    """
    nv = shape.shape[1]
    for _ in range(nv):
        k1 = k + 1 if k + 1 < nv else 0
        x0, y0, x1, y1 = shape[g, k, 0], shape[g, k, 1], shape[g, k1, 0], shape[g, k1, 1]
        rx, ry = cx - x0, cy - y0
        along = rx * (x1 - x0) + ry * (y1 - y0)
        if along < 0.0:  # before vertex k: over edge k − 1, or vertex k itself
            km = k - 1 if k > 0 else nv - 1
            if rx * (x0 - shape[g, km, 0]) + ry * (y0 - shape[g, km, 1]) < 0.0:
                k = km
                continue
            qx, qy = x0, y0
        elif along > (x1 - x0) ** 2 + (y1 - y0) ** 2:  # beyond vertex k + 1: the same there
            k2 = k1 + 1 if k1 + 1 < nv else 0
            rx, ry = cx - x1, cy - y1
            if rx * (shape[g, k2, 0] - x1) + ry * (shape[g, k2, 1] - y1) > 0.0:
                k = k1
                continue
            qx, qy = x1, y1
        else:  # over the face
            break
        d = math.sqrt(rx * rx + ry * ry)
        if d == 0.0:  # the point on the vertex: the normal of an edge at it
            return 0.0, enorm[g, k, 0], enorm[g, k, 1], qx, qy, k
        return d, rx / d, ry / d, qx, qy, k
    nx, ny = enorm[g, k, 0], enorm[g, k, 1]
    h = (cx - shape[g, k, 0]) * nx + (cy - shape[g, k, 1]) * ny
    return h, nx, ny, cx - h * nx, cy - h * ny, k


@compiled
def disk_polygon(shape, enorm, g, cx, cy, k):
    """Signed distance of the body-frame point (cx, cy), a disk's centre, to the outline of
    polygon g: (d, u_x, u_y, q_x, q_y, k), d < 0 inside; u (unit) the normal from the outline
    towards the centre, q the outline's nearest point (inside: its foot on the face the centre
    is least deep behind), k the edge of the feature, the warm start of the next call (k < 0:
    none). The disk's overlap is R − d along u, exact: a face's or a vertex's.

    From k the walk of :func:`_feature_walk` (a few dot products while the feature stays);
    when it ends on a face the centre is behind, a scan of every face for the one it stands
    farthest out of: that face's or one of its ends' Voronoi region holds the centre (no other
    face can be farther out than the two at the nearest vertex), so the walk from it is
    exact, and inside the outline that face is the least deep.
    """
    if k >= 0:
        out = _feature_walk(shape, enorm, g, cx, cy, k)
        if out[0] >= 0.0:
            return out
    best, k = -np.inf, 0
    for e in range(shape.shape[1]):
        h = (cx - shape[g, e, 0]) * enorm[g, e, 0] + (cy - shape[g, e, 1]) * enorm[g, e, 1]
        if h > best:
            best, k = h, e
    if best < 0.0:
        nx, ny = enorm[g, k, 0], enorm[g, k, 1]
        return best, nx, ny, cx - best * nx, cy - best * ny, k
    return _feature_walk(shape, enorm, g, cx, cy, k)
