"""Pressure-solution coupling shared by the two-grain and the multigrain cases.

- :func:`hertz_stiffness`, :func:`calibration_overlap` — the contact's Hertz constant and the
  overlap of the α calibration pair under a given force;
- :func:`structure`, :func:`kappa_map`, :func:`move_solute`, :class:`DiffusionCache` — the
  dilation element of a given extent in metres, the κ_c map (appendix E),
  the solute moved out of nodes that can no longer host it (appendix F) and the solute
  operator, assembled only when the map changed;
- :func:`split`, :func:`merge` — "many grains, few fields": each grain's own field cut from
  its shared phase variable, and the shared variables summed back from the grain fields;
- :func:`mechanical_map` — the E_mec map of many contacts.

Why :func:`split` is exact. Grains i, j that share a variable were coloured apart,
|C_i − C_j| ≥ ρ_i + ρ_j + m (:func:`pfdem.coupling.dem_to_pf.assign_variables`, ρ the reach
of a grain, m the margin). Every node of a variable goes to the grain that minimises
|x − C_g| − ρ_g among the grains of that variable (a partition, so Σ_g η_g is the variable
to the last bit); the disk |x − C_g| ≤ ρ_g + m/2, which holds the grain's whole support, lies
inside its own cell, so no grain takes material of another.

======  ==============================================================
symbol  meaning
======  ==============================================================
k       Hertz constant 4/3·Y*·√R*, N/m^{3/2}; 1/R* = 1/R_i + 1/R_j
δ       normal overlap, m;  U = (2/5)·k·δ^{5/2} elastic energy, J
C_g     centre of grain g, m;  ρ_g its reach (bounding radius + half interface), m
P, G, N phase variables, grains, mesh nodes
======  ==============================================================
"""

from __future__ import annotations

import numpy as np

from pfdem import phasefield as pf
from pfdem.config import MaterialParams
from pfdem.coupling import energy, solute
from pfdem.dem.kernels import hertz_constant
from pfdem.dem.laws import effective_moduli


def hertz_stiffness(
    material: MaterialParams, r_i: np.ndarray | float, r_j: np.ndarray | float
) -> np.ndarray:
    """Hertz constant k = 4/3·Y*·√R* (N/m^{3/2}) of grain–grain contacts of radii r_i, r_j (m)."""
    r_i, r_j = np.asarray(r_i, dtype=float), np.asarray(r_j, dtype=float)
    return hertz_constant(effective_moduli(material)[0], r_i * r_j / (r_i + r_j))


def calibration_overlap(material: MaterialParams, radius: float, force: float) -> float:
    """Overlap δ = (F/k)^{2/3} (m) of two equal disks of ``radius`` m pressed by ``force`` N."""
    if force <= 0.0 or radius <= 0.0:
        raise ValueError(f"calibration needs force > 0 and radius > 0, got {force}, {radius}")
    return float((force / hertz_stiffness(material, radius, radius)) ** (2.0 / 3.0))


def structure(ctx: pf.Context, extent: tuple[float, float]) -> np.ndarray:
    """Boolean structuring element (rows along y) covering ``extent`` = (along x, along y) m,
    an odd number of nodes each way (at least 1)."""
    dx, dy = ctx.spacing
    nx = 2 * round(extent[0] / (2 * dx)) + 1
    ny = 2 * round(extent[1] / (2 * dy)) + 1
    return np.ones((ny, nx), dtype=bool)


def kappa_map(ctx: pf.Context, eta: np.ndarray, kappa_c: float, element: np.ndarray) -> np.ndarray:
    """Nodal κ_c (N,) m²/s of the phase variables ``eta`` (P, N): κ_c on the dilated
    pore-or-contact nodes, 0 inside single grains (appendix E)."""
    image = solute.diffusivity_map(pf.to_image(ctx, eta), kappa_c, element)
    return np.ascontiguousarray(pf.to_nodal(ctx, image))


def move_solute(
    ctx: pf.Context, c: np.ndarray, kappa: np.ndarray, weights: np.ndarray
) -> tuple[np.ndarray, float]:
    """Solute (N,) with what lay on nodes of κ_c = 0 moved to the nearest hosting nodes, and
    the amount moved (m²); ``weights`` (ny, nx) m² are the nodal areas as an image."""
    host = pf.to_image(ctx, kappa > 0.0)
    image = pf.to_image(ctx, c)
    moved = float((weights[~host] * image[~host]).sum())
    return np.ascontiguousarray(pf.to_nodal(ctx, solute.move_out(image, host, weights))), moved


class DiffusionCache:
    """The solute operator of the last κ_c map (a pure cache: a resumed run recomputes it)."""

    def __init__(self, ctx: pf.Context):
        self.ctx = ctx
        self._last: tuple[np.ndarray, pf.Diffusion] | None = None

    def __call__(self, kappa: np.ndarray) -> pf.Diffusion:
        """The operator of ``kappa`` (N,) m²/s, assembled only when the map changed."""
        if self._last is None or not np.array_equal(self._last[0], kappa):
            self._last = (kappa.copy(), pf.assemble_diffusion(self.ctx, kappa))
        return self._last[1]


def split(
    eta: np.ndarray,
    variable: np.ndarray,
    centre: np.ndarray,
    reach: np.ndarray,
    points: np.ndarray,
) -> np.ndarray:
    """Each grain's own field cut from its shared variable (module docstring).

    Parameters
    ----------
    eta : (P, N) float — shared phase variables.
    variable : (G,) int — the variable of each grain.
    centre : (G, 2) float, m — grain centres used for the colouring.
    reach : (G,) float, m — reaches used for the colouring.
    points : (N, 2) float, m — node coordinates.

    Returns
    -------
    (G, N) float — η_g, zero outside grain g's cell; Σ over a variable's grains is exactly
    that variable.
    """
    out = np.zeros((len(variable), eta.shape[1]))
    for v in range(eta.shape[0]):
        members = np.flatnonzero(variable == v)
        if members.size == 0:
            if np.any(eta[v] != 0.0):
                raise ValueError(f"phase variable {v} holds material but no grain")
            continue
        if members.size == 1:
            out[members[0]] = eta[v]
            continue
        gap = (
            np.hypot(
                points[None, :, 0] - centre[members, None, 0],
                points[None, :, 1] - centre[members, None, 1],
            )
            - reach[members, None]
        )
        nearest = np.argmin(gap, axis=0)
        for k, g in enumerate(members):
            out[g] = np.where(nearest == k, eta[v], 0.0)
    return out


def merge(eta_grains: np.ndarray, variable: np.ndarray) -> np.ndarray:
    """Shared variables (P, N), P = max(variable) + 1, as the sum of the grain fields
    ``eta_grains`` (G, N) of each variable."""
    shared = np.zeros((int(variable.max()) + 1, eta_grains.shape[1]))
    for g, v in enumerate(variable):
        shared[v] += eta_grains[g]
    return shared


def mechanical_map(
    eta_grains: np.ndarray,
    i: np.ndarray,
    j: np.ndarray,
    elastic: np.ndarray,
    alpha: float,
    weights: np.ndarray,
) -> np.ndarray:
    """E_mec (N,) J/m³: the sum over contacts (i, j) (C,) of α·min(η_i, η_j)·U/∫min(η_i, η_j)
    (:func:`pfdem.coupling.energy.mechanical_source`), U = ``elastic`` (C,) J; grain fields
    ``eta_grains`` (G, N), nodal areas ``weights`` (N,) m²."""
    out = np.zeros(eta_grains.shape[1])
    for a, b, u in zip(i, j, elastic, strict=True):
        out += energy.mechanical_source(eta_grains[a], eta_grains[b], float(u), alpha, weights)
    return out
