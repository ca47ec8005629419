"""The results page (docs/results.md): the paper's claims judged from the versioned stores, rendered by code.

    pydriver report results --data docs/data --to docs/results.md

It reads the stores in one folder: `dem-simple-shear.csv` (pydriver.report.kstar_map's store) and, where
they exist, `dem-plane-shear.csv` with `dem-plane-shear-profiles.csv` (pydriver.report.plane_shear_store).
Every verdict on the page is computed here or by the functions it calls (readings' claim functions, the k*
map's threshold, the plane-shear store's claims, the calibrated closures' held-out scores); nothing about the
outcome is typed in. The page carries no render date, only the dates stored with the runs, so the same stores
give the same bytes (docs/report.md, "The results page").
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydriver.atomic import write_text_atomic
from pydriver.report import kstar_map, plane_shear_store, readings
from pydriver.report.readings import Claim, fmt

SIMPLE_STORE = "dem-simple-shear.csv"
PLANE_STORE = "dem-plane-shear.csv"
PLANE_PROFILES = "dem-plane-shear-profiles.csv"
FIGURE = "results-regime-map.png"  # its own name: the k* map page's figure may come from another store
TABLE_KSTAR = 1e5  # the paper's stiffness: the DEM table, the validity map and the claims at it
SUPPORTS = ("confirmed", "partly", "refuted", "undecided")
#: the last hand-written docs/results.md (2026-12-18's reading), which some stored rows name as their source
HAND_PAGE = ("docs/results.md of 2026-12-18", "570974a")


@dataclass
class Stores:
    """What the page is rendered from: the simple-shear rows and, where stored, the plane-shear boxes."""

    simple: list[dict[str, Any]]
    plane_rows: list[dict[str, Any]] | None = None  # None: no plane-shear store in the folder
    boxes: list[plane_shear_store.BoxCores] | None = None  # box_cores of each stored box; None: no store
    plane_note: str = ""  # why the plane-shear section is empty or partial, one line


def load(data_dir: str | os.PathLike[str], plane_models: bool = True) -> Stores:
    """Read the stores of data_dir. plane_models=False leaves out the plane-shear cores' continuum solves
    (the page says so): the quick render while editing."""
    data_dir = Path(data_dir)
    if not data_dir.is_dir():
        raise ValueError(f"--data {str(data_dir)!r}: no such folder (it holds {SIMPLE_STORE})")
    simple_path = data_dir / SIMPLE_STORE
    if not simple_path.is_file():
        raise ValueError(f"--data {str(data_dir)!r}: no {SIMPLE_STORE} in it (collect runs first)")
    stores = Stores(simple=kstar_map.read_store(simple_path))
    plane_path = data_dir / PLANE_STORE
    store = plane_shear_store
    if not plane_path.is_file():
        stores.plane_note = f"No plane-shear runs are stored (`{PLANE_STORE}` is not in the data folder)."
        return stores
    boxes = store.stored_boxes(plane_path)  # (row, profile) per box; the profiles from PLANE_PROFILES
    stores.plane_rows = [row for row, _ in boxes]
    if not boxes:
        stores.plane_note = f"No plane-shear runs are stored (`{PLANE_STORE}` has no rows)."
        return stores
    if plane_models:
        stores.boxes = _in_parallel(_box_cores, boxes)
    else:  # the DEM's cores only: no Psi fitted, no model solved (plane_table shows them undecided)
        stores.boxes = [_dem_only(row) for row, _ in boxes]
        stores.plane_note = (
            "Rendered with --no-plane-models: no Psi is fitted and no continuum core solved, so the models' "
            "columns and the plane-shear claims are undecided here."
        )
    return stores


def _box_cores(box: tuple[dict[str, Any], Any]) -> plane_shear_store.BoxCores:
    return plane_shear_store.box_cores(*box)


def _in_parallel(fn: Callable[[Any], Any], items: Sequence[Any]) -> list[Any]:
    """fn over items, one process per core (each box's Psi fit and solves take ~20 s, independent of the others);
    spawned, not forked: the caller (reproduce) may have started numba's OpenMP threads (docs/working-here.md)."""
    if len(items) < 2:
        return [fn(item) for item in items]
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    workers = min(len(items), os.cpu_count() or 1)
    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        return list(pool.map(fn, items))  # in the items' order: the page does not depend on which finished first


def _dem_only(row: dict[str, Any]) -> plane_shear_store.BoxCores:
    """A box's cores without the continuum: the DEM's core, Psi not fitted."""
    dem, sigma = plane_shear_store.dem_core(row)
    slip = row.get("slip")
    fit = plane_shear_store.SpecularityFit(
        None, math.nan if slip is None else float(slip), None, "not fitted: --no-plane-models"
    )
    return plane_shear_store.BoxCores(dict(row), dem, sigma, fit, {})


# ------------------------------------------------------------------ the claims
def simple_claims(rows: list[dict[str, Any]]) -> list[Claim]:
    """The theory and simple-shear claims (readings' claim functions), in the page's order."""
    k = TABLE_KSTAR
    return [
        readings.claim_collision_frequency(),
        readings.claim_k_forms(),
        readings.claim_kt_dilute(rows, kstar=k),
        readings.claim_kt_dense(rows, kstar=k),
        readings.claim_mkt_dense(rows, kstar=k),
        readings.claim_softness(rows),
        readings.claim_stiffness_response(rows),
        readings.claim_elastic_share(rows, kstar=k),
        readings.claim_contact_time(rows, kstar=k),
    ]


def plane_claims(stores: Stores) -> list[Claim]:
    """The plane-shear store's claims (readings.Claim rows, their support computed there)."""
    return [] if stores.boxes is None else plane_shear_store.plane_claims(stores.boxes)


def claim_table(claims: Sequence[Claim]) -> str:
    lines = ["| claim (paper) | verdict | the numbers that decide it |", "|---|---|---|"]
    for c in claims:
        lines.append(f"| {_cell(c.claim)} | **{_cell(c.verdict)}** | {_cell(c.evidence)} |")
    return "\n".join(lines)


def _cell(text: str) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


def support_counts(claims: Sequence[Claim]) -> str:
    counts = {s: sum(c.support == s for c in claims) for s in SUPPORTS}
    return f"{len(claims)} claim(s): " + ", ".join(f"{n} {s}" for s, n in counts.items()) + "."


# ------------------------------------------------------------------ the simple-shear tables at k* = 1e5
def table_points(rows: Sequence[dict[str, Any]], kstar: float = TABLE_KSTAR) -> list[kstar_map.MapPoint]:
    """Every stored run at this k* (any size), judged as the k* map judges a point, sorted by point."""
    found = [
        kstar_map.map_point(r)
        for r in rows
        if r.get("kstar") is not None and math.isclose(r["kstar"], kstar) and r.get("T_star") is not None
    ]
    return sorted(found, key=lambda p: (p.e, p.phi, p.row.get("particles") or 0, p.row.get("strain") or 0.0))


def _steady(row: dict[str, Any]) -> str:
    value = row.get("steady")
    return "-" if value is None else "yes" if value else "no"


def dem_table(points: Sequence[kstar_map.MapPoint]) -> str:
    """The DEM at k* = 1e5 beside KT, MKT (t_c = t_DEM) and EKT's T*: one row per stored run."""
    if not points:
        return f"No DEM simple-shear run at k* = {kstar_map._k(TABLE_KSTAR)} is stored."
    lines = [
        "| e | phi | N | strain | DEM T* | +- | steady | KT | MKT | EKT | t'/t_DEM | elastic share | date |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for p in points:
        r = p.row
        lines.append(
            f"| {p.e:g} | {p.phi:g} | {r.get('particles')} | {fmt(r.get('strain'), 'g')} | {p.T:.4g} | "
            f"{fmt(r.get('T_star_err'), '.2g')} | {_steady(r)} | {fmt(p.kt, '.4g')} | "
            f"{'runaway' if p.mkt is None else fmt(p.mkt, '.4g')} | {fmt(p.ekt, '.4g')} | "
            f"{fmt(r.get('tc_ratio'), '.3f')} | {fmt(r.get('elastic_fraction'), '.3f')} | {r.get('date') or '-'} |"
        )
    shown = sum(r.row.get("steady") is True for r in points)
    unknown = sum(r.row.get("steady") is None for r in points)
    return (
        f"{shown} of the {len(points)} run(s) pass their steady test"
        + (f'; {unknown} were stored without its outcome ("-")' if unknown else "")
        + '. T* = T/(gammadot d)^2; "+-" the block error; a run not shown steady is judged against its drift '
        "where stored (docs/report.md).\n\n" + "\n".join(lines)
    )


def validity_table(rows: Sequence[dict[str, Any]]) -> str:
    if not rows:
        return "No DEM point at this stiffness: no validity map."
    es = sorted({r["e"] for r in rows})
    phis = sorted({r["phi"] for r in rows})
    at = {(r["e"], r["phi"]): r for r in rows}
    lines = ["| e | " + " | ".join(f"phi = {p:g}" for p in phis) + " |", "|---|" + "---|" * len(phis)]
    for e in es:
        cells = []
        for phi in phis:
            r = at.get((e, phi))
            if r is None:
                cells.append("")
            elif not math.isfinite(r["ratio"]):
                cells.append("none (DEM below KT)")
            elif r.get("undecided"):
                cells.append(f"{r['ratio']:.2f} (no judged error)")
            else:
                cells.append(f"{r['ratio']:.2f} ({fmt(r['ratio_low'], '.2f')}-{fmt(r['ratio_high'], '.2f')})")
        lines.append(f"| {e:g} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


# ------------------------------------------------------------------ the calibrated closures
def calibrated_section(stores: Stores) -> str:
    """The calibrated closures' held-out scores (calibrated_closures.held_out_section: the simple shear at the
    other k* and the plane-shear cores), under the page's own heading."""
    from pydriver.report import calibrated_closures as cc

    try:
        return cc.held_out_section(stores.simple, stores.boxes or [], heading="")
    except ValueError as exc:  # no training point with a judged error: nothing to fit
        return f"No calibrated closure is judged: {exc}."


# ------------------------------------------------------------------ provenance
def _source_group(row: dict[str, Any]) -> str:
    """Where a row came from: a collected case's sweep folder, else the stored source as written."""
    source = str(row.get("source") or "")
    return source.split("/")[0] if row.get("identity") else source or "-"


def provenance(simple: Sequence[dict[str, Any]], plane: Sequence[dict[str, Any]] | None) -> str:
    """Per store, the runs grouped by the commit, date, units and source they were stored with."""
    lines = ["| store | runs | k* | commit | date | units | from |", "|---|---|---|---|---|---|---|"]
    for name, rows in ((SIMPLE_STORE, simple), (PLANE_STORE, plane or [])):
        groups: dict[tuple[str, str, str, str], list[dict[str, Any]]] = {}
        for r in rows:
            key = (str(r.get("date") or "-"), str(r.get("commit") or "-"), str(r.get("units") or "-"), _source_group(r))
            groups.setdefault(key, []).append(r)
        for (date, commit, units, source), group in sorted(groups.items()):
            ks = sorted({float(r["kstar"]) for r in group if r.get("kstar") is not None})
            lines.append(
                f"| {name} | {len(group)} | {', '.join(kstar_map._k(k) for k in ks) or '-'} | {commit} | {date} | "
                f"{units} | {_cell(source)} |"
            )
    return "\n".join(lines)


def _runs_line(simple: Sequence[dict[str, Any]], plane: Sequence[dict[str, Any]] | None) -> str:
    rows = list(simple) + list(plane or [])
    dates = sorted({str(r["date"]) for r in rows if r.get("date")})
    commits = sorted({str(r["commit"]) for r in rows if r.get("commit")})
    machines = sorted({str(r["machine"]) for r in rows if r.get("machine")})
    return (
        f"Stored runs: {len(simple)} DEM simple shear, {len(plane or [])} DEM plane shear; dated "
        + (f"{dates[0]} to {dates[-1]}" if len(dates) > 1 else dates[0] if dates else "not at all")
        + f"; at commit(s) {', '.join(commits) or 'none recorded'}; machine(s): "
        + (", ".join(machines) if machines else "not recorded in the stores")
        + " (the Provenance section at the end gives each group)."
    )


# ------------------------------------------------------------------ the page
def render_page(
    stores: Stores,
    data_dir: Path,
    data_name: str,
    figure_name: str,
    command: str,
    kmap_page: str | None = None,
) -> tuple[str, list[kstar_map.MapPoint]]:
    """The page's Markdown and the k* map's grid points (for the figure)."""
    rows = stores.simple
    points, off = kstar_map.grid_split(kstar_map.map_points(rows))
    thresholds = kstar_map.thresholds_per_e(points)
    kmap_claim = kstar_map.map_claim(thresholds)
    claims = simple_claims(rows) + plane_claims(stores) + [kmap_claim]
    at_k = table_points(rows)
    validity = readings.validity_rows(rows, TABLE_KSTAR)  # the range from the judged error, as every verdict
    out = [
        "# When MKT helps: the paper's claims against the stored runs",
        "",
        f'Rendered from `{data_name}` by `{command}`; do not edit by hand (docs/report.md, "The results page"). '
        + _runs_line(rows, stores.plane_rows),
        "",
        "## The paper's claims, one by one",
        "",
        "Every verdict below is computed from the stored runs (pydriver/report/readings.py's claim functions, the "
        "plane-shear store's claims, the k* map's threshold); a model is closer than another only where the DEM "
        "lies more than 2 sigma from the two models' midpoint, on its side (docs/report.md). " + support_counts(claims),
        "",
        claim_table(claims),
        "",
        "## The k* map: where MKT helps",
        "",
        f"The DEM simple shear over stiffness, judged at the map's grid points (N = {kstar_map.GRID_PARTICLES}, "
        f"strain >= {kstar_map.GRID_MIN_STRAIN:g}; {len(points)} stored, {len(off)} stored run(s) of that size "
        "off the grid left out). "
        + (
            f"The detailed page: [{kmap_page}]({kmap_page})."
            if kmap_page
            else "The detailed page: `pydriver report kmap`."
        ),
        "",
        f"The threshold per e: the smallest k* from which MKT (t_c = t_DEM) is within 2 sigma of the DEM at every "
        f"grid phi <= {readings.PAPER_MKT_LIMIT_PHI:g}, there and at every stiffer k*:",
        "",
        "| e | threshold k* | reading |",
        "|---|---|---|",
    ]
    for e, t in sorted(thresholds.items()):
        value = (
            kstar_map._k(t.kstar)
            if t.kstar is not None
            else {"none": "none in the range", "open": "not decided yet"}.get(t.kind, "no points")
        )
        out.append(f"| {e:g} | {value} | {_cell(t.sentence.split(': ', 1)[1])} |")
    counts = kstar_map.verdict_counts(points)
    out += [
        "",
        kstar_map.claim_reading({e: t.kind for e, t in thresholds.items()}),
        "",
        f"![regime map]({figure_name})",
        "",
        "Each grid point coloured by its verdict (MKT against KT, EKT where it is closest of the three) and labelled "
        "with its measured t'/t_DEM; grey crosses: grid points not run yet; dashed: where MKT stops being closer "
        f"than KT. Verdicts over the {len(points)} grid point(s): "
        + ", ".join(f"{v} {n}" for v, n in counts.items())
        + ".",
        "",
    ]
    out += [
        f"- {kstar_map.boundary_reading(e, [p for p in points if p.e == e])}"
        for e in sorted(thresholds)
        if any(p.e == e for p in points)
    ]
    out += ["", "## Plane shear between bumpy walls", ""]
    if stores.boxes is not None:
        out += [
            f"{len(stores.boxes)} stored DEM box(es) (`{PLANE_STORE}`, profiles in `{PLANE_PROFILES}`), Psi fitted "
            "to each box's DEM wall slip with the steady MKT BVP and every model's steady core solved at it "
            "(pydriver/report/plane_shear_store.py; the header names the core-T definition):",
            "",
            plane_shear_store.plane_table(stores.boxes),
        ]
        if stores.plane_note:
            out += ["", stores.plane_note]
    else:
        out += [stores.plane_note]
    out += [
        "",
        f"## The MKT validity map at k* = {kstar_map._k(TABLE_KSTAR)} (a diagnostic, not a model)",
        "",
        "For each stored DEM point at the paper's size, the t_c/t_DEM that makes MKT's steady T* equal the DEM's "
        "(pydriver/theory/validity.py); in brackets the range from T*_DEM +- its judged error (the block error; for "
        "a run not shown steady, its drift across the window where larger), as every verdict uses.",
        "",
        validity_table(validity) + ("\n\n" + readings.validity_reading(validity) if validity else ""),
        "",
        f"## The DEM simple shear at k* = {kstar_map._k(TABLE_KSTAR)}",
        "",
        dem_table(at_k),
        "",
        "## The calibrated closures, held out",
        "",
        calibrated_section(stores),
        "",
        "## What this says",
        "",
        what_this_says(claims, thresholds, counts),
        "",
        "## Provenance",
        "",
        "Where the stored runs come from, from the stores' date, commit, units and source columns (a collected "
        "case names its sweep folder; a row put in from a printed table names that table):",
        "",
        provenance(rows, stores.plane_rows),
    ]
    if any(str(r.get("source") or "").startswith(HAND_PAGE[0]) for r in rows + (stores.plane_rows or [])):
        out += [
            "",
            f'A row from "{HAND_PAGE[0]}" was put in from the hand-written page this one replaced: '
            f"`git show {HAND_PAGE[1]}:docs/results.md` (with that run's commands and wall times).",
        ]
    return "\n".join(out) + "\n", points


def what_this_says(
    claims: Sequence[Claim], thresholds: dict[float, kstar_map.Threshold], counts: dict[str, int]
) -> str:
    """readings.what_this_says of the claims, the map's threshold k* per e and its verdict counts."""
    return readings.what_this_says(claims, {e: t.kstar for e, t in thresholds.items()}, counts)


def render(
    data_dir: str | os.PathLike[str],
    to: str | os.PathLike[str],
    figures_dir: str | os.PathLike[str] | None = None,
    plane_models: bool = True,
    command: str | None = None,
) -> Path:
    """Write the page `to` (atomically) and its regime figure (figures_dir, default figures/ beside the page)
    from the stores in data_dir; returns the page's path."""
    data_dir, to = Path(data_dir), Path(to)
    figures = Path(figures_dir) if figures_dir is not None else to.parent / "figures"
    stores = load(data_dir, plane_models)
    if command is None:
        command = f"pydriver report results --data {data_dir} --to {to}" + (
            "" if plane_models else " --no-plane-models"
        )
    kmap = to.parent / "kstar-map.md"
    text, points = render_page(
        stores,
        data_dir,
        str(data_dir),
        os.path.relpath(figures / FIGURE, to.parent),
        command,
        kmap.name if kmap.is_file() else None,
    )
    figures.mkdir(parents=True, exist_ok=True)
    kstar_map.regime_figure(points, figures / FIGURE)
    to.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(to, text)
    return to
