"""Neighbour search against brute force, and Lees-Edwards images across the shear boundary."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import make_system

from dem.boundaries import Geometry, image_displacement
from dem.neighbour import brute_force_pairs


def listed_pairs(s) -> set[tuple[int, int]]:
    out = set()
    for i in range(s.n):
        for k in range(s.nb_off[i], s.nb_off[i + 1]):
            j = int(s.nb_idx[k])
            out.add((min(i, j), max(i, j)))
    return out


def contact_pairs_from_list(s) -> set[tuple[int, int]]:
    """Pairs overlapping now, evaluated with the list's stored images (what the force kernel sees)."""
    g = s.geo
    shift = s.shift0 + g.shear_velocity * (s.t - s.t_build)
    out = set()
    for i in range(s.n):
        for k in range(s.nb_off[i], s.nb_off[i + 1]):
            j = int(s.nb_idx[k])
            d = (
                s.pos[j]
                + np.array([s.nb_sx[k] * g.Lx + s.nb_sy[k] * shift, s.nb_sy[k] * g.Ly, s.nb_sz[k] * g.Lz])
                - s.pos[i]
            )
            if d @ d < (s.radius[i] + s.radius[j]) ** 2:
                out.add((min(i, j), max(i, j)))
    return out


@pytest.mark.parametrize(
    "gammadot, t, L",
    [
        (0.0, 0.0, (9.0, 9.0, 9.0)),
        (1.0, 3.7, (9.0, 7.0, 11.0)),
        (0.5, 123.4, (13.0, 4.5, 6.0)),
        (1.0, 1.3, (3.5, 3.5, 3.5)),
    ],
)
def test_list_equals_brute_force(rng, gammadot, t, L):
    # random (overlapping) configurations: the list must hold exactly the pairs within r_i + r_j + skin
    n = 300
    box = np.array(L)
    pos = rng.random((n, 3)) * box
    geo = Geometry(*L, periodic_y=True, lees_edwards=gammadot != 0.0, gammadot=gammadot)
    s = make_system(pos, np.zeros((n, 3)), geo, skin=0.3, radius=0.5)
    s.t = t
    s.rebuild(sort=True)
    got = listed_pairs(s)
    # brute force on the (same) wrapped positions and the current offset
    want = brute_force_pairs(s.pos, s.radius, box, 0.3, True, geo.le_shift(t))
    assert got == want
    # each listed pair appears once (half list), in the row of its lower index
    assert int(s.nb_off[-1]) == len(want)
    for i in range(s.n):
        assert np.all(s.nb_idx[s.nb_off[i] : s.nb_off[i + 1]] > i)


def test_list_stays_valid_while_shearing(rng):
    # dense sheared system: every contact found by brute force is in the list with the right image, always
    from dem.scenes import SimpleShear, build

    b = build(SimpleShear(d=1.0, rho=1.0, phi=0.5, particles=400, kstar=2e3, strain=1.0, T0=4.0, skin=0.05))
    s = b.system
    g = s.geo
    builds0 = s.n_builds
    for _ in range(30):
        s.run(97)
        want = brute_force_pairs(s.pos, s.radius, g.box, 0.0, True, g.le_shift(s.t))
        assert contact_pairs_from_list(s) == want
    assert s.n_builds > builds0 + 2  # the test did cross rebuilds


def test_lees_edwards_image_force():
    # particle 0 near the top, particle 1 near the bottom: its +y image, shifted by gammadot Ly t, overlaps 0
    L, gd, t = 10.0, 0.7, 2.9
    geo = Geometry(L, L, L, periodic_y=True, lees_edwards=True, gammadot=gd)
    shift = geo.le_shift(t)
    p0 = np.array([4.0, 9.8, 5.0])
    img = p0 + np.array([0.3, 0.75, 0.1])  # where the image of 1 must be
    p1 = img - np.array([shift, L, 0.0])
    p1[0] %= L
    v0 = np.array([gd * (p0[1] - L / 2), 0.0, 0.0])
    v1 = np.array([gd * (p1[1] - L / 2) + 0.2, -0.1, 0.0])
    kn, e = 1e4, 0.7
    s = make_system([p0, p1], [v0, v1], geo, k_n=kn, e=e, skin=0.2)
    s.t = t
    s.rebuild()
    s._initial_forces()
    d = img - p0
    r = np.linalg.norm(d)
    nvec = d / r
    v_img = v1 + np.array([gd * L, 0, 0])  # the image moves with the upper box
    v_app = -(v_img - v0) @ nvec
    from dem.contact import dashpot_prefactor

    fn = kn * (1.0 - r) + dashpot_prefactor(e) * math.sqrt(kn * 0.5) * v_app
    f = s.force[np.argsort(s.ids)]  # the system sorts particles spatially; ids give the original order
    np.testing.assert_allclose(f[0], -fn * nvec, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(f[1], fn * nvec, rtol=1e-12, atol=1e-9)
    dd, dv = image_displacement(p0, p1, geo, t)
    np.testing.assert_allclose(dd, d, atol=1e-12)
    assert dv[0] == pytest.approx(gd * L)


def test_wrap_keeps_sheared_velocity_consistent():
    # a particle leaving through the top re-enters at the bottom shifted by -offset, with vx - gammadot Ly
    L, gd = 8.0, 1.0
    geo = Geometry(L, L, L, periodic_y=True, lees_edwards=True, gammadot=gd)
    s = make_system([[1.0, 7.9, 4.0], [4.0, 4.0, 4.0]], [[gd * 3.9, 1.0, 0.0], [0.0, 0.0, 0.0]], geo, skin=0.2)
    s.sort_every = 0
    if s.ids[0] != 0:  # undo the initial spatial sort so index 0 is the moving particle
        s.pos, s.vel = s.pos[::-1].copy(), s.vel[::-1].copy()
    s.pos[0] = [1.0, 7.9, 4.0]
    s.vel[0] = [gd * 3.9, 1.0, 0.0]
    s.t = 0.5
    s.pos[0, 1] = 8.2
    s.rebuild()
    assert s.pos[0, 1] == pytest.approx(0.2)
    assert s.pos[0, 0] == pytest.approx((1.0 - gd * L * 0.5) % L)
    assert s.vel[0, 0] == pytest.approx(gd * 3.9 - gd * L)
    # the peculiar velocity (about gammadot (y - L/2)) is unchanged by the wrap
    assert s.vel[0, 0] - gd * (s.pos[0, 1] - L / 2) == pytest.approx(gd * 3.9 - gd * (8.2 - L / 2))


@pytest.mark.parametrize("threads", [1, 2])
def test_forces_equal_brute_force_pair_sum(rng, threads):
    # the fused one-thread sweep and the two-region parallel path against a direct O(N^2) sum of eq. 17
    import numba

    from dem.contact import dashpot_prefactor

    if numba.config.NUMBA_NUM_THREADS < threads:
        pytest.skip("not enough threads")
    numba.set_num_threads(threads)
    try:
        n, L, gd, t = 400, (7.0, 6.5, 7.5), 0.8, 2.3
        geo = Geometry(*L, periodic_y=True, lees_edwards=True, gammadot=gd)
        pos = rng.random((n, 3)) * np.array(L)
        vel = rng.normal(size=(n, 3))
        kn, e = 1e4, 0.8
        s = make_system(pos, vel, geo, k_n=kn, e=e, skin=0.2)
        s.t = t
        s.rebuild(sort=True)
        s._initial_forces()
        shift = geo.le_shift(t)
        want = np.zeros((n, 3))
        c = dashpot_prefactor(e) * math.sqrt(kn * 0.5)
        for i in range(n):
            d = s.pos - s.pos[i]
            dv = s.vel - s.vel[i]
            sy = -np.floor(d[:, 1] / L[1] + 0.5)
            d[:, 1] += sy * L[1]
            d[:, 0] += sy * shift
            dv[:, 0] += sy * geo.shear_velocity
            d[:, 0] -= np.floor(d[:, 0] / L[0] + 0.5) * L[0]
            d[:, 2] -= np.floor(d[:, 2] / L[2] + 0.5) * L[2]
            r = np.linalg.norm(d, axis=1)
            hit = (r < 1.0) & (np.arange(n) != i)
            nv = d[hit] / r[hit, None]
            fn = kn * (1.0 - r[hit]) - c * np.sum(dv[hit] * nv, axis=1)
            want[i] = -(fn[:, None] * nv).sum(axis=0)
        assert np.count_nonzero(np.abs(want).sum(axis=1)) > n // 2  # a dense, overlapping configuration
        np.testing.assert_allclose(s.force, want, rtol=1e-9, atol=1e-9 * np.abs(want).max())
    finally:
        numba.set_num_threads(1)
