"""The frozen struct-of-arrays types that every stage passes around, and nothing else.

Shapes: G grains, V vertices per grain, W walls, C contacts, P phase variables, N mesh nodes.
Units are SI. Grains are projected spheres or cubes (see :class:`Grains`): masses in kg,
inertias in kg m², contact forces in N (3D Hertz between the projected bodies).
Stages return new instances with :func:`dataclasses.replace` and never write into their inputs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

UNDISSOLVABLE, DISSOLVABLE = 0, 1
DISK, POLYGON = 0, 1


@dataclass(frozen=True, slots=True)
class Grains:
    """G rigid grains; world-frame vertices are always rebuilt from the body frame.

    2D grains are projected spheres (disks) or cubes (squares): mass = σ·A with the areal
    density σ = 4/3·ρ·R (disks) or ρ·L (squares), inertia = σ·J (exact polygon or disk
    second moment), and the 3D Hertz law acts between them, so masses are in kg, inertias in
    kg m² and contact forces in N. World vertex k of grain g is
    ``position[g] + rotate(shape[g, k], angle[g])``.
    """

    shape: np.ndarray  # (G, V, 2) m    body-frame vertices, counter-clockwise, centroid at origin
    position: np.ndarray  # (G, 2) m    centroid in the world frame
    angle: np.ndarray  # (G,) rad       rotation of the body frame
    velocity: np.ndarray  # (G, 2) m/s
    spin: np.ndarray  # (G,) rad/s
    mass: np.ndarray  # (G,) kg         σ·A
    inertia: np.ndarray  # (G,) kg m²   σ·J about the centroid
    radius: np.ndarray  # (G,) m        Hertz radius (disk radius; mean vertex distance otherwise)
    density: np.ndarray  # (G,) kg/m²   areal density σ, kept when the grain changes shape
    kind: np.ndarray  # (G,) int        UNDISSOLVABLE or DISSOLVABLE
    tag: np.ndarray  # (G,) int         DISK (exact circle of ``radius``) or POLYGON (``shape``)
    ident: np.ndarray  # (G,) int       original grain number (stable when grains are removed)

    @property
    def count(self) -> int:
        return int(self.position.shape[0])


@dataclass(frozen=True, slots=True)
class Walls:
    """W straight rigid walls; a wall keeps grains on the side its normal points to."""

    normal: np.ndarray  # (W, 2)       inward unit normal
    offset: np.ndarray  # (W,) m       wall line: x·normal = offset (moving it inwards raises it)
    force_controlled: np.ndarray  # (W,) bool  True for the servo-controlled wall(s)
    target_force: np.ndarray  # (W,) N  target total normal force on a force-controlled wall
    force: np.ndarray  # (W,) N        total normal force from the contacts at the last step


@dataclass(frozen=True, slots=True)
class Contacts:
    """C active contacts; j < 0 means the wall number −1−j. Grain pairs have i < j.

    The force on j (or on the wall) is ``fn·normal + ft·t`` with t = normal rotated +90°; the
    opposite force acts on i, both at ``point``. ``tangential`` is the spring part of ft, the
    history carried from step to step by the (i, j) key.
    """

    i: np.ndarray  # (C,) int
    j: np.ndarray  # (C,) int
    normal: np.ndarray  # (C, 2)       unit normal from i towards j (towards the wall)
    point: np.ndarray  # (C, 2) m      contact point (on the common plane)
    overlap: np.ndarray  # (C,) m      normal overlap δ > 0
    tangential: np.ndarray  # (C,) N   tangential spring force (history)
    fn: np.ndarray  # (C,) N           normal force (spring + damping, ≥ 0)

    @property
    def count(self) -> int:
        return int(self.i.shape[0])

    @staticmethod
    def empty() -> Contacts:
        z = np.zeros(0)
        return Contacts(
            np.zeros(0, int), np.zeros(0, int), np.zeros((0, 2)), np.zeros((0, 2)), z, z, z
        )


@dataclass(frozen=True, slots=True)
class Packing:
    """Grains in their walls and the contacts between them: what a DEM stage takes and
    returns (:func:`pfdem.dem.relax`), and what a coupling hands from one stage to the next."""

    grains: Grains
    walls: Walls
    contacts: Contacts


@dataclass(frozen=True, slots=True)
class Given:
    """Grains given by the user (a sample file, :func:`pfdem.io.samples.read`): disks or
    polygon outlines, with kinds; the sample builder takes them in place of drawn ones."""

    kind: np.ndarray  # (G,) int, UNDISSOLVABLE or DISSOLVABLE
    position: np.ndarray | None = None  # (G, 2) m, disk centres
    radius: np.ndarray | None = None  # (G,) m, disk radii
    outlines: np.ndarray | None = None  # (G, V, 2) m, counter-clockwise world outlines

    @property
    def count(self) -> int:
        return int(self.kind.shape[0])


@dataclass(frozen=True, slots=True)
class Fields:
    """Phase-field unknowns on the N = ny·nx mesh nodes, in image order.

    Node k = iy·nx + ix sits at (x_min + ix·dx, y_min + iy·dy): a nodal vector reshaped to
    (ny, nx) is an image whose row 0 is y = y_min. Integrals use the lumped nodal areas.
    """

    eta: np.ndarray  # (P, N)   one order parameter per phase variable, 0 outside, 1 inside
    c: np.ndarray  # (N,)       solute concentration (same units as η: volume fraction)
    owner: np.ndarray  # (P,) int  the grain a phase variable holds alone (−1: none, several)
