"""How each kind of sweep case is run: the closures (theory), the bundled DEM, the OpenFOAM solver.

A backend names its allowed parameter keys and runs one case into a result dictionary; the sweep
machinery (pydriver.study.sweeps) owns resumption, atomic results and the table.

Every backend takes the material keys (pydriver.theory.material): a size distribution (psd, psd_d50,
psd_spread, psd_table), which the DEM samples and the continuum replaces by its Sauter mean d32, and the
air around the particles (gas_T, gas_p). Every case's outputs carry the distribution's diameters
(psd_*) when one is given, and the dry-granular check (gas_*) at the temperature the case reached.
"""

from __future__ import annotations

import copy
import math
import shutil
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol, cast

from pydriver.atomic import write_csv_atomic
from pydriver.theory import material
from pydriver.theory.validation import PHI_MAX, ParameterError, check_range

if TYPE_CHECKING:
    from dem.scenes import Common

PSD_KEYS = {
    "psd": "size distribution: lognormal | ggs | table (pydriver.theory.material)",
    "psd_d50": "mass median diameter of the psd, m",
    "psd_spread": "lognormal s | ggs exponent m",
    "psd_table": "CSV of d (m), passing (cumulative mass fraction)",
}
GAS_KEYS = {
    "gas": "air (default) | none: the gas between the particles, none for vacuum or reduced units",
    "gas_T": "air temperature, K (dry-granular check; default 293.15)",
    "gas_p": "air pressure, Pa (dry-granular check; default 101325)",
}


def _continuum_sizes(params: dict[str, Any]) -> dict[str, Any]:
    """Replace a psd by its Sauter mean d32 (the continuum's one d); return the psd record for the outputs."""
    psd = str(params.pop("psd", "none"))
    keys = (params.pop("psd_d50", 0.0), params.pop("psd_spread", 0.0), params.pop("psd_table", ""))
    if psd == "none":
        return {}
    if "d" in params:
        raise ParameterError(
            "d", params["d"], "left out with a psd: the continuum's d is the distribution's Sauter mean"
        )
    summary = material.describe(material.SizeDistribution(psd, float(keys[0]), float(keys[1]), str(keys[2])))
    if not summary.single_d:
        warnings.warn(summary.note, stacklevel=2)
    params["d"] = summary.d32
    return summary.as_dict()


def _scene_default(scene: str, key: str) -> Any:
    """The default of a scene's field (pydriver.theory.scene): what every engine takes where the case leaves it out."""
    from pydriver.theory import scene as sc

    return sc.specs(sc.SCENES[scene])[key].default


def _warned(check: dict[str, Any]) -> dict[str, Any]:
    """A dry-granular check's outputs, warned about (once per sweep's summary) when the gas matters."""
    if check.get("gas_matters"):
        warnings.warn(material.GAS_WARNING, stacklevel=2)
    return check


def check_text(where: str, values: tuple[Any, ...]) -> None:
    """Refuse a string value with a control character (a NUL byte, a newline): no file name, dictionary entry
    or command argument can carry it, and the error would come from deep inside a run, naming nothing."""
    for value in values:
        if isinstance(value, str) and any(ord(c) < 32 or ord(c) == 127 for c in value):
            raise ParameterError(where, value, "a number, or a string without control characters (NUL, newline, tab)")


def _number(
    key: str, value: Any, low: float = 0.0, low_open: bool = True, high: float = math.inf, high_open: bool = True
) -> None:
    """A sweep value that must be a finite number in an interval (a string "0.9" is not one): else a
    ParameterError naming the key, before any case runs."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(key, value, "a number (not a string)")
    check_range(key, value, low, high, low_open, high_open)


def _check_gas(params: dict[str, Any]) -> None:
    for key in ("gas_T", "gas_p"):
        if key in params:
            _number(key, params[key])


@dataclass(frozen=True)
class Built:
    """What a backend builds from one case's parameters, once, at the sweep's check step: the scene model's
    objects (pydriver.theory.scene: the scene and its numerics, each validated at construction), the case's
    identity (`scene.identity(numerics)`, the key by which the report finds the run) and what the run takes
    (the DEM's dataclass, granularFoam's case parameters). `notes`: warnings of the build (a broad psd), issued
    again by the run so that the case's record carries them."""

    identity: str | None
    scene: Any = None
    numerics: Any = None
    run_input: Any = None
    engine: str = ""
    processes: int = 1
    gas: tuple[float, float] | None = None
    sizes: tuple[tuple[str, Any], ...] = ()
    notes: tuple[str, ...] = ()


class Backend(Protocol):
    """How one kind of case is run: its allowed parameter keys and the run itself.

    Optionally `build(scene, model, params) -> Built`: the case's objects, validated once, refusing a bad value
    by name (the sweep's check step calls it for every case before any runs; `run(..., built=...)` then uses
    them); without it, `validate(scene, model, params)`.
    Optionally `resumable(scene, model, params, case_dir) -> bool`: whether the folder of an interrupted
    attempt holds what `run` continues from (then it is kept, not cleared)."""

    name: str

    def keys(self, scene: str, model: str) -> dict[str, str]: ...

    def run(self, scene: str, model: str, params: dict[str, Any], case_dir: Path) -> dict[str, Any]: ...


class TheoryBackend:
    """The closures' answer for the homogeneous scenes: seconds for a whole sweep, no OpenFOAM needed."""

    name = "theory"
    _SHEAR = {
        "phi": "solid fraction",
        "e": "restitution",
        "kstar": "k_n/(rho d^3 gammadot^2)",
        "tc_gammadot": "gammadot t_c",
        "g0_form": "torquato|carnahan-starling",
        "mu_form": "gd99|mfix",
        "k_form": "exponential|luding|luding-printed",
        "d": "diameter, m (only for the gas check: T* does not depend on it)",
        "rho": "density, kg/m^3 (gas check)",
        "gammadot": "shear rate, 1/s (gas check)",
    }
    _COOLING = {
        "phi": "solid fraction",
        "e": "restitution",
        "d": "diameter, m",
        "rho": "density, kg/m^3",
        "T0": "initial temperature, m^2/s^2 (default the scene's, 1e-4)",
        "t_end": "end time, s",
        "kn": "normal stiffness N/m",
        "tc": "contact time, s",
        "k_form": "K form",
    }

    def keys(self, scene: str, model: str) -> dict[str, str]:
        if scene == "simple-shear":
            return {**self._SHEAR, **PSD_KEYS, **GAS_KEYS}
        if scene == "cooling":
            return {**self._COOLING, **PSD_KEYS, **GAS_KEYS}
        return {}

    def validate(self, scene: str, model: str, params: dict[str, Any]) -> None:
        """Every value's kind and range before any case of the sweep runs, as the other backends check theirs
        (a nan in a list, or e = "0.9", would otherwise reach the closures)."""
        from pydriver.theory.closures import G0_FORMS, K_FORMS, MU_FORMS

        if model == "dem":
            raise ParameterError("model", model, "kt, mkt or ekt with the theory backend")
        choices = {
            "g0_form": G0_FORMS,
            "mu_form": MU_FORMS,
            "k_form": K_FORMS,
            "gas": ("air", "none"),
            "psd": material.PSD_FORMS,
            "psd_table": None,
        }
        for key, value in params.items():
            if key in choices:
                allowed = choices[key]
                if allowed is not None and value not in allowed:
                    raise ParameterError(key, value, "one of " + ", ".join(allowed))
            elif key == "phi":
                _number(key, value, high=PHI_MAX)
            elif key == "e":
                _number(key, value, high=1.0, high_open=False)
            elif key in ("tc", "psd_d50", "psd_spread"):
                _number(key, value, low_open=False)
            else:
                _number(key, value)
        params = dict(params)
        material.parse_gas(params)
        _continuum_sizes(params)

    def build(self, scene: str, model: str, params: dict[str, Any]) -> Built:
        """The checks of `validate`, and the identity of the scene the closures answer (None where the keys
        are not a scene's: the theory takes a few of its own, tc_gammadot)."""
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # a broad psd: warned about by the run, recorded with the case
            self.validate(scene, model, params)
        return Built(theory_identity(scene, model, params))

    def run(
        self, scene: str, model: str, params: dict[str, Any], case_dir: Path, built: Built | None = None
    ) -> dict[str, Any]:
        params = dict(params)
        gas = material.parse_gas(params)
        sizes = _continuum_sizes(params)
        out = self._run(scene, model, params, case_dir)
        d, rho = float(params.get("d", 0.008)), float(params.get("rho", 2700.0))
        if scene == "simple-shear":
            T_star = out.get("T_star")
            T = None if T_star is None else T_star * (float(params.get("gammadot", 1.0)) * d) ** 2
        else:
            T = out["T_end"]  # the coldest state of the run: where the gas weighs most
        return {**out, **sizes, **_warned(material.gas_outputs(d, rho, params["phi"], params["e"], T, gas))}

    def _run(self, scene: str, model: str, params: dict[str, Any], case_dir: Path) -> dict[str, Any]:
        from pydriver.theory import closures, homogeneous

        if model == "dem":
            raise ParameterError("model", model, "kt, mkt or ekt with the theory backend")
        theory_model = cast("homogeneous.Model", model)  # the theory's models (checked by simple_shear, cooling)
        if scene == "simple-shear":
            state = homogeneous.simple_shear(
                params["phi"],
                params["e"],
                theory_model,
                tau=params.get("tc_gammadot"),
                kstar=params.get("kstar") if model == "mkt" else None,
                g0_form=params.get("g0_form", "torquato"),
                mu_form=params.get("mu_form", "gd99"),
                k_form=params.get("k_form", "exponential"),
            )
            return state.as_dict()
        if scene == "cooling":
            mat = closures.Granular(d=params.get("d", 0.008), rho=params.get("rho", 2700.0), e=params["e"])
            t_c = params.get("tc", 0.0)
            if "kn" in params:
                t_c = float(closures.lsd_contact_time(params["kn"], mat.e, mat))
            T0 = params.get("T0", _scene_default("cooling", "T0"))  # the scene's start, as the other engines'
            hist = homogeneous.cooling(
                params["phi"],
                mat,
                T0,
                params.get("t_end", 1.0),
                theory_model,
                t_c=t_c,
                k_form=params.get("k_form", "exponential"),
            )
            series = case_dir / "cooling.csv"
            write_csv_atomic(series, ["t", "T"], [[t, T] for t, T in zip(hist.t, hist.T)])
            return {"T_end": float(hist.T[-1]), "t_E0": hist.t_E0, "series": str(series.name)}
        raise ParameterError("scene", scene, "simple-shear or cooling with the theory backend")


class DemBackend:
    """The bundled numba DEM (dem package): the particle-scale reference.

    A case checkpoints every `checkpoint_wall_s` seconds of wall time; an interrupted case continues from
    its last checkpoint, bit-identically, unless the checkpoint is unreadable or from other parameters."""

    name = "dem"
    checkpoint_wall_s: float = 30.0  # a killed case loses at most about this much work; a write costs ~ms
    CHECKPOINT = "checkpoint.npz"
    ENGINE_KEYS = {"engine": "dem (bundled numba) or lammps", "processes": "MPI ranks of LAMMPS (engine lammps)"}

    def _scene_class(self, scene: str) -> type[Common]:
        from dem import scenes

        return {"simple-shear": scenes.SimpleShear, "plane-shear": scenes.PlaneShear, "cooling": scenes.Cooling}[scene]

    def keys(self, scene: str, model: str) -> dict[str, str]:
        """The scene's keys (pydriver.theory.scene, the same as `pydriver dem --set`: SI units, simple shear's
        T0 in m^2/s^2, tc in s), the DEM's numerics that the scene's run takes (DemNumerics), the engine's and
        the gas's."""
        from pydriver.theory import scene as sc

        cls = self._scene_class(scene)
        numerics = sc.specs(sc.DemNumerics)
        return {
            **{k: f"{v.doc} ({v.unit})" for k, v in sc.specs(sc.SCENES[scene]).items()},
            **{k: f"{numerics[k].doc} ({numerics[k].unit})" for k in cls.numerics_keys() if k in numerics},
            **self.ENGINE_KEYS,
            **GAS_KEYS,
        }

    def resumable(self, scene: str, model: str, params: dict[str, Any], case_dir: Path) -> bool:
        return (case_dir / self.CHECKPOINT).is_file()  # whether it fits this case is judged when it is loaded

    def build(self, scene: str, model: str, params: dict[str, Any]) -> Built:
        """The case's scene and DemNumerics (each validated once, at construction: ParameterError naming the key)
        and the DEM's dataclass of them (dem.scenes.from_scene, with the DEM's own rules), before any case of
        the sweep runs."""
        from dem.runner import default_gas
        from dem.scenes import from_scene
        from pydriver.theory import scene as sc

        _check_gas(params)
        params = dict(params)
        gas = material.parse_gas(params, default_gas(scene, set(params)))
        engine = params.pop("engine", "dem")
        processes = params.pop("processes", 1)
        if engine not in ("dem", "lammps"):
            raise ParameterError("engine", engine, "dem or lammps")
        if engine == "dem" and processes != 1:
            raise ParameterError("processes", processes, "1 with engine dem (MPI ranks are for engine lammps)")
        physical_keys = sc.specs(sc.SCENES[scene])
        numerics_keys = set(self._scene_class(scene).numerics_keys()) & set(sc.specs(sc.DemNumerics))
        physical = {k: v for k, v in params.items() if k in physical_keys}
        numerics = {k: v for k, v in params.items() if k in numerics_keys}
        unknown = sorted(set(params) - set(physical) - set(numerics))
        if unknown:
            raise ParameterError(
                unknown[0], params[unknown[0]], f"a key of the DEM's {scene}: " + ", ".join(self.keys(scene, "dem"))
            )
        the_scene = sc.SCENES[scene].from_dict(physical)
        the_numerics = sc.DemNumerics.for_scene(scene, **numerics, processes=processes)
        return Built(
            the_scene.identity(the_numerics),
            the_scene,
            the_numerics,
            from_scene(the_scene, the_numerics),
            engine,
            processes,
            gas,
        )

    def validate(self, scene: str, model: str, params: dict[str, Any]) -> None:
        """`build`'s checks, for a caller that does not keep what it builds."""
        self.build(scene, model, params)

    def run(
        self, scene: str, model: str, params: dict[str, Any], case_dir: Path, built: Built | None = None
    ) -> dict[str, Any]:
        from dem.output import CheckpointError
        from dem.runner import run

        if built is None:
            built = self.build(scene, model, params)
        gas, engine, processes = built.gas, built.engine, built.processes
        scene_params = copy.deepcopy(built.run_input)  # the run's own copy: the built one stays as built
        if engine == "lammps":  # not checkpointed: an interrupted LAMMPS case reruns from its start
            from dem import lammps

            return {
                **self._finish(lammps.run(scene_params, out=case_dir, processes=processes), scene_params, gas),
                "engine": "lammps",
                "processes": processes,
            }
        checkpoint = case_dir / self.CHECKPOINT
        if checkpoint.is_file():
            try:
                return self._finish(
                    run(scene_params, out=case_dir, restart=checkpoint, checkpoint_wall_s=self.checkpoint_wall_s),
                    scene_params,
                    gas,
                )
            except CheckpointError as exc:
                warnings.warn(
                    f"an interrupted DEM run's checkpoint was not used, the case started afresh: {exc}", stacklevel=2
                )
                shutil.rmtree(case_dir)
                case_dir.mkdir()
        return self._finish(
            run(scene_params, out=case_dir, checkpoint_wall_s=self.checkpoint_wall_s), scene_params, gas
        )

    @staticmethod
    def _finish(result: Any, p: Any, gas: tuple[float, float] | None) -> dict[str, Any]:
        """The run's summary with the sizes it drew (psd_*) and the dry-granular check at the T it reached."""
        from dem.runner import air_check

        out = result.summary()
        sizes = dict(getattr(result, "info", {}).get("psd", {}))
        if sizes and not sizes.get("psd_single_d", True):
            warnings.warn(sizes["psd_note"], stacklevel=2)
        return {**out, **sizes, **_warned(air_check(result, p, gas))}


class OpenFoamBackend:
    """The project's OpenFOAM solver through pydriver's case writer and runner."""

    name = "openfoam"

    def keys(self, scene: str, model: str) -> dict[str, str]:
        from pydriver.foam import scenes

        return {**{name: spec.doc for name, spec in scenes.keys(scene).items()}, **PSD_KEYS, **GAS_KEYS}

    def build(self, scene: str, model: str, params: dict[str, Any]) -> Built:
        """The case's scene, ContinuumModel and FoamNumerics (pydriver.foam.scenes.scene_objects, each validated
        once) and granularFoam's case parameters of them, as `pydriver run --set` resolves them, before any
        case of the sweep runs (a psd: the scene's d is its Sauter mean, the continuum's one diameter)."""
        from pydriver.foam import scenes

        table = scenes.keys(scene)
        for key, value in params.items():  # a string where a number belongs would fail inside the range check
            if (
                key in table
                and table[key].kind is not str
                and (isinstance(value, bool) or not isinstance(value, (int, float)))
            ):
                raise ParameterError(key, value, "a number (not a string)")
        _check_gas(params)
        params = dict(params)
        gas = material.parse_gas(params)
        s, m, f = scenes.scene_objects(scene, model, params)  # the scene checks a psd's keys too (d: its d32)
        sizes: dict[str, Any] = {}
        notes: tuple[str, ...] = ()
        if s.psd != "none":  # the distribution's diameters for the outputs, as _continuum_sizes gives them
            summary = material.describe(s.size_distribution())
            sizes, notes = summary.as_dict(), (() if summary.single_d else (summary.note,))
        p = scenes.resolve_objects(s, m, f, params)  # scenes.resolve without building the objects again
        return Built(s.identity((m, f)), s, (m, f), p, gas=gas, sizes=tuple(sizes.items()), notes=notes)

    def validate(self, scene: str, model: str, params: dict[str, Any]) -> None:
        """`build`'s checks, for a caller that does not keep what it builds."""
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.build(scene, model, params)

    def run(
        self, scene: str, model: str, params: dict[str, Any], case_dir: Path, built: Built | None = None
    ) -> dict[str, Any]:
        from pydriver.foam import command as run_cli

        if built is None:
            built = self.build(scene, model, params)
        for note in built.notes:
            warnings.warn(note, stacklevel=2)
        p = dict(built.run_input)
        out = run_cli.run_parameters(p, case=case_dir / "case", show_progress=False)
        return {**out, **dict(built.sizes), **_warned(run_cli.air_check(scene, p, out, built.gas))}


class CaseBackend:
    """A user's own OpenFOAM case folder as the template (`case = "path"` in a sweep file): every grid point
    runs in a fresh clone (pydriver.foam.dictionaries.clone_case: no results, logs or processor folders) whose
    entries FILE:ENTRY/SUB are changed with PyFoam, then meshed and solved with its controlDict's application
    (granularFoam, or a stock solver such as twoPhaseEulerFoam) by `pydriver run --existing`. The sweep's
    scene is the template's absolute path; the template is only read."""

    name = "case"
    CLONE = "case"

    def keys(self, scene: str, model: str) -> dict[str, str]:
        return {}  # no fixed keys: every parameter is an address, checked against the template by `load`

    @staticmethod
    def load(data: dict[str, Any], source: str) -> tuple[str, dict[str, tuple[Any, ...]]]:
        """The template's absolute path and the grid of a sweep file naming `case`; refuses (one line naming
        the key, or the file and entry) anything that cannot be applied to the template, before any run."""
        from pydriver.foam import command as run_cli
        from pydriver.foam import dictionaries

        unknown = sorted(set(data) - {"case", "parameters", "backend"})
        if unknown:
            raise ParameterError(
                unknown[0],
                data[unknown[0]],
                "with case = ...: the keys case, parameters (no "
                "scene or model: the template's controlDict names its solver)",
            )
        if data.get("backend", "case") != "case":
            raise ParameterError("backend", data["backend"], "case (or left out) with case = ...")
        given = data["case"]
        if not isinstance(given, str) or not given:
            raise ParameterError("case", given, "the path of an OpenFOAM case folder")
        template = Path(given).expanduser()
        if not template.is_absolute() and source != "<python>":  # relative to the sweep file, as written
            template = Path(source).resolve().parent / template
        template = template.resolve()
        if not (template / "system" / "controlDict").is_file():
            raise ParameterError("case", given, f"an OpenFOAM case folder (no system/controlDict in {template})")
        raw = data.get("parameters", {})
        if not isinstance(raw, dict):
            raise ParameterError("parameters", raw, 'a table of "FILE:ENTRY" = value or [values]')
        grid: dict[str, tuple[Any, ...]] = {}
        settings = []
        for key, value in raw.items():
            values = tuple(value) if isinstance(value, list) else (value,)
            if not values or any(not isinstance(v, (int, float, str)) for v in values):
                raise ParameterError(f"parameters.{key}", value, "a number, a string or a non-empty list of them")
            check_text(f"parameters.{key}", values)
            grid[key] = values
            settings += [dictionaries.setting(key, v) for v in values]
        dictionaries.check(template, settings)
        apps = [s for s in settings if s.address == "system/controlDict:application"]
        for chosen in [[s] for s in apps] or [[]]:  # the solver of every grid point exists
            run_cli.existing_solver(template, chosen)
        return str(template), grid

    def run(self, scene: str, model: str, params: dict[str, Any], case_dir: Path) -> dict[str, Any]:
        from pydriver.foam import command as run_cli
        from pydriver.foam import dictionaries

        clone = dictionaries.clone_case(scene, case_dir / self.CLONE)
        return run_cli.run_existing(
            clone, show_progress=False, sets=[dictionaries.setting(k, v) for k, v in params.items()]
        )


def theory_identity(scene: str, model: str, params: dict[str, Any]) -> str | None:
    """The identity of the scene and ContinuumModel a theory case answers (its tc_gammadot as the scene's tc in
    s, its cooling t_end as the end time of the numerics), or None where its keys are no scene."""
    from pydriver.theory import scene as sc

    if scene not in ("simple-shear", "cooling"):
        return None
    p = dict(params)
    material.parse_gas(p)
    fields = sc.specs(sc.SCENES[scene])
    model_fields = sc.specs(sc.ContinuumModel)
    physical = {k: v for k, v in p.items() if k in fields}
    continuum = {k: v for k, v in p.items() if k in model_fields}
    if "tc_gammadot" in p:
        physical["tc"] = p["tc_gammadot"] / float(p.get("gammadot", 1.0))
    if scene == "cooling":
        if "tc" in physical or "kn" in physical:
            physical.setdefault("tc_tE0", None)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            the_scene = sc.SCENES[scene].from_dict(physical)
            numerics = sc.FoamNumerics(end_time=float(p.get("t_end", 1.0))) if scene == "cooling" else None
            return the_scene.identity([sc.ContinuumModel(model=model, **continuum)] + ([numerics] if numerics else []))
    except (ParameterError, ValueError, TypeError):
        return None


def case_identity(scene: str, model: str, backend: str, params: dict[str, Any]) -> str | None:
    """The identity of a case's scene and numerics as its backend builds them (None: no scene, or refused):
    for a result.json written before the identity was recorded."""
    build = getattr(BACKENDS.get(backend), "build", None)
    if build is None:
        return None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return build(scene, model, dict(params)).identity
    except (ParameterError, ValueError, TypeError, KeyError, ArithmeticError):
        return None


BACKENDS: dict[str, Backend] = {b.name: b for b in (TheoryBackend(), DemBackend(), OpenFoamBackend(), CaseBackend())}
