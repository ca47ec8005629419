"""LAMMPS (gran/hooke) twin of the bundled DEM's Lees-Edwards simple shear, for speed and T* comparisons.

Same particles, same start (exported from dem), same k_n, gamma_n, dt, steps: a triclinic box sheared by
`fix deform xy erate ... remap v` (Lees-Edwards in LAMMPS), frictionless `pair_style gran/hooke kn 0 gamma_n 0 0 0`.
Skips cleanly when `lmp` is absent (Debian package `lammps`).
"""
from __future__ import annotations

import math
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from dem.contact import damping_coefficient


def lammps_binary() -> str | None:
    return shutil.which("lmp") or shutil.which("lmp_serial")


def write_data(path: Path, s, rho: float) -> None:
    """LAMMPS atom_style sphere data file from a dem System (positions are wrapped by read_data)."""
    g = s.geo
    shift = g.le_shift(s.t)
    xy = shift - g.Lx if shift > 0.5 * g.Lx else shift  # LAMMPS wants |xy| <= Lx/2
    # wrap into the box first (lab frame, the offset consistent with xy)
    pos = s.pos.copy()
    vel = s.vel.copy()
    ky = np.floor(pos[:, 1] / g.Ly)
    pos[:, 1] -= ky * g.Ly
    pos[:, 0] -= ky * xy
    vel[:, 0] -= ky * g.shear_velocity
    # LAMMPS's deforming box streams at h_rate (y - ylo): zero at the bottom, not at mid-height as in dem
    vel[:, 0] += g.gammadot * 0.5 * g.Ly
    f = lambda v: repr(float(v))  # noqa: E731  (plain decimal text, not numpy's repr)
    lines = ["dem export", "", f"{s.n} atoms", "1 atom types", "",
             f"0 {f(g.Lx)} xlo xhi", f"0 {f(g.Ly)} ylo yhi", f"0 {f(g.Lz)} zlo zhi", f"{f(xy)} 0 0 xy xz yz", "",
             "Atoms # sphere", ""]
    for i in range(s.n):
        x = pos[i, 0] - math.floor((pos[i, 0] - pos[i, 1] / g.Ly * xy) / g.Lx) * g.Lx
        lines.append(f"{i + 1} 1 {f(2 * s.radius[i])} {f(rho)} {f(x)} {f(pos[i, 1])} {f(pos[i, 2] % g.Lz)}")
    lines += ["", "Velocities", ""]
    for i in range(s.n):
        lines.append(f"{i + 1} {f(vel[i, 0])} {f(vel[i, 1])} {f(vel[i, 2])} 0 0 0")
    path.write_text("\n".join(lines) + "\n")


def run_lammps(s, rho: float, e: float, gammadot: float, steps: int, procs: int = 1, skin: float = 0.1,
               avg_from: int | None = None, thermo_every: int = 1000, workdir: str | None = None) -> dict:
    """Run the same scene in LAMMPS; returns loop time, particle-steps/s and (if avg_from) T* from temp/deform."""
    lmp = lammps_binary()
    if lmp is None:
        raise FileNotFoundError("lmp not found")
    wd = Path(workdir or tempfile.mkdtemp(prefix="dem_lmp_"))
    write_data(wd / "start.data", s, rho)
    m0 = float(s.mass[0])
    gn = damping_coefficient(s.k_n, e, m0 / 2)
    avg_from = steps if avg_from is None else avg_from
    nav = max(1, (steps - avg_from) // 100)
    inp = f"""units lj
atom_style sphere
dimension 3
boundary p p p
comm_modify vel yes
newton off
read_data start.data
pair_style gran/hooke {float(s.k_n)!r} 0.0 {float(gn)!r} 0.0 0.0 0
pair_coeff * *
neighbor {float(skin)!r} bin
neigh_modify delay 0 every 1 check yes
atom_modify sort 1000 2.0
timestep {float(s.dt)!r}
fix 1 all nve/sphere
fix 2 all deform 1 xy erate {float(gammadot)!r} remap v flip yes
compute tdef all temp/deform
thermo_modify temp tdef
thermo {thermo_every}
run 0
"""
    if avg_from < steps:
        inp += f"run {avg_from}\nfix av all ave/time 1 {nav} {nav} c_tdef file tdef.txt\nrun {steps - avg_from}\n"
    else:
        inp += f"run {steps}\n"
    (wd / "in.shear").write_text(inp)
    cmd = [lmp, "-in", "in.shear", "-log", "log.lammps", "-screen", "none"]
    if procs > 1:
        mpirun = shutil.which("mpirun")
        if mpirun is None:
            raise FileNotFoundError("mpirun not found for a multi-core LAMMPS run")
        cmd = [mpirun, "--allow-run-as-root", "--oversubscribe", "-np", str(procs)] + cmd
    subprocess.run(cmd, cwd=wd, check=True, capture_output=True, text=True)
    log = (wd / "log.lammps").read_text()
    loops = [(float(a), int(b), int(c)) for a, b, c in
             re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", log)]
    loop_t = sum(a for a, b, c in loops if b > 0)
    nsteps = sum(b for a, b, c in loops if b > 0)
    out = {"loop_s": loop_t, "steps": nsteps, "particle_steps_per_s": s.n * nsteps / loop_t if loop_t else float("nan"),
           "dir": str(wd)}
    if avg_from < steps and (wd / "tdef.txt").exists():
        d = np.loadtxt(wd / "tdef.txt", comments="#", ndmin=2)
        T = d[:, 1] * (3 * s.n - 3) / (3 * s.n) / m0  # LAMMPS k_B T with 3N-3 dof -> per unit mass, 3N
        d0 = 2 * float(s.radius[0])
        Ts = T / (gammadot * d0) ** 2
        nb = 10
        k = Ts.size // nb
        blocks = Ts[: k * nb].reshape(nb, k).mean(axis=1)
        out["T_star"] = float(Ts.mean())
        out["T_star_err"] = float(blocks.std(ddof=1) / math.sqrt(nb))
    return out
