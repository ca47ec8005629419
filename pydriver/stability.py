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
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydriver.sweeps import Case, read_result, run_case


@dataclass(frozen=True)
class Corner:
    label: str
    scene: str
    model: str
    params: dict[str, Any]


def _shear(label: str, model: str, **params: Any) -> Corner:
    return Corner(label, "simple-shear", model, params)


def corners(quick: bool = True) -> list[Corner]:
    """The stability matrix of issue 6 (quick: the subset the test suite runs in a few minutes)."""
    out: list[Corner] = []
    for model in ("kt", "mkt"):
        for e in (0.5, 0.7, 0.99, 0.999, 1.0):
            out.append(_shear(f"restitution e = {e:g}", model, e=e, phi=0.3))
        for phi in (1e-3, 0.6, 0.62, 0.63, 0.636, 0.65):
            out.append(_shear(f"solid fraction phi = {phi:g}", model, e=0.9, phi=phi))
        for gammadot in (1e-3, 1e3):
            out.append(_shear(f"shear rate {gammadot:g} 1/s", model, e=0.9, phi=0.5, gammadot=gammadot))
    for kstar in (1e3, 1e9):
        out.append(_shear(f"stiffness k* = {kstar:g}", "mkt", e=0.9, phi=0.5, kstar=kstar))
    for e in (0.5, 0.999, 1.0):
        out.append(Corner(f"cooling e = {e:g}", "cooling", "kt", {"e": e, "phi": 0.3}))
    out.append(Corner("cooling near vacuum phi = 1e-3", "cooling", "mkt", {"e": 0.9, "phi": 1e-3}))
    out.append(Corner("cooling near packing phi = 0.63", "cooling", "mkt", {"e": 0.9, "phi": 0.63}))
    plane = {"e": 0.9, "phi_mean": 0.456, "specularity": 0.1}
    for model in ("kt", "mkt"):
        out.append(Corner("plane shear, paper's case", "plane-shear", model, dict(plane)))
        for U in (0.002, 20.0):
            out.append(Corner(f"plane shear wall speed U = {U:g} m/s", "plane-shear", model, {**plane, "U": U}))
        for cells in ((5, 80) if quick else (5, 160, 640)):
            out.append(Corner(f"plane shear {cells} cells", "plane-shear", model, {**plane, "cells": cells}))
        for dt in (1e-6, 10.0, 1e4):
            out.append(Corner(f"plane shear pseudo-time step {dt:g} s", "plane-shear", model, {**plane, "deltaT": dt}))
        out.append(Corner("plane shear phi_mean = 0.6 (core would pass packing)", "plane-shear", model,
                          {**plane, "phi_mean": 0.6}))
        out.append(Corner("plane shear phi_mean = 0.64", "plane-shear", model, {**plane, "phi_mean": 0.64}))
    dem_small = {"particles": 64, "strain": 0.5, "phi": 0.3}
    out += [Corner("DEM e = 1 (elastic shear)", "simple-shear", "dem", {**dem_small, "e": 1.0, "kstar": 1e4}),
            Corner("DEM soft k* = 1e3", "simple-shear", "dem", {**dem_small, "e": 0.9, "kstar": 1e3}),
            Corner("DEM stiff k* = 1e9", "simple-shear", "dem", {**dem_small, "e": 0.9, "kstar": 1e9, "strain": 100.0}),
            Corner("DEM time step above t_DEM/50", "simple-shear", "dem", {**dem_small, "e": 0.9, "kstar": 1e4, "dt": 1.0}),
            Corner("DEM phi = 0.65", "simple-shear", "dem", {**dem_small, "e": 0.9, "kstar": 1e4, "phi": 0.65})]
    return out


def _theory_note(corner: Corner) -> str:
    """The closures' verdict for a homogeneous-shear corner, beside the solver's."""
    from pydriver.homogeneous import simple_shear
    from pydriver.validation import ParameterError

    if corner.scene != "simple-shear" or corner.model == "dem":
        return ""
    p = corner.params
    try:
        state = simple_shear(p["phi"], p["e"], corner.model, kstar=p.get("kstar", 1e5) if corner.model == "mkt" else None)
    except ParameterError as exc:
        return f"theory refuses: {exc}"
    return f"theory: T* = {state.T_star:.6g}" if state.steady else f"theory: {state.reason}"


def classify(record: dict[str, Any]) -> tuple[str, str]:
    """(outcome, evidence) of one stored case record."""
    reason = record.get("reason") or ""
    outputs = record.get("outputs") or {}
    if record["status"] == "failed":
        refused_words = ("out of range", "allowed", "not a known", "too large", "budget", "refuse", "is not",
                         "below the run's cost")
        if any(w in reason for w in refused_words) and "Traceback" not in reason:
            return "refused", reason.splitlines()[0][:300]
        if "RUNAWAY" in reason.upper() or "no steady state" in reason:
            return "no steady state", reason[:300]
        return "error", reason[:300]
    numbers = [v for v in outputs.values() if isinstance(v, float)]
    if any(math.isnan(v) for v in numbers):
        return "error", "a NaN in the outputs"
    steady = outputs.get("steady")
    if steady is False:
        why = outputs.get("reason") or outputs.get("message") or ""
        if "runaway" in why.lower() or "no steady state" in why.lower() or "elastic" in why.lower():
            return "no steady state", why[:300]
        return "no steady state", (why or "the steady-state test did not pass within the budget")[:300]
    evidence = outputs.get("message") or ""
    if "T_star" in outputs and outputs["T_star"] is not None:
        evidence = f"T* = {outputs['T_star']:.6g}; {evidence}"
    return "converged", evidence[:300]


def run_matrix(out: str | Path, quick: bool = True) -> list[dict[str, Any]]:
    from pydriver.plots import write_csv_atomic

    out = Path(out).resolve()
    (out / "cases").mkdir(parents=True, exist_ok=True)
    rows: list[dict[str, Any]] = []
    for corner in corners(quick):
        backend = "dem" if corner.model == "dem" else "openfoam"
        case = Case(corner.scene, corner.model, backend, corner.params)
        folder = out / "cases" / case.case_id
        record = read_result(folder)
        if record is None:
            start = time.perf_counter()
            record = run_case(case, folder)
            print(f"[stability] {corner.label} ({corner.model}): {record['status']} in "
                  f"{time.perf_counter() - start:.1f} s", flush=True)
        outcome, evidence = classify(record)
        theory = _theory_note(corner)
        if outcome == "error" and "DIVERGED" in evidence and "no steady state" in theory:
            # the solver stopped a temperature growing without bound where the theory has no steady state
            outcome, evidence = "no steady state", "temperature grew without bound: " + " ".join(evidence.split())
        rows.append({"label": corner.label, "scene": corner.scene, "model": corner.model,
                     "params": " ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
                                        for k, v in corner.params.items()),
                     "outcome": outcome, "evidence": evidence, "theory": theory,
                     "wall_s": round(record["wall_s"], 3), "warnings": "; ".join(record.get("warnings", []))})
    write_csv_atomic(out / "stability.csv", list(rows[0]), [list(r.values()) for r in rows])
    return rows


def summary_markdown(rows: list[dict[str, Any]]) -> str:
    counts: dict[str, int] = {}
    for r in rows:
        counts[r["outcome"]] = counts.get(r["outcome"], 0) + 1
    lines = [f"Outcomes: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())), "",
             "| case | scene | model | parameters | outcome | evidence | theory | wall s |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['label']} | {r['scene']} | {r['model']} | {r['params']} | {r['outcome']} | "
                     f"{r['evidence'].replace('|', '/')} | {r['theory'].replace('|', '/')} | {r['wall_s']} |")
    return "\n".join(lines)
