"""Sample files: given grains (disks or outlines) loaded instead of drawn ones."""

from __future__ import annotations

import re

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from conftest import pfdem

from pfdem import resolution
from pfdem.cases import disk_dissolution, oedometer_acid
from pfdem.config import ConfigError, DEMParams, MaterialParams, SampleParams
from pfdem.dem import sample
from pfdem.dem.walls import box
from pfdem.geometry import polygon
from pfdem.io import samples


@pytest.fixture(scope="module")
def loaded():
    """A 24-disk sample (6 dissolvable) loaded by the generator: the grains a user might
    bring from another code."""
    params = SampleParams(grains=24, dissolvable_fraction=0.2)
    return sample.generate(
        MaterialParams(), DEMParams(), np.random.default_rng(0), params, discretise=False
    )


def _disk_file(made, path):
    g = made.grains
    pd.DataFrame(
        {"x": g.position[:, 0], "y": g.position[:, 1], "radius": g.radius, "kind": g.kind}
    ).to_csv(path, index=False)
    return path


def test_given_disks_are_loaded_in_the_box_of_their_extent(loaded, tmp_path):
    path = _disk_file(loaded, tmp_path / "disks.csv")
    config = resolution.resolve("disk_dissolution", None, [f"case_params.sample.file={path}"])
    state = disk_dissolution.build(config)
    g = loaded.grains
    assert state.grains.count == 24 and state.relaxation.converged
    np.testing.assert_allclose(state.initial_radius, g.radius, rtol=0, atol=0)
    x0, x1, _, _ = box(state.walls)
    assert (x0, x1) == pytest.approx(
        ((g.position[:, 0] - g.radius).min(), (g.position[:, 0] + g.radius).max()), rel=1e-12
    )
    assert 0.2 < disk_dissolution.record(state)["k0"] < 1.5


def test_given_outlines_keep_their_kinds_and_run_the_acid_case(loaded, tmp_path):
    """80-gons written one row per vertex, 6 of them dissolvable: the acid case builds on
    them and dissolves only those."""
    g = loaded.grains
    angle = np.linspace(0, 2 * np.pi, 80, endpoint=False)
    rows = [
        {
            "grain": k,
            "x": g.position[k, 0] + 0.98 * g.radius[k] * np.cos(a),
            "y": g.position[k, 1] + 0.98 * g.radius[k] * np.sin(a),
            "kind": int(g.kind[k]),
        }
        for k in range(g.count)
        for a in angle
    ]
    path = tmp_path / "outlines.csv"
    pd.DataFrame(rows).to_csv(path, index=False)
    config = resolution.resolve("oedometer_acid", "quick", [f"case_params.sample.file={path}"])
    state = oedometer_acid.build(config)
    assert state.grains.count == 24 and len(state.dissolvable_ids) == int((g.kind == 1).sum())
    after = oedometer_acid.step(state, config)
    lost = state.initial_area[after.grains.ident] - polygon.area(after.grains.shape)
    assert np.array_equal(after.grains.ident[lost != 0.0], state.dissolvable_ids)
    assert np.all(lost[lost != 0.0] > 0.0)  # only the given dissolvable grains shrank


@pytest.mark.parametrize(
    "text, expected",
    [
        ("a,b\n1,2\n", "needs the columns x, y, radius, kind (disks) or grain, x, y, kind"),
        ("x,y,radius,kind\n0,0,1e-4,salt\n", "unknown kind 'salt'"),
        ("x,y,radius,kind\n0,0,-1e-4,0\n", "row 2: radius <= 0"),
        ("x,y,radius,kind\n0,zero,1e-4,0\n", "sample file"),
        (
            "grain,x,y,kind\n0,0,0,0\n0,1,0,0\n0,0,1,0\n1,0,0,1\n1,1,0,1\n",
            "every grain needs the same number of vertices",
        ),
        ("grain,x,y,kind\n0,0,0,0\n0,0,1,0\n0,1,0,0\n", "grain 0 is not counter-clockwise"),
    ],
)
def test_a_bad_sample_file_is_one_line_naming_it(text, expected, tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(ConfigError, match=re.escape(expected)):
        samples.read(path)
    with pytest.raises(ConfigError, match="no sample file"):
        samples.read(tmp_path / "missing.csv")


def test_the_run_file_names_the_sample_file_by_its_digest(loaded, tmp_path):
    path = _disk_file(loaded, tmp_path / "disks.csv")
    config = tmp_path / "run.yaml"
    config.write_text(
        pfdem(
            "defaults",
            "disk_dissolution",
            "--set",
            f"case_params.sample.file={path}",
            "--set",
            "run.max_iterations=1",
        ).stdout
    )
    pfdem("run", str(config), "-o", str(tmp_path / "run.nc"), "-q")
    attrs = xr.open_dataset(tmp_path / "run.nc").attrs
    assert attrs["case_params_sample_file_sha256"] == samples.digest(path)
    assert attrs["case_params_sample_file"] == str(path)


def test_a_relative_sample_file_is_read_from_the_config_folder(loaded, tmp_path, monkeypatch):
    """A config beside its 24-disk CSV, naming it relatively, run from another directory: the
    run reads it, its stored config names it by its absolute path (so that resume finds it
    from anywhere), and it records 24 grains, the config's 60 marked unused."""
    folder = tmp_path / "study"
    folder.mkdir()
    _disk_file(loaded, folder / "disks.csv")
    config = folder / "run.yaml"
    config.write_text(
        pfdem(
            "defaults",
            "disk_dissolution",
            "--set",
            "case_params.sample.file=disks.csv",
            "--set",
            "case_params.sample.grains=60",
            "--set",
            "run.max_iterations=1",
        ).stdout
    )
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    pfdem("run", str(config), "-o", "run.nc", "-q")
    with xr.open_dataset(elsewhere / "run.nc") as run:
        attrs, about = run.attrs, run["parameters"].attrs
        assert run.sizes["grain"] == 24
    assert attrs["case_params_sample_file"] == str(folder / "disks.csv")
    assert f"file: {folder / 'disks.csv'}" in attrs["config"]
    assert attrs["case_params_sample_grains"] == 24
    assert about["case_params_sample_grains_long_name"] == (
        "number of grains, of the sample file (the config's 60 unused)"
    )
    with pytest.raises(ConfigError, match="^no sample file disks.csv$"):  # Python: from the cwd
        disk_dissolution.build(
            resolution.resolve("disk_dissolution", None, ["case_params.sample.file=disks.csv"])
        )
