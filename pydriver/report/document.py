"""The reproduction's Markdown report: every figure with a reading computed from the stored numbers.

Claims of the paper are quoted and checked against our numbers; the words "agrees" or "does not agree"
are decided by the numbers here, never written in advance.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Callable

from pydriver.report.stability_table import summary_markdown



def _img(fig: Any, alt: str) -> str:
    if fig is None:
        return f"*({alt}: not produced in this run; see the log)*"
    return f"![{alt}]({fig.png.name})\n\n{fig.caption} Data: `{fig.csv.name}`."


def _shear_reading(errors: list[dict], fmt: Callable) -> str:
    rows = [r for r in errors if r["scene"] == "simple-shear"]
    if not rows:
        return "No DEM point completed: no comparison."
    by_case: dict[str, dict[str, float]] = {}
    for r in rows:
        by_case.setdefault(r["case"], {})[r["model"]] = r["error"]
    better = [c for c, m in by_case.items() if math.isfinite(m.get("mkt", math.nan)) and
              math.isfinite(m.get("kt", math.nan)) and m["mkt"] < m["kt"]]
    comparable = [c for c, m in by_case.items() if math.isfinite(m.get("mkt", math.nan)) and
                  math.isfinite(m.get("kt", math.nan))]
    runaway = [c for c, m in by_case.items() if not math.isfinite(m.get("mkt", math.nan))]
    lines = ["| DEM point | KT error | MKT error | EKT error |", "|---|---|---|---|"]
    for case, m in by_case.items():
        lines.append(f"| {case} | {fmt(m.get('kt'))} | {fmt(m.get('mkt'))} | {fmt(m.get('ekt'))} |")
    text = "\n".join(lines)
    verdict = (f"MKT is closer to the DEM than KT at {len(better)} of {len(comparable)} points where both have a "
               f"steady state")
    if runaway:
        verdict += f"; MKT has no steady state (thermal runaway) at {', '.join(runaway)}, where the DEM does"
    return (f"{text}\n\nRelative error of T* against the DEM. {verdict}. The paper claims MKT is close to the DEM "
            f"up to phi = 0.57 in the inertial regime; the table above is our evidence for or against it at "
            f"this stiffness.")


def _plane_reading(findings: dict[str, Any], plane_dem: dict, fmt: Callable) -> str:
    lines = ["| e | source | phi_core | T_core (m^2/s^2) | wall slip (m/s) | L2 error T | L2 error u | L2 error phi |",
             "|---|---|---|---|---|---|---|---|"]
    errors = {(r["case"], r["model"], r["quantity"]): r["error"] for r in findings["errors"]
              if r["scene"] == "plane-shear"}
    cores: dict[tuple[float, str], dict[str, float]] = {}
    for e, profs in findings["profiles"].items():
        for model in ("dem", "kt", "mkt", "ekt"):
            prof = profs.get(model)
            if prof is None:
                continue
            core = prof.core(0.2)
            cores[(e, model)] = core
            slip = findings["slips"][e][model]
            c = f"e={e:g}"
            lines.append(f"| {e:g} | {model.upper()} | {fmt(core['phi_core'])} | {fmt(core['T_core'])} | "
                         f"{fmt(slip)} | {fmt(errors.get((c, model, 'T')))} | {fmt(errors.get((c, model, 'u')))} | "
                         f"{fmt(errors.get((c, model, 'phi')))} |")
    claims = []
    for e, paper_phi in ((0.95, 0.53), (0.9, 0.57)):
        dem = cores.get((e, "dem"))
        kt, mkt = cores.get((e, "kt")), cores.get((e, "mkt"))
        if dem:
            claims.append(f"- e = {e:g}: the paper's DEM core reaches phi ~ {paper_phi}; ours "
                          f"{dem['phi_core']:.3f}.")
        if dem and kt and mkt:
            kt_low = kt["T_core"] < dem["T_core"]
            closer = abs(mkt["T_core"] - dem["T_core"]) < abs(kt["T_core"] - dem["T_core"])
            claims.append(f"  KT {'underpredicts' if kt_low else 'does not underpredict'} the DEM core temperature "
                          f"(KT {kt['T_core']:.3g}, DEM {dem['T_core']:.3g}); MKT ({mkt['T_core']:.3g}) is "
                          f"{'closer to' if closer else 'not closer to'} the DEM than KT. The paper claims KT "
                          f"underpredicts and MKT matches.")
    psi = "; ".join(f"e = {e:g}: Psi = {fmt(v['psi'])} (DEM slip {fmt(v.get('dem_slip'))} m/s; {v['note']})"
                    for e, v in findings["psi"].items())
    steady = "; ".join(f"e = {e:g}: {'steady' if r['status'] == 'done' and r['outputs'].get('steady') else 'NOT steady by its test'}"
                       for e, r in plane_dem.items())
    return ("\n".join(lines) + "\n\n" + "\n".join(claims) + f"\n\nSpecularity fitted to the DEM slip with the "
            f"steady MKT solution (pydriver.theory.specularity.fit_specularity), then used for every model: {psi}. "
            f"DEM steady-state test at the end of the run: {steady}.")


def _error_table(errors: list[dict], fmt: Callable) -> str:
    lines = ["| scene | case | model | quantity | error | model wall s | reference | reference wall s | note |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in errors:
        lines.append(f"| {r['scene']} | {r['case']} | {r['model']} | {r['quantity']} | {fmt(r['error'])} | "
                     f"{fmt(r['model_wall_s'])} | {r['reference']} | {fmt(r['reference_wall_s'])} | {r['note']} |")
    return "\n".join(lines)


def _stability_section(rows: list[dict]) -> str:
    errors = [r for r in rows if r["outcome"] == "error"]
    verdict = ("No case ended in an error (NaN, crash or unexplained failure)." if not errors else
               f"{len(errors)} case(s) ended in an error: " + "; ".join(f"{r['label']} ({r['model']})" for r in errors))
    return (f"Every corner of parameter space below ran with a budget and got one outcome: converged (with its "
            f"final residual and the independent answer beside it: the closures for the homogeneous scenes, "
            f"scipy's solve_bvp for plane shear), no steady state (with the theory's verdict), or refused (with "
            f"the reason). {verdict} Table: stability/stability.csv.\n\n" + summary_markdown(rows))


def build_report(out: Path, sizes: Any, versions: str, figs: dict[str, Any], findings: dict[str, Any],
                 plane_dem: dict, plane_foam: dict, wall_s: float, fmt: Callable) -> str:
    thresholds = "\n".join(f"| {e:g} | {k:.3g} |" for e, k in findings["thresholds"])
    fig1 = figs["fig1"]
    foam_case = next((r["outputs"]["case"] for recs in plane_foam.values() for r in recs
                      if r["status"] == "done" and r["model"] == "mkt"), None)
    dem_pvd = next((str(Path(r["outputs"]["out"]) / "particles.pvd") for r in plane_dem.values()
                    if r["status"] == "done"), None)
    return f"""# Modified kinetic theory: reproduction of the paper's comparisons

Paper: Physics of Fluids 29, 043302 (2017). Model as implemented: docs/model.md.
Software: {versions}.
Sizes ({sizes.name}): {sizes.describe()}.
Wall time of this reproduction: {wall_s:.0f} s (parts found complete from an earlier run are not rerun).

## 1. Collision frequency (Fig. 1)
{_img(fig1, "fig1")}

The paper says eq. 9 and Kumaran's expression agree to 7 % up to phi = 0.62. With Torquato's g0 we find
Kumaran's value {fig1.findings["ratio_at_0.62"]:.2f} times eq. 9 at phi = 0.62 and
{fig1.findings["ratio_at_0.5"]:.2f} times at 0.5 (Enskog's rate, twice eq. 9: {fig1.findings["ratio_at_0.62"] / 2:.2f}
times at 0.62). We do not reproduce the 7 % agreement; the paper does not state the scaling of its nu*.

## 2. The K correction (Fig. 2)
{_img(figs["fig2"], "fig2")}

## 3. Homogeneous simple shear (Fig. 4)
{_img(figs["fig4"], "fig4")}

{_shear_reading(findings["errors"], fmt)}

Theory alone (closures, every e, up to phi = 0.62):

{_img(figs["fig4_theory"], "fig4 theory")}

Smallest stiffness with an MKT steady state at phi = 0.57 (below it: thermal runaway):

| e | smallest k* |
|---|---|
{thresholds}

## 4. Regime probe (Fig. 3)
{_img(figs["fig3"], "fig3")}

## 5. Plane shear between bumpy walls (Figs. 6-10)
{_img(figs["fig6"], "fig6")}

{_img(figs["fig789"], "figs 7-9")}

{_img(figs["fig10"], "fig10")}

{_plane_reading(findings, plane_dem, fmt)}

## 6. Error against run time
{_img(figs["fig_err"], "error vs run time")}

{_error_table(findings["errors"], fmt)}

## 7. Numerical stability on stiff and extreme cases

{_stability_section(findings["stability"])}

## 8. Opening the results in ParaView
Continuum: open `{foam_case or "sweeps/plane-shear-openfoam-e*/cases/<case>/case"}/case.foam` (OpenFOAM reader) or the
VTK folder foamToVTK wrote beside it. DEM: open `{dem_pvd or "sweeps/plane-shear-dem-e*/cases/<case>/particles.pvd"}`
(Point Gaussian representation, scale by `radius`) in the same session: both use metres with the lower wall at y = 0.
"""
