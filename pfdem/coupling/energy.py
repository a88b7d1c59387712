"""Contact energy → phase-field source: the mechanical term E_mec of pressure solution.

For a grain–grain contact with Hertz stiffness k and overlap δ the elastic energy is
U = ∫ k δ^{3/2} dδ = (2/5)·k·δ^{5/2}, the DEM's own law (:func:`pfdem.dem.kernels.hertz_energy`).
The paper spreads it over the contact zone Ω (where both order parameters are non-zero) in
proportion to min(η_i, η_j):

    e_mec = U / ∫_Ω min(η_i, η_j) dA,        E_mec = α · min(η_i, η_j) · e_mec,

so that ∫ E_mec dA = α·U whatever the size of the zone, and a contact loaded twice as hard
dissolves faster: U ∝ F^{5/3}. The normalisation α is set once per run by
:func:`calibrate`, from a reference contact — two grains of the mean radius pressed by the
confinement force, with the full Hertz stiffness k = 4/3·Y*·√R* — so that the reference
contact's peak source equals a chosen level (the paper's stability limit, E_mec ≲ 0.2).
The original code ignored k and δ altogether and calibrated with a stiffness lacking √R*.

======  ======================================================
symbol  meaning
======  ======================================================
k       Hertz normal stiffness, N/m^{3/2}
δ       normal overlap, m
U       elastic energy of the contact, J (per unit thickness: J/m)
α       normalisation, phase-field energy density per (U / m²)
======  ======================================================
"""

from __future__ import annotations

import numpy as np

from pfdem.dem.kernels import hertz_energy

# U = (2/5)·k·δ^{5/2} (J) of contacts with stiffness k (N/m^{3/2}) and overlap δ (m): the
# energy of the DEM's own contact law
elastic_energy = hertz_energy


def zone_weight(eta_i: np.ndarray, eta_j: np.ndarray) -> np.ndarray:
    """min(η_i, η_j) at the nodes, zero where either grain is absent."""
    return np.minimum(np.clip(eta_i, 0.0, 1.0), np.clip(eta_j, 0.0, 1.0))


def mechanical_source(
    eta_i: np.ndarray, eta_j: np.ndarray, energy: float, alpha: float, weights: np.ndarray
) -> np.ndarray:
    """E_mec at the nodes for one contact.

    Parameters
    ----------
    eta_i, eta_j : (N,) float — order parameters of the two grains.
    energy : float, J — elastic energy U of the contact (:func:`elastic_energy`).
    alpha : float — the run's normalisation (:func:`calibrate`).
    weights : (N,) float, m² — nodal quadrature weights (lumped mass).

    Returns
    -------
    (N,) float — α·min(η_i, η_j)·U / ∫ min(η_i, η_j) dA (0 when the zone is empty).
    """
    zone = zone_weight(eta_i, eta_j)
    measure = float((zone * weights).sum())
    if measure <= 0.0:
        return np.zeros_like(zone)
    return alpha * zone * (energy / measure)


def calibrate(
    eta_i: np.ndarray,
    eta_j: np.ndarray,
    energy: float,
    weights: np.ndarray,
    level: float = 0.2,
) -> float:
    """α such that the reference contact (fields ``eta_i``, ``eta_j``, elastic energy
    ``energy`` J) has a peak source E_mec = ``level``."""
    zone = zone_weight(eta_i, eta_j)
    measure = float((zone * weights).sum())
    if measure <= 0.0 or energy <= 0.0 or zone.max() <= 0.0:
        raise ValueError("the calibration contact has no overlap zone: the grains do not touch")
    return level * measure / (zone.max() * energy)
