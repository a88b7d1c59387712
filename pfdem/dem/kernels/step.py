"""The step: every contact, the servo and the integration, many steps in one call.

:func:`advance` runs many steps without returning to Python: the Verlet list when a grain
has moved more than half the skin (:mod:`~pfdem.dem.kernels.neighbours`), each grain pair by
its kind (:func:`_pair`: disk–disk here, disk–polygon and polygon–polygon in their modules)
and each grain–wall contact in parallel, their forces summed in a fixed order (the same bit
for bit on any number of threads), the servo, and symplectic Euler. :func:`overlaps` lists the
overlapping pairs of a state.
"""

from __future__ import annotations

import math

import numpy as np
from numba import prange

from pfdem.dem.kernels.algebra import against, place, rotate, unrotate
from pfdem.dem.kernels.disks import disk_polygon
from pfdem.dem.kernels.jit import compiled, inlined, parallel
from pfdem.dem.kernels.law import _rocking, contact_law, hertz_constant
from pfdem.dem.kernels.neighbours import build_pairs
from pfdem.dem.kernels.polygons import _support, polygon_pair
from pfdem.dem.kernels.records import (
    GRAIN_GRAIN,
    GRAIN_WALL,
    NOT_FINITE,
    OK,
    TOO_MANY_PAIRS,
    PairState,
)
from pfdem.dem.kernels.walls import _servo, _walls_of
from pfdem.state import DISK


@inlined
def _apart(p, active, spring, overlap, normal_force, kept_plane):
    """Pair p is not in contact: no force, no tangential spring, no kept plane."""
    active[p], spring[p], overlap[p], normal_force[p], kept_plane[p] = 0, 0.0, 0.0, 0.0, -1


# The per-pair and per-grain work takes the arrays of the records, unpacked by the stage
# that loops over them: numba counts a reference at every read of a named tuple's field,
# which made the step 3.5 times slower when the records reached the loop bodies.
@inlined
def _pair(
    p,
    params,
    shape,
    edge_normal,
    corner,
    facet,
    sharp,
    tag,
    radius,
    bounding_radius,
    mass,
    position,
    velocity,
    spin,
    cos_a,
    sin_a,
    first,
    second,
    spring,
    normal,
    support_first,
    support_second,
    active,
    overlap,
    kept_plane,
    kept_gap,
    normal_force,
    point,
    work,
    out,
):
    """Contact and force of grain pair p, with the arrays of :class:`Outline`, :class:`Body`,
    :class:`Motion` and :class:`PairState`: updates the pair's state and writes what it adds
    to the grains to ``out[p]``: force on j (x, y), torque on j and on i (before the rocking
    damping), the rocking torque, elastic energy, |contact force| (N, N·m, J). Touches
    nothing of other pairs or of the grains, so pairs can run in parallel."""
    dt = params.dt
    pos, vel = position, velocity
    i, j = first[p], second[p]
    dx, dy = pos[j, 0] - pos[i, 0], pos[j, 1] - pos[i, 1]
    dist2 = dx * dx + dy * dy
    rb = bounding_radius[i] + bounding_radius[j]
    if dist2 >= rb * rb or dist2 == 0.0:
        _apart(p, active, spring, overlap, normal_force, kept_plane)
        return
    rstar = radius[i] * radius[j] / (radius[i] + radius[j])
    scale, spread = 1.0, 0.0
    if tag[i] == DISK and tag[j] == DISK:
        dist = math.sqrt(dist2)
        delta = radius[i] + radius[j] - dist
        nx, ny = dx / dist, dy / dist
        px = pos[i, 0] + (radius[i] - 0.5 * delta) * nx
        py = pos[i, 1] + (radius[i] - 0.5 * delta) * ny
    elif tag[i] == DISK or tag[j] == DISK:  # exact: the polygon's nearest feature
        poly, disk, sign = (j, i, -1.0) if tag[i] == DISK else (i, j, 1.0)
        c, s = cos_a[poly], sin_a[poly]
        wx, wy = pos[disk, 0] - pos[poly, 0], pos[disk, 1] - pos[poly, 1]
        k = support_first[p] if sign > 0.0 else support_second[p]
        cx, cy = unrotate(c, s, wx, wy)
        dist, ux, uy, qx, qy, k = disk_polygon(shape, edge_normal, poly, cx, cy, k)
        if sign > 0.0:
            support_first[p] = k
        else:
            support_second[p] = k
        delta = radius[disk] - dist
        # midway between the surfaces, δ/2 from the polygon's into it; n from i towards j
        qx, qy = qx - 0.5 * delta * ux, qy - 0.5 * delta * uy
        px, py = place(pos[poly, 0], pos[poly, 1], c, s, qx, qy)
        nx, ny = rotate(c, s, ux, uy)
        nx, ny = sign * nx, sign * ny
    else:
        tx, ty = normal[p, 0], normal[p, 1]
        if tx == 0.0 and ty == 0.0:
            dist = math.sqrt(dist2)
            tx, ty = dx / dist, dy / dist
        if kept_plane[p] >= 0:  # no overlap moved by more than |Δd| + 2(|Δθ_i| + |Δθ_j|)·rb
            move = abs(vel[j, 0] - vel[i, 0]) + abs(vel[j, 1] - vel[i, 1])
            move += 2.0 * (abs(spin[i]) + abs(spin[j])) * rb
            kept_gap[p] -= 2.0 * move * dt
        tau = max(
            params.contact_smoothing * rstar,
            params.overlap_smoothing * max(facet[i], facet[j]) * overlap[p],
        )
        (
            delta,
            nx,
            ny,
            px,
            py,
            support_first[p],
            support_second[p],
            scale,
            spread,
            kept_plane[p],
            kept_gap[p],
        ) = polygon_pair(
            shape,
            edge_normal,
            corner,
            work,
            i,
            j,
            pos[i, 0],
            pos[i, 1],
            cos_a[i],
            sin_a[i],
            pos[j, 0],
            pos[j, 1],
            cos_a[j],
            sin_a[j],
            tx,
            ty,
            support_first[p],
            support_second[p],
            kept_plane[p],
            kept_gap[p],
            tau,
            sharp[i] or sharp[j],
        )
    if delta <= 0.0:
        _apart(p, active, spring, overlap, normal_force, kept_plane)
        normal[p, 0], normal[p, 1] = nx, ny
        return
    turn = normal[p, 0] * nx + normal[p, 1] * ny  # the spring follows t as n turns
    fs_t = spring[p] * turn if active[p] else 0.0
    rix, riy = px - pos[i, 0], py - pos[i, 1]
    rjx, rjy = px - pos[j, 0], py - pos[j, 1]
    vx = vel[j, 0] - spin[j] * rjy - vel[i, 0] + spin[i] * riy
    vy = vel[j, 1] + spin[j] * rjx - vel[i, 1] - spin[i] * rix
    mstar = mass[i] * mass[j] / (mass[i] + mass[j])
    fn, ft, fs_t, en = contact_law(
        delta,
        rstar,
        mstar,
        params.laws[GRAIN_GRAIN],
        vx * nx + vy * ny,
        -vx * ny + vy * nx,
        fs_t,
        dt,
    )
    fn *= scale
    fx, fy = fn * nx - ft * ny, fn * ny + ft * nx
    rock = 0.0
    if spread > 0.0:  # the rocking of the points the force is shared by
        rock = _rocking(delta, rstar, mstar, params.laws[GRAIN_GRAIN], spread)
        rock *= spin[j] - spin[i]
    out[p, 0], out[p, 1] = fx, fy
    out[p, 2], out[p, 3] = rjx * fy - rjy * fx, rix * fy - riy * fx
    out[p, 4], out[p, 5], out[p, 6] = rock, en, math.sqrt(fn * fn + ft * ft)
    active[p], spring[p], overlap[p], normal_force[p] = 1, fs_t, delta, fn
    normal[p, 0], normal[p, 1] = nx, ny
    point[p, 0], point[p, 1] = px, py


CHUNKS = 64  # pairs and grains are split in this many chunks for the threads (any count works)


# the stages that run in parallel: small functions, so that numba's parallel passes see only
# the loop over chunks (over the whole of advance they took tens of minutes to compile). They
# read the records' fields one by one before the parallel loop: inside it numba loses the
# writes to arrays reached through a named tuple, and so it does after ``a, b = record``
# (numba issues 5872, 7135)
@parallel
def _pairs(params, outline, body, motion, cos_a, sin_a, pairs, works, out):
    """:func:`_pair` for every pair, in parallel over chunks (scratch ``works[chunk]``)."""
    shape, edge_normal, corner = outline.shape, outline.edge_normal, outline.corner
    facet, sharp, tag = outline.facet, outline.sharp, outline.tag
    radius, bounding_radius, mass = body.radius, body.bounding_radius, body.mass
    position, velocity, spin = motion.position, motion.velocity, motion.spin
    first, second, spring, normal = pairs.first, pairs.second, pairs.spring, pairs.normal
    support_first, support_second = pairs.support_first, pairs.support_second
    active, overlap, kept_plane, kept_gap = (
        pairs.active,
        pairs.overlap,
        pairs.kept_plane,
        pairs.kept_gap,
    )
    normal_force, point = pairs.normal_force, pairs.point
    npair = first.shape[0]
    for c in prange(CHUNKS):
        for p in range(c * npair // CHUNKS, (c + 1) * npair // CHUNKS):
            _pair(
                p,
                params,
                shape,
                edge_normal,
                corner,
                facet,
                sharp,
                tag,
                radius,
                bounding_radius,
                mass,
                position,
                velocity,
                spin,
                cos_a,
                sin_a,
                first,
                second,
                spring,
                normal,
                support_first,
                support_second,
                active,
                overlap,
                kept_plane,
                kept_gap,
                normal_force,
                point,
                works[c],
                out,
            )


@parallel
def _walls(
    params,
    outline,
    body,
    motion,
    cos_a,
    sin_a,
    boundary,
    walls,
    force,
    torque,
    works,
    wout,
):
    """:func:`_walls_of` for every grain, in parallel over chunks of grains."""
    shape, corner, facet, tag = outline.shape, outline.corner, outline.facet, outline.tag
    radius, bounding_radius, mass = body.radius, body.bounding_radius, body.mass
    position, velocity, spin = motion.position, motion.velocity, motion.spin
    wall_normal, wall_offset = boundary.normal, boundary.offset
    spring, support, active = walls.spring, walls.support, walls.active
    overlap, normal_force, point = walls.overlap, walls.normal_force, walls.point
    g = position.shape[0]
    for c in prange(CHUNKS):
        for a in range(c * g // CHUNKS, (c + 1) * g // CHUNKS):
            _walls_of(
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
                works[c],
                wout,
            )


@parallel
def _integrate(params, half_skin2, body, force, torque, motion, grain):
    """Symplectic Euler for every grain (rotation only if ``params.rotate``); per grain into
    ``grain`` (G, 4): kinetic and rotational energy (J), |net force| (N), 1 if it moved
    beyond skin/2 (``half_skin2`` = (skin/2)², m²) since the build."""
    dt, turn, mass, inertia = params.dt, params.rotate, body.mass, body.inertia
    pos, ang, vel, spin = motion.position, motion.angle, motion.velocity, motion.spin
    pos_built = motion.position_at_build
    for a in prange(pos.shape[0]):
        grain[a, 2] = math.sqrt(force[a, 0] * force[a, 0] + force[a, 1] * force[a, 1])
        vel[a, 0] += force[a, 0] / mass[a] * dt
        vel[a, 1] += force[a, 1] / mass[a] * dt
        if turn:
            spin[a] += torque[a] / inertia[a] * dt
        pos[a, 0] += vel[a, 0] * dt
        pos[a, 1] += vel[a, 1] * dt
        if turn:
            ang[a] += spin[a] * dt
        grain[a, 0] = 0.5 * mass[a] * (vel[a, 0] * vel[a, 0] + vel[a, 1] * vel[a, 1])
        grain[a, 1] = 0.5 * inertia[a] * spin[a] * spin[a]
        ddx, ddy = pos[a, 0] - pos_built[a, 0], pos[a, 1] - pos_built[a, 1]
        grain[a, 3] = 1.0 if ddx * ddx + ddy * ddy > half_skin2 else 0.0


@compiled
def advance(n_steps, params, outline, body, motion, boundary, pairs, walls, rebuild, series):
    """Run ``n_steps`` symplectic-Euler steps (v += F/m dt, x += v dt; same for ω, θ).

    Per step: Verlet rebuild if any grain moved more than skin/2 since the last build (or
    ``rebuild`` on entry); grain–grain contacts (:func:`_pair`, in parallel over pairs) and
    their forces summed onto the grains in pair order; grain–wall contacts
    (:func:`_walls_of`, in parallel over grains); the servo of the force-controlled walls;
    integration (in parallel over grains). Every sum is taken in a fixed order, so the
    result is the same bit for bit whatever the number of threads. ``motion``, the offsets
    of ``boundary``, the wall contacts ``walls`` (:class:`WallState`) and the arrays of
    ``pairs`` are advanced in place; the overlaps of the last step set τ. Into ``series``
    (:class:`Series`) per step: translational and rotational kinetic energy, elastic energy,
    wall forces and offsets, and the unbalanced-force ratio: the mean magnitude of the net
    force on a grain over the mean magnitude of a contact force (grain–grain and
    grain–wall, normal and tangential; inf with no contact).

    Returns (status, step, grain, neighbours, builds, pairs), ``pairs`` the
    :class:`PairState` of the last build; status NOT_FINITE names the first step and grain
    whose state stopped being finite, TOO_MANY_PAIRS the step and the grain whose Verlet
    neighbours (``neighbours`` of them) exceed ``params.pair_limit`` (``pairs`` then comes
    back empty).
    """
    g, nw = motion.position.shape[0], boundary.offset.shape[0]
    pos, ang, mass, radius = motion.position, motion.angle, body.mass, body.radius
    offset, controlled, target = boundary.offset, boundary.controlled, boundary.target
    wall_active, wall_overlap = walls.active, walls.overlap
    wall_normal_force = walls.normal_force
    kinetic_series, rotational_series, elastic_series = (
        series.kinetic,
        series.rotational,
        series.elastic,
    )
    wall_force, wall_offset, unbalanced = series.wall_force, series.wall_offset, series.unbalanced
    first, second, active = pairs.first, pairs.second, pairs.active
    force = np.zeros((g, 2))
    torque = np.zeros(g)
    cos_a, sin_a = np.ones(g), np.zeros(g)
    rotate = np.any(outline.tag != DISK)  # disk pairs never need the body frame
    works = np.empty((CHUNKS, 14 + outline.shape.shape[1], 8))
    out = np.zeros((pairs.first.shape[0], 7))
    wout = np.zeros((g, nw, 2))
    grain = np.zeros((g, 4))  # kinetic, rotational energy, |net force|, moved beyond skin/2
    s_del, s_k = np.empty((nw, g)), np.empty((nw, g))
    s_cnt = np.zeros(nw, np.int64)
    wf = np.zeros(nw)
    builds = 0
    half_skin2 = 0.25 * params.skin * params.skin
    for step in range(n_steps):
        if rebuild:
            pairs, worst, most = build_pairs(
                pos, body.bounding_radius, params.skin, params.pair_limit, pairs
            )
            if worst >= 0:
                return TOO_MANY_PAIRS, step, worst, most, builds, pairs
            first, second, active = pairs.first, pairs.second, pairs.active
            out = np.zeros((first.shape[0], 7))
            motion.position_at_build[:, :] = pos
            builds += 1
            rebuild = False
        for a in range(g):
            if rotate:
                cos_a[a], sin_a[a] = math.cos(ang[a]), math.sin(ang[a])
            force[a, 0], force[a, 1] = mass[a] * params.gravity_x, mass[a] * params.gravity_y
            torque[a] = 0.0
        # ---------------------------------------------------------------- grain–grain
        _pairs(params, outline, body, motion, cos_a, sin_a, pairs, works, out)
        elastic, contact_force, contact_count = 0.0, 0.0, 0
        for p in range(first.shape[0]):
            if active[p] == 0:
                continue
            i, j = first[p], second[p]
            force[j, 0] += out[p, 0]
            force[j, 1] += out[p, 1]
            force[i, 0] -= out[p, 0]
            force[i, 1] -= out[p, 1]
            torque[j] += out[p, 2]
            torque[i] -= out[p, 3]
            torque[j] -= out[p, 4]
            torque[i] += out[p, 4]
            elastic += out[p, 5]
            contact_force += out[p, 6]
            contact_count += 1
        # ---------------------------------------------------------------- grain–wall
        _walls(
            params, outline, body, motion, cos_a, sin_a, boundary, walls, force, torque, works, wout
        )
        for w in range(nw):
            wf[w] = 0.0
            s_cnt[w] = 0
        for a in range(g):
            for w in range(nw):
                if wall_active[a, w] == 0:
                    continue
                elastic += wout[a, w, 0]
                contact_force += wout[a, w, 1]
                contact_count += 1
                wf[w] += wall_normal_force[a, w]
                if controlled[w]:
                    s_del[w, s_cnt[w]] = wall_overlap[a, w]
                    s_k[w, s_cnt[w]] = hertz_constant(params.laws[GRAIN_WALL].young, radius[a])
                    s_cnt[w] += 1
        # ---------------------------------------------------------------- servo, integration
        for w in range(nw):
            wall_force[step, w] = wf[w]
            if controlled[w]:
                offset[w] += _servo(s_del[w], s_k[w], s_cnt[w], target[w], params.servo_step)
            wall_offset[step, w] = offset[w]
        _integrate(params, half_skin2, body, force, torque, motion, grain)
        kinetic, rotation, net_force = 0.0, 0.0, 0.0
        for a in range(g):
            if not (
                math.isfinite(pos[a, 0]) and math.isfinite(pos[a, 1]) and math.isfinite(ang[a])
            ):
                return NOT_FINITE, step, a, 0, builds, pairs
            net_force += grain[a, 2]
            kinetic += grain[a, 0]
            rotation += grain[a, 1]
            if grain[a, 3] > 0.0:
                rebuild = True
        kinetic_series[step], rotational_series[step], elastic_series[step] = (
            kinetic,
            rotation,
            elastic,
        )
        unbalanced[step] = (
            net_force * contact_count / (g * contact_force) if contact_force > 0.0 else np.inf
        )
    return OK, n_steps, -1, 0, builds, pairs


@compiled
def overlaps(outline, body, motion, boundary, limit):
    """(i, j, δ, worst, pairs): every overlapping grain pair and grain–wall pair (j = −1 −
    wall); or, when a grain's bounding circle overlaps more than ``limit`` others, none and
    the grain with the most of them (``worst``, else −1) and their number."""
    shape, radius, tag = outline.shape, body.radius, outline.tag
    pos, ang = motion.position, motion.angle
    wall_normal, wall_offset = boundary.normal, boundary.offset
    g = pos.shape[0]
    work = np.empty((14 + shape.shape[1], 8))
    e, f = np.zeros(0, np.int64), np.zeros(0)
    none = PairState(e, e, f, np.zeros((0, 2)), e, e, e, f, e, f, f, np.zeros((0, 2)))
    built, worst, most = build_pairs(pos, body.bounding_radius, 0.0, limit, none)
    if worst >= 0:
        return e, e, f, worst, most
    built_i, built_j = built.first, built.second
    over_i, over_j, over_delta = [], [], []
    for p in range(built_i.shape[0]):
        i, j = built_i[p], built_j[p]
        dx, dy = pos[j, 0] - pos[i, 0], pos[j, 1] - pos[i, 1]
        dist = math.sqrt(dx * dx + dy * dy)
        if dist == 0.0:
            delta = radius[i] + radius[j]
        elif tag[i] == DISK and tag[j] == DISK:
            delta = radius[i] + radius[j] - dist
        elif tag[i] == DISK or tag[j] == DISK:
            poly, disk = (j, i) if tag[i] == DISK else (i, j)
            c, s = math.cos(ang[poly]), math.sin(ang[poly])
            wx, wy = pos[disk, 0] - pos[poly, 0], pos[disk, 1] - pos[poly, 1]
            cx, cy = unrotate(c, s, wx, wy)
            dist = disk_polygon(shape, outline.edge_normal, poly, cx, cy, -1)[0]
            delta = radius[disk] - dist
        else:
            delta = polygon_pair(
                shape,
                outline.edge_normal,
                outline.corner,
                work,
                i,
                j,
                pos[i, 0],
                pos[i, 1],
                math.cos(ang[i]),
                math.sin(ang[i]),
                pos[j, 0],
                pos[j, 1],
                math.cos(ang[j]),
                math.sin(ang[j]),
                dx / dist,
                dy / dist,
                -1,
                -1,
                -1,
                0.0,
                0.0,
                True,
            )[0]
        if delta > 0.0:
            over_i.append(i)
            over_j.append(j)
            over_delta.append(delta)
    for a in range(g):
        c, s = math.cos(ang[a]), math.sin(ang[a])
        for w in range(wall_offset.shape[0]):
            ux, uy = wall_normal[w, 0], wall_normal[w, 1]
            if tag[a] == DISK:
                delta = radius[a] - (pos[a, 0] * ux + pos[a, 1] * uy - wall_offset[w])
            else:
                dx, dy = against(c, s, ux, uy)
                k = _support(shape, a, dx, dy, -1)
                ax, ay = place(pos[a, 0], pos[a, 1], c, s, shape[a, k, 0], shape[a, k, 1])
                delta = wall_offset[w] - (ax * ux + ay * uy)
            if delta > 0.0:
                over_i.append(a)
                over_j.append(-1 - w)
                over_delta.append(delta)
    first, second = np.array(over_i, np.int64), np.array(over_j, np.int64)
    return first, second, np.array(over_delta, np.float64), -1, 0
