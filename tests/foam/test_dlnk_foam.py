"""The C++ d ln K/dTheta (granularFoam's runaway test, 1/T + dlnKdT <= 0) against a finite difference of the
Python K (pydriver.theory.closures.contact_correction), through the granularClosures utility, every K form."""

from __future__ import annotations

import math
import subprocess
import warnings

import numpy as np
import pytest

from pydriver.foam import env as foam_env
from pydriver.theory import closures as cl
from pydriver.theory.validation import NearPackingWarning

pytestmark = pytest.mark.openfoam

D, RHO, TC = 0.008, 2700.0, 3.3e-4


def _closures_table(tmp_path, k_word: str, points) -> dict[str, np.ndarray]:
    (tmp_path / "constant").mkdir(parents=True)
    (tmp_path / "system").mkdir()
    (tmp_path / "system" / "controlDict").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary; object controlDict; }\n"
        "application granularClosures; startFrom startTime; startTime 0; stopAt endTime; endTime 1;\n"
        "deltaT 1; writeControl timeStep; writeInterval 1;\n"
    )
    (tmp_path / "constant" / "granularProperties").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary; object granularProperties; }\n"
        f"model MKT;\nd [0 1 0 0 0 0 0] {D!r};\nrho [1 -3 0 0 0 0 0] {RHO!r};\ne 0.9;\n"
        f"g0Form torquato;\nmuForm gd99;\nKForm {k_word};\ntc [0 0 1 0 0 0 0] {TC!r};\n"
    )
    pts = tmp_path / "points"
    pts.write_text("".join(f"{p!r} {e!r} {T!r} 0\n" for p, e, T in points))
    out = subprocess.run(
        [foam_env.program("granularClosures"), "-case", str(tmp_path), "-points", str(pts)],
        env=foam_env.run_environment(),
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    lines = out.splitlines()
    lines = lines[next(i for i, ln in enumerate(lines) if ln.startswith("phi e T ")) :]
    rows = np.array([[float(v) for v in ln.split()] for ln in lines[1:]])
    return {name: rows[:, i] for i, name in enumerate(lines[0].split())}


@pytest.mark.parametrize(
    "k_form,k_word", [("exponential", "exponential"), ("luding", "luding"), ("luding-printed", "ludingPrinted")]
)
def test_dlnKdT_against_finite_difference_of_python_K(tmp_path, k_form, k_word):
    # tau_c from 1e-4 to ~3 (past the runaway peak of every form), dense and dilute, both g0 branches
    points = [
        (phi, e, T)
        for phi in (0.05, 0.3, 0.489, 0.52, 0.6, 0.63)
        for e in (0.7, 0.95)
        for T in (1e-7, 1e-5, 1e-3, 1e-1)
    ]
    out = _closures_table(tmp_path, k_word, points)
    assert out["dlnKdT"].size == len(points)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NearPackingWarning)
        for i, (phi, e, T) in enumerate(points):
            h = 1e-5 * T

            def lnK(t: float, phi: float = phi) -> float:
                return math.log(float(cl.contact_correction(phi, t, D, TC, "torquato", k_form)))

            fd = (lnK(T + h) - lnK(T - h)) / (2.0 * h)
            # the FD's truncation error is ~1e-10 relative; an absolute floor for dlnKdT ~ 0 (tau_c -> 0)
            assert out["dlnKdT"][i] == pytest.approx(fd, rel=1e-7, abs=1e-9 / T), (phi, e, T)
            # and the runaway sign 1/T + dlnK/dT is the sign of the difference of ln(T K)
            if abs(1.0 + T * fd) > 1e-6:
                assert (1.0 / T + out["dlnKdT"][i] > 0) == (1.0 + T * fd > 0)
