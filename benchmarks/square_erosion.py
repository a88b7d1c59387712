"""A lone square dissolved by acid to 60 % of its area, against uniform erosion.

Uniform erosion (a front moving inward at one speed everywhere, no curvature effect) turns a
square into a smaller square with sharp corners. The case's own loop (rate control,
rebuild, phase field on the patch, new outline) dissolves a 420 µm square, rotated by 0.3 rad
off the lattice, until 40 % of its area is left; its outline is then compared with the
square of the same area and orientation about the same centre: the Hausdorff distance over
that square's side, and the corner radius over its half-side, from the mean distance d from
each ideal corner to the outline along the diagonal (a rounded corner of radius r leaves
d = (√2 − 1)·r). Also printed: iterations, the smallest interior η seen (the grain interior
must stay at 1), and the mean achieved radius drop per iteration over the target.

    python benchmarks/square_erosion.py [--tilt 0.5 96] [--extraction track contour]
                                        [--vertices 80] [--nodes-per-width 8]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time

import numpy as np
from matplotlib.path import Path
from scipy.spatial.distance import directed_hausdorff

from pfdem.config import PhaseFieldParams
from pfdem.coupling import acid
from pfdem.geometry import polygon

SIDE = 420e-6  # m
ANGLE = 0.3  # rad
LEFT = 0.4  # fraction of the area at which the run stops
SIZE_STEP = 0.005  # of the initial equivalent radius per iteration (paper)


def _dense(outline: np.ndarray, n: int = 4000) -> np.ndarray:
    return polygon.resample(outline, n)


def erode(tilt_fraction: float, extraction: str, vertices: int, params: PhaseFieldParams):
    shape = polygon.square(SIDE, vertices, angle=ANGLE)[None]
    a0 = float(polygon.area(shape)[0])
    depth = SIZE_STEP * np.sqrt(a0 / np.pi)
    ctx = acid.patch(float(np.linalg.norm(shape, axis=-1).max()), params)
    control = acid.Control(acid.tilt(params, tilt_fraction), depth, extraction=extraction)
    centre, iterations, interior, ratios = np.zeros(2), 0, 1.0, []
    started = time.perf_counter()
    while polygon.area(shape)[0] > LEFT * a0:
        before = np.sqrt(polygon.area(shape)[0] / np.pi)
        d = acid.dissolve(shape, ctx, params, control)
        if d.gone[0]:
            raise RuntimeError("the square vanished")
        shape, centre = d.shape, centre + d.shift[0]
        achieved = before - np.sqrt(d.area[0] / np.pi)
        ratios.append(achieved / depth)
        control = control.corrected(achieved)
        interior = min(interior, d.interior)
        iterations += 1
    seconds = time.perf_counter() - started
    outline = shape[0] + centre
    side = np.sqrt(float(polygon.area(outline)))
    ideal = polygon.square(side, 4, angle=ANGLE)
    a, b = _dense(outline), _dense(ideal)
    hausdorff = max(directed_hausdorff(a, b)[0], directed_hausdorff(b, a)[0])
    # distance from each ideal corner to the outline along the diagonal towards the centre
    corner = []
    for c in ideal:
        u = -c / np.linalg.norm(c)
        s = np.linspace(0.0, 0.5 * side, 4001)
        ray = c + s[:, None] * u
        corner.append(s[np.argmax(Path(outline).contains_points(ray))])
    radius = np.mean(corner) / (np.sqrt(2.0) - 1.0)
    return {
        "hausdorff_over_side": hausdorff / side,
        "corner_radius_over_half_side": radius / (0.5 * side),
        "iterations": iterations,
        "interior_min_eta": interior,
        "rate_ratio": float(np.mean(ratios)),
        "seconds": seconds,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tilt", type=float, nargs="+", default=[96.0, 0.5])
    parser.add_argument("--extraction", nargs="+", default=["track", "contour"])
    parser.add_argument("--vertices", type=int, nargs="+", default=[80])
    parser.add_argument("--nodes-per-width", type=float, default=PhaseFieldParams().nodes_per_width)
    args = parser.parse_args()
    params = dataclasses.replace(PhaseFieldParams(), nodes_per_width=args.nodes_per_width)
    for extraction in args.extraction:
        for tilt in args.tilt:
            for vertices in args.vertices:
                found = erode(tilt, extraction, vertices, params)
                tag = f"square_erosion.{extraction}.tilt{tilt:g}.v{vertices}"
                units = {"iterations": "1", "seconds": "s"}
                for key, value in found.items():
                    print(
                        json.dumps(
                            {"name": f"{tag}.{key}", "value": value, "unit": units.get(key, "1")}
                        ),
                        flush=True,
                    )


if __name__ == "__main__":
    main()
