"""The paper's figures, each written as PNG together with the CSV it is drawn from."""

from __future__ import annotations

import csv
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no screen on the machines this runs on
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from pydriver import closures  # noqa: E402
from pydriver.homogeneous import simple_shear  # noqa: E402

PAPER_RESTITUTIONS = (0.7, 0.8, 0.9, 0.95, 0.99)


@dataclass(frozen=True)
class Figure:
    png: Path
    csv: Path
    caption: str
    findings: dict[str, object] | None = None  # numbers the report quotes, computed with the figure


def write_csv_atomic(path: Path, header: list[str], rows: list[list[object]]) -> None:
    """Write a CSV through a temporary file and a rename, so a reader never sees half a table."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    with os.fdopen(fd, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows(rows)
    os.replace(tmp, path)


def _save(fig: plt.Figure, path: Path) -> None:
    tmp = path.with_name(f".{path.stem}.tmp.png")
    fig.savefig(tmp, dpi=130, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)


def simple_shear_theory(out: Path, kstar: float = 1e5, restitutions: tuple[float, ...] = PAPER_RESTITUTIONS,
                        n_phi: int = 116) -> Figure:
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
        ax.semilogy(steady_phi, [s.T_star for s in mkt if s.steady], "--", color=colour,
                    label=f"MKT e = {e:g}")
        last_steady_phi[e] = None
        if len(steady_phi) < len(phis):
            last = [s for s in mkt if s.steady][-1]
            ax.plot(steady_phi[-1], last.T_star, "x", color=colour, ms=8)
            last_steady_phi[e] = float(steady_phi[-1])
        for p, a, b in zip(phis, kt, mkt):
            rows.append([e, f"{p:.6g}", a.T_star, b.T_star if b.steady else "", b.K if b.steady else "",
                         int(b.steady)])
    ax.set_xlabel(r"solid fraction $\phi$")
    ax.set_ylabel(r"$T/(\dot\gamma d)^2$")
    ax.set_title(f"Homogeneous simple shear: KT (solid), MKT at $k^*$ = {kstar:.0e} (dashed)", fontsize=10)
    ax.legend(fontsize=7, ncol=2)
    ax.grid(True, which="both", alpha=0.3)
    out.mkdir(parents=True, exist_ok=True)
    png, table = out / "fig4_simple_shear_theory.png", out / "fig4_simple_shear_theory.csv"
    _save(fig, png)
    write_csv_atomic(table, ["e", "phi", "T_star_kt", "T_star_mkt", "K_mkt", "mkt_steady"], rows)
    return Figure(png, table, f"Fig. 4 (theory): T* against phi, KT and MKT at k* = {kstar:g}; "
                              "x marks the last MKT steady state before the thermal runaway.",
                  {"last_steady_phi": last_steady_phi})


def k_forms(out: Path) -> Figure:
    """Fig. 2: K(tau_c) from eq. 12 against the Luding fit, read with x = sqrt(pi) tau_c and as printed."""
    tau_c = np.linspace(0.0, 1.0, 201)
    forms = {"exponential": "eq. 12: exp(-2 tau_c)", "luding": "eq. 13, x = sqrt(pi) tau_c",
             "luding-printed": "eq. 13-15 as printed, x = sqrt(pi tau_c)"}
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
    return Figure(png, table, "Fig. 2: K against tau_c. Eq. 12 and the Luding fit agree when x = sqrt(pi) tau_c; "
                              "with x = sqrt(pi tau_c) as eq. 15 is printed they do not.")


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
    write_csv_atomic(table, ["phi", "nu_eq9", "nu_kumaran", "ratio_kumaran_over_eq9"],
                     [[p, a, b, b / a] for p, a, b in zip(phis, eq9, kumaran)])
    ratio_062 = float(kumaran[-1] / eq9[-1])
    return Figure(png, table, "Fig. 1: scaled collision frequency, eq. 9 against Kumaran's expression.",
                  {"ratio_at_0.62": ratio_062, "ratio_at_0.5": float(11.039 / 0.14 / closures.collision_rate(0.5, 1.0, 1.0))})


def minimum_kstar_table(phi: float = 0.57) -> list[tuple[float, float]]:
    """Smallest k* with an MKT steady state at phi for each of the paper's restitutions."""
    from pydriver.homogeneous import minimum_kstar

    return [(e, minimum_kstar(phi, e)) for e in PAPER_RESTITUTIONS]

