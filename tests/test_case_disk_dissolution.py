"""The DEM-only disk dissolution case: protocol, dissolution law, resume, run file."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pfdem.cases import disk_dissolution as case
from pfdem.config import Config, RunParams, SampleParams
from pfdem.dem.walls import box
from pfdem.io import checkpoint, schema
from pfdem.state import DISSOLVABLE


@pytest.fixture(scope="module")
def config():
    params = case.Params(sample=SampleParams(grains=60), radius_step=0.05, target_dissolved=0.3)
    return Config(case="disk_dissolution", case_params=params, run=RunParams(seed=3))


@pytest.fixture(scope="module")
def built(config):
    return case.build(config)


def test_records_and_snapshots_use_schema_names(built):
    """Every recorded and snapshot name is a run-file variable."""
    rec = case.record(built)
    assert set(rec) <= set(schema.VARIABLES)
    assert set(case.snapshot(built)) - {"grain_id"} <= set(schema.VARIABLES)
    assert set(case.static(built)) <= set(schema.VARIABLES)
    assert rec["iteration"] == 0 and rec["dissolved_fraction"] == 0.0
    assert rec["converged"] == 1 and rec["dt_ratio"] == pytest.approx(0.125)
    assert (built.grains.kind == DISSOLVABLE).sum() == 9  # 15 % of 60 by number


def test_each_iteration_removes_radius_step_of_the_mean_radius(built, config):
    """R_d(n) = R_d(0) − n·ΔR with ΔR = radius_step·R̄₀; f_d = 1 − ΣR_d²/ΣR_d0²; done at target."""
    state, fractions = built, []
    while not case.done(state, config):
        state = case.step(state, config)
        fractions.append(case.record(state)["dissolved_fraction"])
    n = state.iteration
    d = state.grains.kind == DISSOLVABLE
    dr = 0.05 * built.initial_radius.mean()
    np.testing.assert_allclose(state.grains.radius[d], built.initial_radius[d] - n * dr, rtol=1e-12)
    expected = (
        1 - ((built.initial_radius[d] - n * dr) ** 2).sum() / (built.initial_radius[d] ** 2).sum()
    )
    assert fractions[-1] == pytest.approx(expected, rel=1e-12)
    assert fractions[-1] >= 0.3 > fractions[-2]
    assert np.all(np.diff(fractions) > 0)
    assert np.array_equal(state.grains.radius[~d], built.initial_radius[~d])
    assert case.record(state)["scheduled_fraction"] == pytest.approx(fractions[-1], rel=1e-12)


def test_the_control_runs_the_same_iterations_and_removes_nothing(built, config):
    """dissolve: false: no radius changes, f_d stays 0, and the run stops after as many
    iterations as the dissolution run, when its scheduled fraction reaches the target."""
    control = dataclasses.replace(
        config, case_params=dataclasses.replace(config.case_params, dissolve=False)
    )
    state, scheduled = built, []
    while not case.done(state, control):
        state = case.step(state, control)
        rec = case.record(state)
        assert rec["dissolved_fraction"] == 0.0
        scheduled.append(rec["scheduled_fraction"])
    assert np.array_equal(state.grains.radius, built.initial_radius)
    d = built.grains.kind == DISSOLVABLE
    dr = 0.05 * built.initial_radius.mean()
    r0 = built.initial_radius[d]
    expected = [
        1 - ((r0 - k * dr) ** 2).sum() / (r0**2).sum() for k in range(1, len(scheduled) + 1)
    ]
    np.testing.assert_allclose(scheduled, expected, rtol=1e-12)
    assert scheduled[-1] >= 0.3 > scheduled[-2]  # the dissolution run's stop, same n


def test_every_state_is_an_equilibrium_measured_against_the_built_height(built, config):
    """The oedometer state (:class:`pfdem.cases.oedometer.Equilibrium`): H₀ is the built box
    height and stays; a step moves to the relaxed equilibrium, records its report and its
    strain (H₀ − H)/H₀, and keeps the case's own fields."""
    _, _, y0, y1 = box(built.walls)
    assert built.reference_height == y1 - y0 and built.iteration == 0
    after = case.step(built, config)
    _, _, y0, y1 = box(after.walls)
    rec = case.record(after)
    assert after.iteration == 1 and after.reference_height == built.reference_height
    assert rec["vertical_strain"] == pytest.approx(
        (built.reference_height - (y1 - y0)) / built.reference_height, rel=1e-12
    )
    assert rec["dem_steps"] == after.relaxation.steps > 0 and rec["converged"] == 1
    assert after.initial_radius is built.initial_radius


def test_the_checkpoint_names_the_equilibrium_fields_at_the_top(built, tmp_path):
    """A case state extends the equilibrium without nesting it: its checkpoint members are
    ``state.grains.…``, ``state.reference_height``, ``state.relaxation.…`` as before."""
    path = tmp_path / "ckpt.npz"
    checkpoint.save(path, built)
    with np.load(path) as archive:
        names = set(archive.files)
    assert {
        "state.iteration",
        "state.grains.position",
        "state.reference_height",
        "state.relaxation.steps",
        "state.initial_radius",
        "state.scheduled",
    } <= names


def test_resume_from_checkpoint_is_identical(built, config, tmp_path):
    """A state saved and loaded steps exactly like the original (same record)."""
    path = tmp_path / "ckpt.npz"
    once = case.step(built, config)
    checkpoint.save(path, once)
    loaded, _ = checkpoint.load(path, case.State)
    a, b = case.step(once, config), case.step(loaded, config)
    ra, rb = case.record(a), case.record(b)
    assert ra == rb


def test_run_file_has_a_k0_series(built, config, tmp_path):
    """Driving the case writes a run file whose k0 series is the case's record of each
    iteration, bit for bit (the build and three steps)."""
    from pfdem import driver
    from pfdem.io import netcdf

    short = dataclasses.replace(config, run=RunParams(seed=3, max_iterations=3))
    path = tmp_path / "run.nc"
    driver.start(case, short, built, path, {})
    driver.execute(case, short, built, path, quiet=True)
    k0 = netcdf.open_run(path)["k0"].values
    states = [built]
    for _ in range(3):
        states.append(case.step(states[-1], short))
    assert k0.shape == (4,)
    assert np.array_equal(k0, [case.record(s)["k0"] for s in states])
