"""The quick stability matrix: every corner gets an explained outcome, and the outcomes agree with theory."""

from __future__ import annotations

from pathlib import Path

import pytest

from pydriver.setup_env import APPBIN

pytestmark = [pytest.mark.openfoam, pytest.mark.slow,
              pytest.mark.skipif(not (APPBIN / "granularFoam").exists(), reason="granularFoam not built: run the setup")]


@pytest.fixture(scope="module")
def matrix(tmp_path_factory: pytest.TempPathFactory) -> list[dict]:
    from pydriver.stability import run_matrix

    return run_matrix(tmp_path_factory.mktemp("stability"), quick=True)


def _row(rows: list[dict], label: str, model: str) -> dict:
    return next(r for r in rows if r["label"] == label and r["model"] == model)


def test_no_unexplained_outcome(matrix: list[dict]) -> None:
    bad = [(r["label"], r["model"], r["evidence"]) for r in matrix if r["outcome"] == "error"]
    assert not bad
    assert all("nan" not in r["evidence"].lower().split() for r in matrix)


def test_simple_shear_corners_match_theory(matrix: list[dict]) -> None:
    from pydriver.homogeneous import simple_shear

    for r in matrix:
        if r["scene"] != "simple-shear" or r["model"] == "dem":
            continue
        params = dict(p.split("=") for p in r["params"].split())
        phi, e = float(params["phi"]), float(params["e"])
        if phi >= 0.636:
            assert r["outcome"] == "refused" and "0.636" in r["evidence"]
            continue
        theory = simple_shear(phi, e, r["model"], kstar=float(params.get("kstar", 1e5)) if r["model"] == "mkt" else None)
        assert r["outcome"] == ("converged" if theory.steady else "no steady state"), (r["label"], r["model"], r["evidence"])


def test_named_corners(matrix: list[dict]) -> None:
    assert _row(matrix, "restitution e = 1", "kt")["outcome"] == "no steady state"
    assert _row(matrix, "stiffness k* = 1000", "mkt")["outcome"] == "no steady state"
    assert _row(matrix, "stiffness k* = 1e+09", "mkt")["outcome"] == "converged"
    assert _row(matrix, "plane shear phi_mean = 0.64", "kt")["outcome"] == "refused"
    assert _row(matrix, "DEM time step above t_DEM/50", "dem")["outcome"] == "refused"
    assert _row(matrix, "DEM phi = 0.65", "dem")["outcome"] == "refused"
    assert "max_particle_steps" in _row(matrix, "DEM stiff k* = 1e9", "dem")["evidence"]
    for label in ("plane shear wall speed U = 0.002 m/s", "plane shear wall speed U = 20 m/s", "plane shear 5 cells"):
        assert _row(matrix, label, "kt")["outcome"] == "converged", label
    assert "near random close packing" in _row(matrix, "solid fraction phi = 0.63", "kt")["warnings"]
