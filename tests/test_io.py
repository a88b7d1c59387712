"""Run files and checkpoints: round trips, attributes, and survival of a killed writer."""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from conftest import rewrite_member

from pfdem.dem import disks
from pfdem.io import checkpoint, netcdf, schema
from pfdem.state import Contacts, Grains
from pfdem.version import provenance


def make_run(path, n_grains=3):
    return netcdf.create(
        path,
        case="disk_dissolution",
        config_yaml="case: disk_dissolution\n",
        seed=7,
        static={"kind": np.array([0, 1, 1][:n_grains]), "initial_radius": np.full(n_grains, 1e-4)},
    )


def test_run_file_round_trip(tmp_path):
    """Written values, units, long names and global attributes come back identical."""
    path = make_run(tmp_path / "r.nc")
    rng = np.random.default_rng(1)
    records = [{"iteration": k, "k0": rng.random(), "converged": k % 2} for k in range(4)]
    for k, rec in enumerate(records):
        netcdf.write_record(path, k, rec)
    vertices = rng.random((2, 3, 5, 2))
    for s in range(2):
        netcdf.write_snapshot(
            path,
            s,
            {
                "grain_id": np.array([0, 2]) if s else np.arange(3),
                "snapshot_iteration": 2 * s,
                "vertices": vertices[s, [0, 2]] if s else vertices[s],
                "contact_i": np.arange(s + 1),
                "contact_j": np.arange(s + 1) + 1,
                "contact_fn": np.full(s + 1, 3.0 + s),
                "contact_point": np.zeros((s + 1, 2)),
                "contact_normal": np.ones((s + 1, 2)),
            },
        )
    run = netcdf.open_run(path)
    assert run.attrs["seed"] == 7 and run.attrs["case"] == "disk_dissolution"
    assert run.attrs["config"] == "case: disk_dissolution\n" and run.attrs["pfdem_version"]
    here = provenance()  # what the numbers depend on beyond the config, recorded
    assert {k: run.attrs[k] for k in here} == here and "numba=" in here["libraries"]
    np.testing.assert_array_equal(run["k0"].values, [r["k0"] for r in records])
    assert run["converged"].dtype.kind == "i"
    np.testing.assert_allclose(run["vertices"][0].values, vertices[0], rtol=1e-7)
    np.testing.assert_allclose(run["vertices"][1, [0, 2]].values, vertices[1, [0, 2]], rtol=1e-7)
    assert np.isnan(run["vertices"][1, 1]).all(), "a removed grain is a gap, not stale data"
    assert list(run["contact_count"].values) == [1, 2]
    np.testing.assert_array_equal(netcdf.snapshot_contacts(run, 1)["contact_fn"].values, [4.0, 4.0])
    for name, da in run.variables.items():
        if name in schema.VARIABLES:
            assert da.attrs["units"] == schema.VARIABLES[name].units
            assert da.attrs["long_name"] == schema.VARIABLES[name].long_name


def test_rewriting_an_index_overwrites(tmp_path):
    """A resumed run that redoes iteration k replaces record k instead of appending."""
    path = make_run(tmp_path / "r.nc")
    for k in range(3):
        netcdf.write_record(path, k, {"k0": float(k)})
    netcdf.write_record(path, 1, {"k0": 10.0})
    assert list(netcdf.open_run(path)["k0"].values) == [0.0, 10.0, 2.0]


def test_unknown_variable_is_refused(tmp_path):
    path = make_run(tmp_path / "r.nc")
    with pytest.raises(KeyError, match="not a run-file variable"):
        netcdf.write_record(path, 0, {"k_zero": 1.0})


def test_records_survive_a_killed_process(tmp_path):
    """Records written before a SIGKILL are readable afterwards."""
    path = tmp_path / "r.nc"
    make_run(path)
    script = textwrap.dedent(f"""
        import os, signal
        from pfdem.io import netcdf
        for k in range(5):
            netcdf.write_record({str(path)!r}, k, {{"k0": k * 0.1}})
        os.kill(os.getpid(), signal.SIGKILL)
        netcdf.write_record({str(path)!r}, 5, {{"k0": 99.0}})
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True)
    assert done.returncode == -9
    np.testing.assert_allclose(netcdf.open_run(path)["k0"].values, [0, 0.1, 0.2, 0.3, 0.4])


@dataclasses.dataclass(frozen=True, slots=True)
class Inner:
    a: np.ndarray
    b: float


@dataclasses.dataclass(frozen=True, slots=True)
class Outer:
    iteration: int
    inner: Inner
    label: str
    flag: bool
    maybe: np.ndarray | None


def test_checkpoint_round_trip_is_exact_and_atomic(tmp_path):
    state = Outer(3, Inner(np.random.default_rng(0).random((4, 2)), 1 / 3), "x", True, None)
    path = tmp_path / "r.ckpt.npz"
    checkpoint.save(path, state, config="case: disk_dissolution\n")
    back, meta = checkpoint.load(path, Outer)
    assert back.iteration == 3 and back.label == "x" and back.flag is True and back.maybe is None
    assert back.inner.b == 1 / 3
    np.testing.assert_array_equal(back.inner.a, state.inner.a)
    assert meta == {"config": "case: disk_dissolution\n"}
    assert os.listdir(tmp_path) == ["r.ckpt.npz"], "no temporary file left behind"


def test_checkpoint_refuses_python_objects(tmp_path):
    state = Outer(0, Inner(np.array([{}], dtype=object), 0.0), "", False, None)
    with pytest.raises(TypeError, match="inner.a"):
        checkpoint.save(tmp_path / "c.npz", state)


def test_checkpoint_reads_only_the_members_its_state_names(tmp_path, monkeypatch):
    """An extra member (400 MB of zeros, < 2 MB on disk) is never decompressed: the members
    read are exactly the state's fields and the metadata; a file that is not an archive is a
    one-line ValueError."""
    import zipfile

    from pfdem.io import checkpoint

    @dataclasses.dataclass(frozen=True)
    class S:
        a: np.ndarray
        n: int

    path = tmp_path / "c.npz"
    checkpoint.save(path, S(np.arange(3.0), 4), config="x")
    with (
        zipfile.ZipFile(path, "a", compression=zipfile.ZIP_DEFLATED) as z,
        z.open("extra.npy", "w", force_zip64=True) as member,
    ):
        np.lib.format.write_array(member, np.zeros(50_000_000))
    assert path.stat().st_size < 2_000_000
    read = []
    getitem = np.lib.npyio.NpzFile.__getitem__
    monkeypatch.setattr(
        np.lib.npyio.NpzFile,
        "__getitem__",
        lambda self, key: read.append(key) or getitem(self, key),
    )
    state, meta = checkpoint.load(path, S)
    assert state.n == 4 and state.a.tolist() == [0.0, 1.0, 2.0] and meta["config"] == "x"
    assert sorted(set(read)) == ["meta.config", "state.a", "state.n"]
    (tmp_path / "x.npz").write_text("not a zip")
    with pytest.raises(ValueError, match="is not a readable checkpoint"):
        checkpoint.load(tmp_path / "x.npz", S)


@dataclasses.dataclass(frozen=True, slots=True)
class Packing:
    iteration: int
    grains: Grains
    contacts: Contacts


def _packing() -> Packing:
    pos = np.stack([np.arange(5) * 3e-3, np.zeros(5)], axis=1)
    grains = disks(pos, np.full(5, 1e-3), 1.0, np.array([0, 1, 0, 1, 0]), n_vertices=8)
    contacts = Contacts(
        np.array([0, 1]),
        np.array([1, -1]),
        np.ones((2, 2)),
        np.zeros((2, 2)),
        np.ones(2),
        np.zeros(2),
        np.ones(2),
    )
    return Packing(3, grains, contacts)


BAD_MEMBERS = [
    (
        "state.grains.position",
        np.zeros((5, 3)),
        "member 'state.grains.position' has shape (5, 3), expected (5, 2) = (G, 2)",
    ),
    (
        "state.grains.position",
        np.zeros(10),
        "member 'state.grains.position' has shape (10,), expected (5, 2) = (G, 2)",
    ),
    (
        "state.grains.mass",
        np.ones(4),
        "member 'state.grains.mass' has shape (4,), expected (5,) = (G,): G = 5 in the other "
        "members of 'state.grains'",
    ),
    (
        "state.contacts.j",
        np.array([1, -1, 2]),
        "member 'state.contacts.j' has shape (3,), expected (2,) = (C,): C = 2 in the other "
        "members of 'state.contacts'",
    ),
    (
        "state.grains.kind",
        np.array([0.0, 1.0, 0.0, 1.0, 0.0]),
        "member 'state.grains.kind' has shape (5,) of float64, expected (G,) of int",
    ),
    (
        "state.grains.position",
        np.array([["a", "b"]] * 5),
        "member 'state.grains.position' has shape (5, 2) of <U1, expected (G, 2) of real",
    ),
    (
        "state.iteration",
        np.array([3, 4]),
        "member 'state.iteration' has shape (2,) of int64, expected one int",
    ),
    ("state.iteration", np.array(3.5), "member 'state.iteration' has shape () of float64"),
]


@pytest.mark.parametrize("key, value, message", BAD_MEMBERS)
def test_checkpoint_member_of_another_shape_or_kind_is_a_one_line_error(
    tmp_path, key, value, message
):
    """Shapes and kinds from the fields' comments ((G, 2) m, (G,) int ...): a member of
    another number of dimensions, another fixed size, another length than the other members
    of its dataclass, or another kind is named with what it has and what was expected."""
    path = tmp_path / "c.npz"
    checkpoint.save(path, _packing(), config="x")
    rewrite_member(path, key, value)
    with pytest.raises(checkpoint.CheckpointError) as err:
        checkpoint.load(path, Packing)
    assert message in str(err.value) and "\n" not in str(err.value)
    assert isinstance(err.value, ValueError)  # what the command line prints in one line


def test_checkpoint_sizes_are_the_states_own(tmp_path):
    """Sizes come from the state, not from a table: 7 vertices a grain and no contacts load."""
    path = tmp_path / "c.npz"
    packing = dataclasses.replace(_packing(), contacts=Contacts.empty())
    checkpoint.save(path, packing, config="x")
    rewrite_member(path, "state.grains.shape", np.zeros((5, 7, 2)))
    back, _ = checkpoint.load(path, Packing)
    assert back.grains.shape.shape == (5, 7, 2) and back.contacts.count == 0
