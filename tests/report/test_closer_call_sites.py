"""The closer-model rule at its call sites in the reproduction: the signed deviations and the runaway flag
of the error table reach readings.shear_verdicts (a runaway counts against its model, a failed run decides
nothing), and the plane-shear cores carry granularFoam's mesh error (40 against 160 cells)."""

from __future__ import annotations

import math

import pytest

from pydriver.report import document
from pydriver.study import reproduce


def _rows(kt, mkt, *, mkt_runaway=True):
    base = {
        "scene": "simple-shear",
        "case": "e=0.9 phi=0.5",
        "e": 0.9,
        "phi": 0.5,
        "quantity": "T*",
        "reference_stat_error": 0.01,
        "reference_steady": True,
        "reference_drift": 0.001,
    }
    return [
        dict(base, model="kt", deviation=kt, error=abs(kt), runaway=False),
        dict(
            base,
            model="mkt",
            deviation=mkt,
            error=math.nan if mkt is None else abs(mkt),
            runaway=mkt is None and mkt_runaway,
        ),
    ]


def test_signed_deviations_reach_the_rule() -> None:
    # KT 5 % cold, MKT 4 % hot: they straddle the DEM, midpoint -0.5 %, within 2 x 1 %
    assert "| not told apart |" in document._shear_reading(_rows(-0.05, 0.04))
    # the same sizes on one side: the DEM 4.5 % below the midpoint
    assert "| MKT closer |" in document._shear_reading(_rows(0.05, 0.04))


def test_runaway_counts_against_mkt_and_a_failure_decides_nothing() -> None:
    assert "| KT closer (MKT has no steady state) |" in document._shear_reading(_rows(0.05, None))
    assert "| MKT run failed |" in document._shear_reading(_rows(0.05, None, mkt_runaway=False))


class _Profile:
    def __init__(self, T: float) -> None:
        self.T = T

    def core(self, H: float) -> dict:
        return {"T_core": self.T, "phi_core": 0.5}


def test_mesh_core_error_is_40_against_the_finest(monkeypatch: pytest.MonkeyPatch) -> None:
    cores = {10: 1.3, 20: 1.1, 40: 1.02, 80: 1.005, 160: 1.0}
    monkeypatch.setattr(reproduce.Profile, "from_continuum", staticmethod(lambda path: _Profile(cores[path])))
    mesh = [{"status": "done", "params": {"cells": c}, "outputs": {"profiles": c}} for c in cores]
    assert reproduce._mesh_core_error(mesh, 40) == pytest.approx(0.02)
    # the report's mesh is the finest (or was not run): the step from the next coarser, an upper bound
    assert reproduce._mesh_core_error(mesh, 160) == pytest.approx(0.005)
    assert reproduce._mesh_core_error(mesh[:1], 40) is None
    failed = [dict(r, status="failed") if r["params"]["cells"] == 160 else r for r in mesh]
    assert reproduce._mesh_core_error(failed, 40) == pytest.approx(abs(1.02 - 1.005) / 1.005)
    # the continuum cores carry it, relative to their own core T; the DEM's keeps its own error
    profiles = {0.9: {"kt": _Profile(2.0), "mkt": _Profile(3.0)}}
    got = reproduce._cores({}, profiles, 0.02)
    assert got[(0.9, "kt")].T_err == pytest.approx(0.04) and got[(0.9, "mkt")].T_err == pytest.approx(0.06)
    assert reproduce._cores({}, profiles, None)[(0.9, "kt")].T_err is None


def test_reproduction_report_draws_no_core_verdict_at_an_assumed_psi() -> None:
    """The reproduction's plane-shear claim: a verdict where Psi was fitted to the DEM slip, none where the
    models ran at the assumed Psi (the fit failed), the same cores either way."""
    from pydriver.report import document
    from pydriver.report.readings import Core

    dem = Core(T=1.0e-5, phi=0.57, T_err=1e-7, steady=True)
    models = {"kt": Core(T=0.6e-5, phi=0.57), "mkt": Core(T=1.01e-5, phi=0.57)}
    fitted = document._core_temperature_reading(0.9, dem, models, {"psi": 0.1, "note": "fitted"})
    assert "underpredicts" in fitted and "closer to it than KT" in fitted
    assumed = document._core_temperature_reading(
        0.9, dem, models, {"psi": 0.1, "note": "fit failed (slip 0.09 m/s not reached); Psi = 0.1 assumed"}
    )
    assert assumed.startswith("e = 0.9: no verdict") and "not reached" in assumed
    assert "underpredicts" not in assumed
