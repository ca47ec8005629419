"""The bundled DEM against LAMMPS over independent seeds: is a gap between the engines' steady stresses
statistical (one chaotic trajectory each) or physical (a contact convention)?

Each seed is a new random start of the same scene. The steady T*, p*, tau* of every run are printed, then
per engine the mean over seeds with its standard error (the seeds' spread / sqrt(n)), the difference of
the means, its combined error and the t-value, and the mean block error of a single run beside the
seeds' own spread (how far one run's block error understates the real one).

    python3 benchmarks/engine_seed_spread.py --seeds 8                # frictional, the test's scene
    python3 benchmarks/engine_seed_spread.py --seeds 8 --mu 0 --phi 0.3 # frictionless
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

import dem
from dem import lammps
from dem.scenes import SimpleShear

NAMES = ("T_star", "p_star", "tau_star")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--phi", type=float, default=0.4)
    ap.add_argument("--e", type=float, default=0.7)
    ap.add_argument("--mu", type=float, default=0.5)
    ap.add_argument("--kstar", type=float, default=2e3)
    ap.add_argument("--particles", type=int, default=2000)
    ap.add_argument("--strain", type=float, default=8.0)
    ap.add_argument("--samples", type=int, default=160)
    ap.add_argument("--engines", default="dem,lammps", help="comma-separated: dem, lammps")
    ap.add_argument("--json", help="write the per-run numbers to this file")
    a = ap.parse_args()
    engines = {"dem": dem.run, "lammps": lammps.run}
    rows: dict[str, list[dict]] = {name: [] for name in a.engines.split(",")}
    for seed in range(1, a.seeds + 1):
        p = SimpleShear(
            phi=a.phi,
            e=a.e,
            kstar=a.kstar,
            particles=a.particles,
            strain=a.strain,
            samples=a.samples,
            mu=a.mu,
            seed=seed,
        )
        for engine in rows:
            run = engines[engine]
            t0 = time.perf_counter()
            r = run(p)
            row = {n: float(getattr(r, n)) for n in NAMES} | {n + "_err": float(getattr(r, n + "_err")) for n in NAMES}
            row |= {"seed": seed, "wall_s": time.perf_counter() - t0}
            rows[engine].append(row)
            print(
                f"seed {seed:2d} {engine:6s} " + "  ".join(f"{n} {row[n]:.5f} +- {row[n + '_err']:.5f}" for n in NAMES),
                flush=True,
            )
    print(
        f"\nscene: phi {a.phi} e {a.e} mu {a.mu} k* {a.kstar:g} N {a.particles} strain {a.strain}, "
        f"{a.seeds} seeds per engine"
    )
    for n in NAMES if len(rows) == 2 else ():
        stats = {}
        for engine, rs in rows.items():
            x = np.array([r[n] for r in rs])
            stats[engine] = (
                x.mean(),
                x.std(ddof=1) / math.sqrt(x.size),
                x.std(ddof=1),
                float(np.mean([r[n + "_err"] for r in rs])),
            )
        (md, sd, spd, bd), (ml, sl, spl, bl) = stats["dem"], stats["lammps"]
        diff, sig = ml - md, math.hypot(sd, sl)
        print(
            f"{n:9s} dem {md:.5f} +- {sd:.5f}  lammps {ml:.5f} +- {sl:.5f}  lammps-dem {diff:+.5f} "
            f"({diff / md:+.2%}) +- {sig:.5f}  t = {diff / sig:+.2f}   one run: seed spread "
            f"{spd:.5f}/{spl:.5f}, block error {bd:.5f}/{bl:.5f} (dem/lammps)"
        )
    if a.json:
        with open(a.json, "w") as fh:
            json.dump({"args": vars(a), "rows": rows}, fh, indent=1)


if __name__ == "__main__":
    main()
