"""Plane shear between glued-particle walls: wall construction, no leaks, shear profile, wall stresses."""

from __future__ import annotations

import math

import numpy as np
import pytest

import dem
from dem.boundaries import wall_layer
from dem.scenes import PlaneShear, build


def test_paper_walls_and_counts():
    w = wall_layer(0.2, 0.1, 0.008, 0.0)
    assert w.shape[0] == 350  # 25 x 14 per wall, 700 in all (the paper's "about 695")
    # nearest wall neighbours no farther apart than ~1.03 d: no gap a particle could pass
    d = w[:, None, [0, 2]] - w[None, :, [0, 2]]
    d[..., 0] -= np.round(d[..., 0] / 0.2) * 0.2
    d[..., 1] -= np.round(d[..., 1] / 0.1) * 0.1
    r = np.sqrt((d**2).sum(-1)) + np.eye(350)
    assert r.min() > 0.0079 and np.sort(r, axis=1)[:, 5].max() < 1.05 * 0.008
    b = build(PlaneShear(particles=7500, time=0.01, elastic_time=0.0))
    assert b.n_free == 6805 and b.n_wall == 700
    assert abs(b.info["phi_box"] - 0.456) < 0.001


def test_small_plane_shear_runs_and_shears(tmp_path):
    p = PlaneShear(
        particles=700,
        wall_count=0,
        L=0.08,
        H=0.08,
        W=0.06,
        kstar=2e3,
        time=3.0,
        elastic_time=0.2,
        samples=60,
        slices=8,
        e=0.9,
    )
    r = dem.run(p, out=tmp_path)
    s_free = r.profiles
    assert s_free["ux"][0] < 0 < s_free["ux"][-1]  # the profile follows the walls
    assert np.all(np.diff(s_free["ux"]) > -0.01 * p.U)
    assert r.tau_star > 0 and r.p_star > 0
    assert 0.9 < r.tc_ratio < 3.0
    # nothing leaked through the walls by the end of the run
    from dem.output import load_checkpoint, read_csv

    a, _ = load_checkpoint(tmp_path / "checkpoint.npz")
    free = a["sys_free"] != 0
    assert np.all((a["sys_pos"][free, 1] > 0.0) & (a["sys_pos"][free, 1] < p.H))
    prof = read_csv(tmp_path / "profiles.csv")
    assert len(prof["phi"]) == 8 and np.all(prof["phi"] > 0)


def _overlaps(s) -> set[tuple[int, int]]:
    """Overlapping pairs by brute force over candidate pairs (periodic in x and z), by particle id; wall-wall
    pairs left out. Candidates from a k-d tree on (x, z) only, so y needs no image."""
    from scipy.spatial import cKDTree

    g = s.geo
    xz = np.column_stack([np.mod(s.pos[:, 0], g.Lx), np.mod(s.pos[:, 2], g.Lz)])
    cand = cKDTree(xz, boxsize=(g.Lx, g.Lz)).query_pairs(2.0 * float(s.radius.max()), output_type="ndarray")
    i, j = cand[:, 0], cand[:, 1]
    d = s.pos[j] - s.pos[i]
    d[:, 0] -= np.round(d[:, 0] / g.Lx) * g.Lx
    d[:, 2] -= np.round(d[:, 2] / g.Lz) * g.Lz
    hit = ((d**2).sum(-1) < (s.radius[i] + s.radius[j]) ** 2) & ((s.free[i] != 0) | (s.free[j] != 0))
    a, b = s.ids[i[hit]], s.ids[j[hit]]
    return set(zip(np.minimum(a, b).tolist(), np.maximum(a, b).tolist()))


def test_wall_contacts_are_counted_apart_from_free_ones():
    # every step, brute-force overlaps give each contact's start and end: the counts and mean durations of
    # free-free and free-wall contacts must be exactly what contact_stats reports, across sorted rebuilds
    from dem.probes import contact_stats, walls_first

    p = PlaneShear(
        particles=220,
        wall_count=0,
        L=0.064,
        H=0.048,
        W=0.048,
        kstar=2e3,
        T0=4e-3,
        time=1.0,
        elastic_time=0.0,
        sort_every=1,
    )
    s = build(p).system
    assert walls_first(s.free)
    s.reset_contact_stats()
    wall_ids = set(s.ids[s.free == 0].tolist())
    open_: dict[tuple[int, int], int] = {}
    ended = {"free": [], "wall": []}
    builds0 = s.n_builds
    for step in range(1, 2501):
        s.run(1)
        cur = _overlaps(s)
        for pair in cur:
            open_.setdefault(pair, step)
        for pair in [q for q in open_ if q not in cur]:
            kind = "wall" if (pair[0] in wall_ids or pair[1] in wall_ids) else "free"
            ended[kind].append(step - open_.pop(pair))
    assert s.n_builds > builds0 + 3 and walls_first(s.free)  # the sort kept the walls first
    cs = contact_stats(s, s.t)
    assert len(ended["wall"]) > 20 and len(ended["free"]) > 20
    assert cs.count == len(ended["free"]) and cs.wall_count == len(ended["wall"])
    assert cs.t_mean == pytest.approx(np.mean(ended["free"]) * s.dt, rel=1e-9)
    assert cs.wall_t_mean == pytest.approx(np.mean(ended["wall"]) * s.dt, rel=1e-9)


def test_wall_contact_time_is_that_of_an_infinitely_heavy_partner():
    # m_eff = m against a wall sphere: sqrt(2) t_DEM (model); free-free contacts stay near t_DEM (dilute)
    p = PlaneShear(
        particles=300,
        wall_count=0,
        L=0.064,
        H=0.064,
        W=0.048,
        kstar=2e3,
        time=2.0,
        elastic_time=0.2,
        samples=20,
        slices=4,
        e=0.9,
    )
    r = dem.run(p)
    assert r.info["wall_contacts_ended"] > 50 and r.info["contacts_ended"] > 50
    assert 0.95 < r.tc_ratio < 1.15
    assert abs(r.info["tc_ratio_wall"] / math.sqrt(2.0) - 1.0) < 0.1
    since = r.summary()["steady_since"]  # NaN (not shown steady) or a time inside the shear phase
    assert math.isnan(since) or p.elastic_time <= since <= p.elastic_time + p.time


@pytest.mark.parametrize("lattice", ["staggered", "square", "random"])
def test_wall_lattices(lattice):
    from dem.boundaries import largest_hole

    d = 0.008
    rng = np.random.default_rng(2)
    w = wall_layer(0.2, 0.1, d, 0.0, lattice, 347, rng)
    assert w.shape[0] == (347 if lattice == "random" else 350)
    assert np.all(w[:, 1] == 0.0) and np.all((w[:, 0] >= 0) & (w[:, 0] < 0.2) & (w[:, 2] >= 0) & (w[:, 2] < 0.1))
    xs = np.unique(np.round(w[:, 0] / d, 6))
    if lattice == "square":
        assert xs.size == 25  # every row at the same x: no stagger
    if lattice == "staggered":
        assert xs.size == 50
    # the largest hole against its exact value on the lattices (grid bound: at most d/20/sqrt(2) above)
    hole = largest_hole(w[:, [0, 2]], 0.2, 0.1, d)
    az = 0.1 / 14
    exact = {
        "square": 0.5 * math.hypot(d, az),
        # staggered: circumradius of the triangle with sides d, l, l (l = hypot(d/2, az))
        "staggered": math.hypot(0.5 * d, az) ** 2 / (2.0 * az),
    }
    if lattice in exact:
        assert exact[lattice] <= hole <= exact[lattice] + d / 20 / math.sqrt(2) + 1e-12
    assert hole < 0.9 * d  # no free sphere can reach the plane


def test_random_walls_hold_the_paper_count_and_nothing_leaks(tmp_path):
    b = build(PlaneShear(particles=7500, wall_lattice="random", time=0.01, elastic_time=0.0))
    assert b.n_wall == 695 and b.n_free == 6805 and b.info["wall_particles_per_wall"] == [347, 348]
    assert b.system.n == 7500
    again = build(PlaneShear(particles=7500, wall_lattice="random", time=0.01, elastic_time=0.0))
    assert np.array_equal(again.system.pos, b.system.pos)  # the seed decides the wall
    p = PlaneShear(
        particles=480,
        wall_count=130,
        wall_lattice="random",
        L=0.08,
        H=0.08,
        W=0.048,
        kstar=2e3,
        time=2.0,
        elastic_time=0.2,
        samples=20,
        slices=4,
        T0=4e-3,
    )
    r = dem.run(p, out=tmp_path)
    assert r.info["n_wall"] == 130  # about the paper's 1.1 wall spheres per d^2
    from dem.output import load_checkpoint

    a, _ = load_checkpoint(tmp_path / "checkpoint.npz")
    free = a["sys_free"] != 0
    assert np.all((a["sys_pos"][free, 1] > 0.0) & (a["sys_pos"][free, 1] < p.H))
    assert r.profiles["ux"][0] < 0 < r.profiles["ux"][-1]


def test_a_random_wall_with_holes_is_refused():
    with pytest.raises(
        ValueError, match="wall_count=60 with wall_lattice=random: a random wall of 30 spheres leaves a hole"
    ):
        build(PlaneShear(particles=1000, wall_count=60, wall_lattice="random", time=0.01))
    # 2.5 per d^2 per wall: more than random addition at 3/4 d can place (about 1.2 per d^2)
    with pytest.raises(ValueError, match="wall_count=300 with wall_lattice=random: random addition"):
        build(PlaneShear(particles=700, wall_count=300, wall_lattice="random", L=0.08, W=0.048, time=0.01))
    with pytest.raises(
        ValueError, match="wall_lattice = 'hex' is out of range: allowed one of staggered, square, random"
    ):
        PlaneShear(wall_lattice="hex")
