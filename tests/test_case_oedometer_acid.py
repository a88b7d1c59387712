"""The acid oedometer case: book-keeping, records, resume, bad input."""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest
from conftest import assert_same_records, kill_and_resume, pfdem

from pfdem import resolution
from pfdem.cases import oedometer_acid
from pfdem.geometry import polygon
from pfdem.io import schema
from pfdem.state import DISSOLVABLE

SMALL = [
    "case_params.sample.grains=24",
    "case_params.size_step=0.03",
    "run.max_iterations=3",
    "dem.max_steps=6000",
]


@pytest.fixture(scope="module")
def config():
    return resolution.resolve("oedometer_acid", "quick", SMALL)


@pytest.fixture(scope="module")
def states(config):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # small samples may hit the step cap
        first = oedometer_acid.build(config)
        second = oedometer_acid.step(first, config)
    return first, second


def test_undissolvable_outlines_are_untouched(states):
    """Undissolvable grains keep their body-frame outline, mass and inertia bit for bit."""
    a, b = states
    und_a = a.grains.kind != DISSOLVABLE
    und_b = b.grains.kind != DISSOLVABLE
    np.testing.assert_array_equal(a.grains.ident[und_a], b.grains.ident[und_b])
    for name in ("shape", "mass", "inertia", "radius"):
        np.testing.assert_array_equal(
            getattr(a.grains, name)[und_a], getattr(b.grains, name)[und_b], err_msg=name
        )


def test_dissolvable_grains_lose_the_target_size_and_keep_their_density(states, config):
    a, b = states
    diss_a, diss_b = a.grains.kind == DISSOLVABLE, b.grains.kind == DISSOLVABLE
    r_a = np.sqrt(polygon.area(a.grains.shape[diss_a]) / np.pi)
    r_b = np.sqrt(polygon.area(b.grains.shape[diss_b]) / np.pi)
    depth = config.case_params.size_step * r_a.mean()
    assert np.mean(r_a - r_b) == pytest.approx(depth, rel=0.10)
    np.testing.assert_allclose(
        b.grains.mass[diss_b], b.grains.density[diss_b] * polygon.area(b.grains.shape[diss_b])
    )


def test_recorded_dissolved_area_is_the_sum_of_the_area_losses(states):
    a, b = states
    rec = oedometer_acid.record(b)
    diss_ids = a.dissolvable_ids
    now = np.zeros(len(a.initial_area))
    now[b.grains.ident] = polygon.area(b.grains.shape)
    assert rec["dissolved_area"] == pytest.approx(
        float((a.initial_area - now)[diss_ids].sum()), rel=1e-12
    )
    assert rec["dissolved_fraction"] == pytest.approx(
        rec["dissolved_area"] / a.initial_area[diss_ids].sum(), rel=1e-12
    )
    # the rate control's first interval lands on the schedule (measured 0.41 % short)
    assert rec["dissolved_fraction"] == pytest.approx(rec["scheduled_fraction"], rel=0.01)


def test_the_control_removes_no_area_and_follows_the_schedule(states, config):
    """dissolve: false: every outline, mass and position of the build is kept through the
    iteration (only the relaxation moves grains), f_d stays 0, and f_s is the schedule
    1 − Σ(R_eq,0 − n·size_step·R̄_d,0)²/Σ R_eq,0², as in the dissolution run."""
    built, dissolved = states
    control = dataclasses.replace(
        config, case_params=dataclasses.replace(config.case_params, dissolve=False)
    )
    state = oedometer_acid.step(built, control)
    assert np.array_equal(state.grains.shape, built.grains.shape)
    assert np.array_equal(state.grains.mass, built.grains.mass)
    assert state.grains.count == built.grains.count
    rec = oedometer_acid.record(state)
    assert rec["dissolved_fraction"] == 0.0 and rec["dissolved_area"] == 0.0
    d = built.grains.kind == DISSOLVABLE
    r0 = np.sqrt(polygon.area(built.grains.shape[d]) / np.pi)
    r1 = r0 - 0.03 * r0.mean()
    expected = 1 - (r1**2).sum() / (r0**2).sum()
    assert rec["scheduled_fraction"] == pytest.approx(expected, rel=1e-12)
    assert oedometer_acid.record(dissolved)["scheduled_fraction"] == rec["scheduled_fraction"]
    assert oedometer_acid.progress(state, control) == pytest.approx(expected / 0.4, rel=1e-12)


def test_quick_run_writes_every_variable_with_units_and_resumes_identically(tmp_path):
    path = tmp_path / "acid.yaml"
    args = ["defaults", "oedometer_acid", "--profile", "quick"]
    for s in SMALL:
        args += ["--set", s]
    path.write_text(pfdem(*args).stdout)
    whole, resumed = kill_and_resume(path, "pfdem.cases.oedometer_acid", 1, tmp_path)
    assert_same_records(whole, resumed)
    expected = {
        "dissolved_fraction",
        "dissolved_fraction_total",
        "k0",
        "sigma_I",
        "sigma_II",
        "box_height",
        "vertical_strain",
        "compacity",
        "compacity_net",
        "contacts_uu",
        "contacts_ud",
        "contacts_dd",
        "coordination",
        "dissolvable_left",
        "size_reduction",
        "dem_steps",
        "converged",
        "wall_time_dem",
        "wall_time_pf",
        "wall_time_coupling",
        "vertices",
        "contact_fn",
        "contact_i",
        "contact_j",
    }
    assert expected <= set(whole.data_vars)
    assert whole.sizes["iteration"] == 4
    for name in whole.data_vars:
        assert whole[name].attrs["units"] == schema.VARIABLES[name].units


@pytest.mark.parametrize(
    "assignment, message",
    [
        (
            "case_params.sample.dissolvable_fraction=1.5",
            "case_params.sample.dissolvable_fraction = 1.5 is out of range",
        ),
        (
            "case_params.sample.dissolvable_shape=triangle",
            "case_params.sample.dissolvable_shape: 'triangle' is not allowed; choose one of disk, square",
        ),
    ],
)
def test_bad_config_fails_in_one_line(assignment, message):
    done = pfdem("defaults", "oedometer_acid", "--set", assignment, check=False)
    assert done.returncode == 2
    assert message in done.stderr and len(done.stderr.strip().splitlines()) == 1
