"""`pydriver stability [--quick] [--out DIR]`: the solver and the DEM over the corners of parameter space.

Every case gets exactly one outcome, with its evidence:
  converged          a steady state (simple and plane shear) or a finished history (cooling), with the final
                     residual or message and the run time;
  no steady state    the MKT thermal runaway or elastic heating (e = 1), with the theory's threshold beside it;
  refused            the input is outside the model's range or the run's budget, with the reason;
  error              anything else: a NaN, a crash, an unexplained failure. The matrix's job is to have none.
Cases run through the resumable sweep machinery (one folder each under DIR/cases), so the matrix resumes.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, cast

from pydriver.report.stability_table import summary_markdown
from pydriver.study.sweeps import Case, read_result, run_case_here
from pydriver.theory.validation import ParameterError


@dataclass(frozen=True)
class Corner:
    label: str
    scene: str
    model: str
    params: dict[str, Any]


def _shear(label: str, model: str, **params: Any) -> Corner:
    return Corner(label, "simple-shear", model, params)


LEVELS = ("smoke", "quick", "full")


def corners(level: str = "quick") -> list[Corner]:
    """The stability matrix of issue 6: "full", "quick" (what the test suite runs in a few minutes) or
    "smoke" (a handful of one-cell corners, one per outcome, for the seconds-scale reproduction test)."""
    if level not in LEVELS:
        raise ParameterError("stability level", level, "one of " + ", ".join(LEVELS))
    if level == "smoke":
        return [
            _shear("restitution e = 0.5", "kt", e=0.5, phi=0.3),
            _shear("restitution e = 1", "kt", e=1.0, phi=0.3),
            _shear("stiffness k* = 1000", "mkt", e=0.9, phi=0.5, kstar=1e3),
            _shear("solid fraction phi = 0.65", "kt", e=0.9, phi=0.65),
        ]
    quick = level == "quick"
    out: list[Corner] = []
    for model in ("kt", "mkt"):
        for e in (0.5, 0.7, 0.99, 0.999, 1.0):
            out.append(_shear(f"restitution e = {e:g}", model, e=e, phi=0.3))
        for phi in (1e-3, 0.6, 0.62, 0.63, 0.636, 0.65):
            out.append(_shear(f"solid fraction phi = {phi:g}", model, e=0.9, phi=phi))
        for gammadot in (1e-6, 1e-3, 1e3, 1e6):
            out.append(_shear(f"shear rate {gammadot:g} 1/s", model, e=0.9, phi=0.5, gammadot=gammadot))
    for kstar in (1e3, 1e4, 1e7, 1e9):
        out.append(_shear(f"stiffness k* = {kstar:g}", "mkt", e=0.9, phi=0.5, kstar=kstar))
    for e in (0.5, 0.999, 1.0):
        out.append(Corner(f"cooling e = {e:g}", "cooling", "kt", {"e": e, "phi": 0.3}))
    out.append(Corner("cooling near vacuum phi = 1e-3", "cooling", "mkt", {"e": 0.9, "phi": 1e-3}))
    out.append(Corner("cooling near packing phi = 0.63", "cooling", "mkt", {"e": 0.9, "phi": 0.63}))
    out.append(Corner("cooling in 2 time steps (far too large)", "cooling", "kt", {"e": 0.7, "phi": 0.3, "steps": 2}))
    plane = {"e": 0.9, "phi_mean": 0.456, "specularity": 0.1}
    for model in ("kt", "mkt"):
        out.append(Corner("plane shear, paper's case", "plane-shear", model, dict(plane)))
        for U in (0.002, 20.0):
            out.append(Corner(f"plane shear wall speed U = {U:g} m/s", "plane-shear", model, {**plane, "U": U}))
        for cells in (5, 80) if quick else (5, 160, 640):
            out.append(Corner(f"plane shear {cells} cells", "plane-shear", model, {**plane, "cells": cells}))
        for dt in (1e-6, 10.0, 1000.0, 1e4):
            out.append(Corner(f"plane shear pseudo-time step {dt:g} s", "plane-shear", model, {**plane, "deltaT": dt}))
        out.append(
            Corner(
                "plane shear phi_mean = 0.6 (core would pass packing)", "plane-shear", model, {**plane, "phi_mean": 0.6}
            )
        )
        out.append(Corner("plane shear phi_mean = 0.64", "plane-shear", model, {**plane, "phi_mean": 0.64}))
        out.append(Corner("plane shear elastic e = 1", "plane-shear", model, {**plane, "e": 1.0}))
    out.append(Corner("plane shear soft k* = 1e3", "plane-shear", "mkt", {**plane, "kstar": 1e3}))
    # the DEM's default budget (1e11) admits the paper's runs; these corners keep the old 5e9 to test the refusal
    dem_small = {"particles": 64, "strain": 0.5, "phi": 0.3, "max_particle_steps": 5e9}
    out += [
        Corner("DEM e = 1 (elastic shear)", "simple-shear", "dem", {**dem_small, "e": 1.0, "kstar": 1e4}),
        Corner("DEM e = 0.5", "simple-shear", "dem", {**dem_small, "e": 0.5, "kstar": 1e4, "strain": 5.0}),
        Corner("DEM near vacuum phi = 1e-3", "simple-shear", "dem", {**dem_small, "e": 0.9, "kstar": 1e4, "phi": 1e-3}),
        Corner(
            "DEM dense phi = 0.6, 64 particles",
            "simple-shear",
            "dem",
            {**dem_small, "e": 0.9, "kstar": 1e4, "phi": 0.6},
        ),
        Corner(
            "DEM dense phi = 0.6, 500 particles",
            "simple-shear",
            "dem",
            {**dem_small, "e": 0.9, "kstar": 1e4, "phi": 0.6, "particles": 500, "strain": 1.0},
        ),
        Corner("DEM soft k* = 1e3", "simple-shear", "dem", {**dem_small, "e": 0.9, "kstar": 1e3}),
        Corner("DEM stiff k* = 1e9", "simple-shear", "dem", {**dem_small, "e": 0.9, "kstar": 1e9, "strain": 100.0}),
        Corner("DEM time step above t_DEM/50", "simple-shear", "dem", {**dem_small, "e": 0.9, "kstar": 1e4, "dt": 1.0}),
        Corner("DEM time step tiny (1e-9 s)", "simple-shear", "dem", {**dem_small, "e": 0.9, "kstar": 1e4, "dt": 1e-9}),
        Corner("DEM phi = 0.65", "simple-shear", "dem", {**dem_small, "e": 0.9, "kstar": 1e4, "phi": 0.65}),
    ]
    return out


@dataclass(frozen=True)
class TheoryNote:
    """The independent answer beside the solver's: its text (the matrix's `theory` column), and whether the
    theory has a steady state there (None: it gives no verdict, as when it refuses or solve_bvp fails)."""

    text: str
    steady: bool | None = None


_BVP_CACHE: dict[tuple, TheoryNote] = {}


def _theory_note(corner: Corner) -> TheoryNote:
    """The independent answer beside the solver's: the closures (homogeneous scenes) or solve_bvp (plane shear)."""

    try:
        if corner.model == "dem":
            return _dem_note(corner)
        if corner.scene == "simple-shear":
            return _shear_note(corner)
        if corner.scene == "cooling":
            return _cooling_note(corner)
        return _bvp_note(corner)
    except ParameterError as exc:
        return TheoryNote(f"theory refuses: {exc}")


def _continuum(corner: Corner) -> Literal["kt", "mkt", "ekt"]:
    """The corner's model as the closures name it (theory_note sends the DEM's corners elsewhere)."""
    if corner.model not in ("kt", "mkt", "ekt"):
        raise ValueError(f"{corner.label}: model {corner.model!r} is not a continuum model")
    return cast(Literal["kt", "mkt", "ekt"], corner.model)


def _shear_note(corner: Corner) -> TheoryNote:
    from pydriver.theory.homogeneous import minimum_kstar, simple_shear

    p = corner.params
    kstar = p.get("kstar", 1e5) if corner.model == "mkt" else None
    state = simple_shear(p["phi"], p["e"], _continuum(corner), kstar=kstar)
    if state.steady:
        return TheoryNote(f"theory: T* = {state.T_star:.6g}", True)
    note = f"theory: {state.reason}"
    if corner.model == "mkt" and p["e"] < 1.0:
        note += f"; threshold: steady only for k* >= {minimum_kstar(p['phi'], p['e']):.4g} (here {kstar:g})"
    return TheoryNote(note, False)


def _cooling_note(corner: Corner) -> TheoryNote:
    from pydriver.foam import scenes
    from pydriver.theory import closures, homogeneous

    q: dict[str, Any] = scenes.resolve("cooling", corner.model, dict(corner.params))
    mat = closures.Granular(d=q["d"], rho=q["rho"], e=q["e"])
    hist = homogeneous.cooling(q["phi"], mat, q["T0"], q["end_time"], _continuum(corner), t_c=q.get("t_c", 0.0))
    return TheoryNote(f"theory (scipy ODE): T_end = {hist.T[-1]:.6g}", True)  # a cooling has no runaway


def _bvp_note(corner: Corner) -> TheoryNote:
    """solve_bvp's steady profile for the same physics (mesh and pseudo-time step do not enter), cached."""
    from pydriver.foam import scenes
    from pydriver.theory import closures
    from pydriver.theory.plane_shear_bvp import PlaneShearCase, solve

    q: dict[str, Any] = scenes.resolve("plane-shear", corner.model, dict(corner.params))
    if q["e"] >= 1.0 and q["e_wall"] >= 1.0:
        return TheoryNote(
            "theory: no dissipation anywhere (e = e_wall = 1): the shear heats without bound, no steady state", False
        )
    key = (corner.model, q["e"], q["e_wall"], q["phi_mean"], q["specularity"], q["U"], q["H"], q["t_c"])
    if key not in _BVP_CACHE:
        mat = closures.Granular(d=q["d"], rho=q["rho"], e=q["e"])
        sol = solve(
            PlaneShearCase(
                mat=mat,
                model=_continuum(corner),
                t_c=q["t_c"],
                H=q["H"],
                U=q["U"],
                phi_mean=q["phi_mean"],
                specularity=q["specularity"],
                e_wall=q["e_wall"],
            ),
            time_limit=20.0,
        )
        _BVP_CACHE[key] = (
            TheoryNote(f"solve_bvp: T_core = {sol.T_core:.6g}, phi_core = {sol.phi_core:.4f}", True)
            if sol.converged
            else TheoryNote(f"solve_bvp: {sol.status} within 20 s ({sol.message[:120]})")
        )
    return _BVP_CACHE[key]


def _dem_note(corner: Corner) -> TheoryNote:
    """KT beside a DEM corner, for reference only: the DEM is judged by its own steady test."""
    p = corner.params
    if p["e"] >= 1.0:
        return TheoryNote("theory: elastic particles (e = 1) do not dissipate: no steady state", False)
    from pydriver.theory.homogeneous import simple_shear

    state = simple_shear(p["phi"], p["e"], "kt")
    return TheoryNote(f"KT for reference: T* = {state.T_star:.4g}" if state.steady else "")


_REFUSALS = ("is out of range", "is too large", "is below the run's cost")


def classify(record: dict[str, Any]) -> tuple[str, str]:
    """(outcome, evidence) of one stored case record; "refused" only for a check that names its reason."""
    reason = " ".join((record.get("reason") or "").split())
    outputs = record.get("outputs") or {}
    if record["status"] == "failed":
        kind = reason.split(":", 1)[0]
        if kind == "ParameterError" or (kind == "ValueError" and any(r in reason for r in _REFUSALS)):
            return "refused", reason[:300]
        if kind == "FoamRunError":
            if "wall-time budget" in reason:
                return "refused", reason[:300]
            if "is out of range" in reason:  # the solver's own FatalIOError on an entry
                return "refused", reason[:300]
            if "THERMAL RUNAWAY" in reason:
                return "no steady state", reason[:300]
        return "error", reason[:300]
    primary = ("T_star", "p_star", "tau_star", "T_core", "phi_core", "T_end", "Theta")
    # a DEM result holds a non-finite number as null (strict JSON; the solver's null means "none": a runaway)
    dem = record.get("backend") == "dem"
    bad = [
        k
        for k in primary
        if k in outputs
        and ((dem and outputs[k] is None) or (isinstance(outputs[k], float) and not math.isfinite(outputs[k])))
    ]
    if bad:
        return "error", f"non-finite {', '.join(bad)} in the outputs"
    if outputs.get("steady") is False and "settled at residual" in str(outputs.get("message")):
        # a limit cycle within 1000x the tolerance around a state that no longer drifts: its residual is said
        return "converged", (
            f"T_core = {outputs.get('T_core', float('nan')):.6g}; phi_core = "
            f"{outputs.get('phi_core', float('nan')):.6g}; " + str(outputs["message"])
        )[:300]
    if outputs.get("steady") is False:
        why = outputs.get("reason") or outputs.get("message") or ""
        if not why and record.get("backend") == "dem":
            strain = record.get("params", {}).get("strain")
            why = f"the DEM's steady-state test on T*(t) did not pass within the run's strain {strain}" + (
                f"; T* = {outputs['T_star']:.4g} at the end" if isinstance(outputs.get("T_star"), float) else ""
            )
        return "no steady state", (why or "the steady-state test did not pass within the run")[:300]
    parts = []
    for key, name in (("T_star", "T*"), ("T_core", "T_core"), ("phi_core", "phi_core"), ("T_end", "T_end")):
        if isinstance(outputs.get(key), (int, float)):
            parts.append(f"{name} = {outputs[key]:.6g}")
    if outputs.get("rejected_steps"):
        parts.append(f"{outputs['rejected_steps']} pseudo-time steps taken back and retried smaller")
    if outputs.get("bounded_steps"):
        parts.append(f"BOUNDS ACTED in {outputs['bounded_steps']} accepted steps")
    if outputs.get("message"):
        parts.append(str(outputs["message"]))
    if "t_dem_measured" in outputs and not (
        isinstance(outputs["t_dem_measured"], float) and math.isfinite(outputs["t_dem_measured"])
    ):
        parts.append("no contact ended in the averaging window: contact time not measured")
    return "converged", "; ".join(parts)[:300]


def reconcile(outcome: str, evidence: str, theory: TheoryNote) -> tuple[str, str]:
    """The solver's outcome read beside the theory's. A run stopped for a temperature growing without bound
    is "no steady state" only where the theory has none too; where the theory has a steady state, the
    runaway is the solver's fault: an error, with both answers named."""
    if outcome == "error" and any(w in evidence for w in ("DIVERGED", "NO CONVERGENCE")) and theory.steady is False:
        return "no steady state", "temperature grew without bound: " + evidence
    if outcome == "no steady state" and "THERMAL RUNAWAY" in evidence and theory.steady is True:
        return "error", (
            f"the solver reported a thermal runaway where the theory has a steady state ({theory.text}): " + evidence
        )[:300]
    return outcome, evidence


def _agreement(row: dict[str, Any], record: dict[str, Any]) -> str:
    """The solver's number against the theory's, as a relative difference (empty where there is none)."""
    import re

    outputs = record.get("outputs") or {}
    for key in ("T_star", "T_core", "T_end"):
        m = re.search(rf"{key.replace('_star', '[*]')} = ([0-9.eE+-]+)", row["theory"])
        if m and isinstance(outputs.get(key), (int, float)):
            ref = float(m.group(1))
            return f"{abs(outputs[key] - ref) / abs(ref):.2g}"
    return ""


def run_matrix(out: str | Path, level: str = "quick") -> list[dict[str, Any]]:
    """Run (or find complete) every corner of `level` under out/cases; write out/stability.csv and .md."""
    from pydriver.atomic import write_csv_atomic, write_text_atomic

    out = Path(out).resolve()
    (out / "cases").mkdir(parents=True, exist_ok=True)
    rows: list[dict[str, Any]] = []
    for corner in corners(level):
        backend = "dem" if corner.model == "dem" else "openfoam"
        case = Case(corner.scene, corner.model, backend, corner.params)
        folder = out / "cases" / case.case_id
        record = read_result(folder)
        if record is None:
            start = time.perf_counter()
            record = run_case_here(case, folder)
            print(
                f"[stability] {corner.label} ({corner.model}): {record['status']} in "
                f"{time.perf_counter() - start:.1f} s",
                file=sys.stderr,
                flush=True,
            )  # stdout: the table or JSON
        outcome, evidence = classify(record)
        evidence = evidence.replace(f"{case.case_id}.partial", case.case_id)  # logs live in the final folder
        theory = _theory_note(corner)
        outcome, evidence = reconcile(outcome, evidence, theory)
        row = {
            "label": corner.label,
            "scene": corner.scene,
            "model": corner.model,
            "params": " ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in corner.params.items()),
            "outcome": outcome,
            "evidence": evidence,
            "theory": theory.text,
        }
        row["difference_to_theory"] = _agreement(row, record) if outcome == "converged" else ""
        row.update(wall_s=round(record["wall_s"], 3), warnings="; ".join(record.get("warnings", [])))
        rows.append(row)
    write_csv_atomic(out / "stability.csv", list(rows[0]), [list(r.values()) for r in rows])
    write_text_atomic(out / "stability.md", "# Stability matrix\n\n" + summary_markdown(rows) + "\n")
    return rows
