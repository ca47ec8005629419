"""`pydriver run --existing --case DIR --set FILE:ENTRY=VALUE`: a user's case changed with PyFoam, then run.

Independent answers: a restitution changed in granularProperties gives the simple-shear T* of the closures
(pydriver.theory.homogeneous); wall specularities changed in 0/Theta and 0/U give the same plane-shear
fields as the case writer's own case at that specularity; a refused setting leaves the case's bytes as
they were and runs nothing."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest

from pydriver.foam import case_writer, dictionaries, scenes
from pydriver.foam import command as run_cli
from pydriver.foam import env as foam_env
from pydriver.foam import read as foam_read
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
    assert re.search(r"^e +0.95;", (case / "constant" / "granularProperties").read_text(), re.M)  # in place


def test_changed_specularity_equals_the_writers_case(tmp_path):
    """Psi = 0.3 set by PyFoam in the four wall entries that hold it = the case the writer writes with Psi = 0.3."""
    base = {"cells": 20, "specularity": 0.1}
    case = case_writer.write_case(scenes.resolve("plane-shear", "kt", base), tmp_path / "edited")
    sets = [f"0/{field}:boundaryField/{wall}/specularity=0.3" for field in ("Theta", "U") for wall in ("top", "bottom")]
    edited = run_cli.run_existing(case, show_progress=False, sets=sets)
    written = run_cli.run_scene(
        "plane-shear", "kt", {**base, "specularity": 0.3}, tmp_path / "written", show_progress=False
    )
    assert edited["steady"] and written["steady"]
    a, b = foam_read.read_fields(case), foam_read.read_fields(tmp_path / "written")
    for name in ("alpha", "Theta", "U"):
        x, y = getattr(a, name), getattr(b, name)
        assert np.max(np.abs(x - y)) <= 1e-9 * np.max(np.abs(y)), name
    default = run_cli.run_scene("plane-shear", "kt", base, tmp_path / "unchanged", show_progress=False)
    assert abs(default["T_core"] - written["T_core"]) > 1e-3 * written["T_core"]  # Psi matters here


@pytest.mark.parametrize(
    "sets,named",
    [
        (["constant/granularProperties:e=soft"], ["constant/granularProperties:e", "a number stands there"]),
        (
            ["constant/granularProperties:e=0.95", "0/Theta:boundaryField/lid/value=0"],
            ["0/Theta:boundaryField/lid/value", "no entry 'lid'"],
        ),
        (["constant/granularProperties:model=0.5"], ["constant/granularProperties:model", "a word"]),
        (["system/controlDict:application=noSuchFoam"], ["system/controlDict:application", "noSuchFoam"]),
        (["e=0.95"], ["e", "FILE:ENTRY"]),
    ],
)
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
    run_cli.run_scene("plane-shear", "kt", params, tmp_path / "ser", show_progress=False)
    a, b = foam_read.read_fields(case), foam_read.read_fields(tmp_path / "ser")
    for name in ("alpha", "Theta", "U"):
        x, y = getattr(a, name), getattr(b, name)
        assert np.max(np.abs(x - y)) <= 1e-6 * np.max(np.abs(y)), name  # parallel = serial to 1e-6 (docs/solver.md)
    serial = dictionaries.parse_assignment("system/decomposeParDict:numberOfSubdomains=1")
    assert run_cli.existing_processes(case, [serial]) == 1 and run_cli.existing_processes(tmp_path / "ser") == 1


def test_a_bad_subdomain_count_is_one_line_and_runs_nothing(tmp_path):
    case = case_writer.write_case(scenes.resolve("plane-shear", "kt", {"cells": 20, "processes": 2}), tmp_path / "c")
    before = tree_digest(case)
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "pydriver",
            "run",
            "--existing",
            "--case",
            str(case),
            "--set",
            "system/decomposeParDict:numberOfSubdomains=0",
        ],
        capture_output=True,
        text=True,
        cwd=foam_env.REPO,
        timeout=120,
    )
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert "system/decomposeParDict:numberOfSubdomains" in lines[0] and ">= 1" in lines[0]
    assert tree_digest(case) == before and not list(case.glob("log.*"))


# ------------------------------------------------------------------ issue 23: what an OpenFOAM user met
FLUIDISED = foam_env.CASES / "fluidisedBedMKT"
TC = "constant/turbulenceProperties.particles:RAS/MKTkineticTheoryCoeffs/tc"


def _cli(case, *sets, cwd=None):
    argv = [sys.executable, "-m", "pydriver", "run", "--existing", "--case", str(case), "--json"]
    for s in sets:
        argv += ["--set", s]
    return subprocess.run(argv, capture_output=True, text=True, cwd=cwd or foam_env.REPO, timeout=300)


def _one_line(proc, rc):
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == rc and len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    return lines[0]


def _bed(tmp_path):
    return dictionaries.clone_case(FLUIDISED, tmp_path / "bed")


def test_a_run_that_reaches_no_write_time_fails_and_says_why(tmp_path):
    """endTime 0.004 below the first write time 0.01: before, rc 0 with the initial fields as the result (and
    alpha.particles.orig among them); now rc 1 naming endTime and the first write time, the case as it was."""
    case = _bed(tmp_path)
    control = (case / "system" / "controlDict").read_bytes()
    line = _one_line(_cli(case, "system/controlDict:endTime=0.004"), 1)
    assert "twoPhaseEulerFoam" in line and "endTime 0.004 is before the first write time 0.01" in line, line
    assert (case / "system" / "controlDict").read_bytes() == control  # the setting was put back


def test_a_run_that_writes_lists_no_orig_fields(tmp_path):
    """Two steps written: the result is the written time, and the tutorial's *.orig copies are no result."""
    case = _bed(tmp_path)
    out = run_cli.run_existing(
        case, show_progress=False, sets=["system/controlDict:endTime=0.0004", "system/controlDict:writeInterval=0.0002"]
    )
    assert out["time"] == pytest.approx(0.0004) and "alpha.particles_mean" in out
    assert not [k for k in out if ".orig" in k]
    # fields as the reader gives them at a time folder that holds the copies (the tutorial's 0): no .orig result
    at_zero = {"alpha.particles": np.full(3, 0.55), "alpha.particles.orig": np.zeros(3), "U.air": np.ones((3, 3))}
    summary = run_cli.field_summary(at_zero)
    assert set(summary) == {f"{n}_{s}" for n in ("alpha.particles", "U.air_mag") for s in ("min", "mean", "max")}


def test_a_sweep_case_that_writes_no_time_counts_as_failed(tmp_path):
    from pydriver.study.sweeps import load_sweep, run_sweep

    _bed(tmp_path)
    spec = tmp_path / "sweep.toml"
    spec.write_text('case = "bed"\n[parameters]\n"system/controlDict:endTime" = [0.004]\n')
    summary = run_sweep(load_sweep(spec), tmp_path / "out", progress=False)
    assert summary.cases_done == 0 and summary.cases_failed == 1, summary
    assert "before the first write time" in str(summary.failures)


def test_a_value_the_solver_refuses_is_put_back(tmp_path):
    """tc = -1 passes the up-front kind check (a number) and MKTkineticTheory refuses it: the dictionary is put
    back byte for byte, and the line says so (before, -1 stayed in the user's file)."""
    case = _bed(tmp_path)
    path = case / "constant" / "turbulenceProperties.particles"
    before = path.read_bytes()
    line = _one_line(_cli(case, f"{TC}=-1"), 1)
    assert "tc" in line and "put back" in line and "turbulenceProperties.particles" in line, line
    assert path.read_bytes() == before


def test_only_openfoam_applications_run(tmp_path):
    """application = true (coreutils' /usr/bin/true): before, exit 0 with the untouched initial fields; now
    refused in one line, nothing run or written."""
    case = case_writer.write_case(scenes.resolve("simple-shear", "kt", {}), tmp_path / "case")
    before = tree_digest(case)
    for app in ("true", "bash"):
        line = _one_line(_cli(case, f"system/controlDict:application={app}"), 2)
        assert "system/controlDict:application" in line and "no OpenFOAM application" in line, line
    assert tree_digest(case) == before and not list(case.glob("log.*"))


def test_an_application_that_advances_no_time_fails(tmp_path):
    """An OpenFOAM program that solves nothing (foamListTimes) exits 0 and writes no time: refused after it."""
    case = case_writer.write_case(scenes.resolve("simple-shear", "kt", {}), tmp_path / "case")
    line = _one_line(_cli(case, "system/controlDict:application=foamListTimes"), 1)
    assert "advanced no time" in line or "wrote no time" in line, line
    assert "application" in (case / "system" / "controlDict").read_text()
    assert "foamListTimes" not in (case / "system" / "controlDict").read_text()  # put back


def test_a_setting_through_a_symbolic_link_out_of_the_case_is_refused(tmp_path):
    case = case_writer.write_case(scenes.resolve("simple-shear", "kt", {}), tmp_path / "case")
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    shutil.copy(case / "constant" / "granularProperties", outside / "granularProperties")
    (case / "constlink").symlink_to(outside, target_is_directory=True)
    before = (outside / "granularProperties").read_bytes()
    line = _one_line(_cli(case, "constlink/granularProperties:e=0.5"), 2)
    assert "constlink/granularProperties:e" in line and "outside the case" in line, line
    assert (outside / "granularProperties").read_bytes() == before
    # a link that stays inside the case is followed, and the file it points at is changed
    (case / "inner").symlink_to(case / "constant", target_is_directory=True)
    dictionaries.apply(case, [dictionaries.parse_assignment("inner/granularProperties:e=0.5")])
    assert (case / "inner").is_symlink() and "e           0.5;" in (case / "constant/granularProperties").read_text()


def test_more_subdomains_than_cells_or_the_limit_are_refused(tmp_path):
    case = case_writer.write_case(scenes.resolve("simple-shear", "kt", {}), tmp_path / "case")
    (case / "system" / "decomposeParDict").write_text(
        case_writer._decompose({**scenes.resolve("plane-shear", "kt", {}), "processes": 2})
    )
    before = tree_digest(case)
    line = _one_line(_cli(case, f"{run_cli.DECOMPOSE}=1000000"), 2)
    assert run_cli.DECOMPOSE in line and f"at most {run_cli.MAX_SUBDOMAINS}" in line, line
    line = _one_line(_cli(case), 2)  # 2 subdomains, one cell (from the blockMeshDict: no mesh yet)
    assert run_cli.DECOMPOSE in line and "the mesh's 1 cell" in line, line
    assert tree_digest(case) == before and not list(case.glob("processor*"))


def test_a_number_beyond_a_double_names_the_entry_and_why(tmp_path):
    case = case_writer.write_case(scenes.resolve("simple-shear", "kt", {}), tmp_path / "case")
    before = tree_digest(case)
    line = _one_line(_cli(case, "constant/granularProperties:e=1e999"), 2)
    assert "constant/granularProperties:e" in line and "1e999" in line and "not a finite number" in line, line
    assert "PyFoam would not write" not in line and tree_digest(case) == before


@pytest.mark.parametrize("scene", [None, "simple-shear"])
def test_a_case_path_with_a_space_is_refused_up_front(tmp_path, scene):
    """OpenFOAM's fileName drops the space (blockMesh then looks for another folder): refused in one line."""
    folder = tmp_path / "my cases" / "case"
    if scene is None:
        case_writer.write_case(scenes.resolve("simple-shear", "kt", {}), folder)
        proc = _cli(folder)
    else:
        proc = subprocess.run(
            [sys.executable, "-m", "pydriver", "run", scene, "--case", str(folder)],
            capture_output=True,
            text=True,
            cwd=foam_env.REPO,
            timeout=120,
        )
    line = _one_line(proc, 2)
    assert "--case" in line and "space" in line, line
    assert not list(folder.glob("log.*"))


def test_an_earlier_runs_time_folders_do_not_pass_for_this_run(tmp_path):
    """A case holding an earlier run's results: a rerun that writes nothing is still refused (the folders it
    finds are older than the run)."""
    case = _bed(tmp_path)
    old = case / "0.01"
    shutil.copytree(case / "0", old)
    import os

    for f in old.rglob("*"):
        os.utime(f, (1e9, 1e9))
    line = _one_line(_cli(case, "system/controlDict:endTime=0.004"), 1)
    assert "endTime 0.004 is before the first write time 0.01" in line, line
