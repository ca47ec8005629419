"""The k* map: the DEM simple shear over stiffness, kept in a versioned store, and the verdict map rendered
from it (docs/report.md, "The k* map").

The store (`docs/data/dem-simple-shear.csv`) holds one row per DEM run: its point (k*, e, phi, N, strain),
T* with its block error, the DEM's own steady test and T*'s fitted change across the averaging window
(relative), t'/t_DEM, p* and tau*, the run's scene identity where it has one, and the commit, date and
units it ran at. `collect` fills it from sweep output folders; `render` computes KT, MKT (t_c = t_DEM) and
EKT at every stored point with pydriver.theory, judges them by readings.closer, and writes the page, the
regime-map figure and the per-e threshold. Every sentence of the page is computed here from numbers
(tests/report/test_kstar_map.py flips each one); nothing about the outcome is typed in.
"""

from __future__ import annotations

import datetime as dt
import json
import math
import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydriver.atomic import write_atomic, write_text_atomic
from pydriver.report.readings import (
    PAPER_MKT_LIMIT_PHI,
    SEPARATION_SIGMAS,
    STORE_MIN_STRAIN,
    STORE_PARTICLES,
    Claim,
    Support,
    best_runs,
    closer,
    dem_sigma,
    fmt,
)
from pydriver.report.store import PROVENANCE, Layout, case_dirs, case_source

#: the store's columns, in order, with their types
COLUMNS: dict[str, type] = {
    "kstar": float,
    "e": float,
    "phi": float,
    "particles": int,
    "strain": float,
    "T_star": float,
    "T_star_err": float,
    "steady": bool,
    "trend_rel": float,
    "tc_ratio": float,
    "p_star": float,
    "p_star_err": float,
    "tau_star": float,
    "tau_star_err": float,
    "elastic_fraction": float,
    **PROVENANCE,
}
#: a run's point: what two runs of the same physics share (the merge key of a run without a scene identity)
KEY = ("kstar", "e", "phi", "particles", "strain")

#: the map's grid (the "When MKT helps" issue): k* -> (e values, phi values); N = 2000, strain >= 100
_PHIS = (0.4, 0.5, 0.55, 0.57, 0.6)
GRID: dict[float, tuple[tuple[float, ...], tuple[float, ...]]] = {
    2e4: ((0.7, 0.9, 0.95, 0.99), _PHIS),
    1e5: ((0.7, 0.9, 0.95, 0.99), _PHIS),
    1e6: ((0.7, 0.9, 0.95, 0.99), _PHIS),
    1e7: ((0.9, 0.99), (0.5, 0.57)),
}
GRID_PARTICLES = STORE_PARTICLES  # the grid's runs are the paper's size (readings.at_paper_size)
GRID_MIN_STRAIN = STORE_MIN_STRAIN

#: the verdict of one point, in the figure's colours
VERDICTS = {
    "MKT closer": "tab:green",
    "KT closer": "tab:blue",
    "EKT closest": "tab:purple",
    "not told apart": "0.6",
    "MKT runs away": "tab:red",
    "undecided": "white",
}


# ------------------------------------------------------------------ the store
LAYOUT = Layout(COLUMNS, KEY)


def read_store(path: str | os.PathLike) -> list[dict[str, Any]]:
    """The stored runs (an absent file: none)."""
    return LAYOUT.read(path)


def write_store(path: str | os.PathLike, rows: Iterable[dict[str, Any]]) -> None:
    """Write the store atomically, sorted by point (the same runs give the same file)."""
    LAYOUT.write(path, rows)


def merge(
    stored: Sequence[dict[str, Any]], new: Sequence[dict[str, Any]]
) -> tuple[list[dict[str, Any]], dict[str, int]]:
    """The store with the new rows merged in (store.Layout.merge: by scene identity, then by point)."""
    rows, counts, _ = LAYOUT.merge(stored, new)
    return rows, counts


def _units(case: Path) -> str:
    meta = case / "metadata.json"
    params = json.loads(meta.read_text()).get("params", {}) if meta.is_file() else {}
    if not params:
        return ""
    d, rho, rate = params.get("d"), params.get("rho"), params.get("gammadot")
    if (d, rho, rate) == (1.0, 1.0, 1.0):
        return "reduced (d = 1, rho = 1, gammadot = 1)"
    return f"SI (d = {d:g} m, rho = {rho:g} kg/m^3, gammadot = {rate:g} 1/s)"


def run_row(case: Path, commit: str | None = None) -> dict[str, Any] | None:
    """The store's row of one finished DEM simple-shear case folder (None: not one). The date is the UTC day
    its result.json was written; the commit is the one given, else the one the case recorded (sweeps record it)."""
    record = json.loads((case / "result.json").read_text())
    if record.get("status") != "done" or record.get("scene") != "simple-shear" or record.get("model") != "dem":
        return None
    p, o = record.get("params", {}), record.get("outputs", {})
    detail = o.get("steady_detail") or {}
    when = dt.datetime.fromtimestamp((case / "result.json").stat().st_mtime, dt.UTC)
    return {
        "kstar": float(p["kstar"]),
        "e": float(p["e"]),
        "phi": float(p["phi"]),
        "particles": int(p.get("particles", o.get("n_free", 0))),
        "strain": float(p["strain"]),
        "T_star": o.get("T_star"),
        "T_star_err": o.get("T_star_err"),
        "steady": bool(o.get("steady")),
        "trend_rel": detail.get("trend_rel"),
        "tc_ratio": o.get("tc_ratio"),
        "p_star": o.get("p_star"),
        "p_star_err": o.get("p_star_err"),
        "tau_star": o.get("tau_star"),
        "tau_star_err": o.get("tau_star_err"),
        "elastic_fraction": o.get("elastic_fraction"),
        "identity": record.get("identity") or None,
        "case_id": record.get("case_id"),
        "units": _units(case),
        "commit": commit or record.get("commit") or "unknown",
        "date": when.date().isoformat(),
        "source": case_source(case, record),
    }


def collect(folders: Sequence[str | os.PathLike], to: str | os.PathLike, commit: str | None = None) -> dict[str, int]:
    """Merge the finished DEM simple-shear cases of the sweep output folders into the store `to`
    (written atomically; idempotent). Returns the counts: added, replaced, unchanged, skipped (unfinished
    or not a DEM simple-shear case)."""
    new, skipped = [], 0
    for folder in folders:
        folder = Path(folder)
        if not folder.is_dir():
            raise ValueError(f"{str(folder)!r}: no such sweep output folder (give the --out of a sweep)")
        for case in case_dirs(folder):
            row = run_row(case, commit)
            if row is None:
                skipped += 1
            else:
                new.append(row)
    rows, counts = merge(read_store(to), new)
    if counts["added"] or counts["replaced"] or not Path(to).exists():
        write_store(to, rows)
    return {**counts, "skipped": skipped}


# ------------------------------------------------------------------ one point judged
def theory_at(kstar: float, e: float, phi: float) -> tuple[float | None, float | None, float | None]:
    """KT, MKT (t_c = t_DEM: the contact time of the DEM's own law at this k*; None where it has no steady
    state, a thermal runaway) and EKT steady T* of homogeneous simple shear (pydriver.theory)."""
    from pydriver.theory.homogeneous import simple_shear

    mkt = simple_shear(phi, e, "mkt", kstar=kstar)
    return (simple_shear(phi, e, "kt").T_star, mkt.T_star if mkt.steady else None, simple_shear(phi, e, "ekt").T_star)


def verdict(dem: float, sigma: float | None, kt: float, mkt: float | None, ekt: float | None) -> str:
    """The point's word in the map (VERDICTS): "undecided" without a DEM error bar; "MKT runs away" where MKT
    has no steady state (readings.closer counts that against MKT); "EKT closest" where EKT is closer than
    both KT and MKT; else MKT against KT by readings.closer."""
    if sigma is None or not math.isfinite(sigma):
        return "undecided"
    if mkt is None or not math.isfinite(mkt):
        return "MKT runs away"
    if ekt is not None and closer(dem, sigma, ekt, kt) == "a" and closer(dem, sigma, ekt, mkt) == "a":
        return "EKT closest"
    return {"a": "MKT closer", "b": "KT closer", "indistinguishable": "not told apart", "undecided": "undecided"}[
        closer(dem, sigma, mkt, kt)
    ]


def within(dem: float, sigma: float | None, model: float | None) -> bool | None:
    """Whether a model is within SEPARATION_SIGMAS sigma of the DEM (None: no DEM error bar; a model without
    a steady state is not)."""
    if sigma is None or not math.isfinite(sigma):
        return None
    if model is None or not math.isfinite(model):
        return False
    return abs(model - dem) <= SEPARATION_SIGMAS * sigma


@dataclass(frozen=True)
class MapPoint:
    kstar: float
    e: float
    phi: float
    T: float
    sigma: float | None  # judged_error, absolute
    steady: bool
    tc_ratio: float | None
    kt: float
    mkt: float | None
    ekt: float
    row: dict

    @property
    def verdict(self) -> str:
        return verdict(self.T, self.sigma, self.kt, self.mkt, self.ekt)

    @property
    def mkt_within(self) -> bool | None:
        return within(self.T, self.sigma, self.mkt)


def map_point(row: dict[str, Any], theory: Any = theory_at) -> MapPoint:
    kt, mkt, ekt = theory(row["kstar"], row["e"], row["phi"])
    return MapPoint(
        row["kstar"],
        row["e"],
        row["phi"],
        float(row["T_star"]),
        dem_sigma(row),
        bool(row["steady"]),
        row.get("tc_ratio"),
        kt,
        mkt,
        ekt,
        row,
    )


def map_points(rows: Sequence[dict[str, Any]], theory: Any = theory_at) -> list[MapPoint]:
    """One point per (k*, e, phi) of the rows at the grid's size (N = 2000, strain >= 100): where a point
    ran more than once, the longest run, then the latest (readings.best_runs)."""
    return [map_point(r, theory) for r in best_runs(rows).values()]


def on_grid(p: MapPoint, grid: dict = GRID) -> bool:
    """Whether a point (already at the grid's size, map_points) is one of the grid's (k*, e, phi)."""
    es, phis = grid.get(p.kstar, ((), ()))
    return p.e in es and p.phi in phis


def grid_split(points: Sequence[MapPoint], grid: dict = GRID) -> tuple[list[MapPoint], list[MapPoint]]:
    """(on the grid, off it): the map's threshold, figure and counts judge only the first; the store also
    holds runs at other (k*, e, phi), e.g. the 2026-12-18 k* = 1e5 table's e = 0.8 and phi 0.1-0.3."""
    return [p for p in points if on_grid(p, grid)], [p for p in points if not on_grid(p, grid)]


def missing(points: Sequence[MapPoint], grid: dict = GRID) -> dict[float, list[tuple[float, float]]]:
    """The grid's (e, phi) with no stored run, per k*."""
    have = {(p.kstar, p.e, p.phi) for p in points}
    return {k: [(e, phi) for e in es for phi in phis if (k, e, phi) not in have] for k, (es, phis) in grid.items()}


# ------------------------------------------------------------------ the readings
def _k(k: float) -> str:
    exp = int(math.floor(math.log10(k)))
    mant = k / 10**exp
    return f"1e{exp}" if abs(mant - 1) < 1e-9 else f"{mant:g}e{exp}"


def threshold_reading(
    e: float,
    within_at: dict[float, dict[float, bool | None]],
    grid_phis: dict[float, Sequence[float]],
    detail: dict[float, dict[float, str]] | None = None,
) -> str:
    """threshold()'s sentence."""
    return threshold(e, within_at, grid_phis, detail)[1]


@dataclass(frozen=True)
class Threshold:
    """threshold()'s outcome at one e: its kind, its sentence, and the threshold k* where one is found."""

    e: float
    kind: str  # "holds", "none", "open" or "empty" (threshold())
    sentence: str
    kstar: float | None  # the smallest k* from which MKT holds (kind "holds"), else None


def threshold(
    e: float,
    within_at: dict[float, dict[float, bool | None]],
    grid_phis: dict[float, Sequence[float]],
    detail: dict[float, dict[float, str]] | None = None,
) -> tuple[str, str]:
    """threshold_of()'s (kind, sentence)."""
    found = threshold_of(e, within_at, grid_phis, detail)
    return found.kind, found.sentence


def threshold_of(
    e: float,
    within_at: dict[float, dict[float, bool | None]],
    grid_phis: dict[float, Sequence[float]],
    detail: dict[float, dict[float, str]] | None = None,
) -> Threshold:
    """The smallest k* from which MKT is within 2 sigma of the DEM at every phi <= 0.57, at one e.

    within_at: k* -> phi -> within (True/False; None: the DEM point has no error bar); grid_phis: k* -> the
    grid's phi at this e (a grid phi without a stored point is missing). A k* holds where every phi <= 0.57
    there is stored and within; it fails where any stored one is not; else it is open. The threshold is the
    smallest k* such that it and every stiffer k* hold. detail: k* -> phi -> words put in brackets after a
    phi where MKT is outside (its deviation against 2 sigma). kind: "holds" (a threshold found), "none" (none
    in the range), "open" (not decided yet) or "empty"."""
    ks = sorted(set(within_at) | set(grid_phis))
    status: dict[float, str] = {}
    why: dict[float, str] = {}
    for k in ks:
        phis = sorted(
            {p for p in grid_phis.get(k, ()) if p <= PAPER_MKT_LIMIT_PHI + 1e-9}
            | {p for p in within_at.get(k, {}) if p <= PAPER_MKT_LIMIT_PHI + 1e-9}
        )
        got = within_at.get(k, {})
        outside = [p for p in phis if got.get(p) is False]
        open_ = [p for p in phis if got.get(p) is None]
        if not phis:
            continue
        if outside:
            said = (detail or {}).get(k, {})
            status[k], why[k] = (
                "fails",
                (
                    "outside 2 sigma of the DEM at phi = "
                    + ", ".join(f"{p:g}" + (f" ({said[p]})" if p in said else "") for p in outside)
                ),
            )
        elif open_:
            status[k], why[k] = (
                "open",
                ("missing or without an error bar at phi = " + ", ".join(f"{p:g}" for p in open_)),
            )
        else:
            status[k] = "holds"
    if not status:
        return Threshold(e, "empty", f"e = {e:g}: no k* with points at phi <= {PAPER_MKT_LIMIT_PHI:g}.", None)
    ks = sorted(status)
    held = []
    for k in reversed(ks):
        if status[k] != "holds":
            break
        held.append(k)
    below = ks[len(ks) - len(held) - 1] if len(held) < len(ks) else None
    if not held:
        top = ks[-1]
        if status[top] == "fails":
            return Threshold(
                e, "none", f"e = {e:g}: none in the range: at the stiffest k* = {_k(top)} MKT is {why[top]}.", None
            )
        return Threshold(
            e, "open", f"e = {e:g}: not decided yet: at the stiffest k* = {_k(top)} the DEM point is {why[top]}.", None
        )
    text = (
        f"e = {e:g}: from k* = {_k(held[-1])}: MKT is within 2 sigma of the DEM at every phi <= "
        f"{PAPER_MKT_LIMIT_PHI:g} at k* = {', '.join(_k(k) for k in reversed(held))}"
    )
    if below is not None:
        text += (
            f"; at k* = {_k(below)} it is {why[below]}"
            if status[below] == "fails"
            else f"; at k* = {_k(below)} the DEM point is {why[below]}, so the threshold may be lower"
        )
    return Threshold(e, "holds", text + ".", held[-1])


def boundary_reading(e: float, points: Sequence[MapPoint]) -> str:
    """Where MKT is the better model than KT (readings.closer) at one e, per k*, and where it stops."""
    parts = []
    for k in sorted({p.kstar for p in points}):
        col = sorted((p for p in points if p.kstar == k), key=lambda p: p.phi)
        better = [p.phi for p in col if _mkt_better(p)]
        if not better:
            parts.append(f"at k* = {_k(k)} nowhere")
            continue
        above = [p.phi for p in col if p.phi > max(better)]
        parts.append(
            f"at k* = {_k(k)} at phi = {', '.join(f'{x:g}' for x in better)}"
            + (f" (not above: from phi = {above[0]:g} it is not)" if above else "")
        )
    return f"e = {e:g}: MKT is closer than KT " + "; ".join(parts) + "."


def claim_reading(kinds: dict[float, str]) -> str:
    """Does the paper's claim (MKT with t_c = t_DEM matches the DEM up to phi = 0.57) hold anywhere? kinds:
    e -> threshold()'s kind."""
    holds = [e for e, kind in sorted(kinds.items()) if kind == "holds"]
    open_ = [e for e, kind in sorted(kinds.items()) if kind == "open"]
    if holds:
        text = (
            "The paper's claim, MKT with t_c = t_DEM within the DEM up to phi = 0.57, holds in the map at e = "
            + ", ".join(f"{e:g}" for e in holds)
            + " (above the k* given)"
        )
    else:
        text = "The paper's claim, MKT with t_c = t_DEM within the DEM up to phi = 0.57, holds nowhere in the map"
    if open_:
        text += "; undecided at e = " + ", ".join(f"{e:g}" for e in open_) + " until the missing points are run"
    return text + "."


# ------------------------------------------------------------------ the page and the figure
def _rel(model: float | None, dem: float) -> str:
    return "runaway" if model is None or not math.isfinite(model) else f"{(model - dem) / dem:+.1%}"


def _steady_word(p: MapPoint) -> str:
    """yes / no, or "-" where the stored row has no steady test (runs put in from a printed table)."""
    return "yes" if p.steady else "-" if p.row and p.row.get("steady") is None else "no"


def point_table(points: Sequence[MapPoint]) -> str:
    lines = [
        "| e | phi | DEM T* | +- (judged) | steady | KT | MKT | EKT | verdict | MKT within 2 sigma | t'/t_DEM |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for p in sorted(points, key=lambda p: (p.e, p.phi)):
        w = p.mkt_within
        lines.append(
            f"| {p.e:g} | {p.phi:g} | {p.T:.4g} | {fmt(p.sigma, '.2g')} | {_steady_word(p)} | "
            f"{_rel(p.kt, p.T)} | {_rel(p.mkt, p.T)} | {_rel(p.ekt, p.T)} | {p.verdict} | "
            f"{'-' if w is None else 'yes' if w else 'no'} | {fmt(p.tc_ratio, '.3f')} |"
        )
    return "\n".join(lines)


def _mkt_better(p: MapPoint) -> bool:
    """MKT closer than KT by readings.closer (also where EKT is closest of the three)."""
    return p.verdict == "MKT closer" or (p.verdict == "EKT closest" and closer(p.T, p.sigma, p.mkt, p.kt) == "a")


def boundary_segments(
    points: Sequence[MapPoint], grid: dict = GRID
) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """The boundary where MKT stops being the better model, at one e: the edge between every two grid
    neighbours (in k* or in phi, both stored) of which MKT is closer than KT at one and not at the other,
    drawn midway (in log10 k*, in phi). Returns ((x0, x1), (y0, y1)) segments."""
    if not points:
        return []
    e = points[0].e
    ks = sorted({p.kstar for p in points} | {k for k, (es, _) in grid.items() if e in es})
    phis = sorted({p.phi for p in points} | {ph for es, phs in grid.values() if e in es for ph in phs})
    at = {(p.kstar, p.phi): _mkt_better(p) for p in points}

    def edges(values: list[float], i: int, log: bool) -> tuple[float, float]:
        f = (lambda v: math.log10(v)) if log else (lambda v: v)
        g = (lambda v: 10**v) if log else (lambda v: v)
        step = 0.5 if log else 0.025
        lo = (f(values[i - 1]) + f(values[i])) / 2 if i > 0 else f(values[i]) - step
        hi = (f(values[i]) + f(values[i + 1])) / 2 if i + 1 < len(values) else f(values[i]) + step
        return g(lo), g(hi)

    segments = []
    for i, k in enumerate(ks):
        for j, phi in enumerate(phis):
            here = at.get((k, phi))
            if here is None:
                continue
            if i + 1 < len(ks) and at.get((ks[i + 1], phi)) is not None and at[(ks[i + 1], phi)] != here:
                x = 10 ** ((math.log10(k) + math.log10(ks[i + 1])) / 2)
                segments.append(((x, x), edges(phis, j, False)))
            if j + 1 < len(phis) and at.get((k, phis[j + 1])) is not None and at[(k, phis[j + 1])] != here:
                y = (phi + phis[j + 1]) / 2
                segments.append((edges(ks, i, True), (y, y)))
    return segments


def regime_figure(points: Sequence[MapPoint], png: str | os.PathLike, grid: dict = GRID) -> None:
    """The regime map: k* (log) against phi, one panel per e; each point coloured by its verdict and marked
    with its t'/t_DEM; grid points not yet run as grey crosses; dashed, the boundary where MKT stops being
    closer than KT (boundary_segments). Points off the grid are left out (grid_split)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    points = [p for p in points if on_grid(p, grid)]
    es = sorted({e for es_, _ in grid.values() for e in es_})
    fig, axes = plt.subplots(1, len(es), figsize=(3.0 * len(es), 4.0), sharey=True, squeeze=False)
    gone = missing(points, grid)
    for ax, e in zip(axes[0], es):
        pts = [p for p in points if p.e == e]
        for p in pts:
            ax.scatter(p.kstar, p.phi, s=90, c=VERDICTS[p.verdict], edgecolors="k", linewidths=0.6, zorder=3)
            if p.tc_ratio is not None:
                ax.annotate(
                    f"{p.tc_ratio:.2f}",
                    (p.kstar, p.phi),
                    textcoords="offset points",
                    xytext=(6, 0),
                    ha="left",
                    va="center",
                    fontsize=6.5,
                )
        miss = [(k, phi) for k, todo in gone.items() for ee, phi in todo if ee == e]
        if miss:
            ax.scatter([m[0] for m in miss], [m[1] for m in miss], marker="x", c="0.5", s=30, zorder=2)
        for xs, ys in boundary_segments(pts, grid):
            ax.plot(xs, ys, "k--", lw=1.2, zorder=1)
        ax.set_xscale("log")
        ax.set_title(f"e = {e:g}", fontsize=9)
        ax.set_xlabel("k*")
        ax.set_xlim(1e4, 4e7)
        ax.set_ylim(0.37, 0.63)
        ax.tick_params(labelsize=7)
    axes[0][0].set_ylabel("phi")
    handles = [
        plt.Line2D([], [], marker="o", ls="", markerfacecolor=c, markeredgecolor="k", label=v)
        for v, c in VERDICTS.items()
    ]
    handles += [
        plt.Line2D([], [], marker="x", ls="", color="0.5", label="not run yet"),
        plt.Line2D([], [], ls="--", color="k", label="MKT closer than KT: boundary"),
    ]
    fig.tight_layout(rect=(0, 0.12, 1, 1))
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=7, frameon=False)
    Path(png).parent.mkdir(parents=True, exist_ok=True)

    def write(handle: Any) -> None:
        fig.savefig(handle, format="png", dpi=90, metadata={"Software": None}, bbox_inches="tight")

    write_atomic(png, write, binary=True)
    plt.close(fig)


def provenance(rows: Sequence[dict[str, Any]]) -> str:
    groups: dict[tuple, int] = {}
    for r in rows:
        key = (
            r.get("commit") or "unknown",
            r.get("date") or "unknown",
            r.get("units") or "unknown",
            r.get("source", "").split("/")[0] if r.get("identity") else r.get("source") or "",
        )
        groups[key] = groups.get(key, 0) + 1
    lines = ["| runs | commit | date | units | from |", "|---|---|---|---|---|"]
    lines += [f"| {n} | {c} | {d} | {u} | {s} |" for (c, d, u, s), n in sorted(groups.items(), key=lambda kv: kv[0][1])]
    return "\n".join(lines)


def render_page(
    rows: Sequence[dict[str, Any]],
    data_name: str,
    figure_name: str,
    command: str,
    theory: Any = theory_at,
    grid: dict = GRID,
) -> tuple[str, list[MapPoint]]:
    """The page's Markdown and the points it judged (the grid's; off-grid runs are tabled apart)."""
    points, off = grid_split(map_points(rows, theory), grid)
    gone = missing(points, grid)
    n_grid = sum(len(es) * len(ph) for es, ph in grid.values())
    n_missing = sum(len(v) for v in gone.values())
    dates = sorted({r["date"] for r in rows if r.get("date")})
    es = sorted({e for es_, _ in grid.values() for e in es_})
    thresholds = thresholds_per_e(points, grid)
    counts = verdict_counts(points)
    out = [
        "# The k* map: KT, MKT and EKT against the DEM simple shear over stiffness",
        "",
        f'Rendered from `{data_name}` by `{command}`; do not edit by hand (docs/report.md, "The k* map"). '
        f"Data as of {dates[-1] if dates else 'no run'}: {len(rows)} stored run(s), {len(points) + len(off)} on the "
        f"map's grid size (N = {GRID_PARTICLES}, strain >= {GRID_MIN_STRAIN:g}); the grid has {n_grid} points, "
        f"{n_grid - n_missing} of them run and {n_missing} still missing"
        + (
            f"; {len(off)} run(s) of that size lie off the grid and are left out of the map (tabled at the end)."
            if off
            else "."
        ),
        "",
        "Where the runs come from (the commit, date and units each ran at; T*, p*, tau* and t'/t_DEM are the "
        "same physics in reduced and in SI units at the same k*):",
        "",
        provenance(rows),
        "",
        f"KT, MKT (t_c = t_DEM, the contact time of the DEM's own law at that k*) and EKT are the steady "
        f"homogeneous simple shear of `pydriver.theory.homogeneous`, exact roots (their own error 0). A model is "
        f"closer than another only where the DEM lies more than {SEPARATION_SIGMAS:g} sigma from the two models' "
        f"midpoint, on its side (`readings.closer`; sigma the DEM's judged error: its block error, or for a run "
        f"not shown steady by its test the larger of that and T*'s change across the averaging window); MKT "
        f'without a steady state is the further one. "EKT closest": EKT closer than both KT and MKT. Over the '
        f"{len(points)} point(s): " + ", ".join(f"{v} {n}" for v, n in counts.items()) + ".",
        "",
        "## The threshold per e",
        "",
        f"The smallest k* from which MKT is within {SEPARATION_SIGMAS:g} sigma of the DEM at every phi <= "
        f"{PAPER_MKT_LIMIT_PHI:g} of the grid (and at every stiffer k*):",
        "",
    ]
    out += [f"- {thresholds[e].sentence}" for e in es]
    out += [
        "",
        claim_reading({e: t.kind for e, t in thresholds.items()}),
        "",
        "## The regime map",
        "",
        f"![regime map]({figure_name})",
        "",
        "Each point coloured by its verdict and labelled with its measured t'/t_DEM (the mean contact time "
        "over the binary one); grey crosses: grid points not run yet; dashed: the boundary of the cells where "
        "MKT is closer than KT.",
        "",
    ]
    out += [f"- {boundary_reading(e, [p for p in points if p.e == e])}" for e in es if any(p.e == e for p in points)]
    out += ["", "## Grid points still missing", ""]
    if n_missing:
        out += [
            f"- k* = {_k(k)}: " + ", ".join(f"(e = {e:g}, phi = {phi:g})" for e, phi in todo)
            for k, todo in gone.items()
            if todo
        ]
    else:
        out += ["None: every grid point is stored."]
    out += [
        "",
        "## The points, per k*",
        "",
        "Relative deviation of each model's T* from the DEM's, (model - DEM)/DEM; \"+-\" the DEM's judged "
        "error (absolute, in T*).",
    ]
    for k in sorted({p.kstar for p in points}):
        out += ["", f"### k* = {_k(k)}", "", point_table([p for p in points if p.kstar == k])]
    if off:
        out += [
            "",
            "## Stored runs off the grid",
            "",
            f"{len(off)} run(s) at the map's size but at a (k*, e, phi) not on its grid: each judged as above, "
            "left out of the threshold, the figure and the counts.",
        ]
        for k in sorted({p.kstar for p in off}):
            out += ["", f"### k* = {_k(k)} (off the grid)", "", point_table([p for p in off if p.kstar == k])]
    return "\n".join(out) + "\n", points


def thresholds_per_e(points: Sequence[MapPoint], grid: dict = GRID) -> dict[float, Threshold]:
    """threshold_of() at every e of the grid, from the grid's points only (grid_split)."""
    points = [p for p in points if on_grid(p, grid)]
    found = {}
    for e in sorted({e for es_, _ in grid.values() for e in es_}):
        within_at: dict[float, dict[float, bool | None]] = {}
        detail: dict[float, dict[float, str]] = {}
        for p in points:
            if p.e == e:
                within_at.setdefault(p.kstar, {})[p.phi] = p.mkt_within
                if p.sigma is not None:
                    detail.setdefault(p.kstar, {})[p.phi] = (
                        "no steady state"
                        if p.mkt is None
                        else f"{_rel(p.mkt, p.T)} against 2 sigma = {SEPARATION_SIGMAS * p.sigma / p.T:.1%}"
                    )
        grid_phis = {k: phis for k, (ees, phis) in grid.items() if e in ees}
        found[e] = threshold_of(e, within_at, grid_phis, detail)
    return found


def map_claim(thresholds: dict[float, Threshold]) -> Claim:
    """The results page's row for the map: "MKT holds at large stiffness", judged by the per-e threshold.
    Confirmed where a threshold is found at every e, partly at some, refuted where none is in the range at
    every e, undecided where no e is decided (open or empty)."""
    kinds = [t.kind for t in thresholds.values()]
    holds = [e for e, t in sorted(thresholds.items()) if t.kind == "holds"]
    decided = [k for k in kinds if k in ("holds", "none")]
    support: Support
    if not decided:
        support, verdict = "undecided", "undecided: no e decided yet"
    elif len(holds) == len(kinds):
        support, verdict = "confirmed", "confirmed at every e"
    elif holds:
        support, verdict = "partly", "holds at e = " + ", ".join(f"{e:g}" for e in holds) + " only"
    elif len(decided) == len(kinds):
        support, verdict = "refuted", "refuted: no threshold in the range at any e"
    else:
        support, verdict = "undecided", "not refuted yet: no threshold where decided, the rest open"
    evidence = " ".join(
        f"{t.sentence.split(':', 1)[0]}: "
        + (f"from k* = {_k(t.kstar)}" if t.kstar is not None else t.sentence.split(": ", 2)[1])
        + "."
        for _, t in sorted(thresholds.items())
    )
    return Claim(
        "MKT with t_c = t_DEM holds at large stiffness, in the inertial regime (the k* map's per-e threshold)",
        verdict,
        evidence + " " + claim_reading({e: t.kind for e, t in thresholds.items()}),
        support,
    )


def verdict_counts(points: Sequence[MapPoint]) -> dict[str, int]:
    """How many points carry each verdict word (VERDICTS' order)."""
    return {v: sum(p.verdict == v for p in points) for v in VERDICTS}


class NoStoredRuns(ValueError):
    """The store has no run (missing or empty): nothing to render."""


def render(
    data: str | os.PathLike, to: str | os.PathLike, figure: str | os.PathLike | None = None, command: str | None = None
) -> list[MapPoint]:
    """Write the page `to` and the figure (default: figures/kstar-regime-map.png beside the page) from the
    store `data`."""
    to = Path(to)
    figure = Path(figure) if figure is not None else to.parent / "figures" / "kstar-regime-map.png"
    rows = read_store(data)
    if not rows:
        raise NoStoredRuns(f"--data {str(data)!r}: no stored runs in it (`pydriver report collect` adds some)")
    data_name = os.path.relpath(data, to.parent)
    command = command or f"pydriver report kmap --data {data} --to {to}"
    text, points = render_page(rows, data_name, os.path.relpath(figure, to.parent), command)
    regime_figure(points, figure)  # render_page's points: the grid's only
    write_text_atomic(to, text)
    return points
