"""The paper's Monte Carlo estimator of a polygonal grain's mass, centre and inertia.

Paper appendix B (after Alonso-Marroquín 2009): N points X_i uniform in the grain's bounding
box of area A_box, χ the point-in-polygon indicator (:func:`pfdem.geometry.inside.contains`),

    m = σ A_box ⟨χ⟩,   m r = σ A_box ⟨χ X⟩,   I + m |r|² = σ A_box ⟨χ |X|²⟩,

⟨·⟩ the sample mean. The exact properties (:mod:`pfdem.geometry.polygon`) are what pfdem uses;
this estimator is kept as the paper's option and returns standard errors so that its noise
(about 1 % for N = 3000) is explicit. I is evaluated as σ A_box ⟨χ |X − r|²⟩, algebraically
equal to the paper's form and free of its cancellation. Standard errors are the sample
standard deviation / √N of the per-point terms, with the delta method for the ratio r and for
I (whose linearised per-point term is also σ A_box χ |X − r|²).

======  ======================================================
symbol  meaning
======  ======================================================
σ       surface density, kg/m²
m       mass per unit thickness, kg/m (m² when σ = 1)
r       centre of mass, m
I       polar moment of inertia about r, kg m²/m (m⁴ when σ = 1)
N       number of random points per grain
======  ======================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pfdem.geometry.inside import contains
from pfdem.geometry.polygon import as_batch


@dataclass(frozen=True, slots=True)
class MonteCarloEstimate:
    """Estimates and their standard errors, leading shape ``(...)`` of the input polygons."""

    mass: np.ndarray  # (...) kg/m
    centre: np.ndarray  # (..., 2) m
    inertia: np.ndarray  # (...) kg m²/m, about the centre
    mass_se: np.ndarray  # (...) kg/m
    centre_se: np.ndarray  # (..., 2) m
    inertia_se: np.ndarray  # (...) kg m²/m
    n_points: int


def monte_carlo(
    vertices: np.ndarray,
    surface_density: np.ndarray | float,
    *,
    n_points: int = 3000,
    seed: int | np.random.Generator,
) -> MonteCarloEstimate:
    """Estimate mass, centre and inertia of polygons by the paper's Monte Carlo method.

    Parameters
    ----------
    vertices : (V, 2) or (G, V, 2) float, m — polygons (either orientation).
    surface_density : float or (G,) float, kg/m² — σ; 1.0 gives area (m²) and J (m⁴).
    n_points : int — random points per polygon (the original code used 3000).
    seed : int or numpy.random.Generator — explicit source of randomness (reproducible).
    """
    if np.ndim(vertices) not in (2, 3):
        raise ValueError(f"vertices must have shape (V, 2) or (G, V, 2), got {np.shape(vertices)}")
    if n_points < 2:
        raise ValueError(f"n_points must be >= 2, got {n_points}")
    sigma = np.asarray(surface_density, dtype=float)
    if not (np.isfinite(sigma).all() and (sigma > 0).all()):
        raise ValueError(f"surface_density must be finite and > 0 kg/m², got {surface_density}")
    v = as_batch(vertices)
    rng = np.random.default_rng(seed)
    lo = v.min(axis=1)
    extent = v.max(axis=1) - lo  # (G, 2)
    box = extent.prod(axis=1)  # (G,)
    if (box <= 0).any():
        bad = np.nonzero(box <= 0)[0]
        raise ValueError(f"polygon(s) {bad[:10].tolist()} have a flat bounding box")
    pts = lo[:, None, :] + extent[:, None, :] * rng.random((v.shape[0], n_points, 2))
    chi = contains(v, pts).astype(float)  # (G, N)
    hits = chi.sum(axis=1)
    if (hits == 0).any():
        bad = np.nonzero(hits == 0)[0]
        raise ValueError(
            f"no Monte Carlo point fell in polygon(s) {bad[:10].tolist()}; raise n_points"
        )
    scale = np.broadcast_to(sigma, box.shape) * box  # σ A_box, (G,)
    mean_chi = hits / n_points
    r = (chi[..., None] * pts).sum(axis=1) / hits[:, None]  # (G, 2)
    dev = chi[..., None] * (pts - r[:, None, :])  # χ (X − r), (G, N, 2)
    sq = (dev * dev).sum(axis=2)  # χ |X − r|²

    def se(samples: np.ndarray) -> np.ndarray:
        return samples.std(axis=1, ddof=1) / np.sqrt(n_points)

    lead = np.shape(vertices)[:-2]
    return MonteCarloEstimate(
        mass=(scale * mean_chi).reshape(lead),
        centre=r.reshape(lead + (2,)),
        inertia=(scale * sq.mean(axis=1)).reshape(lead),
        mass_se=(scale * se(chi)).reshape(lead),
        centre_se=(
            np.stack([se(dev[..., 0]), se(dev[..., 1])], axis=1) / mean_chi[:, None]
        ).reshape(lead + (2,)),
        inertia_se=(scale * se(sq)).reshape(lead),
        n_points=n_points,
    )
