"""Run a scene: chunked stepping, probes, averages with error bars, output files, checkpoint/restart.

The run is a fixed list of chunks (one probe sample each), so a restart from a checkpoint taken
between chunks continues with exactly the same steps as the uninterrupted run.
"""
from __future__ import annotations

import json
import math
import sys as _sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from .output import CheckpointError, FrameWriter, dumps, load_checkpoint, save_checkpoint
from .sampling import (
    ASSUMED_RATE,
    Progress,
    Result,
    averaging_start,
    check_budget,
    chunk_plan,
    record_sample,
    summarise,
    write_outputs,
)
from .sampling import set_threads as _set_threads  # noqa: F401  (dem.cli's name for it)
from .scenes import Built, Common, PlaneShear, build
from .version import __version__


def estimate_cost(p: Common) -> tuple[int, int, int]:
    """(particles, steps, particle-steps) of a run, without building it."""
    b = build(p)
    n = b.system.n
    steps = b.total_steps + b.elastic_steps
    return n, steps, n * steps


def run(p: Common, out: str | Path | None = None, progress: bool = False, restart: str | Path | None = None,
        stop_after_chunks: int | None = None, checkpoint_wall_s: float | None = None,
        built: Built | None = None) -> Result:
    """Run scene parameters p; write files into out (if given) and return the averaged Result.

    restart: a checkpoint.npz written by an earlier run of the same parameters; it continues bit-identically.
        CheckpointError (a ValueError) if the file is unreadable or was written by other parameters or
        another version, before any step is taken.
    stop_after_chunks: end early (for checkpoint tests) after this many probe chunks.
    checkpoint_wall_s: also checkpoint at the first chunk boundary after this many wall-clock seconds since
        the last checkpoint (None: only `p.checkpoint_every` and the end). Checkpoints only read the state,
        at chunk boundaries, so the results do not depend on when they were written.
    built: build(p), not yet stepped, where the caller made it already (the command line does, to refuse a
        bad dt before anything runs); None: built here.
    """
    wall0 = time.perf_counter()
    threads = _set_threads(p.threads)
    b = build(p) if built is None else built
    s = b.system
    outp = Path(out) if out is not None else None
    if outp is not None:
        outp.mkdir(parents=True, exist_ok=True)
    plan, n_el_chunks = chunk_plan(p, b)
    total_ps = s.n * int(sum(plan))
    check_budget(p, s.n, int(sum(plan)), threads)
    if progress or total_ps > 1e9:
        est = total_ps / (ASSUMED_RATE * threads)
        print(f"dem: {p.scene}: {s.n} particles x {sum(plan)} steps = {total_ps:.3g} particle-steps "
              f"(roughly {est:.0f} s at {ASSUMED_RATE:.0e} particle-steps/s per thread)", file=_sys.stderr)
    avg_chunk0 = averaging_start(p, n_el_chunks, len(plan) - n_el_chunks)
    state: dict[str, list] = {"t": [], "T": [], "p": [], "tau": [], "Eel": [], "Ekin": [], "contacts": [],
                              "Tcore": []}
    prof_acc: dict[str, np.ndarray] = {}
    n_prof = 0
    start = 0
    t_avg0 = float("nan")
    frame_entries: list = []
    if restart is not None:
        arrays, meta = load_checkpoint(Path(restart))
        start = _check_restart(Path(restart), arrays, meta, p, len(plan), state)
        sysd = {k[4:]: v for k, v in arrays.items() if k.startswith("sys_")}
        try:
            s.load_state(sysd)
        except (KeyError, ValueError, TypeError) as exc:
            raise CheckpointError(f"checkpoint {restart} lacks the system state ({type(exc).__name__}: {exc})") from exc
        t_avg0 = float(meta["t_avg0"]) if meta.get("t_avg0") is not None else float("nan")
        for k in state:
            state[k] = list(arrays["ser_" + k])
        n_prof = int(meta["n_prof"])
        prof_acc = {k[5:]: v for k, v in arrays.items() if k.startswith("prof_")}
        frame_entries = meta.get("frames") or []
    frames = FrameWriter(outp, entries=frame_entries) if (outp is not None and p.frames > 0) else None
    bar = Progress(float(sum(plan)) * s.dt, progress)
    ps_timed = 0
    t_timed = 0.0
    step_at = sum(plan[:start])
    next_frame = -(-step_at // p.frames) * p.frames if p.frames else step_at  # the uninterrupted run's next frame
    last_ckpt_wall = time.perf_counter()
    done_chunks = start
    next_ckpt = (step_at // p.checkpoint_every + 1) * p.checkpoint_every if p.checkpoint_every else None
    yc_plane = 0.5 * p.H if isinstance(p, PlaneShear) else 0.0

    for ci in range(start, len(plan)):
        b.set_phase(ci >= n_el_chunks)  # plane shear's phases are the scene's (dem.scenes.Built)
        if ci == avg_chunk0 and not math.isfinite(t_avg0):
            s.reset_contact_stats()
            t_avg0 = s.t
        nst = plan[ci]
        while nst > 0:
            todo = nst
            if frames is not None:
                if step_at >= next_frame:
                    frames.write(s.t, s.pos, s.vel, s.radius, s.ids, s.free)
                    next_frame += p.frames
                todo = min(todo, max(1, next_frame - step_at))
            c0 = time.perf_counter()
            s.run(todo)
            dtw = time.perf_counter() - c0
            if ci > start:  # the first chunk carries the compilation (or cache load)
                ps_timed += todo * s.n
                t_timed += dtw
            step_at += todo
            nst -= todo
        n_prof += record_sample(s, p, yc_plane, s.t, state, prof_acc, averaging=ci >= avg_chunk0)
        bar.update(s.t)
        done_chunks = ci + 1
        want_ckpt = next_ckpt is not None and step_at >= next_ckpt
        # the last chunk is followed by the final checkpoint anyway
        wall_due = (checkpoint_wall_s is not None and done_chunks < len(plan)
                    and time.perf_counter() - last_ckpt_wall >= checkpoint_wall_s)
        stop = stop_after_chunks is not None and done_chunks - start >= stop_after_chunks
        if outp is not None and (want_ckpt or wall_due or stop):
            _checkpoint(outp / "checkpoint.npz", s, state, prof_acc, n_prof, done_chunks, t_avg0, p, frames)
            last_ckpt_wall = time.perf_counter()
            while next_ckpt is not None and step_at >= next_ckpt:
                next_ckpt += p.checkpoint_every
        if stop:
            break
    bar.close()
    finished = stop_after_chunks is None or done_chunks >= len(plan)
    wall_s = time.perf_counter() - wall0
    rate = ps_timed / t_timed if t_timed > 0 else float("nan")
    res = summarise(p, b, s, state, prof_acc, n_prof, avg_chunk0, t_avg0, rate, wall_s, outp)
    res.resumed_from_chunk = start
    res.chunks = len(plan)
    if outp is not None and finished:
        _checkpoint(outp / "checkpoint.npz", s, state, prof_acc, n_prof, len(plan), t_avg0, p, frames)
        write_outputs(outp, p, b, res, state, threads)
    return res


def default_gas(scene: str | None = None, given: Any = None) -> str:
    """The gas judged around a run unless `gas` is given: air (20 C, 1 atm), in every scene.

    Every scene is in SI units (pydriver.theory.scene: d = 8 mm, rho = 2700 kg/m^3 by default, and any d or
    rho given is metres and kg/m^3), so the particles the scene describes are real ones and the air around
    them is judged at the state the run reached. The DEM itself is dry: the check says whether that is a fair
    model of those particles in air. A run meant in reduced units (d = 1 m, rho = 1 kg/m^3 standing for
    numbers without units) says so with gas = none, and gets no verdict instead of a physical one. Until the
    one-scene model, simple shear and cooling defaulted to such reduced units and the air was judged only
    where d, rho or a psd was given; the arguments (scene, given keys) are kept for callers and not used."""
    return "air"


def air_check(result: Result, p: Any, gas: tuple[float, float] | None) -> dict[str, Any]:
    """The dry-granular check (pydriver.theory.material.gas_check) at the T and phi a run reached: the
    simple shear's T, the plane shear's core T (gammadot = U/H), the cooling's final T."""
    from pydriver.theory.material import gas_outputs

    out = result.summary()
    T_star = out.get("T_star")
    finite = T_star is not None and T_star == T_star
    if p.scene == "cooling":
        T = p.T0 * T_star if finite else None  # the cooling's T_star is T/T0 at the end
    else:
        gd = p.gammadot if p.scene == "simple-shear" else p.U / p.H
        T = T_star * (gd * p.d) ** 2 if finite else None
    return gas_outputs(p.d, p.rho, out.get("phi", out.get("phi_box")), p.e, T, gas)


def _checkpoint(path: Path, s, state, prof_acc, n_prof, chunk, t_avg0, p, frames: FrameWriter | None) -> None:
    arrays = {"sys_" + k: v for k, v in s.state_dict().items()}
    arrays.update({"ser_" + k: np.asarray(v, dtype=float) for k, v in state.items()})
    arrays.update({"prof_" + k: np.asarray(v) for k, v in prof_acc.items()})
    meta = {"scene": p.scene, "params": p.to_dict(), "chunk": chunk, "n_prof": n_prof,
            "t_avg0": t_avg0 if math.isfinite(t_avg0) else None, "version": __version__,
            "frames": [list(entry) for entry in frames.entries] if frames is not None else []}
    save_checkpoint(path, arrays, meta)


def _check_restart(path: Path, arrays: dict, meta: dict, p: Common, n_plan: int, state: dict) -> int:
    """The chunk a checkpoint continues from; CheckpointError unless it belongs to this very run."""
    # parameters compared as the checkpoint stored them (JSON), so 0.1 and 0.1 from a file compare equal
    if meta.get("scene") != p.scene or meta.get("params") != json.loads(dumps(p.to_dict())):
        raise CheckpointError(f"checkpoint {path} was written by other parameters")
    if meta.get("version") != __version__:
        raise CheckpointError(f"checkpoint {path} was written by dem {meta.get('version')}, this is {__version__}")
    chunk = meta.get("chunk")
    if not isinstance(chunk, int) or not 0 <= chunk <= n_plan:
        raise CheckpointError(f"checkpoint {path} has chunk {chunk!r}: allowed 0 <= chunk <= {n_plan}")
    for k in state:  # one sample per chunk done, in every series
        if ("ser_" + k) not in arrays or len(arrays["ser_" + k]) != chunk:
            raise CheckpointError(f"checkpoint {path} has an incomplete series {k!r}")
    if not isinstance(meta.get("n_prof"), int):
        raise CheckpointError(f"checkpoint {path} lacks n_prof")
    return chunk


