"""The continuum scenes of the OpenFOAM path and their parameters: defaults, allowed ranges, derived values.

Scenes: "simple-shear" (homogeneous simple shear, one cell, the Theta balance with a prescribed shear),
"cooling" (homogeneous cooling, one cell, no flow) and "plane-shear" (the paper's Sec. IV.B: alpha-U-Theta
between Johnson-Jackson walls, Table II). Every key a user can --set is listed in PARAMETERS; unknown keys
and out-of-range values raise ParameterError naming the key.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np

from pydriver.theory import closures
from pydriver.theory.validation import PHI_MAX, ParameterError

SCENES = ("simple-shear", "plane-shear", "cooling")
MODELS = ("kt", "mkt", "ekt")
#: particles glued to the walls in the paper's DEM (Table II counts include them)
WALL_PARTICLES = 695


@dataclass(frozen=True)
class Parameter:
    name: str
    kind: type
    low: float | None = None
    high: float | None = None
    low_open: bool = True
    high_open: bool = True
    choices: tuple[str, ...] = ()
    help: str = ""

    def parse(self, text: str):
        if self.kind is str:
            if self.choices and text not in self.choices:
                raise ParameterError(self.name, text, "one of " + ", ".join(self.choices))
            return text
        try:
            value = self.kind(float(text)) if self.kind is int else float(text)
            if self.kind is int and float(text) != int(float(text)):
                raise ValueError
        except (ValueError, OverflowError):  # int(inf) overflows
            raise ParameterError(self.name, text, f"a {'whole ' if self.kind is int else ''}number") from None
        return self.check(value)

    def check(self, value):
        if self.kind is str:
            return self.parse(value)
        ok = math.isfinite(value)
        if self.low is not None:
            ok &= value > self.low if self.low_open else value >= self.low
        if self.high is not None:
            ok &= value < self.high if self.high_open else value <= self.high
        if ok and value != 0 and abs(value) < sys.float_info.min:  # subnormal: the solver's reader may take it for 0
            raise ParameterError(self.name, value, f"a normal double, |{self.name}| >= {sys.float_info.min:.4g} "
                                                   "(or 0 where allowed)")
        if not ok:
            lo = "(" if self.low_open else "["
            hi = ")" if self.high_open else "]"
            low = "-inf" if self.low is None else f"{self.low:g}"
            high = "inf" if self.high is None else f"{self.high:g}"
            raise ParameterError(self.name, value, f"{lo}{low}, {high}{hi}")
        return value


def _p(name, kind=float, low=0.0, high=None, low_open=True, high_open=True, choices=(), help=""):
    return Parameter(name, kind, low, high, low_open, high_open, choices, help)


COMMON = {
    "e": _p("e", high=1.0, high_open=False, help="particle restitution"),
    "d": _p("d", help="particle diameter, m"),
    "rho": _p("rho", help="particle material density, kg/m^3"),
    "kstar": _p("kstar", help="MKT stiffness k* = kn/(rho d^3 gammadot^2)"),
    "kn": _p("kn", help="MKT spring stiffness, N/m (instead of kstar)"),
    "tc": _p("tc", low_open=False, help="MKT cutoff time, s (instead of kstar/kn)"),
    "g0_form": _p("g0_form", str, choices=("torquato", "carnahan-starling")),
    "mu_form": _p("mu_form", str, choices=("gd99", "mfix")),
    "k_form": _p("k_form", str, choices=("exponential", "luding", "luding-printed")),
    "ekt_form": _p("ekt_form", str, choices=("sedfoam", "f3-f2")),
    "end_time": _p("end_time", help="end time, s (pseudo-time for the steady scenes)"),
    "processes": _p("processes", int, low=1, low_open=False, high=64, high_open=False),
    "max_wall_s": _p("max_wall_s", help="wall-time budget of the solver run, s (default 900)"),
}

PARAMETERS: dict[str, dict[str, Parameter]] = {
    "simple-shear": {
        **COMMON,
        "phi": _p("phi", high=PHI_MAX, help="solid fraction"),
        "gammadot": _p("gammadot", help="shear rate, 1/s"),
        "T0": _p("T0", help="initial granular temperature, m^2/s^2 (default 0.01 (gammadot d)^2)"),
    },
    "cooling": {
        **COMMON,
        "phi": _p("phi", high=PHI_MAX),
        "T0": _p("T0", help="initial granular temperature, m^2/s^2"),
        "steps": _p("steps", int, low=1, low_open=False, high=10_000_000),
    },
    "plane-shear": {
        **COMMON,
        "U": _p("U", help="relative wall speed, m/s (walls at -U/2, +U/2)"),
        "H": _p("H", help="gap, m"),
        "L": _p("L", help="box length (flow direction), m"),
        "W": _p("W", help="box width (spanwise), m"),
        "particles": _p("particles", int, low=WALL_PARTICLES, help="DEM particle count incl. 695 wall particles"),
        "phi_mean": _p("phi_mean", high=PHI_MAX, help="mean solid fraction (instead of particles)"),
        "specularity": _p("specularity", low=0.0, high=1.0, low_open=False, high_open=False),
        "e_wall": _p("e_wall", high=1.0, high_open=False),
        "wall_form": _p("wall_form", str, choices=("mfix", "paper")),
        "flux_form": _p("flux_form", str, choices=("conductive", "total")),
        "cells": _p("cells", int, low=2, low_open=False, high=100_000),
        "deltaT": _p("deltaT", help="pseudo-time step, s"),
        "tolerance": _p("tolerance", help="steady-state tolerance (relative change per step)"),
        "T0": _p("T0", help="initial granular temperature, m^2/s^2"),
        "coarse_start": _p("coarse_start", str, choices=("auto", "off"),
                           help="auto: a mesh finer than 80 cells starts from the steady state on 4x fewer "
                                "cells (mesh sequencing); off: from the uniform state"),
    },
}

DEFAULTS: dict[str, dict[str, object]] = {
    "simple-shear": {"phi": 0.49, "e": 0.9, "d": 0.008, "rho": 2700.0, "gammadot": 1.0, "kstar": 1e5,
                     "g0_form": "torquato", "mu_form": "gd99", "k_form": "exponential", "ekt_form": "sedfoam",
                     "processes": 1},
    "cooling": {"phi": 0.3, "e": 0.9, "d": 0.008, "rho": 2700.0, "T0": 1e-4, "kn": 1e3, "steps": 4000,
                "g0_form": "torquato", "mu_form": "gd99", "k_form": "exponential", "ekt_form": "sedfoam",
                "processes": 1},
    "plane-shear": {"e": 0.9, "d": 0.008, "rho": 2700.0, "U": 0.2, "H": 0.2, "L": 0.2, "W": 0.1,
                    "particles": 7500, "specularity": 0.1, "wall_form": "mfix", "flux_form": "conductive",
                    "cells": 40, "kstar": 1e5, "g0_form": "torquato", "mu_form": "gd99",
                    "k_form": "exponential", "ekt_form": "sedfoam", "processes": 1, "tolerance": 1e-8,
                    "coarse_start": "auto"},
}


def parse_sets(scene: str, sets: list[str]) -> dict[str, object]:
    """KEY=VALUE strings -> typed values; unknown keys and bad values raise ParameterError by name."""
    table = PARAMETERS[scene]
    out: dict[str, object] = {}
    for item in sets:
        if "=" not in item:
            raise ParameterError("--set", item, "KEY=VALUE")
        key, text = item.split("=", 1)
        key = key.strip()
        if key not in table:
            raise ParameterError(key, text, f"a known key of scene {scene}: " + ", ".join(sorted(table)))
        out[key] = table[key].parse(text.strip())
    return out


def resolve(scene: str, model: str, given: dict[str, object]) -> dict[str, object]:
    """Defaults + given values, checked, with the derived quantities (tc, phi_mean, ...) filled in.

    Values inside their ranges whose derived quantities leave the doubles (d = 1e102 m, T0 = 5e-324) are
    refused by name, like any out-of-range value."""
    named = ", ".join(sorted(given)) or "defaults"
    try:
        with np.errstate(all="ignore"):  # the derived values are checked below; no warning line before the refusal
            p = _resolve(scene, model, given)
    except ArithmeticError as exc:  # a derivation divided by zero or overflowed
        raise ParameterError(named, _shown(given), f"values whose derived quantities are finite numbers ({exc})") from None
    derived = sorted(k for k, v in p.items() if isinstance(v, float) and not math.isfinite(v))
    if derived:
        raise ParameterError(named, _shown(given), f"values whose derived quantities are finite numbers "
                                                   f"({', '.join(f'{k} = {p[k]}' for k in derived)})")
    return p


def _shown(given: dict[str, object]) -> object:
    return next(iter(given.values())) if len(given) == 1 else tuple(given[k] for k in sorted(given))


def _resolve(scene: str, model: str, given: dict[str, object]) -> dict[str, object]:
    if scene not in SCENES:
        raise ParameterError("scene", scene, "one of " + ", ".join(SCENES))
    if model not in MODELS:
        raise ParameterError("model", model, "one of " + ", ".join(MODELS))
    table = PARAMETERS[scene]
    for key, value in given.items():
        if key not in table:
            raise ParameterError(key, value, f"a known key of scene {scene}: " + ", ".join(sorted(table)))
        table[key].check(value)
    stiff = [k for k in ("kstar", "kn", "tc") if k in given]
    if len(stiff) > 1:
        raise ParameterError(stiff[1], given[stiff[1]], f"not together with {stiff[0]}: give one of kstar, kn, tc")
    p = dict(DEFAULTS[scene])
    if stiff:
        for k in ("kstar", "kn", "tc"):
            p.pop(k, None)
    if scene == "plane-shear" and "phi_mean" in given:
        p.pop("particles", None)
        if "particles" in given:
            raise ParameterError("phi_mean", given["phi_mean"], "not together with particles")
    p.update(given)
    p["scene"], p["model"] = scene, model
    mass = p["rho"] * math.pi * p["d"] ** 3 / 6.0
    if scene == "plane-shear":
        if "phi_mean" not in p:
            n_free = int(p["particles"]) - WALL_PARTICLES
            p["phi_mean"] = n_free * math.pi * p["d"] ** 3 / 6.0 / (p["L"] * p["H"] * p["W"])
            if not 0.0 < p["phi_mean"] < PHI_MAX:
                raise ParameterError("particles", p["particles"],
                                     f"a count giving 0 < phi_mean < {PHI_MAX} (got {p['phi_mean']:.4g})")
        p["gammadot"] = p["U"] / p["H"]
        p.setdefault("e_wall", p["e"])
        p.setdefault("cells", 40)

    # the MKT cutoff time
    if model == "mkt":
        if "tc" in p:
            p["t_c"] = float(p["tc"])
        else:
            if "kn" not in p:
                if scene == "cooling":
                    raise ParameterError("kstar", p.get("kstar"), "not defined without a shear rate: give kn or tc")
                p["kn"] = p["kstar"] * p["rho"] * p["d"] ** 3 * p["gammadot"] ** 2
            mat = closures.Granular(d=p["d"], rho=p["rho"], e=p["e"])
            p["t_c"] = float(closures.lsd_contact_time(p["kn"], p["e"], mat))  # t_DEM, one formula
    else:
        p["t_c"] = 0.0
    if "gammadot" in p and p["gammadot"] > 0:
        p["tau"] = p["gammadot"] * p["t_c"]
    if scene == "simple-shear":
        p.setdefault("T0", 0.01 * (p["gammadot"] * p["d"]) ** 2)
        p.setdefault("end_time", 1e4 / p["gammadot"] * 2000)
    if scene == "cooling":
        t_e0 = 1.0 / float(closures.collision_rate(p["phi"], p["T0"], p["d"], p["g0_form"]))
        p["t_E0"] = t_e0
        p.setdefault("end_time", 100.0 * t_e0)
        # time-accurate: a step longer than the initial collision time overshoots T below zero (refused)
        if p["end_time"] / int(p["steps"]) > t_e0:
            raise ParameterError("steps", p["steps"], f">= end_time/t_E0 = {math.ceil(p['end_time'] / t_e0)} "
                                                      f"(a time step of at most one initial collision time "
                                                      f"t_E0 = {t_e0:.3g} s)")
    if scene == "plane-shear":
        T_guess = (p["gammadot"] * p["d"]) ** 2
        p.setdefault("T0", T_guess)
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
        raise ParameterError("processes", p["processes"], f"at most cells = {int(p['cells'])} (each subdomain "
                                                          f"needs a cell)")
    return p


# ------------------------------------------------------------------ from the one scene model
#: FoamNumerics' fields each scene's case takes (the others do not apply to it)
NUMERICS_KEYS = {"simple-shear": ("end_time", "processes", "max_wall_s"),
                 "cooling": ("end_time", "processes", "max_wall_s", "steps"),
                 "plane-shear": ("cells", "deltaT", "tolerance", "processes", "end_time", "max_wall_s",
                                 "coarse_start")}
#: ContinuumModel's fields each scene's case takes (the wall model only between walls)
MODEL_KEYS = {"simple-shear": ("g0_form", "mu_form", "k_form", "ekt_form"),
              "cooling": ("g0_form", "mu_form", "k_form", "ekt_form"),
              "plane-shear": ("g0_form", "mu_form", "k_form", "ekt_form", "specularity", "e_wall", "wall_form",
                              "flux_form")}


def scene_inputs(scene, model, numerics) -> tuple[str, str, dict[str, object]]:
    """(scene name, model name, given dict) of a pydriver.theory.scene scene with its ContinuumModel and
    FoamNumerics: what `resolve` takes. The contact time goes as the scene gives it (kstar, kn or tc; the
    cooling scene's tc_tE0 as tc = scene.t_dem in s); plane shear by its particle count where the scene gives
    one with the 695 wall particles foam counts, else by its mean solid fraction."""
    name = scene.NAME
    if scene.mu != 0.0:
        raise ParameterError("mu", scene.mu, "0 for granularFoam (frictionless kinetic theory; the DEM takes mu)")
    given: dict[str, object] = {"e": scene.e, "d": scene.d, "rho": scene.rho, "T0": scene.T0}
    if scene.kstar is not None:
        given["kstar"] = scene.kstar
    elif scene.kn is not None:
        given["kn"] = scene.kn
    else:
        given["tc"] = scene.t_dem
    if name == "simple-shear":
        given.update(phi=scene.phi, gammadot=scene.gammadot)
    elif name == "cooling":
        given.update(phi=scene.phi)
    else:
        given.update(U=scene.U, H=scene.H, L=scene.L, W=scene.W)
        if scene.phi_mean is None and scene.wall_count == WALL_PARTICLES:
            given["particles"] = scene.particles
        else:
            given["phi_mean"] = scene.mean_phi
    for key in MODEL_KEYS[name]:
        if getattr(model, key) is not None:
            given[key] = getattr(model, key)
    for key in NUMERICS_KEYS[name]:
        if getattr(numerics, key) is not None:
            given[key] = getattr(numerics, key)
    return name, model.model, given


def case_parameters(scene, model, numerics) -> dict[str, object]:
    """The case parameters (what `resolve` returns, what case_writer.write_case takes) of a
    pydriver.theory.scene scene (SimpleShearScene, PlaneShearScene, CoolingScene), a ContinuumModel and a
    FoamNumerics; ParameterError by name for what granularFoam cannot run (mu > 0)."""
    return resolve(*scene_inputs(scene, model, numerics))
