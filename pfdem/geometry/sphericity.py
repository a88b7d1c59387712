"""The five 2D sphericity indices of Zheng & Hryciw (2015), as defined in the paper (eq.
"Sphericity Definition", section 4), computed with exact geometry.

    area sphericity            A_s / A_cir           A_cir = π R_circ²
    diameter sphericity        D_c / D_cir           D_c = 2 √(A_s/π),  D_cir = 2 R_circ
    circle-ratio sphericity    D_ins / D_cir         D_ins = 2 R_in
    perimeter sphericity       P_c / P_s             P_c = 2 √(π A_s)
    width-to-length sphericity d2 / d1

A_s and P_s are the exact polygon area and perimeter, R_circ the minimum circumscribing circle
(Welzl), R_in the largest inscribed circle (distance to the edges, within ``rtol``). The
length d1 and width d2 are, with ``width_length="feret"`` (the default, the original code's),
the maximum Feret length and the extent across it, or with ``"min_rectangle"`` the long and
short sides of the minimum-area bounding rectangle (rotating calipers), which is how Zheng &
Hryciw's own implementation measures them. The two agree on disks, regular polygons and
ellipses and differ on elongated angular grains (a 2:1 rectangle: 0.8 and 0.5). Every index
is 1 for a circle and lies in (0, 1]. See :mod:`pfdem.geometry.extremal` for the
algorithms.

======  ======================================================
symbol  meaning
======  ======================================================
A_s     grain area, m²
P_s     grain perimeter, m
R_circ  minimum circumscribing circle radius, m
R_in    largest inscribed circle radius, m
d1, d2  length and width of the grain, m
======  ======================================================
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np

from pfdem.geometry.extremal import (
    INSCRIBED_RTOL,
    bounding_rectangle,
    feret_extents,
    max_inscribed_circle,
    min_enclosing_circle,
)
from pfdem.geometry.polygon import properties


@dataclass(frozen=True, slots=True)
class Sphericity:
    """The five indices (dimensionless) and the lengths behind them, shape ``()`` or ``(G,)``."""

    area: np.ndarray  # A_s / (π R_circ²)
    diameter: np.ndarray  # 2√(A_s/π) / (2 R_circ)
    circle_ratio: np.ndarray  # R_in / R_circ
    perimeter: np.ndarray  # 2√(π A_s) / P_s
    width_to_length: np.ndarray  # d2 / d1
    circumscribed_radius: np.ndarray  # R_circ, m
    inscribed_radius: np.ndarray  # R_in, m
    length: np.ndarray  # d1, m
    width: np.ndarray  # d2, m


WidthLength = Literal["feret", "min_rectangle"]

INDICES = ("area", "diameter", "circle_ratio", "perimeter", "width_length")
"""The names of the five indices in the order of :func:`sphericity_indices` (and in run files)."""


def sphericity(
    vertices: np.ndarray, rtol: float = INSCRIBED_RTOL, width_length: WidthLength = "feret"
) -> Sphericity:
    """Zheng & Hryciw's five sphericity indices of polygons ``(V, 2)`` or ``(G, V, 2)`` m.

    Either orientation is accepted; ``rtol`` is the relative tolerance of R_in (the only
    length not computed exactly); ``width_length`` chooses d1 and d2 (module docstring).
    ValueError for a polygon of zero area or an unknown ``width_length``.
    """
    if width_length not in get_args(WidthLength):
        raise ValueError(
            f"width_length must be one of {get_args(WidthLength)}, got {width_length!r}"
        )
    if np.ndim(vertices) not in (2, 3):
        raise ValueError(f"vertices must have shape (V, 2) or (G, V, 2), got {np.shape(vertices)}")
    props = properties(vertices)
    a = np.abs(props.area)
    _, r_circ = min_enclosing_circle(vertices)
    _, r_in = max_inscribed_circle(vertices, rtol)
    if width_length == "feret":
        length, width = feret_extents(vertices)
    else:
        length, width, _ = bounding_rectangle(vertices)
    return Sphericity(
        area=a / (np.pi * r_circ**2),
        diameter=np.sqrt(a / np.pi) / r_circ,
        circle_ratio=r_in / r_circ,
        perimeter=2.0 * np.sqrt(np.pi * a) / props.perimeter,
        width_to_length=width / length,
        circumscribed_radius=r_circ,
        inscribed_radius=r_in,
        length=length,
        width=width,
    )


def sphericity_indices(vertices: np.ndarray, width_length: WidthLength = "feret") -> np.ndarray:
    """The five indices of :func:`sphericity` stacked in :data:`INDICES` order: shape (5,)
    for one polygon (V, 2) m, (G, 5) for G polygons (G, V, 2) m."""
    s = sphericity(vertices, width_length=width_length)
    return np.stack([s.area, s.diameter, s.circle_ratio, s.perimeter, s.width_to_length], -1)


def sphericity_record(prefix: str, indices: np.ndarray) -> dict[str, float]:
    """``{prefix + index name: value}`` of five indices (5,) in :data:`INDICES` order, the
    variables of a run file."""
    return {f"{prefix}{k}": float(v) for k, v in zip(INDICES, indices, strict=True)}
