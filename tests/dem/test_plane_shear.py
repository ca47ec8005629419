"""Plane shear between glued-particle walls: wall construction, no leaks, shear profile, wall stresses."""
from __future__ import annotations

import numpy as np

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
    r = np.sqrt((d ** 2).sum(-1)) + np.eye(350)
    assert r.min() > 0.0079 and np.sort(r, axis=1)[:, 5].max() < 1.05 * 0.008
    b = build(PlaneShear(particles=7500, time=0.01, elastic_time=0.0))
    assert b.n_free == 6805 and b.n_wall == 700
    assert abs(b.info["phi_box"] - 0.456) < 0.001


def test_small_plane_shear_runs_and_shears(tmp_path):
    p = PlaneShear(particles=700, wall_count=0, L=0.08, H=0.08, W=0.06, kstar=2e3, time=3.0, elastic_time=0.2,
                   samples=60, slices=8, e=0.9)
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
