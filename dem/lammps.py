"""The LAMMPS engine for the DEM scenes: one deck and data-file writer, a runner (`mpirun -np N lmp`), and
a converter of LAMMPS's particle dumps into the bundled DEM's Result and output files.

The scene is built by dem.scenes.build (same particles, start, k_n, e, dt, run length) and written as:
- simple shear: a triclinic periodic box sheared by `fix deform xy erate gammadot remap v flip yes`
  (LAMMPS's Lees-Edwards), `pair_style gran/hooke` with gamma_n = -2 ln(e)/t_DEM(m/2), exact for the
  monodisperse pair (LAMMPS's stream u = gammadot (y - ylo), dem's gammadot (y - Ly/2): velocities shift).
- plane shear: y non-periodic; the wall particles (type 2) in `fix freeze` (their force is zeroed and
  LAMMPS then takes m_eff = m of the free partner, as dem does), moved by nve/sphere at their set
  velocity (0 in the elastic phase, -+U/2 in the shear); `pair_style granular` so that free-free
  (m_eff = m/2) and free-wall (m_eff = m) pairs each get the damping that gives exactly e.
LAMMPS 2022 has no per-pair restitution damping (`coeff_restitution` came later), so a polydisperse
scene is refused rather than run with a restitution that differs from e pair by pair.

Measurement: every probe sample is a particle dump (id, x, v) read back into a dem System, and the
bundled DEM's own probes (snapshot, slice_profiles, wall_forces, block_average, steady_state_test via
sampling.summarise) measure it, so both engines are measured by the same code. With friction the
tangential history is not in a dump, so the stress then comes from LAMMPS (compute pressure about the
shear profile; wall forces from compute group/group). Contact durations are not measured (NaN).
"""

from __future__ import annotations

import math
import os
import re
import shutil
import subprocess
import sys as _sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .boundaries import Geometry
from .contact import damping_coefficient, lsd_prefactor
from .scenes import Built, Common, Cooling, PlaneShear, SimpleShear, build
from .system import System

if TYPE_CHECKING:
    from .sampling import Result

ENGINES = ("dem", "lammps")
MAX_PROCESSES = 4096


def lammps_binary() -> str | None:
    """The LAMMPS executable (Debian's package `lammps` installs `lmp`), or None."""
    return shutil.which("lmp") or shutil.which("lmp_serial")


def launch_command(lmp: str, procs: int, deck: str = "in.scene", log: str = "log.lammps") -> list[str]:
    """`lmp -in deck`, under `mpirun -np procs` when procs > 1 (OpenMPI, Debian's mpi-default-bin)."""
    cmd = [lmp, "-in", deck, "-log", log, "-screen", "none"]
    if procs <= 1:
        return cmd
    mpirun = shutil.which("mpirun")
    if mpirun is None:
        raise FileNotFoundError("mpirun not found for processes > 1 (Debian: apt-get install -y mpi-default-bin)")
    root = ["--allow-run-as-root"] if hasattr(os, "geteuid") and os.geteuid() == 0 else []
    # oversubscribe: a request for more ranks than cores still runs (slower) instead of failing
    return [mpirun, *root, "--oversubscribe", "-np", str(int(procs))] + cmd


def _f(v: float) -> str:
    return repr(float(v))  # plain decimal text, full precision (not numpy's repr)


def _tilt(g, t: float) -> float:
    """LAMMPS's tilt xy (|xy| <= Lx/2) for dem's Lees-Edwards offset at time t."""
    shift = g.le_shift(t)
    return shift - g.Lx if shift > 0.5 * g.Lx else shift


def write_data(path: Path, s: System, rho: float, types: np.ndarray | None = None) -> None:
    """LAMMPS atom_style sphere data file of a dem System (ids = dem ids + 1; type 2 = wall particles).

    Lees-Edwards: the offset one step ahead becomes the tilt xy (|xy| <= Lx/2; see below), positions are
    wrapped into the triclinic cell of the current offset with the image velocity, and vx gains gammadot Ly/2
    (LAMMPS's deforming box streams at h_rate (y - ylo), zero at the bottom, not at mid-height as dem's profile).
    """
    g = s.geo
    xy = _tilt(g, s.t)
    # fix deform tilts the box at the end of each step, so a step's forces and wraps use the tilt of the step
    # before: a box written one step ahead makes them use dem's current offset (one frame, one trajectory)
    xy_box = _tilt(g, s.t + s.dt)
    pos = s.pos.copy()
    vel = s.vel.copy()
    if g.periodic_y:
        ky = np.floor(pos[:, 1] / g.Ly)
        pos[:, 1] -= ky * g.Ly
        pos[:, 0] -= ky * xy
        vel[:, 0] -= ky * g.shear_velocity
        ylo, yhi = 0.0, g.Ly
    else:
        ylo, yhi = g.ylo, g.ylo + g.ylen
    if g.lees_edwards:
        vel[:, 0] += g.gammadot * 0.5 * g.Ly
    types = np.ones(s.n, np.int64) if types is None else np.asarray(types, np.int64)
    ntypes = int(types.max())
    lines = [
        "dem export (dem/lammps.py)",
        "",
        f"{s.n} atoms",
        f"{ntypes} atom types",
        "",
        f"0 {_f(g.Lx)} xlo xhi",
        f"{_f(ylo)} {_f(yhi)} ylo yhi",
        f"0 {_f(g.Lz)} zlo zhi",
    ]
    if g.lees_edwards:
        lines.append(f"{_f(xy_box)} 0 0 xy xz yz")
    lines += ["", "Atoms # sphere", ""]
    ids = s.ids + 1
    for i in range(s.n):
        x = pos[i, 0] - math.floor((pos[i, 0] - (pos[i, 1] - ylo) / g.Ly * xy) / g.Lx) * g.Lx
        lines.append(
            f"{ids[i]} {types[i]} {_f(2 * s.radius[i])} {_f(rho)} {_f(x)} {_f(pos[i, 1])} {_f(pos[i, 2] % g.Lz)}"
        )
    lines += ["", "Velocities", ""]
    for i in range(s.n):
        lines.append(f"{ids[i]} {_f(vel[i, 0])} {_f(vel[i, 1])} {_f(vel[i, 2])} 0 0 0")
    from pydriver.atomic import write_text_atomic

    write_text_atomic(path, "\n".join(lines) + "\n")  # a full disk leaves no truncated start.data behind


def _gran_hooke(kn: float, gamma_n: float, mu: float, kt_ratio: float) -> str:
    # frictionless: gran/hooke (no history); friction: the tangential spring with gamma_t = 0, as dem
    if mu > 0.0:
        return (
            f"pair_style gran/hooke/history {_f(kn)} {_f(kt_ratio * kn)} {_f(gamma_n)} 0.0 {_f(mu)} 0\npair_coeff * *\n"
        )
    return f"pair_style gran/hooke {_f(kn)} 0.0 {_f(gamma_n)} 0.0 0.0 0\npair_coeff * *\n"


def _granular_pair(kn: float, eta_ff: float, eta_fw: float, mu: float, kt_ratio: float) -> str:
    """pair granular for plane shear: a damping per pair type, so free-free and free-wall both restitute e."""
    tang = (
        f"tangential linear_history {_f(kt_ratio * kn)} 0.0 {_f(mu)}"
        if mu > 0.0
        else "tangential linear_nohistory 0.0 0.0"
    )
    return (
        "pair_style granular\n"
        f"pair_coeff 1 1 hooke {_f(kn)} {_f(eta_ff)} damping mass_velocity {tang}\n"
        f"pair_coeff 1 2 hooke {_f(kn)} {_f(eta_fw)} damping mass_velocity {tang}\n"
        f"pair_coeff 2 2 hooke {_f(kn)} 0.0 damping mass_velocity {tang}\n"
    )


def shear_setup(
    s: System,
    e: float,
    gammadot: float,
    skin: float,
    mu: float = 0.0,
    kt_ratio: float = 2.0 / 7.0,
    data: str = "start.data",
) -> str:
    """Deck lines of Lees-Edwards simple shear up to the integrator and the box deformation (no output, no run).

    The benchmark (benchmarks/dem_lammps.py) and the scene runner both start from these lines.
    """
    m0 = float(s.mass[0])
    gn = float(damping_coefficient(s.k_n, e, m0 / 2))
    return (
        "units lj\natom_style sphere\ndimension 3\nboundary p p p\ncomm_modify vel yes\nnewton off\n"
        f"read_data {data}\n"
        + _gran_hooke(s.k_n, gn, mu, kt_ratio)
        + f"neighbor {_f(skin)} bin\nneigh_modify delay 0 every 1 check yes\natom_modify sort 1000 2.0\n"
        f"timestep {_f(s.dt)}\nfix 1 all nve/sphere\n"
        f"fix 2 all deform 1 xy erate {_f(gammadot)} remap v flip yes\n"
    )


# --- scene decks -------------------------------------------------------------------------------------------
@dataclass
class Plan:
    """Where the samples of a LAMMPS run are: one phase (simple shear) or elastic + shear (plane shear)."""

    phases: list[tuple[str, int, int, int]]  # (name, steps, sample every, samples) in order
    folder: Path
    dt: float
    frames_every: int = 0
    info: dict = field(default_factory=dict)

    def sample_steps(self, k: int) -> list[int]:
        """Phase-local steps of phase k's samples: every `every`, the last one at the phase's end (as dem's plan)."""
        _, steps, every, n = self.phases[k]
        return [every * j for j in range(1, n)] + [steps] if n else []


DUMP_COLS = "id x y z vx vy vz"


def _check_supported(p: Common) -> None:
    if isinstance(p, Cooling):
        raise ValueError("scene=cooling is not available with --engine lammps: allowed simple-shear, plane-shear")
    if p.polydispersity != 0.0:
        raise ValueError(
            f"polydispersity={p.polydispersity!r} is not available with --engine lammps: allowed 0 "
            f"(LAMMPS 2022's damping cannot give every pair of a size distribution the restitution e)"
        )


def _plan_counts(p: Common, b: Built) -> tuple[int, int, int, int]:
    """(elastic chunks, elastic chunk, shear chunks, shear chunk) of the one chunk plan (sampling.chunk_plan)."""
    from .sampling import chunk_plan

    plan, n_el = chunk_plan(p, b)
    return n_el, plan[0] if n_el else 0, len(plan) - n_el, plan[n_el]


def write_scene(p: Common, b: Built, folder: Path) -> Plan:
    """Write in.scene and start.data for scene p (built as b) into folder; the Plan says where the samples are."""
    _check_supported(p)
    s = b.system
    dia = 2.0 * s.radius[s.free != 0]
    if float(dia.max() - dia.min()) > 1e-12 * float(dia.max()):  # a size distribution by any key (psd too)
        raise ValueError(
            f"d={p.d!r}: the scene's free particles have diameters {dia.min():.4g} to {dia.max():.4g}; "
            f"allowed one diameter with --engine lammps (LAMMPS 2022's damping cannot give every "
            f"pair of a size distribution the restitution e)"
        )
    folder.mkdir(parents=True, exist_ok=True)
    n_el, el_chunk, n_chunks, chunk = _plan_counts(p, b)
    fmt = "dump_modify {name} format float %.17g\n"
    frames = int(p.frames)
    if isinstance(p, SimpleShear):
        write_data(folder / "start.data", s, p.rho)
        deck = shear_setup(s, p.e, p.gammadot, p.skin * p.d, p.mu, p.kt_ratio)
        (folder / "shear").mkdir(exist_ok=True)
        deck += f"dump smp all custom {chunk} shear/*.dump {DUMP_COLS}\n" + fmt.format(name="smp")
        if frames:
            (folder / "frames_shear").mkdir(exist_ok=True)
            deck += f"dump frm all custom {frames} frames_shear/*.dump {DUMP_COLS}\n" + fmt.format(name="frm")
        if p.mu > 0.0:  # stress with the tangential forces, about the imposed profile
            deck += (
                "compute tdef all temp/deform\ncompute pr all pressure tdef\n"
                f"thermo_style custom step c_pr[*]\nthermo_modify format float %.12g\nthermo {chunk}\n"
            )
        else:
            deck += "thermo 1000\n"
        deck += (
            f"run {b.total_steps}\nwrite_dump all custom shear/{b.total_steps}.dump {DUMP_COLS} "
            f"modify format float %.17g\n"
        )
        phases = [("shear", b.total_steps, chunk, n_chunks)]
    elif isinstance(p, PlaneShear):
        types = np.where(s.free == 0, 2, 1)
        write_data(folder / "start.data", s, p.rho, types)
        m0 = p.rho * math.pi * p.d**3 / 6.0
        eta_ff = float(damping_coefficient(s.k_n, p.e, m0 / 2))
        eta_fw = float(damping_coefficient(s.k_n, p.e, m0))
        el_steps = n_el * el_chunk
        deck = (
            "units lj\natom_style sphere\ndimension 3\nboundary p f p\ncomm_modify vel yes\nnewton off\n"
            "read_data start.data\ngroup free type 1\ngroup walls type 2\n"
            f"region upper block INF INF {_f(0.5 * p.H)} INF INF INF units box\n"
            "group upreg region upper\ngroup upper intersect upreg walls\ngroup lower subtract walls upper\n"
            f"neighbor {_f(p.skin * p.d)} bin\nneigh_modify delay 0 every 1 check yes exclude type 2 2\n"
            f"atom_modify sort 1000 {_f(2.0 * p.d)}\ntimestep {_f(s.dt)}\n"
            "fix 1 all nve/sphere\n"
        )
        if p.mu > 0.0:  # wall forces with the tangential part, which a dump cannot give: summed before freeze
            deck += "fix fl lower setforce NULL NULL NULL\nfix fu upper setforce NULL NULL NULL\n"
        deck += "fix 2 walls freeze\n"
        phases = []

        def phase(name: str, steps: int, every: int, count: int, eta1: float, eta2: float, vwall: float) -> str:
            (folder / name).mkdir(exist_ok=True)
            txt = _granular_pair(s.k_n, eta1, eta2, p.mu, p.kt_ratio)
            txt += (
                f"velocity upper set {_f(vwall)} 0.0 0.0 units box\nvelocity lower set {_f(-vwall)} 0.0 0.0 units box\n"
                "reset_timestep 0\n"
                f"dump smp all custom {every} {name}/*.dump {DUMP_COLS}\n" + fmt.format(name="smp")
            )
            if frames:
                (folder / f"frames_{name}").mkdir(exist_ok=True)
                txt += f"dump frm all custom {frames} frames_{name}/*.dump {DUMP_COLS}\n" + fmt.format(name="frm")
            if p.mu > 0.0:
                txt += (
                    f"thermo_style custom step f_fl[*] f_fu[*]\nthermo_modify format float %.12g norm no\n"
                    f"thermo {every}\n"
                )
            else:
                txt += "thermo 1000\n"
            txt += f"run {steps}\nundump smp\n"
            if frames:
                txt += "undump frm\n"
            txt += f"write_dump all custom {name}/{steps}.dump {DUMP_COLS} modify format float %.17g\n"
            phases.append((name, steps, every, count))
            return txt

        if el_steps > 0:  # elastic randomisation: e = 1 (no damping), walls at rest
            deck += phase("elastic", el_steps, el_chunk, n_el, 0.0, 0.0, 0.0)
        deck += phase("shear", b.total_steps, chunk, n_chunks, eta_ff, eta_fw, b.wall_velocity)
    else:  # pragma: no cover  (refused in _check_supported)
        raise TypeError(type(p).__name__)
    (folder / "in.scene").write_text(deck)
    return Plan(phases, folder, float(s.dt), frames, {"n_chunks": n_chunks, "n_el_chunks": n_el})


# --- reading LAMMPS output ---------------------------------------------------------------------------------
def read_dump(path: Path) -> tuple[int, np.ndarray, np.ndarray, np.ndarray, float]:
    """(timestep, ids (0-based, sorted), positions, velocities, tilt xy) of a one-snapshot text dump."""
    with open(path) as fh:
        head = [fh.readline() for _ in range(9)]
        data = np.loadtxt(fh, ndmin=2)
    step = int(head[1])
    xy = 0.0
    if "xy" in head[4]:
        xy = float(head[5].split()[2])
    order = np.argsort(data[:, 0])
    data = data[order]
    return step, data[:, 0].astype(np.int64) - 1, data[:, 1:4], data[:, 4:7], xy


def thermo_blocks(log: str) -> list[np.ndarray]:
    """The thermo table of every `run` in a LAMMPS log (rows: step, then the thermo_style values)."""
    out = []
    for block in re.findall(r"^\s*Step .*?\n(.*?)^Loop time", log, flags=re.S | re.M):
        rows = [ln.split() for ln in block.splitlines() if ln.strip() and ln.split()[0].isdigit()]
        out.append(np.array(rows, dtype=float) if rows else np.zeros((0, 1)))
    return out


def loop_times(log: str) -> list[tuple[float, int, int, int]]:
    """(seconds, processes, steps, atoms) of every `run` in a LAMMPS log."""
    return [
        (float(a), int(pr), int(b), int(c))
        for a, pr, b, c in re.findall(
            r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", log
        )
    ]


class Prober:
    """One dem System that takes each dumped state in turn (in dem's frame), for dem's own probes.

    Built once (its buffers and list are reused); load() sets positions, velocities and the
    Lees-Edwards offset, rebuilds the neighbour list and, where wall forces are wanted, evaluates forces.
    """

    def __init__(self, p: Common, b: Built) -> None:
        s0 = b.system
        g0 = s0.geo
        order = np.argsort(s0.ids)  # the dump is in id order; radius/mass/free follow the ids
        self.p, self.b = p, b
        if isinstance(p, SimpleShear):
            geo = Geometry(g0.Lx, g0.Ly, g0.Lz, periodic_y=True, lees_edwards=True, gammadot=g0.gammadot)
        else:
            geo = Geometry(
                g0.Lx, g0.Ly, g0.Lz, periodic_y=False, lees_edwards=False, gammadot=0.0, ylo=g0.ylo, ylen=g0.ylen
            )
        self.sys = System(
            geo,
            s0.pos[order],
            s0.vel[order],
            s0.radius[order],
            s0.mass[order],
            s0.free[order],
            s0.k_n,
            p.e,
            s0.dt,
            s0.skin,
            track_contacts=False,
            sort_every=0,
            e_checked=True,
        )

    def load(self, pos: np.ndarray, vel: np.ndarray, xy: float, phase: str) -> System:
        s = self.sys
        g = s.geo
        s.pos[:] = pos
        s.vel[:] = vel
        s.pos[:, 0] %= g.Lx
        s.pos[:, 2] %= g.Lz
        if isinstance(self.p, SimpleShear):
            s.vel[:, 0] -= g.gammadot * 0.5 * g.Ly  # LAMMPS's stream starts at ylo = 0, dem's at Ly/2
            # a dump's tilt is already the next step's (fix deform tilts at the end of the step): the state's own
            # offset is one step less (the stress of cross-boundary contacts read 3-4 % high with the dumped one)
            s.t = ((xy - g.shear_velocity * s.dt) % g.Lx) / g.shear_velocity
            s.rebuild(sort=False)
        else:
            shearing = phase == "shear"
            g.gammadot = self.b.gammadot if shearing else 0.0
            s.c_pref = lsd_prefactor(self.p.e if shearing else 1.0)  # the scene's e, validated once
            s.t = 0.0
            s.rebuild(sort=False)
            s._initial_forces()  # wall_forces reads the force of this state (normal force only)
        return s


# --- the run ------------------------------------------------------------------------------------------------
class _Dumps:
    """LAMMPS as a sampling engine (dem.sampling.Engine): chunk ci is the dump of sample ci, read once the next
    one exists (LAMMPS writes in order) or LAMMPS has ended, deleted once read, and loaded into the Prober."""

    def __init__(
        self, proc, folder: Path, samples: list, prober: Prober, dt: float, keep_dumps: bool, state: dict
    ) -> None:
        self.proc, self.folder, self.samples, self.prober, self.dt = proc, folder, samples, prober, dt
        self.keep_dumps, self.state = keep_dumps, state
        self.last: System | None = None

    def window_start(self) -> float:
        return float(self.state["t"][-1]) if self.state["t"] else 0.0  # the last sample's time: the chunk's start

    def chunk(self, ci: int) -> tuple[System, float] | None:
        _, name, st, _, t_base = self.samples[ci]
        path = self.folder / name / f"{st}.dump"
        nxt = (
            self.folder / self.samples[ci + 1][1] / f"{self.samples[ci + 1][2]}.dump"
            if ci + 1 < len(self.samples)
            else None
        )
        while self.proc.poll() is None and not (nxt is not None and nxt.exists()):
            time.sleep(0.02)
        if self.proc.returncode not in (None, 0):
            return None
        _, _, pos, vel, xy = read_dump(path)
        if not self.keep_dumps:
            path.unlink()
        self.last = self.prober.load(pos, vel, xy, name)
        return self.last, float(t_base + st * self.dt)

    def after_sample(self, ci: int, n_prof: int, t_avg0: float) -> bool:
        return False


def run(
    p: Common,
    out: str | Path | None = None,
    processes: int = 1,
    progress: bool = False,
    keep_dumps: bool = False,
    built: Built | None = None,
) -> Result:
    """Run scene p in LAMMPS on `processes` MPI ranks; returns dem.runner.Result measured by dem's probes.

    out: the results folder (metadata.json, timeseries.csv, profiles.csv, particles.pvd as dem writes
    them), with the deck, data file and LAMMPS log under out/lammps/. FileNotFoundError without `lmp`.
    """
    from .output import FrameWriter
    from .sampling import (
        SERIES,
        Progress,
        averaging_start,
        check_budget,
        sample_loop,
        set_threads,
        summarise,
        write_outputs,
    )

    if isinstance(processes, bool) or not isinstance(processes, int) or not 1 <= processes <= MAX_PROCESSES:
        raise ValueError(f"processes={processes!r} is out of range: allowed integer 1 <= processes <= {MAX_PROCESSES}")
    _check_supported(p)
    lmp = lammps_binary()
    if lmp is None:
        raise FileNotFoundError("LAMMPS `lmp` not found: install Debian's lammps (python3 -m pydriver setup)")
    wall0 = time.perf_counter()
    set_threads(p.threads, getattr(p, "particles", 0))  # the probes' numba threads, as dem's runner
    b = build(p) if built is None else built  # built: as dem.runner.run's
    s = b.system
    total_ps = s.n * (b.total_steps + b.elastic_steps)
    check_budget(p, s.n, b.total_steps + b.elastic_steps, processes)  # the DEM's own refusal and message
    import tempfile

    outp = Path(out) if out is not None else None
    folder = (outp / "lammps") if outp is not None else Path(tempfile.mkdtemp(prefix="dem_lammps_"))
    if folder.exists():  # a rerun into the same folder must not read the last run's dumps
        if any(folder.iterdir()) and not (folder / "in.scene").is_file():
            raise ValueError(
                f"out={str(outp)!r}: its lammps/ folder is not one this engine wrote (no in.scene): "
                f"give another --out; it is left as it is"
            )
        shutil.rmtree(folder)
    plan = write_scene(p, b, folder)
    cmd = launch_command(lmp, processes)
    if progress:
        print(
            f"dem: {p.scene} on LAMMPS ({processes} process{'es' if processes > 1 else ''}): {s.n} particles x "
            f"{b.total_steps + b.elastic_steps} steps = {total_ps:.3g} particle-steps",
            file=_sys.stderr,
        )
    # samples are measured while LAMMPS runs, each dump deleted once read, so a large run never holds
    # more than a few dumps on disk; a dump is complete once the next one exists (LAMMPS writes in order)
    samples = [
        (k, name, st, every, t_base)
        for k, (name, steps, every, _), t_base in zip(
            range(len(plan.phases)), plan.phases, np.cumsum([0] + [ph[1] for ph in plan.phases]) * plan.dt
        )
        for st in plan.sample_steps(k)
    ]
    state: dict[str, list] = {k: [] for k in SERIES}
    prof_acc: dict[str, np.ndarray] = {}
    n_el = plan.info["n_el_chunks"]
    avg_chunk0 = averaging_start(p, n_el, plan.info["n_chunks"])
    prober = Prober(p, b)
    bar = Progress(float(samples[-1][4] + samples[-1][2] * plan.dt), progress)
    with open(folder / "lammps.out", "w") as screen:
        proc = subprocess.Popen(cmd, cwd=folder, stdout=screen, stderr=subprocess.STDOUT)
        dumps = _Dumps(proc, folder, samples, prober, plan.dt, keep_dumps, state)
        try:
            n_prof, t_avg0 = sample_loop(dumps, p, range(len(samples)), avg_chunk0, state, prof_acc, bar)
            proc.wait()
        finally:
            bar.close()
            if proc.poll() is None:  # interrupted while LAMMPS runs: stop it, do not leave it behind
                proc.kill()
                proc.wait()
    last = dumps.last
    log = (folder / "log.lammps").read_text() if (folder / "log.lammps").exists() else ""
    if proc.returncode != 0:
        err = [ln for ln in (log + (folder / "lammps.out").read_text()).splitlines() if "ERROR" in ln]
        raise RuntimeError(f"LAMMPS failed (exit {proc.returncode}) in {folder}: {err[0] if err else 'no message'}")
    loops = [lt for lt in loop_times(log) if lt[2] > 0]
    loop_s = sum(lt[0] for lt in loops)
    rate = s.n * sum(lt[2] for lt in loops) / loop_s if loop_s > 0 else float("nan")
    if p.mu > 0:  # with friction the stress is LAMMPS's (thermo lines of each phase's run)
        blocks = thermo_blocks(log)
        for ci, (k, _name, st, _every, _t_base) in enumerate(samples):
            row = blocks[k][blocks[k][:, 0] == st]
            if not row.size:
                state["p"][ci] = state["tau"][ci] = float("nan")
            elif isinstance(p, SimpleShear):  # pxx pyy pzz pxy pxz pyz about the profile, + in compression
                state["p"][ci], state["tau"][ci] = float(row[0, 1:4].mean()), float(-row[0, 4])
            else:  # the force on each wall, summed before fix freeze zeroes it
                assert isinstance(p, PlaneShear)  # the scenes with walls: plane shear (_check_supported)
                fl, fu = row[0, 1:4], row[0, 4:7]
                A = p.L * p.W
                state["p"][ci], state["tau"][ci] = 0.5 * (fu[1] - fl[1]) / A, 0.5 * (-fu[0] + fl[0]) / A
    ci = len(samples)
    frames = FrameWriter(outp, entries=[]) if (outp is not None and p.frames > 0) else None
    if frames is not None:
        t_off = 0.0
        for k, (name, steps, _, _) in enumerate(plan.phases):
            for f in sorted((folder / f"frames_{name}").glob("*.dump"), key=lambda q: int(q.stem)):
                st = int(f.stem)
                if k > 0 and st == 0:
                    continue  # the same state as the last frame of the phase before
                _, ids, pos, vel, xy = read_dump(f)
                ps = prober.load(pos, vel, xy, name)  # into dem's frame (x wrapped, dem's stream)
                frames.write(t_off + st * plan.dt, ps.pos, ps.vel, ps.radius, ids, ps.free)
            t_off += steps * plan.dt
    t_off = sum(ph[1] for ph in plan.phases) * plan.dt
    assert last is not None
    last.t = t_off
    last.steps = b.total_steps + b.elastic_steps
    wall_s = time.perf_counter() - wall0
    res = summarise(p, b, last, state, prof_acc, n_prof, avg_chunk0, t_avg0, rate, wall_s, outp)
    res.chunks = ci
    res.collision_frequency = float("nan")  # contact durations and counts are not measured on LAMMPS
    for key in ("contacts_ended", "wall_contacts_ended"):
        if key in res.info:
            res.info[key] = None
    res.info.update(
        {"engine": "lammps", "processes": processes, "lammps_loop_s": loop_s, "lammps_version": _version(log)}
    )
    if outp is not None:
        write_outputs(outp, p, b, res, state, processes)
        _mark_engine(outp / "metadata.json", res, processes)
        if not keep_dumps:  # the samples are in timeseries/profiles; dumps of a large run are gigabytes
            for name, *_ in plan.phases:
                for f in (folder / name).glob("*.dump"):
                    f.unlink()
            for f in folder.glob("frames_*/*.dump"):
                f.unlink()
    elif not keep_dumps:
        shutil.rmtree(folder, ignore_errors=True)
    return res


def _version(log: str) -> str:
    m = re.search(r"LAMMPS \(([^)]+)\)", log)
    return m.group(1) if m else "unknown"


def _mark_engine(meta_path: Path, res, processes: int) -> None:
    import json

    from .output import write_json

    meta = json.loads(meta_path.read_text())
    meta["engine"] = "lammps"
    meta["processes"] = processes
    meta["lammps_version"] = res.info.get("lammps_version")
    meta["files"]["checkpoint"] = None  # LAMMPS runs are not checkpointed by dem
    meta["files"]["lammps"] = {"deck": "lammps/in.scene", "data": "lammps/start.data", "log": "lammps/log.lammps"}
    write_json(meta_path, meta)
