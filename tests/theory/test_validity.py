"""The validity map's inversion against the forward MKT solution (Lambert W for eq. 12, brentq otherwise)."""

from __future__ import annotations

import math

import pytest

from pydriver.theory.homogeneous import simple_shear
from pydriver.theory.validity import contact_time_for


@pytest.mark.parametrize("k_form", ["exponential", "luding"])
@pytest.mark.parametrize("phi, e, kstar", [(0.3, 0.9, 1e5), (0.5, 0.7, 2e5), (0.57, 0.95, 1e6)])
def test_the_paper_t_c_gives_back_ratio_one(phi: float, e: float, kstar: float, k_form: str) -> None:
    forward = simple_shear(phi, e, "mkt", kstar=kstar, k_form=k_form)
    fit = contact_time_for(forward.T_star, phi, e, kstar=kstar, k_form=k_form)
    assert fit.ratio == pytest.approx(1.0, rel=1e-9)
    assert fit.tc_gammadot == pytest.approx(forward.tau, rel=1e-9)
    assert fit.stable


def test_a_hotter_dem_needs_a_longer_contact_time_and_kt_needs_none() -> None:
    kt = simple_shear(0.5, 0.9, "kt").T_star
    assert contact_time_for(kt, 0.5, 0.9, kstar=1e5).tc_gammadot == pytest.approx(0.0, abs=1e-15)
    ratios = [contact_time_for(kt * f, 0.5, 0.9, kstar=1e5).ratio for f in (1.05, 1.2, 1.5)]
    assert ratios == sorted(ratios) and ratios[0] > 0


def test_colder_than_kt_has_no_contact_time() -> None:
    kt = simple_shear(0.5, 0.9, "kt").T_star
    fit = contact_time_for(0.9 * kt, 0.5, 0.9, kstar=1e5)
    assert math.isnan(fit.ratio) and "below KT" in fit.reason


def test_beyond_the_peak_is_flagged_unstable() -> None:
    # exponential K: s^2 K(s) peaks at tau_c = 1, i.e. K = exp(-2): T*_KT/T* = e^-2 marks the edge
    kt = simple_shear(0.5, 0.9, "kt").T_star
    assert contact_time_for(kt * math.exp(2.0) * 0.99, 0.5, 0.9).stable
    assert not contact_time_for(kt * math.exp(2.0) * 1.01, 0.5, 0.9).stable
