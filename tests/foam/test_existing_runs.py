"""`pydriver run --existing --case DIR --set FILE:ENTRY=VALUE`: a user's case changed with PyFoam, then run.

Independent answers: a restitution changed in granularProperties gives the simple-shear T* of the closures
(pydriver.theory.homogeneous); wall specularities changed in 0/Theta and 0/U give the same plane-shear
fields as the case writer's own case at that specularity; a refused setting leaves the case's bytes as
they were and runs nothing."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from pydriver.foam import case_writer, command as run_cli, env as foam_env, read as foam_read, scenes
from pydriver.foam import dictionaries
from pydriver.foam.dictionaries import tree_digest
from pydriver.theory import homogeneous

pytestmark = pytest.mark.openfoam


def test_changed_restitution_gives_the_closures_T_star(tmp_path, capsys):
    p = scenes.resolve("simple-shear", "mkt", {})
    case = case_writer.write_case(p, tmp_path / "case")
    rc = run_cli.main(["--existing", "--case", str(case), "--set", "constant/granularProperties:e=0.95", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0 and out["steady"] is True and out["application"] == "granularFoam"
    T_star = out["Theta_max"] / (p["gammadot"] * p["d"]) ** 2
    want = homogeneous.simple_shear(p["phi"], 0.95, "mkt", kstar=p["kstar"]).T_star
    old = homogeneous.simple_shear(p["phi"], p["e"], "mkt", kstar=p["kstar"]).T_star
    assert abs(want - old) > 0.5  # the change matters: e = 0.9 would fail below
    assert T_star == pytest.approx(want, rel=1e-9)  # steady tolerance 1e-13 per step; measured ~1e-15
    assert "e 0.95;" in (case / "constant" / "granularProperties").read_text()


def test_changed_specularity_equals_the_writers_case(tmp_path):
    """Psi = 0.3 set by PyFoam in the four wall entries that hold it = the case the writer writes with Psi = 0.3."""
    base = {"cells": 20, "specularity": 0.1}
    case = case_writer.write_case(scenes.resolve("plane-shear", "kt", base), tmp_path / "edited")
    sets = [f"0/{field}:boundaryField/{wall}/specularity=0.3" for field in ("Theta", "U") for wall in ("top", "bottom")]
    edited = run_cli.run_existing(case, show_progress=False, sets=sets)
    written = run_cli.run_scene("plane-shear", "kt", {**base, "specularity": 0.3}, tmp_path / "written",
                                show_progress=False)
    assert edited["steady"] and written["steady"]
    a, b = foam_read.read_fields(case), foam_read.read_fields(tmp_path / "written")
    for name in ("alpha", "Theta", "U"):
        x, y = getattr(a, name), getattr(b, name)
        assert np.max(np.abs(x - y)) <= 1e-9 * np.max(np.abs(y)), name
    default = run_cli.run_scene("plane-shear", "kt", base, tmp_path / "unchanged", show_progress=False)
    assert abs(default["T_core"] - written["T_core"]) > 1e-3 * written["T_core"]  # Psi matters here


@pytest.mark.parametrize("sets,named", [
    (["constant/granularProperties:e=soft"], ["constant/granularProperties:e", "a number stands there"]),
    (["constant/granularProperties:e=0.95", "0/Theta:boundaryField/lid/value=0"],
     ["0/Theta:boundaryField/lid/value", "no entry 'lid'"]),
    (["constant/granularProperties:model=0.5"], ["constant/granularProperties:model", "a word"]),
    (["system/controlDict:application=noSuchFoam"], ["system/controlDict:application", "noSuchFoam"]),
    (["e=0.95"], ["e", "FILE:ENTRY"]),
])
def test_bad_setting_is_one_line_and_runs_nothing(tmp_path, sets, named):
    case = case_writer.write_case(scenes.resolve("simple-shear", "kt", {}), tmp_path / "case")
    before = tree_digest(case)
    argv = [sys.executable, "-m", "pydriver", "run", "--existing", "--case", str(case)]
    for s in sets:
        argv += ["--set", s]
    proc = subprocess.run(argv, capture_output=True, text=True, cwd=foam_env.REPO, timeout=120)
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    for part in named:
        assert part in lines[0], lines[0]
    assert tree_digest(case) == before and not list(case.glob("log.*"))


def test_a_case_with_a_decomposeParDict_runs_in_parallel_and_equals_serial(tmp_path):
    """The case writer's plane shear for 2 processes carries system/decomposeParDict; run --existing runs it
    on 2 processes (decomposePar, mpirun, reconstructPar), and its fields equal the serial run's; a setting
    of numberOfSubdomains = 1 makes it serial."""
    import shutil

    if shutil.which("mpirun") is None:
        pytest.skip("no mpirun")
    params = {"cells": 10, "specularity": 0.2}
    case = case_writer.write_case(scenes.resolve("plane-shear", "kt", {**params, "processes": 2}), tmp_path / "par")
    par = run_cli.run_existing(case, show_progress=False)
    assert par["processes"] == 2 and par["steady"] and (case / "processor1").is_dir()
    assert "granularFoam -parallel" in (case / "log.granularFoam").read_text()
    ser = run_cli.run_scene("plane-shear", "kt", params, tmp_path / "ser", show_progress=False)
    a, b = foam_read.read_fields(case), foam_read.read_fields(tmp_path / "ser")
    for name in ("alpha", "Theta", "U"):
        x, y = getattr(a, name), getattr(b, name)
        assert np.max(np.abs(x - y)) <= 1e-6 * np.max(np.abs(y)), name  # parallel = serial to 1e-6 (docs/solver.md)
    serial = dictionaries.parse_assignment("system/decomposeParDict:numberOfSubdomains=1")
    assert run_cli.existing_processes(case, [serial]) == 1 and run_cli.existing_processes(tmp_path / "ser") == 1


def test_a_bad_subdomain_count_is_one_line_and_runs_nothing(tmp_path):
    case = case_writer.write_case(scenes.resolve("plane-shear", "kt", {"cells": 20, "processes": 2}), tmp_path / "c")
    before = tree_digest(case)
    proc = subprocess.run([sys.executable, "-m", "pydriver", "run", "--existing", "--case", str(case), "--set",
                           "system/decomposeParDict:numberOfSubdomains=0"],
                          capture_output=True, text=True, cwd=foam_env.REPO, timeout=120)
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert "system/decomposeParDict:numberOfSubdomains" in lines[0] and ">= 1" in lines[0]
    assert tree_digest(case) == before and not list(case.glob("log.*"))
