"""LAMMPS (gran/hooke) twin of the bundled DEM's Lees-Edwards simple shear, for speed and T* comparisons.

Same particles, same start (exported from dem), same k_n, gamma_n, dt, steps: a triclinic box sheared by
`fix deform xy erate ... remap v` (Lees-Edwards in LAMMPS), frictionless `pair_style gran/hooke kn 0 gamma_n 0 0 0`.
Skips cleanly when `lmp` is absent (Debian package `lammps`).
"""

from __future__ import annotations

import math
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from dem.lammps import lammps_binary, launch_command, loop_times, shear_setup, write_data  # noqa: F401  (one writer)


def run_lammps(
    s,
    rho: float,
    e: float,
    gammadot: float,
    steps: int,
    procs: int = 1,
    skin: float = 0.1,
    avg_from: int | None = None,
    thermo_every: int = 1000,
    workdir: str | None = None,
) -> dict:
    """Run the same scene in LAMMPS; returns loop time, particle-steps/s and (if avg_from) T* from temp/deform."""
    lmp = lammps_binary()
    if lmp is None:
        raise FileNotFoundError("lmp not found")
    wd = Path(workdir or tempfile.mkdtemp(prefix="dem_lmp_"))
    write_data(wd / "start.data", s, rho)
    m0 = float(s.mass[0])
    avg_from = steps if avg_from is None else avg_from
    nav = max(1, (steps - avg_from) // 100)
    inp = (
        shear_setup(s, e, gammadot, skin)
        + f"""compute tdef all temp/deform
thermo_modify temp tdef
thermo {thermo_every}
run 0
"""
    )
    if avg_from < steps:
        inp += f"run {avg_from}\nfix av all ave/time 1 {nav} {nav} c_tdef file tdef.txt\nrun {steps - avg_from}\n"
    else:
        inp += f"run {steps}\n"
    (wd / "in.shear").write_text(inp)
    cmd = launch_command(lmp, procs, deck="in.shear")
    subprocess.run(cmd, cwd=wd, check=True, capture_output=True, text=True)
    log = (wd / "log.lammps").read_text()
    loops = [(a, b) for a, _, b, _ in loop_times(log) if b > 0]
    loop_t = sum(a for a, b in loops)
    nsteps = sum(b for a, b in loops)
    out = {
        "loop_s": loop_t,
        "steps": nsteps,
        "particle_steps_per_s": s.n * nsteps / loop_t if loop_t else float("nan"),
        "dir": str(wd),
    }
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
