"""The dilute uniform-shear reference: its Navier-Stokes order against the kinetic theory's dilute end
(an independent check of the closures), its elastic limit, and the size of the Grad correction."""

from __future__ import annotations

import numpy as np
import pytest

from pydriver.theory import dilute_usf
from pydriver.theory.homogeneous import simple_shear


@pytest.mark.parametrize("e", [0.7, 0.8, 0.9, 0.95, 0.99])
def test_kinetic_theory_tends_to_the_navier_stokes_dilute_limit(e: float) -> None:
    """Garzo-Dufty closures at phi = 1e-4 against eta0/(nu_eta* - zeta*/2) balanced by the cooling: the two
    differ only by the closures' second-Sonine (a2) terms and O(phi) Enskog factors, well under 0.5 %."""
    phi = 1e-4
    kt = simple_shear(phi, e, "kt").T_star
    assert kt == pytest.approx(float(dilute_usf.temperature_star(phi, e, "navier-stokes")), rel=5e-3)


def test_grad_tends_to_navier_stokes_as_e_tends_to_one() -> None:
    ratios = dilute_usf.grad_over_navier_stokes(np.array([0.7, 0.9, 0.99, 0.9999]))
    assert np.all(np.diff(ratios) > 0) and ratios[-1] == pytest.approx(1.0, abs=1e-3)
    # to first order in zeta*: T_Grad/T_NS = 1 - zeta*/nu_eta* - zeta*/(2 nu_eta*)
    e = 0.999
    zeta, nu = 5 / 12 * (1 - e**2), (3 - e) * (1 + e) / 4
    assert float(dilute_usf.grad_over_navier_stokes(e)) == pytest.approx(1 - 1.5 * zeta / nu, abs=1e-5)


def test_grad_satisfies_the_moment_balances() -> None:
    """Rebuild P_yy, P_xy from the Grad closure and check the energy balance -2 a P_xy = 3 p zeta."""
    e = 0.8
    zeta, nu = 5 / 12 * (1 - e**2), (3 - e) * (1 + e) / 4
    a = float(np.sqrt(dilute_usf.reduced_shear_rate_squared(e, "grad")))  # in units nu0 = 1, p = 1
    p_yy = 1.0 - zeta / nu
    p_xy = -a * p_yy / nu
    assert -2.0 * a * p_xy == pytest.approx(3.0 * zeta, rel=1e-12)


def test_bad_input_names_the_parameter() -> None:
    with pytest.raises(ValueError, match="^e = "):
        dilute_usf.temperature_star(0.1, 1.0)
    with pytest.raises(ValueError, match="order"):
        dilute_usf.reduced_shear_rate_squared(0.9, "burnett")
