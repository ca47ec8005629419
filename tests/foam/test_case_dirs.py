"""The committed scene case directories: written by pydriver.foam.case_writer (kept in sync), and runnable by a
user with their Allrun (OpenFOAM's programs only) and cleaned by Allclean."""

from __future__ import annotations

import filecmp
import os
import shutil
import subprocess

import numpy as np
import pytest

from pydriver.foam import case_writer, env as foam_env, scenes

pytestmark = pytest.mark.openfoam

CASES = {
    "simpleShear": ("simple-shear", "mkt", {}),
    "homogeneousCooling": ("cooling", "kt", {}),
    "planeShear": ("plane-shear", "mkt", {"deltaT": 20.0, "end_time": 400000.0}),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_committed_case_is_the_writers(tmp_path, name):
    scene, model, sets = CASES[name]
    written = case_writer.write_case(scenes.resolve(scene, model, sets), tmp_path / name)
    committed = foam_env.CASES / name
    for path in written.rglob("*"):
        if path.is_file():
            rel = path.relative_to(written)
            assert (committed / rel).is_file(), f"{rel} missing in foam_cases/{name}"
            assert filecmp.cmp(path, committed / rel, shallow=False), f"foam_cases/{name}/{rel} is out of date"


@pytest.mark.parametrize("name", sorted(CASES))
def test_allrun_allclean(tmp_path, name):
    case = tmp_path / name
    shutil.copytree(foam_env.CASES / name, case)
    env = dict(os.environ, GRANULAR_ROOT=str(foam_env.REPO))
    env.pop("WM_PROJECT_DIR", None)
    proc = subprocess.run(["./Allrun"], cwd=case, env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert (case / f"{name}.foam").is_file()
    assert any((case / "VTK").iterdir())
    log = (case / "log.granularFoam").read_text()
    if name != "homogeneousCooling":
        assert "STEADY:" in log
    if name == "planeShear":
        csv = list((case / "postProcessing" / "sample").rglob("yProfile_Theta_alpha.csv"))
        assert csv, "no sampled y-profile"
        data = np.loadtxt(csv[0], delimiter=",", skiprows=1)
        assert data.shape[0] == 40 and data[:, 2].max() > 0.5
    subprocess.run(["./Allclean"], cwd=case, check=True)
    left = sorted(p.name for p in case.iterdir())
    assert left == sorted(p.name for p in (foam_env.CASES / name).iterdir())


@pytest.mark.parametrize("sets", [{"flux_form": "total"}, {"wall_form": "paper"},
                                  {"e": 0.95, "e_wall": 0.8, "specularity": 0.3}])
def test_wall_variants_against_bvp(tmp_path, sets):
    bvp = pytest.importorskip("pydriver.theory.plane_shear_bvp")
    from pydriver.foam import command as run_cli
    from pydriver.theory.closures import Granular

    given = {"cells": 20, **sets}
    out = run_cli.run_scene("plane-shear", "kt", given, tmp_path / "c", show_progress=False)
    p = scenes.resolve("plane-shear", "kt", given)
    sol = bvp.solve(bvp.PlaneShearCase(mat=Granular(d=p["d"], rho=p["rho"], e=p["e"]), model="kt",
                                       phi_mean=p["phi_mean"], specularity=p["specularity"], e_wall=p["e_wall"],
                                       wall_form=p["wall_form"], energy_bc=p["flux_form"]), tol=1e-6)
    assert out["steady"] and abs(out["mass_error"]) < 1e-10
    # 20 cells: second-order discretisation error (docs/solver.md) of about 1 % on phi, 20 % on the core T
    assert out["phi_core"] == pytest.approx(sol.phi_core, abs=0.01)
    assert out["T_core"] == pytest.approx(sol.T_core, rel=0.25)
    assert out["slip"] == pytest.approx(sol.slip_velocity, rel=0.05)
