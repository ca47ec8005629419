"""Plane shear with granularFoam: time to steady state per mesh size, and the mesh convergence against the
independent steady solution of pydriver.theory.plane_shear_bvp (scipy solve_bvp). Not a test: prints a table.

    .venv/bin/python benchmarks/foam_plane_shear.py [--model kt] [--cells 20 40 80 160] [--json out.json]

Times: `wall_s` is granularFoam's own wall time on the mesh (pydriver.foam.run), `solver_s` adds the runs
of a mesh-sequenced start (coarse_start: cells > 80 start from the steady state on cells/4), `bvp_wall_s`
is the wall time of plane_shear_bvp.solve at its default tolerance and nodes on the same case (best of 3,
in this run), `ratio_to_bvp` = solver_s / bvp_wall_s (issue 21's goal: at most 3).

Errors per mesh (cell-centre values against the BVP interpolated there):
  phi: max |phi - phi_bvp|;  u: max |u - u_bvp| / (U/2);  T: max |T - T_bvp| / max T_bvp;
  and the core values at mid-height. Observed order p = log2(e_N / e_2N).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from pydriver.foam import command as run_cli
from pydriver.foam import scenes
from pydriver.theory import plane_shear_bvp as bvp
from pydriver.theory.closures import Granular


def _steps(case: str) -> int | None:
    """The accepted pseudo-time steps of the fine run (granularFoam's status file)."""
    status = Path(case) / "postProcessing" / "granularFoam" / "status.json"
    return json.loads(status.read_text())["acceptedSteps"] if status.exists() else None


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--model", default="kt", choices=("kt", "mkt", "ekt"))
    ap.add_argument("--cells", type=int, nargs="+", default=[20, 40, 80, 160])
    ap.add_argument("--tolerance", type=float, default=1e-9)
    ap.add_argument("--json", default=None)
    ap.add_argument("--set", dest="sets", action="append", default=[])
    args = ap.parse_args()
    given = scenes.parse_sets("plane-shear", args.sets)
    p = scenes.resolve("plane-shear", args.model, given)
    case = bvp.PlaneShearCase(
        mat=Granular(d=p["d"], rho=p["rho"], e=p["e"], g0_form=p["g0_form"], mu_form=p["mu_form"]),
        model=args.model,
        t_c=p["t_c"],
        H=p["H"],
        U=p["U"],
        phi_mean=p["phi_mean"],
        specularity=p["specularity"],
        e_wall=p["e_wall"],
        wall_form=p["wall_form"],
        energy_bc=p["flux_form"],
        k_form=p["k_form"],
    )
    bvp_times = []
    for _ in range(3):  # the BVP at its defaults, as a user calls it: the time to compare with
        t0 = time.perf_counter()
        bvp.solve(case).raise_if_failed()
        bvp_times.append(time.perf_counter() - t0)
    bvp_wall_s = min(bvp_times)
    print(f"BVP at its default tolerance: {bvp_wall_s:.3f} s (best of 3)")
    t0 = time.perf_counter()
    ref = bvp.solve(case, tol=1e-9, n_points=401)
    print(
        f"BVP ({args.model}): {ref.status}, phi_core {ref.phi_core:.6f}, T_core {ref.T_core:.6e}, "
        f"slip {ref.slip_velocity:.6f} m/s ({time.perf_counter() - t0:.1f} s)"
    )
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.cells:
            out = run_cli.run_scene(
                "plane-shear",
                args.model,
                {**given, "cells": n, "tolerance": args.tolerance},
                Path(tmp) / f"c{n}",
                show_progress=False,
            )
            data = np.loadtxt(out["profiles"], delimiter=",", skiprows=1)
            y, u, T, phi = data.T
            solver_s = out["wall_s"] + out.get("coarse_wall_s", 0.0)
            rows.append(
                {
                    "cells": n,
                    "wall_s": out["wall_s"],
                    "solver_s": solver_s,
                    "ratio_to_bvp": solver_s / bvp_wall_s,
                    "coarse_start_cells": out.get("coarse_start_cells"),
                    "total_s": out["total_s"],
                    "accepted_steps": _steps(out["case"]),
                    "steady": out["steady"],
                    "mass_error": out["mass_error"],
                    "phi_core": out["phi_core"],
                    "T_core": out["T_core"],
                    "slip": out["slip"],
                    "err_phi": float(np.max(np.abs(phi - np.interp(y, ref.y, ref.phi)))),
                    "err_u": float(np.max(np.abs(u - np.interp(y, ref.y, ref.u))) / (p["U"] / 2)),
                    "err_T": float(np.max(np.abs(T - np.interp(y, ref.y, ref.T))) / np.max(ref.T)),
                    "err_phi_core": abs(out["phi_core"] - ref.phi_core),
                    "err_T_core": abs(out["T_core"] - ref.T_core) / ref.T_core,
                    "err_slip": abs(out["slip"] - ref.slip_velocity) / ref.slip_velocity,
                }
            )
            r = rows[-1]
            seq = f" (with the {r['coarse_start_cells']}-cell start)" if r["coarse_start_cells"] else ""
            print(
                f"{n:5d} cells: {r['solver_s']:7.2f} s{seq}, {r['ratio_to_bvp']:.1f}x the BVP, "
                f"{r['accepted_steps']} steps, steady {r['steady']}, mass error {r['mass_error']:.1e}, "
                f"phi_core {r['phi_core']:.5f}, T_core {r['T_core']:.4e}, slip {r['slip']:.5f}",
                flush=True,
            )
    keys = ["err_phi", "err_u", "err_T", "err_phi_core", "err_T_core", "err_slip"]
    print("\n cells " + " ".join(f"{k:>13s}" for k in keys) + "   (observed order in brackets)")
    for i, r in enumerate(rows):
        cells = []
        for k in keys:
            order = ""
            if i > 0 and r[k] > 0 and rows[i - 1][k] > 0:
                order = f"({math.log(rows[i - 1][k] / r[k]) / math.log(r['cells'] / rows[i - 1]['cells']):.2f})"
            cells.append(f"{r[k]:.2e}{order:>7s}")
        print(f"{r['cells']:6d} " + " ".join(f"{c:>13s}" for c in cells))
    if args.json:
        Path(args.json).write_text(
            json.dumps(
                {
                    "bvp": {"phi_core": ref.phi_core, "T_core": ref.T_core, "slip": ref.slip_velocity},
                    "bvp_wall_s": bvp_wall_s,
                    "bvp_wall_s_all": bvp_times,
                    "load_1min": os.getloadavg()[0],
                    "rows": rows,
                },
                indent=1,
            )
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
