"""Builders of :class:`pfdem.state.Grains`: disks, polygons, new outlines, removals.

=======  ============================================================
symbol   meaning
=======  ============================================================
σ        areal density, kg/m² (4/3·ρ·R for disks, ρ·L for squares)
A, J     area (m²) and polar second moment about the centroid (m⁴)
m, I     mass σ·A (kg) and inertia σ·J (kg m²)
=======  ============================================================
"""

from __future__ import annotations

import dataclasses

import numpy as np

from pfdem.geometry import polygon
from pfdem.state import DISK, POLYGON, Contacts, Grains


def hertz_radius(shape: np.ndarray) -> np.ndarray:
    """The radius (G,) m a polygon takes in the Hertz law: the mean centroid-to-vertex distance
    of its body-frame outline ``shape`` (G, V, 2) m."""
    return polygon.lengths(shape).mean(axis=-1)


def disks(
    position: np.ndarray,
    radius: np.ndarray,
    density: np.ndarray,
    kind: np.ndarray,
    n_vertices: int = 80,
) -> Grains:
    """Exact disks at rest; the outline (an inscribed ``n_vertices``-gon) is kept for output.

    position (G, 2) m, radius (G,) m, density σ (G,) kg/m², kind (G,) int. m = σπR²,
    I = σπR⁴/2.
    """
    radius = np.asarray(radius, float)
    g = radius.shape[0]
    if np.any(radius <= 0.0):
        bad = int(np.argmin(radius))
        raise ValueError(f"grain {bad}: disk radius must be > 0, got {radius[bad]}")
    density = np.broadcast_to(np.asarray(density, float), (g,)).copy()
    return Grains(
        shape=polygon.disk(radius, n_vertices),
        position=np.asarray(position, float).reshape(g, 2).copy(),
        angle=np.zeros(g),
        velocity=np.zeros((g, 2)),
        spin=np.zeros(g),
        mass=density * np.pi * radius**2,
        inertia=density * 0.5 * np.pi * radius**4,
        radius=radius.copy(),
        density=density,
        kind=np.asarray(kind, int).reshape(g).copy(),
        tag=np.full(g, DISK),
        ident=np.arange(g),
    )


def polygons(
    vertices: np.ndarray, density: np.ndarray, kind: np.ndarray, ident: np.ndarray | None = None
) -> Grains:
    """Polygonal grains at rest from world-frame outlines.

    vertices (G, V, 2) m counter-clockwise; density σ (G,) kg/m²; kind (G,) int. The body
    frame is centred on the exact centroid with angle 0; m = σA, I = σJ and the Hertz radius
    is the mean centroid-to-vertex distance.
    """
    vertices = np.asarray(vertices, float)
    g = vertices.shape[0]
    a = polygon.area(vertices)
    if np.any(a <= 0.0):
        bad = int(np.argmin(a))
        raise ValueError(f"grain {bad}: outline must be counter-clockwise with area > 0")
    c = polygon.centroid(vertices)
    shape = vertices - c[:, None, :]
    density = np.broadcast_to(np.asarray(density, float), (g,)).copy()
    return Grains(
        shape=shape,
        position=c,
        angle=np.zeros(g),
        velocity=np.zeros((g, 2)),
        spin=np.zeros(g),
        mass=density * a,
        inertia=density * polygon.polar_moment(vertices),
        radius=hertz_radius(shape),
        density=density,
        kind=np.asarray(kind, int).reshape(g).copy(),
        tag=np.full(g, POLYGON),
        ident=np.arange(g) if ident is None else np.asarray(ident, int).copy(),
    )


def as_disks(grains: Grains, which: np.ndarray, radius: np.ndarray) -> Grains:
    """The grains ``which`` (G,) bool turned into exact disks of ``radius`` (G,) m about their
    centroids, at fixed σ: tag DISK, Hertz radius R, m = σπR², I = σπR⁴/2; their outlines
    (polygons inscribed in the disks) are kept for output. The others are unchanged."""
    radius = np.where(which, np.asarray(radius, float), grains.radius)
    sigma = grains.density
    return dataclasses.replace(
        grains,
        mass=np.where(which, sigma * np.pi * radius**2, grains.mass),
        inertia=np.where(which, sigma * 0.5 * np.pi * radius**4, grains.inertia),
        radius=radius,
        tag=np.where(which, DISK, grains.tag),
    )


def world_vertices(grains: Grains) -> np.ndarray:
    """World-frame outlines (G, V, 2) m, rebuilt from the body frame."""
    return grains.position[:, None, :] + polygon.rotate(grains.shape, grains.angle)


def with_disk_radii(grains: Grains, radius: np.ndarray) -> Grains:
    """The same disks with new radii (G,) m: outline, mass and inertia follow at fixed σ."""
    radius = np.asarray(radius, float)
    if np.any(grains.tag != DISK):
        raise ValueError("with_disk_radii applies to disk grains only")
    if np.any(radius <= 0.0):
        bad = int(np.argmin(radius))
        raise ValueError(f"grain {int(grains.ident[bad])}: disk radius must be > 0")
    scale = (radius / grains.radius)[:, None, None]
    sigma = grains.density
    return Grains(
        shape=grains.shape * scale,
        position=grains.position,
        angle=grains.angle,
        velocity=grains.velocity,
        spin=grains.spin,
        mass=sigma * np.pi * radius**2,
        inertia=sigma * 0.5 * np.pi * radius**4,
        radius=radius,
        density=sigma,
        kind=grains.kind,
        tag=grains.tag,
        ident=grains.ident,
    )


def reshaped(
    grains: Grains,
    index: np.ndarray,
    shape: np.ndarray,
    position: np.ndarray,
    area: np.ndarray,
    polar_moment: np.ndarray,
) -> Grains:
    """The grains at ``index`` (K,) int with new outlines, the others unchanged.

    shape (K, V, 2) m body-frame outlines centred on their centroids (V as the grains');
    position (K, 2) m world centroids; area (K,) m² and polar_moment (K,) m⁴ of the outlines.
    The areal density σ is kept: m = σA, I = σJ; the Hertz radius follows the outline.
    Velocity, spin and angle are kept (a caller that rebuilt world-frame outlines sets the
    angle to 0 first).
    """
    new_shape, new_position = grains.shape.copy(), grains.position.copy()
    mass, inertia, radius = grains.mass.copy(), grains.inertia.copy(), grains.radius.copy()
    new_shape[index] = shape
    new_position[index] = position
    sigma = grains.density[index]
    mass[index] = sigma * area
    inertia[index] = sigma * polar_moment
    radius[index] = hertz_radius(shape)
    return dataclasses.replace(
        grains,
        shape=new_shape,
        position=new_position,
        mass=mass,
        inertia=inertia,
        radius=radius,
    )


def kept(grains: Grains, contacts: Contacts, keep: np.ndarray) -> tuple[Grains, Contacts]:
    """The grains with ``keep`` (G,) bool, and the contacts between kept grains (or with a
    wall), re-indexed to the kept grains."""
    index = np.cumsum(keep) - 1
    fields = {f.name: getattr(grains, f.name)[keep] for f in dataclasses.fields(grains)}
    ok = keep[contacts.i] & np.where(contacts.j >= 0, keep[np.maximum(contacts.j, 0)], True)
    c = {f.name: getattr(contacts, f.name)[ok] for f in dataclasses.fields(contacts)}
    c["i"] = index[c["i"]]
    c["j"] = np.where(c["j"] >= 0, index[np.maximum(c["j"], 0)], c["j"])
    return Grains(**fields), Contacts(**c)
