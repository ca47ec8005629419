"""Johnson-Jackson wall terms (pydriver.theory.walls) against the paper's printed eq. 24 and their limits."""

import math

import numpy as np
import pytest

from pydriver.theory import walls
from pydriver.theory.closures import Granular, g0
from pydriver.theory.plane_shear_bvp import PlaneShearCase, solve
from pydriver.theory.specularity import fit_specularity
from pydriver.theory.validation import ParameterError

MAT = Granular(d=0.008, rho=2700.0, e=0.9)
PHI_C = 0.636


def eq24_literal(phi, T, e_w, d, rho):
    """Paper eq. 24 typed as printed."""
    return (
        ((1.0 / 4.0) * math.pi * rho * d**3 * T * (1 - e_w**2))
        * (np.sqrt(3 * T) / (d * ((PHI_C / phi) ** (1.0 / 3.0) - 1)))
        * (1.0 / (d**2 * (PHI_C / phi) ** (2.0 / 3.0)))
    )


def test_paper_dissipation_is_eq24_at_random_points():
    rng = np.random.default_rng(1)
    phi = rng.uniform(0.01, 0.62, 200)
    T = 10 ** rng.uniform(-7, -1, 200)
    for e_w in (0.5, 0.9, 0.99):
        for d in (0.001, 0.008):
            mat = Granular(d=d, rho=2700.0, e=0.9)
            got = walls.wall_dissipation(phi, T, mat, e_wall=e_w, form="paper")
            np.testing.assert_allclose(got, eq24_literal(phi, T, e_w, d, 2700.0), rtol=1e-12)


def test_paper_momentum_term_is_eq22():
    # eq. 22: second term Psi sqrt(3T) pi rho phi |u_sl| / (6 phi_c [1 - (phi/phi_c)^(1/3)]) = F |u_sl|
    rng = np.random.default_rng(2)
    phi, T, u = rng.uniform(0.01, 0.62, 50), 10 ** rng.uniform(-6, -2, 50), rng.uniform(-0.1, 0.1, 50)
    psi = 0.37
    eq22 = psi * np.sqrt(3 * T) * math.pi * MAT.rho * phi * np.abs(u) / (6 * PHI_C * (1 - (phi / PHI_C) ** (1 / 3)))
    np.testing.assert_allclose(np.abs(walls.wall_traction(phi, T, u, MAT, psi, "paper")), eq22, rtol=1e-12)
    # eq. 25 with |u_sl|^2 (the printed |u_sl| is dimensionally wrong)
    np.testing.assert_allclose(walls.slip_generation(phi, T, u, MAT, psi, "paper"), eq22 * np.abs(u), rtol=1e-12)


def test_mfix_form_uses_g0():
    phi = np.linspace(0.05, 0.6, 12)
    T = 1e-4
    ratio_F = walls.friction_coefficient(phi, T, MAT, 0.2, "mfix") / walls.friction_coefficient(
        phi, T, MAT, 0.2, "paper"
    )
    np.testing.assert_allclose(ratio_F, g0(phi) * (1 - (phi / PHI_C) ** (1 / 3)), rtol=1e-12)
    D = walls.wall_dissipation(phi, T, MAT, 0.8, "mfix")
    np.testing.assert_allclose(
        D, math.sqrt(3) * math.pi / (4 * PHI_C) * (1 - 0.64) * MAT.rho * phi * g0(phi) * T**1.5, rtol=1e-12
    )


@pytest.mark.parametrize("form", walls.WALL_FORMS)
def test_limits(form):
    phi, T, u = 0.3, 2e-4, 0.03
    # no friction for a specular wall, no wall loss for an elastic wall, no slip heating without slip
    assert walls.friction_coefficient(phi, T, MAT, 0.0, form) == 0.0
    assert walls.wall_dissipation(phi, T, MAT, 1.0, form) == 0.0
    assert walls.slip_generation(phi, T, 0.0, MAT, 0.5, form) == 0.0
    # G = F u^2, traction opposes slip, all linear in Psi
    F = walls.friction_coefficient(phi, T, MAT, 0.5, form)
    assert walls.slip_generation(phi, T, -u, MAT, 0.5, form) == pytest.approx(F * u * u, rel=1e-14)
    assert walls.wall_traction(phi, T, u, MAT, 0.5, form) < 0 < walls.wall_traction(phi, T, -u, MAT, 0.5, form)
    assert walls.friction_coefficient(phi, T, MAT, 0.25, form) == pytest.approx(F / 2, rel=1e-14)
    # dilute limit: chi_w -> 1, F/phi -> pi sqrt(3)/(6 phi_c) Psi rho sqrt(T)
    small = 1e-12  # the paper's factor approaches 1 like (phi/phi_c)^(1/3)
    assert walls.friction_coefficient(small, T, MAT, 0.5, form) / small == pytest.approx(
        math.pi * math.sqrt(3) / (6 * PHI_C) * 0.5 * MAT.rho * math.sqrt(T), rel=2 * (small / PHI_C) ** (1 / 3)
    )
    # default e_wall is the particle restitution
    assert walls.wall_dissipation(phi, T, MAT, None, form) == walls.wall_dissipation(phi, T, MAT, MAT.e, form)
    # net flux into the medium
    assert walls.net_wall_heat_flux(phi, T, u, MAT, 0.5, 0.9, form) == pytest.approx(
        walls.slip_generation(phi, T, u, MAT, 0.5, form) - walls.wall_dissipation(phi, T, MAT, 0.9, form)
    )


def test_vectorised_and_validated():
    phi = np.array([[0.1, 0.2], [0.3, 0.4]])
    assert walls.slip_generation(phi, 1e-4, np.array([0.01, 0.02]), MAT).shape == (2, 2)
    with pytest.raises(ParameterError):
        walls.friction_coefficient(0.64, 1e-4, MAT)
    with pytest.raises(ParameterError):
        walls.friction_coefficient(0.3, 1e-4, MAT, specularity=1.5)
    with pytest.raises(ParameterError):
        walls.wall_dissipation(0.3, -1.0, MAT)
    with pytest.raises(ParameterError):
        walls.wall_dissipation(0.3, 1e-4, MAT, form="mfx")
    with pytest.raises(ParameterError):
        walls.wall_dissipation(0.3, 1e-4, MAT, e_wall=1.2)


def test_fit_specularity_round_trip():
    case = PlaneShearCase(mat=MAT, phi_mean=0.19, specularity=0.3)
    target = solve(case).raise_if_failed().slip_velocity
    psi, sol = fit_specularity(case, target, bracket=(0.1, 0.8), xtol=1e-9)
    assert psi == pytest.approx(0.3, rel=1e-6)
    assert sol.slip_velocity == pytest.approx(target, rel=1e-6)
    with pytest.raises(ValueError):
        fit_specularity(case, 0.099, bracket=(0.1, 0.8))


@pytest.mark.parametrize("slip", [0.0, 0.013, 0.04])
def test_profile_wall_slip_of_a_linear_profile_with_a_known_slip(slip: float) -> None:
    """Slice centres of a linear profile that lags each wall (at -U/2 and +U/2) by `slip`: the extrapolation
    to the walls gives it back exactly; walls slipping unequally give their mean."""
    U, H = 0.2, 0.2
    y = (np.arange(20) + 0.5) * H / 20
    u = (U / 2 - slip) * (2 * y / H - 1)
    assert walls.profile_wall_slip(y, u, U, H) == pytest.approx(slip, abs=1e-15)
    shifted = u + 0.005  # the bottom wall lags by slip + 0.005, the top by slip - 0.005: |.| of each, averaged
    expected = 0.5 * (slip + 0.005 + abs(slip - 0.005))
    assert walls.profile_wall_slip(y, shifted, U, H) == pytest.approx(expected, abs=1e-15)
