"""CF conventions of run files and gathered files; several runs opened as one dataset."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import TINY, pfdem

from analysis.gather import gather
from pfdem import cli, resolution
from pfdem.io import netcdf
from pfdem.version import provenance

COLUMNS = {
    "seed": "run.seed",
    "grains": "case_params.sample.grains",
    "preparation": "case_params.sample.preparation",
    "dissolve": "case_params.dissolve",
}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Three tiny disk_dissolution runs (seeds 0, 1, 2) and their gathered file."""
    folder = tmp_path_factory.mktemp("runs")
    paths = []
    for seed in range(3):
        config = folder / f"c{seed}.yaml"
        text = cli.cfg.dumps(
            resolution.resolve("disk_dissolution", None, [*TINY, f"run.seed={seed}"])
        )
        config.write_text(text)
        paths.append(folder / f"r{seed}.nc")
        assert cli.main(["run", str(config), "-o", str(paths[-1]), "-q"]) == 0
    sheet = {
        "seed": [0, 1, 2],
        "grains": [12] * 3,
        "preparation": ["frictionless"] * 3,
        "dissolve": [True] * 3,
    }  # a number, a text and a switch column
    gathered = gather(paths, sheet, COLUMNS)
    gathered.to_netcdf(folder / "gathered.nc")
    return paths, folder / "gathered.nc"


@pytest.fixture(scope="module")
def fields_run(tmp_path_factory):
    """A one-iteration two-grain pressure-solution run: fields in its snapshots."""
    folder = tmp_path_factory.mktemp("fields")
    config = folder / "c.yaml"
    config.write_text(
        pfdem(
            "defaults",
            "pressure_solution_two_grains",
            "--profile",
            "quick",
            "--set",
            "run.max_iterations=1",
        ).stdout
    )
    pfdem("run", str(config), "-o", str(folder / "r.nc"), "-q")
    return folder / "r.nc"


CF_TABLES = Path(__file__).parent / "data" / "cf"
"""Empty CF standard-name, area-type and region tables, so that the checker needs no network:
pfdem's files use no standard_name, area type or region name."""


def test_cf_checker_finds_no_error_warning_or_information(runs, fields_run):
    try:
        from cfchecker import cfchecks
    except (ImportError, OSError):  # not installed, or without its UDUNITS-2 library
        pytest.skip("cfchecker is not installed")
    names, areas, regions = (
        CF_TABLES / f"standard_{t}_table.xml" for t in ("name", "area", "region")
    )
    paths, gathered = runs
    for path in (paths[0], fields_run, gathered):
        checker = cfchecks.CFChecker(
            cfStandardNamesXML=str(names),
            cfAreaTypesXML=str(areas),
            cfRegionNamesXML=str(regions),
            silent=True,
        )
        checker.checker(str(path))
        counts = checker.get_total_counts()
        assert counts["FATAL"] == counts["ERROR"] == counts["WARN"] == counts["INFO"] == 0, (
            path,
            counts,
        )


def test_run_file_is_cf_tidy_and_carries_its_parameters(runs):
    run = netcdf.open_run(runs[0][1])
    for name in ("Conventions", "title", "history", "source", "references"):
        assert run.attrs[name], name
    assert "10.1016/j.cma.2024.116900" in run.attrs["references"]
    assert "featureType" not in run.attrs and "sample_dimension" not in run["contact_count"].attrs
    np.testing.assert_array_equal(
        np.cumsum(run["contact_count"].values)[:-1], run["contact_start"].values[1:]
    )
    assert run["kind"].attrs["flag_meanings"] == "undissolvable dissolvable"
    assert list(run["converged"].attrs["flag_values"]) == [0, 1]
    assert run.attrs["run_seed"] == 1 and run.attrs["case_params_sample_grains"] == 12
    grains = netcdf.parameter(run, "case_params_sample_grains")
    assert grains.values == 12 and grains.attrs["units"] == "1"
    resolved = resolution.resolve("disk_dissolution", None, [*TINY, "run.seed=0"])
    assert netcdf.parameter(run, "dem_friction_grain_grain").values == (
        resolved.dem.friction_grain_grain
    )
    assert "units" not in netcdf.parameter(run, "case_params_sample_preparation").attrs
    assert "snapshot_iteration" in run["vertices"].coords
    units = [v for k, v in run["parameters"].attrs.items() if k.endswith("_units")]
    units += [da.attrs["units"] for da in run.variables.values() if "units" in da.attrs]
    assert "kg/m3" in units and not [u for u in units if "^" in u]  # one spelling: UDUNITS'


def test_gathered_file_is_cf_tidy(runs):
    import xarray as xr

    ds = xr.load_dataset(runs[1])
    assert ds.attrs["Conventions"] == netcdf.CONVENTIONS and ds.attrs["references"]
    assert "3 run files gathered" in ds.attrs["history"]
    (platform,) = ds.attrs["platforms"].split("\n")  # three runs of this machine: one line
    assert f"cpu {provenance()['cpu']}" in platform and "unrecorded" not in platform
    assert ds["seed"].attrs["units"] == "1" and "(run.seed)" in ds["seed"].attrs["long_name"]
    assert ds["grains"].attrs["long_name"].endswith("(case_params.sample.grains)")
    for text in ("path", "preparation"):  # character arrays, not vlen strings
        assert ds[text].encoding["dtype"] == np.dtype("S1")
    assert ds["dissolve"].dtype == bool and ds["dissolve"].attrs["units"] == "1"
    assert ds["run"].attrs["long_name"] and ds["iteration"].attrs["units"] == "1"


def test_open_mfdataset_over_three_runs(runs):
    pytest.importorskip("dask")
    paths, _ = runs
    with netcdf.open_runs(paths) as ds:
        assert ds.sizes["run"] == 3
        np.testing.assert_array_equal(ds["run_seed"].values, [0, 1, 2])
        assert ds["run_seed"].attrs["units"] == "1"
        assert int(ds["case_params_sample_grains"]) == 12  # shared by the runs: a scalar coordinate
        for k, path in enumerate(paths):
            one = netcdf.open_run(path)
            n, s = one.sizes["iteration"], one.sizes["snapshot"]
            np.testing.assert_array_equal(ds["k0"][k, :n].values, one["k0"].values)
            assert np.isnan(ds["k0"][k, n:].values).all()
            np.testing.assert_array_equal(
                ds["contact_count"][k, :s].values, one["contact_count"].values
            )
            c = one.sizes["contact"]
            np.testing.assert_array_equal(ds["contact_fn"][k, :c].values, one["contact_fn"])


def test_runs_of_two_cases_are_one_line_naming_them(runs, fields_run):
    pytest.importorskip("dask")
    paths, _ = runs
    with pytest.raises(ValueError) as err:
        netcdf.open_runs([paths[0], fields_run])
    assert str(err.value) == (
        f"cannot open runs of different cases as one dataset: {paths[0]} is a run of "
        f"disk_dissolution, {fields_run} of pressure_solution_two_grains"
    )
