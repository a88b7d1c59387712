"""Case pressure_solution_two_grains: creep, exact mass balance, held contact, run files."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from conftest import assert_same_records, iterate, kill_and_resume, pfdem

from pfdem import driver, resolution
from pfdem import phasefield as pf
from pfdem.cases import pressure_solution_two_grains as ps
from pfdem.coupling import pf_to_dem, pressure_solution
from pfdem.geometry.sphericity import INDICES
from pfdem.io import checkpoint, netcdf, schema

CASE = "pressure_solution_two_grains"
LISTED = (
    "time",
    "vertical_strain",
    *(f"sphericity_{k}" for k in INDICES),
    "energy_mechanical_centre",
    "energy_chemical_centre",
    "energy_total_centre",
    "eta_integral",
    "solute_integral",
    "mass_total",
    "dt_pf",
    "contact_area",
)


@pytest.fixture(scope="module")
def short_run():
    """Eight iterations of the quick profile, kept in memory."""
    config = resolution.resolve(CASE, "quick", ["run.max_iterations=8"])
    return config, iterate(ps, config, 8)


def test_strain_grows_monotonically_and_mass_is_conserved(short_run):
    """Dissolution at the held contact makes the grains approach at every iteration (ε up),
    while Σ∫η + ∫c stays fixed to ≤ 1e-8 relative (PF step, follow and move-out all exact)."""
    _, states = short_run
    records = [ps.record(s) for s in states]
    strain = np.array([r["vertical_strain"] for r in records])
    assert np.all(np.diff(strain) > 0), strain
    total = np.array([r["mass_total"] for r in records])
    drift = np.max(np.abs(total - total[0])) / total[0]
    assert drift <= 1e-8, drift
    # the contact dissolved into solute: what η lost is what c gained, and it is not nothing
    lost = records[0]["eta_integral"] - records[-1]["eta_integral"]
    gained = records[-1]["solute_integral"] - records[0]["solute_integral"]
    assert gained == pytest.approx(lost, rel=1e-6) and lost > 1e-6 * records[0]["eta_integral"]


def test_without_move_out_the_solute_stays_where_it_was(short_run):
    """move_out: false (the original's two-grain code): no solute is moved; in the first
    iteration that moves solute with the default, η and the strain are the same bit for bit
    and only the solute differs (it stays on the nodes the grains came to cover)."""
    config, states = short_run
    original = dataclasses.replace(
        config, case_params=dataclasses.replace(config.case_params, move_out=False)
    )
    kept = iterate(ps, original, 8)
    assert all(ps.record(s)["solute_moved"] == 0.0 for s in kept)
    moved = [ps.record(s)["solute_moved"] for s in states]
    assert max(moved) > 0.0
    first = next(k for k, m in enumerate(moved) if m > 0.0)
    assert ps.record(kept[first])["vertical_strain"] == ps.record(states[first])["vertical_strain"]
    assert np.array_equal(kept[first].sources.fields.eta, states[first].sources.fields.eta)
    assert not np.array_equal(kept[first].sources.fields.c, states[first].sources.fields.c)


def test_moved_fields_hold_the_imposed_overlap(short_run):
    """After the analytic contact, the η = ½ outlines re-extracted from the moved fields
    overlap by the imposed δ = 0.1 R (to a small fraction of the node spacing)."""
    config, states = short_run
    ctx = ps.mesh(config).ctx
    p = config.case_params
    for state in states[1:]:
        outlines = np.stack(
            [
                pf_to_dem.extract(pf.to_image(ctx, e), ctx.xs, ctx.ys, p.vertices).vertices
                for e in state.sources.fields.eta
            ]
        )
        overlap, _ = pressure_solution.centre_line_overlap(outlines)
        assert abs(overlap - p.overlap * p.radius) < 0.1 * max(ctx.spacing)


def test_mechanical_energy_is_calibrated_once_and_spread_over_the_zone(short_run):
    """α fixes the initial contact's peak E_mec at the calibration level (0.2); with δ held
    the injected ∫E_mec dA = α·U stays constant while the contact widens, so E_mec at the
    centre falls (paper: 'the expanding contact area reduces the mechanical energy')."""
    config, states = short_run
    ctx = ps.mesh(config).ctx
    level = config.case_params.calibration_level
    assert states[0].sources.mechanical.max() == pytest.approx(level, rel=1e-12)
    injected = [s.sources.mechanical @ ctx.mass for s in states]
    np.testing.assert_allclose(injected, states[0].alpha * states[0].elastic_energy, rtol=1e-12)
    centre = [s.measures.energy_mechanical_centre for s in states]
    assert np.all(np.diff(centre) < 0), centre


def test_cli_quick_profile_writes_every_listed_variable(tmp_path):
    """pfdem run of the quick profile writes every listed series, with units and long names."""
    config = tmp_path / "c.yaml"
    config.write_text(
        pfdem("defaults", CASE, "--profile", "quick", "--set", "run.max_iterations=2").stdout
    )
    run = tmp_path / "r.nc"
    pfdem("run", str(config), "-o", str(run), "-q")
    ds = netcdf.open_run(run)
    assert ds.sizes["iteration"] == 3
    for name in LISTED:
        assert name in ds, name
        assert ds[name].attrs["units"] == schema.var(name).units
        assert np.all(np.isfinite(ds[name].values)), name
    assert ds["vertices"].shape[1:] == (2, 80, 2)


def test_run_file_holds_the_fields_of_each_snapshot(tmp_path):
    """The snapshots store both eta and the solute on the lattice (coordinates in m, float32,
    compressed) with a time coordinate; the last one is the checkpoint's state to float32
    precision, and fields_every thins them out."""
    config = tmp_path / "c.yaml"
    config.write_text(
        pfdem(
            "defaults",
            CASE,
            "--profile",
            "quick",
            "--set",
            "run.max_iterations=2",
            "--set",
            "run.fields_every=2",
        ).stdout
    )
    run = tmp_path / "r.nc"
    pfdem("run", str(config), "-o", str(run), "-q")
    ds = netcdf.open_run(run)
    state, _ = checkpoint.load(driver.checkpoint_path(run), ps.State)
    ctx = ps.mesh(resolution.load_config(config.read_text())).ctx
    assert ds["x"].attrs["units"] == "m" and ds["y"].attrs["units"] == "m"
    np.testing.assert_array_equal(ds["x"].values, ctx.xs)
    np.testing.assert_array_equal(ds["y"].values, ctx.ys)
    assert ds["eta"].dims == ("snapshot", "phase", "y", "x")
    assert ds["eta"].dtype == np.float32 and ds["eta"].encoding["zlib"]
    np.testing.assert_array_equal(ds["snapshot_time"].values, ds["time"].values)
    assert "snapshot_time" in ds["eta"].coords
    for j in range(2):
        np.testing.assert_allclose(
            ds["eta"][2, j].values,
            pf.to_image(ctx, state.sources.fields.eta[j]),
            rtol=1e-6,
            atol=1e-7,
        )
    np.testing.assert_allclose(
        ds["solute"][2].values, pf.to_image(ctx, state.sources.fields.c), rtol=1e-6, atol=1e-12
    )
    assert np.isnan(ds["eta"][1]).all() and np.isfinite(ds["eta"][0]).all()
    area = pf.to_image(ctx, ctx.mass)  # m² per node
    stored = (ds["eta"][0].values.astype(float) * area).sum()
    np.testing.assert_allclose(stored, ds["eta_integral"][0], rtol=1e-6)


def test_killed_run_resumes_to_identical_records(tmp_path):
    """A 4-iteration run killed after iteration 2 and resumed writes the very same records."""
    config = tmp_path / "c.yaml"
    config.write_text(
        pfdem("defaults", CASE, "--profile", "quick", "--set", "run.max_iterations=4").stdout
    )
    whole, resumed = kill_and_resume(config, f"pfdem.cases.{CASE}", 2, tmp_path)
    assert whole.sizes["iteration"] == 5
    assert_same_records(whole, resumed)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("case_params: {overlap: -0.1}", "case_params.overlap = -0.1 is out of range"),
        ("case_params: {overlaps: 0.1}", "unknown key 'case_params.overlaps'"),
        ("phasefield: {mode: acid}", "phasefield.mode must be 'pressure_solution'"),
    ],
)
def test_bad_config_fails_in_one_line(tmp_path, text, message):
    """A negative overlap, an unknown key or the wrong phase-field mode stop the run with a
    one-line message naming the offending key, no traceback."""
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"case: {CASE}\n{text}\n")
    done = pfdem("run", str(bad), "-o", str(tmp_path / "r.nc"), check=False)
    assert done.returncode == 2
    last = done.stderr.strip().splitlines()[-1]
    assert last.startswith("pfdem: error: ") and message in last, done.stderr
    assert "Traceback" not in done.stderr
