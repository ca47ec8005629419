"""The paper's method as a tool: one scene on every engine, side by side, with the 2-sigma verdict.

`compare(scene, engines, models, numerics)` builds nothing of its own: it hands ONE scene
(pydriver.theory.scene) to each engine -
- theory: the closures alone (pydriver.theory.homogeneous.simple_shear and .cooling; the plane-shear BVP
  pydriver.theory.plane_shear_bvp.solve),
- openfoam: granularFoam through pydriver.foam.command.run_scene,
- dem, lammps: the bundled DEM (dem.run) or the same scene on LAMMPS (dem.lammps.run),
and returns a `Comparison`: each engine's T*, p*, mu (plane shear: also phi_core, T_core and the wall slip),
the particle engine's statistical error, each continuum model's error against it, and for every pair of models
the verdict of the report's one rule (pydriver.report.readings.closer: a model is called closer only where the
DEM lies more than twice its error from the two models' midpoint, on that model's side; judged_error for a run
not shown steady; a model without a steady state is the further one), and
the wall time of every run. The continuum engines run each model of `models` (KT, MKT, EKT by default).

The numerics (`Numerics`: the continuum's model options, granularFoam's and the DEM's numerics) are given
beside the scene, never inside it; `split_sets` routes each KEY=VALUE of the command line to the one of
scene, ContinuumModel, FoamNumerics, DemNumerics that declares it (a key two of them declare, such as
`processes`, takes a prefix: foam.processes, dem.processes). A setting that none of the engines compared
takes (cells without openfoam, strain in plane shear) is refused by name before anything runs
(check_numerics), naming the engines that take it.

Quantities and their errors (docs/report.md, "pydriver compare"):
- simple shear: T*, p*, mu = tau*/p* of the whole box; the DEM's block errors of T* and p*, and of mu
  propagated from those of tau* and p* as if independent;
- plane shear: the core at y = H/2 (phi_core, T_core, and T* = T_core/(U d/H)^2), the DEM's core from its
  slice profile with the report's error (sqrt(2) times the block error of its four middle slices' T), the
  wall slip (the DEM's extrapolated to the wall plane, pydriver.study.comparison.dem_wall_slip); p* and mu of
  the BVP (uniform P and S) and the DEM's (its walls' stresses); granularFoam's p* from its written field p
  at mid-gap, no mu (it writes no shear-stress field); the DEM's slip has no error bar (its output keeps the
  window's mean profile, no blocks): the comparison's `notes` say both;
- cooling: T/T0 at the DEM's run length (time, else time_tE t_E0), the DEM's error sqrt(2/(3N)) of a
  Maxwellian sample's temperature.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

from pydriver.report.readings import Ranking, closer, fmt, judged_error
from pydriver.theory import scene as sc
from pydriver.theory.validation import ParameterError

if TYPE_CHECKING:
    from pydriver.theory import closures, homogeneous, walls
    from pydriver.theory.plane_shear_bvp import EnergyBC

ENGINES = ("theory", "openfoam", "dem", "lammps")
CONTINUUM_ENGINES = ("theory", "openfoam")
PARTICLE_ENGINES = ("dem", "lammps")
MODELS = sc.MODELS
DEFAULT_ENGINES = ("theory", "openfoam", "dem")
#: the quantities of each scene, in the order the table shows them (unit in the second place)
QUANTITIES: dict[str, tuple[tuple[str, str], ...]] = {
    "simple-shear": (("T_star", "-"), ("p_star", "-"), ("mu", "-")),
    "plane-shear": (
        ("T_star", "-"),
        ("p_star", "-"),
        ("mu", "-"),
        ("phi_core", "-"),
        ("T_core", "m^2/s^2"),
        ("slip", "m/s"),
    ),
    "cooling": (("T_ratio", "-"),),
}
#: which engines run which scene (anything else is refused in one line before anything runs)
SUPPORTED: dict[str, tuple[str, ...]] = {
    "simple-shear": ENGINES,
    "plane-shear": ENGINES,
    "cooling": ("theory", "openfoam", "dem"),  # LAMMPS has no cooling scene here (dem.lammps)
}
PREFIXES = {"scene": None, "model": sc.ContinuumModel, "foam": sc.FoamNumerics, "dem": sc.DemNumerics}


# ------------------------------------------------------------------ the numerics beside the scene
@dataclass(frozen=True)
class Numerics:
    """What is not the scene: the continuum's model options (its `model` field is set per run from `models`),
    granularFoam's numerics and the DEM's (None: the DEM's defaults for the scene, DemNumerics.for_scene)."""

    model: sc.ContinuumModel = field(default_factory=sc.ContinuumModel)
    foam: sc.FoamNumerics = field(default_factory=sc.FoamNumerics)
    dem: sc.DemNumerics | None = None

    def dem_for(self, scene: sc._Scene) -> sc.DemNumerics:
        return self.dem if self.dem is not None else sc.DemNumerics.for_scene(scene.NAME)


def _owners(key: str, scene_cls: type) -> list[str]:
    owners = ["scene"] if key in sc.specs(scene_cls) else []
    return owners + [prefix for prefix, cls in PREFIXES.items() if cls is not None and key in sc.specs(cls)]


def split_sets(scene_name: str, items: Iterable[str]) -> tuple[sc._Scene, Numerics]:
    """KEY=VALUE texts -> (the scene, its numerics), each key typed and checked by the class that declares it.

    A key declared by two of scene, ContinuumModel, FoamNumerics, DemNumerics is refused unprefixed, naming
    the prefixed forms (foam.processes, dem.processes); `model` is the --model-set's, not a --set key."""
    if scene_name not in sc.SCENES:
        raise ParameterError("scene", scene_name, "one of " + ", ".join(sc.SCENES))
    scene_cls = sc.SCENES[scene_name]
    values: dict[str, dict[str, Any]] = {prefix: {} for prefix in PREFIXES}
    for item in items:
        if "=" not in item:
            raise ParameterError("--set", item, "KEY=VALUE")
        key, text = (part.strip() for part in item.split("=", 1))
        prefix, _, bare = key.rpartition(".")
        if prefix:
            if prefix not in PREFIXES:
                raise ParameterError(key, text, "KEY or PREFIX.KEY with PREFIX one of " + ", ".join(PREFIXES))
            owners = [prefix]
        else:
            owners = _owners(bare, scene_cls)
            if len(owners) > 1:
                raise ParameterError(
                    key, text, "a prefixed key here, one of " + ", ".join(f"{o}.{bare}" for o in owners)
                )
            if not owners:
                known = sorted(set(sc.specs(scene_cls)) | {k for c in PREFIXES.values() if c for k in sc.specs(c)})
                raise ParameterError(
                    key,
                    text,
                    f"a key of scene {scene_name}, the continuum model, granularFoam's "
                    f"or the DEM's numerics: " + ", ".join(known),
                )
        owner = owners[0]
        if owner == "model" and bare == "model":
            raise ParameterError(key, text, "--model-set (the continuum models compared), not --set")
        cls = PREFIXES[owner] or scene_cls  # "scene": the scene's class (its PREFIXES entry is None)
        values[owner][bare] = cls.parse(bare, text)
    scene = scene_cls.from_dict(values["scene"])
    numerics = Numerics(
        model=sc.ContinuumModel.from_dict(values["model"]),
        foam=sc.FoamNumerics.from_dict(values["foam"]),
        dem=sc.DemNumerics.for_scene(scene_name, **values["dem"]),
    )
    return scene, numerics


def _parse_names(option: str, text: str, allowed: tuple[str, ...]) -> tuple[str, ...]:
    """A comma-separated list of names from `allowed`, duplicates dropped in order; else one line naming it."""
    names = tuple(part.strip() for part in text.split(",") if part.strip())
    if not names or any(n not in allowed for n in names):
        raise ParameterError(option, text, "a comma-separated list of " + ", ".join(allowed))
    return tuple(dict.fromkeys(names))


def parse_engines(text: str) -> tuple[str, ...]:
    return _parse_names("engines", text, ENGINES)


def parse_models(text: str) -> tuple[str, ...]:
    return _parse_names("model-set", text, MODELS)


# ------------------------------------------------------------------ what comes back
@dataclass(frozen=True)
class Column:
    """One run: an engine (and for a continuum engine its model) with its values, errors and wall time."""

    engine: str
    model: str | None  # kt, mkt or ekt for theory and openfoam; None for dem and lammps
    values: dict[str, float | None]  # by QUANTITIES name (None: the engine does not give it, or no steady state)
    errors: dict[str, float | None]  # the particle engine's statistical errors (absolute), by the same names
    steady: bool | None
    wall_s: float
    note: str | None = None  # why values are missing: "no steady state: ...", "failed: ..."
    failed: bool = False
    drift: dict[str, float | None] = field(default_factory=dict)  # the DEM's fitted change across its window
    raw: dict[str, Any] = field(default_factory=dict, repr=False)

    @property
    def label(self) -> str:
        return self.engine if self.model is None else f"{self.engine} {self.model.upper()}"


@dataclass(frozen=True)
class Deviation:
    """A continuum model's error of one quantity against one particle engine (absolute and relative)."""

    engine: str
    model: str
    reference: str
    quantity: str
    value: float | None
    reference_value: float | None
    sigma: float | None  # the error the verdict is judged against (judged_error), absolute

    @property
    def error(self) -> float | None:
        if self.value is None or self.reference_value is None:
            return None
        return abs(self.value - self.reference_value)

    @property
    def relative(self) -> float | None:
        if self.value is None or not self.reference_value:  # None: no error (as .error); 0: no relative one
            return None
        return (self.value - self.reference_value) / abs(self.reference_value)


@dataclass(frozen=True)
class Verdict:
    """Which of two models of one engine is closer to a particle engine in one quantity, by readings.closer."""

    engine: str
    reference: str
    quantity: str
    a: str
    b: str
    error_a: float | None
    error_b: float | None
    sigma: float | None
    ranking: Ranking

    @property
    def sentence(self) -> str:
        A, B = self.a.upper(), self.b.upper()
        return {
            "a": f"{A} closer than {B}",
            "b": f"{B} closer than {A}",
            "indistinguishable": f"{A} and {B} not told apart",
            "undecided": f"{A} against {B} undecided",
        }[self.ranking]


def verdicts(deviations: Sequence[Deviation]) -> list[Verdict]:
    """Every pair of models of one engine against one reference in one quantity, ranked by the report's rule
    (readings.closer on the values, the continuum's own error taken as 0)."""
    groups: dict[tuple[str, str, str], list[Deviation]] = {}
    for d in deviations:
        groups.setdefault((d.engine, d.reference, d.quantity), []).append(d)
    out = []
    for (engine, reference, quantity), devs in groups.items():
        for i, da in enumerate(devs):
            for db in devs[i + 1 :]:
                # readings.closer: the DEM's side of the two models' midpoint; a model value None (no steady
                # state) counts against that model
                out.append(
                    Verdict(
                        engine,
                        reference,
                        quantity,
                        da.model,
                        db.model,
                        da.error,
                        db.error,
                        da.sigma,
                        closer(da.reference_value, da.sigma, da.value, db.value),
                    )
                )
    return out


@dataclass(frozen=True)
class Comparison:
    scene: sc._Scene
    numerics: Numerics
    engines: tuple[str, ...]
    models: tuple[str, ...]
    columns: tuple[Column, ...]
    deviations: tuple[Deviation, ...]
    verdicts: tuple[Verdict, ...]
    #: what the columns cannot give and why (a quantity an engine's output lacks, an error bar it has no blocks for)
    notes: tuple[str, ...] = ()

    @property
    def failed(self) -> bool:
        return any(c.failed for c in self.columns)

    def column(self, engine: str, model: str | None = None) -> Column:
        return next(c for c in self.columns if c.engine == engine and c.model == model)

    def wall_s(self) -> dict[str, float]:
        """Each engine's wall time, its models' runs together."""
        out: dict[str, float] = {}
        for c in self.columns:
            out[c.engine] = out.get(c.engine, 0.0) + c.wall_s
        return out

    def to_dict(self) -> dict[str, Any]:
        return {
            "scene": self.scene.NAME,
            "identity": self.scene.identity(
                [self.numerics.model, self.numerics.foam, self.numerics.dem_for(self.scene)]
            ),
            "fields": self.scene.to_dict(),
            "derived": self.scene.derived(),
            "model_options": self.numerics.model.to_dict(),
            "foam_numerics": self.numerics.foam.to_dict(),
            "dem_numerics": self.numerics.dem_for(self.scene).to_dict(),
            "engines": list(self.engines),
            "models": list(self.models),
            "columns": [
                {
                    "engine": c.engine,
                    "model": c.model,
                    "values": c.values,
                    "errors": c.errors,
                    "steady": c.steady,
                    "wall_s": c.wall_s,
                    "note": c.note,
                    "failed": c.failed,
                }
                for c in self.columns
            ],
            "deviations": [
                {
                    "engine": d.engine,
                    "model": d.model,
                    "reference": d.reference,
                    "quantity": d.quantity,
                    "value": d.value,
                    "reference_value": d.reference_value,
                    "error": d.error,
                    "relative": d.relative,
                    "sigma": d.sigma,
                }
                for d in self.deviations
            ],
            "verdicts": [
                {
                    "engine": v.engine,
                    "reference": v.reference,
                    "quantity": v.quantity,
                    "a": v.a,
                    "b": v.b,
                    "error_a": v.error_a,
                    "error_b": v.error_b,
                    "sigma": v.sigma,
                    "ranking": v.ranking,
                    "sentence": v.sentence,
                }
                for v in self.verdicts
            ],
            "notes": list(self.notes),
            "wall_s": self.wall_s(),
            "failed": self.failed,
        }


# ------------------------------------------------------------------ the engines
def _num(x: Any) -> float | None:
    try:
        x = float(x)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


def _forms(m: sc.ContinuumModel) -> tuple[closures.G0Form, closures.MuForm, closures.KForm]:
    """The model's closure forms as the theory's literals (ContinuumModel checked them against its choices)."""
    return cast("closures.G0Form", m.g0_form), cast("closures.MuForm", m.mu_form), cast("closures.KForm", m.k_form)


def _granular(scene: sc._Scene, m: sc.ContinuumModel) -> closures.Granular:
    from pydriver.theory.closures import Granular

    g0_form, mu_form, _ = _forms(m)
    return Granular(d=scene.d, rho=scene.rho, e=scene.e, g0_form=g0_form, mu_form=mu_form)


def run_theory(scene: sc._Scene, model: str, numerics: Numerics) -> Column:
    """The closures' answer for one model: simple_shear, the plane-shear BVP, or the cooling ODE."""
    from pydriver.theory import homogeneous

    m = numerics.model
    if model == "ekt" and m.ekt_form != sc.specs(sc.ContinuumModel)["ekt_form"].default:
        raise ParameterError("ekt_form", m.ekt_form, "sedfoam with engine theory (its closures take no other form)")
    theory_model = cast("homogeneous.Model", model)  # the theory's models (simple_shear, the BVP, cooling check it)
    g0_form, mu_form, k_form = _forms(m)
    start = time.perf_counter()
    values: dict[str, float | None] = {q: None for q, _ in QUANTITIES[scene.NAME]}
    note: str | None = None
    steady: bool | None = True
    raw: dict[str, Any] = {}
    if isinstance(scene, sc.SimpleShearScene):
        state = homogeneous.simple_shear(
            scene.phi,
            scene.e,
            theory_model,
            tau=scene.tau if model == "mkt" else None,
            g0_form=g0_form,
            mu_form=mu_form,
            k_form=k_form,
        )
        raw, steady = state.as_dict(), state.steady
        values.update(T_star=state.T_star, p_star=state.p_star, mu=state.mu)
        note = None if state.steady else state.reason
    elif isinstance(scene, sc.PlaneShearScene):
        from pydriver.theory import plane_shear_bvp as bvp

        case = bvp.PlaneShearCase(
            mat=_granular(scene, m),
            model=theory_model,
            t_c=scene.t_dem if model == "mkt" else 0.0,
            H=scene.H,
            U=scene.U,
            phi_mean=scene.mean_phi,
            specularity=m.specularity,
            e_wall=m.e_wall,
            wall_form=cast("walls.WallForm", m.wall_form),  # ContinuumModel's choices: walls.WALL_FORMS
            energy_bc=cast("EnergyBC", m.flux_form),  # and plane_shear_bvp.ENERGY_BCS
            k_form=k_form,
        )
        sol = bvp.solve(case)
        steady = sol.converged
        raw = {"status": sol.status, "message": sol.message, "P": sol.P, "S": sol.S}
        if sol.converged:
            scale = (scene.gammadot * scene.d) ** 2
            values.update(
                T_star=sol.T_core / scale,
                p_star=sol.P / (scene.rho * scale),
                mu=sol.S / sol.P,
                phi_core=sol.phi_core,
                T_core=sol.T_core,
                slip=sol.slip_velocity,
            )
        else:
            note = f"no solution: {sol.status}: {sol.message}"
    else:
        assert isinstance(scene, sc.CoolingScene)
        t_end = cooling_time(scene, numerics.dem_for(scene))
        hist = homogeneous.cooling(
            scene.phi,
            _granular(scene, m),
            scene.T0,
            t_end,
            theory_model,
            t_c=scene.t_dem if model == "mkt" else 0.0,
            k_form=k_form,
        )
        values["T_ratio"] = float(hist.T[-1]) / scene.T0
        steady = None
        raw = {"t_end": t_end, "t_E0": hist.t_E0, "T_end": float(hist.T[-1])}
    return Column(
        "theory", model, {k: _num(v) for k, v in values.items()}, {}, steady, time.perf_counter() - start, note, raw=raw
    )


def cooling_time(scene: sc.CoolingScene, dem: sc.DemNumerics) -> float:
    """The cooling comparison's end time, s: the DEM's run length (time, else time_tE initial collision times)."""
    return dem.time if dem.time > 0 else dem.time_tE * scene.t_E0


def foam_inputs(scene: sc._Scene, model: str, numerics: Numerics) -> tuple[sc.ContinuumModel, sc.FoamNumerics]:
    """The ContinuumModel (this model) and FoamNumerics of one granularFoam run; a cooling run ends at the
    comparison's time (the DEM's run length) unless end_time is given."""
    foam = numerics.foam
    if isinstance(scene, sc.CoolingScene) and foam.end_time is None:
        foam = foam.with_(end_time=cooling_time(scene, numerics.dem_for(scene)))
    return numerics.model.with_(model=model), foam


def foam_parameters(scene: sc._Scene, model: str, numerics: Numerics) -> dict[str, Any]:
    """granularFoam's case parameters of this scene (pydriver.foam.scenes.case_parameters: the OpenFOAM path's
    own mapping of the one scene), validated: ParameterError by name."""
    from pydriver.foam import scenes as foam_scenes

    return dict(foam_scenes.case_parameters(scene, *foam_inputs(scene, model, numerics)))


def run_openfoam(scene: sc._Scene, model: str, numerics: Numerics, case: Path) -> Column:
    """granularFoam on the scene, one model (pydriver.foam.command.run_scene_object: `pydriver run`'s run_scene
    on the case parameters of case_parameters)."""
    from pydriver.foam import command as foam_command

    start = time.perf_counter()
    out = foam_command.run_scene_object(
        scene, *foam_inputs(scene, model, numerics), case=case, show_progress=False, force=True
    )
    wall = time.perf_counter() - start
    values: dict[str, float | None] = {q: None for q, _ in QUANTITIES[scene.NAME]}
    if isinstance(scene, sc.SimpleShearScene):
        values.update(T_star=out.get("T_star"), p_star=out.get("p_star"), mu=out.get("mu"))
    elif isinstance(scene, sc.PlaneShearScene):
        scale = (scene.gammadot * scene.d) ** 2
        T_core = _num(out.get("T_core"))
        P = core_pressure(Path(out["case"]), scene.H) if out.get("case") else None
        values.update(
            phi_core=out.get("phi_core"),
            T_core=T_core,
            slip=out.get("slip"),
            T_star=None if T_core is None else T_core / scale,
            p_star=None if P is None else P / (scene.rho * scale),
        )  # mu: no shear-stress field
    else:
        assert isinstance(scene, sc.CoolingScene)
        T_end = _num(out.get("T_end"))
        values["T_ratio"] = None if T_end is None else T_end / scene.T0
    steady = out.get("steady")
    note = None if steady in (True, None) else (out.get("reason") or out.get("message") or "not steady")
    return Column("openfoam", model, {k: _num(v) for k, v in values.items()}, {}, steady, wall, note, raw=out)


def core_pressure(case: Path, H: float) -> float | None:
    """granularFoam's granular pressure p (Pa) at mid-gap of a plane-shear case, from its written field p
    (pydriver.foam.read; uniform across the gap at a steady state); None where the case has no p field."""
    import numpy as np

    from pydriver.foam import read as foam_read

    try:
        fields = foam_read.read_fields(case)
    except (OSError, ValueError, KeyError):
        return None
    if fields.p is None:
        return None
    order = np.argsort(fields.centres[:, 1])
    return _num(float(np.interp(0.5 * H, fields.centres[order, 1], np.asarray(fields.p, float)[order])))


#: what an engine's output cannot give, said in the comparison's notes when that engine's column is in it
MISSING = {
    ("openfoam", "plane-shear"): "openfoam: mu not given in plane shear (granularFoam writes no "
    "shear-stress field; p* is its field p at mid-gap)",
    ("dem", "plane-shear"): "dem: the wall slip has no error bar (the DEM's plane-shear output keeps its "
    "profile averaged over the window, not per block): no verdict on slip",
    ("lammps", "plane-shear"): "lammps: the wall slip has no error bar (the profile is averaged over the "
    "window, not per block): no verdict on slip",
}


def dem_parameters(scene: sc._Scene, numerics: Numerics) -> Any:
    """The DEM's scene dataclass for this scene: dem.scenes.from_scene (the DEM's own mapping)."""
    import dem.scenes as dem_scenes

    return dem_scenes.from_scene(scene, numerics.dem_for(scene))


def run_particles(
    scene: sc._Scene, engine: str, numerics: Numerics, out: Path | None, progress: bool = False
) -> Column:
    """The bundled DEM (dem.run) or LAMMPS (dem.lammps.run) on the scene; progress: the engine's own lines on
    stderr."""
    import dem

    p = dem_parameters(scene, numerics)
    start = time.perf_counter()
    if engine == "lammps":
        from dem import lammps

        res = lammps.run(p, out=out, processes=numerics.dem_for(scene).processes, progress=progress)
    else:
        res = dem.run(p, out=out, progress=progress)
    wall = time.perf_counter() - start
    return particle_column(scene, engine, res, wall)


def particle_column(scene: sc._Scene, engine: str, res: Any, wall_s: float) -> Column:
    """A particle run's values and statistical errors (absolute) by QUANTITIES name."""
    values: dict[str, float | None] = {q: None for q, _ in QUANTITIES[scene.NAME]}
    errors: dict[str, float | None] = dict(values)
    drift: dict[str, float | None] = {}
    trend = _num((res.info.get("steady_detail") or {}).get("trend"))
    if isinstance(scene, sc.CoolingScene):
        values["T_ratio"], errors["T_ratio"] = res.T_star, res.T_star_err
        steady = None
    else:
        steady = bool(res.steady)
        values.update(p_star=res.p_star, mu=res.tau_star / res.p_star if res.p_star else None)
        errors["p_star"] = res.p_star_err
        if res.p_star and res.tau_star:
            errors["mu"] = abs(res.tau_star / res.p_star) * math.hypot(
                res.tau_star_err / res.tau_star, res.p_star_err / res.p_star
            )
        if isinstance(scene, sc.SimpleShearScene):
            values["T_star"], errors["T_star"] = res.T_star, res.T_star_err
            drift["T_star"] = None if trend is None else abs(trend)
        else:
            from pydriver.study.comparison import Profile, dem_wall_slip

            assert isinstance(scene, sc.PlaneShearScene)
            prof = Profile(res.profiles["y"], res.profiles["ux"], res.profiles["T"], res.profiles["phi"])
            core = prof.core(scene.H)
            scale = (scene.gammadot * scene.d) ** 2
            core_err = None if _num(res.T_star_err) is None else math.sqrt(2.0) * res.T_star_err
            values.update(
                T_star=core["T_core"] / scale,
                T_core=core["T_core"],
                phi_core=core["phi_core"],
                slip=dem_wall_slip(prof, scene.U, scene.H),
            )
            errors.update(T_star=core_err, T_core=None if core_err is None else core_err * scale)
            drift.update(
                T_star=None if trend is None else abs(trend), T_core=None if trend is None else abs(trend) * scale
            )
    return Column(
        engine,
        None,
        {k: _num(v) for k, v in values.items()},
        {k: _num(v) for k, v in errors.items()},
        steady,
        wall_s,
        None if steady in (True, None) else "not shown steady by its test",
        drift=drift,
        raw=res.summary(),
    )


# ------------------------------------------------------------------ the comparison
def deviations_of(columns: Sequence[Column], quantities: Iterable[str]) -> list[Deviation]:
    """Each continuum column's error against each particle column, with the error the verdict is judged
    against: the particle run's statistical error where it passed its steady test, else the larger of that
    and its drift (readings.judged_error; None where no drift is measured: the verdict is then undecided)."""
    out = []
    names = list(quantities)
    for ref in (c for c in columns if c.engine in PARTICLE_ENGINES and not c.failed):
        for col in (c for c in columns if c.engine in CONTINUUM_ENGINES and not c.failed):
            for q in names:
                steady = True if ref.steady is None else ref.steady
                sigma = judged_error(ref.errors.get(q), steady, ref.drift.get(q))
                out.append(
                    Deviation(col.engine, col.model or "", ref.engine, q, col.values.get(q), ref.values.get(q), sigma)
                )
    return out


def check(scene: sc._Scene, engines: Sequence[str], models: Sequence[str]) -> None:
    """Refuse, by name and before anything runs, an engine the scene has no run on."""
    for engine in engines:
        if engine not in ENGINES:
            raise ParameterError("engines", engine, "one of " + ", ".join(ENGINES))
        if engine not in SUPPORTED[scene.NAME]:
            raise ParameterError(
                "engines",
                engine,
                f"one of {', '.join(SUPPORTED[scene.NAME])} for scene {scene.NAME} (not supported there)",
            )
    for model in models:
        if model not in MODELS:
            raise ParameterError("model-set", model, "one of " + ", ".join(MODELS))


#: ContinuumModel's fields the closures (engine theory) take, by scene; granularFoam's are foam.scenes.MODEL_KEYS
THEORY_MODEL_KEYS = {
    "simple-shear": ("g0_form", "mu_form", "k_form"),
    "cooling": ("g0_form", "mu_form", "k_form"),
    "plane-shear": ("g0_form", "mu_form", "k_form", "specularity", "e_wall", "wall_form", "flux_form"),
}


def numerics_users(scene_name: str) -> dict[tuple[str, str], tuple[str, ...]]:
    """(owner, key) -> the engines that take it for this scene, for every field of the ContinuumModel
    ("model"), FoamNumerics ("foam") and DemNumerics ("dem"); an empty tuple: no engine does (cells in a
    one-cell scene, strain in plane shear). The cooling's run length (dem.time, dem.time_tE) is every
    engine's: the continuum engines integrate to the DEM's end time."""
    import dem.scenes as dem_scenes
    from pydriver.foam import scenes as foam_scenes

    dem_keys = set(dem_scenes.SCENES[scene_name].numerics_keys())
    users: dict[tuple[str, str], tuple[str, ...]] = {}
    for key in sc.specs(sc.ContinuumModel):
        users[("model", key)] = tuple(
            e
            for e, keys in (("theory", THEORY_MODEL_KEYS[scene_name]), ("openfoam", foam_scenes.MODEL_KEYS[scene_name]))
            if key in keys
        )
    for key in sc.specs(sc.FoamNumerics):
        users[("foam", key)] = ("openfoam",) if key in foam_scenes.NUMERICS_KEYS[scene_name] else ()
    for key in sc.specs(sc.DemNumerics):
        if key == "processes":
            users[("dem", key)] = ("lammps",)
        elif scene_name == "cooling" and key in ("time", "time_tE"):
            users[("dem", key)] = ("theory", "openfoam", "dem")
        else:
            users[("dem", key)] = ("dem", "lammps") if key in dem_keys else ()
    return users


def check_numerics(scene: sc._Scene, engines: Sequence[str], numerics: Numerics) -> None:
    """Refuse, by name and before anything runs, a setting of the numerics (one that differs from its default)
    that none of the engines compared takes: a key of an engine left out (cells without openfoam), or one no
    engine takes for this scene (strain in plane shear). An unknown key is refused earlier (split_sets)."""
    users = numerics_users(scene.NAME)
    dem_default = (sc.DemNumerics(), sc.DemNumerics.for_scene(scene.NAME))
    given = [
        ("model", k, v)
        for k, v in numerics.model.to_dict().items()
        if k != "model" and v != sc.specs(sc.ContinuumModel)[k].default
    ]
    given += [("foam", k, v) for k, v in numerics.foam.to_dict().items() if v != sc.specs(sc.FoamNumerics)[k].default]
    given += [
        ("dem", k, v)
        for k, v in numerics.dem_for(scene).to_dict().items()
        if all(v != getattr(d, k) for d in dem_default)
    ]
    for owner, key, value in given:
        takers = users[(owner, key)]
        if set(takers) & set(engines):
            continue
        name = key if len(_owners(key, type(scene))) == 1 else f"{owner}.{key}"
        where = f"it is {' and '.join(takers)}'s" if takers else f"no engine takes it in scene {scene.NAME}"
        raise ParameterError(name, value, f"a setting of an engine compared ({', '.join(engines)}): {where}")


def prepare(scene: sc._Scene, engines: Sequence[str], models: Sequence[str], numerics: Numerics) -> None:
    """Every engine's input built and checked before anything runs: a bad value is refused by name (exit 2)."""
    for engine in engines:
        if engine == "openfoam":
            for model in models:
                foam_parameters(scene, model, numerics)
        elif engine in PARTICLE_ENGINES:
            dem_parameters(scene, numerics)  # built: the numerics and the DEM's rules checked
        elif engine == "theory" and "ekt" in models:
            default = sc.specs(sc.ContinuumModel)["ekt_form"].default
            if numerics.model.ekt_form != default:
                raise ParameterError(
                    "ekt_form",
                    numerics.model.ekt_form,
                    f"{default} with engine theory (its closures take no other form)",
                )


def compare(
    scene: sc._Scene,
    engines: Sequence[str] = DEFAULT_ENGINES,
    models: Sequence[str] = MODELS,
    numerics: Numerics | None = None,
    out: str | Path | None = None,
    progress: Any = None,
) -> Comparison:
    """Run `scene` on each engine (each model of `models` on the continuum engines) and compare.

    out: a folder for the OpenFOAM cases (out/openfoam-MODEL) and the particle runs' files (out/dem,
    out/lammps); None: a temporary folder for the cases, no particle files. A run that fails is a column with
    failed=True and its one-line reason; the others still run. progress: a callable taking a line, or None."""
    import tempfile

    numerics = numerics or Numerics()
    engines, models = tuple(engines), tuple(models)
    check(scene, engines, models)
    check_numerics(scene, engines, numerics)
    say = progress or (lambda _line: None)
    prepare(scene, engines, models, numerics)
    columns: list[Column] = []
    with tempfile.TemporaryDirectory(prefix="pydriver-compare-") as tmp:
        root = Path(out) if out is not None else Path(tmp)
        for engine in engines:
            runs = [(engine, m) for m in models] if engine in CONTINUUM_ENGINES else [(engine, None)]
            for eng, model in runs:
                label = eng if model is None else f"{eng} {model.upper()}"
                say(f"compare: {label} ...")
                start = time.perf_counter()
                try:
                    if eng == "theory":
                        assert model is not None  # a continuum engine's run has its model (runs above)
                        col = run_theory(scene, model, numerics)
                    elif eng == "openfoam":
                        assert model is not None
                        col = run_openfoam(scene, model, numerics, root / f"openfoam-{model}")
                    else:
                        col = run_particles(
                            scene, eng, numerics, None if out is None else root / eng, progress=progress is not None
                        )
                except ParameterError:
                    raise  # bad input: refused, as the command's exit 2
                except (RuntimeError, OSError, ValueError) as exc:  # the solver's, LAMMPS's, a full disk
                    col = Column(
                        eng,
                        model,
                        {q: None for q, _ in QUANTITIES[scene.NAME]},
                        {},
                        None,
                        time.perf_counter() - start,
                        f"failed: {' '.join(str(exc).split())}",
                        failed=True,
                    )
                say(f"compare: {label}: {col.wall_s:.1f} s")
                columns.append(col)
    devs = deviations_of(columns, [q for q, _ in QUANTITIES[scene.NAME]])
    notes = tuple(MISSING[(e, scene.NAME)] for e in engines if (e, scene.NAME) in MISSING)
    return Comparison(scene, numerics, engines, models, tuple(columns), tuple(devs), tuple(verdicts(devs)), notes)


# ------------------------------------------------------------------ text
def scene_table(scene: sc._Scene) -> str:
    """The scene's fields and derived quantities with their units, one per line."""
    info = scene.describe()
    lines = [f"scene {scene.NAME} (identity {info['identity']})", "", f"{'field':<16} {'value':>14}  {'unit':<9} doc"]
    for name, f in info["fields"].items():
        value = f["value"]
        shown = "-" if value is None else (format(value, ".6g") if isinstance(value, float) else str(value) or "''")
        mark = "" if value == f["default"] else " *"
        lines.append(f"{name:<16} {shown:>14}  {f['unit']:<9} {f['doc']}{mark}")
    lines += ["", f"{'derived':<16} {'value':>14}  {'unit':<9} doc"]
    for name, d in info["derived"].items():
        value = d["value"]
        shown = "-" if value is None else (format(value, ".6g") if isinstance(value, float) else str(value))
        lines.append(f"{name:<16} {shown:>14}  {d['unit']:<9} {d['doc']}")
    lines += ["", "where each engine starts (docs/model.md section 14)"]
    lines += [f"{engine:<16} {text}" for engine, text in info["starts"].items()]
    lines.append("")
    lines.append("* differs from the default")
    return "\n".join(lines)


def comparison_table(c: Comparison) -> str:
    """The columns side by side, each model's error against each particle engine, the verdicts, wall times."""
    qs = QUANTITIES[c.scene.NAME]
    cols = list(c.columns)
    cells = [[_cell(col, q) for q, _ in qs] + [fmt(col.wall_s)] for col in cols]
    widths = [max(len(col.label), *(len(x) for x in cell)) + 2 for col, cell in zip(cols, cells)]
    lines = [
        f"{c.scene.NAME} (scene {c.scene.identity()}): "
        + ", ".join(f"{k} = {v:g}" if isinstance(v, float) else f"{k} = {v}" for k, v in _headline(c.scene).items())
    ]
    lines.append("")
    lines.append(f"{'':<10}" + "".join(f"{col.label:>{w}}" for col, w in zip(cols, widths)))
    for i, (q, _unit) in enumerate(list(qs) + [("wall s", "s")]):
        lines.append(f"{q:<10}" + "".join(f"{cell[i]:>{w}}" for cell, w in zip(cells, widths)))
    for col in cols:
        if col.note:
            lines.append(f"  {col.label}: {col.note}")
    for note in c.notes:
        lines.append(f"  {note}")
    if c.deviations:
        lines += [
            "",
            "error against the particle run, (model - reference)/reference; sigma: the error the verdict "
            "is judged against, relative (the block error; for a run not shown steady its drift where "
            "larger, else -)",
        ]
        for ref in dict.fromkeys(d.reference for d in c.deviations):
            for q, _ in qs:
                devs = [d for d in c.deviations if d.reference == ref and d.quantity == q]
                if all(d.reference_value is None for d in devs):
                    continue
                rv = devs[0].reference_value
                sig = devs[0].sigma
                rel_sig = None if sig is None or not rv else sig / abs(rv)
                for engine in dict.fromkeys(d.engine for d in devs):
                    parts = ", ".join(f"{d.model.upper()} {_pct(d.relative)}" for d in devs if d.engine == engine)
                    lines.append(f"  {q} vs {ref} (sigma {_pct(rel_sig, signed=False)}), {engine}: {parts}")
        lines += [
            "",
            "verdict (a model is called closer only where the particle value lies more than 2 sigma from "
            "the two models' midpoint, on its side):",
        ]
        for ref in dict.fromkeys(v.reference for v in c.verdicts):
            for q, _ in qs:
                vs = [
                    v
                    for v in c.verdicts
                    if v.reference == ref and v.quantity == q and not (v.error_a is None and v.error_b is None)
                ]
                for engine in dict.fromkeys(v.engine for v in vs):
                    lines.append(
                        f"  {q} vs {ref}, {engine}: " + "; ".join(v.sentence for v in vs if v.engine == engine)
                    )
    lines.append("")
    lines.append("wall time: " + ", ".join(f"{k} {v:.3g} s" for k, v in c.wall_s().items()))
    return "\n".join(lines)


def _cell(col: Column, q: str) -> str:
    v, err = col.values.get(q), col.errors.get(q)
    return fmt(v, ".4g") if err is None else f"{fmt(v, '.4g')} +- {fmt(err, '.2g')}"


def _pct(x: float | None, signed: bool = True) -> str:
    if x is None or not math.isfinite(x):
        return "-"
    return f"{100 * x:+.1f} %" if signed else f"{100 * x:.1f} %"


def _headline(scene: sc._Scene) -> dict[str, Any]:
    keys = {
        "simple-shear": ("phi", "e", "kstar_value", "particles"),
        "plane-shear": ("mean_phi", "e", "kstar_value", "n_particles", "U", "H"),
        "cooling": ("phi", "e", "tc_tE0_value", "particles"),
    }[scene.NAME]
    return {k: getattr(scene, k) for k in keys}


# ------------------------------------------------------------------ the commands (pydriver.cli parses)
def _strict(value: Any) -> Any:
    """JSON-safe: NaN and inf become null, tuples lists, numpy scalars numbers."""
    if isinstance(value, dict):
        return {str(k): _strict(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_strict(v) for v in value]
    if isinstance(value, bool) or value is None or isinstance(value, (str, int)):
        return value
    try:
        x = float(value)
    except (TypeError, ValueError):
        return str(value)
    return x if math.isfinite(x) else None


def show_command(name: str, sets: Sequence[str], as_json: bool) -> int:
    """`pydriver scene show NAME [--set KEY=VALUE ...] [--json]`: bad keys and values raise ParameterError."""
    import json

    if name not in sc.SCENES:
        raise ParameterError("scene", name, "one of " + ", ".join(sc.SCENES))
    cls = sc.SCENES[name]
    values: dict[str, Any] = {}
    for item in sets:
        if "=" not in item:
            raise ParameterError("--set", item, "KEY=VALUE")
        key, text = (part.strip() for part in item.split("=", 1))
        values[key] = cls.parse(key, text)
    scene = cls.from_dict(values)
    print(json.dumps(_strict(scene.describe()), allow_nan=False) if as_json else scene_table(scene))
    return 0


def compare_command(
    name: str, engines: str, model_set: str, sets: Sequence[str], out: str | None, as_json: bool
) -> int:
    """`pydriver compare`: 0 done, 1 an engine's run failed (its column says why); bad input is ParameterError."""
    import json
    import sys

    from pydriver.arguments import EXIT_FAILED

    scene, numerics = split_sets(name, sets)
    result = compare(
        scene,
        parse_engines(engines),
        parse_models(model_set),
        numerics,
        out=out,
        progress=None if as_json else (lambda line: print(line, file=sys.stderr, flush=True)),
    )
    print(json.dumps(_strict(result.to_dict()), allow_nan=False) if as_json else comparison_table(result))
    return EXIT_FAILED if result.failed else 0
