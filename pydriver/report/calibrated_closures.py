"""Calibrated contact closures against the DEM simple shear: fitted on k* = 1e5, judged on the other k*.

The "When MKT helps" issue, section 3, in homogeneous simple shear only. The two variants of
pydriver.theory.calibrated have their constants fitted on the training set (the k* = 1e5 rows of the store,
docs/data/dem-simple-shear.csv) by weighted least squares on T* with the DEM's judged error
(readings.judged_error) as the weight, and are then judged on the held-out rows (every other k*) point by
point with readings.closer against KT, MKT (t_c = t_DEM) and EKT. Every verdict word of the page is computed
here; nothing about the outcome is typed in.

    .venv/bin/python -m pydriver.report.calibrated_closures --data docs/data/dem-simple-shear.csv \\
        --to docs/calibrated-closures.md
"""

from __future__ import annotations

import argparse
import datetime as dt
import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import least_squares

from pydriver.atomic import write_text_atomic
from pydriver.report.readings import SEPARATION_SIGMAS, Core, best_runs, closer, dem_sigma
from pydriver.theory import calibrated
from pydriver.theory.calibrated import NAMES, VARIANTS, Variant
from pydriver.theory.homogeneous import simple_shear

TRAINING_KSTAR = 1e5  # the declared training set: the k* = 1e5 simple-shear runs
BASELINES = ("KT", "MKT", "EKT")
#: the fit's starting points (several, the best kept) and bounds per variant
STARTS: dict[Variant, list[tuple[float, ...]]] = {
    "tdem": [(0.1,), (0.5,), (1.0,), (2.0,)],
    "shear": [(c1, c2) for c1 in (0.0005, 0.0015, 0.003) for c2 in (0.0, 0.5, 1.0)],
}
BOUNDS: dict[Variant, tuple[list[float], list[float]]] = {
    "tdem": ([0.0], [20.0]),
    "shear": ([0.0, -1.5], [0.05, 10.0]),
}


@dataclass(frozen=True)
class Point:
    """One DEM run: T* and its judged error (absolute), at (k*, e, phi)."""

    kstar: float
    e: float
    phi: float
    T: float
    sigma: float | None
    steady: bool


def as_points(rows: Sequence[Any]) -> list[Point]:
    """Points as they are, or points_from_rows of the store's rows (typed, as kstar_map.read_store gives them)."""
    if all(isinstance(r, Point) for r in rows):
        return list(rows)
    return points_from_rows(rows)


def read_points(path: str | os.PathLike[str]) -> list[Point]:
    """The store's runs of the map's size (N = 2000, strain >= 100), one per (k*, e, phi): the longest run,
    then the latest."""
    from pydriver.report.kstar_map import read_store

    return points_from_rows(read_store(path))


def points_from_rows(rows: Sequence[dict[str, Any]]) -> list[Point]:
    """The Points of the store's typed rows: readings.best_runs, with each run's judged error (dem_sigma)."""
    return [
        Point(kstar, e, phi, float(row["T_star"]), dem_sigma(row), row.get("steady") is True)
        for (kstar, e, phi), row in best_runs(rows).items()
    ]


def split(points: Sequence[Point]) -> tuple[list[Point], list[Point]]:
    """(training, held-out): the k* = 1e5 runs, and all others."""
    train = [p for p in points if p.kstar == TRAINING_KSTAR]
    return train, [p for p in points if p.kstar != TRAINING_KSTAR]


def _usable(points: Sequence[Point]) -> list[Point]:
    return [p for p in points if p.sigma is not None and math.isfinite(p.sigma) and p.sigma > 0]


def residuals(variant: Variant, constants: Sequence[float], points: Sequence[Point]) -> np.ndarray:
    """(T*_model - T*_DEM)/sigma per point: the relative error over the relative judged error. A thermal
    runaway is charged by calibrated.t_star_penalised (continued past the runaway peak)."""
    c = tuple(float(x) for x in constants)
    return np.array(
        [
            (calibrated.t_star_penalised(variant, p.phi, p.e, p.kstar, c) - p.T) / p.sigma
            for p in _usable(points)
            if p.sigma is not None
        ]
    )


@dataclass(frozen=True)
class Fit:
    variant: Variant
    constants: tuple[float, ...]
    chi2: float  # sum of squared residuals at the optimum
    n: int  # training points used


def fit(variant: Variant, training: Sequence[Point]) -> Fit:
    """The variant's constants by weighted least squares on the training points only (scipy least_squares
    from several starts, the lowest sum of squares kept)."""
    pts = _usable(training)
    if not pts:
        raise ValueError("no training point with a judged error: nothing to fit")
    best: Any = None
    lo, hi = BOUNDS[variant]
    for x0 in STARTS[variant]:
        res = least_squares(
            lambda x: residuals(variant, x, pts),
            np.array(x0, dtype=float),
            bounds=(lo, hi),
            x_scale="jac",
            xtol=1e-12,
            ftol=1e-12,
            gtol=1e-12,
        )
        if best is None or res.cost < best.cost:
            best = res
    constants = tuple(float(x) for x in best.x)
    return Fit(variant, constants, float(2.0 * best.cost), len(pts))


# ------------------------------------------------------------------ the models at one point
Models = dict[str, "float | None"]


def baselines_at(p: Point) -> Models:
    """KT, MKT (t_c = t_DEM; None: runaway) and EKT steady T* at the point."""
    mkt = simple_shear(p.phi, p.e, "mkt", kstar=p.kstar)
    return {
        "KT": simple_shear(p.phi, p.e, "kt").T_star,
        "MKT": mkt.T_star if mkt.steady else None,
        "EKT": simple_shear(p.phi, p.e, "ekt").T_star,
    }


def models_at(p: Point, fits: Sequence[Fit]) -> Models:
    out = baselines_at(p)
    for f in fits:
        out[NAMES[f.variant]] = calibrated.t_star(f.variant, p.phi, p.e, p.kstar, f.constants)
    return out


WORDS = {"a": "closer", "b": "worse", "indistinguishable": "not told apart", "undecided": "undecided"}


def pairwise(p: Point, models: Models, name: str, other: str) -> str:
    """name against other at p by readings.closer: "closer", "worse", "not told apart" or "undecided"."""
    return WORDS[closer(p.T, p.sigma, models[name], models[other])]


def standing(p: Point, models: Models, name: str) -> str:
    """name among all models at p: "closest" (closer than every other), "worse" (some model is closer),
    "not told apart" (none closer, but not closer than all), "undecided" (no DEM error bar)."""
    if p.sigma is None or not math.isfinite(p.sigma):
        return "undecided"
    words = [pairwise(p, models, name, o) for o in models if o != name]
    if "worse" in words:
        return "worse"
    if all(w == "closer" for w in words):
        return "closest"
    return "not told apart"


def rms(p_models: Sequence[tuple[Point, Models]], name: str) -> tuple[float, int, int]:
    """RMS relative error of T* over the points where the model is steady; (rms, steady points, runaways)."""
    devs = [(v - p.T) / p.T for p, m in p_models if (v := m[name]) is not None]
    runaways = sum(1 for _, m in p_models if m[name] is None)
    return (math.sqrt(sum(d * d for d in devs) / len(devs)) if devs else math.nan, len(devs), runaways)


@dataclass(frozen=True)
class Score:
    wins: int
    ties: int
    losses: int
    undecided: int


def score(p_models: Sequence[tuple[Point, Models]], name: str, other: str) -> Score:
    words = [pairwise(p, m, name, other) for p, m in p_models]
    return Score(words.count("closer"), words.count("not told apart"), words.count("worse"), words.count("undecided"))


def beats(s: Score) -> bool:
    """A variant beats a baseline on the held-out set when it is closer at more points than it is worse."""
    return s.wins > s.losses


# ------------------------------------------------------------------ held out: plane-shear cores through granularFoam
#: granularFoam's plane-shear mesh of the cores, and the coarser one whose change gives their mesh error (an
#: upper bound, second order; as plane_shear_store's granularFoam cores: MKT at e = 0.9, phi_mean 0.456 moves
#: 0.13 % from 160 to 320 cells)
PLANE_CELLS = 320
PLANE_COARSE_CELLS = 160
#: pydriver's granularFoam model of each name on the page
FOAM_MODELS: dict[str, str] = {
    "KT": "kt",
    "MKT": "mkt",
    "EKT": "ekt",
    **{NAMES[v]: calibrated.MODEL_NAMES[v] for v in VARIANTS},
}


@dataclass(frozen=True)
class PlaneBox:
    """One plane-shear DEM box, held out: its point (the store's row: e, phi_mean, kstar and the box's d, rho,
    U, H, L, W where it gives them), its core (readings.Core) with the judged error, and the specularity Psi
    fitted to its wall slip (pydriver.report.plane_shear_store; None: no fit, the box is undecided)."""

    row: dict[str, Any]
    dem: Core
    dem_sigma: float | None
    psi: float | None
    #: granularFoam's cores already computed for the box (plane_shear_store.box_cores, solver "foam"), by page
    #: name (None: no steady state); a model missing here (or cores None): plane_scores runs it
    cores: dict[str, Core | None] | None = None

    @property
    def label(self) -> str:
        wall = f", {self.row['wall']}" if self.row.get("wall") else ""
        return f"e = {float(self.row['e']):g}, phi_mean {float(self.row['phi_mean']):g}{wall}"


def as_box(box: Any) -> PlaneBox:
    """A PlaneBox of a PlaneBox or of plane_shear_store's BoxCores (its row, DEM core, judged error, fit.psi;
    its granularFoam cores of the models it has: the page and the results page then show the same)."""
    if isinstance(box, PlaneBox):
        return box
    cores = None
    models = getattr(box, "models", None) or {}
    if getattr(box, "solver", None) == "foam":
        cores = {
            name: None
            if mc.T_core is None or not math.isfinite(mc.T_core)
            else Core(T=mc.T_core, phi=mc.phi_core, T_err=mc.T_err)
            for name, model in FOAM_MODELS.items()
            if (mc := models.get(model)) is not None
        } or None
    return PlaneBox(dict(box.row), box.dem, box.dem_sigma, getattr(box.fit, "psi", None), cores)


#: a granularFoam plane-shear core: (T_core, phi_core, wall seconds), or None where the run has no steady state
FoamCore = tuple[float, float, float] | None
PlaneRunner = Callable[[PlaneBox, str, "tuple[float, ...] | None", int], FoamCore]

#: the scene keys a store row may set (the rest: PlaneShearScene's defaults)
_BOX_KEYS = ("e", "phi_mean", "kstar", "d", "rho", "U", "H", "L", "W")


def foam_plane_core(
    box: PlaneBox, model: str, constants: tuple[float, ...] | None, cells: int, workdir: Path | None = None
) -> FoamCore:
    """granularFoam's steady plane-shear core of `model` (pydriver's name) at the box's e, phi_mean, k* and
    Psi, on `cells` cells; the calibrated variants with `constants` (None: calibrated.FITTED). None where the
    run ends without a steady state (runaway, no convergence)."""
    import tempfile

    from pydriver.foam import command, scenes
    from pydriver.foam.run import FoamRunError
    from pydriver.theory import scene as sc

    if box.psi is None:
        raise ValueError(f"box {box.label}: no fitted specularity Psi to run granularFoam at")
    values = {k: float(box.row[k]) for k in _BOX_KEYS if box.row.get(k) is not None}
    scene = sc.PlaneShearScene.from_dict(values)
    p = scenes.case_parameters(scene, sc.ContinuumModel(model=model, specularity=box.psi), sc.FoamNumerics(cells=cells))
    if constants is not None and model in calibrated.VARIANT_OF:
        p["calibrated"] = tuple(constants)
    with tempfile.TemporaryDirectory(dir=workdir) as tmp:
        try:
            out = command.run_parameters(p, Path(tmp) / "case", show_progress=False)
        except FoamRunError:
            return None
    if not out.get("steady") or out.get("T_core") is None:
        return None
    return float(out["T_core"]), float(out["phi_core"]), float(out["wall_s"])


@dataclass(frozen=True)
class PlaneScore:
    """A held-out plane-shear box: each model's core (T_err its mesh error, |T(cells) - T(coarse cells)|; None:
    no steady state) and the wall seconds of its two runs (none where the box brought its cores)."""

    box: PlaneBox
    models: dict[str, Core | None]
    wall_s: dict[str, float]
    cells: tuple[int, int] = (PLANE_CELLS, PLANE_COARSE_CELLS)  # the mesh of the core, the mesh of its error


def plane_scores(
    boxes: Sequence[Any],
    fits: Sequence[Fit] | None = None,
    cells: int = PLANE_CELLS,
    coarse_cells: int = PLANE_COARSE_CELLS,
    run: PlaneRunner | None = None,
) -> list[PlaneScore]:
    """For each plane-shear DEM box (PlaneBox or plane_shear_store.BoxCores) with a fitted Psi: KT, MKT, EKT
    and the two calibrated variants (the fits' constants; None: calibrated.FITTED) through granularFoam at
    its e, phi_mean, k* and Psi, each core T at `cells` with its mesh error (the change from `coarse_cells`).
    A box that brings granularFoam cores (as_box) keeps them: KT's, MKT's and EKT's always, a calibrated
    variant's where the fits' constants are calibrated.FITTED (what its runs took); only the others are run.
    A box without Psi has no models (undecided)."""
    runner: PlaneRunner = run or foam_plane_core
    constants = {NAMES[f.variant]: f.constants for f in fits or ()}
    fitted = all(
        math.isclose(a, b, rel_tol=FITTED_RTOL)
        for f in fits or ()
        for a, b in zip(calibrated.FITTED[f.variant], f.constants, strict=True)
    )
    out = []
    for b in map(as_box, boxes):
        models: dict[str, Core | None] = {}
        seconds: dict[str, float] = {}
        brought = dict(b.cores or {}) if run is None else {}
        if b.psi is not None:
            for name, model in FOAM_MODELS.items():
                if name in brought and (fitted or model not in calibrated.VARIANT_OF):
                    models[name] = brought[name]  # the same granularFoam case, already run
                    continue
                c = constants.get(name)
                fine, coarse = runner(b, model, c, cells), runner(b, model, c, coarse_cells)
                seconds[name] = sum(r[2] for r in (fine, coarse) if r is not None)
                models[name] = (
                    None
                    if fine is None
                    else Core(T=fine[0], phi=fine[1], T_err=None if coarse is None else abs(fine[0] - coarse[0]))
                )
        out.append(PlaneScore(b, models, seconds, (cells, coarse_cells)))
    return out


def plane_pairwise(s: PlaneScore, name: str, other: str) -> str:
    """name against other at a box by readings.closer, each model's mesh error included: "closer", "worse",
    "not told apart" or "undecided" (no Psi, no DEM error bar)."""
    if name not in s.models or other not in s.models:
        return "undecided"
    a, b = s.models[name], s.models[other]
    return WORDS[
        closer(
            s.box.dem.T,
            s.box.dem_sigma,
            None if a is None else a.T,
            None if b is None else b.T,
            None if a is None else a.T_err,
            None if b is None else b.T_err,
        )
    ]


def plane_score(scores: Sequence[PlaneScore], name: str, other: str) -> Score:
    words = [plane_pairwise(s, name, other) for s in scores]
    return Score(words.count("closer"), words.count("not told apart"), words.count("worse"), words.count("undecided"))


def _add(a: Score, b: Score) -> Score:
    return Score(a.wins + b.wins, a.ties + b.ties, a.losses + b.losses, a.undecided + b.undecided)


def _pm(x: float, err: float | None) -> str:
    return _g(x) if err is None else f"{_g(x)} +- {err:.2g}"


def held_out_section(
    simple_rows: Sequence[Any],
    plane_boxes: Sequence[Any],
    fits: Sequence[Fit] | None = None,
    scores: Sequence[PlaneScore] | None = None,
    run: PlaneRunner | None = None,
    simple_table: bool = True,
    heading: str = "### Calibrated closures (fitted on the k* = 1e5 simple shear), held out",
) -> str:
    """Markdown for the results page: the calibrated variants' held-out scores on simple shear (the store's
    rows other than k* = 1e5: Points, or the store's rows as kstar_map.read_store gives them) and on the
    plane-shear cores through granularFoam (plane_scores of plane_boxes, or the given scores), point by
    point with the verdicts, and whether any candidate beats both KT and EKT on the held-out set."""
    train, held = split(as_points(simple_rows))
    fits = list(fits) if fits is not None else [fit(v, train) for v in VARIANTS]
    held_m = [(p, models_at(p, fits)) for p in held]
    plane = list(scores) if scores is not None else plane_scores(plane_boxes, fits, run=run)
    cal = [NAMES[f.variant] for f in fits]
    names = list(BASELINES) + cal
    simple_s = {(n, b): score(held_m, n, b) for n in cal for b in BASELINES}
    plane_s = {(n, b): plane_score(plane, n, b) for n in cal for b in BASELINES}
    mesh = plane[0].cells if plane else (PLANE_CELLS, PLANE_COARSE_CELLS)
    out = ([heading, ""] if heading else []) + [  # the results page gives the section its own heading
        f"Both candidates are calibrated: {' and '.join(cal)} have their constants fitted to the DEM "
        f"({'; '.join(f'{NAMES[f.variant]}: ' + _constants(f) for f in fits)}; "
        "fitted on the k* = 1e5 simple shear by pydriver.report.calibrated_closures). Held out: the simple-shear "
        "runs at every other k* "
        f"({len(held)} points) and the plane-shear DEM boxes' cores ({len(plane)} box(es)), "
        "granularFoam at each box's e, phi_mean, k* and fitted Psi on "
        f"{mesh[0]} cells, its mesh error the change from {mesh[1]} cells. Verdicts by "
        "`readings.closer` (2 sigma, the DEM's judged error and the continuum's mesh error).",
        "",
        "| calibrated closure | against | simple shear: closer / not told apart / worse / undecided | "
        "plane shear: closer / not told apart / worse / undecided | both |",
        "|---|---|---|---|---|",
    ]
    for n in cal:
        for b in BASELINES:
            a, c = simple_s[(n, b)], plane_s[(n, b)]
            t = _add(a, c)
            out.append(
                f"| {n} | {b} | {a.wins} / {a.ties} / {a.losses} / {a.undecided} | "
                f"{c.wins} / {c.ties} / {c.losses} / {c.undecided} | {t.wins} / {t.ties} / {t.losses} / {t.undecided} |"
            )
    out += ["", held_out_conclusion(cal, simple_s, plane_s, bool(plane)), ""]
    if not plane:
        out += ["No plane-shear DEM box was given: the plane-shear cores are not judged here.", ""]
    else:
        out += [
            "Plane-shear cores (m^2/s^2; a model's +- its mesh error; the verdicts: calibrated against KT / MKT / "
            "EKT):",
            "",
        ]
        head = ["box", "k*", "Psi", "DEM T_core"] + names + [f"{n} vs KT / MKT / EKT" for n in cal]
        out += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for ps in plane:
            box = ps.box
            cells = [
                box.label,
                _k(float(box.row["kstar"])) if box.row.get("kstar") is not None else "-",
                "no fit" if box.psi is None else f"{box.psi:.3g}",
                _pm(box.dem.T, box.dem_sigma),
            ]
            for n in names:
                if n not in ps.models:
                    cells.append("-")
                    continue
                core = ps.models[n]
                cells.append("runaway" if core is None else f"{_pm(core.T, core.T_err)} ({_rel(core.T, box.dem.T)})")
            cells += [" / ".join(plane_pairwise(ps, n, o) for o in BASELINES) for n in cal]
            out.append("| " + " | ".join(cells) + " |")
        out.append("")
    if not simple_table:
        return "\n".join(out) + "\n"
    out += ["Simple shear, held out ((model - DEM)/DEM; the verdicts as above):", ""]
    head = ["k*", "e", "phi", "DEM T*", "+-"] + names + [f"{n} vs KT / MKT / EKT" for n in cal]
    out += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for p, m in held_m:
        row = [_k(p.kstar), f"{p.e:g}", f"{p.phi:g}", _g(p.T), "-" if p.sigma is None else f"{p.sigma:.2g}"]
        row += [_rel(m[n], p.T) for n in names]
        row += [" / ".join(pairwise(p, m, n, o) for o in BASELINES) for n in cal]
        out.append("| " + " | ".join(row) + " |")
    return "\n".join(out) + "\n"


def held_out_conclusion(
    cal: Sequence[str],
    simple_s: dict[tuple[str, str], Score],
    plane_s: dict[tuple[str, str], Score],
    with_plane: bool = True,
) -> str:
    """Whether a calibrated candidate beats KT and EKT on the whole held-out set (simple shear and plane-shear
    cores together: closer at more points than worse), and on each part; with_plane False: no plane-shear box
    was judged (the set is the simple shear's only, and the sentence says so)."""
    winners, lines = [], []
    for n in cal:
        parts = []
        for b in ("KT", "EKT"):
            s, p = simple_s[(n, b)], plane_s[(n, b)]
            t = _add(s, p)
            parts.append(
                f"{'beats' if beats(t) else 'does not beat'} {b} (closer at {t.wins}, worse at {t.losses}; "
                f"simple shear {s.wins}-{s.losses}, plane shear {p.wins}-{p.losses})"
            )
        if all(beats(_add(simple_s[(n, b)], plane_s[(n, b)])) for b in ("KT", "EKT")):
            winners.append(n)
        lines.append(f"- {n} " + " and ".join(parts) + ".")
    where = "" if with_plane else " (simple shear only: no plane-shear box judged)"
    if winners:
        head = (
            f"On the held-out set{where}, {' and '.join(winners)} beat{'s' if len(winners) == 1 else ''} both EKT "
            "and KT."
        )
    else:
        head = f"No candidate beats EKT and KT on the held-out set{where}."
    return head + "\n\n" + "\n".join(lines)


def _constants(f: Fit) -> str:
    if f.variant == "tdem":
        return f"c1 = {_g(f.constants[0])}"
    return f"c1 = gammadot t_c = {_g(f.constants[0])}, c2 = {_g(f.constants[1])}"


# ------------------------------------------------------------------ the page
def _rel(model: float | None, dem: float) -> str:
    return "runaway" if model is None else f"{100 * (model - dem) / dem:+.1f}%"


def _k(k: float) -> str:
    m, x = f"{k:.0e}".split("e")
    return f"{m}e{int(x)}"


def _g(x: float) -> str:
    return f"{x:.4g}"


def conclusion(
    fits: Sequence[Fit], scores: dict[tuple[str, str], Score], rmses: dict[str, tuple[float, int, int]]
) -> str:
    """The page's closing sentence(s), from the pairwise held-out scores against KT and EKT."""
    lines = []
    winners = []
    for f in fits:
        name = NAMES[f.variant]
        parts = []
        for b in ("KT", "EKT"):
            s = scores[(name, b)]
            parts.append(
                f"{'beats' if beats(s) else 'does not beat'} {b} (closer at {s.wins}, worse at {s.losses}, "
                f"not told apart at {s.ties})"
            )
        if all(beats(scores[(name, b)]) for b in ("KT", "EKT")):
            winners.append(name)
        r, n, run = rmses[name]
        lines.append(
            f"- {name} {' and '.join(parts)}; held-out RMS {100 * r:.1f}% over {n} steady point(s), {run} runaway(s)."
        )
    if winners:
        head = (
            f"On the held-out set, {' and '.join(winners)} beat{'s' if len(winners) == 1 else ''} both KT and "
            f"EKT by the 2-sigma rule."
        )
    else:
        head = "No calibrated candidate beats both KT and EKT on the held-out set by the 2-sigma rule."
    return head + "\n\n" + "\n".join(lines)


def cooling_reading(f: Fit) -> str:
    """Whether the fitted shear-time closure uses its cooling term (c2 > 0) or not."""
    c2 = f.constants[1]
    if c2 > 0.0:
        return (
            f"The fit gives c2 = {_g(c2)} > 0: the closure cools below KT where the cutoff term is small "
            f"(the dissipation {_g(1 + c2 * 0.51)} times KT's at e = 0.7 before K)."
        )
    if c2 == 0.0:
        return "The fit gives c2 = 0: the factor is unused, and the closure is MKT with a fixed gammadot t_c."
    return (
        f"The fit gives c2 = {_g(c2)} < 0: the training set turns the factor into extra heating (the dense points, "
        "which need heating, outweigh the dilute e = 0.7 points colder than KT), so this closure does not reach "
        "the DEM where it is colder than KT either."
    )


def fit_quality_reading(fits: Sequence[Fit]) -> str:
    """chi^2 per degree of freedom of each fit: about 1 for a closure that describes the training set within
    the DEM's errors."""
    parts = []
    for f in fits:
        dof = max(f.n - len(f.constants), 1)
        parts.append(f"{NAMES[f.variant]} {_g(f.chi2 / dof)}")
    best = min(f.chi2 / max(f.n - len(f.constants), 1) for f in fits) if fits else math.nan
    verdict = (
        "neither describes the training set within the DEM's errors: the constants are the best compromise, "
        "not a fit within error bars, and the points with the smallest error bars weigh most"
        if best > 4.0
        else "both describe the training set about within the DEM's errors"
    )
    return f"chi^2 per degree of freedom: {', '.join(parts)} (about 1 for a fit within the errors): {verdict}."


def colder_than_kt(points: Sequence[Point]) -> int:
    """How many points have a DEM colder than KT beyond 2 sigma (no K <= 1 reaches them)."""
    n = 0
    for p in points:
        kt = simple_shear(p.phi, p.e, "kt").T_star
        if kt is not None and p.sigma is not None and p.T < kt - SEPARATION_SIGMAS * p.sigma:
            n += 1
    return n


def render_page(
    points: Sequence[Point],
    data_name: str,
    command: str,
    today: dt.date,
    fit_fn: Callable[[Variant, Sequence[Point]], Fit] = fit,
    plane_boxes: Sequence[Any] | None = None,
    run: PlaneRunner | None = None,
) -> str:
    """The page; plane_boxes (PlaneBox or plane_shear_store.BoxCores; None: no plane-shear store given) are
    judged through granularFoam at the fit's constants (plane_scores)."""
    train, held = split(points)
    fits = [fit_fn(v, train) for v in VARIANTS]
    plane = None if plane_boxes is None else plane_scores(plane_boxes, fits, run=run)
    names = list(BASELINES) + [NAMES[f.variant] for f in fits]
    held_m = [(p, models_at(p, fits)) for p in held]
    train_m = [(p, models_at(p, fits)) for p in train]
    scores = {(NAMES[f.variant], b): score(held_m, NAMES[f.variant], b) for f in fits for b in BASELINES}
    rmses = {n: rms(held_m, n) for n in names}
    rmses_train = {n: rms(train_m, n) for n in names}
    held_k = sorted({p.kstar for p in held})
    out = [
        "# Calibrated contact closures: fitted on k* = 1e5, judged on the other k*",
        "",
        f"Rendered on {today.isoformat()} from `{data_name}` by `{command}`; do not edit by hand. "
        + (
            "The plane-shear cores through granularFoam (the issue's other held-out set) are not judged on this "
            'page: no plane-shear store was given (`--plane`); the section "Held out on both sets" says so.'
            if plane is None
            else f"The plane-shear cores of {len(plane)} DEM box(es) through granularFoam are judged in the "
            'section "Held out on both sets".'
        ),
        "",
        f"- Training set: the {len(train)} run(s) at k* = {_k(TRAINING_KSTAR)} "
        f"({len(_usable(train))} with a judged error, used in the fit).",
        f"- Held-out set: the {len(held)} run(s) at k* = {', '.join(_k(k) for k in held_k)}; never used in the fit.",
        "",
        'Both variants are named "calibrated": their constants come from the DEM, not from the particles.',
        "",
        "## The two closures and why",
        "",
        "Both keep MKT's form, Gamma = Gamma_KT K with K = exp(-2 t_c/t_E) (docs/model.md section 3); they differ "
        "in what sets the cutoff t_c (`pydriver/theory/calibrated.py`).",
        "",
        f"1. **{NAMES['tdem']}**: t_c = c1 t_DEM, one constant. The mean contact lasts longer than the binary "
        "one (t'/t_DEM > 1 in every run), so the cutoff that separates enduring contacts from collisions may be "
        "a multiple of t_DEM rather than t_DEM itself; c1 = 1 is the paper's MKT, c1 = 0 is KT. It keeps MKT's "
        "stiffness dependence (t_c ~ k*^-1/2) and, like MKT, it can only heat (K <= 1): where the DEM is colder "
        f"than KT (held-out: {colder_than_kt(held)} point(s) beyond 2 sigma, training: {colder_than_kt(train)}), "
        "no constant can reach it.",
        f"2. **{NAMES['shear']}**: gammadot t_c = c1, and Gamma multiplied by (1 + c2 (1 - e^2)), two constants. "
        "The DEM's T* barely moves with k* while t_DEM does, so the cutoff that matters in the rigid limit is set "
        "by the flow, not by the contact: correlated recollisions inside a short-lived cluster, whose lifetime "
        "scales with the shear time 1/gammadot. The factor (1 + c2 (1 - e^2)) is the first non-Newtonian "
        "correction of steady uniform shear, whose reduced shear rate is fixed by e with a*^2 ~ (1 - e^2): "
        "shear-thinning lowers the heating relative to the dissipation, so it can cool below KT where the DEM "
        "is colder. c2 = 0 is MKT with gammadot t_c = c1; c1 = c2 = 0 is KT.",
        "",
        "## The fit (training set only)",
        "",
        "Weighted least squares on (T*_model - T*_DEM)/sigma, sigma the DEM's judged error (`readings.judged_error`; "
        "the same as relative error over relative sigma), scipy.optimize.least_squares from several starts. A "
        "thermal runaway is charged as a temperature continued past the runaway peak.",
        "",
        "| closure | constants | chi^2 / points |",
        "|---|---|---|",
    ]
    for f in fits:
        cs = (
            f"c1 = {_g(f.constants[0])}"
            if f.variant == "tdem"
            else f"c1 = gammadot t_c = {_g(f.constants[0])}, c2 = {_g(f.constants[1])}"
        )
        out.append(f"| {NAMES[f.variant]} | {cs} | {_g(f.chi2)} / {f.n} |")
    out += [
        "",
        fit_quality_reading(fits),
        "",
        "## Held-out scores",
        "",
        "Pairwise, each calibrated closure against each baseline by `readings.closer` (the 2-sigma rule: closer only "
        "where the DEM lies more than 2 sigma from the two models' midpoint on its side; a runaway where the DEM is "
        "steady is the further one):",
        "",
        "| calibrated closure | against | closer | not told apart | worse | undecided |",
        "|---|---|---|---|---|---|",
    ]
    for f in fits:
        for b in BASELINES:
            s = scores[(NAMES[f.variant], b)]
            out.append(f"| {NAMES[f.variant]} | {b} | {s.wins} | {s.ties} | {s.losses} | {s.undecided} |")
    out += [
        "",
        "Each model among all five at each held-out point: closest (closer than every other), not told apart (no "
        "model closer, not closer than all), worse (some model closer); and the RMS relative error of T* over the "
        "points where the model has a steady state (runaways counted apart):",
        "",
        "| model | closest | not told apart | worse | undecided | held-out RMS | steady points | runaways | "
        "training RMS |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for n in names:
        st = [standing(p, m, n) for p, m in held_m]
        r, k, runaways = rmses[n]
        out.append(
            f"| {n} | {st.count('closest')} | {st.count('not told apart')} | {st.count('worse')} | "
            f"{st.count('undecided')} | {100 * r:.1f}% | {k} | {runaways} | {100 * rmses_train[n][0]:.1f}% |"
        )
    shear_fit = [f for f in fits if f.variant == "shear"]
    out += ["", "## What this says", "", conclusion(fits, scores, rmses), ""]
    out += [cooling_reading(shear_fit[0]), ""] if shear_fit else []
    out += [
        "## The held-out points",
        "",
        '(model - DEM)/DEM for each model; "+-" the DEM\'s judged error (absolute); the verdict columns give the '
        "calibrated closure against KT / MKT / EKT.",
        "",
    ]
    head = ["k*", "e", "phi", "DEM T*", "+-"] + names + [f"{NAMES[f.variant]} vs KT / MKT / EKT" for f in fits]
    out += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for p, m in held_m:
        cells = [_k(p.kstar), f"{p.e:g}", f"{p.phi:g}", _g(p.T), "-" if p.sigma is None else f"{p.sigma:.2g}"]
        cells += [_rel(m[n], p.T) for n in names]
        cells += [" / ".join(pairwise(p, m, NAMES[f.variant], b) for b in BASELINES) for f in fits]
        out.append("| " + " | ".join(cells) + " |")
    out += [
        "",
        held_out_section(
            points,
            [],
            fits=fits,
            scores=plane or [],
            simple_table=False,
            heading="## Held out on both sets: simple shear and the plane-shear cores",
        ).rstrip("\n"),
        "",
        "## In granularFoam",
        "",
        granularfoam_reading(fits),
    ]
    out += ["", "## The training points", "", "(model - DEM)/DEM at the fitted constants.", ""]
    head = ["e", "phi", "DEM T*", "+-"] + names
    out += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for p, m in train_m:
        cells = [f"{p.e:g}", f"{p.phi:g}", _g(p.T), "-" if p.sigma is None else f"{p.sigma:.2g}"]
        out.append("| " + " | ".join(cells + [_rel(m[n], p.T) for n in names]) + " |")
    return "\n".join(out) + "\n"


def granularfoam_reading(fits: Sequence[Fit]) -> str:
    """The models' names in pydriver and granularFoam, and whether the case writer's constants
    (calibrated.FITTED) are this fit's."""
    lines = []
    for f in fits:
        stored = calibrated.FITTED[f.variant]
        same = len(stored) == len(f.constants) and all(
            math.isclose(a, b, rel_tol=FITTED_RTOL) for a, b in zip(stored, f.constants, strict=True)
        )
        entries = ", ".join(f"{k} {_g(v)}" for k, v in calibrated.foam_entries(f.variant, f.constants).items())
        lines.append(
            f"- {NAMES[f.variant]}: `pydriver run SCENE --model {calibrated.MODEL_NAMES[f.variant]}`; "
            "granularProperties "
            + (
                "`model MKT; KForm calibratedTDEM;` with kn from k*"
                if f.variant == "tdem"
                else "`model MKTcalibratedShearTime; KForm exponential;`"
            )
            + f" and {entries}. The case writer's constants (pydriver.theory.calibrated.FITTED) "
            + ("are this fit's." if same else f"differ from this fit's ({stored}): copy the fit's into FITTED.")
        )
    return "\n".join(lines)


#: calibrated.FITTED agrees with the fit to this relative tolerance (the optimiser's own, xtol 1e-12, is tighter)
FITTED_RTOL = 1e-6


def plane_boxes_from_store(store: str | os.PathLike[str]) -> list[Any]:
    """The plane-shear store's boxes with Psi fitted to each DEM wall slip (plane_shear_store.box_cores with
    no model solved: only the fit)."""
    from pydriver.report import plane_shear_store as pss

    return [pss.box_cores(row, profile, models=(), band=False) for row, profile in pss.stored_boxes(store)]


def render(
    data: str | os.PathLike[str],
    to: str | os.PathLike[str],
    today: dt.date | None = None,
    plane: str | os.PathLike[str] | None = None,
) -> str:
    command = f".venv/bin/python -m pydriver.report.calibrated_closures --data {data} --to {to}" + (
        f" --plane {plane}" if plane is not None else ""
    )
    boxes = None if plane is None else plane_boxes_from_store(plane)
    page = render_page(
        read_points(data), str(data), command, today or dt.datetime.now(dt.UTC).date(), plane_boxes=boxes
    )
    write_text_atomic(to, page)
    return page


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default="docs/data/dem-simple-shear.csv")
    parser.add_argument("--to", default="docs/calibrated-closures.md")
    parser.add_argument(
        "--plane", default=None, help="the plane-shear store (docs/data/dem-plane-shear.csv): judge its boxes' cores"
    )
    args = parser.parse_args(argv)
    render(args.data, args.to, plane=args.plane)
    print(f"wrote {args.to}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
