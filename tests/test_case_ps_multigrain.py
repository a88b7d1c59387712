"""Case pressure_solution_multigrain: shared variables, exact mass balance, moved fields, files."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import assert_same_records, iterate, kill_and_resume, pfdem
from scipy import ndimage

from pfdem import dem, resolution
from pfdem import phasefield as pf
from pfdem.cases import pressure_solution_multigrain as ps
from pfdem.config import ConfigError, MaterialParams
from pfdem.coupling import dem_to_pf, energy, pf_to_dem, pressure
from pfdem.coupling import pressure_solution as strategy
from pfdem.geometry import polygon
from pfdem.geometry.sphericity import INDICES
from pfdem.io import netcdf, schema

CASE = "pressure_solution_multigrain"
LISTED = (
    "time",
    "vertical_strain",
    "compacity",
    "compacity_net",
    *(f"mean_sphericity_{k}" for k in INDICES),
    "eta_integral",
    "solute_integral",
    "mass_total",
    "dt_pf",
    "k0",
    "phase_variables",
)
PER_GRAIN = tuple(f"grain_sphericity_{k}" for k in INDICES)


@pytest.fixture(scope="module")
def short_run():
    """Six iterations of the quick profile (8 grains), kept in memory."""
    config = resolution.resolve(CASE, "quick", ["run.max_iterations=6"])
    return config, iterate(ps, config, 6)


def test_hertz_stiffness_and_calibration_overlap():
    """k = 4/3·Y*·√R* of two mean grains (R̄ = 350 µm) is 6.784e8 N/m^1.5 (the reference value
    6.784e5 µN/µm^1.5), and δ = (F/k)^{2/3} returns the force through F = k·δ^{3/2}."""
    material = MaterialParams()
    k = float(pressure.hertz_stiffness(material, 350e-6, 350e-6))
    assert k == pytest.approx(6.784e8, rel=1e-4)
    delta = pressure.calibration_overlap(material, 350e-6, 68.6)
    assert k * delta**1.5 == pytest.approx(68.6, rel=1e-12)


def test_the_calibration_pair_is_pressed_by_its_force_and_sits_at_the_level():
    """The calibration pair of two mean disks under F: outlines overlapping by δ with
    k·δ^{3/2} = F, centred on the mesh, U = (2/5)·k·δ^{5/2}, and the α that puts its peak E_mec
    at the level; a mesh too small for the pair is refused in one line."""
    config = resolution.resolve(CASE, "quick")
    material, r, force, level = config.material, 350e-6, 68.6, 0.06
    m = strategy.mesh((0.0, 2e-3, 0.0, 3e-3), config.phasefield, (48e-6, 48e-6))
    cal = strategy.pressed_calibration(m, material, r, force, 80, level)
    k = float(pressure.hertz_stiffness(material, r, r))
    assert k * cal.overlap**1.5 == pytest.approx(force, rel=1e-12)
    assert cal.energy == pytest.approx(0.4 * k * cal.overlap**2.5, rel=1e-12)
    lower, upper = cal.outlines
    assert lower[:, 1].max() - upper[:, 1].min() == pytest.approx(cal.overlap, rel=1e-9)
    assert polygon.centroid(cal.outlines).mean(axis=0) == pytest.approx([1e-3, 1.5e-3])
    source = energy.mechanical_source(cal.eta[0], cal.eta[1], cal.energy, cal.alpha, m.ctx.mass)
    assert source.max() == pytest.approx(level, rel=1e-12)
    small = strategy.mesh((0.0, 2e-3, 0.0, 1.2e-3), config.phasefield, (48e-6, 48e-6))
    with pytest.raises(ConfigError, match="does not fit in the phase-field mesh"):
        strategy.pressed_calibration(small, material, r, force, 80, level)


def test_split_is_a_partition_that_keeps_each_grain_whole():
    """Two far-apart disks share a variable, a third has its own: split gives each grain its
    own cosine field exactly, and merge(split(η)) is η to the last bit."""
    points = np.stack(np.meshgrid(np.linspace(0, 1e-3, 101), np.linspace(0, 4e-4, 41)), -1)
    points = points.reshape(-1, 2)
    centre = np.array([[1.5e-4, 2e-4], [8.5e-4, 2e-4], [5e-4, 2e-4]])
    radius = np.full(3, 1e-4)
    width = 4e-5
    own = dem_to_pf.rebuild(polygon.disk(radius, 80) + centre[:, None, :], points, width)
    variable = np.array([0, 0, 1])
    shared = pressure.merge(own, variable)
    cut = pressure.split(shared, variable, centre, radius + width / 2, points)
    np.testing.assert_array_equal(cut, own)
    np.testing.assert_array_equal(pressure.merge(cut, variable), shared)


def test_mass_is_conserved_by_every_iteration(short_run):
    """Σ∫η + ∫c (PF step, split/merge, follow, move-out) stays fixed to ≤ 1e-8 relative over
    the run while the contacts dissolve (∫c grows) and the sample compacts (ε > 0)."""
    _, states = short_run
    records = [ps.record(s) for s in states]
    total = np.array([r["mass_total"] for r in records])
    drift = np.max(np.abs(total - total[0])) / total[0]
    assert drift <= 1e-8, drift
    solute = np.array([r["solute_integral"] for r in records])
    assert np.all(np.diff(solute) > 0), solute
    assert records[-1]["vertical_strain"] > 0


def _grain_fields(state, ctx) -> np.ndarray:
    """Each grain's own η (G, N), split from the shared phase variables."""
    c = state.sources.colouring
    return pressure.split(state.sources.fields.eta, c.variable, c.centre, c.reach, ctx.x)


def test_shared_variables_never_hold_two_touching_grains(short_run):
    """For every state: the colouring is proper (no conflicting pair shares a variable), the
    variables are fewer than the grains, and the supports (η > 1e-6) of two grains of one
    variable stay apart by more than the κ_c structuring element plus one node."""
    config, states = short_run
    margin = config.case_params.colouring_margin * ps._mean_radius(config.case_params)
    for state in states:
        ws = ps.mesh(state, config)
        ctx = ws.ctx
        assert len(state.sources.fields.eta) < state.grains.count
        gap = np.linalg.norm(
            state.sources.colouring.centre[:, None] - state.sources.colouring.centre[None], axis=-1
        )
        conflict = (
            gap
            < state.sources.colouring.reach[:, None] + state.sources.colouring.reach[None] + margin
        )
        same = state.sources.colouring.variable[:, None] == state.sources.colouring.variable[None]
        np.fill_diagonal(conflict, False)
        assert not np.any(conflict & same)
        eta_g = _grain_fields(state, ctx)
        np.testing.assert_array_equal(
            pressure.merge(eta_g, state.sources.colouring.variable), state.sources.fields.eta
        )
        grow = ndimage.binary_dilation(np.pad(ws.structure, 1))  # the element plus one node
        support = [pf.to_image(ctx, e > 1e-6) for e in eta_g]
        for v in range(len(state.sources.fields.eta)):
            members = np.flatnonzero(state.sources.colouring.variable == v)
            for a in members:
                reach_a = ndimage.binary_dilation(support[a], structure=grow)
                for b in members[members > a]:
                    assert not np.any(reach_a & support[b]), (state.iteration, a, b)


def test_fields_follow_the_grains(short_run):
    """After the DEM stage (grains move by 1–5 µm, about a third of a node spacing) each
    grain's moved field has its η = ½ outline on the grain's DEM polygon: centroid within a
    hundredth of a node spacing, area within 0.5 %. (The grains are near-disks, so this
    checks the translation; the rotation sign is checked on a square in
    test_coupling_solute.)"""
    config, states = short_run
    ctx = ps.mesh(states[-1], config).ctx
    for state in states[1:]:
        eta_g = _grain_fields(state, ctx)
        polygons = dem.world_vertices(state.grains)
        for g, e in enumerate(eta_g):
            found = pf_to_dem.extract(pf.to_image(ctx, e), ctx.xs, ctx.ys, 80)
            shift = np.linalg.norm(found.centroid - state.grains.position[g])
            assert shift < 0.01 * min(ctx.spacing), (state.iteration, g, shift)
            assert found.area == pytest.approx(float(polygon.area(polygons[g])), rel=5e-3)


def test_mechanical_energy_injects_alpha_times_the_contact_energies(short_run):
    """∫E_mec dA = α·Σ_c (2/5)k_cδ_c^{5/2} over the grain–grain contacts (each contact's
    energy spread over its zone), and α puts the calibration pair at the chosen peak level."""
    config, states = short_run
    for state in states:
        ctx = ps.mesh(state, config).ctx
        c = state.contacts
        pair = c.j >= 0
        r = state.grains.radius
        k = pressure.hertz_stiffness(config.material, r[c.i[pair]], r[c.j[pair]])
        energy = 0.4 * k * c.overlap[pair] ** 2.5
        injected = float(state.sources.mechanical @ ctx.mass)
        assert injected == pytest.approx(state.alpha * energy.sum(), rel=1e-10)


def test_cli_run_writes_every_listed_variable(tmp_path):
    """pfdem run of 2 iterations writes every listed series and the per-grain sphericities,
    with the schema's units, all finite."""
    config = tmp_path / "c.yaml"
    config.write_text(
        pfdem("defaults", CASE, "--profile", "quick", "--set", "run.max_iterations=2").stdout
    )
    run = tmp_path / "r.nc"
    pfdem("run", str(config), "-o", str(run), "-q")
    ds = netcdf.open_run(run)
    assert ds.sizes["iteration"] == 3
    for name in (*LISTED, *PER_GRAIN, "phase_variable"):
        assert name in ds, name
        assert ds[name].attrs["units"] == schema.var(name).units
        assert np.all(np.isfinite(ds[name].values)), name
    assert ds["vertices"].shape[1:] == (8, 80, 2)
    assert np.all(ds["time"].values[1:] > 0)
    # the fields of each snapshot: as many phase variables as recorded, holding the recorded
    # sum of the eta integrals (lumped Q1 areas: half cells on the edges)
    wx, wy = np.gradient(ds["x"].values), np.gradient(ds["y"].values)
    wx[[0, -1]] /= 2
    wy[[0, -1]] /= 2
    for s in range(ds.sizes["snapshot"]):
        eta = ds["eta"][s].values.astype(float)
        present = np.isfinite(eta).all(axis=(1, 2))
        assert present.sum() == int(ds["phase_variables"][s])
        stored = (eta[present] * np.outer(wy, wx)).sum()
        np.testing.assert_allclose(stored, ds["eta_integral"][s], rtol=1e-6)


def test_killed_run_resumes_to_identical_records(tmp_path):
    """A 4-iteration run killed after iteration 2 and resumed writes the very same records
    (wall-clock timings aside)."""
    config = tmp_path / "c.yaml"
    config.write_text(
        pfdem("defaults", CASE, "--profile", "quick", "--set", "run.max_iterations=4").stdout
    )
    whole, resumed = kill_and_resume(config, f"pfdem.cases.{CASE}", 2, tmp_path)
    assert whole.sizes["iteration"] == 5
    assert_same_records(whole, resumed)
