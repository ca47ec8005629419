"""granularFoam's case parameters of a scene: the builder from the one scene model, and granularFoam's numerics.

Scenes: "simple-shear" (homogeneous simple shear, one cell, the Theta balance with a prescribed shear),
"cooling" (homogeneous cooling, one cell, no flow) and "plane-shear" (the paper's Sec. IV.B: alpha-U-Theta
between Johnson-Jackson walls, Table II). What a scene is (every physical key with its unit, range, default
and doc) is pydriver.theory.scene's: SimpleShearScene, CoolingScene, PlaneShearScene; the closure choices and
the wall model are its ContinuumModel, granularFoam's mesh, steps and budget its FoamNumerics. Each is
validated once, when it is constructed. This module turns the three into the case parameters that
pydriver.foam.case_writer writes (`case_parameters`) and derives what granularFoam's numerics need from
them (the MKT cutoff t_c, the end time, the pseudo-time step and their checks). `resolve` does the same from
a dictionary of `pydriver run --set` keys (the scene's, the ContinuumModel's and the FoamNumerics' alike;
`resolve_objects` from the objects that scene_objects built of them); unknown keys and out-of-range values
raise ParameterError naming the key.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from pydriver.theory import calibrated, closures
from pydriver.theory import scene as scene_model
from pydriver.theory.contact import lsd_time, sphere_mass
from pydriver.theory.scene import ContinuumModel, FoamNumerics, Spec
from pydriver.theory.validation import ParameterError

SCENES = ("simple-shear", "plane-shear", "cooling")
MODELS = scene_model.MODELS + scene_model.FOAM_ONLY_MODELS  # the calibrated MKT variants too (docs/solver.md)

#: FoamNumerics' fields each scene's case takes (the others do not apply to it)
NUMERICS_KEYS = {
    "simple-shear": ("end_time", "processes", "max_wall_s"),
    "cooling": ("end_time", "processes", "max_wall_s", "steps"),
    "plane-shear": ("cells", "deltaT", "tolerance", "processes", "end_time", "max_wall_s", "coarse_start"),
}
#: ContinuumModel's fields each scene's case takes (the wall model only between walls; the model is --model)
MODEL_KEYS = {
    "simple-shear": ("g0_form", "mu_form", "k_form", "ekt_form"),
    "cooling": ("g0_form", "mu_form", "k_form", "ekt_form"),
    "plane-shear": ("g0_form", "mu_form", "k_form", "ekt_form", "specularity", "e_wall", "wall_form", "flux_form"),
}
#: granularFoam's start of the steady scenes where `pydriver run` is not given T0, in (gammadot d)^2: the scene
#: model's CONTINUUM_START (a pseudo-time iteration's scale-free initial guess; the steady state does not depend
#: on it; Scene.starts() says every engine's start). A given T0, and a scene's case_parameters, start at its T0.
T_START = scene_model.CONTINUUM_START


def keys(scene: str) -> dict[str, Spec]:
    """Every key `pydriver run SCENE --set` takes, with its Spec (unit, doc, range, default): the scene's
    fields (pydriver.theory.scene), then the ContinuumModel's and the FoamNumerics' that the scene's case uses."""
    if scene not in SCENES:
        raise ParameterError("scene", scene, "one of " + ", ".join(SCENES))
    model, numerics = scene_model.specs(ContinuumModel), scene_model.specs(FoamNumerics)
    return {
        **scene_model.specs(scene_model.SCENES[scene]),
        **{k: model[k] for k in MODEL_KEYS[scene]},
        **{k: numerics[k] for k in NUMERICS_KEYS[scene]},
    }


def _unknown(scene: str, key: str, value: object) -> ParameterError:
    return ParameterError(key, value, f"a known key of scene {scene}: " + ", ".join(sorted(keys(scene))))


def _typed(spec: Spec, key: str, text: str) -> Any:
    """The text as the field's kind (int, float or str), not yet range-checked: the scene's construction checks it."""
    if spec.kind is str:
        return text
    try:
        if spec.kind is int:
            try:
                return int(text)  # exact, past 2**53 too
            except ValueError:
                value = float(text)
                return int(value) if math.isfinite(value) and value.is_integer() else value  # 3e2; 2.5 refused later
        return float(text)
    except (ValueError, OverflowError):
        raise ParameterError(key, text, f"a number: {spec.allowed}") from None


def parse_sets(scene: str, sets: list[str]) -> dict[str, object]:
    """KEY=VALUE strings -> typed values; unknown keys and text that is no number where one belongs raise
    ParameterError by name (the ranges are checked once, by `resolve`'s construction of the scene)."""
    table = keys(scene)
    out: dict[str, object] = {}
    for item in sets:
        if "=" not in item:
            raise ParameterError("--set", item, "KEY=VALUE")
        key, text = item.split("=", 1)
        key = key.strip()
        if key not in table:
            raise _unknown(scene, key, text)
        out[key] = _typed(table[key], key, text.strip())
    return out


def scene_objects(
    scene: str, model: str, given: dict[str, object]
) -> tuple[scene_model._Scene, ContinuumModel, FoamNumerics]:
    """(scene, ContinuumModel, FoamNumerics) of a dictionary of `pydriver run --set` keys, each validated once."""
    if scene not in SCENES:
        raise ParameterError("scene", scene, "one of " + ", ".join(SCENES))
    if model not in MODELS:
        raise ParameterError("model", model, "one of " + ", ".join(MODELS))
    scene_keys = scene_model.specs(scene_model.SCENES[scene])
    parts: tuple[dict, dict, dict] = ({}, {}, {})
    for key, value in given.items():
        if key in scene_keys:
            parts[0][key] = value
        elif key in MODEL_KEYS[scene]:
            parts[1][key] = value
        elif key in NUMERICS_KEYS[scene]:
            parts[2][key] = value
        else:
            raise _unknown(scene, key, value)
    return (
        scene_model.SCENES[scene].from_dict(parts[0]),
        ContinuumModel(model=model, **parts[1]),
        FoamNumerics(**parts[2]),
    )


def resolve(scene: str, model: str, given: dict[str, object]) -> dict[str, object]:
    """The case parameters of a dictionary of `pydriver run --set` keys: the scene's, ContinuumModel's and
    FoamNumerics' defaults for what is not given (T0 of the steady scenes: granularFoam's start T_START), each
    value validated once (by the scene, the model, the numerics), with the derived quantities filled in."""
    return resolve_objects(*scene_objects(scene, model, given), given)


def resolve_objects(s, m: ContinuumModel, f: FoamNumerics, given: dict[str, object]) -> dict[str, object]:
    """`resolve` for objects already built from `given` by scene_objects (a sweep's backend keeps them): the
    case parameters without constructing, so without validating, the scene, the model and the numerics again.
    T0 in `given`: the scene's T0 is the start; else granularFoam's start T_START of a steady scene. A
    refusal of what granularFoam cannot run names the keys of `given` (ParameterError)."""
    scene = s.NAME
    return _build(
        s,
        m,
        f,
        t_start=None if "T0" in given or scene not in T_START else T_START[scene],
        named=(", ".join(sorted(given)) or "defaults", _shown(given)),
    )


def case_parameters(scene, model: ContinuumModel, numerics: FoamNumerics) -> dict[str, object]:
    """The case parameters (what case_writer.write_case takes) of a pydriver.theory.scene scene
    (SimpleShearScene, PlaneShearScene, CoolingScene), a ContinuumModel and a FoamNumerics, already validated:
    the scene's T0 is the start; the stiffness goes as the scene gives it (kstar, kn, or tc = scene.t_dem in
    s, the cooling's tc_tE0 too); plane shear by its particle count where the scene gives one with the paper's
    wall particles (PlaneShearScene's wall_count default), else by phi_mean = scene.mean_phi. ParameterError
    by name for what granularFoam cannot run (mu > 0) and for numerics that do not fit the scene (deltaT,
    processes, steps)."""
    changed = [
        k
        for k, v in {**scene.to_dict(), **numerics.to_dict()}.items()
        if v is not None
        and (
            k in scene_model.specs(scene)
            and v != scene_model.specs(scene)[k].default
            or k in scene_model.specs(numerics)
            and v != scene_model.specs(numerics)[k].default
        )
    ]
    return _build(scene, model, numerics, t_start=None, named=(", ".join(changed) or "defaults", None))


def _shown(given: dict[str, object]) -> object:
    return next(iter(given.values())) if len(given) == 1 else tuple(given[k] for k in sorted(given))


def _build(s, m: ContinuumModel, f: FoamNumerics, t_start: float | None, named: tuple[str, object]) -> dict:
    """Values inside their ranges whose derived quantities leave the doubles (gammadot = 1e-300: end_time) are
    refused by name, like any out-of-range value."""
    try:
        with np.errstate(all="ignore"):  # the derived values are checked below; no warning line before the refusal
            p = _parameters(s, m, f, t_start)
    except ArithmeticError as exc:  # a derivation divided by zero or overflowed
        raise ParameterError(*named, f"values whose derived quantities are finite numbers ({exc})") from None
    derived = sorted(k for k, v in p.items() if isinstance(v, float) and not math.isfinite(v))
    if derived:
        raise ParameterError(
            *named,
            f"values whose derived quantities are finite numbers ({', '.join(f'{k} = {p[k]}' for k in derived)})",
        )
    return p


def _parameters(s, m: ContinuumModel, f: FoamNumerics, t_start: float | None) -> dict[str, object]:
    scene, model = s.NAME, m.model
    if s.mu != 0.0:
        raise ParameterError("mu", s.mu, "0 for granularFoam (frictionless kinetic theory; the DEM takes mu)")
    p: dict[str, Any] = {"e": s.e, "d": s.d, "rho": s.rho}  # floats, ints and words, by key
    if scene == "simple-shear":
        p.update(phi=s.phi, gammadot=s.gammadot)
    elif scene == "cooling":
        p.update(phi=s.phi)
    else:
        p.update(U=s.U, H=s.H, L=s.L, W=s.W)
        if s.phi_mean is None and s.wall_count == scene_model.specs(s)["wall_count"].default:  # the paper's walls
            p["particles"] = s.particles
    if s.kstar is not None:
        p["kstar"] = s.kstar
    elif s.kn is not None:
        p["kn"] = s.kn
    else:
        p["tc"] = s.t_dem  # the given tc, or the cooling's tc_tE0 t_E0
    p.update({k: getattr(m, k) for k in MODEL_KEYS[scene] if getattr(m, k) is not None})
    p.update({k: getattr(f, k) for k in NUMERICS_KEYS[scene] if getattr(f, k) is not None})
    p["scene"], p["model"] = scene, model
    if scene == "plane-shear":
        p["phi_mean"] = s.mean_phi
        p["gammadot"] = p["U"] / p["H"]
        p.setdefault("e_wall", p["e"])

    # the MKT cutoff time (the calibrated t_DEM variant: c1 times it; the shear-time one: c1/gammadot)
    if model in calibrated.VARIANT_OF:
        if p["k_form"] != "exponential":
            raise ParameterError("k_form", p["k_form"], f"exponential for model {model} (the form of its fit)")
        if model == "mkt-cal-shear" and scene == "cooling":
            raise ParameterError("model", model, "a sheared scene (its cutoff is gammadot t_c = c1): not cooling")
        p.setdefault("calibrated", calibrated.FITTED[calibrated.VARIANT_OF[model]])
    if model in ("mkt", "mkt-cal-tdem"):
        if "tc" in p:
            p["t_c"] = float(p["tc"])
        else:
            if "kn" not in p:
                p["kn"] = p["kstar"] * p["rho"] * p["d"] ** 3 * p["gammadot"] ** 2
            # t_DEM of the validated scene (contact.lsd_time: its formula, e not checked a second time)
            p["t_c"] = float(lsd_time(p["kn"], p["e"], sphere_mass(p["d"], p["rho"]) / 2.0))
        if model == "mkt-cal-tdem":
            p["t_c"] *= p["calibrated"][0]
    elif model == "mkt-cal-shear" and p.get("gammadot", 0.0) > 0:
        p["t_c"] = p["calibrated"][0] / p["gammadot"]  # the wall's U/H in plane shear; the local rate varies
    else:
        p["t_c"] = 0.0
    if "gammadot" in p and p["gammadot"] > 0:
        p["tau"] = p["gammadot"] * p["t_c"]
    p["T0"] = s.T0 if t_start is None else t_start * (p["gammadot"] * p["d"]) ** 2
    if scene == "simple-shear":
        p.setdefault("end_time", 1e4 / p["gammadot"] * 2000)
    if scene == "cooling":
        t_e0 = 1.0 / float(closures.collision_rate(p["phi"], p["T0"], p["d"], p["g0_form"]))
        p["t_E0"] = t_e0
        p.setdefault("end_time", 100.0 * t_e0)
        # time-accurate: a step longer than the initial collision time overshoots T below zero (refused)
        if p["end_time"] / int(p["steps"]) > t_e0:
            raise ParameterError(
                "steps",
                p["steps"],
                f">= end_time/t_E0 = {math.ceil(p['end_time'] / t_e0)} "
                f"(a time step of at most one initial collision time "
                f"t_E0 = {t_e0:.3g} s)",
            )
    if scene == "plane-shear":
        # pseudo-time in shear times 1/gammadot, so that fast and slow walls take the same number of steps
        p.setdefault("deltaT", 20.0 / p["gammadot"])
        # a pseudo-time step far from the shear time either crawls (tiny) or stalls the Picard loop (huge):
        # refused with the range, in seconds for this wall speed, rather than run until the budget
        low, high = 0.01 / p["gammadot"], 1000.0 / p["gammadot"]
        if not low <= p["deltaT"] <= high:
            raise ParameterError("deltaT", p["deltaT"], f"[{low:g}, {high:g}] s (0.01 to 1000 shear times H/U)")
        # the pseudo-time budget: 4e6 shear times, or 2e5 steps where the step is larger than 20 shear times
        p.setdefault("end_time", max(4e6 / p["gammadot"], 2e5 * p["deltaT"]))
    if p["processes"] > 1 and scene != "plane-shear":
        raise ParameterError("processes", p["processes"], "1 for the one-cell scenes (parallel is for plane-shear)")
    if scene == "plane-shear" and p["processes"] > int(p["cells"]):
        raise ParameterError(
            "processes", p["processes"], f"at most cells = {int(p['cells'])} (each subdomain needs a cell)"
        )
    return p
