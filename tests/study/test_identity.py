"""A sweep case records the identity of the scene its backend built (scene.identity(numerics)); a result.json
written before that is read with the identity computed from its parameters; the cases are built once, at load;
a DEM sweep takes the scene's keys (simple shear's T0 in m^2/s^2, as `pydriver dem --set`)."""

from __future__ import annotations

import json
import math

import pytest

from pydriver.study.backends import BACKENDS, case_identity
from pydriver.study.sweeps import read_result, run_sweep, sweep_from_dict
from pydriver.theory import scene as sc
from pydriver.theory.validation import ParameterError


def test_theory_case_records_its_identity_and_an_old_result_gets_it_computed(tmp_path):
    sweep = sweep_from_dict(
        {
            "scene": "simple-shear",
            "model": "kt",
            "backend": "theory",
            "parameters": {"e": 0.9, "phi": [0.3, 0.4], "kstar": 1e5},
        }
    )
    run_sweep(sweep, tmp_path, progress=False)
    for case in sweep.cases():
        folder = tmp_path / "cases" / case.case_id
        record = json.loads((folder / "result.json").read_text())
        want = sc.SimpleShearScene(e=0.9, phi=case.params["phi"], kstar=1e5).identity([sc.ContinuumModel(model="kt")])
        assert record["identity"] == want == case.built.identity
        del record["identity"]  # as written before the identity was recorded
        (folder / "result.json").write_text(json.dumps(record))
        assert read_result(folder)["identity"] == want
    header = (tmp_path / "results.csv").read_text().splitlines()[0].split(",")
    assert header[:5] == ["case_id", "scene", "model", "backend", "identity"]


def test_dem_sweep_takes_the_scene_keys_and_is_built_once_at_load():
    sweep = sweep_from_dict(
        {
            "scene": "simple-shear",
            "model": "dem",
            "parameters": {"e": 0.9, "phi": 0.3, "particles": 64, "strain": 1.0, "T0": 6.4e-5 * 4},
        }
    )
    (case,) = sweep.cases()
    built = case.built
    scene = sc.SimpleShearScene(e=0.9, phi=0.3, particles=64, T0=6.4e-5 * 4)
    numerics = sc.DemNumerics.for_scene("simple-shear", strain=1.0)
    assert built.scene == scene and built.numerics == numerics
    assert built.identity == scene.identity(numerics) == case_identity("simple-shear", "dem", "dem", case.params)
    assert math.isclose(built.run_input.T0, 4.0)  # the DEM's T0/(gammadot d)^2 of the scene's m^2/s^2
    with pytest.raises(ParameterError, match="kn"):  # the scene's kn is N/m, > 0: no "0 = from kstar"
        BACKENDS["dem"].build("simple-shear", "dem", {"kn": 0.0})


def test_plane_shear_dem_identity_is_the_scene_and_numerics():
    params = {"e": 0.9, "L": 0.05, "W": 0.05, "kstar": 2e5, "particles": 1545, "time": 1.0, "threads": 1}
    built = BACKENDS["dem"].build("plane-shear", "dem", params)
    scene = sc.PlaneShearScene(e=0.9, L=0.05, W=0.05, kstar=2e5, particles=1545)
    assert built.identity == scene.identity(sc.DemNumerics.for_scene("plane-shear", time=1.0, threads=1))
    assert built.run_input.particles == 1545 and built.run_input.time == 1.0
