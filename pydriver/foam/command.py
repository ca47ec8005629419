"""`pydriver run {simple-shear,plane-shear,cooling} --model {kt,mkt,ekt} [--set KEY=VALUE ...] [--case DIR] [--json]`
`pydriver run --existing --case DIR [--set FILE:ENTRY/SUB=VALUE ...]`: run a case folder as it is (edited by
hand), after changing the named entries of its dictionaries with PyFoam (pydriver.foam.dictionaries).

Writes the scene's case (pydriver.foam.case_writer), runs it (pydriver.foam.run), reads it back with meshio
(pydriver.foam.read) and prints a summary (or, with --json, one JSON object). Bad input: one line naming
the parameter, its value and the allowed range, exit code 2. A failed OpenFOAM run: exit code 1 with the
tail of its log.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import time
from pathlib import Path

import numpy as np

from pydriver.arguments import EXIT_NO_STEADY_STATE, OneLineParser, UsageError, add_set_option
from pydriver.foam import case_writer, dictionaries, scenes
from pydriver.foam import env as foam_env
from pydriver.foam import read as foam_read
from pydriver.foam import run as foam_run
from pydriver.foam.dictionaries import DictionaryError
from pydriver.theory import calibrated, material
from pydriver.theory.validation import PHI_MAX, PHI_NEAR_PACKING, ParameterError


def _default_case(scene: str, model: str) -> Path:
    stamp = time.strftime("%Y%m%d-%H%M%S")
    return foam_env.REPO / "runs" / f"{scene}-{model}-{stamp}-{int(time.time() * 1e3) % 1000:03d}"


def _parser() -> argparse.ArgumentParser:
    ap = OneLineParser(prog="pydriver run", description="Run a scene with the OpenFOAM solver granularFoam")
    ap.add_argument("scene", choices=scenes.SCENES, nargs="?", help="the scene (not with --existing)")
    ap.add_argument("--model", default="kt", choices=scenes.MODELS)
    add_set_option(
        ap,
        "a parameter (repeatable); keys per scene: "
        + "; ".join(f"{s}: {', '.join(sorted(scenes.keys(s)))}" for s in scenes.SCENES)
        + "; with --existing: FILE:ENTRY/SUB=VALUE, an entry of the case's dictionaries",
    )
    ap.add_argument("--case", default=None, help="case directory (default: runs/<scene>-<model>-<time>)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument(
        "--force",
        action="store_true",
        help="replace an existing OpenFOAM case folder (one with system/controlDict; nothing else is deleted)",
    )
    ap.add_argument(
        "--existing",
        action="store_true",
        help="run the case folder given by --case as it is (dictionaries edited by hand are kept)",
    )
    return ap


def run_existing(
    case: str | Path, show_progress: bool | None = None, sets: list[str] | list[dictionaries.Setting] | tuple = ()
) -> dict:
    """Change the entries `sets` (FILE:ENTRY/SUB=VALUE, pydriver.foam.dictionaries) of a case folder, then mesh,
    solve with the solver its controlDict names, and read it; the solver's own checks judge the rest.

    Every setting is checked before any file is written or any program runs. A run that fails (a value the
    solver refuses, a crash, a run that wrote no time after its start) puts the changed files back as they
    were, says so, and raises FoamRunError; so does a run that advanced no time (a program that is no solver,
    an endTime before the first write time)."""
    case = Path(case)
    check_case_path(case)
    settings = [s if isinstance(s, dictionaries.Setting) else dictionaries.parse_assignment(s) for s in sets]
    dictionaries.check(case, settings)
    solver = existing_solver(case, settings)
    processes = existing_processes(case, settings)
    start = _start_time(case, settings)
    before = dictionaries.snapshot(case, settings)
    dictionaries.apply(case, settings)
    began = time.time()
    try:
        res = foam_run.run_case(case, processes=processes, vtk=True, show_progress=show_progress, solver=solver)
        written = _written_times(case, start, began)
        if not written:
            raise foam_run.FoamRunError(solver, case / f"log.{solver}", "", _no_time_written(case, solver, start))
    except BaseException as exc:
        restored = dictionaries.restore(before)
        if restored and isinstance(exc, foam_run.FoamRunError):
            raise foam_run.FoamRunError(
                exc.program,
                exc.log,
                exc.tail,
                f"{exc.summary}; the changed "
                f"{'file was' if len(restored) == 1 else 'files were'} put back as "
                f"they were ({', '.join(restored)})",
                exc.status,
            ) from None
        raise
    t, _, fields = foam_read.read_cell_fields(case)
    out: dict = {
        "case": str(case),
        "application": solver,
        "processes": processes,
        "time": t,
        "steady": res.steady,
        "message": res.message,
        "wall_s": res.wall_s,
        "log": str(res.log),
    }
    out.update({s.address: s.text for s in settings})
    out.update(field_summary(fields))
    if "alpha_max" in out:
        out["phi_max"] = out["alpha_max"]
    if res.status is not None:  # granularFoam's facts (a stock solver's log is not read for them)
        out.update(status_facts(res.status))
    _warn_about(out)
    return out


def field_summary(fields: dict[str, np.ndarray]) -> dict[str, float]:
    """One min/mean/max per scalar field (|v| for vectors and tensors: `<name>_mag_*`). A field named `*.orig`
    (a tutorial's pristine copy, which setFields starts from) is no result and is left out."""
    out: dict[str, float] = {}
    for name, values in sorted(fields.items()):
        if name.endswith(".orig"):
            continue
        v = values if values.ndim == 1 else np.linalg.norm(values, axis=1)
        tag = name if values.ndim == 1 else f"{name}_mag"
        out.update({f"{tag}_min": float(np.min(v)), f"{tag}_mean": float(np.mean(v)), f"{tag}_max": float(np.max(v))})
    return out


# Characters OpenFOAM's fileName drops from a path (fileName::stripInvalid): blockMesh would mesh another folder
_INVALID_IN_FOAM_PATH = re.compile(r"[\s\"']")


def check_case_path(case: str | Path) -> None:
    """Refuse (one line) a case path OpenFOAM cannot use: a space, a tab or a quote anywhere in its absolute
    path (OpenFOAM's fileName strips them, so `/tmp/my case` would be read as `/tmp/mycase`)."""
    full = str(Path(case).absolute())
    bad = _INVALID_IN_FOAM_PATH.search(full)
    if bad:
        what = {" ": "a space", "\t": "a tab", '"': "a double quote", "'": "a quote"}.get(bad.group(0), "white space")
        raise ParameterError(
            "--case",
            str(case),
            f"a path without spaces or quotes: its absolute path {full!r} "
            f"holds {what}, which OpenFOAM's file names drop (blockMesh "
            f"would look for another folder); move or link the case",
        )


def _start_time(case: Path, settings) -> float:
    """The time the run starts from: controlDict's startFrom (latestTime, firstTime or startTime)."""

    def entry(name):
        given = next((s.text for s in settings if s.address == f"system/controlDict:{name}"), None)
        try:
            return given if given is not None else dictionaries.get(case, "system/controlDict", name)
        except DictionaryError:
            return None

    times = sorted(float(d.name) for d in case.iterdir() if d.is_dir() and _is_number(d.name))
    start_from = str(entry("startFrom") or "startTime").strip()
    if start_from == "latestTime" and times:
        return times[-1]
    if start_from == "firstTime" and times:
        return times[0]
    try:
        return float(entry("startTime"))
    except (TypeError, ValueError):
        return 0.0


def _written_times(case: Path, start: float, since: float) -> list[str]:
    """The time folders after `start` (serial or reconstructed) that this run wrote: a file in them is newer
    than `since` (an earlier run's folders do not count)."""
    out = []
    for d in case.iterdir():
        if d.is_dir() and _is_number(d.name) and float(d.name) > start:
            if any(f.is_file() and f.stat().st_mtime >= since - 1.0 for f in d.rglob("*")):
                out.append(d.name)
    return out


def _no_time_written(case: Path, solver: str, start: float) -> str:
    """Why a run that exited 0 left nothing but its start: the controlDict's endTime before its first write
    time, or a program that solved nothing."""

    def entry(name):
        try:
            return dictionaries.get(case, "system/controlDict", name)
        except DictionaryError:
            return None

    end, interval, control, dt = entry("endTime"), entry("writeInterval"), entry("writeControl"), entry("deltaT")
    try:
        first = float(interval) * (float(dt) if str(control) == "timeStep" else 1.0)
        if (
            str(control) in ("timeStep", "runTime", "adjustableRunTime", "adjusted", "adjustable")
            and float(end) < start + first
        ):
            return (
                f"wrote no time after the start {start:g}: endTime {float(end):g} is before the first write "
                f"time {start + first:g} (writeControl {control}, writeInterval {interval}): only the initial "
                f"fields are there; raise endTime or lower writeInterval"
            )
    except (TypeError, ValueError):
        pass
    return (
        f"advanced no time: no time folder after the start {start:g} was written (is '{solver}' an OpenFOAM "
        f"solver of this case?)"
    )


def existing_solver(case: str | Path, settings: list[dictionaries.Setting] | tuple = ()) -> str:
    """The solver a case folder names (controlDict's application, after `settings`), refused in one line when
    it is no OpenFOAM application: the project's (build/bin) or Debian's (/usr/bin, linked to libOpenFOAM)."""
    name = next(
        (s.text.strip('"') for s in settings if s.address == "system/controlDict:application"), None
    ) or dictionaries.application(case)
    try:
        path = foam_env.program(name)
    except foam_env.FoamNotBuilt:
        raise dictionaries.DictionaryError(
            "system/controlDict:application", name, f"no solver '{name}' in {foam_env.APPBIN} or /usr/bin"
        ) from None
    if not foam_env.is_openfoam_application(path):
        raise dictionaries.DictionaryError(
            "system/controlDict:application",
            name,
            f"{path} is no OpenFOAM application (not the project's, in "
            f"{foam_env.APPBIN}, nor one of Debian's OpenFOAM programs)",
        )
    return name


DECOMPOSE = "system/decomposeParDict:numberOfSubdomains"
MAX_SUBDOMAINS = 1024  # more processes than this are refused (decomposePar writes a folder for each)


def existing_processes(case: str | Path, settings: list[dictionaries.Setting] | tuple = ()) -> int:
    """How many processes a case folder asks for: its system/decomposeParDict's numberOfSubdomains (after
    `settings`; decomposePar, mpirun and reconstructPar then run it), 1 (serial) when it has none. Refused:
    a count below 1 or not whole, above MAX_SUBDOMAINS, or above the mesh's cells (each subdomain needs one)."""
    given = next((s.text for s in settings if s.address == DECOMPOSE), None)
    if given is None:
        if not (Path(case) / "system" / "decomposeParDict").is_file():
            return 1
        given = dictionaries.get(case, "system/decomposeParDict", "numberOfSubdomains")
    try:
        n = int(str(given).strip())
    except ValueError:
        n = 0
    if n < 1:
        raise dictionaries.DictionaryError(DECOMPOSE, given, "a whole number >= 1 (1: serial)")
    if n > MAX_SUBDOMAINS:
        raise dictionaries.DictionaryError(
            DECOMPOSE, given, f"at most {MAX_SUBDOMAINS} subdomains (decomposePar writes a processor folder for each)"
        )
    cells = foam_read.mesh_cells(case)
    if cells is not None and n > cells:
        raise dictionaries.DictionaryError(
            DECOMPOSE,
            given,
            f"at most the mesh's {cells} {'cell' if cells == 1 else 'cells'} (each subdomain needs one)",
        )
    return n


def run_scene(
    scene: str,
    model: str,
    params: dict,
    case: str | Path | None = None,
    show_progress: bool | None = None,
    force: bool = False,
) -> dict:
    """Resolve, write, run and read one scene; returns the summary dictionary (what --json prints).

    An existing, non-empty case folder is never overwritten unless force=True (then it is replaced)."""
    return run_parameters(scenes.resolve(scene, model, params), case, show_progress=show_progress, force=force)


def _clear_for_writing(case: Path, force: bool) -> None:
    """The case folder may be written: new, empty, or (with force) an OpenFOAM case, which is deleted first.
    force deletes nothing else: a file, or a folder without system/controlDict (a home folder given by
    mistake), is refused with the files left alone."""
    if not case.exists():
        return
    if not case.is_dir():
        raise ParameterError("case", str(case), "a folder (this is a file; --force never deletes one)")
    if not any(case.iterdir()):
        return
    if not force:
        raise ParameterError(
            "case", str(case), "a new or empty folder (it exists and holds files; --force replaces an OpenFOAM case)"
        )
    is_case = (case / "system" / "controlDict").is_file() or (case / "constant" / "granularProperties").is_file()
    if not is_case:  # granularProperties: the first file write_case writes, so a write cut short is a case too
        raise ParameterError(
            "case",
            str(case),
            "an OpenFOAM case folder (with system/controlDict) for --force to replace: this folder holds other "
            "files, and --force deletes no folder but a case",
        )
    import shutil

    shutil.rmtree(case)


def run_parameters(
    p: dict, case: str | Path | None = None, show_progress: bool | None = None, force: bool = False
) -> dict:
    """Write, run and read the case of case parameters `p` (pydriver.foam.scenes.resolve or case_parameters),
    as run_scene."""
    scene, model = str(p["scene"]), str(p["model"])
    case = Path(case) if case is not None else _default_case(scene, model)
    check_case_path(case)
    _clear_for_writing(case, force)
    initial, coarse = _coarse_start(p, case)
    case_writer.write_case(p, case, initial=initial)
    processes = int(p["processes"])
    try:
        res = foam_run.run_case(
            case,
            processes=processes,
            vtk=True,
            end_time=p["end_time"],
            show_progress=show_progress,
            time_limit=float(p.get("max_wall_s", 900.0)),
        )
    except foam_run.FoamRunError as exc:
        if scene == "simple-shear" and exc.end_reason == "runaway" and exc.status is not None:
            # the solver's FatalError message, "THERMAL RUNAWAY at time t: ...", from its status file
            detail = exc.status["message"].split("THERMAL RUNAWAY", 1)[-1]
            return {
                "scene": scene,
                "model": model,
                "steady": False,
                "reason": "thermal runaway " + " ".join(detail.split()),
                "T_star": None,
                "p_star": None,
                "tau_star": None,
                "mu": None,
                "K": None,
                "wall_s": None,
                "case": str(case),
                "log": str(case / "log.granularFoam"),
            }
        raise
    out: dict = {
        "scene": scene,
        "model": model,
        "case": str(case),
        "wall_s": res.wall_s,
        "total_s": res.total_s,
        "log": str(res.log),
    }
    fields = foam_read.read_fields(case)
    from pydriver.theory.closures import Granular, contact_correction, transport

    mat = Granular(d=p["d"], rho=p["rho"], e=p["e"], g0_form=p["g0_form"], mu_form=p["mu_form"])
    if scene == "simple-shear":
        T = float(fields.Theta[0])
        phi = float(fields.alpha[0])
        gd, d, rho = p["gammadot"], p["d"], p["rho"]
        tr = transport(phi, T, mat)
        K = (
            float(contact_correction(phi, T, d, p["t_c"], p["g0_form"], p["k_form"]))
            if model == "mkt" or model in calibrated.VARIANT_OF
            else 1.0
        )
        if model in calibrated.VARIANT_OF:  # the factor on the dissipation (1 + c2 (1 - e^2) of the shear-time one)
            K *= calibrated.dissipation_factor(calibrated.VARIANT_OF[model], p["e"], tuple(p["calibrated"]))
        scale = rho * (gd * d) ** 2
        out.update(
            steady=bool(res.steady),
            T_star=T / (gd * d) ** 2,
            p_star=float(tr.pressure) / scale,
            tau_star=float(tr.shear_viscosity) * gd / scale,
            mu=float(tr.shear_viscosity) * gd / float(tr.pressure),
            K=K,
            Theta=T,
            reason=None if res.steady else res.message,
            message=res.message,
        )
    elif scene == "cooling":
        series = foam_read.read_series(case)
        path = case / "cooling_series.csv"
        np.savetxt(
            path, np.column_stack([series[:, 0], series[:, 1]]), delimiter=",", header="t,T", comments="", fmt="%.17g"
        )
        out.update(series=str(path), T_end=float(series[-1, 1]), t_end=float(series[-1, 0]), t_E0=p["t_E0"], T0=p["T0"])
    else:
        prof = foam_read.profiles(fields)
        path = foam_read.write_profiles_csv(prof, case / "profiles.csv")
        series = foam_read.read_series(case)
        vol0 = p["phi_mean"] * p["L"] * p["H"] * p["W"]
        mass_error = float((series[-1, 5] - vol0) / vol0)
        y, H = prof["y"], p["H"]
        out.update(
            steady=bool(res.steady),
            mass_error=mass_error,
            phi_core=float(np.interp(H / 2, y, prof["phi"])),
            T_core=float(np.interp(H / 2, y, prof["T"])),
            slip=_wall_slip(case, p),
            profiles=str(path),
            phi_mean=p["phi_mean"],
            phi_max=float(np.max(fields.alpha)),
            message=res.message,
        )
    if res.status is not None:  # granularFoam's runs always have it (run_case raises StaleBuild without)
        out.update(status_facts(res.status))
    if coarse:
        out.update(coarse_start_cells=coarse["cells"], coarse_wall_s=coarse["wall_s"])
        out["total_s"] += coarse["total_s"]
    _warn_about(out)
    return out


def run_scene_object(
    scene, model, numerics, case: str | Path | None = None, show_progress: bool | None = None, force: bool = False
) -> dict:
    """run_scene for a pydriver.theory.scene scene with its ContinuumModel and FoamNumerics (the case parameters
    of pydriver.foam.scenes.case_parameters); the same summary dictionary."""
    return run_parameters(
        scenes.case_parameters(scene, model, numerics), case, show_progress=show_progress, force=force
    )


SEQUENCE_ABOVE = 80  # plane-shear meshes finer than this start from the solution on 4x fewer cells


def _coarse_start(p: dict, case: Path) -> tuple[dict | None, dict]:
    """Mesh sequencing: the steady state on cells/4 (itself sequenced), interpolated, as the initial fields.

    The fine iteration then starts within the coarse mesh's discretisation error of its answer; its slow
    mode (solids drifting to the core) has little left to do. alpha is rescaled to phi_mean exactly. If
    the coarse run fails, the fine one starts from the uniform state and gives its own verdict."""
    cells = int(p.get("cells", 0))
    if p["scene"] != "plane-shear" or cells <= SEQUENCE_ABOVE or p.get("coarse_start") == "off":
        return None, {}
    coarse_cells = cells // 4
    try:
        coarse = run_parameters(
            {**p, "cells": coarse_cells}, case=case / f"coarse_start_{coarse_cells}_cells", show_progress=False
        )
    except foam_run.FoamRunError:
        return None, {}
    if not coarse.get("steady"):
        return None, {}
    prof = np.loadtxt(coarse["profiles"], delimiter=",", skiprows=1, ndmin=2)  # y, u, T, phi
    y = (np.arange(cells) + 0.5) * p["H"] / cells
    alpha = np.interp(y, prof[:, 0], prof[:, 3])
    alpha *= p["phi_mean"] / alpha.mean()  # uniform cells: the mean over cells is the mean over y
    initial = {
        "alpha": alpha.tolist(),
        "Theta": np.interp(y, prof[:, 0], prof[:, 2]).tolist(),
        "Ux": np.interp(y, prof[:, 0], prof[:, 1]).tolist(),
    }
    return initial, {
        "cells": coarse_cells,
        "wall_s": coarse["wall_s"] + coarse.get("coarse_wall_s", 0.0),
        "total_s": coarse["total_s"],
    }


def status_facts(status: dict) -> dict:
    """What granularFoam's status file says beyond the fields (docs/solver.md, "The status file"): why the run
    ended, the accepted steps in which a bound acted (a "BOUNDING" line), the pseudo-time steps taken back
    ("REJECTED step"), the accepted steps in which a limit changed the answer ("LIMITS at time ...": alpha's
    wall-gradient clamp, the kappa_eff floor, a dropped negative EKT dissipation) and the last such line's text."""
    return {
        "bounded_steps": status["boundedSteps"],
        "rejected_steps": status["rejectedSteps"],
        "limited_steps": status["limitedSteps"],
        "last_limits": status["lastLimits"],
        "end_reason": status["endReason"],
    }


def _warn_about(out: dict) -> None:
    """A result near the model's edge or one that needed its bounds is said so, never shown as plain."""
    import warnings

    if out.get("phi_max", 0.0) > PHI_NEAR_PACKING:
        warnings.warn(
            f"the solution reaches phi = {out['phi_max']:.4f}, near random close packing "
            f"({PHI_MAX}); g0 is very large there and the kinetic theory is at its edge",
            stacklevel=3,
        )
    if out.get("limited_steps"):
        warnings.warn(
            f"limits of the solver changed the answer in {out['limited_steps']} accepted steps (last: "
            f"{out['last_limits']}; see 'LIMITS' in {out['log']})",
            stacklevel=3,
        )
    if out.get("bounded_steps"):
        warnings.warn(
            f"the solver's bounds on alpha or Theta acted in {out['bounded_steps']} accepted steps "
            f"(see 'BOUNDING' in {out['log']}); the result is not an unbounded solution",
            stacklevel=3,
        )


def _wall_slip(case: Path, p: dict) -> float:
    """|u_sl| at the bottom wall: the x component of the written boundary value of U (latest time) less the wall's
    -U/2. A nonuniform value (a patch of several faces: the 1D plane shear has one, written uniform) gives the
    mean over its faces, which are equal in a plane-shear mesh."""
    value = foam_read.read_patch_entry(case, foam_read.latest_time(case), "U", "bottom").reshape(-1, 3)
    return abs(float(np.mean(value[:, 0])) + p["U"] / 2.0)


def air_check(scene: str, p: dict, out: dict, gas: tuple[float, float] | None = material.AIR) -> dict:
    """The dry-granular check (pydriver.theory.material.gas_check) at the state a scene run reached: the
    simple shear's Theta, the cooling's final T, the plane shear's core, each at its phi."""
    if scene == "simple-shear":
        phi, T = p["phi"], out.get("Theta")
    elif scene == "cooling":
        phi, T = p["phi"], out.get("T_end")
    else:
        phi, T = out.get("phi_core"), out.get("T_core")
    return material.gas_outputs(p["d"], p["rho"], phi, p["e"], T, gas)


def _is_number(s: str) -> bool:
    try:
        float(s)
        return s not in ("nan", "inf")
    except ValueError:
        return False


def _failed_exit(p: dict, exc: Exception) -> int:
    """3 (as `pydriver theory`) where the solver stopped for a temperature without bound and the theory has
    no steady state either (elastic heating, MKT's runaway; the stability matrix's rule), else 1."""
    if getattr(exc, "end_reason", None) not in (
        "runaway",
        "diverged",
    ):  # granularFoam's status file says why it stopped
        return 1
    scene, model = p["scene"], p["model"]
    if scene == "plane-shear":
        return EXIT_NO_STEADY_STATE if p["e"] >= 1.0 and p["e_wall"] >= 1.0 else 1
    if scene != "simple-shear":
        return 1
    from pydriver.theory.homogeneous import simple_shear

    if model in calibrated.VARIANT_OF:  # the calibrated MKT variants' own balance (t_c of the case)
        v = calibrated.VARIANT_OF[model]
        boost = calibrated.dissipation_factor(v, p["e"], tuple(p["calibrated"]))
        root = calibrated.steady_root(calibrated.balance_at(p["phi"], p["e"], p["tau"], boost))
        return 1 if root is not None else EXIT_NO_STEADY_STATE
    state = simple_shear(
        p["phi"],
        p["e"],
        model,
        tau=p.get("tau") if model == "mkt" else None,
        g0_form=p.get("g0_form", "torquato"),
        mu_form=p.get("mu_form", "gd99"),
        k_form=p.get("k_form", "exponential"),
    )
    return 1 if state.steady else EXIT_NO_STEADY_STATE


def main(argv: list[str]) -> int:
    ap = _parser()
    try:
        args = ap.parse_args(argv)
    except UsageError as exc:
        print(exc.line(), file=sys.stderr)
        return 2
    except SystemExit as exc:  # --help
        return int(exc.code or 0)
    try:
        if args.existing:
            if args.case is None or args.scene is not None:
                raise ParameterError(
                    "--existing",
                    "given",
                    "with --case DIR only (no scene: the case's own "
                    "dictionaries are run; --set FILE:ENTRY=VALUE changes them)",
                )
            check_case_path(args.case)
            sets = [dictionaries.parse_assignment(text) for text in args.sets]
            dictionaries.check(args.case, sets)
            existing_solver(args.case, sets)
            existing_processes(args.case, sets)
        elif args.scene is None:
            raise ParameterError("scene", "(none)", "one of " + ", ".join(scenes.SCENES) + ", or --existing --case DIR")
        else:
            p = scenes.resolve(args.scene, args.model, scenes.parse_sets(args.scene, args.sets))
            if args.case is not None:
                check_case_path(args.case)
    except ParameterError as exc:
        print(f"pydriver run: {exc}", file=sys.stderr)
        return 2
    try:
        if args.existing:
            out = run_existing(args.case, show_progress=None if not args.json else False, sets=sets)
        else:
            out = run_parameters(p, args.case, show_progress=None if not args.json else False, force=args.force)
            assert args.scene is not None  # without --existing a scene is given (refused above otherwise)
            gas = air_check(args.scene, p, out)
            if args.json:
                out.update(gas)
            else:
                out["air"] = gas["gas_message"]
    except ParameterError as exc:
        print(f"pydriver run: {exc}", file=sys.stderr)
        return 2
    except foam_env.FoamNotBuilt as exc:
        print(f"pydriver run: {exc}", file=sys.stderr)
        return 1
    except foam_run.FoamRunError as exc:
        print(f"pydriver run: {exc}", file=sys.stderr)
        return 1 if args.existing else _failed_exit(p, exc)
    if args.json:
        print(json.dumps(out, default=lambda o: None if isinstance(o, float) and not math.isfinite(o) else str(o)))
    else:
        for k, v in out.items():
            print(f"{k:>10s}: {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
