"""What a run may ask of the machine: sizes are checked against its memory before allocating.

An allowed parameter can still describe a problem no machine holds (``grains: 1e11``,
``nodes_per_width: 1e6``): the builders estimate their memory first and refuse in one line,
instead of a ``MemoryError`` after minutes of work.
"""

from __future__ import annotations

import os

MESH_BYTES_PER_NODE = 2600.0
"""Peak memory of :func:`pfdem.phasefield.setup` per node (measured: 2.60 kB at 2.5e5 and
1e6 nodes), before any field."""
GRAIN_BYTES_PER_VERTEX = 200.0
"""DEM memory per outline vertex of a grain (body outline, edge normals, corners and world
outlines, several copies each): a lower bound."""


def machine_bytes() -> int:
    """Physical memory of this machine, bytes."""
    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def check_fits(estimate: float, what: str) -> None:
    """ValueError when ``estimate`` bytes exceed the machine's memory; ``what`` names the
    request (e.g. "a phase-field mesh of 1e12 nodes")."""
    have = machine_bytes()
    if estimate > have:
        raise ValueError(
            f"{what} needs an estimated {estimate / 2**30:.3g} GiB, more than this machine's "
            f"{have / 2**30:.3g} GiB"
        )
