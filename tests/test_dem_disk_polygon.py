"""Exact disk–polygon contacts: a disk against a square's face or corner, in closed form."""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest

from pfdem import dem
from pfdem.config import DEMParams, MaterialParams
from pfdem.dem import kernels
from pfdem.dem.laws import effective_moduli
from pfdem.geometry import polygon
from pfdem.state import DISK, POLYGON, Contacts, Grains, Packing

MAT = MaterialParams()
L, R = 1e-3, 4e-4  # m, side of the square, radius of the disk
SIGMA = 4.0 / 3.0 * MAT.density * R  # kg/m², areal density of both
STILL = DEMParams(restitution=1.0, friction_grain_grain=0.0)


def _square_and_disk(centre, n_vertices=4, angle=0.0, disk_first=False) -> Grains:
    """A square of side L about the origin (turned by ``angle``) and a disk of radius R at
    ``centre`` (an inscribed n-gon for output), at rest; the disk is grain 0 if
    ``disk_first``."""
    square = dem.polygons(polygon.square(L, n_vertices, angle)[None], SIGMA, np.array([1]))
    disk = dem.disks(np.array([centre]), np.array([R]), SIGMA, np.array([0]), n_vertices)
    parts = (disk, square) if disk_first else (square, disk)
    fields = {
        f.name: np.concatenate([getattr(g, f.name) for g in parts])
        for f in dataclasses.fields(Grains)
    }
    fields["ident"] = np.arange(2)
    return Grains(**fields)


def _far_walls():
    return dataclasses.replace(
        dem.oedometer(-1.0, 1.0, -1.0, 1.0, 0.0), force_controlled=np.zeros(4, bool)
    )


def _one_step(grains):
    """The contact of the two grains evaluated at their given state (one step at rest)."""
    return dem.run(Packing(grains, _far_walls(), Contacts.empty()), MAT, STILL, 1)


def _hertz(delta, r_square):
    """F_n = 4/3·Y*·√R*·δ^{3/2} of the disk and the square (Hertz radius ``r_square``)."""
    rstar = R * r_square / (R + r_square)
    return 4.0 / 3.0 * effective_moduli(MAT)[0] * math.sqrt(rstar) * delta**1.5


@pytest.mark.parametrize("n_vertices", [4, 80])
@pytest.mark.parametrize("disk_first", [False, True])
def test_a_disk_pressed_on_a_face_has_the_hertz_force_of_its_overlap(n_vertices, disk_first):
    """A disk whose centre is R − δ above the square's top face, off its middle: overlap δ,
    normal +y from the square to the disk, point δ/2 inside the face, F_n = k·δ^{3/2} with
    1/R* = 1/R + 1/R_square (R_square the square's Hertz radius); the same numbers with the
    disk as grain i (the normal then from the disk to the square)."""
    delta = 2e-6
    centre = (0.13 * L, 0.5 * L + R - delta)
    g = _square_and_disk(centre, n_vertices, disk_first=disk_first)
    c = _one_step(g).contacts
    assert c.count == 1
    sign = -1.0 if disk_first else 1.0
    assert c.overlap[0] == pytest.approx(delta, rel=1e-9)
    np.testing.assert_allclose(c.normal[0], [0.0, sign], atol=1e-15)
    np.testing.assert_allclose(c.point[0], [0.13 * L, 0.5 * L - delta / 2], rtol=0, atol=1e-15)
    r_square = float(g.radius[g.tag == POLYGON][0])
    assert c.fn[0] == pytest.approx(_hertz(delta, r_square), rel=1e-9)


@pytest.mark.parametrize("n_vertices", [4, 80])
@pytest.mark.parametrize("disk_first", [False, True])
def test_a_disk_on_a_corner_is_pushed_along_the_corner_to_centre_line(n_vertices, disk_first):
    """A disk whose centre is beyond the square's corner, at 30° from its side and R − δ
    from it: overlap δ = R − |c − corner|, normal along corner → centre, point δ/2 from the
    corner along −n; the square turned by 0.4 rad, so the feature is found in its frame."""
    delta, theta, turn = 3e-6, math.radians(30.0), 0.4
    rot = np.array([[math.cos(turn), -math.sin(turn)], [math.sin(turn), math.cos(turn)]])
    corner = rot @ np.array([0.5 * L, 0.5 * L])
    u = rot @ np.array([math.cos(theta), math.sin(theta)])
    g = _square_and_disk(corner + (R - delta) * u, n_vertices, turn, disk_first)
    c = _one_step(g).contacts
    assert c.count == 1
    assert c.overlap[0] == pytest.approx(delta, rel=1e-8)
    np.testing.assert_allclose(c.normal[0], (-1.0 if disk_first else 1.0) * u, atol=1e-12)
    np.testing.assert_allclose(c.point[0], corner - 0.5 * delta * u, rtol=0, atol=1e-14)
    assert c.fn[0] == pytest.approx(_hertz(delta, float(g.radius[g.tag == POLYGON][0])), rel=1e-8)
    i, j, d = dem.overlaps(g, _far_walls())
    assert (i.tolist(), j.tolist()) == ([0], [1])
    assert d[0] == pytest.approx(delta, rel=1e-8)


def test_a_corner_contact_balances_forces_and_leaves_the_disk_unturned():
    """One step from rest against the corner: the momenta the two grains gain are opposite
    (Newton's third law), the disk gains no spin (its force passes through its centre) and
    the square the spin of the torque (corner − δ/2·u) × (−F_n·u) about its centroid."""
    delta, theta = 3e-6, math.radians(30.0)
    corner = np.array([0.5 * L, 0.5 * L])
    u = np.array([math.cos(theta), math.sin(theta)])
    g = _square_and_disk(corner + (R - delta) * u)
    s = _one_step(g)
    dt, fn = s.dt, s.contacts.fn[0]
    momentum = g.mass[:, None] * s.grains.velocity
    np.testing.assert_allclose(momentum[0] + momentum[1], 0.0, atol=1e-12 * fn * dt)
    np.testing.assert_allclose(momentum[1], fn * u * dt, rtol=1e-12)
    point = corner - 0.5 * delta * u
    torque = -(point[0] * u[1] - point[1] * u[0]) * fn
    assert s.grains.spin[0] == pytest.approx(torque / g.inertia[0] * dt, rel=1e-12)
    assert abs(s.grains.spin[1]) <= 1e-12 * fn * R / g.inertia[1] * dt


def test_an_undamped_frictionless_collision_with_a_corner_keeps_its_energy():
    """A disk thrown at a free square's corner, off its diagonal (e = 1, no friction, no
    gravity): once apart, the translational and rotational kinetic energy of both equal the
    disk's initial energy up to the integrator's error, which falls with the time step
    (measured: 1.7e-5 at dt_fraction 0.125, 4.3e-7 at 0.0625; a disk–disk collision at the
    same speed loses 1.6e-5), and the total momentum is kept; the square has been set
    turning and the disk has not (its forces pass through its centre)."""
    speed, gap = 0.05, 5e-7  # m/s, m
    corner = np.array([0.5 * L, 0.5 * L])
    u, aim = (np.array([math.cos(a), math.sin(a)]) for a in np.radians([30.0, 40.0]))
    g = _square_and_disk(corner + (R + gap) * u)
    g = dataclasses.replace(g, velocity=np.array([[0.0, 0.0], -speed * aim]))
    before = 0.5 * g.mass[1] * speed**2
    errors = []
    for fraction, steps in ((0.125, 4000), (0.0625, 8000)):
        params = dataclasses.replace(STILL, dt_fraction=fraction)
        s = dem.run(Packing(g, _far_walls(), Contacts.empty()), MAT, params, steps)
        assert s.contacts.count == 0 and s.trace.elastic[-1] == 0.0
        errors.append(abs((s.trace.kinetic[-1] + s.trace.rotational[-1]) / before - 1.0))
        momentum = (g.mass[:, None] * s.grains.velocity).sum(axis=0)
        np.testing.assert_allclose(momentum, -g.mass[1] * speed * aim, rtol=1e-12)
        assert abs(s.grains.spin[0]) > 1.0
        assert abs(s.grains.spin[1]) < 1e-12 * abs(s.grains.spin[0])
    assert errors[0] < 1e-4 and errors[1] < errors[0] / 4.0


def test_as_disks_gives_the_closed_form_mass_and_inertia():
    """Polygons turned into disks of radius R keep σ: m = σπR², I = σπR⁴/2, tag DISK, the
    outline kept; the grain not chosen is unchanged."""
    g = _square_and_disk((3 * L, 0.0), 80)
    poly = dataclasses.replace(g, tag=np.array([POLYGON, POLYGON]))
    made = dem.as_disks(poly, np.array([False, True]), np.array([0.0, R]))
    assert made.tag.tolist() == [POLYGON, DISK]
    assert made.mass[1] == SIGMA * math.pi * R**2
    assert made.inertia[1] == SIGMA * 0.5 * math.pi * R**4
    assert made.radius[1] == R
    np.testing.assert_array_equal(made.shape, g.shape)
    for name in ("mass", "inertia", "radius"):
        assert getattr(made, name)[0] == getattr(g, name)[0]


def test_the_nearest_feature_is_found_from_any_warm_start():
    """From every edge as a warm start, or none, the distance of points around and inside
    an 80-vertex square (collinear vertices along its sides) is the exact one: |c| − L/2
    along an axis, the distance to the corner beyond it, L/2 − |c|∞ inside."""
    shape = np.ascontiguousarray(polygon.square(L, 80)[None])
    edge = np.roll(shape, -1, axis=1) - shape
    enorm = np.stack([edge[..., 1], -edge[..., 0]], axis=-1)
    enorm /= np.linalg.norm(enorm, axis=-1, keepdims=True)
    rng = np.random.default_rng(0)
    points = rng.uniform(-1.5 * L, 1.5 * L, (40, 2))
    for x, y in points:
        ox, oy = max(abs(x) - L / 2, 0.0), max(abs(y) - L / 2, 0.0)
        inside = ox == 0.0 and oy == 0.0
        exact = L / 2 - max(abs(x), abs(y)) if inside else math.hypot(ox, oy)
        exact = -exact if inside else exact
        for k in range(-1, 80, 7):
            d = kernels.disk_polygon(shape, enorm, 0, x, y, k)[0]
            assert d == pytest.approx(exact, rel=1e-12, abs=1e-18)


def test_a_mixed_sample_with_exact_undissolvable_disks_is_built_and_relaxes():
    """undissolvable_shape: disk, 24 grains of disks and squares: the undissolvable grains
    are exact disks of their drawn radii (closed-form mass), the squares polygons, and both
    loadings and a relaxation with friction converge."""
    from pfdem import resolution
    from pfdem.cases import oedometer_acid
    from pfdem.state import UNDISSOLVABLE

    config = resolution.resolve(
        "oedometer_acid",
        "quick",
        [
            "case_params.sample.grains=24",
            "case_params.sample.undissolvable_shape=disk",
            "run.max_iterations=1",
        ],
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # a relaxation not converged fails
        state = oedometer_acid.build(config)
    g = state.grains
    undissolvable = g.kind == UNDISSOLVABLE
    assert (g.tag == np.where(undissolvable, DISK, POLYGON)).all()
    np.testing.assert_allclose(
        g.mass[undissolvable],
        g.density[undissolvable] * np.pi * g.radius[undissolvable] ** 2,
        rtol=1e-15,
    )
    assert set(np.round(g.radius[undissolvable], 12)) <= set(config.case_params.sample.radii)


def test_a_given_disk_sample_keeps_its_undissolvable_grains_exact_disks():
    """A sample file of disks (a 4 × 3 lattice, a third dissolvable) loaded with
    undissolvable_shape: disk: after the second loading the undissolvable grains are DISK of
    their given radii with m = σπR², the dissolvable ones 40-gons, both loadings converged."""
    from pfdem.config import SampleParams
    from pfdem.dem import sample
    from pfdem.state import DISSOLVABLE, UNDISSOLVABLE, Given

    r = np.array([3e-4, 2.6e-4, 2.8e-4] * 4)
    x, y = np.meshgrid(np.arange(4) * 6.2e-4, np.arange(3) * 6.2e-4)
    kind = np.where(np.arange(12) % 3 == 0, DISSOLVABLE, UNDISSOLVABLE)
    given = Given(kind=kind, position=np.stack([x.ravel(), y.ravel()], axis=1) + 3e-4, radius=r)
    made = sample.from_grains(
        MAT,
        DEMParams(),
        np.random.default_rng(0),
        SampleParams(undissolvable_shape="disk"),
        given,
        n_vertices=40,
    )
    g = made.grains
    assert (g.tag == np.where(kind == UNDISSOLVABLE, DISK, POLYGON)).all()
    u = kind == UNDISSOLVABLE
    np.testing.assert_array_equal(g.radius[u], r[u])
    np.testing.assert_allclose(g.mass[u], g.density[u] * np.pi * r[u] ** 2, rtol=1e-15)
    assert [s.converged for s in made.stages] == [True, True]
