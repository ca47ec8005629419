"""The quick stability matrix: every corner gets an explained outcome, and the outcomes agree with theory."""

from __future__ import annotations

import pytest

from pydriver.setup_env import APPBIN

pytestmark = [
    pytest.mark.openfoam,
    pytest.mark.slow,
    pytest.mark.skipif(not (APPBIN / "granularFoam").exists(), reason="granularFoam not built: run the setup"),
]


@pytest.fixture(scope="module")
def matrix(tmp_path_factory: pytest.TempPathFactory) -> list[dict]:
    from pydriver.study.stability import run_matrix

    return run_matrix(tmp_path_factory.mktemp("stability"), "quick")


def _row(rows: list[dict], label: str, model: str) -> dict:
    return next(r for r in rows if r["label"] == label and r["model"] == model)


def test_no_unexplained_outcome(matrix: list[dict]) -> None:
    bad = [(r["label"], r["model"], r["evidence"]) for r in matrix if r["outcome"] == "error"]
    assert not bad
    assert all("nan" not in r["evidence"].lower().split() for r in matrix)


def test_simple_shear_corners_match_theory(matrix: list[dict]) -> None:
    from pydriver.theory.homogeneous import simple_shear

    for r in matrix:
        if r["scene"] != "simple-shear" or r["model"] == "dem":
            continue
        params = dict(p.split("=") for p in r["params"].split())
        phi, e = float(params["phi"]), float(params["e"])
        if phi >= 0.636:
            assert r["outcome"] == "refused" and "0.636" in r["evidence"]
            continue
        theory = simple_shear(
            phi, e, r["model"], kstar=float(params.get("kstar", 1e5)) if r["model"] == "mkt" else None
        )
        assert r["outcome"] == ("converged" if theory.steady else "no steady state"), (
            r["label"],
            r["model"],
            r["evidence"],
        )


def _number(text: str, name: str) -> float:
    import re

    return float(re.search(rf"{name} = ([0-9.eE+-]+)", text).group(1))


def test_plane_shear_agrees_with_solve_bvp(matrix: list[dict]) -> None:
    """Converged plane-shear corners against scipy's BVP: the 40-cell discretisation error (4.5 % KT,
    2.8 % MKT in T_core, docs/solver.md) at every wall speed and pseudo-time step, 4x smaller at 80 cells."""
    checked = 0
    for r in matrix:
        if r["scene"] != "plane-shear" or r["outcome"] != "converged" or "solve_bvp: T_core" not in r["theory"]:
            continue
        cells = int(dict(p.split("=") for p in r["params"].split()).get("cells", 40))
        if cells < 40:
            continue
        diff = float(r["difference_to_theory"])
        assert diff < (0.06 if cells == 40 else 0.015), (r["label"], r["model"], diff)
        checked += 1
    assert checked >= 10


def test_adaptive_pseudo_time_step_keeps_the_steady_state(matrix: list[dict]) -> None:
    """deltaT = 1000 shear times stalls the iteration; the solver cuts it and reaches the same state as 10."""
    for model in ("kt", "mkt"):
        big = _row(matrix, "plane shear pseudo-time step 1000 s", model)
        small = _row(matrix, "plane shear pseudo-time step 10 s", model)
        assert big["outcome"] == small["outcome"] == "converged"
        assert abs(_number(big["evidence"], "T_core") / _number(small["evidence"], "T_core") - 1) < 1e-4


def test_dense_plane_shear_converges_and_says_it_is_near_packing(matrix: list[dict]) -> None:
    """phi_mean = 0.6: the core nears packing. MKT used to crash (sigFpe after alpha hit its bound) or stop
    on a cellwise runaway test that does not hold with conduction; it now ends at its steady state (or in a
    limit cycle of relative amplitude < 1e-5 around it, which the evidence says)."""
    for model in ("kt", "mkt"):
        r = _row(matrix, "plane shear phi_mean = 0.6 (core would pass packing)", model)
        assert r["outcome"] == "converged", r["evidence"]
        assert "STEADY: residual" in r["evidence"] or "settled at residual" in r["evidence"]
        phi_core = _number(r["evidence"], "phi_core")
        assert 0.6 < phi_core < 0.636
        assert ("near random close packing" in r["warnings"]) == (phi_core > 0.62), (model, r["warnings"])
    assert _number(
        _row(matrix, "plane shear phi_mean = 0.6 (core would pass packing)", "mkt")["evidence"], "T_core"
    ) > 10 * _number(
        _row(matrix, "plane shear phi_mean = 0.6 (core would pass packing)", "kt")["evidence"], "T_core"
    )  # MKT's dense core is far hotter


def test_elastic_plane_shear_is_never_called_steady(matrix: list[dict]) -> None:
    """No dissipation anywhere: a shrinking pseudo-time step once made the per-step change look converged."""
    for model in ("kt", "mkt"):
        r = _row(matrix, "plane shear elastic e = 1", model)
        assert r["outcome"] == "no steady state", r["evidence"]


def test_cooling_corners_match_the_ode(matrix: list[dict]) -> None:
    for r in matrix:
        if r["scene"] == "cooling" and r["outcome"] == "converged":
            assert float(r["difference_to_theory"]) < 1e-4, (r["label"], r["difference_to_theory"])
    assert _row(matrix, "cooling in 2 time steps (far too large)", "kt")["outcome"] == "refused"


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
    for model in ("kt", "mkt"):  # the divergence guard scales with (gammadot d)^2
        assert _row(matrix, "shear rate 1e+06 1/s", model)["outcome"] == "converged"
    assert "particles" in _row(matrix, "DEM dense phi = 0.6, 64 particles", "dem")["evidence"]
    assert _row(matrix, "DEM dense phi = 0.6, 64 particles", "dem")["outcome"] == "refused"
    assert "k* >= " in _row(matrix, "stiffness k* = 1000", "mkt")["theory"]  # the threshold beside the verdict


def test_a_crash_is_an_error_not_a_refusal() -> None:
    """The classification reads the exception, not words: a sigFpe crash whose log says 'is not' once passed
    for a refusal."""
    from pydriver.study.stability import classify

    crash = {
        "status": "failed",
        "reason": "FoamRunError: granularFoam failed: crashed with SIGFPE (floating-point "
        "exception) after 'Time = 1500' (log: x); PWD is not the cwd()",
    }
    assert classify(crash)[0] == "error"
    refusal = {"status": "failed", "reason": "ParameterError: phi = 0.7 is out of range: allowed (0, 0.636)"}
    assert classify(refusal)[0] == "refused"
    budget = {"status": "failed", "reason": "FoamRunError: granularFoam failed: stopped at its wall-time budget"}
    assert classify(budget)[0] == "refused"
    nan = {"status": "done", "outputs": {"T_star": float("nan"), "steady": True}}
    assert classify(nan)[0] == "error"


def test_a_runaway_is_no_steady_state_only_where_the_theory_has_none() -> None:
    """A solver's THERMAL RUNAWAY stop is physics where MKT has no root, and a solver fault where it has one;
    the theory notes come from the closures, run here for both sides of MKT's threshold."""
    from pydriver.study.stability import Corner, TheoryNote, _theory_note, classify, reconcile
    from pydriver.theory.homogeneous import minimum_kstar

    threshold = minimum_kstar(0.5, 0.9)
    stopped = {
        "status": "failed",
        "reason": "FoamRunError: granularFoam failed: THERMAL RUNAWAY at Time = 12: "
        "T grows without bound (roots: none)",
    }
    outcome, evidence = classify(stopped)
    assert outcome == "no steady state"
    for kstar, expected in ((0.5 * threshold, "no steady state"), (2.0 * threshold, "error")):
        theory = _theory_note(Corner("k*", "simple-shear", "mkt", {"phi": 0.5, "e": 0.9, "kstar": kstar}))
        assert reconcile(outcome, evidence, theory)[0] == expected, (kstar, theory)
    diverged = "FoamRunError: granularFoam failed: DIVERGED at Time = 3"
    elastic = _theory_note(Corner("e = 1", "plane-shear", "kt", {"e": 1.0, "e_wall": 1.0}))
    assert elastic.steady is False and reconcile("error", diverged, elastic)[0] == "no steady state"
    assert reconcile("error", diverged, TheoryNote("theory: T* = 0.9", True))[0] == "error"
    assert reconcile("converged", "T* = 0.9", TheoryNote("theory: T* = 0.9", True)) == ("converged", "T* = 0.9")
    # a theory that gives no verdict (it refused, or solve_bvp failed) leaves the solver's outcome as it is
    assert reconcile(outcome, evidence, TheoryNote("theory refuses: e = 2"))[0] == "no steady state"
