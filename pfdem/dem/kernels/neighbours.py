"""The Verlet list: the grain pairs whose bounding circles are closer than the skin.

Built from a cell list; the history of the pairs that stay (spring, normal, supports, kept
plane) is carried over to the new list.
"""

from __future__ import annotations

import numpy as np

from pfdem.dem.kernels.jit import compiled
from pfdem.dem.kernels.records import PairState

# cells of the Verlet grid per grain, at most: a sample fills about one cell per grain (cells
# are 2·the largest bounding radius + skin wide), a loose one a few; only grains flung far
# from the others ask for more, and then the last row and column take in everything beyond
# (cells wider than needed find the same pairs), so the grid never outgrows the sample
CELLS_PER_GRAIN = 16


@compiled
def build_pairs(pos, bound, skin, limit, old):
    """Verlet list: a new :class:`PairState` of the pairs i < j whose bounding circles
    (radii ``bound``, m) are closer than the skin (m); returns (pairs, worst, most).

    A cell list (cells ≥ the largest bounding diameter + skin, at most CELLS_PER_GRAIN per
    grain) finds the candidates; pairs are sorted by key and the history of pairs already
    present in the ``old`` list is carried over (tangential spring, normal, supports, active
    flag, overlap and kept plane). No grain may have more than ``limit`` pairs: the list then
    stops growing (the grains are still counted) and comes back empty with the grain that has
    the most pairs and their number, otherwise with (−1, 0).
    """
    g = pos.shape[0]
    reach = 2.0 * bound.max() + skin
    x0, y0 = pos[:, 0].min(), pos[:, 1].min()
    cells = CELLS_PER_GRAIN * g
    nx = int(min((pos[:, 0].max() - x0) / reach, cells)) + 1
    ny = int(min((pos[:, 1].max() - y0) / reach, cells)) + 1
    while nx * ny > cells:  # the last column (row) takes in the rest
        if nx >= ny:
            nx = max(1, nx // 2)
        else:
            ny = max(1, ny // 2)
    cell = np.empty(g, np.int64)
    for a in range(g):
        cx = int(min((pos[a, 0] - x0) / reach, nx - 1))
        cell[a] = cx + nx * int(min((pos[a, 1] - y0) / reach, ny - 1))
    order = np.argsort(cell)
    start = np.searchsorted(cell[order], np.arange(nx * ny + 1))
    keys = []
    count = np.zeros(g, np.int64)
    full = False
    for a in range(g):
        cxa, cya = cell[a] % nx, cell[a] // nx
        for oy in range(max(0, cya - 1), min(ny, cya + 2)):
            for ox in range(max(0, cxa - 1), min(nx, cxa + 2)):
                c = ox + nx * oy
                for m in range(start[c], start[c + 1]):
                    b = order[m]
                    if b <= a:
                        continue
                    dx, dy = pos[b, 0] - pos[a, 0], pos[b, 1] - pos[a, 1]
                    r = bound[a] + bound[b] + skin
                    if dx * dx + dy * dy < r * r:
                        count[a] += 1
                        count[b] += 1
                        full = full or count[a] > limit or count[b] > limit
                        if not full:
                            keys.append(a * g + b)
    worst = int(np.argmax(count)) if full else -1
    key = np.zeros(0, np.int64)
    if len(keys) and not full:
        key = np.sort(np.array(keys, dtype=np.int64))
    p = key.shape[0]
    new = PairState(
        key // g,
        key % g,
        np.zeros(p),
        np.zeros((p, 2)),
        -np.ones(p, np.int64),
        -np.ones(p, np.int64),
        np.zeros(p, np.int64),
        np.zeros(p),
        -np.ones(p, np.int64),
        np.zeros(p),
        np.zeros(p),
        np.zeros((p, 2)),
    )
    # the history of the pairs that stay, found by walking both sorted lists (element by
    # element: numba compiles each fancy-indexed copy of a field for seconds)
    m = 0
    for q in range(old.first.shape[0]):
        old_key = old.first[q] * g + old.second[q]
        while m < p and key[m] < old_key:
            m += 1
        if m < p and key[m] == old_key:
            new.spring[m] = old.spring[q]
            new.normal[m, 0], new.normal[m, 1] = old.normal[q, 0], old.normal[q, 1]
            new.support_first[m] = old.support_first[q]
            new.support_second[m] = old.support_second[q]
            new.active[m], new.overlap[m] = old.active[q], old.overlap[q]
            new.kept_plane[m], new.kept_gap[m] = old.kept_plane[q], old.kept_gap[q]
    return new, worst, count[worst] if full else 0
