"""A run file as a ParaView time series: one ``.pvd`` collection of ``.vtu`` files.

:func:`export` writes, for each snapshot s of a run file ``RUN.nc``, into a folder:

=========================  ==================================================================
file                       content
=========================  ==================================================================
``RUN_grains_s.vtu``       one polygon cell per grain present (world-frame outline, z = 0);
                           cell data ``id`` (original grain number), ``kind`` (0
                           undissolvable, 1 dissolvable), ``velocity`` m/s, ``spin`` rad/s,
                           ``radius`` m, as the run file holds them
``RUN_contacts_s.vtu``     one line cell per contact, from the centroid of grain i to the
                           centroid of grain j, or to the contact point on a wall; cell data
                           ``normal_force`` N, ``tangential_force`` N, ``kind`` (0
                           undissolvable–undissolvable, 1 undissolvable–dissolvable, 2
                           dissolvable–dissolvable, 3 grain–wall), ``i``, ``j`` (j < 0: wall)
``RUN_walls_s.vtu``        the four walls of the box as lines; cell data ``wall`` (0 left,
                           1 right, 2 bottom, 3 top)
``RUN_fields_s.vtu``       the phase-field lattice as quads (m), point data ``eta_0`` …
                           ``eta_{P-1}`` and ``solute``; only snapshots that store fields
``RUN.pvd``                the collection: each file at its ``timestep``, the snapshot's
                           ``snapshot_time`` in s (its iteration where the case has no time,
                           the DEM-only cases), ``part`` and ``name`` telling the four apart
=========================  ==================================================================

The ``.vtu`` files are written by meshio (binary, zlib; the ``vtk`` extra, ``pip install
"pfdem[vtk]"``, as nothing else needs it); the ``.pvd`` collection, for which meshio has no
writer, by :mod:`xml.etree.ElementTree`.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from pfdem.io.netcdf import inspect_run, snapshot_contacts

if TYPE_CHECKING:
    import meshio

PARTS = ("grains", "contacts", "walls", "fields")
WALL_KIND = 3
"""Contact kind of a grain–wall contact (grain–grain: the sum of the two grain kinds)."""


def _xyz(xy: np.ndarray) -> np.ndarray:
    """Points (n, 2) m as (n, 3) with z = 0."""
    return np.column_stack([xy, np.zeros(len(xy))])


def _meshio():
    """The meshio module, or a one-line ValueError naming the extra that installs it."""
    try:
        import meshio
    except ImportError:
        raise ValueError('the VTK export needs meshio: pip install "pfdem[vtk]"') from None
    return meshio


def _mesh(points: np.ndarray, kind: str, cells: np.ndarray, data: dict) -> meshio.Mesh:
    return _meshio().Mesh(
        _xyz(points), [(kind, cells)], cell_data={k: [np.asarray(v)] for k, v in data.items()}
    )


def grains_mesh(run: xr.Dataset, s: int) -> meshio.Mesh:
    """The outlines of snapshot ``s`` as polygons (grains absent from it, NaN, are left out)."""
    vertices = run["vertices"][s].values.astype(float)  # (G, V, 2) m
    present = np.isfinite(vertices).all(axis=(1, 2))
    ids = np.flatnonzero(present)
    n, nv = len(ids), vertices.shape[1]
    data = {"id": ids, "kind": run["kind"].values[ids]}
    if "velocity" in run:
        data["velocity"] = _xyz(run["velocity"][s].values[ids])
    if "spin" in run:
        data["spin"] = run["spin"][s].values[ids]
    if "radius" in run:
        data["radius"] = run["radius"][s].values[ids]
    cells = np.arange(n * nv).reshape(n, nv)
    return _mesh(vertices[ids].reshape(-1, 2), "polygon", cells, data)


def contacts_mesh(run: xr.Dataset, s: int) -> meshio.Mesh | None:
    """The contacts of snapshot ``s`` as lines between the grains' centroids (to the contact
    point for a wall); None if the run stores no contacts."""
    if "contact_count" not in run or "position" not in run:
        return None
    c = snapshot_contacts(run, s)
    i, j = c["contact_i"].values, c["contact_j"].values
    position = run["position"][s].values  # (G, 2) m
    wall = j < 0
    end = np.where(wall[:, None], c["contact_point"].values, position[np.maximum(j, 0)])
    kind = run["kind"].values
    data = {
        "normal_force": c["contact_fn"].values,
        "kind": np.where(wall, WALL_KIND, kind[i] + kind[np.maximum(j, 0)]),
        "i": i,
        "j": j,
    }
    if "contact_ft" in c:
        data["tangential_force"] = c["contact_ft"].values
    points = np.stack([position[i], end], axis=1).reshape(-1, 2)
    return _mesh(points, "line", np.arange(2 * len(i)).reshape(-1, 2), data)


def walls_mesh(run: xr.Dataset, s: int) -> meshio.Mesh | None:
    """The box of snapshot ``s`` (x_min, x_max, y_min, y_max) m as four lines."""
    if "walls" not in run:
        return None
    x0, x1, y0, y1 = run["walls"][s].values
    points = np.array([[x0, y0], [x0, y1], [x1, y0], [x1, y1]])
    cells = np.array([[0, 1], [2, 3], [0, 2], [1, 3]])  # left, right, bottom, top
    return _mesh(points, "line", cells, {"wall": np.arange(4)})


def fields_mesh(run: xr.Dataset, s: int) -> meshio.Mesh | None:
    """The fields of snapshot ``s`` on the lattice as quads, point data eta_j and solute;
    None if the snapshot stores no fields."""
    if "eta" not in run or not np.isfinite(run["eta"][s, 0]).any():
        return None
    xs, ys = run["x"].values, run["y"].values
    nx, ny = len(xs), len(ys)
    gx, gy = np.meshgrid(xs, ys)  # node k = iy·nx + ix, the images' order
    k = (np.arange(ny - 1)[:, None] * nx + np.arange(nx - 1)[None, :]).ravel()
    quads = np.column_stack([k, k + 1, k + 1 + nx, k + nx])
    eta = run["eta"][s].values
    data = {
        f"eta_{p}": eta[p].astype(float).ravel()
        for p in range(len(eta))
        if np.isfinite(eta[p]).all()
    }
    if "solute" in run:
        data["solute"] = run["solute"][s].values.astype(float).ravel()
    return _meshio().Mesh(
        _xyz(np.column_stack([gx.ravel(), gy.ravel()])), [("quad", quads)], point_data=data
    )


def snapshot_times(run: xr.Dataset) -> np.ndarray:
    """The time of each snapshot: ``snapshot_time`` s, or the iteration if the run has none."""
    if "snapshot_time" in run.variables:
        return run["snapshot_time"].values.astype(float)
    return run["snapshot_iteration"].values.astype(float)


MESHES = {
    "grains": grains_mesh,
    "contacts": contacts_mesh,
    "walls": walls_mesh,
    "fields": fields_mesh,
}


def export(run_path: str | Path, folder: str | Path) -> Path:
    """Write the ParaView series of ``run_path`` into ``folder`` (created); returns the
    ``.pvd`` file. ValueError in one line for a file that is not a run file or has no
    snapshot."""
    run_path, folder = Path(run_path), Path(folder)
    meshio = _meshio()
    stem = run_path.stem
    with inspect_run(run_path) as run:
        if run.sizes.get("snapshot", 0) == 0 or "vertices" not in run:
            raise ValueError(f"{run_path} holds no snapshot of grain outlines to export")
        folder.mkdir(parents=True, exist_ok=True)
        collection = ET.Element(
            "VTKFile", type="Collection", version="0.1", byte_order="LittleEndian"
        )
        datasets = ET.SubElement(collection, "Collection")
        for s, t in enumerate(snapshot_times(run)):
            for part, name in enumerate(PARTS):
                mesh = MESHES[name](run, s)
                if mesh is None:
                    continue
                file = f"{stem}_{name}_{s:05d}.vtu"
                meshio.write(
                    folder / file, mesh, file_format="vtu", binary=True, compression="zlib"
                )
                ET.SubElement(
                    datasets,
                    "DataSet",
                    timestep=repr(float(t)),
                    group="",
                    part=str(part),
                    name=name,
                    file=file,
                )
    pvd = folder / f"{stem}.pvd"
    ET.indent(collection)
    ET.ElementTree(collection).write(pvd, xml_declaration=True, encoding="utf-8")
    return pvd
