"""Polygon–polygon contacts: supports, crests and the common-plane search (:func:`polygon_pair`).

The supports A (of i along n) and B (of j along −n) are found by hill climbing over all
vertices in each grain's body frame (the query direction is rotated into the body frame, so
world vertices are never built), warm-started from the previous step. The common plane is
chosen among the candidates of the fast method of Nezami et al. (2004) — the plane normal to
AB and the edges adjacent to A and B, plus a third edge per grain beyond the higher neighbour
of the support (``wide``: without it a sharp corner's search stops at a wrong local minimum)
— by the defining property of the common plane (Cundall 1988): the smallest overlap
δ(n) = max_i x·n − min_j x·n, repeated from the winner until it stays (each round goes
downhill). Choosing by angle alone (the original rule) picks the wrong edge once the grains
overlap. δ ≤ 0 along any candidate is a separating axis (no contact).

Each candidate pushes at the vertex that penetrates it, the exact gradient of the Hertz
energy; the deepest vertex and the winning plane are blended over the smoothing length
τ = max(contact_smoothing·R*, overlap_smoothing·f·δ) (C¹, exact beyond τ), so the torque does
not jump when they change, and a face of many collinear vertices acts through its corners.
δ is the contact's overlap at the previous step and f = (L/ρ)²/6 of the grain with the larger
one (L its longest face, :func:`pfdem.dem.engine._longest_face`; ρ its radius of gyration:
1 for a square, 0.002 for an 80-gon): the second part keeps a face pressed flat from rocking
at the integrator's stability limit. Wall contacts blend the deepest vertices the same way. A
contact whose search ended on one plane keeps it, scored alone (one climb instead of the
search), until the motion since may have brought a plane that could take over within τ of
it: the same result, bit for bit. The measurements behind the third edge and τ are in
docs/measurements.md (*Polygon contacts*).
"""

from __future__ import annotations

import math

import numpy as np

from pfdem.dem.kernels.algebra import against, height, place, rotate, unrotate
from pfdem.dem.kernels.jit import compiled, inlined

# exterior angle (rad) above which a corner is sharp: the common-plane search then keeps
# three candidate edges per grain (an 80-gon turns by 0.079 at each vertex, a square by π/2)
SHARP_TURN = 0.3


@compiled
def _support(shape, g, dx, dy, k):
    """Index of the vertex of grain g farthest along the body-frame direction (dx, dy).

    Hill climbing from vertex k (k < 0: full scan, for a new pair): the common case, k still
    the support, costs three dot products and one branch; otherwise it climbs towards the
    farther neighbour until the next vertex is not farther, which is exact for convex outlines.
    """
    nv = shape.shape[1]
    if k < 0:
        best = -np.inf
        for m in range(nv):
            v = height(shape, g, m, dx, dy)
            if v > best:
                best, k = v, m
        return k
    kn = k + 1 if k + 1 < nv else 0
    kp = k - 1 if k > 0 else nv - 1
    v = height(shape, g, k, dx, dy)
    vn = height(shape, g, kn, dx, dy)
    vp = height(shape, g, kp, dx, dy)
    if v >= vn and v >= vp:
        return k
    step = 1 if vn > vp else nv - 1
    k, v = (kn, vn) if vn > vp else (kp, vp)
    for _ in range(nv):
        kn = k + step
        if kn >= nv:
            kn -= nv
        vn = height(shape, g, kn, dx, dy)
        if vn <= v:
            return k
        k, v = kn, vn
    return k


@compiled
def _near_top(shape, g, k, dx, dy, top, tau):
    """Whether a neighbour of the support k (height ``top`` along d) is within τ of it; if
    not, no other vertex is (heights fall away from the support of a convex outline)."""
    nv = shape.shape[1]
    kn = k + 1 if k + 1 < nv else 0
    if height(shape, g, kn, dx, dy) > top - tau:
        return True
    kp = k - 1 if k > 0 else nv - 1
    return height(shape, g, kp, dx, dy) > top - tau


@compiled
def _soft_pair(top, other, tau):
    """:func:`_soft_top` of two values, top − τ < other ≤ top: (H, weight of top)."""
    gap = top - other
    a = 0.5 * (gap + math.sqrt(2.0 * tau * tau - gap * gap))
    return tau + top - a, a / (2.0 * a - gap)


@compiled
def _soft_top(work, n, tau):
    """Smooth maximum H of the values work[:n, 0]; writes the weights ∂H/∂x_i to work[:n, 5].

    H solves Σ (1 + (x_i − H)/τ)_+² = 1: symmetric, C¹, equal to the maximum when the others
    are τ below it, and at most τ(1 − 1/√n) above it; values below H − τ get weight 0, so
    only those within τ of the top need to be present (τ > 0).
    """
    for m in range(n):
        work[m, 5] = -1.0  # not used yet
    h, cnt, s1, s2, first = -np.inf, 0, 0.0, 0.0, 0.0
    for _ in range(n):
        top, at = -np.inf, -1
        for m in range(n):
            if work[m, 5] < 0.0 and work[m, 0] > top:
                top, at = work[m, 0], m
        if cnt > 0 and top <= h - tau:
            break
        work[at, 5] = 0.0
        if cnt == 0:
            first = top  # the sums are taken relative to the top value (no cancellation)
        u = top - first + tau
        s1 += u
        s2 += u * u
        cnt += 1
        h = first + (s1 - math.sqrt(max(s1 * s1 - cnt * (s2 - tau * tau), 0.0))) / cnt
    total = 0.0
    for m in range(n):
        if work[m, 5] == 0.0:
            work[m, 5] = max(tau + work[m, 0] - h, 0.0)
            total += work[m, 5]
        else:
            work[m, 5] = 0.0
    for m in range(n):
        work[m, 5] /= total
    return h


@compiled
def _crest(shape, corner, work, g, k, dx, dy, tau):
    """Smooth maximum H of X·d over the vertices X of grain g, and the matching blend of them.

    (dx, dy) is a body-frame direction and k the support along it. Every corner
    (``corner`` (G, V, 2): previous and next corner of each vertex) within τ of the top is
    blended by :func:`_soft_top`; vertices inside a straight side never stand out, so a side
    of many collinear vertices counts as its two ends. Rows 14 and on of ``work`` (14 + V, 8)
    are scratch space. Returns (H, X_x, X_y, σ²): σ² (m²) is the weighted variance of the
    blended vertices across d, for the damping of the rocking they share.

    All of them, however many: a face of many nearly collinear corners (the outline of a
    dissolved square) has them all within τ, and a blend cut short after a few is not the
    gradient of the energy (a square pressed on such a face gained energy and rocked for
    ever, at any time step).
    """
    prev, nxt = corner[g, k, 0], corner[g, k, 1]
    first = k if corner[g, nxt, 0] == k else prev  # k inside a straight side: one of its ends
    top = height(shape, g, first, dx, dy)
    work[14, 0], work[14, 3], work[14, 4] = top, shape[g, first, 0], shape[g, first, 1]
    n, last = 1, first
    for side in range(2):
        v = first
        while True:
            v = corner[g, v, 1 - side]
            if v == first or (side == 1 and v == last):
                break
            hv = height(shape, g, v, dx, dy)
            if hv <= top - tau:
                break
            work[14 + n, 0], work[14 + n, 3], work[14 + n, 4] = hv, shape[g, v, 0], shape[g, v, 1]
            n += 1
            if side == 0:
                last = v
        if v == first:  # the whole outline is within τ
            break
    if n == 1:
        return top, work[14, 3], work[14, 4], 0.0
    rows = work[14 : 14 + n]
    h = _soft_top(rows, n, tau)
    px = py = pt = ptt = 0.0
    for m in range(n):
        w, t = rows[m, 5], dx * rows[m, 4] - dy * rows[m, 3]
        px += w * rows[m, 3]
        py += w * rows[m, 4]
        pt += w * t
        ptt += w * t * t
    return h, px, py, max(ptt - pt * pt, 0.0)


@compiled
def _plane_normal(enorm, i, j, of_j, e, cr, sr):
    """Unit normal (i's body frame, from i towards j) of the plane of edge e of j (``of_j``)
    or of i; (cr, sr) is j's rotation relative to i."""
    if not of_j:
        return enorm[i, e, 0], enorm[i, e, 1]
    x, y = rotate(cr, sr, enorm[j, e, 0], enorm[j, e, 1])
    return -x, -y


# inlined into its callers: a call with three array arguments cost ~20 % of the 80-gon step
@inlined
def polygon_pair(
    shape,
    enorm,
    corner,
    work,
    i,
    j,
    pix,
    piy,
    ci,
    si,
    pjx,
    pjy,
    cj,
    sj,
    nx,
    ny,
    ka,
    kb,
    win,
    gap,
    tau,
    wide,
):
    """Common-plane contact of polygons i and j from the trial normal n (i towards j).

    Returns (δ, n_x, n_y, P_x, P_y, ka, kb, s, σ², win, gap): overlap, unit normal, contact
    point, the support indices on i and j, the length s ≤ 1 of the force direction (the
    force on j is s·F_n·n), the variance σ² (m²) across n of the blended points the force is
    shared by, and the kept plane (below). δ ≤ 0: no contact, n is a separating axis (next
    step's trial). ``shape``, ``enorm`` and ``corner`` are those of the :class:`Outline`;
    ``work`` (14 + V, 8) is scratch space; ``tau`` (m) is the smoothing length (0: plain minimum
    and maximum); ``wide``: three candidate edges per grain instead of two (needed against
    a sharp corner).

    Round: supports A, B along n; candidates c are the planes of the edges at A and B, each
    scored by its overlap δ_c = depth of the other grain's deepest vertex beyond it (found by
    climbing), in the order of the lower bound (A − B)·c ≤ δ_c, which skips the climbs of the
    planes that cannot come within τ of the best; repeated from the smallest until the
    supports stay. Each candidate pushes at its penetrating vertex, which makes its force the
    exact gradient of U = ⅖kδ_c^{5/2}.
    The deepest vertex and the smallest overlap are C¹ blends (:func:`_soft_top`, exact
    beyond τ), so U = ⅖kδ^{5/2} keeps a continuous gradient when the penetrating vertex or
    the winning edge changes; with the plain ones the torque jumps there by up to F_n times
    an edge length, a square rocks on its face for ever and rotations heat up. The blend is
    returned as one force along n through P, placed on its line of action. Everything is
    computed in i's body frame (j placed by its relative position and rotation).

    Kept plane: when the search ends on one plane with no other within τ (no plane blend;
    not ``wide``), ``win`` is its edge (k: edge k of i, V + k: edge k of j) and ``gap`` (m)
    how far above it the planes are that could take over: its two neighbours on its owner
    and the two edges at the other grain's support, its neighbours among the edges of the
    Minkowski difference, between which the overlap has no lower minimum. The caller lowers
    ``gap`` every step by twice a bound of how far any overlap can have moved; while it is
    above τ (and ``win`` ≥ 0), the kept plane is scored alone, a round of one candidate
    that returns if the other grain's deepest vertex stayed: one climb instead of the
    search, with the same result.
    """
    nv = shape.shape[1]
    # j's placement and the trial normal in i's body frame
    wx, wy = pjx - pix, pjy - piy
    ox, oy = unrotate(ci, si, wx, wy)
    cr, sr = cj * ci + sj * si, sj * ci - cj * si
    keep = win >= 0 and gap > tau
    d = np.inf
    if keep:  # n = the kept plane
        kept_slot, kept_edge = (0, win) if win < nv else (3, win - nv)
        ux, uy = _plane_normal(enorm, i, j, kept_slot == 3, kept_edge, cr, sr)
    else:
        kept_slot = kept_edge = 0  # assigned on every path (below)
        ux, uy = unrotate(ci, si, nx, ny)
        ka = _support(shape, i, ux, uy, ka)
        dx, dy = against(cr, sr, ux, uy)
        kb = _support(shape, j, dx, dy, kb)
        bx, by = place(ox, oy, cr, sr, shape[j, kb, 0], shape[j, kb, 1])
        d = (shape[i, ka, 0] - bx) * ux + (shape[i, ka, 1] - by) * uy
        if d <= -tau:  # a separating axis, even for the blend
            px, py = 0.5 * (shape[i, ka, 0] + bx), 0.5 * (shape[i, ka, 1] + by)
            px, py = place(pix, piy, ci, si, px, py)
            return d, nx, ny, px, py, ka, kb, 1.0, 0.0, -1, 0.0
    # Every local has a value on every path before its use (first_i, first_j, the kept
    # edge, top and w): numba's parallel passes take a local that may be unassigned for a value
    # from outside the parallel loop of step._pairs, and then copy every statement it depends
    # on, each with the whole scope, in several passes (a fifth of the kernels' compile time)
    count = best_slot = best_edge = best_row = total = first_i = first_j = 0
    straight = settled = False
    best = best_qx = best_qy = np.inf
    best_var = 0.0
    for _ in range(2 * nv):  # δ does not grow from round to round; the cap only stops ties
        best, best_ux, best_uy, best_ka, best_kb = np.inf, ux, uy, ka, kb
        # the candidate planes facing n, sorted by the lower bound (A − B)·c ≤ δ_c of their
        # overlap: once a bound is τ above the best overlap found, no later plane can blend
        bx, by = place(ox, oy, cr, sr, shape[j, kb, 0], shape[j, kb, 1])
        abx, aby = shape[i, ka, 0] - bx, shape[i, ka, 1] - by
        count = 0
        straight = False
        last_x = last_y = 0.0
        # per grain the edges at its support; against a sharp corner (``wide``) also the one
        # beyond its higher neighbour: the corner's own edges are far from n, so both
        # neighbours of the current plane (an edge at either end of which the support may
        # sit) must be candidates, or the plane sticks at a wrong local minimum
        first_i, first_j = ka - 1, kb - 1
        if keep:
            work[0, 1], work[0, 2], work[0, 5] = ux, uy, -np.inf
            work[0, 6], work[0, 7] = kept_slot, kept_edge
            count = 1
        else:
            if wide:
                kn, kp = ka + 1 if ka + 1 < nv else 0, ka - 1 if ka > 0 else nv - 1
                hn = height(shape, i, kn, ux, uy)
                first_i -= 0 if hn > height(shape, i, kp, ux, uy) else 1
                dx, dy = against(cr, sr, ux, uy)
                kn, kp = kb + 1 if kb + 1 < nv else 0, kb - 1 if kb > 0 else nv - 1
                hn = height(shape, j, kn, dx, dy)
                first_j -= 0 if hn > height(shape, j, kp, dx, dy) else 1
            for m in range(6):
                if not wide and (m == 2 or m == 5):
                    continue
                # an edge of i with j's vertices beyond it (m < 3), or the reverse
                e = first_i + m if m < 3 else first_j + m - 3
                e = e + nv if e < 0 else (e - nv if e >= nv else e)
                cx, cy = _plane_normal(enorm, i, j, m >= 3, e, cr, sr)
                if m == 3:
                    last_x = last_y = 0.0
                if cx * ux + cy * uy <= 0.0:
                    continue
                if cx * last_x + cy * last_y > 1.0 - 1e-12:
                    straight = True
                    continue  # the same plane as the other edge at this vertex (a straight side)
                last_x, last_y = cx, cy
                bound, r = abx * cx + aby * cy, count
                while r > 0 and work[r - 1, 5] > bound:
                    for col in (1, 2, 5, 6, 7):
                        work[r, col] = work[r - 1, col]
                    r -= 1
                work[r, 1], work[r, 2], work[r, 5], work[r, 6], work[r, 7] = cx, cy, bound, m, e
                count += 1
        # rows of work: (−δ_c, c_x, c_y, Q_x, Q_y, bound, σ²_c, edge), Q the point of its force
        total = count
        for r in range(count):
            if work[r, 5] >= best + tau:
                count = r
                break
            cx, cy, m, e = work[r, 1], work[r, 2], int(work[r, 6]), int(work[r, 7])
            e1 = e + 1 if e + 1 < nv else 0
            # the other grain's deepest vertex beyond the plane: its support along d
            if m < 3:  # j, d = −c in j's frame
                g, deep = j, kb
                dx, dy = against(cr, sr, cx, cy)
            else:  # i, d = c
                g, deep, dx, dy = i, ka, cx, cy
            deep = _support(shape, g, dx, dy, deep)
            x, y = shape[g, deep, 0], shape[g, deep, 1]
            h, var = x * dx + y * dy, 0.0
            if tau > 0.0 and _near_top(shape, g, deep, dx, dy, h, tau):
                # blend with the corners within τ (the usual two of them inline)
                kn = deep + 1 if deep + 1 < nv else 0
                kp = deep - 1 if deep > 0 else nv - 1
                hn = height(shape, g, kn, dx, dy)
                hp = height(shape, g, kp, dx, dy)
                near_n, near_p = hn > h - tau, hp > h - tau
                o, ho, side = (kn, hn, 1) if near_n else (kp, hp, 0)
                simple = not (near_n and near_p)
                simple = simple and corner[g, deep, side] == o and corner[g, o, 1 - side] == deep
                top = w = 0.0  # assigned on every path (above)
                if simple:
                    top, w = _soft_pair(h, ho, tau)
                    oo = corner[g, o, side]
                    simple = height(shape, g, oo, dx, dy) <= top - tau
                if simple:
                    h = top
                    ex, ey = shape[g, o, 0] - x, shape[g, o, 1] - y
                    var = w * (1.0 - w) * (dx * ey - dy * ex) ** 2
                    x, y = x + (1.0 - w) * ex, y + (1.0 - w) * ey
                else:
                    h, x, y, var = _crest(shape, corner, work, g, deep, dx, dy, tau)
            # the plane passes through the ends e, e + 1 of its edge; the owner's support
            # moves there if it is not one of them
            if m < 3:
                cand_ka, cand_kb = (ka if ka == e or ka == e1 else e), deep
                delta_c = height(shape, i, e, cx, cy) - (ox * cx + oy * cy) + h
                qx, qy = place(ox, oy, cr, sr, x, y)
                qx, qy = qx + 0.5 * delta_c * cx, qy + 0.5 * delta_c * cy
            else:
                cand_ka, cand_kb = deep, (kb if kb == e or kb == e1 else e)
                bx, by = place(ox, oy, cr, sr, shape[j, e, 0], shape[j, e, 1])
                delta_c = h - (bx * cx + by * cy)
                qx, qy = x - 0.5 * delta_c * cx, y - 0.5 * delta_c * cy
            if delta_c < best:
                best, best_ux, best_uy, best_ka, best_kb = delta_c, cx, cy, cand_ka, cand_kb
                best_qx, best_qy, best_var = qx, qy, var
                best_slot, best_edge, best_row = m, e, r
            work[r, 0], work[r, 3], work[r, 4], work[r, 6] = -delta_c, qx, qy, var
        if best == np.inf:
            break
        moved = best_ka != ka or best_kb != kb
        if wide and not moved:
            # the third edge was chosen by the heights along the trial normal: only if the
            # winner is the trial plane itself were both its neighbours candidates, else the
            # plane may still go down to the missing one
            moved = best_ux * ux + best_uy * uy <= 1.0 - 1e-12
        if keep:  # the kept plane alone: done if the vertex beyond it stayed
            if not moved and best > 0.0:
                break
            keep, moved = False, True  # else the search goes on from it
        ux, uy, ka, kb = best_ux, best_uy, best_ka, best_kb
        settled = not moved
        if settled or best <= -tau:
            break
    if best == np.inf or best <= -tau:  # no candidate faced n, or a separating axis
        x, y = shape[j, kb, 0], shape[j, kb, 1]
        px = 0.5 * (shape[i, ka, 0] + ox + cr * x - sr * y)
        py = 0.5 * (shape[i, ka, 1] + oy + sr * x + cr * y)
        nx, ny = rotate(ci, si, ux, uy)
        px, py = place(pix, piy, ci, si, px, py)
        return min(d, best), nx, ny, px, py, ka, kb, 1.0, 0.0, -1, 0.0
    close = 0
    if tau > 0.0:
        for m in range(count):
            if -work[m, 0] - best < tau:
                close += 1
    if close <= 1 and not keep:  # a fresh search ends on one plane: can it be kept?
        win, gap = -1, 0.0
        if settled and not wide and not straight and best > 0.0:
            # the other candidates: climbed, or their lower bound where the climb was skipped
            gap = np.inf
            for r in range(total):
                if r != best_row:
                    gap = min(gap, -work[r, 0] if r < count else work[r, 5])
            # the owner's neighbour beyond the winner's other end, by the lower bound of its
            # overlap (X_e − B)·c: the plane through its own edge, B the other's support
            start = first_i if best_slot < 3 else first_j
            e = best_edge - 1 if (best_edge - start) % nv == 0 else best_edge + 1
            e = e + nv if e < 0 else (e - nv if e >= nv else e)
            kj, ki = (kb, e) if best_slot < 3 else (e, ka)
            bx, by = place(ox, oy, cr, sr, shape[j, kj, 0], shape[j, kj, 1])
            cx, cy = _plane_normal(enorm, i, j, best_slot >= 3, e, cr, sr)
            if cx * ux + cy * uy < 1.0 - 1e-12:  # not on the winner's straight side
                gap = min(gap, (shape[i, ki, 0] - bx) * cx + (shape[i, ki, 1] - by) * cy) - best
                win = best_edge if best_slot < 3 else nv + best_edge
    if close <= 1:  # the others are τ or more above: the plain minimum, nothing to blend
        qx, qy = place(pix, piy, ci, si, best_qx, best_qy)
        nx, ny = rotate(ci, si, ux, uy)
        return best, nx, ny, qx, qy, ka, kb, 1.0, best_var, win, gap
    if close == 2:  # the usual tie of two planes, in closed form (as in _soft_top)
        r1 = r2 = -1
        for m in range(count):
            work[m, 5] = 0.0
            if r1 < 0 and -work[m, 0] == best:
                r1 = m
            elif -work[m, 0] - best < tau:
                r2 = m
        top, w = _soft_pair(-best, work[r2, 0], tau)
        d = -top
        work[r1, 5], work[r2, 5] = w, 1.0 - w
    else:
        d = -_soft_top(work, count, tau)
    snx = sny = spx = spy = spn = svar = 0.0
    for m in range(count):
        w = work[m, 5]
        snx += w * work[m, 1]
        sny += w * work[m, 2]
        spx += w * work[m, 3]
        spy += w * work[m, 4]
        spn += w * (work[m, 3] * work[m, 2] - work[m, 4] * work[m, 1])
        svar += w * work[m, 6]
    scale = math.sqrt(snx * snx + sny * sny)
    ux, uy = snx / scale, sny / scale
    # P = mean point + μ t on the line of action: P × (s n) = Σw(Q_c × c), t = n ⟂
    mu = (spx * uy - spy * ux) - spn / scale
    px, py = spx - mu * uy, spy + mu * ux
    # spread across n: within the candidates plus between them (total variance)
    for m in range(count):
        t = (work[m, 4] - spy) * ux - (work[m, 3] - spx) * uy
        svar += work[m, 5] * t * t
    nx, ny = rotate(ci, si, ux, uy)
    px, py = place(pix, piy, ci, si, px, py)
    return d, nx, ny, px, py, ka, kb, scale, svar, -1, 0.0
