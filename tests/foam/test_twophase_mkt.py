"""MKTkineticTheory (foam_cases/src/twoPhaseMKT) in Debian's stock twoPhaseEulerFoam, on Debian's own
fluidisedBed tutorial, three time steps in a copy.

Independent answers: the stock kineticTheory model run by the same solver (t_c = 0 must give its fields);
pydriver's closures (K, t_DEM, Torquato g0, Garzo-Dufty) for the K-scaled dissipation, kappa and nut that the
model writes (to 1e-12, as tests/foam/test_closures.py checks granularKineticTheory: both libraries take these
formulas from the one header granularKineticTheory/granularFormulas.H); OpenFOAM's own FatalIOError for bad
entries.
"""

from __future__ import annotations

import math
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from pydriver import setup_env
from pydriver.foam import env as foam_env
from pydriver.foam.read import read_internal_field
from pydriver.theory import closures

pytestmark = pytest.mark.openfoam

TUTORIAL = setup_env.OPENFOAM_SRC / setup_env.FLUIDISED_BED
LIBRARY = foam_env.LIBBIN / "libtwoPhaseMKT.so"
STEPS = 3
TURB = "constant/turbulenceProperties.particles"


@pytest.fixture(scope="module", autouse=True)
def _needs_build():
    missing = [str(p) for p in (TUTORIAL, LIBRARY) if not p.exists()]
    if shutil.which("twoPhaseEulerFoam", path="/usr/bin") is None:
        missing.append("/usr/bin/twoPhaseEulerFoam")
    if missing:
        pytest.skip(f"missing {', '.join(missing)}: run `python3 -m pydriver setup`")


def _case(root: Path, name: str, coeffs: str | None) -> Path:
    """The tutorial for STEPS time steps, every step written at full precision. coeffs None: stock
    kineticTheory; else MKTkineticTheory with the stock coefficients plus `coeffs` (the user's switch)."""
    case = root / name
    shutil.copytree(TUTORIAL, case)
    ctrl = case / "system/controlDict"
    text = ctrl.read_text()
    dt = float(re.search(r"^deltaT\s+(\S+);", text, re.M).group(1))
    for key, value in (
        ("endTime", f"{STEPS * dt:.10g}"),
        ("writeControl", "timeStep"),
        ("writeInterval", "1"),
        ("writePrecision", "17"),
    ):
        text = re.sub(rf"^{key}\s+.*;", f"{key} {value};", text, flags=re.M)
    text = text[: text.index("functions")]  # the tutorial's fieldAverage is not under test
    if coeffs is not None:
        text += 'libs ("libtwoPhaseMKT.so");\n'
        turb = case / TURB
        t = turb.read_text().replace("RASModel kineticTheory;", "RASModel MKTkineticTheory;")
        t = t.replace(
            "    phasePressureCoeffs",
            f"    MKTkineticTheoryCoeffs\n    {{\n        $kineticTheoryCoeffs;\n{coeffs}\n    }}\n\n"
            f"    phasePressureCoeffs",
        )
        turb.write_text(t)
    ctrl.write_text(text)
    return case


def _run(case: Path, check: bool = True) -> tuple[int, str]:
    env = foam_env.run_environment()
    subprocess.run(["blockMesh"], cwd=case, env=env, capture_output=True, check=True)
    proc = subprocess.run(["twoPhaseEulerFoam"], cwd=case, env=env, capture_output=True, text=True)
    out = proc.stdout + proc.stderr
    if check:
        assert proc.returncode == 0, out[-3000:]
    return proc.returncode, out


def _entry(case: Path, file: str, entry: str) -> float:
    env = foam_env.run_environment()
    out = subprocess.run(
        ["foamDictionary", "-entry", entry, "-value", file],
        cwd=case,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    return float(out.split()[-1])


def _times(case: Path) -> list[str]:
    return sorted((p.name for p in case.iterdir() if re.fullmatch(r"[0-9.e-]+", p.name) and p.name != "0"), key=float)


def _field(case: Path, time: str, name: str) -> np.ndarray:
    values = read_internal_field(case, time, name)
    assert values is not None, f"{case.name}/{time}/{name} missing"
    return values


def test_tc_zero_gives_the_stock_kinetic_theory(tmp_path):
    stock = _case(tmp_path, "stock", None)
    mkt = _case(tmp_path, "mkt", "        tc 0;")
    _run(stock)
    _, log = _run(mkt)
    assert "Selecting RAS turbulence model MKTkineticTheory" in log
    times = _times(stock)
    assert times == _times(mkt) and len(times) == STEPS
    compared = 0
    for time in times:
        for path in sorted((stock / time).iterdir()):
            if not path.is_file():
                continue
            a = read_internal_field(stock, time, path.name)
            b = read_internal_field(mkt, time, path.name)
            if a is None:
                continue
            scale = max(float(np.max(np.abs(a))), 1e-300)
            assert np.max(np.abs(a - b)) <= 1e-12 * scale, f"{time}/{path.name} differs"
            compared += 1
    assert compared >= 10 * STEPS  # alpha, U, p, Theta, nut, ... of both phases at every step
    theta = _field(stock, times[-1], "Theta.particles")
    assert np.max(theta) > 0  # the Theta equation has done something in the compared steps


@pytest.mark.parametrize("contact", ["tc 3e-4;", "kn 2;"])
def test_dissipation_lowered_by_the_closures_K(tmp_path, contact):
    coeffs = "\n".join(
        f"        {line}"
        for line in (
            contact,
            "writeDiagnostics on;",
            "radialModel Torquato;",
            "viscosityModel GarzoDufty;",
            "conductivityModel GarzoDufty;",
        )
    )
    case = _case(tmp_path, "mkt", coeffs)
    _run(case)
    rho = _entry(case, "constant/thermophysicalProperties.particles", "mixture/equationOfState/rho")
    d = _entry(case, "constant/phaseProperties", "particles/constantCoeffs/d")
    e = _entry(case, TURB, "RAS/kineticTheoryCoeffs/e")
    residual = _entry(case, TURB, "RAS/kineticTheoryCoeffs/residualAlpha")
    alpha_min_friction = _entry(case, TURB, "RAS/kineticTheoryCoeffs/alphaMinFriction")
    mat = closures.Granular(d=d, rho=rho, e=e, g0_form="torquato")
    t_c = 3e-4 if contact.startswith("tc") else float(closures.lsd_contact_time(2.0, e, mat))
    times = _times(case)
    lowest_k = 1.0
    dense = 0  # points on the pole branch of Torquato's g0 (alpha >= 0.49, granularFormulas.H)
    for before, now in zip(times[:-1], times[1:]):
        # correct() runs once per step, on the step's final alpha, from the Theta of the step before
        alpha = _field(case, now, "alpha.particles")
        theta0 = _field(case, before, "Theta.particles")
        inside = (alpha > 0.05) & (alpha < 0.6) & (theta0 > 0)
        assert inside.sum() > 1000
        a, t0 = alpha[inside], theta0[inside]
        k_py = closures.contact_correction(a, t0, d, t_c, "torquato")
        k_foam = _field(case, now, "K.particles")[inside]
        np.testing.assert_allclose(k_foam, k_py, rtol=1e-12, atol=0)
        # the stock dissipation coefficient (kineticTheoryModel.C, Eq. 3.24), times the closures' K
        g0 = closures.g0(a, "torquato")
        gamma_stock = 12.0 * (1 - e**2) * np.maximum(a**2, residual) * rho * g0 / d * np.sqrt(t0 / math.pi)
        np.testing.assert_allclose(
            _field(case, now, "gammaCoeff.particles")[inside], k_py * gamma_stock, rtol=1e-12, atol=0
        )
        # Garzo-Dufty conductivity, on the same state as the dissipation
        np.testing.assert_allclose(
            _field(case, now, "kappa.particles")[inside],
            closures.transport(a, t0, mat).conductivity,
            rtol=1e-12,
            atol=0,
        )
        # Garzo-Dufty viscosity on the new Theta, where no frictional viscosity is added
        theta1 = _field(case, now, "Theta.particles")
        plain = inside & (alpha < alpha_min_friction) & (theta1 > 0)
        nu_py = closures.transport(alpha[plain], theta1[plain], mat).shear_viscosity / rho
        np.testing.assert_allclose(_field(case, now, "nut.particles")[plain], nu_py, rtol=1e-12, atol=0)
        lowest_k = min(lowest_k, float(k_py.min()))
        dense += int((a >= closures.PHI_TORQUATO_SWITCH).sum())
    assert lowest_k < 0.8  # K really lowers the source somewhere
    assert dense > 100  # both branches of the shared g0 formula are compared, not only Carnahan-Starling


@pytest.mark.parametrize(
    "coeffs,expect",
    [
        ("tc -1e-5;", r"entry tc = -1\S*e-05 in .*turbulenceProperties\.particles.*must be >= 0"),
        ("kn -3;", r"entry kn = -3\S* in .*turbulenceProperties\.particles.*must be > 0"),
        ("tc 1e-5; kn 2;", r"give exactly one of tc"),
        ("writeDiagnostics on;", r"give exactly one of tc"),
        ("radialModel Torquatoo; tc 1e-5;", r"(?s)Unknown radialModel type Torquatoo.*Torquato"),
        ("equilibrium on; tc 1e-5;", r"entry equilibrium on .* with t_c > 0"),
    ],
)
def test_bad_entries_give_fatal_io_error(tmp_path, coeffs, expect):
    case = _case(tmp_path, "bad", f"        {coeffs}")
    rc, out = _run(case, check=False)
    assert rc != 0
    assert "FOAM FATAL IO ERROR" in out, out[-2000:]
    assert re.search(expect, out), out[-2000:]
    assert "turbulenceProperties.particles" in out  # names the file


def test_unknown_model_name_is_refused(tmp_path):
    case = _case(tmp_path, "bad", "        tc 1e-5;")
    turb = case / TURB
    turb.write_text(turb.read_text().replace("RASModel MKTkineticTheory;", "RASModel MKTkinetikTheory;"))
    rc, out = _run(case, check=False)
    assert rc != 0
    assert "FOAM FATAL IO ERROR" in out and "MKTkinetikTheory" in out
    assert "MKTkineticTheory" in out.replace("MKTkinetikTheory", "")  # the valid list offers ours
    assert "turbulenceProperties.particles" in out


def test_fluidised_bed_mkt_case_allrun_allclean(tmp_path):
    """foam_cases/fluidisedBedMKT differs from the tutorial only by the switch, and its Allrun runs it (two
    steps here) with the project's library; Allclean leaves the committed files."""
    committed = foam_env.CASES / "fluidisedBedMKT"
    changed = {
        str(p.relative_to(committed))
        for p in committed.rglob("*")
        if p.is_file()
        and (
            not (TUTORIAL / p.relative_to(committed)).is_file()
            or (TUTORIAL / p.relative_to(committed)).read_bytes() != p.read_bytes()
        )
    }
    assert changed == {"Allrun", "Allclean", "system/controlDict", TURB}
    case = tmp_path / "fluidisedBedMKT"
    shutil.copytree(committed, case)
    ctrl = case / "system/controlDict"
    ctrl.write_text(re.sub(r"^endTime\s+.*;", "endTime 0.0004;", ctrl.read_text(), flags=re.M))
    env = foam_env.run_environment()
    env["GRANULAR_ROOT"] = str(foam_env.REPO)
    env.pop("WM_PROJECT_DIR", None)
    env["LD_LIBRARY_PATH"] = ""  # the Allrun must find the library itself
    proc = subprocess.run(["./Allrun"], cwd=case, env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    log = (case / "log.twoPhaseEulerFoam").read_text()
    assert "Selecting RAS turbulence model MKTkineticTheory" in log and "\nEnd" in log
    subprocess.run(["./Allclean"], cwd=case, check=True)
    assert sorted(p.name for p in case.iterdir()) == sorted(p.name for p in committed.iterdir())
