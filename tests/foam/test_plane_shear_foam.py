"""granularFoam plane shear (alpha-U-Theta between Johnson-Jackson walls, the paper's Table II).

Mass conservation to 1e-10, the dense core of MKT at e = 0.9, 7500 particles (hotter than KT), the steady
profiles against the independent solve_bvp solution of pydriver.theory.plane_shear_bvp within the discretisation
error, and parallel (mpirun, 2 processes) equal to serial. Coarse meshes keep the suite short; the mesh
refinement 20-160 cells is benchmarks/foam_plane_shear.py.
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from pydriver.foam import command as run_cli, read as foam_read, scenes

pytestmark = pytest.mark.openfoam

CELLS = 20


@pytest.fixture(scope="module")
def kt_mkt(tmp_path_factory):
    base = tmp_path_factory.mktemp("plane")
    kt = run_cli.run_scene("plane-shear", "kt", {"cells": CELLS}, base / "kt", show_progress=False)
    mkt = run_cli.run_scene("plane-shear", "mkt", {"cells": CELLS}, base / "mkt", show_progress=False)
    return kt, mkt


def test_steady_and_mass_conserved(kt_mkt):
    for out in kt_mkt:
        assert out["steady"], out["message"]
        assert abs(out["mass_error"]) < 1e-10


def test_mkt_dense_hot_core(kt_mkt):
    kt, mkt = kt_mkt
    phi_mean = scenes.resolve("plane-shear", "kt", {})["phi_mean"]
    assert phi_mean == pytest.approx(0.456, abs=0.002)
    # a dense core well above the mean fraction (the paper: about 0.57 at e = 0.9), hotter under MKT
    assert 0.53 < mkt["phi_core"] < 0.60
    assert kt["phi_core"] > phi_mean + 0.05
    assert mkt["T_core"] > 1.2 * kt["T_core"]
    # large wall slip at small specularity, of order 0.03 m/s (model.md sec. 6)
    assert 0.015 < mkt["slip"] < 0.05


def test_profiles_csv_and_symmetry(kt_mkt):
    for out in kt_mkt:
        data = np.loadtxt(out["profiles"], delimiter=",", skiprows=1)
        y, u, T, phi = data.T
        assert len(y) == CELLS and np.all(np.diff(y) > 0)
        # u odd, T and phi even about mid-height
        assert np.allclose(u, -u[::-1], atol=1e-6 * np.max(np.abs(u)))
        assert np.allclose(T, T[::-1], rtol=1e-5)
        assert np.allclose(phi, phi[::-1], rtol=1e-5)


def test_against_bvp(kt_mkt):
    bvp = pytest.importorskip("pydriver.theory.plane_shear_bvp")
    from pydriver.theory.closures import Granular

    kt = kt_mkt[0]
    p = scenes.resolve("plane-shear", "kt", {"cells": CELLS})
    case = bvp.PlaneShearCase(mat=Granular(d=p["d"], rho=p["rho"], e=p["e"]), model="kt", phi_mean=p["phi_mean"],
                              specularity=p["specularity"])
    sol = bvp.solve(case, tol=1e-6)
    assert sol.converged
    data = np.loadtxt(kt["profiles"], delimiter=",", skiprows=1)
    y, u, T, phi = data.T
    # within the discretisation error of 20 cells (measured: 4 % on phi, 10 % on u, 70 % on the core T,
    # decreasing with order ~1.4 under refinement: see docs/solver.md)
    assert np.max(np.abs(phi - np.interp(y, sol.y, sol.phi))) < 0.04
    assert np.max(np.abs(u - np.interp(y, sol.y, sol.u))) < 0.1 * p["U"] / 2
    assert kt["phi_core"] == pytest.approx(sol.phi_core, abs=0.03)
    assert kt["slip"] == pytest.approx(sol.slip_velocity, rel=0.2)


def test_parallel_equals_serial(tmp_path, kt_mkt):
    if shutil.which("mpirun") is None:
        pytest.skip("no mpirun")
    par = run_cli.run_scene("plane-shear", "kt", {"cells": CELLS, "processes": 2}, tmp_path / "par",
                            show_progress=False)
    ser = kt_mkt[0]
    a = np.loadtxt(par["profiles"], delimiter=",", skiprows=1)
    b = np.loadtxt(ser["profiles"], delimiter=",", skiprows=1)
    assert par["steady"]
    assert np.allclose(a, b, rtol=1e-6, atol=1e-12)
    assert abs(par["mass_error"]) < 1e-10


def test_mesh_sequencing_reaches_the_same_steady_state(tmp_path, monkeypatch):
    """A fine mesh started from the interpolated coarse solution ends where the uniform start ends (the
    start changes the path, not the answer), with phi_mean kept exactly."""
    from pydriver.foam import command as run_cli

    monkeypatch.setattr(run_cli, "SEQUENCE_ABOVE", 20)
    plain = run_cli.run_scene("plane-shear", "mkt", {"cells": 40, "coarse_start": "off"}, case=tmp_path / "plain",
                              show_progress=False)
    sequenced = run_cli.run_scene("plane-shear", "mkt", {"cells": 40}, case=tmp_path / "seq", show_progress=False)
    assert "coarse_start_cells" not in plain and sequenced["coarse_start_cells"] == 10
    assert sequenced["T_core"] == pytest.approx(plain["T_core"], rel=2e-5)
    assert sequenced["phi_core"] == pytest.approx(plain["phi_core"], rel=2e-6)
    assert abs(sequenced["mass_error"]) < 1e-10
