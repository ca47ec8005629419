"""The committed scene case directories: written by pydriver.foam.case_writer (kept in sync), and runnable by a
user with their Allrun (OpenFOAM's programs only) and cleaned by Allclean."""

from __future__ import annotations

import filecmp
import os
import shutil
import subprocess

import numpy as np
import pytest

from pydriver.foam import case_writer, scenes
from pydriver.foam import env as foam_env

pytestmark = pytest.mark.openfoam

# the committed cases' parameters (pydriver run's defaults before they became the scene model's)
CASES = {
    "simpleShear": ("simple-shear", "mkt", {"phi": 0.49, "kstar": 1e5}),
    "homogeneousCooling": ("cooling", "kt", {"phi": 0.3, "kn": 1e3}),
    "planeShear": ("plane-shear", "mkt", {"kstar": 1e5, "deltaT": 20.0, "end_time": 400000.0}),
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


@pytest.mark.parametrize(
    "sets", [{"flux_form": "total"}, {"wall_form": "paper"}, {"e": 0.95, "e_wall": 0.8, "specularity": 0.3}]
)
def test_wall_variants_against_bvp(tmp_path, sets):
    bvp = pytest.importorskip("pydriver.theory.plane_shear_bvp")
    from pydriver.foam import command as run_cli
    from pydriver.theory.closures import Granular

    given = {"cells": 20, **sets}
    out = run_cli.run_scene("plane-shear", "kt", given, tmp_path / "c", show_progress=False)
    p = scenes.resolve("plane-shear", "kt", given)
    sol = bvp.solve(
        bvp.PlaneShearCase(
            mat=Granular(d=p["d"], rho=p["rho"], e=p["e"]),
            model="kt",
            phi_mean=p["phi_mean"],
            specularity=p["specularity"],
            e_wall=p["e_wall"],
            wall_form=p["wall_form"],
            energy_bc=p["flux_form"],
        ),
        tol=1e-6,
    )
    assert out["steady"] and abs(out["mass_error"]) < 1e-10
    # 20 cells: second-order discretisation error (docs/solver.md) of about 1 % on phi, 20 % on the core T
    assert out["phi_core"] == pytest.approx(sol.phi_core, abs=0.01)
    assert out["T_core"] == pytest.approx(sol.T_core, rel=0.25)
    assert out["slip"] == pytest.approx(sol.slip_velocity, rel=0.05)


def _bare_env(config_home) -> dict:
    """A user's shell: no GRANULAR_ROOT, no WM_PROJECT_DIR, the project's build not on PATH, the setup's record
    (if any) under `config_home`."""
    env = {k: v for k, v in os.environ.items() if k not in ("GRANULAR_ROOT", "WM_PROJECT_DIR", "LD_LIBRARY_PATH")}
    env["PATH"] = ":".join(p for p in env.get("PATH", "/usr/bin:/bin").split(":") if "build/bin" not in p)
    env["XDG_CONFIG_HOME"] = str(config_home)
    return env


def _copy(name, where):
    """`cp -r foam_cases/NAME where` (outside the checkout: nothing of the project two folders above it)."""
    target = where / "cases" / name
    shutil.copytree(foam_env.CASES / name, target)
    return target


@pytest.mark.parametrize("name", ["simpleShear", "fluidisedBedMKT"])
def test_a_copied_case_without_the_build_says_why_in_one_line(tmp_path, name):
    """Before: `./Allrun` exited 127 (granularFoam) or 1 (libtwoPhaseMKT.so) and printed nothing; the reason
    was only in a log. Now: exit 1 and one line that says what is missing and what to run."""
    case = _copy(name, tmp_path)
    proc = subprocess.run(
        ["./Allrun"], cwd=case, env=_bare_env(tmp_path / "no-record"), capture_output=True, text=True, timeout=120
    )
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 1 and len(lines) == 1 and not proc.stdout.strip(), (proc.stdout, proc.stderr)
    need = "libtwoPhaseMKT.so" if name == "fluidisedBedMKT" else "granularFoam"
    assert lines[0].startswith("Allrun: ") and need in lines[0] and "python3 -m pydriver setup" in lines[0]
    assert not list(case.glob("log.*"))


def test_a_copied_case_finds_the_build_the_setup_recorded(tmp_path):
    """A case copied out of the tree runs with the build the setup recorded (setup_env.record_build)."""
    from pydriver import setup_env

    config = tmp_path / "config"
    setup_env.record_build(config / "granular-mkt" / "root")
    case = _copy("simpleShear", tmp_path)
    proc = subprocess.run(["./Allrun"], cwd=case, env=_bare_env(config), capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert proc.stdout.startswith("STEADY:") and any((case / "VTK").iterdir())


def test_a_failing_program_is_one_line_with_its_reason(tmp_path):
    """The stock solver of the fluidised bed refusing an entry: Allrun exits 1 with the FatalError's line."""
    from pydriver import setup_env

    config = tmp_path / "config"
    setup_env.record_build(config / "granular-mkt" / "root")
    case = _copy("fluidisedBedMKT", tmp_path)
    path = case / "constant" / "turbulenceProperties.particles"
    text = path.read_text()
    assert "tc              1e-5;" in text
    path.write_text(text.replace("tc              1e-5;", "tc              -1;"))
    proc = subprocess.run(["./Allrun"], cwd=case, env=_bare_env(config), capture_output=True, text=True, timeout=300)
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 1 and len(lines) == 1, proc.stdout + proc.stderr
    assert lines[0].startswith("Allrun: twoPhaseEulerFoam failed") and "tc" in lines[0], lines[0]
    assert "log.twoPhaseEulerFoam" in lines[0]


def test_plane_shear_ships_a_decomposeParDict_and_runs_in_parallel(tmp_path):
    """foam_cases/planeShear has system/decomposeParDict (the writer's, 2 subdomains along y), and
    `./Allrun -parallel` runs it on 2 processes to the same steady state as the serial run (1e-6)."""
    from pydriver.foam import read as foam_read

    if shutil.which("mpirun") is None:
        pytest.skip("no mpirun")
    scene, model, sets = CASES["planeShear"]
    p = scenes.resolve(scene, model, sets)
    committed = foam_env.CASES / "planeShear" / "system" / "decomposeParDict"
    assert committed.read_text() == case_writer._decompose({**p, "processes": 2})
    env = dict(os.environ, GRANULAR_ROOT=str(foam_env.REPO))
    runs = {}
    for mode in ("-serial", "-parallel"):
        case = tmp_path / mode / "planeShear"
        shutil.copytree(foam_env.CASES / "planeShear", case)
        proc = subprocess.run(["./Allrun", mode], cwd=case, env=env, capture_output=True, text=True, timeout=600)
        assert proc.returncode == 0 and proc.stdout.startswith("STEADY:"), proc.stdout + proc.stderr
        runs[mode] = foam_read.read_fields(case)
    assert (tmp_path / "-parallel" / "planeShear" / "processor1").is_dir()
    assert not (tmp_path / "-serial" / "planeShear" / "processor1").exists()
    for name in ("alpha", "Theta", "U"):
        x, y = getattr(runs["-parallel"], name), getattr(runs["-serial"], name)
        assert np.max(np.abs(x - y)) <= 1e-6 * np.max(np.abs(y)), name
