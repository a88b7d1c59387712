"""Grain–wall contacts and the servo of the force-controlled walls.

A disk touches a wall at the foot of its centre; a polygon at its deepest vertices along the
wall's normal, blended within τ like the planes of a polygon pair
(:mod:`~pfdem.dem.kernels.polygons`). The servo moves a force-controlled wall by Newton's
method on the Hertz forces of its contacts.
"""

from __future__ import annotations

import math

from pfdem.dem.kernels.algebra import against, place
from pfdem.dem.kernels.jit import compiled, inlined
from pfdem.dem.kernels.law import _rocking, contact_law, hertz_force, hertz_stiffness
from pfdem.dem.kernels.polygons import _crest, _near_top, _support
from pfdem.dem.kernels.records import GRAIN_WALL
from pfdem.state import DISK


@compiled
def _servo(deltas, ks, count, target, limit):
    """Wall move dz (along its normal) making Σ F_n(δ + dz) = target (:func:`hertz_force`
    of the Hertz constants ``ks``), |dz| ≤ limit; Newton's method from dz = 0."""
    if count == 0:
        return limit
    dz = 0.0
    for _ in range(50):
        f, df = -target, 0.0
        for m in range(count):
            d = deltas[m] + dz
            if d > 0.0:
                f += hertz_force(ks[m], d)
                df += hertz_stiffness(ks[m], d)
        if df <= 0.0:
            return limit
        step = f / df
        dz -= step
        if abs(f) <= 1e-9 * target or abs(step) <= 1e-15:
            break
    return min(max(dz, -limit), limit)


@inlined
def _wall_apart(a, w, active, spring, overlap, normal_force):
    """Grain a does not touch wall w: no force, no tangential spring."""
    active[a, w], spring[a, w], overlap[a, w], normal_force[a, w] = 0, 0.0, 0.0, 0.0


@inlined
def _walls_of(
    a,
    params,
    shape,
    corner,
    facet,
    tag,
    radius,
    bounding_radius,
    mass,
    position,
    velocity,
    spin,
    cos_a,
    sin_a,
    wall_normal,
    wall_offset,
    spring,
    support,
    active,
    overlap,
    normal_force,
    point,
    force,
    torque,
    work,
    wout,
):
    """Contacts of grain a with every wall, with the arrays of :class:`Outline`,
    :class:`Body`, :class:`Motion`, :class:`Boundary` (``wall_normal``, ``wall_offset``) and
    :class:`WallState`: updates their state and the grain's force and torque, and writes
    elastic energy and |contact force| (J, N) to ``wout[a, w]``."""
    dt = params.dt
    pos, vel = position, velocity
    for w in range(wall_offset.shape[0]):
        ux, uy = wall_normal[w, 0], wall_normal[w, 1]
        gap = pos[a, 0] * ux + pos[a, 1] * uy - wall_offset[w]
        if gap >= bounding_radius[a]:
            _wall_apart(a, w, active, spring, overlap, normal_force)
            continue
        spread = 0.0
        if tag[a] == DISK:
            delta = radius[a] - gap
            px = pos[a, 0] - (radius[a] - 0.5 * delta) * ux
            py = pos[a, 1] - (radius[a] - 0.5 * delta) * uy
        else:
            c, s = cos_a[a], sin_a[a]
            dx, dy = against(c, s, ux, uy)
            k = _support(shape, a, dx, dy, support[a, w])
            support[a, w] = k
            bx, by = shape[a, k, 0], shape[a, k, 1]
            h = bx * dx + by * dy
            tau = max(
                params.contact_smoothing * radius[a],
                params.overlap_smoothing * facet[a] * overlap[a, w],
            )
            if tau > 0.0 and _near_top(shape, a, k, dx, dy, h, tau):
                h, bx, by, spread = _crest(shape, corner, work, a, k, dx, dy, tau)
            delta = wall_offset[w] - (pos[a, 0] * ux + pos[a, 1] * uy) + h
            # at the (blended) deepest vertex, the gradient of U, moved halfway to
            # the wall (same torque: the force is normal to it)
            px, py = place(pos[a, 0], pos[a, 1], c, s, bx, by)
            px, py = px + 0.5 * delta * ux, py + 0.5 * delta * uy
        if delta <= 0.0:
            _wall_apart(a, w, active, spring, overlap, normal_force)
            continue
        nx, ny = -ux, -uy
        rx, ry = px - pos[a, 0], py - pos[a, 1]
        vx, vy = -(vel[a, 0] - spin[a] * ry), -(vel[a, 1] + spin[a] * rx)
        fs_t = spring[a, w] if active[a, w] else 0.0
        fn, ft, fs_t, en = contact_law(
            delta,
            radius[a],
            mass[a],
            params.laws[GRAIN_WALL],
            vx * nx + vy * ny,
            -vx * ny + vy * nx,
            fs_t,
            dt,
        )
        wout[a, w, 0], wout[a, w, 1] = en, math.sqrt(fn * fn + ft * ft)
        fx, fy = fn * nx - ft * ny, fn * ny + ft * nx
        force[a, 0] -= fx
        force[a, 1] -= fy
        torque[a] -= rx * fy - ry * fx
        if spread > 0.0:
            rock = _rocking(delta, radius[a], mass[a], params.laws[GRAIN_WALL], spread)
            torque[a] -= rock * spin[a]
        active[a, w], spring[a, w], overlap[a, w], normal_force[a, w] = 1, fs_t, delta, fn
        point[a, w, 0], point[a, w, 1] = px, py
