"""Throughput of the bundled DEM: particle-steps per second against N and threads, and against LAMMPS.

Scene: Lees-Edwards simple shear, phi = 0.5, e = 0.9, k* = 2e5, dt = t_DEM/50, skin 0.1 d (LAMMPS the same,
started from the same sheared state). Run:  .venv/bin/python benchmarks/dem_throughput.py [--sizes 2000 20000 200000]
[--threads 1 2] [--particle-steps 2e8] [--no-lammps]. Prints a table; the LAMMPS column is skipped with a
message when `lmp` is absent (Debian: apt-get install -y lammps).
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import numba  # noqa: E402

from dem.scenes import SimpleShear, build  # noqa: E402


def measure(n: int, threads: int, particle_steps: float, warm_strain: float = 0.3, phi: float = 0.5):
    numba.set_num_threads(threads)
    p = SimpleShear(phi=phi, e=0.9, kstar=2e5, particles=n, strain=1.0, skin=0.1, threads=threads)
    b = build(p)
    s = b.system
    warm = min(int(warm_strain / (p.gammadot * s.dt)), max(200, int(particle_steps / n)))
    s.run(warm)  # melt the lattice start and compile/load the kernels
    steps = max(200, int(particle_steps / n))
    b0 = s.n_builds
    t0 = time.perf_counter()
    s.run(steps)
    wall = time.perf_counter() - t0
    return s, steps, n * steps / wall, (s.n_builds - b0) / steps


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--sizes", type=int, nargs="+", default=[2000, 20000, 200000])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--particle-steps", type=float, default=2e8, help="per measurement")
    ap.add_argument("--no-lammps", action="store_true")
    ap.add_argument("--repeat", type=int, default=1,
                    help="alternate dem and LAMMPS this many times and keep each one's best (a shared machine)")
    a = ap.parse_args(argv)
    import dem_lammps
    lmp = None if a.no_lammps else dem_lammps.lammps_binary()
    if lmp is None:
        print("LAMMPS column skipped: " + ("--no-lammps given" if a.no_lammps else
              "`lmp` not found (Debian: apt-get install -y lammps)"))
    print(f"{'N':>8} {'threads':>7} {'dem ps/s':>11} {'rebuild/step':>12} {'lammps ps/s':>12} {'dem/lammps':>10}")
    for n in a.sizes:
        for th in a.threads:
            rate, lrate = 0.0, 0.0
            for _ in range(max(1, a.repeat)):
                s, steps, r_dem, rb = measure(n, th, a.particle_steps)
                rate = max(rate, r_dem)
                if lmp is not None:
                    lsteps = max(200, int(a.particle_steps / n))
                    r = dem_lammps.run_lammps(s, rho=1.0, e=0.9, gammadot=1.0, steps=lsteps, procs=th, skin=0.1)
                    lrate = max(lrate, r["particle_steps_per_s"])
            lcol, ratio = "-", "-"
            if lmp is not None:
                lcol = f"{lrate:.3g}"
                ratio = f"{rate / lrate:.2f}"
            print(f"{n:>8} {th:>7} {rate:>11.3g} {rb:>12.4f} {lcol:>12} {ratio:>10}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
