"""Checkpoint and restart continue bit-identically; runs are deterministic (also across thread counts)."""
from __future__ import annotations

import numpy as np
import pytest

import dem
from dem.output import load_checkpoint
from dem.scenes import PlaneShear, SimpleShear, build


def _final(out):
    arrays, _ = load_checkpoint(out / "checkpoint.npz")
    order = np.argsort(arrays["sys_ids"])
    return arrays["sys_pos"][order], arrays["sys_vel"][order], float(arrays["sys_t"])


def test_system_checkpoint_bit_identical():
    p = SimpleShear(phi=0.45, particles=300, kstar=1e4, strain=1.0)
    a = build(p).system
    a.run(700)
    state = {k: np.copy(v) for k, v in a.state_dict().items()}
    a.run(1500)
    b = build(p).system
    b.load_state(state)
    b.run(1500)
    assert a.n_builds > 3
    assert np.array_equal(a.pos, b.pos) and np.array_equal(a.vel, b.vel) and a.t == b.t


@pytest.mark.parametrize("scene", ["shear", "plane"])
def test_run_restart_bit_identical(tmp_path, scene):
    if scene == "shear":
        p = SimpleShear(phi=0.4, particles=300, kstar=1e4, strain=2.0, samples=20)
    else:
        # a small plane-shear box (the elastic phase, then shear across the phase switch)
        p = PlaneShear(particles=260, wall_count=0, L=0.08, H=0.08, W=0.05, kstar=2e3, time=0.5,
                       elastic_time=0.1, samples=20)
    full = tmp_path / "full"
    r_full = dem.run(p, out=full)
    part = tmp_path / "part"
    dem.run(p, out=part, stop_after_chunks=7)
    r_rest = dem.run(p, out=part, restart=part / "checkpoint.npz")
    pa, va, ta = _final(full)
    pb, vb, tb = _final(part)
    assert ta == tb
    assert np.array_equal(pa, pb) and np.array_equal(va, vb)
    assert r_full.T_star == r_rest.T_star


@pytest.mark.parametrize("threads", [1, 2])
def test_deterministic_for_a_thread_count(threads):
    import numba
    if numba.config.NUMBA_NUM_THREADS < threads:
        pytest.skip("not enough threads")
    p = SimpleShear(phi=0.5, particles=400, kstar=1e4, strain=0.5, samples=10, threads=threads)
    r1 = dem.run(p)
    r2 = dem.run(p)
    assert r1.T_star == r2.T_star and r1.p_star == r2.p_star and r1.tau_star == r2.tau_star
    numba.set_num_threads(1)
