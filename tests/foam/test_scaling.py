"""KT plane shear has no material time scale: T scales as U^2 and phi is unchanged (Bagnold scaling).

An independent check of the solver's pseudo-time handling over four decades of wall speed."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from pydriver.setup_env import APPBIN

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.openfoam
@pytest.mark.skipif(not (APPBIN / "granularFoam").exists(), reason="granularFoam not built: run the setup")
def test_kt_plane_shear_bagnold_scaling(tmp_path: Path) -> None:
    results = {}
    for U in (0.002, 20.0):
        run = subprocess.run(
            [
                sys.executable,
                "-m",
                "pydriver",
                "run",
                "plane-shear",
                "--model",
                "kt",
                "--set",
                f"U={U}",
                "cells=20",
                "--case",
                str(tmp_path / f"U{U}"),
                "--json",
            ],
            capture_output=True,
            text=True,
            cwd=REPO,
            timeout=600,
        )
        assert run.returncode == 0, run.stderr[-2000:]
        results[U] = json.loads(run.stdout)
    slow, fast = results[0.002], results[20.0]
    assert slow["steady"] and fast["steady"]
    assert fast["phi_core"] == pytest.approx(slow["phi_core"], rel=1e-5)
    assert fast["T_core"] / slow["T_core"] == pytest.approx((20.0 / 0.002) ** 2, rel=1e-4)
    assert fast["slip"] / slow["slip"] == pytest.approx(1e4, rel=1e-4)
