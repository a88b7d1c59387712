"""Oedometer observables of a DEM state (walls ordered as in :mod:`pfdem.dem.walls`).

===========  ==================================================================
symbol       meaning
===========  ==================================================================
σ_I          top-wall force / box width, N/m
σ_II         mean of the left and right wall forces / box height, N/m
k0           σ_II/σ_I
ε_v          vertical strain (H₀ − H)/H₀
φ            compacity Σ A_g / (W·H) (overlaps counted twice, as in the paper)
φ_net        compacity with every pair lens and wall cap counted once (areas inside the
             box only); the lens of two circles of the grains' Hertz radii at overlap δ
             (exact for disks, an approximation for polygons)
Z            coordination number 2·C_gg/G
===========  ==================================================================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pfdem.dem.walls import LEFT, RIGHT, TOP, box
from pfdem.geometry import libm, polygon
from pfdem.state import DISK, DISSOLVABLE, Contacts, Grains, Walls


@dataclass(frozen=True, slots=True)
class Measurements:
    """Scalar observables of one state (units in the module docstring)."""

    sigma_1: float  # N/m
    sigma_2: float  # N/m
    k0: float  # 1
    width: float  # m
    height: float  # m
    vertical_strain: float  # 1, relative to the reference height
    compacity: float  # 1
    compacity_net: float  # 1
    contacts_uu: int  # undissolvable–undissolvable
    contacts_ud: int  # undissolvable–dissolvable
    contacts_dd: int  # dissolvable–dissolvable
    contacts_wall: int  # grain–wall
    coordination: float  # 1


def grain_areas(grains: Grains) -> np.ndarray:
    """Area of each grain, (G,) m² (πR² for disks, the outline otherwise)."""
    return np.where(grains.tag == DISK, np.pi * grains.radius**2, polygon.area(grains.shape))


def lens_area(r1: np.ndarray, r2: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """Area (m²) shared by circles of radii r1, r2 (m) overlapping by δ (m)."""
    d = np.maximum(r1 + r2 - delta, np.abs(r1 - r2))
    a1 = r1**2 * libm.arccos(np.clip((d**2 + r1**2 - r2**2) / (2 * d * r1), -1.0, 1.0))
    a2 = r2**2 * libm.arccos(np.clip((d**2 + r2**2 - r1**2) / (2 * d * r2), -1.0, 1.0))
    heron = (-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2)
    tri = 0.5 * np.sqrt(np.maximum(heron, 0.0))
    return a1 + a2 - tri


def cap_area(r: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """Area (m²) of the circular segment of height δ (m) cut from a circle of radius r (m)."""
    h = np.clip(delta, 0.0, 2 * r)
    return r**2 * libm.arccos(1.0 - h / r) - (r - h) * np.sqrt(np.maximum(2 * r * h - h * h, 0.0))


def measure(
    grains: Grains, walls: Walls, contacts: Contacts, reference_height: float | None = None
) -> Measurements:
    """Observables of an oedometer state; ``reference_height`` H₀ (m) defaults to the height."""
    x0, x1, y0, y1 = box(walls)
    width, height = x1 - x0, y1 - y0
    f = walls.force
    s1 = f[TOP] / width
    s2 = 0.5 * (f[LEFT] + f[RIGHT]) / height
    k0 = s2 / s1 if s1 > 0.0 else float("nan")
    h0 = height if reference_height is None else reference_height
    area = grain_areas(grains)
    pair = contacts.j >= 0
    i, j = contacts.i[pair], contacts.j[pair]
    r = grains.radius
    lens = lens_area(r[i], r[j], contacts.overlap[pair]).sum()
    wi = contacts.i[~pair]
    caps = cap_area(r[wi], contacts.overlap[~pair]).sum()
    diss = grains.kind == DISSOLVABLE
    n_d = diss[i].astype(int) + diss[j].astype(int)
    return Measurements(
        sigma_1=float(s1),
        sigma_2=float(s2),
        k0=float(k0),
        width=width,
        height=height,
        vertical_strain=(h0 - height) / h0,
        compacity=float(area.sum() / (width * height)),
        compacity_net=float((area.sum() - lens - caps) / (width * height)),
        contacts_uu=int((n_d == 0).sum()),
        contacts_ud=int((n_d == 1).sum()),
        contacts_dd=int((n_d == 2).sum()),
        contacts_wall=int((~pair).sum()),
        coordination=2.0 * int(pair.sum()) / max(grains.count, 1),
    )
