"""ParaView export: the .pvd series read back with meshio against the run file."""

from __future__ import annotations

import sys
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest
from conftest import pfdem

from pfdem.io import netcdf, vtk


def _collection(pvd):
    """{(part name, timestep): file} of a .pvd file."""
    root = ET.parse(pvd).getroot()
    return {(d.get("name"), float(d.get("timestep"))): d.get("file") for d in root.iter("DataSet")}


@pytest.fixture
def written(tmp_path):
    """A run file of three grains (grain 1 removed in snapshot 1), two contacts, a box and
    fields in snapshot 0 only."""
    path = netcdf.create(
        tmp_path / "r.nc",
        case="disk_dissolution",
        config_yaml="case: disk_dissolution\n",
        seed=0,
        static={"kind": np.array([0, 1, 1]), "initial_radius": np.full(3, 1e-4)},
    )
    rng = np.random.default_rng(3)
    square = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * 1e-4
    position = rng.random((3, 2)) * 1e-3
    xs, ys = np.linspace(0, 1e-3, 5), np.linspace(0, 2e-3, 4)
    eta = rng.random((2, 4, 5))
    for s, ids in enumerate([np.arange(3), np.array([0, 2])]):
        values = {
            "grain_id": ids,
            "snapshot_iteration": 3 * s,
            "snapshot_time": 1.5 * s,
            "position": position[ids],
            "vertices": position[ids, None, :] + square,
            "velocity": rng.random((len(ids), 2)),
            "spin": rng.random(len(ids)),
            "walls": np.array([0.0, 1e-3, 0.0, 2e-3]),
            "contact_i": np.array([0, 0]),
            "contact_j": np.array([ids[1], -4]),
            "contact_point": rng.random((2, 2)),
            "contact_normal": np.ones((2, 2)),
            "contact_fn": np.array([1.0 + s, 2.0]),
            "contact_ft": np.array([0.5, -0.25]),
        }
        if s == 0:
            values |= {"x": xs, "y": ys, "eta": eta, "solute": eta[0] / 10}
        netcdf.write_snapshot(path, s, values)
    return path, tmp_path / "vtk", dict(position=position, eta=eta, xs=xs, ys=ys)


def test_series_holds_the_run_file_values(written):
    path, folder, made = written
    pvd = vtk.export(path, folder)
    run = netcdf.open_run(path)
    files = _collection(pvd)
    assert sorted({t for _, t in files}) == [0.0, 1.5]
    assert ("fields", 0.0) in files and ("fields", 1.5) not in files
    for s, t in enumerate([0.0, 1.5]):
        grains = meshio.read(folder / files["grains", t])
        ids = grains.cell_data["id"][0]
        np.testing.assert_array_equal(ids, [0, 1, 2] if s == 0 else [0, 2])
        np.testing.assert_array_equal(grains.cell_data["kind"][0], run["kind"].values[ids])
        np.testing.assert_allclose(
            grains.cell_data["velocity"][0][:, :2], run["velocity"][s].values[ids]
        )
        np.testing.assert_allclose(grains.cell_data["spin"][0], run["spin"][s].values[ids])
        polygons = grains.points[grains.cells[0].data][..., :2]
        np.testing.assert_allclose(polygons, run["vertices"][s].values[ids], rtol=1e-6)
        contacts = meshio.read(folder / files["contacts", t])
        assert len(contacts.cells[0].data) == int(run["contact_count"][s]) == 2
        np.testing.assert_array_equal(contacts.cell_data["normal_force"][0], [1.0 + s, 2.0])
        np.testing.assert_array_equal(contacts.cell_data["tangential_force"][0], [0.5, -0.25])
        kind = run["kind"].values
        assert list(contacts.cell_data["kind"][0]) == [kind[0] + kind[ids[1]], vtk.WALL_KIND]
        ends = contacts.points[contacts.cells[0].data[0], :2]
        np.testing.assert_allclose(ends, made["position"][[0, ids[1]]])
        walls = meshio.read(folder / files["walls", t])
        assert len(walls.cells[0].data) == 4
    fields = meshio.read(folder / files["fields", 0.0])
    assert len(fields.points) == 20 and len(fields.cells[0].data) == 12
    np.testing.assert_allclose(fields.point_data["eta_1"], made["eta"][1].ravel(), rtol=1e-6)
    np.testing.assert_allclose(fields.points[7, :2], [made["xs"][2], made["ys"][1]])


def test_cli_exports_a_run_and_refuses_other_files(tmp_path, tiny_config):
    config = tiny_config
    run = tmp_path / "r.nc"
    pfdem("run", str(config), "-o", str(run), "-q")
    pfdem("export", str(run), "--vtk", str(tmp_path / "vtk"))
    ds = netcdf.open_run(run)
    files = _collection(tmp_path / "vtk" / "r.pvd")
    times = ds["snapshot_iteration"].values.astype(float)  # DEM only: no phase-field time
    assert sorted({t for _, t in files}) == list(times)
    for s, t in enumerate(times):
        grains = meshio.read(tmp_path / "vtk" / files["grains", t])
        assert len(grains.cells[0].data) == int(np.isfinite(ds["vertices"][s, :, 0, 0]).sum())
        contacts = meshio.read(tmp_path / "vtk" / files["contacts", t])
        assert len(contacts.cells[0].data) == int(ds["contact_count"][s])
    done = pfdem("export", str(config), "--vtk", str(tmp_path / "x"), check=False)
    assert done.returncode == 2 and done.stderr.count("\n") == 1
    assert "is not a netCDF file" in done.stderr


def test_export_without_meshio_names_the_extra(written, monkeypatch):
    path, folder, _ = written
    monkeypatch.setitem(sys.modules, "meshio", None)  # as if not installed
    with pytest.raises(ValueError, match=r'needs meshio: pip install "pfdem\[vtk\]"'):
        vtk.export(path, folder)
    assert not folder.exists()
