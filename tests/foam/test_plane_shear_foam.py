"""granularFoam plane shear (alpha-U-Theta between Johnson-Jackson walls, the paper's Table II).

Mass conservation to 1e-10, the dense core of MKT at e = 0.9, 7500 particles (hotter than KT), the whole steady
profiles of phi, u and T of KT, MKT and EKT at 20, 40 and 80 cells against the independent solve_bvp solution
of pydriver.theory.plane_shear_bvp (and the wall slip and wall Theta), each within 1.5x the error measured at
that mesh, with the second-order convergence that the measured errors show (also for fluxForm total against the
BVP's total energy condition), and parallel (mpirun, 2 processes) equal to serial for every model. The refinement
to 640 cells is benchmarks/foam_plane_shear.py.
"""

from __future__ import annotations

import functools
import shutil

import numpy as np
import pytest

from pydriver.foam import command as run_cli
from pydriver.foam import read as foam_read
from pydriver.foam import scenes

pytestmark = pytest.mark.openfoam

CELLS = 20
KSTAR = 1e5  # the stiffness the tolerances below were measured at (pydriver run's default before the scene model)
MESHES = (20, 40, 80)
MODELS = ("kt", "mkt", "ekt")

# Tolerances of the comparison with solve_bvp: 1.5 x the error measured at each mesh (in the comment, the
# measured value, default scene: e = 0.9, 7500 particles, Psi = 0.1, conductive wall flux). Columns:
# max |phi - phi_bvp|, max |u - u_bvp|/(U/2), max |T/T_bvp - 1| over the cells, |slip/slip_bvp - 1| and
# |T_wall/T_bvp(0) - 1| (the wall face values).
QUANTITIES = ("phi", "u/(U/2)", "T (relative)", "slip (relative)", "T at the wall (relative)")
TOLERANCE = {
    ("kt", 20): (9.4e-3, 1.3e-2, 0.25, 2.1e-2, 4.0e-2),  # measured 6.27e-3, 8.67e-3, 0.164, 1.42e-2, 2.66e-2
    ("kt", 40): (2.3e-3, 3.1e-3, 6.0e-2, 4.9e-3, 9.3e-3),  # measured 1.55e-3, 2.07e-3, 4.00e-2, 3.26e-3, 6.17e-3
    ("kt", 80): (6.0e-4, 8.0e-4, 1.5e-2, 1.2e-3, 2.3e-3),  # measured 4.00e-4, 5.35e-4, 1.03e-2, 8.13e-4, 1.56e-3
    ("mkt", 20): (8.0e-3, 1.2e-2, 0.15, 2.3e-2, 3.8e-2),  # measured 5.35e-3, 7.97e-3, 0.103, 1.53e-2, 2.53e-2
    ("mkt", 40): (2.0e-3, 2.9e-3, 3.8e-2, 5.5e-3, 9.1e-3),  # measured 1.34e-3, 1.95e-3, 2.53e-2, 3.66e-3, 6.09e-3
    ("mkt", 80): (5.1e-4, 7.4e-4, 9.7e-3, 1.4e-3, 2.3e-3),  # measured 3.41e-4, 4.93e-4, 6.44e-3, 9.07e-4, 1.53e-3
    ("ekt", 20): (6.5e-3, 1.0e-2, 0.12, 1.9e-2, 3.2e-2),  # measured 4.34e-3, 6.68e-3, 8.17e-2, 1.27e-2, 2.14e-2
    ("ekt", 40): (1.6e-3, 2.5e-3, 3.1e-2, 4.5e-3, 7.7e-3),  # measured 1.07e-3, 1.65e-3, 2.06e-2, 3.02e-3, 5.14e-3
    ("ekt", 80): (3.8e-4, 5.8e-4, 7.3e-3, 1.1e-3, 1.8e-3),  # measured 2.51e-4, 3.90e-4, 4.87e-3, 7.20e-4, 1.20e-3
}
# observed orders 20->40->80 lie in 1.95-2.12 for every quantity and model (second-order FV, smooth solution)
ORDER_RANGE = (1.85, 2.25)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """run(model, cells, processes=1): one plane-shear run per argument set for the whole module (the 80-cell
    runs take ~20 s and serve both the BVP comparison and the order)."""
    base = tmp_path_factory.mktemp("plane")
    done: dict[tuple, dict] = {}

    def get(model: str, cells: int, processes: int = 1, flux_form: str = "conductive") -> dict:
        key = (model, cells, processes, flux_form)
        if key not in done:
            params = {
                "cells": cells,
                "flux_form": flux_form,
                "kstar": KSTAR,
                **({"processes": processes} if processes > 1 else {}),
            }
            done[key] = run_cli.run_scene(
                "plane-shear", model, params, base / "-".join(map(str, key)), show_progress=False
            )
        return done[key]

    return get


@functools.cache
def _bvp(model: str, flux_form: str = "conductive"):
    """The solve_bvp reference of the same scene: same material, t_c, phi_mean, walls and flux form."""
    from pydriver.theory import plane_shear_bvp as bvp
    from pydriver.theory.closures import Granular

    p = scenes.resolve("plane-shear", model, {"flux_form": flux_form, "kstar": KSTAR})
    mat = Granular(d=p["d"], rho=p["rho"], e=p["e"], g0_form=p["g0_form"], mu_form=p["mu_form"])
    case = bvp.PlaneShearCase(
        mat=mat,
        model=model,
        t_c=p["t_c"],
        phi_mean=p["phi_mean"],
        specularity=p["specularity"],
        e_wall=p["e_wall"],
        wall_form=p["wall_form"],
        energy_bc=p["flux_form"],
        k_form=p["k_form"],
    )
    sol = bvp.solve(case, tol=1e-8)
    assert sol.converged, sol.message
    return sol, p


def _errors(run, model: str, cells: int, flux_form: str = "conductive") -> tuple[float, ...]:
    out = run(model, cells, flux_form=flux_form)
    assert out["steady"], out["message"]
    sol, p = _bvp(model, flux_form)
    y, u, T, phi = np.loadtxt(out["profiles"], delimiter=",", skiprows=1).T
    T_wall = float(foam_read.read_patch_entry(out["case"], foam_read.latest_time(out["case"]), "Theta", "bottom")[0])
    # solve_bvp's adaptive mesh has >1000 nodes: its linear interpolation error is < 1e-6, far below these
    return (
        float(np.max(np.abs(phi - np.interp(y, sol.y, sol.phi)))),
        float(np.max(np.abs(u - np.interp(y, sol.y, sol.u)))) / (p["U"] / 2),
        float(np.max(np.abs(T / np.interp(y, sol.y, sol.T) - 1.0))),
        abs(out["slip"] / sol.slip_velocity - 1.0),
        abs(T_wall / sol.T[0] - 1.0),
    )


@pytest.fixture(scope="module")
def kt_mkt(run):
    return run("kt", CELLS), run("mkt", CELLS)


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
    # large wall slip at small specularity, of order 0.03 m/s (docs/model.md section 6.3)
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


MESH_CASES = [
    pytest.param(m, n, marks=[pytest.mark.slow] if n == 80 else [], id=f"{m}-{n}") for m in MODELS for n in MESHES
]


@pytest.mark.parametrize("model,cells", MESH_CASES)
def test_against_bvp(run, model, cells):
    """Whole profiles of phi, u, T and the wall slip against solve_bvp, within 1.5x the error measured at
    this mesh (TOLERANCE): a change of the discretisation, the closures or the wall conditions shows."""
    errors = _errors(run, model, cells)
    for name, err, tol in zip(QUANTITIES, errors, TOLERANCE[(model, cells)]):
        assert err < tol, f"{model}, {cells} cells: {name} differs from solve_bvp by {err:.3e} (allowed {tol:.3e})"


@pytest.mark.slow
@pytest.mark.parametrize("model", MODELS)
def test_second_order_convergence(run, model):
    """The error against solve_bvp falls as h^2: the observed order of each quantity on 20 -> 40 -> 80 cells."""
    errs = np.array([_errors(run, model, n) for n in MESHES])
    orders = np.log(errs[:-1] / errs[1:]) / np.log(np.array(MESHES[1:]) / np.array(MESHES[:-1]))[:, None]
    lo, hi = ORDER_RANGE
    assert np.all((orders > lo) & (orders < hi)), f"{model}: observed orders of {QUANTITIES}: {orders.round(2)}"


@pytest.mark.slow
def test_total_flux_form_second_order_at_the_wall(run):
    """fluxForm total (the whole heat flux at the wall is G - D) against solve_bvp with energy_bc "total": second
    order everywhere, the wall values included (KT, 20 -> 40 -> 80 cells). Measured 40 -> 80: 2.00-2.03; with kappa in
    place of kappa_eff at the wall (issue 13, before the fix) 1.66 for T_wall and 1.78 for the slip."""
    errs = np.array([_errors(run, "kt", n, "total") for n in MESHES])
    orders = np.log(errs[:-1] / errs[1:]) / np.log(np.array(MESHES[1:]) / np.array(MESHES[:-1]))[:, None]
    lo, hi = ORDER_RANGE
    assert np.all((orders > lo) & (orders < hi)), f"fluxForm total: observed orders of {QUANTITIES}: {orders.round(2)}"


@pytest.mark.parametrize("model", MODELS)
def test_parallel_equals_serial(run, model):
    if shutil.which("mpirun") is None:
        pytest.skip("no mpirun")
    par = run(model, CELLS, 2)
    ser = run(model, CELLS)
    a = np.loadtxt(par["profiles"], delimiter=",", skiprows=1)
    b = np.loadtxt(ser["profiles"], delimiter=",", skiprows=1)
    assert par["steady"], par["message"]
    # measured: at most 5e-10 relative (KT, MKT, EKT); both runs stop at the same steady tolerance 1e-8 per step
    assert np.allclose(a, b, rtol=1e-7, atol=1e-12), f"{model}: max difference {np.max(np.abs(a - b)):.3e}"
    assert abs(par["mass_error"]) < 1e-10


def test_mesh_sequencing_reaches_the_same_steady_state(tmp_path, monkeypatch):
    """A fine mesh started from the interpolated coarse solution ends where the uniform start ends (the
    start changes the path, not the answer), with phi_mean kept exactly."""
    from pydriver.foam import command as run_cli

    monkeypatch.setattr(run_cli, "SEQUENCE_ABOVE", 20)
    plain = run_cli.run_scene(
        "plane-shear", "mkt", {"cells": 40, "coarse_start": "off"}, case=tmp_path / "plain", show_progress=False
    )
    sequenced = run_cli.run_scene("plane-shear", "mkt", {"cells": 40}, case=tmp_path / "seq", show_progress=False)
    assert "coarse_start_cells" not in plain and sequenced["coarse_start_cells"] == 10
    assert sequenced["T_core"] == pytest.approx(plain["T_core"], rel=2e-5)
    assert sequenced["phi_core"] == pytest.approx(plain["phi_core"], rel=2e-6)
    assert abs(sequenced["mass_error"]) < 1e-10
