"""How each kind of sweep case is run: the closures (theory), the bundled DEM, the OpenFOAM solver.

A backend names its allowed parameter keys and runs one case into a result dictionary; the sweep
machinery (pydriver.study.sweeps) owns resumption, atomic results and the table.
"""
from __future__ import annotations

import shutil
import warnings
from pathlib import Path
from typing import Any, Protocol

from pydriver.atomic import write_csv_atomic
from pydriver.theory.validation import ParameterError


class Backend(Protocol):
    """How one kind of case is run: its allowed parameter keys and the run itself.

    Optionally `resumable(scene, model, params, case_dir) -> bool`: whether the folder of an interrupted
    attempt holds what `run` continues from (then it is kept, not cleared)."""

    name: str

    def keys(self, scene: str, model: str) -> dict[str, str]: ...

    def run(self, scene: str, model: str, params: dict[str, Any], case_dir: Path) -> dict[str, Any]: ...


class TheoryBackend:
    """The closures' answer for the homogeneous scenes: seconds for a whole sweep, no OpenFOAM needed."""

    name = "theory"
    _SHEAR = {"phi": "solid fraction", "e": "restitution", "kstar": "k_n/(rho d^3 gammadot^2)",
              "tc_gammadot": "gammadot t_c", "g0_form": "torquato|carnahan-starling",
              "mu_form": "gd99|mfix", "k_form": "exponential|luding|luding-printed"}
    _COOLING = {"phi": "solid fraction", "e": "restitution", "d": "diameter, m", "rho": "density, kg/m^3",
                "T0": "initial temperature, m^2/s^2", "t_end": "end time, s", "kn": "normal stiffness N/m",
                "tc": "contact time, s", "k_form": "K form"}

    def keys(self, scene: str, model: str) -> dict[str, str]:
        if scene == "simple-shear":
            return self._SHEAR
        if scene == "cooling":
            return self._COOLING
        return {}

    def run(self, scene: str, model: str, params: dict[str, Any], case_dir: Path) -> dict[str, Any]:
        from pydriver.theory import closures, homogeneous

        if model == "dem":
            raise ParameterError("model", model, "kt, mkt or ekt with the theory backend")
        if scene == "simple-shear":
            state = homogeneous.simple_shear(
                params["phi"], params["e"], model, tau=params.get("tc_gammadot"),
                kstar=params.get("kstar") if model == "mkt" else None,
                g0_form=params.get("g0_form", "torquato"), mu_form=params.get("mu_form", "gd99"),
                k_form=params.get("k_form", "exponential"))
            return state.as_dict()
        if scene == "cooling":
            mat = closures.Granular(d=params.get("d", 0.008), rho=params.get("rho", 2700.0), e=params["e"])
            t_c = params.get("tc", 0.0)
            if "kn" in params:
                t_c = float(closures.lsd_contact_time(params["kn"], mat.e, mat))
            hist = homogeneous.cooling(params["phi"], mat, params.get("T0", 1e-3), params.get("t_end", 1.0),
                                       model, t_c=t_c, k_form=params.get("k_form", "exponential"))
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

    def _scene_class(self, scene: str) -> type:
        from dem import scenes

        return {"simple-shear": scenes.SimpleShear, "plane-shear": scenes.PlaneShear,
                "cooling": scenes.Cooling}[scene]

    def keys(self, scene: str, model: str) -> dict[str, str]:
        return {**self._scene_class(scene).keys(), **self.ENGINE_KEYS}

    def resumable(self, scene: str, model: str, params: dict[str, Any], case_dir: Path) -> bool:
        return (case_dir / self.CHECKPOINT).is_file()  # whether it fits this case is judged when it is loaded

    def run(self, scene: str, model: str, params: dict[str, Any], case_dir: Path) -> dict[str, Any]:
        from dem.output import CheckpointError
        from dem.runner import run

        engine = params.get("engine", "dem")
        processes = params.get("processes", 1)
        scene_params = self._scene_class(scene)(**{k: v for k, v in params.items() if k not in self.ENGINE_KEYS})
        scene_params.validate()
        if engine == "lammps":  # not checkpointed: an interrupted LAMMPS case reruns from its start
            from dem import lammps

            return {**lammps.run(scene_params, out=case_dir, processes=processes).summary(), "engine": "lammps",
                    "processes": processes}
        if engine != "dem":
            raise ParameterError("engine", engine, "dem or lammps")
        if processes != 1:
            raise ParameterError("processes", processes, "1 with engine dem (MPI ranks are for engine lammps)")
        checkpoint = case_dir / self.CHECKPOINT
        if checkpoint.is_file():
            try:
                return run(scene_params, out=case_dir, restart=checkpoint,
                           checkpoint_wall_s=self.checkpoint_wall_s).summary()
            except CheckpointError as exc:
                warnings.warn(f"an interrupted DEM run's checkpoint was not used, the case started afresh: {exc}")
                shutil.rmtree(case_dir)
                case_dir.mkdir()
        return run(scene_params, out=case_dir, checkpoint_wall_s=self.checkpoint_wall_s).summary()


class OpenFoamBackend:
    """The project's OpenFOAM solver through pydriver's case writer and runner."""

    name = "openfoam"

    def keys(self, scene: str, model: str) -> dict[str, str]:
        from pydriver.foam import scenes

        return {name: par.help for name, par in scenes.PARAMETERS[scene].items()}

    def run(self, scene: str, model: str, params: dict[str, Any], case_dir: Path) -> dict[str, Any]:
        from pydriver.foam import command as run_cli

        return run_cli.run_scene(scene, model, params, case=case_dir / "case", show_progress=False)


BACKENDS: dict[str, Backend] = {b.name: b for b in (TheoryBackend(), DemBackend(), OpenFoamBackend())}
