"""Sweeps over a user's template case (`case = "path"`, pydriver.study.backends.CaseBackend).

Independent answers: each grid point of a granularFoam template gives the closures' simple-shear T* at its
restitution; on the stock-solver template foam_cases/fluidisedBedMKT (Debian's twoPhaseEulerFoam with the
project's libtwoPhaseMKT.so), MKTkineticTheory with t_c = 0 gives the stock kineticTheory's fields and the
stock model ignores t_c, while t_c > 0 changes Theta, and alpha.particles + alpha.air = 1 in every cell.
The template's bytes are hashed before and after; a rerun skips completed cases and reruns an unfinished one.
"""

from __future__ import annotations

import shutil
import subprocess
import sys

import numpy as np
import pytest

from pydriver.foam import env as foam_env
from pydriver.foam import read as foam_read
from pydriver.foam.dictionaries import tree_digest
from pydriver.study.sweeps import load_sweep, read_result, run_sweep
from pydriver.theory import homogeneous
from pydriver.theory.validation import ParameterError

pytestmark = pytest.mark.openfoam

FLUIDISED = foam_env.CASES / "fluidisedBedMKT"
TWO_PHASE_LIB = foam_env.LIBBIN / "libtwoPhaseMKT.so"


def _write(path, text):
    path.write_text(text)
    return path


def test_granularfoam_template_sweep_is_the_closures_and_resumes(tmp_path):
    template = tmp_path / "myCase"
    shutil.copytree(foam_env.CASES / "simpleShear", template)  # MKT, phi 0.49, k* = 1e5 (kn 138.24 N/m)
    (template / "log.old").write_text("a log of an earlier run: not part of a clone")
    before = tree_digest(template)
    spec = _write(
        tmp_path / "sweep.toml",
        'case = "myCase"   # relative to this file\n[parameters]\n"constant/granularProperties:e" = [0.8, 0.95]\n',
    )
    sweep = load_sweep(spec)
    assert sweep.scene == str(template.resolve()) and sweep.backend == "case"
    out = tmp_path / "out"
    summary = run_sweep(sweep, out, progress=False)
    assert summary.cases_done == 2 and summary.cases_failed == 0, summary.failures
    for case in sweep.cases():
        record = read_result(out / "cases" / case.case_id)
        e = case.params["constant/granularProperties:e"]
        T_star = record["outputs"]["Theta_max"] / 0.008**2  # gammadot = 1/s
        assert T_star == pytest.approx(homogeneous.simple_shear(0.49, e, "mkt", kstar=1e5).T_star, rel=1e-9)
        assert not (out / "cases" / case.case_id / "case" / "log.old").exists()
    assert tree_digest(template) == before
    # resumable: a killed case (its .partial folder, no result) reruns, the complete one is skipped
    first = sweep.cases()[0]
    shutil.move(out / "cases" / first.case_id, out / "cases" / f"{first.case_id}.partial")
    (out / "cases" / f"{first.case_id}.partial" / "result.json").unlink()
    again = run_sweep(sweep, out, progress=False)
    assert (again.cases_done, again.cases_skipped, again.cases_failed) == (1, 1, 0)
    assert read_result(out / "cases" / first.case_id)["status"] == "done"
    assert tree_digest(template) == before


@pytest.mark.skipif(not TWO_PHASE_LIB.is_file(), reason=f"{TWO_PHASE_LIB} is not built: run the setup")
def test_stock_solver_template_sweep(tmp_path):
    before = tree_digest(FLUIDISED)
    particles = "constant/turbulenceProperties.particles:RAS"
    spec = _write(
        tmp_path / "bed.toml",
        f'case = "{FLUIDISED}"\n[parameters]\n'
        f'"{particles}/RASModel" = ["kineticTheory", "MKTkineticTheory"]\n'
        f'"{particles}/MKTkineticTheoryCoeffs/tc" = [0, 1e-4]\n'
        '"system/controlDict:endTime" = 0.0004\n"system/controlDict:writeInterval" = 0.0004\n',
    )
    sweep = load_sweep(spec)
    out = tmp_path / "out"
    summary = run_sweep(sweep, out, workers=2, progress=False)
    assert summary.cases_done == 4 and summary.cases_failed == 0, summary.failures
    fields = {}
    for case in sweep.cases():
        record = read_result(out / "cases" / case.case_id)["outputs"]
        assert record["application"] == "twoPhaseEulerFoam" and record["time"] == pytest.approx(0.0004)
        key = (case.params[f"{particles}/RASModel"], case.params[f"{particles}/MKTkineticTheoryCoeffs/tc"])
        _, _, fields[key] = foam_read.read_cell_fields(out / "cases" / case.case_id / "case")
    for f in fields.values():
        assert np.max(np.abs(f["alpha.particles"] + f["alpha.air"] - 1.0)) < 2e-6  # 6 written digits
    stock, mkt0, mkt = fields[("kineticTheory", 0)], fields[("MKTkineticTheory", 0)], fields[("MKTkineticTheory", 1e-4)]
    for name in ("alpha.particles", "Theta.particles", "U.particles", "p"):  # to the 6 digits written
        scale = np.max(np.abs(stock[name]))
        assert np.max(np.abs(mkt0[name] - stock[name])) <= 1e-6 * scale, name  # K = 1: the stock model
        assert np.max(np.abs(fields[("kineticTheory", 1e-4)][name] - stock[name])) <= 1e-6 * scale, name
    assert np.mean(mkt["Theta.particles"]) > np.mean(stock["Theta.particles"]) * 1.01  # K < 1: less dissipation
    assert tree_digest(FLUIDISED) == before


def test_bad_template_sweep_refused_before_anything_runs(tmp_path):
    template = tmp_path / "myCase"
    shutil.copytree(foam_env.CASES / "simpleShear", template)
    before = tree_digest(template)
    cases = {
        '"constant/granularProperties:e" = [0.9, "rough"]': ["constant/granularProperties:e", "a number stands"],
        '"constant/granularProperties:phi" = 0.5': ["constant/granularProperties:phi", "no entry 'phi'"],
        '"constant/transportProperties:nu" = 1e-5': ["constant/transportProperties", "no such dictionary file"],
        '"0/Theta:boundaryField/top/value" = 0': ["0/Theta:boundaryField/top/value", "no entry 'top'"],
        "e = 0.9": ["e", "FILE:ENTRY"],
    }
    for line, named in cases.items():
        spec = _write(tmp_path / "bad.toml", f'case = "myCase"\n[parameters]\n{line}\n')
        with pytest.raises(ParameterError) as err:
            load_sweep(spec)
        for part in named:
            assert part in str(err.value), (line, str(err.value))
    spec = _write(tmp_path / "bad.toml", 'case = "myCase"\nscene = "simple-shear"\n')
    with pytest.raises(ParameterError, match="scene"):
        load_sweep(spec)
    with pytest.raises(ParameterError, match="case"):
        load_sweep(_write(tmp_path / "bad.toml", 'case = "noSuchCase"\n'))
    # the command line: one line, exit 2, no output folder, the template as it was
    spec = _write(tmp_path / "bad.toml", 'case = "myCase"\n[parameters]\n"constant/granularProperties:model" = 2\n')
    proc = subprocess.run(
        [sys.executable, "-m", "pydriver", "sweep", str(spec), "--out", str(tmp_path / "out")],
        capture_output=True,
        text=True,
        cwd=foam_env.REPO,
        timeout=120,
    )
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1 and "constant/granularProperties:model" in lines[0], proc.stderr
    assert not (tmp_path / "out").exists()
    assert tree_digest(template) == before
