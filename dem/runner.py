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
    SERIES,
    Progress,
    Result,
    averaging_start,
    check_budget,
    chunk_plan,
    sample_loop,
    summarise,
    write_outputs,
)
from .sampling import set_threads as _set_threads  # noqa: F401  (dem.cli's name for it)
from .scenes import Built, Common, build
from .version import __version__


def estimate_cost(p: Common) -> tuple[int, int, int]:
    """(particles, steps, particle-steps) of a run, without building it."""
    b = build(p)
    n = b.system.n
    steps = b.total_steps + b.elastic_steps
    return n, steps, n * steps


def run(
    p: Common,
    out: str | Path | None = None,
    progress: bool = False,
    restart: str | Path | None = None,
    stop_after_chunks: int | None = None,
    checkpoint_wall_s: float | None = None,
    built: Built | None = None,
) -> Result:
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
    threads = _set_threads(p.threads, getattr(p, "particles", 0))  # every scene has particles; Common does not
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
        print(
            f"dem: {p.scene}: {s.n} particles x {sum(plan)} steps = {total_ps:.3g} particle-steps "
            f"(roughly {est:.0f} s at {ASSUMED_RATE:.0e} particle-steps/s per thread)",
            file=_sys.stderr,
        )
    avg_chunk0 = averaging_start(p, n_el_chunks, len(plan) - n_el_chunks)
    state: dict[str, list] = {k: [] for k in SERIES}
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
        for k in state:  # a checkpoint written before a series was recorded continues it with NaN
            state[k] = list(arrays["ser_" + k]) if "ser_" + k in arrays else [float("nan")] * len(arrays["ser_t"])
        n_prof = int(meta["n_prof"])
        prof_acc = {k[5:]: v for k, v in arrays.items() if k.startswith("prof_")}
        frame_entries = meta.get("frames") or []
    frames = FrameWriter(outp, entries=frame_entries) if (outp is not None and p.frames > 0) else None
    bar = Progress(float(sum(plan)) * s.dt, progress)
    eng = _DemChunks(
        p, b, plan, n_el_chunks, start, frames, outp, state, prof_acc, checkpoint_wall_s, stop_after_chunks
    )
    n_prof, t_avg0 = sample_loop(eng, p, range(start, len(plan)), avg_chunk0, state, prof_acc, bar, n_prof, t_avg0)
    done_chunks = eng.done_chunks
    ps_timed, t_timed = eng.ps_timed, eng.t_timed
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


class _DemChunks:
    """The bundled DEM as a sampling engine (sampling.Engine): steps each chunk of the plan (frames written on
    the way, the plane-shear phase set first), and checkpoints at chunk boundaries when due."""

    def __init__(
        self,
        p,
        b: Built,
        plan: list[int],
        n_el_chunks: int,
        start: int,
        frames,
        outp,
        state: dict,
        prof_acc: dict,
        checkpoint_wall_s: float | None,
        stop_after_chunks: int | None,
    ) -> None:
        self.p, self.b, self.s, self.plan, self.n_el, self.start = p, b, b.system, plan, n_el_chunks, start
        self.frames, self.outp, self.state, self.prof_acc = frames, outp, state, prof_acc
        self.checkpoint_wall_s, self.stop_after_chunks = checkpoint_wall_s, stop_after_chunks
        self.ps_timed = 0
        self.t_timed = 0.0
        self.step_at = sum(plan[:start])
        # the uninterrupted run's next frame and checkpoint
        self.next_frame = -(-self.step_at // p.frames) * p.frames if p.frames else self.step_at
        self.next_ckpt = (self.step_at // p.checkpoint_every + 1) * p.checkpoint_every if p.checkpoint_every else None
        self.last_ckpt_wall = time.perf_counter()
        self.done_chunks = start

    def window_start(self) -> float:
        self.s.reset_contact_stats()
        return self.s.t

    def chunk(self, ci: int):
        s, p = self.s, self.p
        self.b.set_phase(ci >= self.n_el)  # plane shear's phases are the scene's (dem.scenes.Built)
        nst = self.plan[ci]
        while nst > 0:
            todo = nst
            if self.frames is not None:
                if self.step_at >= self.next_frame:
                    self.frames.write(s.t, s.pos, s.vel, s.radius, s.ids, s.free)
                    self.next_frame += p.frames
                todo = min(todo, max(1, self.next_frame - self.step_at))
            c0 = time.perf_counter()
            s.run(todo)
            dtw = time.perf_counter() - c0
            if ci > self.start:  # the first chunk carries the compilation (or cache load)
                self.ps_timed += todo * s.n
                self.t_timed += dtw
            self.step_at += todo
            nst -= todo
        return s, s.t

    def after_sample(self, ci: int, n_prof: int, t_avg0: float) -> bool:
        p = self.p
        self.done_chunks = ci + 1
        want_ckpt = self.next_ckpt is not None and self.step_at >= self.next_ckpt
        # the last chunk is followed by the final checkpoint anyway
        wall_due = (
            self.checkpoint_wall_s is not None
            and self.done_chunks < len(self.plan)
            and time.perf_counter() - self.last_ckpt_wall >= self.checkpoint_wall_s
        )
        stop = self.stop_after_chunks is not None and self.done_chunks - self.start >= self.stop_after_chunks
        if self.outp is not None and (want_ckpt or wall_due or stop):
            _checkpoint(
                self.outp / "checkpoint.npz",
                self.s,
                self.state,
                self.prof_acc,
                n_prof,
                self.done_chunks,
                t_avg0,
                p,
                self.frames,
            )
            self.last_ckpt_wall = time.perf_counter()
            while self.next_ckpt is not None and self.step_at >= self.next_ckpt:
                self.next_ckpt += p.checkpoint_every
        return stop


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
    meta = {
        "scene": p.scene,
        "params": p.to_dict(),
        "chunk": chunk,
        "n_prof": n_prof,
        "t_avg0": t_avg0 if math.isfinite(t_avg0) else None,
        "version": __version__,
        "frames": [list(entry) for entry in frames.entries] if frames is not None else [],
    }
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
    for k in state:  # one sample per chunk done, in every series (slip: absent from the older checkpoints)
        if k == "slip" and "ser_slip" not in arrays:
            continue
        if ("ser_" + k) not in arrays or len(arrays["ser_" + k]) != chunk:
            raise CheckpointError(f"checkpoint {path} has an incomplete series {k!r}")
    if not isinstance(meta.get("n_prof"), int):
        raise CheckpointError(f"checkpoint {path} lacks n_prof")
    return chunk
