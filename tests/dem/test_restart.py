"""Checkpoint and restart continue bit-identically; runs are deterministic: bit-identical for a given thread
count (also between processes), and 1 and 2 threads agree to round-off (they then diverge chaotically).
"""

from __future__ import annotations

from pathlib import Path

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
    p = SimpleShear(d=1.0, rho=1.0, phi=0.45, particles=300, kstar=1e4, strain=1.0)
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
        p = SimpleShear(d=1.0, rho=1.0, phi=0.4, particles=300, kstar=1e4, strain=2.0, samples=20)
    else:
        # a small plane-shear box (the elastic phase, then shear across the phase switch)
        p = PlaneShear(
            particles=260, wall_count=0, L=0.08, H=0.08, W=0.05, kstar=2e3, time=0.5, elastic_time=0.1, samples=20
        )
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


# a child process per thread count: numba's thread pool is sized once per process (NUMBA_NUM_THREADS)
_THREAD_CHILD = """
import sys
import numba
import numpy as np
from dem.scenes import SimpleShear, build
n = numba.config.NUMBA_NUM_THREADS
numba.set_num_threads(n)
s = build(SimpleShear(d=1.0, rho=1.0, phi=0.5, particles=200, kstar=1e4, strain=1.0, threads=n)).system
out = {"threads": numba.get_num_threads()}
for k, steps in enumerate((200, 1000)):
    s.run(steps)
    order = np.argsort(s.ids)
    out[f"pos{k}"], out[f"vel{k}"] = s.pos[order], s.vel[order]
out["builds"] = s.n_builds
np.savez(sys.argv[1], **out)
"""


def _run_with_threads(threads: int, out: Path) -> dict:
    import os
    import subprocess
    import sys

    env = {**os.environ, "NUMBA_NUM_THREADS": str(threads)}
    done = subprocess.run(
        [sys.executable, "-c", _THREAD_CHILD, str(out)],
        env=env,
        capture_output=True,
        text=True,
        cwd=Path(__file__).resolve().parents[2],
        timeout=900,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    with np.load(out) as f:
        return {k: f[k] for k in f.files}


def test_deterministic_across_processes_and_thread_counts(tmp_path):
    """Two processes with 2 threads: bit-identical; 1 thread against 2: equal to round-off after 1200 steps.

    Measured here: 1 and 2 threads differ by 1.0e-13 d in position and 3.5e-12 in velocity (|v| up to 5.2)
    after these 1200 steps (400 particles: 6e-11 d after 2000 steps, O(d) after 20000: chaos amplifies the
    different summation order). The bounds leave 1000x for that growth; a race or a pair lost between
    thread blocks gives differences of order the overlap (1e-3 d) at once."""
    one = _run_with_threads(1, tmp_path / "t1.npz")
    two = _run_with_threads(2, tmp_path / "t2.npz")
    again = _run_with_threads(2, tmp_path / "t2b.npz")
    assert int(one["threads"]) == 1 and int(two["threads"]) == 2
    assert int(two["builds"]) > 2  # the neighbour list was rebuilt (and re-sorted) in the compared stretch
    for k in ("pos0", "vel0", "pos1", "vel1"):
        assert np.array_equal(two[k], again[k]), k
    d = 1.0
    assert np.max(np.abs(one["pos1"] - two["pos1"])) < 1e-10 * d
    assert np.max(np.abs(one["vel1"] - two["vel1"])) < 1e-10 * np.max(np.abs(two["vel1"]))


def test_result_does_not_depend_on_when_checkpoints_are_written(tmp_path):
    """A checkpoint after every chunk (wall interval 0) only reads the state: same trajectory, same series."""
    p = SimpleShear(d=1.0, rho=1.0, phi=0.4, particles=200, kstar=1e4, strain=1.0, samples=20)
    quiet = dem.run(p, out=tmp_path / "quiet")
    busy = dem.run(p, out=tmp_path / "busy", checkpoint_wall_s=0.0)
    pa, va, ta = _final(tmp_path / "quiet")
    pb, vb, tb = _final(tmp_path / "busy")
    assert ta == tb and np.array_equal(pa, pb) and np.array_equal(va, vb)
    assert (tmp_path / "quiet" / "timeseries.csv").read_bytes() == (tmp_path / "busy" / "timeseries.csv").read_bytes()
    assert (quiet.T_star, quiet.p_star, quiet.tau_star) == (busy.T_star, busy.p_star, busy.tau_star)
    assert (quiet.resumed_from_chunk, quiet.chunks) == (0, 20)


def test_restart_records_its_chunk_and_continues_frames(tmp_path):
    """A restart says where it continued from; particle frames keep the uninterrupted run's steps and numbering."""
    p = SimpleShear(d=1.0, rho=1.0, phi=0.4, particles=100, kstar=1e4, strain=0.5, samples=10, frames=200)
    dem.run(p, out=tmp_path / "full")
    dem.run(p, out=tmp_path / "part", stop_after_chunks=4)
    resumed = dem.run(p, out=tmp_path / "part", restart=tmp_path / "part" / "checkpoint.npz")
    assert (resumed.resumed_from_chunk, resumed.chunks) == (4, 10)
    assert (tmp_path / "full" / "particles.pvd").read_text() == (tmp_path / "part" / "particles.pvd").read_text()
    assert sorted(f.name for f in (tmp_path / "full" / "frames").iterdir()) == sorted(
        f.name for f in (tmp_path / "part" / "frames").iterdir()
    )


def test_unusable_checkpoint_is_refused_before_any_step(tmp_path):
    from dem.output import CheckpointError

    p = SimpleShear(d=1.0, rho=1.0, phi=0.4, particles=100, kstar=1e4, strain=0.3, samples=10)
    dem.run(p, out=tmp_path / "a", stop_after_chunks=3)
    ckpt = tmp_path / "a" / "checkpoint.npz"
    with pytest.raises(CheckpointError, match="other parameters"):
        dem.run(
            SimpleShear(d=1.0, rho=1.0, phi=0.4, particles=100, kstar=1e4, strain=0.3, samples=10, seed=2), restart=ckpt
        )
    ckpt.write_bytes(ckpt.read_bytes()[: ckpt.stat().st_size // 2])  # a torn file (not a rename: never ours)
    with pytest.raises(CheckpointError, match="unreadable"):
        dem.run(p, restart=ckpt)
    ckpt.write_text("not a checkpoint")
    with pytest.raises(CheckpointError, match="unreadable"):
        dem.run(p, restart=ckpt)


def test_failed_checkpoint_write_keeps_the_old_one_and_no_temporary(tmp_path, monkeypatch):
    import errno

    from dem import output

    path = tmp_path / "checkpoint.npz"
    output.save_checkpoint(path, {"x": np.arange(3.0)}, {"chunk": 1})
    before = path.read_bytes()

    def full_disk(*_args, **_kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(output.np, "savez", full_disk)
    with pytest.raises(OSError):
        output.save_checkpoint(path, {"x": np.arange(4.0)}, {"chunk": 2})
    assert path.read_bytes() == before
    assert sorted(f.name for f in tmp_path.iterdir()) == ["checkpoint.npz"]
