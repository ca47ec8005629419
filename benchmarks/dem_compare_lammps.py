"""T* of Lees-Edwards simple shear: bundled DEM against LAMMPS gran/hooke, same start, same steps.

    .venv/bin/python benchmarks/dem_compare_lammps.py [--phi 0.3 0.49] [--strain 20] [--particles 2000]

e = 0.9, k* = 2e5, dt = t_DEM/50; both average T over the second half of the strain. LAMMPS measures T
with compute temp/deform (fluctuation about the imposed linear profile), like dem.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import dem  # noqa: E402
from dem.scenes import SimpleShear, build  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--phi", type=float, nargs="+", default=[0.3, 0.49])
    ap.add_argument("--strain", type=float, default=20.0)
    ap.add_argument("--particles", type=int, default=2000)
    ap.add_argument("--e", type=float, default=0.9)
    ap.add_argument("--kstar", type=float, default=2e5)
    a = ap.parse_args(argv)
    import dem_lammps

    if dem_lammps.lammps_binary() is None:
        print("skipped: `lmp` not found (Debian: apt-get install -y lammps)")
        return 0
    print(f"{'phi':>5} {'dem T*':>14} {'lammps T*':>14} {'diff/sigma':>10}")
    for phi in a.phi:
        p = SimpleShear(phi=phi, e=a.e, kstar=a.kstar, particles=a.particles, strain=a.strain, samples=400)
        r = dem.run(p)
        s = build(p).system  # the same start (same seed) for LAMMPS
        steps = r.particle_steps // s.n
        lr = dem_lammps.run_lammps(
            s, rho=p.rho, e=p.e, gammadot=p.gammadot, steps=steps, avg_from=steps // 2, skin=p.skin * p.d
        )
        sig = (r.T_star_err**2 + lr["T_star_err"] ** 2) ** 0.5
        print(
            f"{phi:>5} {r.T_star:>8.4f}+-{r.T_star_err:.4f} {lr['T_star']:>8.4f}+-{lr['T_star_err']:.4f} "
            f"{(r.T_star - lr['T_star']) / sig:>10.2f}",
            flush=True,
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
