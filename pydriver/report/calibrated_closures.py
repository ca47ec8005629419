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
import csv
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
from pydriver.report.readings import SEPARATION_SIGMAS, closer, judged_error
from pydriver.theory import calibrated
from pydriver.theory.calibrated import NAMES, VARIANTS, Variant
from pydriver.theory.homogeneous import simple_shear

TRAINING_KSTAR = 1e5  # the declared training set: the k* = 1e5 simple-shear runs
GRID_PARTICLES = 2000  # the k* map's runs (N = 2000, strain >= 100)
GRID_MIN_STRAIN = 100.0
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


def _num(text: str | None) -> float | None:
    return None if text is None or text == "" else float(text)


def read_points(path: str | os.PathLike[str]) -> list[Point]:
    """The store's runs of the map's size (N = 2000, strain >= 100), one per (k*, e, phi): the longest run,
    then the latest."""
    best: dict[tuple[float, float, float], dict[str, str]] = {}
    with Path(path).open(newline="") as handle:
        for row in csv.DictReader(handle):
            strain = _num(row.get("strain")) or 0.0
            if int(row["particles"]) != GRID_PARTICLES or strain < GRID_MIN_STRAIN or not row.get("T_star"):
                continue
            key = (float(row["kstar"]), float(row["e"]), float(row["phi"]))
            old = best.get(key)
            if old is None or (strain, row.get("date") or "") > (float(old["strain"]), old.get("date") or ""):
                best[key] = row
    points = []
    for (kstar, e, phi), row in sorted(best.items()):
        T = float(row["T_star"])
        err = _num(row.get("T_star_err"))
        steady = row.get("steady") == "true"
        rel = judged_error(None if err is None else err / T, steady, _num(row.get("trend_rel")))
        points.append(Point(kstar, e, phi, T, None if rel is None else rel * T, steady))
    return points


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
) -> str:
    train, held = split(points)
    fits = [fit_fn(v, train) for v in VARIANTS]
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
        f"Rendered on {today.isoformat()} from `{data_name}` by `{command}`; do not edit by hand. Homogeneous simple "
        "shear only: the plane-shear cores through granularFoam (the issue's other held-out set, which needs the "
        "closures as a selectable granularFoam model) are not judged here.",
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
        r, k, run = rmses[n]
        out.append(
            f"| {n} | {st.count('closest')} | {st.count('not told apart')} | {st.count('worse')} | "
            f"{st.count('undecided')} | {100 * r:.1f}% | {k} | {run} | {100 * rmses_train[n][0]:.1f}% |"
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
    out += ["", "## The training points", "", "(model - DEM)/DEM at the fitted constants.", ""]
    head = ["e", "phi", "DEM T*", "+-"] + names
    out += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for p, m in train_m:
        cells = [f"{p.e:g}", f"{p.phi:g}", _g(p.T), "-" if p.sigma is None else f"{p.sigma:.2g}"]
        out.append("| " + " | ".join(cells + [_rel(m[n], p.T) for n in names]) + " |")
    return "\n".join(out) + "\n"


def render(data: str | os.PathLike[str], to: str | os.PathLike[str], today: dt.date | None = None) -> str:
    command = f".venv/bin/python -m pydriver.report.calibrated_closures --data {data} --to {to}"
    page = render_page(read_points(data), str(data), command, today or dt.datetime.now(dt.UTC).date())
    write_text_atomic(to, page)
    return page


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default="docs/data/dem-simple-shear.csv")
    parser.add_argument("--to", default="docs/calibrated-closures.md")
    args = parser.parse_args(argv)
    render(args.data, args.to)
    print(f"wrote {args.to}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
