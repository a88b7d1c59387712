"""Initial sample generator and oedometer measurements."""

from __future__ import annotations

import dataclasses
import hashlib
import warnings

import numpy as np
import pytest

from pfdem import dem
from pfdem.config import SQUARE_SIDES, DEMParams, MaterialParams, SampleParams
from pfdem.dem import sample
from pfdem.state import Contacts, Packing

MAT = MaterialParams()


def test_dissolvable_counts_match_the_paper():
    """f = 15 %, N = 300: 58 dissolvable disks (mean R 300 µm), 83 squares (mean L 420 µm)."""
    ru = np.array([420, 385, 315, 280]) * 1e-6
    p = np.array([1, 2, 2, 1]) / 6
    au = np.pi * (p * ru**2).sum()
    disks = np.array([360, 330, 270, 240]) * 1e-6
    squares = np.array([504, 462, 378, 336]) * 1e-6
    assert sample.dissolvable_count(300, 0.15, au, np.pi * (p * disks**2).sum()) == 58
    assert sample.dissolvable_count(300, 0.15, au, (p * squares**2).sum()) == 83
    assert sample.class_counts(242, p).tolist() == [40, 81, 81, 40]


def test_default_square_sides_give_the_papers_count_and_mean():
    """The default sides (Table 1 with 340 for the printed 440): mean side 420 µm and 84
    squares at 15 % of 300 grains; the printed 440 would give 437 µm and 79 squares."""
    ru = np.array([420, 385, 315, 280]) * 1e-6
    p = np.array([1, 2, 2, 1]) / 6
    au = np.pi * (p * ru**2).sum()
    sides = np.array(SQUARE_SIDES)
    assert (p * sides).sum() == pytest.approx(420e-6, rel=1e-12)
    assert sample.dissolvable_count(300, 0.15, au, (p * sides**2).sum()) == 84
    printed = np.array([500, 460, 380, 440]) * 1e-6
    assert (p * printed).sum() == pytest.approx(436.67e-6, rel=1e-4)
    assert sample.dissolvable_count(300, 0.15, au, (p * printed**2).sum()) == 79


@pytest.fixture(scope="module")
def packed():
    return sample.generate(
        MAT,
        DEMParams(),
        np.random.default_rng(11),
        SampleParams(grains=120, dissolvable_fraction=0.15),
        discretise=False,
    )


@pytest.fixture(scope="module")
def preparations():
    """k0 of 300 disks built with each preparation, for seeds 0–3: {preparation: [k0, ...]}."""
    out = {}
    for preparation in ("frictionless", "frictional"):
        out[preparation] = []
        for seed in range(4):
            made = SampleParams(dissolvable_fraction=0.15, preparation=preparation)
            s = sample.generate(
                MAT, DEMParams(), np.random.default_rng(seed), made, discretise=False
            )
            assert s.converged
            out[preparation].append(dem.measure(s.grains, s.walls, s.contacts).k0)
    return out


def test_frictionless_preparation_k0_near_one_over_seeds(preparations):
    """Frictionless disks, mean over 4 seeds of 300: k0 ∈ [0.8, 1.1] (frictionless packings
    keep a macroscopic friction angle of ~5°, Peyneau & Roux 2008, so k0 ≈ 0.8–1)."""
    assert 0.8 <= np.mean(preparations["frictionless"]) <= 1.1


def test_frictional_preparation_starts_lower_for_every_seed(preparations):
    """Loading with friction (μ = 0.5) locks in less horizontal stress: a lower k0 than the
    frictionless preparation of the same seed, for every seed."""
    pairs = zip(preparations["frictional"], preparations["frictionless"], strict=True)
    assert all(frictional < frictionless for frictional, frictionless in pairs)


def test_packed_sample_top_force_on_target(packed):
    """Frictionless disks: the loading converges, the top force is within 5 %, H/W ≈ 0.6."""
    st = packed.stages[0]
    assert st.converged
    m = dem.measure(packed.grains, packed.walls, packed.contacts)
    target = packed.walls.target_force[3]
    assert abs(packed.walls.force[3] - target) <= 0.05 * target
    assert 0.5 <= m.height / m.width <= 0.65
    assert m.compacity_net < m.compacity
    assert m.contacts_uu + m.contacts_ud + m.contacts_dd == (packed.contacts.j >= 0).sum()
    pairs = (packed.contacts.j >= 0).sum()
    assert m.coordination == 2.0 * pairs / packed.grains.count  # Z = 2·C_gg/G


def test_overlap_free_compacity_counts_a_lens_once():
    """Two disks of radius R overlapping by δ in a box: Σ A − lens = the union area."""
    r, delta = 1.0, 0.3
    grains = dem.disks(np.array([[2.0, 2.0], [4.0 - delta, 2.0]]), np.array([r, r]), 1.0, [0, 1])
    walls = dem.oedometer(0.0, 10.0, 0.0, 5.0, 0.0)
    contacts = Contacts(
        np.array([0]),
        np.array([1]),
        np.array([[1.0, 0.0]]),
        np.array([[3.0 - delta / 2, 2.0]]),
        np.array([delta]),
        np.zeros(1),
        np.ones(1),
    )
    m = dem.measure(grains, walls, contacts)
    d = 2 * r - delta
    lens = 2 * r**2 * np.arccos(d / (2 * r)) - 0.5 * d * np.sqrt(4 * r**2 - d**2)
    assert m.compacity == pytest.approx(2 * np.pi * r**2 / 50.0, rel=1e-12)
    assert m.compacity_net == pytest.approx((2 * np.pi * r**2 - lens) / 50.0, rel=1e-12)
    assert (m.contacts_uu, m.contacts_ud, m.contacts_dd) == (0, 1, 0)


def _hash(s: sample.Sample) -> str:
    g = s.grains
    h = hashlib.sha256()
    for a in (g.position, g.angle, g.shape, g.velocity, s.walls.offset):
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


def test_same_seed_same_sample_hash():
    """Generation (disks → squares/80-gons, two loadings) is a function of the seed only."""
    made = SampleParams(
        grains=30,
        dissolvable_fraction=0.15,
        dissolvable_shape="square",
        square_sides=(504e-6, 462e-6),
        dissolvable_fractions=(0.5, 0.5),
        loading_steps=30000,
    )
    params = DEMParams()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a capped loading is flagged, not an error
        a = sample.generate(MAT, params, np.random.default_rng(5), made)
        b = sample.generate(MAT, params, np.random.default_rng(5), made)
        c = sample.generate(MAT, params, np.random.default_rng(6), made)
    assert _hash(a) == _hash(b)
    assert _hash(a) != _hash(c)
    assert a.square.sum() > 0 and (a.grains.kind == 1).sum() == a.square.sum()


@pytest.mark.parametrize("seed", range(4))
def test_square_sample_reaches_both_equilibria(seed):
    """80 grains, 15 % squares of the paper's sides: both loadings converge well within the
    cap (with the smoothing length tied to the fixed R* alone, seeds 1 and 2 ran into it: a
    square pressed flat rocked at the stability limit, see test_dem_engine)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        made = SampleParams(
            grains=80, dissolvable_fraction=0.15, dissolvable_shape="square", loading_steps=200_000
        )
        s = sample.generate(MAT, DEMParams(), np.random.default_rng(seed), made)
    assert all(stage.converged for stage in s.stages)
    assert s.stages[1].steps < 50_000
    assert s.square.sum() == 22  # 15 % of the surface with the default sides


def test_polygon_grain_mass_inertia_and_world_outline():
    """Square of side L, σ: m = σL², I = σL⁴/6; the world outline is rebuilt exactly."""
    from pfdem.geometry import polygon

    side, sigma = 2e-3, 3.0
    outline = polygon.square(np.array([side]), 80, 0.3) + np.array([1e-3, 2e-3])
    g = dem.polygons(outline, sigma, [1])
    assert g.mass[0] == pytest.approx(sigma * side**2, rel=1e-12)
    assert g.inertia[0] == pytest.approx(sigma * side**4 / 6, rel=1e-12)
    np.testing.assert_allclose(g.position[0], [1e-3, 2e-3], atol=1e-15)
    g2 = dataclasses.replace(g, angle=np.array([0.7]))
    np.testing.assert_allclose(
        dem.world_vertices(g2)[0] - g.position[0],
        polygon.rotate(outline[0] - g.position[0], 0.7),
        atol=1e-15,
    )


def test_second_loading_accepts_the_first_loadings_deep_overlaps():
    """A frictional, rotation-blocked loading of 300 disks (15 % dissolvable, seed 0) ends
    with one pair 6.8e-5 m deep, past 0.2 × its smaller radius: the DEM's own equilibrium,
    which the discretised second loading starts from and must accept (it stopped the build);
    a pair that deep that no loading made is still refused."""
    params = dataclasses.replace(DEMParams(), rotation="blocked")
    made = SampleParams(dissolvable_fraction=0.15, preparation="frictional")
    s = sample.generate(MAT, params, np.random.default_rng([0, 0]), made)
    assert s.converged
    first = s.stages[0]
    i, j, delta = dem.overlaps(first.grains, first.walls)
    radius = first.grains.radius
    deep = (j >= 0) & (delta > 0.2 * np.minimum(radius[i], radius[np.maximum(j, 0)]))
    assert deep.any()
    with pytest.raises(dem.DEMError, match="initial overlap"):
        dem.relax(Packing(first.grains, first.walls, Contacts.empty()), MAT, params, 10)
