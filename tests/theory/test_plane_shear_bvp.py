"""Steady plane shear (pydriver.theory.plane_shear_bvp), each check against an independent answer."""

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import simpson

from pydriver.theory import walls
from pydriver.theory.closures import Granular, dimensionless, dissipation, transport
from pydriver.theory.plane_shear_bvp import PlaneShearCase, critical_phi, solve
from pydriver.theory.validation import ParameterError

MAT = Granular(d=0.008, rho=2700.0, e=0.9)
DENSE = PlaneShearCase(mat=MAT, phi_mean=0.456, specularity=0.1)  # paper Table II, 7500 particles


@pytest.fixture(scope="module")
def dense_kt():
    return solve(DENSE).raise_if_failed()


def uniform_exact(phi, psi, mat, H=0.2, U=0.2):
    """The exact uniform steady state (KT) and the wall restitution that makes it exact.

    Uniform phi and T with linear u solve the BVP iff eta gammadot^2 = Gamma (homogeneous shear,
    T = (5 sqrt(pi)/96) eta* (gammadot d)^2 / zeta*, i.e. docs/model.md 5.1's T* = (5 pi/1152) eta*/(phi^2 g0 ...)),
    eta gammadot = F u_sl at the walls (u_sl = lambda gammadot, lambda = eta/F is T-independent), and
    zero wall heat flux G = D: Psi u_sl^2/6 = (1 - e_w^2) T/4.
    """
    c = dimensionless(phi, mat.e, mat.g0_form, mat.mu_form)
    eta_per_sqrtT = 5 * math.sqrt(math.pi) / 96 * mat.rho * mat.d * float(c.eta_star)
    F_per_sqrtT = (
        math.pi * math.sqrt(3) / (6 * 0.636) * psi * mat.rho * phi * float(walls.wall_contact_factor(phi, mat))
    )
    lam = eta_per_sqrtT / F_per_sqrtT
    gd = U / (H + 2 * lam)
    T = 5 * math.sqrt(math.pi) / 96 * float(c.eta_star) * (gd * mat.d) ** 2 / float(c.zeta_star)
    usl = lam * gd
    e_w = math.sqrt(1 - (2.0 / 3.0) * psi * usl**2 / T)
    return gd, T, usl, e_w


def test_homogeneous_temperature_matches_model_md():
    # docs/model.md section 9: KT simple shear T* = 1.236 at (phi, e) = (0.30, 0.9)
    _, T, _, _ = uniform_exact(0.30, 0.3, MAT)
    gd, _, _, _ = uniform_exact(0.30, 0.3, MAT)
    assert T / (gd * MAT.d) ** 2 == pytest.approx(1.236, abs=1e-3)


@pytest.mark.parametrize("energy_bc", ["conductive", "total"])
@pytest.mark.parametrize("domain", ["half", "full"])
def test_uniform_exact_solution(energy_bc, domain):
    phi, psi = 0.30, 0.3
    gd, T, usl, e_w = uniform_exact(phi, psi, MAT)
    case = PlaneShearCase(mat=MAT, phi_mean=phi, specularity=psi, e_wall=e_w, energy_bc=energy_bc)
    s = solve(case, domain=domain).raise_if_failed()
    np.testing.assert_allclose(s.phi, phi, rtol=1e-7)
    np.testing.assert_allclose(s.T, T, rtol=1e-7)
    np.testing.assert_allclose(s.u, -0.1 + usl + gd * s.y, atol=1e-8 * 0.2)
    assert s.slip_velocity == pytest.approx(usl, rel=1e-7)
    assert s.S == pytest.approx(float(transport(phi, T, MAT).shear_viscosity) * gd, rel=1e-7)
    assert s.P == pytest.approx(float(transport(phi, T, MAT).pressure), rel=1e-7)


def wall_D(s, i):
    c = s.case
    return float(walls.wall_dissipation(s.phi[i], s.T[i], c.mat, c.wall_restitution, c.wall_form))


def test_elastic_interior_energy_balance():
    # e = 1: no collisional dissipation; all the wall work S U leaves through the inelastic walls:
    # S U = D_0 + D_H exactly ("total" wall condition). Reached by continuation in e (0.9 -> ... -> 1).
    prev = None
    for e in (0.9, 0.97, 0.99, 0.997, 0.999, 1.0):
        case = PlaneShearCase(mat=Granular(e=e), phi_mean=0.35, specularity=0.2, e_wall=0.9, energy_bc="total")
        prev = solve(case, initial=prev, continuation=False, max_nodes=5000).raise_if_failed()
    s = prev
    assert float(np.max(dissipation(s.phi, s.T, case.mat))) == 0.0
    assert s.S * case.U == pytest.approx(wall_D(s, 0) + wall_D(s, -1), rel=1e-8)
    assert np.argmax(s.T) == s.T.size // 2  # heated in the bulk, cooled at the walls: hottest at mid-height


@pytest.mark.parametrize("wall_form", walls.WALL_FORMS)
def test_global_energy_balance_dense(wall_form):
    # S U = int Gamma dy + D_0 + D_H for the "total" wall condition (exact; see plane_shear_bvp docs)
    case = dataclasses.replace(DENSE, energy_bc="total", wall_form=wall_form)
    s = solve(case, domain="full").raise_if_failed()
    gamma = dissipation(s.phi, s.T, case.mat)
    int_gamma = simpson(gamma, x=s.y)
    assert s.S * case.U == pytest.approx(int_gamma + wall_D(s, 0) + wall_D(s, -1), rel=1e-6)
    assert s.energy_balance_error < 1e-8


def test_symmetry_full_vs_half(dense_kt):
    full = solve(DENSE, domain="full").raise_if_failed()
    # mirror: T, phi even, u odd about H/2 (compare at the mirrored points by interpolation)
    ym = DENSE.H - full.y[::-1]
    np.testing.assert_allclose(np.interp(full.y, ym, full.T[::-1]), full.T, rtol=1e-6)
    np.testing.assert_allclose(np.interp(full.y, ym, full.phi[::-1]), full.phi, rtol=1e-6)
    np.testing.assert_allclose(np.interp(full.y, ym, -full.u[::-1]), full.u, atol=1e-8)
    assert full.phi_core == pytest.approx(dense_kt.phi_core, rel=1e-7)
    assert full.T_core == pytest.approx(dense_kt.T_core, rel=1e-6)
    assert full.slip_velocity == pytest.approx(dense_kt.slip_velocity, rel=1e-7)
    assert full.S == pytest.approx(dense_kt.S, rel=1e-7)


def test_mass_and_uniform_pressure(dense_kt):
    s = dense_kt
    # Simpson across the slope kinks at phi = 0.49 (Torquato) is good to ~1e-7 only
    assert simpson(s.phi, x=s.y) / DENSE.H == pytest.approx(0.456, rel=1e-6)
    assert np.trapezoid(s.phi, x=s.y) / DENSE.H == pytest.approx(0.456, rel=1e-5)
    p = transport(s.phi, s.T, MAT).pressure
    assert np.ptp(p) / np.mean(p) < 1e-7
    assert s.P == pytest.approx(float(np.mean(p)), rel=1e-9)
    # shear stress uniform: eta du/dy = S, checked by finite differences of the returned u
    dudy = np.gradient(s.u, s.y)
    eta = transport(s.phi, s.T, MAT).shear_viscosity
    np.testing.assert_allclose((eta * dudy)[5:-5], s.S, rtol=2e-3)
    assert not np.any(np.isnan(s.T))


def test_grid_and_tolerance_independence(dense_kt):
    coarse = solve(DENSE, tol=1e-6, n_points=101).raise_if_failed()
    fine = solve(DENSE, tol=1e-10, n_points=401).raise_if_failed()
    for a in (coarse, fine):
        assert a.phi_core == pytest.approx(dense_kt.phi_core, rel=1e-5)
        assert a.T_core == pytest.approx(dense_kt.T_core, rel=1e-4)
        assert a.slip_velocity == pytest.approx(dense_kt.slip_velocity, rel=1e-5)
    assert fine.phi_core == pytest.approx(dense_kt.phi_core, rel=1e-8)
    assert fine.T_core == pytest.approx(dense_kt.T_core, rel=1e-7)


def test_kt_vs_mkt_dense_core(dense_kt, capsys):
    mkt = solve(dataclasses.replace(DENSE, model="mkt", t_c=5e-3)).raise_if_failed()
    with capsys.disabled():
        print(
            f"\n  e=0.9 phi_mean=0.456 Psi=0.1 mfix walls: KT phi_core={dense_kt.phi_core:.4f} "
            f"T_core={dense_kt.T_core:.3e} slip={dense_kt.slip_velocity:.4f}; MKT(t_c=5ms) "
            f"phi_core={mkt.phi_core:.4f} T_core={mkt.T_core:.3e} slip={mkt.slip_velocity:.4f}"
        )
    assert dense_kt.phi_core > 0.55  # the paper's dense core (~0.57)
    assert mkt.T_core > dense_kt.T_core  # MKT core hotter than KT
    assert mkt.phi_core < dense_kt.phi_core
    assert np.max(dense_kt.phi) == pytest.approx(dense_kt.phi_core)  # densest at mid-height


def test_mfix_mu_form_ill_posed_near_packing():
    # docs/model.md section 2.4: kappa_eff < 0 above phi ~ 0.613 (e = 0.9), ~ 0.622 (e = 0.95); gd99 stays positive
    assert critical_phi(0.9, "torquato", "mfix") == pytest.approx(0.613, abs=1e-3)
    assert critical_phi(0.95, "torquato", "mfix") == pytest.approx(0.622, abs=1e-3)
    assert critical_phi(0.9, "torquato", "gd99") == math.inf
    # phi_mean = 0.5: the gd99 core is 0.613, beyond the mfix phi_crit: no mfix solution exists
    gd = solve(dataclasses.replace(DENSE, phi_mean=0.5)).raise_if_failed()
    assert gd.phi_core > critical_phi(0.9, "torquato", "mfix")
    # continuation from it, blending kappa_phi from gd99 to mfix, stalls as kappa_eff -> 0 in the core
    bad = solve(dataclasses.replace(DENSE, phi_mean=0.5, mat=Granular(mu_form="mfix")), initial=gd, time_limit=15.0)
    assert not bad.converged
    assert bad.status == "ill_posed"
    assert "kappa_eff" in bad.message


def test_case_validation():
    with pytest.raises(ParameterError):
        PlaneShearCase(model="mkt", t_c=0.0)
    with pytest.raises(ParameterError):
        PlaneShearCase(model="kt", t_c=1e-3)
    with pytest.raises(ParameterError):
        PlaneShearCase(phi_mean=0.63)
    with pytest.raises(ParameterError):
        PlaneShearCase(energy_bc="flux")
    with pytest.raises(ParameterError):
        PlaneShearCase(specularity=0.0)
