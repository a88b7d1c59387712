"""The Python API: configs, runs and samples from a script, as a notebook would use them."""

from __future__ import annotations

import pytest

import pfdem

SMALL = {
    "case_params.sample.grains": 12,
    "case_params.radius_step": 0.05,
    "case_params.target_dissolved": 0.3,
}
"""A disk-dissolution run of a few seconds."""


def test_a_case_runs_from_python_into_a_run_file_it_opens(tmp_path):
    config = pfdem.defaults("disk_dissolution", "quick", SMALL)
    run = pfdem.run(config, tmp_path / "disks.nc")
    assert run.sizes["iteration"] > 1 and run.attrs["case"] == "disk_dissolution"
    assert pfdem.load_config(run.attrs["config"]) == config
    case = pfdem.case("disk_dissolution")
    state = case.build(config)
    assert case.record(state)["k0"] == float(run["k0"][0])  # the same build, bit for bit


def test_a_run_stopped_after_its_first_checkpoint_resumes_from_python(tmp_path):
    """pfdem.resume continues a run file that holds only its build and first checkpoint
    (as a kill leaves it) to the same records as a run from start to end, bit for bit."""
    from pfdem import driver

    config = pfdem.defaults("disk_dissolution", "quick", SMALL)
    whole = pfdem.run(config, tmp_path / "whole.nc")
    case = pfdem.case("disk_dissolution")
    driver.start(case, config, case.build(config), tmp_path / "cut.nc", {})
    resumed = pfdem.resume(tmp_path / "cut.nc")
    assert resumed.sizes["iteration"] == whole.sizes["iteration"] > 2
    for name in ("k0", "dissolved_fraction", "dem_steps"):
        assert resumed[name].values.tolist() == whole[name].values.tolist(), name


def test_a_sample_is_the_one_its_case_builds(tmp_path):
    config = pfdem.defaults("oedometer_acid", "quick", {"case_params.sample.grains": 20})
    made = pfdem.sample(config)
    assert made.converged and made.grains.count == 20 and made.square.any()
    stage = pfdem.relax(made.packing, config.material, config.dem)
    case = pfdem.case(
        "oedometer_acid"
    )  # its build is this sample relaxed: the same k0, bit for bit
    k0 = case.record(case.build(config))["k0"]
    assert pfdem.measure(stage.grains, stage.walls, stage.contacts).k0 == k0
    with pytest.raises(pfdem.ConfigError, match="builds no oedometer sample"):
        pfdem.sample(pfdem.defaults("pressure_solution_two_grains"))


def test_the_public_names_are_those_of_the_api():
    import pfdem.api

    assert sorted(pfdem.__all__) == sorted(pfdem.api.__all__)
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        _ = pfdem.nope
