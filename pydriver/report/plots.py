"""The paper's figures, each written as PNG together with the CSV it is drawn from."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")  # no screen on the machines this runs on
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from pydriver.atomic import write_csv_atomic  # noqa: E402,F401  (re-exported: plots.write_csv_atomic)
from pydriver.theory import closures  # noqa: E402
from pydriver.theory.homogeneous import simple_shear  # noqa: E402

PAPER_RESTITUTIONS = (0.7, 0.8, 0.9, 0.95, 0.99)


@dataclass(frozen=True)
class Figure:
    png: Path
    csv: Path
    caption: str
    findings: dict[str, object] | None = None  # numbers the report quotes, computed with the figure


def _save(fig: plt.Figure, path: Path) -> None:
    tmp = path.with_name(f".{path.stem}.tmp.png")
    fig.savefig(tmp, dpi=130, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)


def simple_shear_theory(
    out: Path, kstar: float = 1e5, restitutions: tuple[float, ...] = PAPER_RESTITUTIONS, n_phi: int = 116
) -> Figure:
    """Fig. 4, theory part: T* = T/(gammadot d)^2 against phi, KT (solid) and MKT at k* (dashed).

    MKT curves stop where the steady state ceases to exist (thermal runaway); the stop is marked.
    """
    phis = np.linspace(0.05, 0.62, n_phi)
    rows: list[list[object]] = []
    last_steady_phi: dict[float, float | None] = {}
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    colours = plt.cm.viridis(np.linspace(0.0, 0.9, len(restitutions)))
    for e, colour in zip(restitutions, colours):
        kt = [simple_shear(p, e, "kt") for p in phis]
        mkt = [simple_shear(p, e, "mkt", kstar=kstar) for p in phis]
        ax.semilogy(phis, [s.T_star for s in kt], "-", color=colour, label=f"KT e = {e:g}")
        steady_phi = [p for p, s in zip(phis, mkt) if s.steady]
        ax.semilogy(steady_phi, [s.T_star for s in mkt if s.steady], "--", color=colour, label=f"MKT e = {e:g}")
        last_steady_phi[e] = None
        if len(steady_phi) < len(phis):
            last = [s for s in mkt if s.steady][-1]
            if last.T_star is not None:  # a steady state has it
                ax.plot(steady_phi[-1], last.T_star, "x", color=colour, ms=8)
            last_steady_phi[e] = float(steady_phi[-1])
        for p, a, b in zip(phis, kt, mkt):
            rows.append([e, f"{p:.6g}", a.T_star, b.T_star if b.steady else "", b.K if b.steady else "", int(b.steady)])
    ax.set_xlabel(r"solid fraction $\phi$")
    ax.set_ylabel(r"$T/(\dot\gamma d)^2$")
    ax.set_title(f"Homogeneous simple shear: KT (solid), MKT at $k^*$ = {kstar:.0e} (dashed)", fontsize=10)
    ax.legend(fontsize=7, ncol=2)
    ax.grid(True, which="both", alpha=0.3)
    out.mkdir(parents=True, exist_ok=True)
    png, table = out / "fig4_simple_shear_theory.png", out / "fig4_simple_shear_theory.csv"
    _save(fig, png)
    write_csv_atomic(table, ["e", "phi", "T_star_kt", "T_star_mkt", "K_mkt", "mkt_steady"], rows)
    return Figure(
        png,
        table,
        f"Fig. 4 (theory): T* against phi, KT and MKT at k* = {kstar:g}; "
        "x marks the last MKT steady state before the thermal runaway.",
        {"last_steady_phi": last_steady_phi},
    )


def k_forms(out: Path) -> Figure:
    """Fig. 2: K(tau_c) from eq. 12 against the Luding fit, read with x = sqrt(pi) tau_c and as printed."""
    tau_c = np.linspace(0.0, 1.0, 201)
    forms: dict[closures.KForm, str] = {
        "exponential": "eq. 12: exp(-2 tau_c)",
        "luding": "eq. 13, x = sqrt(pi) tau_c",
        "luding-printed": "eq. 13-15 as printed, x = sqrt(pi tau_c)",
    }
    values = {f: closures.k_of_tau(tau_c, f) for f in forms}
    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    for (form, label), style in zip(forms.items(), ("-", "--", ":")):
        ax.plot(tau_c, values[form], style, label=label)
    ax.set_xlabel(r"$\tau_c = t_c / t_E$")
    ax.set_ylabel("K")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    png, table = out / "fig2_K_forms.png", out / "fig2_K_forms.csv"
    out.mkdir(parents=True, exist_ok=True)
    _save(fig, png)
    write_csv_atomic(table, ["tau_c", *forms], [[t, *(values[f][i] for f in forms)] for i, t in enumerate(tau_c)])
    gaps = {f: float(np.max(np.abs(values[f] - values["exponential"]))) for f in ("luding", "luding-printed")}
    return Figure(
        png,
        table,
        "Fig. 2: K against tau_c, eq. 12 and the Luding fit in both readings of eq. 15.",
        {"max_gap_sqrt_pi": gaps["luding"], "max_gap_printed": gaps["luding-printed"]},
    )


def collision_frequency(out: Path) -> Figure:
    """Fig. 1: the scaled collision frequency nu* = t_E^-1 d / sqrt(T) of eq. 9 against Kumaran's fit.

    Eq. 9 gives nu* = 12 phi g0 / sqrt(pi); Kumaran's DEM-based expression is nu* = 11.039/(0.64 - phi).
    The paper says they agree to 7 % up to phi = 0.62; the ratio is written with the figure so that a
    reader sees how far that holds with Torquato's g0.
    """
    phis = np.linspace(0.3, 0.62, 161)
    eq9 = closures.collision_rate(phis, 1.0, 1.0)  # d = T = 1: nu* directly
    kumaran = 11.039 / (0.64 - phis)
    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    ax.semilogy(phis, eq9, "-", label=r"eq. 9: $12\phi g_0/\sqrt{\pi}$ (Torquato $g_0$)")
    ax.semilogy(phis, 2 * eq9, "-.", label="Enskog: twice eq. 9")
    ax.semilogy(phis, kumaran, "--", label=r"Kumaran: $11.039/(0.64-\phi)$")
    ax.set_xlabel(r"$\phi$")
    ax.set_ylabel(r"$\nu^* = t_E^{-1} d/\sqrt{T}$")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    out.mkdir(parents=True, exist_ok=True)
    png, table = out / "fig1_collision_frequency.png", out / "fig1_collision_frequency.csv"
    _save(fig, png)
    write_csv_atomic(
        table,
        ["phi", "nu_eq9", "nu_kumaran", "ratio_kumaran_over_eq9"],
        [[p, a, b, b / a] for p, a, b in zip(phis, eq9, kumaran)],
    )
    ratio_062 = float(kumaran[-1] / eq9[-1])
    return Figure(
        png,
        table,
        "Fig. 1: scaled collision frequency, eq. 9 against Kumaran's expression.",
        {"ratio_at_0.62": ratio_062, "ratio_at_0.5": float(11.039 / 0.14 / closures.collision_rate(0.5, 1.0, 1.0))},
    )


def minimum_kstar_table(phi: float = 0.57) -> list[tuple[float, float]]:
    """Smallest k* with an MKT steady state at phi for each of the paper's restitutions."""
    from pydriver.theory.homogeneous import minimum_kstar

    return [(e, minimum_kstar(phi, e)) for e in PAPER_RESTITUTIONS]


# ------------------------------------------------------------------ figures from runs (the reproduction)
def _ok(records: list[dict], model: str | None = None) -> list[dict]:
    return [r for r in records if r["status"] == "done" and (model is None or r["model"] == model)]


def simple_shear_overlay(
    out: Path, foam: list[dict], dem: list[dict], kstar: float, restitutions: tuple[float, ...] = PAPER_RESTITUTIONS
) -> Figure:
    """Fig. 4: T* against phi; KT (solid) and MKT (dashed) from the OpenFOAM solver, DEM points with error bars."""
    fig, ax = plt.subplots(figsize=(6.6, 4.8))
    colours = dict(zip(restitutions, plt.cm.viridis(np.linspace(0.0, 0.9, len(restitutions)))))
    rows: list[list[object]] = []
    for e in restitutions:
        for model, style in (("kt", "-"), ("mkt", "--")):
            pts = sorted(
                (r["params"]["phi"], r["outputs"]["T_star"])
                for r in _ok(foam, model)
                if r["params"]["e"] == e and r["outputs"].get("steady") and r["outputs"].get("T_star")
            )
            if pts:
                ax.semilogy(*zip(*pts), style, color=colours[e], label=f"{model.upper()} e = {e:g}")
            rows += [["openfoam", model, e, p, t, ""] for p, t in pts]
        dem_pts = sorted(
            (r["params"]["phi"], r["outputs"]["T_star"], r["outputs"]["T_star_err"])
            for r in _ok(dem)
            if r["params"]["e"] == e
        )
        if dem_pts:
            phi, t, err = zip(*dem_pts)
            ax.errorbar(phi, t, yerr=err, fmt="o", color=colours[e], ms=5, capsize=3, label=f"DEM e = {e:g}")
            rows += [["dem", "dem", e, p, tt, ee] for p, tt, ee in dem_pts]
    ax.set_xlabel(r"solid fraction $\phi$")
    ax.set_ylabel(r"$T/(\dot\gamma d)^2$")
    ax.set_title(f"Simple shear, k* = {kstar:.0e}: OpenFOAM KT (solid), MKT (dashed), DEM (points)", fontsize=9)
    ax.legend(fontsize=6, ncol=3)
    ax.grid(True, which="both", alpha=0.3)
    png, table = out / "fig4_simple_shear.png", out / "fig4_simple_shear.csv"
    _save(fig, png)
    write_csv_atomic(table, ["source", "model", "e", "phi", "T_star", "T_star_err"], rows)
    return Figure(
        png,
        table,
        f"Fig. 4: T* against phi at k* = {kstar:g}: KT and MKT curves from the OpenFOAM "
        "solver (one-cell cases), DEM points with block-averaged error bars.",
    )


def regime_probe(out: Path, dem: list[dict]) -> Figure:
    """The paper's Fig. 3 reading: measured mean contact time over t_DEM against phi, from the DEM runs."""
    fig, ax = plt.subplots(figsize=(5.6, 4.0))
    rows = []
    for e in sorted({r["params"]["e"] for r in _ok(dem)}):
        pts = sorted(
            (r["params"]["phi"], r["outputs"]["tc_ratio"], r["outputs"].get("elastic_fraction"))
            for r in _ok(dem)
            if r["params"]["e"] == e and r["outputs"].get("tc_ratio") is not None
        )
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=f"e = {e:g}")
        rows += [[e, *p] for p in pts]
    ax.axhline(1.5, color="grey", ls=":", lw=1)
    ax.axhline(2.0, color="grey", ls="--", lw=1)
    ax.set_xlabel(r"$\phi$")
    ax.set_ylabel(r"$t'_{DEM}/t_{DEM}$")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    png, table = out / "fig3_contact_time_ratio.png", out / "fig3_contact_time_ratio.csv"
    _save(fig, png)
    write_csv_atomic(table, ["e", "phi", "tc_ratio", "elastic_fraction"], rows)
    return Figure(
        png,
        table,
        "Regime probe (the paper's Fig. 3 reading): measured mean contact duration over "
        "the binary t_DEM; 1.5 (dotted) bounds the inertial regime, 2 (dashed) marks departure.",
    )


_MODEL_STYLE: dict[str, dict[str, Any]] = {
    "dem": dict(ls="none", marker="o", ms=4, color="k", label="DEM"),
    "kt": dict(ls="--", color="tab:blue", label="KT"),
    "mkt": dict(ls="-", color="tab:red", label="MKT"),
    "ekt": dict(ls="-.", color="tab:green", label="EKT"),
}


def plane_shear_profiles(out: Path, profiles: dict, U: float, H: float = 0.2) -> Figure:
    """Figs. 7-9: T, 2u/U and phi against y/H, DEM dots, KT dashed, MKT line, one column per e."""
    es = list(profiles)
    fig, axes = plt.subplots(3, max(1, len(es)), figsize=(4.2 * max(1, len(es)), 9.0), squeeze=False)
    rows = []
    for j, e in enumerate(es):
        for model in ("dem", "kt", "mkt"):
            prof = profiles[e].get(model)
            if prof is None:
                continue
            style = _MODEL_STYLE[model]
            for i, (values, _name) in enumerate(((prof.T, "T"), (2 * prof.u / U, "2u/U"), (prof.phi, "phi"))):
                axes[i][j].plot(prof.y / H, values, **style)
            rows += [[e, model, y, u, T, p] for y, u, T, p in zip(prof.y, prof.u, prof.T, prof.phi)]
        axes[0][j].set_title(f"e = {e:g}")
        for i, label in enumerate((r"$T$ (m$^2$/s$^2$)", r"$2u/U$", r"$\phi$")):
            axes[i][j].set_ylabel(label)
            axes[i][j].grid(True, alpha=0.3)
        axes[2][j].set_xlabel("y/H")
        axes[0][j].legend(fontsize=8)
    png, table = out / "fig7_9_plane_shear_profiles.png", out / "fig7_9_plane_shear_profiles.csv"
    _save(fig, png)
    write_csv_atomic(table, ["e", "model", "y", "u", "T", "phi"], rows)
    return Figure(
        png,
        table,
        "Figs. 7-9: plane-shear profiles of T, 2u/U and phi: DEM (dots), KT (dashed), "
        "MKT (line), OpenFOAM at the specularity fitted to the DEM slip.",
    )


def plane_shear_temperature_models(out: Path, profiles: dict, H: float = 0.2) -> Figure:
    """Fig. 10: KT, EKT, MKT and DEM temperature profiles."""
    es = list(profiles)
    fig, axes = plt.subplots(1, max(1, len(es)), figsize=(4.4 * max(1, len(es)), 3.8), squeeze=False)
    rows = []
    for j, e in enumerate(es):
        for model in ("dem", "kt", "ekt", "mkt"):
            prof = profiles[e].get(model)
            if prof is not None:
                axes[0][j].plot(prof.y / H, prof.T, **_MODEL_STYLE[model])
                rows += [[e, model, y, T] for y, T in zip(prof.y, prof.T)]
        axes[0][j].set_title(f"e = {e:g}")
        axes[0][j].set_xlabel("y/H")
        axes[0][j].set_ylabel(r"$T$ (m$^2$/s$^2$)")
        axes[0][j].grid(True, alpha=0.3)
        axes[0][j].legend(fontsize=8)
    png, table = out / "fig10_temperature_models.png", out / "fig10_temperature_models.csv"
    _save(fig, png)
    write_csv_atomic(table, ["e", "model", "y", "T"], rows)
    return Figure(png, table, "Fig. 10: temperature profiles of KT, EKT, MKT (OpenFOAM) and the DEM.")


def error_against_time(out: Path, rows: list[dict]) -> Figure:
    """Error against wall time, one marker per row of the error table."""
    fig, ax = plt.subplots(figsize=(6.2, 4.4))
    marker = {"simple-shear": "o", "plane-shear": "s", "plane-shear mesh": "^", "simple-shear DEM": "x"}
    colour = {"kt": "tab:blue", "mkt": "tab:red", "ekt": "tab:green", "dem": "k"}
    seen = set()
    for r in rows:
        if not (np.isfinite(r["error"]) and np.isfinite(r["model_wall_s"]) and r["error"] > 0):
            continue
        label = f"{r['scene']} {r['model'].upper()}"
        ax.loglog(
            r["model_wall_s"],
            r["error"],
            marker.get(r["scene"], "."),
            color=colour.get(r["model"], "grey"),
            label=None if label in seen else label,
            ms=6,
            mfc="none" if r["scene"].endswith("mesh") else None,
        )
        seen.add(label)
    ax.set_xlabel("wall time of the run, s")
    ax.set_ylabel("relative error (against DEM; mesh: against finest; DEM: statistical)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    png = out / "error_vs_runtime.png"
    _save(fig, png)
    return Figure(png, out / "error_vs_runtime.csv", "Error against run time for every run of the reproduction.")


def _finish(
    fig: plt.Figure,
    ax: plt.Axes,
    out: Path,
    stem: str,
    header: list[str],
    rows: list[list[object]],
    caption: str,
    legend_columns: int = 1,
) -> Figure:
    """Legend and grid, then the PNG and the CSV it is drawn from (both atomically): one figure's last steps."""
    ax.legend(fontsize=7, ncol=legend_columns)
    ax.grid(True, which="both", alpha=0.3)
    png, csv_path = out / f"{stem}.png", out / f"{stem}.csv"
    _save(fig, png)
    write_csv_atomic(csv_path, header, rows)
    return Figure(png, csv_path, caption)


def validity_map(out: Path, rows: list[dict]) -> Figure:
    """t_c/t_DEM that would make MKT's T* equal each DEM point's, with the DEM's error carried through.

    rows: e, phi, ratio, ratio_low, ratio_high (nan where no t_c >= 0 exists: DEM colder than KT)."""
    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    table = []
    es = sorted({r["e"] for r in rows})
    colours = dict(zip(es, plt.cm.viridis(np.linspace(0.0, 0.9, max(1, len(es))))))
    for e in es:
        pts = sorted((r["phi"], r["ratio"], r["ratio_low"], r["ratio_high"]) for r in rows if r["e"] == e)
        ok = [p for p in pts if np.isfinite(p[1])]
        if ok:
            phi, ratio, low, high = (np.array(v) for v in zip(*ok))
            low = np.where(np.isfinite(low), low, 0.0)
            high = np.where(np.isfinite(high), high, ratio)
            ax.errorbar(
                phi, ratio, yerr=[ratio - low, high - ratio], fmt="o-", color=colours[e], capsize=3, label=f"e = {e:g}"
            )
        cold = [p[0] for p in pts if not np.isfinite(p[1])]
        if cold:
            ax.plot(cold, [0.0] * len(cold), "v", color=colours[e], ms=7, mfc="none")
        table += [[e, *p] for p in pts]
    ax.axhline(1.0, color="grey", ls="--", lw=1, label="t_c = t_DEM (the paper's MKT)")
    ax.set_xlabel(r"$\phi$")
    ax.set_ylabel(r"$t_c/t_{DEM}$ matching the DEM's $T^*$")
    ax.set_title("MKT validity map (open triangles at 0: DEM colder than KT, no t_c)", fontsize=9)
    return _finish(
        fig,
        ax,
        out,
        "fig_validity_map",
        ["e", "phi", "ratio", "ratio_low", "ratio_high"],
        table,
        "MKT validity map: for every DEM point, the contact time t_c (over t_DEM) that "
        "makes MKT's steady T* equal the DEM's, with the range from the DEM's error bar. "
        "A diagnostic beside the paper's model, not a substitute for it.",
    )


def stiffness_scan(out: Path, dem: list[dict], phi: float, e: float) -> Figure:
    """T* against k* at one (phi, e): DEM points, KT (independent of k*) and MKT with t_c = t_DEM."""
    kstars = np.geomspace(1e3, 1e7, 121)
    kt = simple_shear(phi, e, "kt").T_star
    mkt = [simple_shear(phi, e, "mkt", kstar=k) for k in kstars]
    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    if kt is not None:  # KT has a steady state for every e < 1
        ax.axhline(kt, color="tab:blue", ls="--", label="KT")
    steady = [(k, s.T_star) for k, s in zip(kstars, mkt) if s.steady]
    if steady:
        ax.loglog(*zip(*steady), "-", color="tab:red", label=r"MKT, $t_c = t_{DEM}$")
    pts = sorted((r["params"]["kstar"], r["outputs"]["T_star"], r["outputs"]["T_star_err"]) for r in _ok(dem))
    if pts:
        k, t, err = zip(*pts)
        ax.errorbar(k, t, yerr=err, fmt="ko", capsize=3, label="DEM")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$k^* = k_n/(\rho d^3 \dot\gamma^2)$")
    ax.set_ylabel(r"$T^*$")
    ax.set_title(f"Stiffness scan, phi = {phi:g}, e = {e:g}", fontsize=9)
    return _finish(
        fig,
        ax,
        out,
        "fig_stiffness_scan",
        ["source", "kstar", "T_star", "T_star_err"],
        [["dem", *p] for p in pts] + [["mkt", k, s, ""] for k, s in steady] + [["kt", "", kt, ""]],
        f"Stiffness scan at phi = {phi:g}, e = {e:g}: DEM T* against k*, with KT (no k*) and MKT with t_c = t_DEM.",
    )


def error_tradeoff(out: Path, dem_lengths: dict[str, list[dict]], models: list[dict]) -> Figure:
    """The DEM's statistical error against its wall time (one curve per scene), each model as a point."""
    fig, ax = plt.subplots(figsize=(6.2, 4.4))
    colour = {"kt": "tab:blue", "mkt": "tab:red", "ekt": "tab:green"}
    rows = []
    for (scene, series), style in zip(dem_lengths.items(), ("k-", "k--", "k:")):
        pts = [(r["wall_s"], r["rel_error"]) for r in series if np.isfinite(r["rel_error"]) and r["rel_error"] > 0]
        if pts:
            ax.loglog(*zip(*pts), style, marker=".", label=f"DEM {scene}: statistical error")
        rows += [[scene, "dem", r["length_s"], r["wall_s"], r["rel_error"]] for r in series]
    for m in models:
        if np.isfinite(m["error"]) and m["error"] > 0 and np.isfinite(m["wall_s"]):
            ax.loglog(
                m["wall_s"],
                m["error"],
                "s" if m["scene"] == "plane-shear" else "o",
                color=colour.get(m["model"], "grey"),
                label=f"{m['model'].upper()} {m['scene']}",
            )
        rows.append([m["scene"], m["model"], "", m["wall_s"], m["error"]])
    ax.set_xlabel("wall time, s")
    ax.set_ylabel("relative error of T (model: against the DEM)")
    return _finish(
        fig,
        ax,
        out,
        "fig_error_tradeoff",
        ["scene", "method", "dem_length_s", "wall_s", "rel_error"],
        rows,
        "Cost for a given accuracy: the DEM's statistical error of T against its wall time (averages over "
        "the first part of one long run), and each continuum model's error against the DEM at its own "
        "wall time.",
    )


def dem_over_kt(dem: list[dict]) -> dict[float, list[tuple[float, float, float]]]:
    """Per e, sorted by phi: (phi, T*_DEM / T*_KT, its error) for every completed DEM point."""
    by_e: dict[float, list[tuple[float, float, float]]] = {}
    for r in _ok(dem):
        e, phi = r["params"]["e"], r["params"]["phi"]
        kt = simple_shear(phi, e, "kt").T_star
        by_e.setdefault(e, []).append((phi, r["outputs"]["T_star"] / kt, r["outputs"]["T_star_err"] / kt))
    return {e: sorted(pts) for e, pts in sorted(by_e.items())}


def dilute_reference(out: Path, dem: list[dict]) -> Figure:
    """DEM T* over KT's against phi, beside the dilute uniform-shear limit T_Grad/T_NS (dashed, phi -> 0).

    KT's dilute end is the Navier-Stokes temperature; steady uniform shear is not a Navier-Stokes state,
    and the Grad-order solution shows by how much the DEM may lie below KT even where the gas is dilute."""
    from pydriver.theory.dilute_usf import grad_over_navier_stokes

    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    rows: list[list[object]] = []
    ratios = dem_over_kt(dem)
    colours = dict(zip(ratios, plt.cm.viridis(np.linspace(0.0, 0.9, max(1, len(ratios))))))
    for e, pts in ratios.items():
        phi, ratio, err = zip(*pts)
        ax.errorbar(phi, ratio, yerr=err, fmt="o-", color=colours[e], capsize=3, label=f"DEM/KT e = {e:g}")
        grad = float(grad_over_navier_stokes(e))
        ax.plot([0.0, 0.15], [grad, grad], "--", color=colours[e], label=f"dilute Grad/NS e = {e:g}")
        rows += [[e, p, q, s, grad] for p, q, s in pts]
    ax.axhline(1.0, color="grey", lw=1)
    ax.set_xlabel(r"$\phi$")
    ax.set_ylabel(r"$T^*_{DEM} / T^*_{KT}$")
    return _finish(
        fig,
        ax,
        out,
        "fig_dilute_reference",
        ["e", "phi", "dem_over_kt", "err", "grad_over_ns_dilute"],
        rows,
        "DEM T* over KT's against phi; dashed: the dilute limit of uniform shear at Grad order over "
        "Navier-Stokes order (Santos, Garzo and Dufty 2004), where KT's dilute end is Navier-Stokes.",
        legend_columns=2,
    )
