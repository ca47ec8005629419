"""What both engines share: the chunk plan, the probe samples, the averages and the output files.

dem.runner (the bundled DEM) and dem.lammps (LAMMPS) run a scene as the same fixed list of chunks, one
probe sample each (`chunk_plan`); every sample is a dem System measured by dem's own probes
(`record_sample`), and `summarise` and `write_outputs` make the one Result and the same files from them.
"""

from __future__ import annotations

import math
import sys as _sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from pydriver.theory.walls import profile_wall_slip

from .output import write_csv, write_json
from .probes import block_average, contact_stats, slice_profiles, snapshot, steady_since, steady_state_test, wall_forces
from .scenes import Built, Common, Cooling, PlaneShear, haff
from .version import __version__

ASSUMED_RATE = 1.0e7  # particle-steps/s per thread measured here (one thread), for the cost estimate only


def chunk_plan(p: Common, b: Built) -> tuple[list[int], int]:
    """(steps of each chunk, elastic chunks): a few chunks of the elastic phase (plane shear), then p.samples
    chunks of the run proper, the last taking the remainder."""
    nsamp = int(p.samples)
    n_el = max(1, min(nsamp // 10, b.elastic_steps)) if b.elastic_steps > 0 else 0
    el_chunk = b.elastic_steps // n_el if n_el else 0
    n_chunks = min(nsamp, b.total_steps)
    chunk = b.total_steps // n_chunks
    return [el_chunk] * n_el + [chunk] * (n_chunks - 1) + [b.total_steps - chunk * (n_chunks - 1)], n_el


class Engine(Protocol):
    """What the one sampling loop (`sample_loop`) asks of an engine, chunk by chunk."""

    def window_start(self) -> float:
        """The averaging window begins before the chunk about to run: its start time (and any reset)."""

    def chunk(self, ci: int) -> tuple[Any, float] | None:
        """Run chunk ci; the state to probe (a dem System) and its time, or None when the engine stopped."""

    def after_sample(self, ci: int, n_prof: int, t_avg0: float) -> bool:
        """After chunk ci's sample (checkpoints, ...); True ends the loop early."""


def sample_loop(
    engine: Engine,
    p: Common,
    chunks: range,
    avg_chunk0: int,
    state: dict,
    prof_acc: dict,
    bar: Progress,
    n_prof: int = 0,
    t_avg0: float = float("nan"),
) -> tuple[int, float]:
    """The sampling of both engines: each chunk is run, its end state probed into `state` (and the plane
    shear's profiles inside the averaging window into prof_acc), the progress shown. Returns (profiles
    added in all, the averaging window's start time)."""
    yc_plane = 0.5 * p.H if isinstance(p, PlaneShear) else 0.0
    for ci in chunks:
        if ci == avg_chunk0 and not math.isfinite(t_avg0):
            t_avg0 = engine.window_start()
        got = engine.chunk(ci)
        if got is None:
            break
        s, t = got
        n_prof += record_sample(s, p, yc_plane, t, state, prof_acc, averaging=ci >= avg_chunk0)
        bar.update(t)
        if engine.after_sample(ci, n_prof, t_avg0):
            break
    return n_prof, t_avg0


def averaging_start(p: Common, n_el: int, n_chunks: int) -> int:
    """The first chunk inside the averaging window (after p.avg_from of the run proper)."""
    return n_el + int(math.floor(p.avg_from * n_chunks))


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
    collision_frequency: float  # collisions per particle per unit time (x 1/gammadot where sheared)
    steady: bool
    particle_steps: int
    particle_steps_per_s: float
    wall_s: float
    out: str | None
    resumed_from_chunk: int = 0  # the chunk a restart continued from (0: a fresh run); not physics
    chunks: int = 0  # probe chunks in the run's plan
    params: dict = field(default_factory=dict)
    info: dict = field(default_factory=dict)
    series: dict = field(default_factory=dict, repr=False)
    profiles: dict = field(default_factory=dict, repr=False)

    def summary(self) -> dict[str, Any]:
        keys = (
            "scene",
            "T_star",
            "T_star_err",
            "p_star",
            "p_star_err",
            "tau_star",
            "tau_star_err",
            "tc_ratio",
            "t_dem",
            "t_dem_measured",
            "elastic_fraction",
            "collision_frequency",
            "steady",
            "particle_steps",
            "particle_steps_per_s",
            "wall_s",
            "out",
            "resumed_from_chunk",
            "chunks",
        )
        d = {k: getattr(self, k) for k in keys}
        d.update(
            {
                k: v
                for k, v in self.info.items()
                if k
                in (
                    "phi",
                    "phi_box",
                    "kn",
                    "dt",
                    "n_free",
                    "n_wall",
                    "haff_max_dev",
                    "steady_detail",
                    "wall_lattice",
                    "t_dem_min",
                    "contacts_ended",
                    "wall_contacts_ended",
                    "t_dem_measured_wall",
                    "tc_ratio_wall",
                    "steady_since",
                    "slip",
                    "slip_err",
                    "t_avg0",
                )
            }
        )
        return d


#: threads = 0 (auto) runs one thread below this many particles and every core from there: on the idle
#: 2-core machine two threads were 0.84x of one at N = 5000, 1.04x at 1e4, 1.4x at 2e4 (docs/dem.md)
AUTO_THREADS_FROM = 10_000


def auto_threads(n: int, particles: int, most: int) -> int:
    """The thread count a run uses: n, or for n = 0 (auto) one thread below AUTO_THREADS_FROM particles and
    `most` (numba's, the cores here) from there."""
    if int(n) != 0:
        return int(n)
    return 1 if particles < AUTO_THREADS_FROM else most


def set_threads(n: int, particles: int = 0) -> int:
    """Set numba's thread count for a run of `particles` (n = 0: auto_threads); returns the count that runs."""
    import warnings

    import numba

    most = numba.config.NUMBA_NUM_THREADS  # type: ignore[attr-defined]  # numba.config sets its names at run time
    n = auto_threads(n, particles, most)
    if int(n) > most:  # said, not silent: the run's cost estimate and its metadata use the count that runs
        warnings.warn(
            f"threads={int(n)} is more than numba's {most} (NUMBA_NUM_THREADS, the cores here): running {most} threads",
            stacklevel=2,
        )
    n = max(1, min(int(n), most))
    numba.set_num_threads(n)
    return n


class Progress:
    """Progress on stderr: a rich bar on a terminal, otherwise a line every 10 %."""

    def __init__(self, total_t: float, enabled: bool) -> None:
        self.enabled = enabled
        self.total = total_t
        self.bar = None
        self.next_pct = 10
        self.t0 = time.perf_counter()
        if enabled and _sys.stderr.isatty():
            from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

            self.bar = Progress(
                TextColumn("t = {task.fields[t]:.4g} s"),
                BarColumn(),
                TextColumn("{task.percentage:>5.1f}%"),
                TimeRemainingColumn(),
                transient=True,
            )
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
    raise ValueError(
        f"max_particle_steps={p.max_particle_steps:g} is below the run's cost: {particles} particles x "
        f"{steps} steps = {total_ps:.3g} particle-steps (about {hours:.3g} h at {ASSUMED_RATE:.0e} "
        f"particle-steps/s per thread); to run it anyway raise the budget: --set "
        f"max_particle_steps={10.0 ** math.ceil(math.log10(total_ps)):.0e} (Python: max_particle_steps=...)"
    )


SERIES = ("t", "T", "p", "tau", "Eel", "Ekin", "contacts", "Tcore", "slip")  # what each probe sample records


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
        state["slip"].append(profile_wall_slip(prof["y"], prof["ux"], p.U, p.H))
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
        state["slip"].append(float("nan"))
        state["p"].append(snap.p)
        state["tau"].append(snap.tau)
        state["Ekin"].append(snap.E_kin)
    state["t"].append(t)
    state["Eel"].append(snap.E_el)
    state["contacts"].append(snap.contacts)
    return added


def summarise(p, b: Built, s, state, prof_acc, n_prof, avg_chunk0, t_avg0, rate, wall_s, outp) -> Result:
    t = np.asarray(state["t"])
    nb_avg = max(0, avg_chunk0)
    win = slice(nb_avg, None)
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
        ssc = p.rho * p.d**2 * gd**2
        key = "Tcore" if isinstance(p, PlaneShear) else "T"
        Tw = np.asarray(state[key])[win] / Tsc
        Ts, Terr = block_average(Tw)
        ps, pe = block_average(np.asarray(state["p"])[win] / ssc)
        ts, te = block_average(np.asarray(state["tau"])[win] / ssc)
        if isinstance(p, PlaneShear):  # the wall slip with its block error, for the specularity fit
            info["slip"], info["slip_err"] = block_average(np.asarray(state["slip"])[win])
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
    return Result(
        scene=p.scene,
        T_star=Ts,
        T_star_err=Terr,
        p_star=ps,
        p_star_err=pe,
        tau_star=ts,
        tau_star_err=te,
        tc_ratio=tdm / b.t_dem if math.isfinite(tdm) else float("nan"),
        t_dem=b.t_dem,
        t_dem_measured=tdm,
        elastic_fraction=ef,
        collision_frequency=freq_s,
        steady=steady,
        particle_steps=int(s.steps) * s.n,
        particle_steps_per_s=rate,
        wall_s=wall_s,
        out=str(outp) if outp is not None else None,
        params=p.to_dict(),
        info=info,
        series={k: np.asarray(v) for k, v in state.items()},
        profiles=profiles,
    )


def write_outputs(outp: Path, p, b: Built, res: Result, state, threads: int) -> None:
    import platform

    import numba

    meta = {
        "scene": p.scene,
        "version": __version__,
        "params": p.to_dict(),
        "seed": p.seed,
        "threads": threads,
        "derived": b.info,
        "result": res.summary(),
        "wall_s": res.wall_s,
        "numba": numba.__version__,
        "numpy": np.__version__,
        "python": platform.python_version(),
        "host": platform.node(),
        "created_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "files": {
            "timeseries": "timeseries.csv",
            "profiles": "profiles.csv" if res.profiles else None,
            "checkpoint": "checkpoint.npz",
            "frames": "particles.pvd" if p.frames else None,
        },
    }
    write_json(outp / "metadata.json", meta)
    ser = res.series
    cols: dict = {"t": ser["t"]}
    if b.gammadot > 0:
        gd = b.gammadot
        cols["strain"] = ser["t"] * gd
        cols["T_star"] = ser["T"] / (gd * p.d) ** 2
        if isinstance(p, PlaneShear):
            cols["T_core_star"] = ser["Tcore"] / (gd * p.d) ** 2
        ssc = p.rho * p.d**2 * gd**2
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
    if isinstance(p, PlaneShear):
        cols["slip"] = ser["slip"]  # m/s; the last column, after those of the runs recorded before it
    write_csv(outp / "timeseries.csv", cols)
    if res.profiles:
        pr = res.profiles
        write_csv(
            outp / "profiles.csv",
            {
                "y": pr["y"],
                "y_over_H": pr["y"] / p.H,
                "ux": pr["ux"],
                "ux_over_U": pr["ux_over_U"],
                "T": pr["T"],
                "T_star": pr["T_star"],
                "phi": pr["phi"],
            },
        )
