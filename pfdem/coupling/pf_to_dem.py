"""Phase field → DEM: each grain's new polygon is the η = ½ contour of its order parameter.

The contour is found by marching squares (scikit-image) on the node lattice, linear between
nodes. A field may hold several pieces (a grain pinched in two, a speck left behind): the piece
of largest area is the grain, the others are returned as ``lost_area`` so the caller can record
them instead of losing them silently. The contour is resampled to V vertices by arc length,
counter-clockwise, and scaled about its centroid to the area enclosed by the contour (the
chords of the resampling would otherwise shave the convex parts a little at every iteration);
the grain's exact area, centroid and polar moment follow from it.

Resampling a contour cuts every corner a little (the contour of the lattice field already
rounds it at the scale of a node spacing), and over many iterations the cuts add up: a square
dissolved to 60 % of its area this way is a rounded square. :func:`track` instead moves the
grain's previous polygon onto the new η = ½ front: each edge is displaced along its normal to
where the front crossed the normal through the edge's midpoint, every vertex goes to the
intersection of its two displaced edges, and the vertices are then spread between the corners
(:func:`pfdem.geometry.polygon.redistribute`), so straight sides stay straight and corners stay
corners unless the field itself moved them.

======  ==============================================================
symbol  meaning
======  ==============================================================
η       order parameter of one grain on an (ny, nx) lattice
V       vertices of the resampled outline
======  ==============================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage, spatial
from skimage import measure

from pfdem.geometry import polygon

LEVEL = 0.5


@dataclass(frozen=True, slots=True)
class Outline:
    """The grain found in one field."""

    vertices: np.ndarray  # (V, 2) m   counter-clockwise, lattice frame
    area: float  # m²                  of the resampled polygon
    centroid: np.ndarray  # (2,) m
    polar_moment: float  # m⁴           about the centroid
    lost_area: float  # m²             area of the other pieces of the field
    pieces: int  # number of η > ½ pieces found


def extract(
    eta: np.ndarray, x: np.ndarray, y: np.ndarray, n_vertices: int, convex: bool = False
) -> Outline | None:
    """The η = ½ outline of one grain, or None when nothing is left above ½.

    Parameters
    ----------
    eta : (ny, nx) float — the grain's order parameter, row k at ``y[k]``, column i at ``x[i]``.
    x : (nx,) float, m — evenly spaced node abscissae.
    y : (ny,) float, m — evenly spaced node ordinates.
    n_vertices : vertices of the returned outline.
    convex : the convex hull of the contour instead, scaled to the contour's area (the DEM's
        contact detection climbs to supports, which needs convex outlines).
    """
    pieces = _pieces(eta, x, y)
    if not pieces:
        return None
    contour_area, contour = pieces[0]
    if convex:
        contour = contour[spatial.ConvexHull(contour).vertices]
    outline = _scaled(polygon.resample(contour, n_vertices), contour_area)
    return _outline(outline, pieces)


def track(
    eta: np.ndarray, x: np.ndarray, y: np.ndarray, previous: np.ndarray, reach: float
) -> Outline | None:
    """The grain's previous polygon moved onto the η = ½ front of its new field.

    Parameters
    ----------
    eta : (ny, nx) float — the grain's order parameter (as :func:`extract`).
    x, y : (nx,), (ny,) float, m — evenly spaced lattice coordinates.
    previous : (V, 2) float, m — the polygon the field was built from, counter-clockwise, in
        the lattice frame.
    reach : float, m — how far along each edge normal the front is looked for (the front
        moves much less than its width in one iteration).

    Returns the moved polygon, or the :func:`extract` outline where the front cannot be
    followed edge by edge (an edge whose normal does not meet it within ``reach``, or a moved
    polygon that folds over itself: its area off the contour's, or a new reflex vertex), or
    None when nothing is left above ½.
    """
    pieces = _pieces(eta, x, y)
    if not pieces:
        return None
    previous = np.asarray(previous, dtype=float)
    moved = _moved(eta, x, y, previous, reach)
    if moved is not None:
        area = float(polygon.area(moved))
        contour_area = pieces[0][0]
        flat = FLAT * min(x[1] - x[0], y[1] - y[0])
        spread = polygon.redistribute(moved, CORNER_TURN, flat)
        # a reflex vertex the previous polygon did not have is a fold (a short edge at a
        # corner overtaken by its neighbours' moves), not a shape the front took
        folded = polygon.turning(spread).min() < min(-FOLD_TURN, polygon.turning(previous).min())
        if area > 0 and abs(area - contour_area) < FOLD_TOLERANCE * contour_area and not folded:
            return _outline(_scaled(spread, area), pieces)
    contour_area, contour = pieces[0]
    return _outline(_scaled(polygon.resample(contour, len(previous)), contour_area), pieces)


# a vertex turning by this much (rad) is a corner that redistribution keeps in place: a
# square's corner (π/2) and the corners of its few-vertex chamfers, not an 80-gon's 0.079
CORNER_TURN = 0.2
# a side whose vertices lie within this many node spacings of the chord between its corners
# is straight to the front's resolution, and is made exactly straight: the DEM then treats it
# as one face instead of a row of corners
FLAT = 0.05
# a moved polygon whose area differs from the contour's by more than this has folded
FOLD_TOLERANCE = 0.05
# a vertex turning back by more than this (rad) where the previous polygon turned back less
# is a fold (lattice noise on a straight side turns by ~0.002)
FOLD_TURN = 0.1
# a vertex between two edges this close to parallel (|sin of half the turn|) moves along the
# mean normal only: the tangential part of the edge intersection is ill-conditioned there
PARALLEL = 0.02


def _moved(
    eta: np.ndarray, x: np.ndarray, y: np.ndarray, previous: np.ndarray, reach: float
) -> np.ndarray | None:
    """``previous`` (V, 2) m with every edge displaced to the front, or None."""
    dx, dy = x[1] - x[0], y[1] - y[0]
    edge = np.roll(previous, -1, axis=0) - previous
    length = np.linalg.norm(edge, axis=1)
    if np.any(length <= 0):
        return None
    normal = np.stack([edge[:, 1], -edge[:, 0]], axis=1) / length[:, None]  # outward (CCW)
    middle = previous + 0.5 * edge
    t = np.arange(-reach, reach + 0.25 * min(dx, dy), 0.25 * min(dx, dy))
    probe = middle[:, None, :] + t[None, :, None] * normal[:, None, :]
    cols, rows = (probe[..., 0] - x[0]) / dx, (probe[..., 1] - y[0]) / dy
    f = ndimage.map_coordinates(eta, [rows, cols], order=1, mode="constant", cval=0.0) - LEVEL
    crossed = (f[:, :-1] > 0) != (f[:, 1:] > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        at = t[:-1] + f[:, :-1] / (f[:, :-1] - f[:, 1:]) * (t[1] - t[0])
    at = np.where(crossed, at, np.inf)
    nearest = np.argmin(np.abs(at), axis=1)
    shift = at[np.arange(len(at)), nearest]
    if not np.isfinite(shift).all():
        return None
    # vertex k joins edge k−1 (a) and edge k (b): solve n_a·Δ = d_a, n_b·Δ = d_b in the frame
    # of the mean normal m and its tangent, sin φ = n_b·t, cos φ = n_a·m = n_b·m
    n_a, d_a = np.roll(normal, 1, axis=0), np.roll(shift, 1)
    n_b, d_b = normal, shift
    mean = n_a + n_b
    mean /= np.linalg.norm(mean, axis=1, keepdims=True)
    tangent = np.stack([-mean[:, 1], mean[:, 0]], axis=1)
    cos_half = (n_b * mean).sum(axis=1)
    sin_half = (n_b * tangent).sum(axis=1)
    if np.any(cos_half < 0.3):  # a spike sharper than 145°: not a front to follow
        return None
    along = 0.5 * (d_a + d_b) / cos_half
    across = 0.5 * (d_b - d_a) * sin_half / (sin_half**2 + PARALLEL**2)
    moved = previous + along[:, None] * mean + across[:, None] * tangent
    if np.any(np.abs(polygon.turning(moved)) > 0.9 * np.pi):
        return None
    return moved


def _pieces(eta: np.ndarray, x: np.ndarray, y: np.ndarray) -> list[tuple[float, np.ndarray]]:
    """The η = ½ contours (area m², (M, 2) m points) of one field, largest first."""
    if eta.shape != (len(y), len(x)):
        raise ValueError(f"eta has shape {eta.shape}, the lattice is {(len(y), len(x))}")
    if not np.isfinite(eta).all():
        raise ValueError("eta has non-finite values: the phase field diverged")
    if eta.max() <= LEVEL:
        return []
    # pad with zeros so that a grain touching the lattice edge still gives a closed contour
    padded = np.pad(eta, 1, constant_values=0.0)
    dx, dy = x[1] - x[0], y[1] - y[0]
    pieces = []
    for rc in measure.find_contours(padded, LEVEL):
        xy = np.column_stack([x[0] + (rc[:, 1] - 1) * dx, y[0] + (rc[:, 0] - 1) * dy])
        if len(xy) > 3:
            pieces.append((abs(float(polygon.area(xy))), xy))
    return sorted(pieces, key=lambda p: p[0], reverse=True)


def _scaled(outline: np.ndarray, area: float) -> np.ndarray:
    """``outline`` scaled about its centroid to ``area`` (m²): the chords of a resampling
    would otherwise shave the convex parts a little at every iteration."""
    centre = polygon.centroid(outline)
    return centre + (outline - centre) * np.sqrt(area / polygon.area(outline))


def _outline(vertices: np.ndarray, pieces: list[tuple[float, np.ndarray]]) -> Outline:
    props = polygon.properties(vertices)
    return Outline(
        vertices=vertices,
        area=float(props.area),
        centroid=props.centroid,
        polar_moment=float(props.polar_moment),
        lost_area=float(sum(a for a, _ in pieces[1:])),
        pieces=len(pieces),
    )
