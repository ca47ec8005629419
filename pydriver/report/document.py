"""The reproduction's Markdown report: every figure with a reading computed from the stored numbers.

Claims of the paper are quoted and checked against our numbers; the words "agrees" or "does not agree"
are decided by the numbers here, never written in advance.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydriver.report import readings
from pydriver.report.readings import fmt
from pydriver.report.stability_table import summary_markdown

PAPER_CORE_PHI = {0.95: 0.53, 0.9: 0.57}  # the paper's DEM core solid fractions (Fig. 9)


def _img(fig: Any, alt: str) -> str:
    if fig is None:
        return f"*({alt}: not produced in this run; see the log)*"
    return f"![{alt}]({fig.png.name})\n\n{fig.caption} Data: `{fig.csv.name}`."


def _shear_reading(errors: list[dict]) -> str:
    by_case: dict[str, dict[str, Any]] = {}
    for r in errors:
        if r["scene"] == "simple-shear":
            entry = by_case.setdefault(
                r["case"],
                {
                    "e": r["e"],
                    "phi": r["phi"],
                    "stat": r["reference_stat_error"],
                    "steady": r.get("reference_steady", True),
                    "drift": r.get("reference_drift"),
                },
            )
            entry[r["model"]] = r.get("deviation")  # signed (readings.closer); None: no steady state
            if r.get("deviation") is None and not r.get("runaway", True):
                entry.setdefault("failed", []).append(r["model"])
    return readings.shear_verdicts(
        [
            readings.ShearPoint(
                v["e"],
                v["phi"],
                v.get("kt"),
                v.get("mkt"),
                v.get("ekt"),
                v["stat"],
                v["steady"],
                v["drift"],
                tuple(v.get("failed", ())),
            )
            for v in by_case.values()
        ]
    )


def _dilute_reading(shear_dem: list[dict]) -> str:
    from pydriver.report.plots import dem_over_kt
    from pydriver.theory.dilute_usf import grad_over_navier_stokes

    lowest = {e: pts[0] for e, pts in dem_over_kt(shear_dem).items()}  # the most dilute point of each e
    return readings.dilute_reading(lowest, {e: float(grad_over_navier_stokes(e)) for e in lowest})


def _regime_reading(shear_dem: list[dict]) -> str:
    points: dict[float, list[tuple[float, float, float | None]]] = {}
    for r in shear_dem:
        if r["status"] == "done" and r["outputs"].get("tc_ratio") is not None:  # null: no contact ended
            o = r["outputs"]
            points.setdefault(r["params"]["e"], []).append(
                (r["params"]["phi"], o["tc_ratio"], o.get("elastic_fraction"))
            )
    return readings.regime_reading(points)


def _plane_reading(findings: dict[str, Any], plane_dem: dict) -> str:
    lines = [
        "| e | source | phi_core | T_core (m^2/s^2) | wall slip (m/s) | L2 error T | L2 error u | L2 error phi |",
        "|---|---|---|---|---|---|---|---|",
    ]
    errors = {
        (r["case"], r["model"], r["quantity"]): r["error"] for r in findings["errors"] if r["scene"] == "plane-shear"
    }
    for e, profs in findings["profiles"].items():
        for model in ("dem", "kt", "mkt", "ekt"):
            if model not in profs:
                continue
            core = findings["cores"][(e, model)]
            slip = findings["slips"][e][model]
            c = f"e={e:g}"
            lines.append(
                f"| {e:g} | {model.upper()} | {fmt(core.phi)} | {fmt(core.T)} | "
                f"{fmt(slip)} | {fmt(errors.get((c, model, 'T')))} | {fmt(errors.get((c, model, 'u')))} | "
                f"{fmt(errors.get((c, model, 'phi')))} |"
            )
    claims = []
    for e, paper_phi in PAPER_CORE_PHI.items():
        if e not in findings["profiles"]:
            continue
        dem = findings["cores"].get((e, "dem"))
        models = {m: c for (ee, m), c in findings["cores"].items() if ee == e and m != "dem"}
        claims.append("- " + readings.core_phi_reading(e, paper_phi, dem))
        claims.append("  " + _core_temperature_reading(e, dem, models, findings["psi"].get(e)))
    psi = "; ".join(
        f"e = {e:g}: Psi = {fmt(v['psi'])} (DEM slip {fmt(v.get('dem_slip'))} m/s; {v['note']})"
        for e, v in findings["psi"].items()
    )
    steady = "; ".join(
        f"e = {e:g}: {'steady' if r['status'] == 'done' and r['outputs'].get('steady') else 'NOT steady by its test'}"
        for e, r in plane_dem.items()
    )
    air = "; ".join(
        f"e = {e:g}: {r['outputs'].get('gas_message', 'not judged')}"
        for e, r in plane_dem.items()
        if r["status"] == "done"
    )
    claims.append(f"\nIs the scene dry granular flow? {air or 'no DEM run to judge it at'}.")
    return (
        "\n".join(lines) + "\n\n" + "\n".join(claims) + f"\n\nSpecularity fitted to the DEM slip with the "
        f"steady MKT solution (pydriver.theory.specularity.SpecularityMarch, as the results page fits it), "
        f"then used for every model: {psi}. "
        f"DEM steady-state test at the end of the run: {steady}."
    )


def _core_temperature_reading(e: float, dem: Any, models: dict[str, Any], psi: dict[str, Any] | None) -> str:
    """readings.core_temperature_reading where Psi was fitted to the DEM slip; no verdict at an assumed Psi."""
    if psi is not None and psi.get("note") != "fitted":
        return (
            f"e = {e:g}: no verdict on the core temperature, since Psi was not fitted to the DEM slip "
            f"({psi.get('note')}); the models' rows above ran at that assumed Psi"
        )
    return readings.core_temperature_reading(e, dem, models)


def _density_reading(density: dict[tuple[float, float, str], dict[str, Any]]) -> str:
    if not density:
        return (
            "Other mean solid fractions and walls: not run at these sizes (the full reproduction runs phi_mean "
            "0.19 and 0.35, and the square wall at every e)."
        )
    lines = [
        "Plane shear at other mean solid fractions (e = 0.9) and on other wall lattices (every e); Psi fitted "
        "to each DEM slip, so per box:",
        "",
        "| e | phi_mean | wall | source | phi_core | T_core (m^2/s^2) |",
        "|---|---|---|---|---|---|",
    ]
    claims = []
    for (e, phi_mean, wall), d in sorted(density.items()):
        for model in ("dem", "kt", "mkt", "ekt"):
            c = d["cores"].get(model)
            if c is not None:
                lines.append(f"| {e:g} | {phi_mean:g} | {wall} | {model.upper()} | {fmt(c.phi)} | {fmt(c.T)} |")
        models = {m: c for m, c in d["cores"].items() if m != "dem"}
        steady = "steady" if d["steady"] else "NOT steady by its test"
        claims.append(
            f"- e = {e:g}, phi_mean = {phi_mean:g}, {wall} wall (DEM {steady}; Psi = {fmt(d['psi']['psi'])}, "
            f"{d['psi']['note']}): " + _core_temperature_reading(e, d["cores"].get("dem"), models, d["psi"])
        )
    return "\n".join(lines) + "\n\n" + "\n".join(claims)


def shear_point_table(rows: list[dict]) -> str:
    """The DEM's simple-shear points beside KT, MKT and EKT (T* = T/(gammadot d)^2)."""
    if not rows:
        return "No DEM simple-shear point finished."
    lines = [
        "| e | phi | DEM T* | +- | steady | KT | MKT | EKT | t'/t_DEM | elastic share |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        kt, mkt, ekt = (fmt(r[m], ".4g") for m in ("kt", "mkt", "ekt"))
        lines.append(
            f"| {r['e']:g} | {r['phi']:g} | {fmt(r['T_star'], '.4g')} | {fmt(r['T_star_err'], '.2g')} | "
            f"{'yes' if r['steady'] else 'no'} | {kt} | {mkt} | {ekt} | "
            f"{fmt(r['tc_ratio'], '.3f')} | {fmt(r['elastic_fraction'], '.3f')} |"
        )
    steady = sum(r["steady"] for r in rows)
    return (
        f'{steady} of the {len(rows)} DEM points pass their steady test; "no" means not shown steady '
        f"at this run length.\n\n" + "\n".join(lines)
    )


def _error_table(errors: list[dict]) -> str:
    lines = [
        "| scene | case | model | quantity | error | model wall s | reference | reference wall s | note |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in errors:
        lines.append(
            f"| {r['scene']} | {r['case']} | {r['model']} | {r['quantity']} | {fmt(r['error'])} | "
            f"{fmt(r['model_wall_s'])} | {r['reference']} | {fmt(r['reference_wall_s'])} | {r['note']} |"
        )
    return "\n".join(lines)


def _validity_table(rows: list[dict]) -> str:
    lines = [
        "| e | phi | DEM T* | KT T* | t_c/t_DEM matching the DEM | range from the DEM's error | note |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in sorted(rows, key=lambda r: (r["e"], r["phi"])):
        lines.append(
            f"| {r['e']:g} | {r['phi']:g} | {fmt(r['T_star'])} +- {fmt(r['T_star_err'])} | "
            f"{fmt(r['T_star_kt'])} | {fmt(r['ratio'])} | {fmt(r['ratio_low'])} - {fmt(r['ratio_high'])} | "
            f"{r['note']} |"
        )
    return "\n".join(lines)


def _tradeoff_table(rows: list[dict]) -> str:
    lines = [
        "| scene | case | model | error against the DEM | model wall s | DEM wall s for the same error |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        dem = fmt(r["dem_wall_s_same_error"]) + (" (extrapolated)" if r["extrapolated"] else "")
        lines.append(
            f"| {r['scene']} | {r['case']} | {r['model'].upper()} | {fmt(r['error'])} | {fmt(r['wall_s'])} | {dem} |"
        )
    return "\n".join(lines)


def _size_note(name: str) -> str:
    if name.startswith("full"):
        return (
            "These are the paper's sizes; results.md beside this report is the claim page rendered from this "
            "run's stores (docs/results.md is the same page from the versioned stores in docs/data)."
        )
    return (
        "These sizes are smaller than the paper's (fewer particles, shorter runs): every verdict below is "
        "indicative. The verdicts at the paper's sizes are in docs/results.md (rendered from docs/data)."
    )


def _failures(failed: list[str]) -> str:
    if not failed:
        return "None: every run completed."
    return f"{len(failed)} run(s) failed; the figures above leave them out:\n\n" + "\n".join(f"- {f}" for f in failed)


def _stability_section(rows: list[dict]) -> str:
    errors = [r for r in rows if r["outcome"] == "error"]
    verdict = (
        "No case ended in an error (NaN, crash or unexplained failure)."
        if not errors
        else f"{len(errors)} case(s) ended in an error: " + "; ".join(f"{r['label']} ({r['model']})" for r in errors)
    )
    return (
        f"Every corner of parameter space below ran with a budget and got one outcome: converged (with its "
        f"final residual and the independent answer beside it: the closures for the homogeneous scenes, "
        f"scipy's solve_bvp for plane shear), no steady state (with the theory's verdict), or refused (with "
        f"the reason). {verdict} Table: stability/stability.csv.\n\n" + summary_markdown(rows)
    )


def build_report(
    out: Path,
    sizes: Any,
    versions: str,
    figs: dict[str, Any],
    findings: dict[str, Any],
    shear_dem: list[dict],
    plane_dem: dict,
    plane_foam: dict,
    wall_s: float,
) -> str:
    thresholds = "\n".join(f"| {e:g} | {k:.3g} |" for e, k in findings["thresholds"])
    fig1 = figs["fig1"]
    foam_case = next(
        (
            r["outputs"]["case"]
            for recs in plane_foam.values()
            for r in recs
            if r["status"] == "done" and r["model"] == "mkt"
        ),
        None,
    )
    dem_pvd = next(
        (str(Path(r["outputs"]["out"]) / "particles.pvd") for r in plane_dem.values() if r["status"] == "done"), None
    )
    return f"""# Modified kinetic theory: reproduction of the paper's comparisons

Paper: Physics of Fluids 29, 043302 (2017). Model as implemented: docs/model.md.
Software: {versions}.
Sizes ({sizes.name}): {sizes.describe()}.
Wall time of this reproduction: {wall_s:.0f} s (parts found complete from an earlier run are not rerun).
{_size_note(sizes.name)}

## 1. Collision frequency (Fig. 1)
{_img(fig1, "fig1")}

{readings.collision_frequency_reading(fig1.findings["ratio_at_0.62"], fig1.findings["ratio_at_0.5"])}

## 2. The K correction (Fig. 2)
{_img(figs["fig2"], "fig2")}

{readings.k_forms_reading(figs["fig2"].findings["max_gap_sqrt_pi"], figs["fig2"].findings["max_gap_printed"])}

## 3. Homogeneous simple shear (Fig. 4)
{_img(figs["fig4"], "fig4")}

{_shear_reading(findings["errors"])}

{shear_point_table(findings.get("shear_points", []))}

Theory alone (closures, every e, up to phi = 0.62):

{_img(figs["fig4_theory"], "fig4 theory")}

### The dilute end: KT against the Grad-order limit of uniform shear
{_img(figs.get("fig_dilute"), "dilute reference")}

{_dilute_reading(shear_dem)}

### Where t_c = t_DEM holds: the validity map
{_img(figs["fig_validity"], "validity map")}

{readings.validity_reading(findings["validity"])}

{_validity_table(findings["validity"])}

### MKT's sensitivity to stiffness against the DEM's
{_img(figs["fig_stiffness"], "stiffness scan")}

{readings.stiffness_scan_reading(*findings["stiffness_scan"]) if findings.get("stiffness_scan") else ""}

{readings.size_effect_reading(findings["sizes"])}

{readings.stiffness_response_reading(findings.get("stiffness_alt", []))}

Smallest stiffness with an MKT steady state at phi = 0.57 (below it: thermal runaway):

| e | smallest k* |
|---|---|
{thresholds}

## 4. Regime probe (Fig. 3)
{_img(figs["fig3"], "fig3")}

{_regime_reading(shear_dem)}

## 5. Plane shear between bumpy walls (Figs. 6-10)
{_img(figs["fig6"], "fig6")}

{_img(figs["fig789"], "figs 7-9")}

{_img(figs["fig10"], "fig10")}

{_plane_reading(findings, plane_dem)}

{_density_reading(findings.get("density", {}))}

## 6. Error against run time
What each method costs for a given accuracy: the DEM's statistical error falls with the length of its
average; a continuum model's error against the converged DEM does not fall with its run time.

{_img(figs["fig_tradeoff"], "error trade-off")}

{_tradeoff_table(findings["tradeoff"])}

{readings.tradeoff_reading(findings["tradeoff"])}

Every run of this reproduction, with its error against its reference:

{_img(figs["fig_err"], "error vs run time")}

{_error_table(findings["errors"])}

## 7. Numerical stability on stiff and extreme cases

{_stability_section(findings["stability"])}

## 8. Runs that failed
{_failures(findings["failed"])}

## 9. Opening the results in ParaView
Continuum: open `{foam_case or "sweeps/plane-shear-openfoam-e*/cases/<case>/case"}/case.foam` (OpenFOAM reader) or the
VTK folder foamToVTK wrote beside it. DEM: open `{dem_pvd or "sweeps/plane-shear-dem/cases/<case>/particles.pvd"}`
(Point Gaussian representation, scale by `radius`) in the same session: both use metres with the lower wall at y = 0.
`overlay.py` beside this report does exactly that in one step (`xvfb-run -a pvbatch overlay.py`, or pvpython, or
ParaView's Python shell) and saves `overlay.png`:

{_img(figs.get("overlay"), "ParaView overlay")}
"""
