"""The discretisation case: overlap estimates of inscribed n-gons against closed forms, and the
structure of the sample-loading study."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from pfdem.cases import discretisation
from pfdem.cases.discretisation.overlap_study import overlap_test
from pfdem.config import ConfigError
from pfdem.geometry import polygon
from pfdem.resolution import resolve

R = 350e-6


@pytest.mark.parametrize(("n", "overlap"), [(10, 0.1), (30, 0.05)])
def test_grain_wall_overlap_follows_the_deepest_vertex(n, overlap):
    """An n-gon inscribed in a disk of radius R whose centre is R − δ above a wall penetrates by
    δ − R(1 − cos θ), θ the angle of the deepest vertex from the downward normal, uniform on
    [0, π/n] for a random phase: the recovered θ must pass a KS test against U(0, π/n)."""
    test = overlap_test(n, overlap, R, np.random.default_rng(1), 2000)
    delta = overlap * R
    assert np.all(test.grain_wall > 0.0)
    assert np.all(test.grain_wall <= delta * (1 + 1e-9))
    theta = np.arccos(np.clip(1.0 - (delta - test.grain_wall) / R, -1.0, 1.0))
    assert stats.kstest(theta, stats.uniform(0.0, np.pi / n).cdf).pvalue > 1e-3


def test_grain_grain_error_is_second_order_in_the_vertex_spacing():
    """Inscribed n-gons underestimate the overlap (they lie inside the disks) by a gap of order
    R(1 − cos(π/n)) ∝ n⁻²: the median error must drop by 2^p, p = 2 ± 0.3, from n to 2n."""
    rng = np.random.default_rng(2)
    med = {}
    for n in (20, 40):
        test = overlap_test(n, 0.1, R, rng, 400)
        assert np.all(test.grain_grain <= 0.1 * R * (1 + 1e-9))
        med[n] = np.median(test.grain_grain / (0.1 * R) - 1.0)
    order = np.log2(med[20] / med[40])
    assert 1.7 < order < 2.3, med


def test_coarse_outlines_miss_small_contacts():
    """For n = 10 and δ = 0.05 R the two gaps R(1 − cos θ) can exceed δ: some contacts vanish
    (estimate 0, error −1), as the paper notes; none vanish for n = 60."""
    rng = np.random.default_rng(3)
    coarse = overlap_test(10, 0.05, R, rng, 200)
    fine = overlap_test(60, 0.05, R, rng, 200)
    assert np.mean(coarse.grain_grain == 0.0) > 0.1
    assert np.all(fine.grain_grain > 0.0)


def _sample_config(**sets):
    words = [
        f"{k}={v}"
        for k, v in {
            "case_params.study": "sample",
            "case_params.sample.grains": 12,
            "case_params.sample_vertices": "[10, 40]",
            "case_params.polygon_steps": 300,
            "case_params.trace_every": 150,
            "dem.friction_grain_grain": 0.0,
            **sets,
        }.items()
    ]
    return resolve("discretisation", None, words)


def test_sample_study_discretises_the_same_disks_for_every_n():
    """Each loading starts from the loaded disks as inscribed n-gons: area n·sin(2π/n)/(2π)·πR²
    per grain (closed form), records every trace_every steps, the height reference unchanged."""
    config = _sample_config()
    state = discretisation.build(config)
    states = [state]
    while not discretisation.done(state, config):
        state = discretisation.step(state, config)
        states.append(state)
    records = [discretisation.record(s) for s in states]
    assert [r["n_vertices"] for r in records] == [10, 10, 40, 40]
    assert [r["dem_steps"] for r in records] == [150, 300, 150, 300]
    disks = states[0].loading.disks
    for s in (states[0], states[2]):
        n = s.loading.n_vertices
        exact = n * np.sin(2 * np.pi / n) / (2 * np.pi) * np.pi * disks.radius**2
        np.testing.assert_allclose(polygon.area(s.loading.grains.shape), exact, rtol=1e-12)
        assert s.loading.reference_height == states[0].loading.reference_height
    snap = discretisation.snapshot(states[0])
    assert snap["vertices"].shape == (12, 40, 2)  # 10-gon stored with each vertex repeated
    np.testing.assert_allclose(
        polygon.area(snap["vertices"]),
        polygon.area(
            polygon.rotate(states[0].loading.grains.shape, states[0].loading.grains.angle)
        ),
        rtol=1e-5,
    )


def test_overlap_study_iterates_over_every_n_and_overlap():
    """One iteration per (n, δ) pair, in order, each with its quartiles of the relative error."""
    config = resolve(
        "discretisation",
        None,
        [
            "case_params.overlap_vertices=[10, 20]",
            "case_params.overlaps=[0.1, 0.2]",
            "case_params.rotations=20",
        ],
    )
    state = discretisation.build(config)
    seen = [discretisation.record(state)]
    while not discretisation.done(state, config):
        state = discretisation.step(state, config)
        seen.append(discretisation.record(state))
    assert [(r["n_vertices"], r["overlap_true"]) for r in seen] == [
        (10, 0.1),
        (10, 0.2),
        (20, 0.1),
        (20, 0.2),
    ]
    for r in seen:
        assert r["overlap_error_gg_q1"] <= r["overlap_error_gg_median"] <= r["overlap_error_gg_q3"]
        assert r["overlap_error_gw_q3"] <= 0.0


def test_empty_vertex_list_is_an_input_error():
    with pytest.raises(ConfigError, match="sample_vertices"):
        discretisation.build(_sample_config(**{"case_params.sample_vertices": "[]"}))
