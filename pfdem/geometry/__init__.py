"""Pure numpy/numba geometry on vertex arrays ``(V, 2)`` or ``(G, V, 2)`` m: exact polygon
properties, generators, point-in-polygon, the paper's Monte Carlo estimator, extremal figures
and the five sphericity indices."""

from pfdem.geometry.extremal import (
    bounding_rectangle,
    convex_hull,
    feret_extents,
    max_inscribed_circle,
    min_enclosing_circle,
)
from pfdem.geometry.inside import contains, signed_distance
from pfdem.geometry.montecarlo import MonteCarloEstimate, monte_carlo
from pfdem.geometry.polygon import (
    Properties,
    area,
    centroid,
    disk,
    perimeter,
    polar_moment,
    properties,
    resample,
    rotate,
    square,
)
from pfdem.geometry.sphericity import Sphericity, sphericity

__all__ = [
    "MonteCarloEstimate",
    "Properties",
    "Sphericity",
    "area",
    "bounding_rectangle",
    "centroid",
    "contains",
    "convex_hull",
    "disk",
    "feret_extents",
    "max_inscribed_circle",
    "min_enclosing_circle",
    "monte_carlo",
    "perimeter",
    "polar_moment",
    "properties",
    "resample",
    "rotate",
    "signed_distance",
    "sphericity",
    "square",
]
