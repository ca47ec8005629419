"""The plane-shear store: the DEM boxes between bumpy walls, kept in a versioned store, and the continuum
cores judged against them (docs/report.md, "The plane-shear store").

The store (`docs/data/dem-plane-shear.csv`) holds one row per DEM box: its point (e, phi_mean, wall
lattice, particles, box size, k*, shear time), its core (phi and T at y = H/2 with the core-T error and
drift), its steady test, its wall slip with its block error, the run's identity and the commit, date and
units it ran at. Each box's window-averaged profile lies beside it in `dem-plane-shear-profiles.csv` (long
format: the box's key, then y, ux, T, phi per slice). `collect` fills both from sweep output folders.

`box_cores` fits the specularity Psi to the box's DEM wall slip (the MKT BVP, as the paper calibrates it)
and solves each model's steady 1D problem at it (pydriver.theory.plane_shear_bvp); `plane_table` and
`plane_claims` turn the cores into the results page's table and its two plane-shear claims. Every verdict
word is computed here from numbers (tests/report/test_plane_shear_store.py flips each one).
"""

from __future__ import annotations

import csv
import datetime as dt
import json
import math
import os
import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeGuard, cast

import numpy as np

from pydriver.atomic import write_atomic
from pydriver.report.readings import (
    PHI_CORE_TOLERANCE,
    SEPARATION_SIGMAS,
    Claim,
    Core,
    Support,
    closer,
    fmt,
    judged_error,
)
from pydriver.report.store import PROVENANCE, Layout, case_dirs, case_source, cell
from pydriver.theory.walls import profile_wall_slip

if TYPE_CHECKING:  # the BVP (scipy) loads only where a fit runs
    from pydriver.theory.specularity import SpecularityMarch

#: the core-T definitions a row may name (column `core`); the store writes CORE
CORE_DEFINITIONS = {
    "H/2-interp": (
        "the window-averaged DEM profile at y = H/2 (interpolated between the two middle slices); its error "
        "sqrt(2) x the block error of the four middle slices' T series (the two slices it interpolates hold "
        "half their particles)"
    ),
}
CORE = "H/2-interp"

#: the store's columns, in order, with their types
COLUMNS: dict[str, type] = {
    "e": float,
    "phi_mean": float,
    "wall": str,
    "particles": int,
    "L": float,
    "W": float,
    "H": float,
    "U": float,
    "d": float,
    "rho": float,
    "kstar": float,
    "time": float,
    "t_avg0": float,
    "phi_core": float,
    "T_core": float,
    "T_core_err": float,
    "T_core_drift": float,
    "steady": bool,
    "steady_since": float,
    "slip": float,
    "slip_err": float,
    "core": str,
    **PROVENANCE,
}
#: a box's point: what two runs of the same physics share (the merge key of a row without a scene identity)
KEY = ("e", "phi_mean", "wall", "particles", "L", "W", "kstar", "time")
#: the profile store's columns: the box's key and identity, then one slice
PROFILE_COLUMNS: dict[str, type] = {
    **{k: COLUMNS[k] for k in KEY},
    "identity": str,
    "y": float,
    "ux": float,
    "T": float,
    "phi": float,
}

#: the paper's DEM core solid fraction per e (Sec. IV.B: ~0.57 at e = 0.9, ~0.53 at e = 0.95)
PAPER_CORE_PHI = {0.9: 0.57, 0.95: 0.53}
#: the paper's plane-shear claims, as the results page quotes them
CLAIM_CORE_PHI = "Plane shear: dense cores reach phi ~ 0.57 (e = 0.9) and ~0.53 (e = 0.95)"
CLAIM_CORE_T = "Plane shear: KT is too cold in the core, MKT is right (Figs. 7, 10)"


# ------------------------------------------------------------------ the store
LAYOUT = Layout(COLUMNS, KEY)
PROFILE_LAYOUT = Layout(PROFILE_COLUMNS, KEY)


def read_store(path: str | os.PathLike) -> list[dict[str, Any]]:
    """The stored boxes (an absent file: none)."""
    return LAYOUT.read(path)


def write_store(path: str | os.PathLike, rows: Iterable[Mapping[str, Any]]) -> None:
    """Write the store atomically, sorted by point (the same boxes give the same file)."""
    LAYOUT.write(path, rows)


def profiles_path(store: str | os.PathLike) -> Path:
    """The profile store beside a box store: dem-plane-shear.csv -> dem-plane-shear-profiles.csv."""
    store = Path(store)
    return store.with_name(store.stem + "-profiles" + store.suffix)


@dataclass(frozen=True)
class BoxProfile:
    """A DEM box's window-averaged y-profile: y (m), ux (m/s), T (m^2/s^2), phi, one entry per slice."""

    y: np.ndarray
    ux: np.ndarray
    T: np.ndarray
    phi: np.ndarray

    def at(self, y: float) -> tuple[float, float, float]:
        """(ux, T, phi) at height y, linear between slice centres."""
        return (
            float(np.interp(y, self.y, self.ux)),
            float(np.interp(y, self.y, self.T)),
            float(np.interp(y, self.y, self.phi)),
        )

    def core(self, H: float) -> tuple[float, float]:
        """(phi, T) at y = H/2 (CORE: between the two middle slices)."""
        _, T, phi = self.at(H / 2)
        return phi, T

    def wall_slip(self, U: float, H: float) -> float:
        """The profile's wall slip (pydriver.theory.walls.profile_wall_slip, the DEM's own per-sample one)."""
        return profile_wall_slip(self.y, self.ux, U, H)


def box_id(row: Mapping[str, Any]) -> str:
    """The name that ties a box's row to its profile: its scene identity, else its point."""
    if row.get("identity"):
        return str(row["identity"])
    return "|".join(cell(v) for v in LAYOUT.point(row))


def read_profiles(path: str | os.PathLike) -> dict[str, BoxProfile]:
    """The stored profiles by box_id (an absent file: none)."""
    path = Path(path)
    if not path.exists():
        return {}
    slices: dict[str, list[tuple[float, float, float, float]]] = {}
    with path.open(newline="") as handle:
        for raw in csv.DictReader(handle):
            row = {k: PROFILE_LAYOUT.parse(k, raw.get(k, "")) for k in PROFILE_COLUMNS}
            y, ux, T, phi = (math.nan if row[k] is None else row[k] for k in ("y", "ux", "T", "phi"))
            slices.setdefault(box_id(row), []).append((y, ux, T, phi))
    out = {}
    for key, got in slices.items():
        a = np.array(sorted(got))
        out[key] = BoxProfile(a[:, 0], a[:, 1], a[:, 2], a[:, 3])
    return out


def write_profiles(
    path: str | os.PathLike, rows: Sequence[Mapping[str, Any]], profiles: Mapping[str, BoxProfile]
) -> None:
    """Write the profiles of the boxes `rows` (those that have one), atomically, in the store's order."""
    lines = []
    for r in sorted(rows, key=LAYOUT.order):
        prof = profiles.get(box_id(r))
        if prof is None:
            continue
        head = [cell(r.get(k)) for k in (*KEY, "identity")]
        lines += [head + [cell(float(v)) for v in s] for s in zip(prof.y, prof.ux, prof.T, prof.phi)]

    def write(handle: Any) -> None:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(list(PROFILE_COLUMNS))
        writer.writerows(lines)

    Path(path).parent.mkdir(parents=True, exist_ok=True)
    write_atomic(path, write)


def merge(
    stored: Sequence[Mapping[str, Any]], new: Sequence[Mapping[str, Any]]
) -> tuple[list[dict[str, Any]], dict[str, int], set[int]]:
    """The store with the new rows merged in (store.Layout.merge: by scene identity, then by point); also the
    indices of the rows that came new: their profiles replace the stored ones."""
    return LAYOUT.merge(stored, new)


def _dem_folder(case: Path, outputs: Mapping[str, Any]) -> Path:
    """The DEM output folder of a case: outputs.out where it still exists, else the case folder (a sweep
    copied elsewhere keeps its files beside result.json)."""
    out = outputs.get("out")
    if out and (Path(out) / "profiles.csv").is_file():
        return Path(out)
    return case


def _profile_file(path: Path) -> BoxProfile:
    with path.open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    if not rows:
        raise ValueError(f"{path}: no rows")

    def col(name: str) -> np.ndarray:
        return np.array([float(r[name]) if r[name] not in ("", "nan") else math.nan for r in rows])

    return BoxProfile(col("y"), col("ux"), col("T"), col("phi"))


def read_case(case: str | os.PathLike, commit: str | None = None) -> tuple[dict[str, Any], BoxProfile] | None:
    """The store's row and the profile of one finished DEM plane-shear case folder (None: not one). The
    date is the UTC day its result.json was written; the commit the one the case recorded (sweeps record it),
    else the one given, else "unknown"."""
    case = Path(case)
    record = json.loads((case / "result.json").read_text())
    if record.get("status") != "done" or record.get("scene") != "plane-shear" or record.get("model") != "dem":
        return None
    row, profile = box_row(record, _dem_folder(case, record.get("outputs", {})))
    when = dt.datetime.fromtimestamp((case / "result.json").stat().st_mtime, dt.UTC)
    row["commit"] = record.get("commit") or commit or "unknown"  # the case's own, as --commit's help says
    row["date"] = when.date().isoformat()
    row["source"] = case_source(case, record)
    return row, profile


def box_row(record: Mapping[str, Any], folder: Path) -> tuple[dict[str, Any], BoxProfile]:
    """The store's row (all but commit, date and source) and the profile of a finished DEM plane-shear run,
    its record as the sweep wrote it and its files (profiles.csv, metadata.json) in folder."""
    p, o = record.get("params", {}), record.get("outputs", {})
    meta_file = folder / "metadata.json"
    meta = json.loads(meta_file.read_text()) if meta_file.is_file() else {}
    run = {**_scene_defaults(), **meta.get("params", {}), **p}  # what the DEM ran: its metadata, the sweep's
    profile = _profile_file(folder / "profiles.csv")
    H, U, d = float(run["H"]), float(run["U"]), float(run["d"])
    scale = (U / H * d) ** 2  # (gammadot d)^2: m^2/s^2 per unit T*
    phi_core, T_core = profile.core(H)
    err, trend = o.get("T_star_err"), (o.get("steady_detail") or {}).get("trend")
    slip = o.get("slip")
    row: dict[str, Any] = {
        "e": float(run["e"]),
        # the free particles' mean fraction over the box, at the sweep's precision (phi_mean 0.456 -> 6804 free)
        "phi_mean": round(float(o["phi_box"]), 3) if o.get("phi_box") is not None else None,
        "wall": str(o.get("wall_lattice") or run.get("wall_lattice") or "staggered"),
        "particles": int(run["particles"]),
        "L": float(run["L"]),
        "W": float(run["W"]),
        "H": H,
        "U": U,
        "d": d,
        "rho": float(run["rho"]),
        "kstar": float(run["kstar"]),
        "time": float(run["time"]),
        "t_avg0": o.get("t_avg0"),
        "phi_core": phi_core,
        "T_core": T_core,
        "T_core_err": math.sqrt(2.0) * err * scale if _num(err) else None,
        "T_core_drift": abs(trend) * scale if _num(trend) else None,
        "steady": bool(o.get("steady")),
        "steady_since": o.get("steady_since"),
        # the DEM's mean of its per-sample slips (dem/sampling.py); before it recorded one, the profile's
        "slip": float(slip) if _num(slip) else profile.wall_slip(U, H),
        "slip_err": float(o["slip_err"]) if _num(o.get("slip_err")) else None,
        "core": CORE,
        "identity": record.get("identity") or None,
        "case_id": record.get("case_id"),
        "units": f"SI (d = {d:g} m, rho = {float(run['rho']):g} kg/m^3, U = {U:g} m/s, H = {H:g} m)",
    }
    if row["phi_mean"] is None:
        row["phi_mean"] = round(_phi_mean(run, o), 3)
    return row, profile


def _num(x: Any) -> TypeGuard[float]:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def _scene_defaults() -> dict[str, Any]:
    """The plane-shear scene's defaults, for a run whose metadata leaves a key out (the report may not import
    the DEM: pydriver.theory.scene holds the same defaults)."""
    from pydriver.theory.scene import PlaneShearScene

    s = PlaneShearScene()
    keys = ("d", "rho", "U", "H", "L", "W", "wall_count", "wall_lattice", "e", "kstar")
    return {k: getattr(s, k) for k in keys}


def _phi_mean(run: Mapping[str, Any], outputs: Mapping[str, Any]) -> float:
    """The free particles' fraction over the box where the run did not record phi_box."""
    n_free = outputs.get("n_free", int(run["particles"]) - int(run.get("wall_count", 0)))
    return float(n_free) * math.pi * float(run["d"]) ** 3 / 6 / (float(run["L"]) * float(run["H"]) * float(run["W"]))


def run_row(case: str | os.PathLike, commit: str | None = None) -> dict[str, Any] | None:
    """The store's row of one finished DEM plane-shear case folder (None: not one)."""
    got = read_case(case, commit)
    return None if got is None else got[0]


def collect(
    folders: Sequence[str | os.PathLike],
    to: str | os.PathLike,
    commit: str | None = None,
    profiles_to: str | os.PathLike | None = None,
) -> dict[str, int]:
    """Merge the finished DEM plane-shear cases of the sweep output folders (or case folders) into the
    store `to` and their profiles into `profiles_to` (default: profiles_path(to)), both written atomically
    and only when something changed (idempotent). Returns the counts: added, replaced, unchanged, skipped
    (unfinished or not a DEM plane-shear case)."""
    profiles_to = profiles_path(to) if profiles_to is None else Path(profiles_to)
    new: list[dict[str, Any]] = []
    new_profiles: list[BoxProfile] = []
    skipped = 0
    for folder in folders:
        folder = Path(folder)
        if not folder.is_dir():
            raise ValueError(f"{str(folder)!r}: no such sweep output folder (give the --out of a sweep)")
        for case in case_dirs(folder):
            got = read_case(case, commit)
            if got is None:
                skipped += 1
            else:
                new.append(got[0])
                new_profiles.append(got[1])
    stored = read_store(to)
    old_profiles = read_profiles(profiles_to)
    rows, counts, fresh = merge(stored, new)
    by_new = {box_id(r): p for r, p in zip(new, new_profiles)}
    profiles = {
        box_id(r): by_new[box_id(r)] if i in fresh else old_profiles[box_id(r)]
        for i, r in enumerate(rows)
        if (by_new if i in fresh else old_profiles).get(box_id(r)) is not None
    }
    if counts["added"] or counts["replaced"] or not Path(to).exists():
        write_store(to, rows)
    if counts["added"] or counts["replaced"] or not profiles_to.exists():
        write_profiles(profiles_to, rows, profiles)
    return {**counts, "skipped": skipped}


def stored_boxes(store: str | os.PathLike) -> list[tuple[dict[str, Any], BoxProfile | None]]:
    """Every stored box with its profile (None where the profile store has none), in the store's order."""
    profiles = read_profiles(profiles_path(store))
    return [(r, profiles.get(box_id(r))) for r in read_store(store)]


# ------------------------------------------------------------------ the continuum at a box
@dataclass(frozen=True)
class SpecularityFit:
    """Psi of the steady MKT BVP whose wall slip equals the DEM's, and at the slip +- 2 slip_err."""

    psi: float | None  # None: the fit failed (the box is undecided; no Psi is assumed)
    dem_slip: float
    bvp_slip: float | None
    note: str  # "fitted", or why not
    psi_low_slip: float | None = None  # Psi at slip + 2 slip_err (more slip: smaller Psi)
    psi_high_slip: float | None = None  # Psi at slip - 2 slip_err


@dataclass(frozen=True)
class ModelCore:
    """One model's steady core at a box: phi and T at y = H/2 with T's own (numerical) error, and its slip."""

    model: str
    status: str  # BVP: "converged", "no_steady_state" (a runaway), ...; granularFoam: "steady", "runaway", ...
    phi_core: float | None = None
    T_core: float | None = None  # m^2/s^2; None without a steady solution
    T_err: float | None = None  # the solver's own error of T_core (m^2/s^2)
    slip: float | None = None  # m/s
    T_band: tuple[float | None, float | None] = (None, None)  # T_core at psi_low_slip, psi_high_slip

    @property
    def steady(self) -> bool:
        return self.T_core is not None and math.isfinite(self.T_core)


@dataclass(frozen=True)
class BoxCores:
    """A DEM box and every model's core at its fitted Psi."""

    row: dict[str, Any]
    dem: Core  # the DEM's core (T with T_err, steady, T_drift)
    dem_sigma: float | None  # the DEM core T's judged error (readings.judged_error), m^2/s^2
    fit: SpecularityFit
    models: dict[str, ModelCore] = field(default_factory=dict)
    seconds: float = 0.0  # compute time of box_cores
    solver: str = "foam"  # the models' solver: "foam" (granularFoam) or "bvp" (SOLVERS)

    @property
    def e(self) -> float:
        return float(self.row["e"])

    @property
    def phi_mean(self) -> float:
        return float(self.row["phi_mean"])

    @property
    def wall(self) -> str:
        return str(self.row["wall"])


def dem_core(row: Mapping[str, Any]) -> tuple[Core, float | None]:
    """The DEM's core of a stored box and its judged error (the block error, or for a box not shown steady
    the larger of that and its drift)."""
    core = Core(
        T=float(row["T_core"]),
        phi=float(row["phi_core"]),
        T_err=row.get("T_core_err"),
        steady=bool(row.get("steady")),
        T_drift=row.get("T_core_drift"),
    )
    return core, judged_error(core.T_err, core.steady, core.T_drift)


def bvp_case(row: Mapping[str, Any], model: str, specularity: float) -> Any:
    """The plane-shear BVP case of a box: its material, gap, wall speed, phi_mean and, for MKT, t_c = t_DEM
    of the DEM's own contact law at its k* (gammadot = U/H, as the DEM)."""
    from pydriver.theory.closures import Granular, lsd_contact_time
    from pydriver.theory.contact import kn_from_kstar
    from pydriver.theory.plane_shear_bvp import PlaneShearCase

    mat = Granular(d=float(row["d"]), rho=float(row["rho"]), e=float(row["e"]))
    H, U = float(row["H"]), float(row["U"])
    t_c = 0.0
    if model == "mkt":
        t_c = float(lsd_contact_time(kn_from_kstar(float(row["kstar"]), mat.rho, mat.d, U / H), mat.e, mat))
    return PlaneShearCase(
        mat=mat,
        model=cast(Any, model),  # a name PlaneShearCase checks (kt, mkt, ekt)
        t_c=t_c,
        H=H,
        U=U,
        phi_mean=float(row["phi_mean"]),
        specularity=specularity,
    )


#: the continuum solvers box_cores can use: granularFoam (the product) or scipy's BVP (its reference)
SOLVERS = ("foam", "bvp")


def box_cores(
    row: Mapping[str, Any],
    profile: BoxProfile | None = None,
    models: Sequence[str] = ("kt", "mkt", "ekt"),
    band: bool = True,
    time_limit: float = 120.0,
    solver: str = "foam",
    workdir: str | os.PathLike | None = None,
) -> BoxCores:
    """The DEM core of a box, Psi fitted to its wall slip (the MKT BVP; also at slip +- 2 slip_err when
    band), and each model's steady core at that Psi with its own numerical error: granularFoam (solver
    "foam", any model its case writer knows, in case folders under workdir, default a temporary folder;
    foam_core) or the BVP ("bvp": kt, mkt, ekt; model_core). A fit that fails leaves Psi None and every model
    unsolved: the box is undecided, no Psi is assumed.

    profile: the box's stored profile (only for a row whose slip is missing)."""
    if solver not in SOLVERS:
        raise ValueError(f"solver {solver!r}: one of {', '.join(SOLVERS)}")
    t0 = time.perf_counter()
    row = dict(row)
    if row.get("slip") is None and profile is not None:
        row["slip"] = profile.wall_slip(float(row["U"]), float(row["H"]))
    dem, sigma = dem_core(row)
    fit, march = fit_psi(row, band=band, time_limit=time_limit)
    cores: dict[str, ModelCore] = {}
    if fit.psi is not None and solver == "bvp":
        for model in models:
            cores[model] = model_core(row, model, fit, march, time_limit=time_limit)
    elif fit.psi is not None:
        import tempfile

        with tempfile.TemporaryDirectory(prefix="plane-cores-", dir=workdir) as tmp:
            for model in models:
                cores[model] = foam_core(row, model, fit, Path(tmp) / model)
    return BoxCores(dict(row), dem, sigma, fit, cores, time.perf_counter() - t0, solver)


#: granularFoam's meshes for the cores: the fine one's T_core, its change from the coarse one its error
#: (second order: the change is about 4/3 of the coarse mesh's error and 4x the fine one's, an upper bound;
#: MKT at e = 0.9, phi_mean 0.456: 0.13 % from 160 to 320 cells, 0.03 % from 320 to 640)
FOAM_CELLS = 320
FOAM_CELLS_COARSE = 160


def _foam_run(row: Mapping[str, Any], model: str, psi: float, case: Path, cells: int) -> dict[str, Any]:
    """One granularFoam plane-shear case of the box at Psi (pydriver.foam.command.run_scene): its summary,
    or {"steady": False, "reason": ...} where the solver stopped (a runaway among them)."""
    from pydriver.foam import run as foam_run
    from pydriver.foam.command import run_scene

    params = {k: float(row[k]) for k in ("e", "phi_mean", "kstar", "H", "U", "L", "W", "d", "rho")}
    params.update(specularity=psi, cells=cells)
    try:
        return run_scene("plane-shear", model, params, case=case, show_progress=False, force=True)
    except foam_run.FoamRunError as exc:
        return {"steady": False, "reason": exc.end_reason or "failed"}


def foam_core(row: Mapping[str, Any], model: str, fit: SpecularityFit, case: Path) -> ModelCore:
    """A model's granularFoam core at the fitted Psi on FOAM_CELLS cells, its error the change from
    FOAM_CELLS_COARSE; at the slip band's Psi too (fine mesh), where fitted. A run that does not reach its
    steady state (a runaway among them) has no core."""
    assert fit.psi is not None
    fine = _foam_run(row, model, fit.psi, case / f"cells{FOAM_CELLS}", FOAM_CELLS)
    if not fine.get("steady"):
        return ModelCore(model, str(fine.get("end_reason") or fine.get("reason") or "not steady"))
    coarse = _foam_run(row, model, fit.psi, case / f"cells{FOAM_CELLS_COARSE}", FOAM_CELLS_COARSE)
    err = abs(float(coarse["T_core"]) - float(fine["T_core"])) if coarse.get("steady") else None
    band: list[float | None] = []
    for i, psi in enumerate((fit.psi_low_slip, fit.psi_high_slip)):
        got = _foam_run(row, model, psi, case / f"band{i}", FOAM_CELLS) if psi is not None else {}
        band.append(float(got["T_core"]) if got.get("steady") else None)
    return ModelCore(
        model,
        "steady",
        float(fine["phi_core"]),
        float(fine["T_core"]),
        err,
        float(fine["slip"]),
        (band[0], band[1]),
    )


# ------------------------------------------------------------------ Psi from the DEM slip
def fit_psi(
    row: Mapping[str, Any], band: bool = True, time_limit: float = 120.0
) -> tuple[SpecularityFit, SpecularityMarch]:
    """Psi of the steady MKT solution whose wall slip is the DEM's (and, with band, at slip -+ 2 slip_err),
    by pydriver.theory.specularity.SpecularityMarch (a continuation in Psi from 1 down, then brentq on ln Psi).
    Returns the fit and the march, whose converged MKT solutions start the models' solves."""
    from pydriver.theory.specularity import SpecularityMarch

    march = SpecularityMarch(bvp_case(row, "mkt", 1.0), time_limit=time_limit)
    target = float(row["slip"]) if row.get("slip") is not None else math.nan
    if not math.isfinite(target) or target <= 0 or target >= float(row["U"]) / 2:
        return SpecularityFit(None, target, None, f"no usable DEM slip ({target:g} m/s)"), march
    try:
        psi = march.psi_for(target)
    except (ValueError, RuntimeError) as exc:
        return SpecularityFit(None, target, None, f"fit failed: {exc}"), march
    low = high = None
    err = row.get("slip_err")
    if band and _num(err) and err > 0:
        try:
            low = march.psi_for(target + 2 * err)
        except (ValueError, RuntimeError):
            low = None
        try:
            high = march.psi_for(max(target - 2 * err, 1e-6))
        except (ValueError, RuntimeError):
            high = None
    return SpecularityFit(psi, target, float(march.anchors[psi].slip_velocity), "fitted", low, high), march


# ------------------------------------------------------------------ one model at the fitted Psi
#: the BVP's collocation tolerance for the cores; the check re-solves at BVP_TOL_CHECK on a mesh thinned to
#: 2 x CHECK_POINTS nodes, and the change of T_core is the cores' own error (an upper bound of the tight one's)
BVP_TOL = 1e-8
BVP_TOL_CHECK = 1e-5
CHECK_POINTS = 11


def model_core(
    row: Mapping[str, Any], model: str, fit: SpecularityFit, march: SpecularityMarch, time_limit: float = 120.0
) -> ModelCore:
    """A model's steady core at the fitted Psi (the MKT solutions of the fit's march start it). Its error: the
    larger of BVP_TOL x |T_core| and the change of T_core from the BVP_TOL solve to the BVP_TOL_CHECK check. At
    the slip band's Psi too, where fitted."""
    from pydriver.theory.specularity import solve_from

    assert fit.psi is not None

    def at(psi: float) -> Any:
        return solve_from(bvp_case(row, model, psi), march.nearest(psi), time_limit, BVP_TOL)

    sol = at(fit.psi)
    if not sol.converged:
        return ModelCore(model, sol.status)
    check = solve_from(bvp_case(row, model, fit.psi), sol, time_limit, BVP_TOL_CHECK, CHECK_POINTS)
    err = max(abs(check.T_core - sol.T_core), BVP_TOL * abs(sol.T_core)) if check.converged else None
    band: list[float | None] = []
    for psi in (fit.psi_low_slip, fit.psi_high_slip):
        got = at(psi) if psi is not None else None
        band.append(float(got.T_core) if got is not None and got.converged else None)
    return ModelCore(
        model,
        sol.status,
        float(sol.phi_core),
        float(sol.T_core),
        err,
        float(sol.slip_velocity),
        (band[0], band[1]),
    )


# ------------------------------------------------------------------ the results page's pieces


def _pm(x: float | None, err: float | None, spec: str = ".3g") -> str:
    if x is None or not math.isfinite(x):
        return "-"
    return format(x, spec) + ("" if err is None or not math.isfinite(err) else " +- " + format(err, ".2g"))


_SOLVER_WORDS = {
    "foam": f"granularFoam on {FOAM_CELLS} cells, T's error its change from {FOAM_CELLS_COARSE} cells",
    "bvp": "scipy's BVP, T's error its change at a looser tolerance",
}


def plane_table(boxes: Sequence[BoxCores], models: Sequence[str] | None = None) -> str:
    """The boxes' cores: per box the DEM and every model's phi_core, T_core (with its error) and wall slip,
    the DEM's steady test and the fitted Psi; the header names the core-T definition."""
    models = list(models) if models is not None else list(dict.fromkeys(m for b in boxes for m in b.models))
    defined = sorted({str(b.row.get("core") or CORE) for b in boxes}) or [CORE]
    head = ["e", "phi_mean", "wall", "steady", "Psi (slip +- 2 sigma)", "DEM phi_core", "DEM T_core", "DEM slip"]
    for m in models:
        head += [f"{m.upper()} phi_core", f"{m.upper()} T_core", f"{m.upper()} slip"]
    lines = [
        "Core at y = H/2 ("
        + "; ".join(f"`{c}`: {CORE_DEFINITIONS.get(c, 'unknown definition')}" for c in defined)
        + "); T in m^2/s^2, slip in m/s. Psi is fitted to the DEM slip with the MKT BVP (in brackets: at the "
        "slip +- 2 of its block errors). The models: "
        + "; ".join(_SOLVER_WORDS[v] for v in sorted({b.solver for b in boxes}) if v in _SOLVER_WORDS)
        + "; in brackets each model's T at the two Psi of the slip's band.",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    for b in sorted(boxes, key=lambda b: (b.wall, b.e, b.phi_mean)):
        f = b.fit
        band = f"({fmt(f.psi_low_slip)} - {fmt(f.psi_high_slip)})"
        psi = f"undecided ({f.note})" if f.psi is None else f"{f.psi:.3g} {band}"
        cells = [
            f"{b.e:g}",
            f"{b.phi_mean:g}",
            b.wall,
            "yes" if b.dem.steady else "no",
            psi,
            f"{b.dem.phi:.3f}",
            _pm(b.dem.T, b.dem_sigma),
            _pm(b.row.get("slip"), b.row.get("slip_err")),
        ]
        for m in models:
            c = b.models.get(m)
            if c is None:
                cells += ["-", "-", "-"]
            elif not c.steady:
                cells += [c.status, c.status, "-"]
            else:
                lo, hi = c.T_band
                spread = f" [{fmt(lo)}, {fmt(hi)}]" if lo is not None or hi is not None else ""
                cells += [fmt(c.phi_core, ".3f"), _pm(c.T_core, c.T_err) + spread, fmt(c.slip)]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def core_phi_verdict(dem_phi: float, paper_phi: float) -> str:
    """ "within" or "outside" PHI_CORE_TOLERANCE of the paper's core fraction."""
    return "within" if abs(dem_phi - paper_phi) <= PHI_CORE_TOLERANCE else "outside"


#: the direction (readings.Support) of each word _overall gives
SUPPORT_OF: dict[str, Support] = {
    "supported": "confirmed",
    "partly supported": "partly",
    "not supported": "refuted",
    "undecided": "undecided",
}


def _claim(claim: str, overall: str, verdict: str, evidence: str) -> Claim:
    return Claim(claim, verdict, evidence, SUPPORT_OF[overall])


def _overall(parts: Sequence[bool | None]) -> str:
    """The claim's word from its parts (True: holds, False: fails, None: not told apart or not run):
    "supported" (every part holds), "not supported" (none holds, one fails), "undecided" (none holds, none
    fails), else "partly supported"."""
    if parts and all(p is True for p in parts):
        return "supported"
    if not any(p is True for p in parts):
        return "not supported" if any(p is False for p in parts) else "undecided"
    return "partly supported"


def _kt_side(dem: float, sigma: float, kt: ModelCore) -> str:
    """KT's core T against the DEM's by 2 sigma (sigma^2 = sigma_DEM^2 + sigma_KT^2)."""
    if not kt.steady:
        return f"KT {kt.status}"
    assert kt.T_core is not None
    s_kt = math.hypot(sigma, kt.T_err or 0.0)
    if dem - kt.T_core > SEPARATION_SIGMAS * s_kt:
        return "KT too cold"
    if kt.T_core - dem > SEPARATION_SIGMAS * s_kt:
        return "KT too hot"
    return "KT not told apart from the DEM"


_CLOSER_WORDS = {"a": "MKT closer", "b": "KT closer", "indistinguishable": "not told apart", "undecided": "undecided"}


def core_t_verdict(b: BoxCores) -> tuple[str, str]:
    """(verdict, evidence) of "KT too cold in the core, MKT right" at one box: KT "too cold" where the DEM
    lies more than 2 sigma above it (sigma^2 = sigma_DEM^2 + sigma_KT^2), MKT "right" where readings.closer
    (both models' own errors, the DEM's judged error) finds it closer than KT; _overall words the two parts,
    "undecided" also where there is no Psi, a model is not solved or the DEM core has no error bar. The
    evidence adds closer's word at the Psi of slip -+ 2 slip_err."""
    if b.fit.psi is None:
        return "undecided", f"no Psi: {b.fit.note}"
    kt, mkt = b.models.get("kt"), b.models.get("mkt")
    if kt is None or mkt is None:
        return "undecided", "KT or MKT not solved"
    if b.dem_sigma is None:
        return "undecided", "the DEM core has no error bar (not shown steady, and no drift measured)"
    T, s = b.dem.T, b.dem_sigma
    cold = _kt_side(T, s, kt)
    r = closer(T, s, mkt.T_core, kt.T_core, mkt.T_err, kt.T_err)
    # KT too cold: holds; too hot or running away: fails; not told apart: neither. MKT closer: holds; KT
    # closer: fails; not told apart or undecided: neither
    parts: list[bool | None] = [
        True if cold == "KT too cold" else None if cold == "KT not told apart from the DEM" else False,
        True if r == "a" else False if r == "b" else None,
    ]
    band = []
    for name, i in (("slip + 2 sigma", 0), ("slip - 2 sigma", 1)):
        kb, mb = kt.T_band[i], mkt.T_band[i]
        if kb is not None or mb is not None:
            band.append(f"{name}: {_CLOSER_WORDS[closer(T, s, mb, kb, mkt.T_err, kt.T_err)]}")
    evidence = (
        f"DEM {T:.3g} +- {s:.2g} m^2/s^2 (judged error; "
        f"{'steady' if b.dem.steady else 'not shown steady: its drift counted'}), KT {fmt(kt.T_core)}, MKT "
        f"{fmt(mkt.T_core)} at Psi = {b.fit.psi:.3g}" + (f"; at the Psi of {', '.join(band)}" if band else "")
    )
    return f"{_overall(parts)} ({cold}; {_CLOSER_WORDS[r]})", evidence


def plane_claims(boxes: Sequence[BoxCores], dense_phi_mean: float = 0.456) -> list[Claim]:
    """The paper's two plane-shear claims at the stored boxes: (a) the dense core's phi at phi_mean
    dense_phi_mean per wall, each e of PAPER_CORE_PHI within PHI_CORE_TOLERANCE ("supported" at every e
    run, "partly" at some, "undecided" where an e has no box); (b) the core T per box (core_t_verdict)."""
    claims: list[Claim] = []
    dense = [b for b in boxes if abs(b.phi_mean - dense_phi_mean) < 5e-3]
    for wall in sorted({b.wall for b in dense}):
        parts: list[bool | None] = []
        words, evidence = [], []
        for e, paper in sorted(PAPER_CORE_PHI.items()):
            here = [b for b in dense if b.wall == wall and abs(b.e - e) < 1e-9]
            if not here:
                parts.append(None)
                words.append(f"e = {e:g}: no box")
                continue
            b = max(here, key=lambda b: (b.row.get("time") or 0.0, b.row.get("date") or ""))  # the longest, latest
            said = core_phi_verdict(b.dem.phi, paper)
            parts.append(said == "within")
            words.append(f"e = {e:g}: {said}")
            evidence.append(
                f"e = {e:g}: DEM core phi {b.dem.phi:.3f} against the paper's ~{paper:g} (tolerance "
                f"{PHI_CORE_TOLERANCE:g}; {'steady' if b.dem.steady else 'not shown steady'})"
            )
        overall = _overall(parts)
        claims.append(
            _claim(f"{CLAIM_CORE_PHI} [{wall} wall]", overall, f"{overall} ({'; '.join(words)})", "; ".join(evidence))
        )
    for b in sorted(boxes, key=lambda b: (b.wall, b.e, b.phi_mean)):
        verdict, said = core_t_verdict(b)
        overall = next(w for w in sorted(SUPPORT_OF, key=len, reverse=True) if verdict.startswith(w))
        where = f"[e = {b.e:g}, phi_mean {b.phi_mean:g}, {b.wall} wall]"
        claims.append(_claim(f"{CLAIM_CORE_T} {where}", overall, verdict, said))
    return claims


def main(argv: Sequence[str] | None = None) -> int:
    """`python -m pydriver.report.plane_shear_store SWEEP_DIR... --to docs/data/dem-plane-shear.csv
    [--commit HASH]`: collect (the CLI has no plane-shear collect of its own yet)."""
    import argparse

    parser = argparse.ArgumentParser(prog="python -m pydriver.report.plane_shear_store", description=collect.__doc__)
    parser.add_argument("folders", nargs="+", help="sweep output folders (or case folders)")
    parser.add_argument("--to", default="docs/data/dem-plane-shear.csv", help="the box store (profiles beside it)")
    parser.add_argument("--commit", default=None, help="the commit of cases that did not record theirs")
    args = parser.parse_args(argv)
    counts = collect(args.folders, args.to, args.commit)
    print(", ".join(f"{k} {v}" for k, v in counts.items()) + f": {args.to}, {profiles_path(args.to)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
