"""Run a scene: chunked stepping, probes, averages with error bars, output files, checkpoint/restart.

The run is a fixed list of chunks (one probe sample each), so a restart from a checkpoint taken
between chunks continues with exactly the same steps as the uninterrupted run.
"""
from __future__ import annotations

import json
import math
import sys as _sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .version import __version__
from .contact import dashpot_prefactor
from .output import CheckpointError, FrameWriter, dumps, load_checkpoint, save_checkpoint, write_csv, write_json
from .probes import (block_average, contact_stats, slice_profiles, snapshot, steady_since, steady_state_test,
                     wall_forces)
from .scenes import SCENES, Built, Common, Cooling, PlaneShear, SimpleShear, build, g0_torquato, haff

ASSUMED_RATE = 1.0e7  # particle-steps/s per thread measured here (one thread), for the cost estimate only


@dataclass
class Result:
    scene: str
    T_star: float
    T_star_err: float
    p_star: float
    p_star_err: float
    tau_star: float
    tau_star_err: float
    tc_ratio: float
    t_dem: float
    t_dem_measured: float
    elastic_fraction: float
    collision_frequency: float    # collisions per particle per unit time (x 1/gammadot where sheared)
    steady: bool
    particle_steps: int
    particle_steps_per_s: float
    wall_s: float
    out: str | None
    resumed_from_chunk: int = 0   # the chunk a restart continued from (0: a fresh run); not physics
    chunks: int = 0               # probe chunks in the run's plan
    params: dict = field(default_factory=dict)
    info: dict = field(default_factory=dict)
    series: dict = field(default_factory=dict, repr=False)
    profiles: dict = field(default_factory=dict, repr=False)

    def summary(self) -> dict[str, Any]:
        keys = ("scene", "T_star", "T_star_err", "p_star", "p_star_err", "tau_star", "tau_star_err", "tc_ratio",
                "t_dem", "t_dem_measured", "elastic_fraction", "collision_frequency", "steady", "particle_steps",
                "particle_steps_per_s", "wall_s", "out", "resumed_from_chunk", "chunks")
        d = {k: getattr(self, k) for k in keys}
        d.update({k: v for k, v in self.info.items() if k in ("phi", "phi_box", "kn", "dt", "n_free", "n_wall",
                                                              "haff_max_dev", "steady_detail", "wall_lattice",
                                                              "t_dem_min", "contacts_ended", "wall_contacts_ended",
                                                              "t_dem_measured_wall", "tc_ratio_wall", "steady_since", "t_avg0")})
        return d


def _set_threads(n: int) -> int:
    import warnings

    import numba
    most = numba.config.NUMBA_NUM_THREADS
    if int(n) > most:  # said, not silent: the run's cost estimate and its metadata use the count that runs
        warnings.warn(f"threads={int(n)} is more than numba's {most} (NUMBA_NUM_THREADS, the cores here): "
                      f"running {most} threads")
    n = max(1, min(int(n), most))
    numba.set_num_threads(n)
    return n


class _Progress:
    """Progress on stderr: a rich bar on a terminal, otherwise a line every 10 %."""

    def __init__(self, total_t: float, enabled: bool) -> None:
        self.enabled = enabled
        self.total = total_t
        self.bar = None
        self.next_pct = 10
        self.t0 = time.perf_counter()
        if enabled and _sys.stderr.isatty():
            from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn
            self.bar = Progress(TextColumn("t = {task.fields[t]:.4g} s"), BarColumn(), TextColumn("{task.percentage:>5.1f}%"),
                                TimeRemainingColumn(), transient=True)
            self.bar.start()
            self.task = self.bar.add_task("dem", total=total_t, t=0.0)

    def update(self, t: float) -> None:
        if not self.enabled:
            return
        if self.bar is not None:
            self.bar.update(self.task, completed=t, t=t)
            return
        pct = 100.0 * t / self.total if self.total > 0 else 100.0
        if pct >= self.next_pct:
            el = time.perf_counter() - self.t0
            left = el * (100.0 - pct) / max(pct, 1e-9)
            print(f"dem: t = {t:.4g} s ({pct:.0f} %), about {left:.0f} s left", file=_sys.stderr)
            while self.next_pct <= pct:
                self.next_pct += 10

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def check_budget(p: Common, particles: int, steps: int, threads: int = 1) -> None:
    """ValueError, before any step, when particles x steps exceeds p.max_particle_steps (saying how to raise it)."""
    total_ps = particles * steps
    if total_ps <= p.max_particle_steps:
        return
    hours = total_ps / (ASSUMED_RATE * max(1, threads)) / 3600.0
    raise ValueError(f"max_particle_steps={p.max_particle_steps:g} is below the run's cost: {particles} particles x "
                     f"{steps} steps = {total_ps:.3g} particle-steps (about {hours:.3g} h at {ASSUMED_RATE:.0e} "
                     f"particle-steps/s per thread); to run it anyway raise the budget: --set "
                     f"max_particle_steps={10.0 ** math.ceil(math.log10(total_ps)):.0e} (Python: max_particle_steps=...)")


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
    n_el_chunks = 0
    nsamp = int(p.samples)
    if b.elastic_steps > 0:
        n_el_chunks = max(1, min(nsamp // 10, b.elastic_steps))
    el_chunk = b.elastic_steps // n_el_chunks if n_el_chunks else 0
    n_chunks = min(nsamp, b.total_steps)
    chunk = b.total_steps // n_chunks
    plan = [el_chunk] * n_el_chunks + [chunk] * (n_chunks - 1) + [b.total_steps - chunk * (n_chunks - 1)]
    total_ps = s.n * int(sum(plan))
    check_budget(p, s.n, int(sum(plan)), threads)
    if progress or total_ps > 1e9:
        est = total_ps / (ASSUMED_RATE * threads)
        print(f"dem: {p.scene}: {s.n} particles x {sum(plan)} steps = {total_ps:.3g} particle-steps "
              f"(roughly {est:.0f} s at {ASSUMED_RATE:.0e} particle-steps/s per thread)", file=_sys.stderr)
    avg_chunk0 = n_el_chunks + int(math.floor(p.avg_from * (n_chunks)))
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
    bar = _Progress(float(sum(plan)) * s.dt, progress)
    ps_timed = 0
    t_timed = 0.0
    step_at = sum(plan[:start])
    next_frame = -(-step_at // p.frames) * p.frames if p.frames else step_at  # the uninterrupted run's next frame
    last_ckpt_wall = time.perf_counter()
    done_chunks = start
    next_ckpt = (step_at // p.checkpoint_every + 1) * p.checkpoint_every if p.checkpoint_every else None
    yc_plane = 0.5 * p.H if isinstance(p, PlaneShear) else 0.0

    def set_phase(ci: int) -> None:
        # plane shear: elastic phase (e = 1, walls at rest), then shear (e, walls at -+U/2, affine reference on)
        if not isinstance(p, PlaneShear):
            return
        shearing = ci >= n_el_chunks
        s.c_pref = dashpot_prefactor(p.e) if shearing else 0.0
        w = s.free == 0
        want = b.wall_velocity if shearing else 0.0
        new_vx = np.where(s.pos[:, 1] > yc_plane, want, -want)
        if np.any(s.vel[w, 0] != new_vx[w]) or (s.geo.gammadot != (b.gammadot if shearing else 0.0)):
            s.vel[w, 0] = new_vx[w]
            s.geo.gammadot = b.gammadot if shearing else 0.0
            s.rebuild(sort=False)  # restart the displacement test in the new reference frame

    for ci in range(start, len(plan)):
        set_phase(ci)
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
    res = _summarise(p, b, s, state, prof_acc, n_prof, avg_chunk0, t_avg0, rate, wall_s, outp)
    res.resumed_from_chunk = start
    res.chunks = len(plan)
    if outp is not None and finished:
        _checkpoint(outp / "checkpoint.npz", s, state, prof_acc, n_prof, len(plan), t_avg0, p, frames)
        _write_outputs(outp, p, b, res, state, threads)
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


def record_sample(s, p, yc_plane: float, t: float, state: dict, prof_acc: dict, averaging: bool) -> int:
    """Probe one state of either engine into the series of `state` (T, the core T, p, tau, energies,
    contacts at time t); plane shear inside the averaging window also adds its slice profiles to
    prof_acc. Returns how many profiles it added (0 or 1)."""
    added = 0
    if isinstance(p, PlaneShear):
        prof = slice_profiles(s, 0.0, p.H, p.slices)
        snap = snapshot(s, gammadot=0.0)
        fl, fu = wall_forces(s, yc_plane)
        A = p.L * p.W
        mid = p.slices // 2
        core = slice(max(0, mid - 2), min(p.slices, mid + 2))
        state["T"].append(float(np.nanmean(prof["T"])))
        state["Tcore"].append(float(np.nanmean(prof["T"][core])))
        state["p"].append(0.5 * (fu[1] - fl[1]) / A)
        state["tau"].append(0.5 * (-fu[0] + fl[0]) / A)
        state["Ekin"].append(1.5 * float(np.nansum(prof["mass"] * prof["T"])))
        if averaging:
            for k in ("ux", "T", "phi"):
                prof_acc[k] = prof_acc.get(k, 0.0) + np.nan_to_num(prof[k])
            prof_acc["y"] = prof["y"]
            added = 1
    else:
        snap = snapshot(s)
        state["T"].append(snap.T)
        state["Tcore"].append(snap.T)
        state["p"].append(snap.p)
        state["tau"].append(snap.tau)
        state["Ekin"].append(snap.E_kin)
    state["t"].append(t)
    state["Eel"].append(snap.E_el)
    state["contacts"].append(snap.contacts)
    return added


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


def _summarise(p, b: Built, s, state, prof_acc, n_prof, avg_chunk0, t_avg0, rate, wall_s, outp) -> Result:
    t = np.asarray(state["t"])
    nb_avg = max(0, avg_chunk0)
    win = slice(nb_avg, None)
    m0 = p.rho * math.pi * p.d ** 3 / 6.0
    info = dict(b.info)
    info["n_free"] = b.n_free
    info["n_wall"] = b.n_wall
    info["t_avg0"] = t_avg0 if math.isfinite(t_avg0) else None  # where the averaging window starts (s)
    cs = contact_stats(s, s.t - t_avg0 if math.isfinite(t_avg0) else float("nan"))
    tdm, freq = cs.t_mean, cs.frequency
    info["contacts_ended"] = cs.count
    if b.n_wall:  # wall contacts (m_eff = m, so longer) are kept out of t'_DEM and the frequency
        info["wall_contacts_ended"] = cs.wall_count
        info["t_dem_measured_wall"] = cs.wall_t_mean
        info["tc_ratio_wall"] = cs.wall_t_mean / b.t_dem if math.isfinite(cs.wall_t_mean) else float("nan")
    Eel = np.asarray(state["Eel"])[win]
    Ekin = np.asarray(state["Ekin"])[win]
    with np.errstate(invalid="ignore", divide="ignore"):
        ef = float(np.mean(Eel / (Eel + Ekin))) if Eel.size else float("nan")
    profiles: dict = {}
    if isinstance(p, Cooling):
        T = np.asarray(state["T"])
        tE0 = b.info["t_E0"]
        pred = haff(t / tE0, p.e)
        ratio = T / p.T0
        info["haff_max_dev"] = float(np.max(np.abs(ratio / pred - 1.0))) if T.size else float("nan")
        Ts, Terr = float(ratio[-1]), float(ratio[-1] * math.sqrt(2.0 / (3.0 * b.n_free)))
        ps = pe = ts = te = float("nan")
        steady = False
        freq_s = freq
    else:
        gd = b.gammadot
        Tsc = (gd * p.d) ** 2
        ssc = p.rho * p.d ** 2 * gd ** 2
        key = "Tcore" if isinstance(p, PlaneShear) else "T"
        Tw = np.asarray(state[key])[win] / Tsc
        Ts, Terr = block_average(Tw)
        ps, pe = block_average(np.asarray(state["p"])[win] / ssc)
        ts, te = block_average(np.asarray(state["tau"])[win] / ssc)
        st = steady_state_test(Tw)
        steady = bool(st["steady"])
        info["steady_detail"] = st
        # how long the run had to relax: from this time on (run clock, s) every later window is steady
        sheared = t > b.elastic_steps * s.dt
        info["steady_since"] = steady_since(t[sheared], np.asarray(state[key])[sheared])
        freq_s = freq / gd
        if isinstance(p, PlaneShear) and n_prof:
            profiles = {k: (v / n_prof if k != "y" else v) for k, v in prof_acc.items()}
            profiles["T_star"] = profiles["T"] / Tsc
            profiles["ux_over_U"] = profiles["ux"] / p.U
    return Result(scene=p.scene, T_star=Ts, T_star_err=Terr, p_star=ps, p_star_err=pe, tau_star=ts, tau_star_err=te,
                  tc_ratio=tdm / b.t_dem if math.isfinite(tdm) else float("nan"), t_dem=b.t_dem, t_dem_measured=tdm,
                  elastic_fraction=ef, collision_frequency=freq_s, steady=steady,
                  particle_steps=int(s.steps) * s.n, particle_steps_per_s=rate, wall_s=wall_s,
                  out=str(outp) if outp is not None else None, params=p.to_dict(), info=info,
                  series={k: np.asarray(v) for k, v in state.items()}, profiles=profiles)


def _write_outputs(outp: Path, p, b: Built, res: Result, state, threads: int) -> None:
    import platform
    import numba
    meta = {"scene": p.scene, "version": __version__, "params": p.to_dict(), "seed": p.seed, "threads": threads,
            "derived": b.info, "result": res.summary(), "wall_s": res.wall_s,
            "numba": numba.__version__, "numpy": np.__version__, "python": platform.python_version(),
            "host": platform.node(), "created_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "files": {"timeseries": "timeseries.csv", "profiles": "profiles.csv" if res.profiles else None,
                      "checkpoint": "checkpoint.npz", "frames": f"particles.pvd" if p.frames else None}}
    write_json(outp / "metadata.json", meta)
    ser = res.series
    cols: dict = {"t": ser["t"]}
    if b.gammadot > 0:
        gd = b.gammadot
        cols["strain"] = ser["t"] * gd
        cols["T_star"] = ser["T"] / (gd * p.d) ** 2
        if isinstance(p, PlaneShear):
            cols["T_core_star"] = ser["Tcore"] / (gd * p.d) ** 2
        ssc = p.rho * p.d ** 2 * gd ** 2
        cols["p_star"] = ser["p"] / ssc
        cols["tau_star"] = ser["tau"] / ssc
    else:
        cols["T"] = ser["T"]
        cols["T_over_T0"] = ser["T"] / p.T0
        cols["t_over_tE0"] = ser["t"] / b.info["t_E0"]
        cols["haff"] = haff(ser["t"] / b.info["t_E0"], p.e)
        cols["p"] = ser["p"]
    Eel, Ekin = ser["Eel"], ser["Ekin"]
    with np.errstate(invalid="ignore", divide="ignore"):
        cols["elastic_fraction"] = Eel / (Eel + Ekin)
    cols["contacts"] = ser["contacts"]
    write_csv(outp / "timeseries.csv", cols)
    if res.profiles:
        pr = res.profiles
        write_csv(outp / "profiles.csv", {"y": pr["y"], "y_over_H": pr["y"] / p.H, "ux": pr["ux"],
                                          "ux_over_U": pr["ux_over_U"], "T": pr["T"], "T_star": pr["T_star"],
                                          "phi": pr["phi"]})
