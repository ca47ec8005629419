"""The closures against independent answers: Enskog's elastic limit, Boltzmann's dilute limit, finite
differences, the published numbers of docs/model.md (the paper's Table I errors, section 2.3, and K forms, 3.2)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from pydriver.theory import closures
from pydriver.theory.closures import Granular, c_star, dg0_dphi, dimensionless, g0, k_of_tau
from pydriver.theory.validation import NearPackingWarning, ParameterError


@pytest.mark.parametrize("form", ["torquato", "carnahan-starling"])
@pytest.mark.parametrize("phi", [0.01, 0.2, 0.45, 0.5, 0.58, 0.615])
def test_dg0_matches_finite_difference(form: str, phi: float) -> None:
    h = 1e-6
    fd = (g0(phi + h, form) - g0(phi - h, form)) / (2 * h)
    assert dg0_dphi(phi, form) == pytest.approx(fd, rel=1e-7)


def test_g0_torquato_continuous_and_diverges_at_packing() -> None:
    below, above = g0(0.49 - 1e-12), g0(0.49 + 1e-12)
    assert above == pytest.approx(below, rel=1e-9)
    with pytest.warns(NearPackingWarning):
        near = g0(0.635)
    assert np.isfinite(near) and near > 300
    assert g0(0.3, "carnahan-starling") == pytest.approx((1 - 0.15) / 0.7**3, rel=1e-14)


@pytest.mark.parametrize("bad", [0.0, -0.1, 0.636, 0.7, float("nan")])
def test_g0_refuses_phi_outside_range(bad: float) -> None:
    with pytest.raises(ParameterError, match=r"phi = .* allowed \(0, 0.636\)"):
        g0(bad)


@pytest.mark.parametrize("phi", [0.05, 0.2, 0.4, 0.55])
def test_elastic_limit_is_enskog_first_sonine(phi: float) -> None:
    """e = 1: Garzo-Dufty reduce to Enskog's dense-gas theory (Chapman & Cowling, first Sonine order)."""
    chi = float(g0(phi))
    c = dimensionless(phi, 1.0)
    assert c.p_star == pytest.approx(1 + 4 * phi * chi, rel=1e-14)
    eta_enskog = 1 / chi + 3.2 * phi + 16 * (4 / 25) * (1 + 12 / math.pi) * phi**2 * chi
    kappa_enskog = 1 / chi + 4.8 * phi + 16 * (9 / 25) * (1 + 32 / (9 * math.pi)) * phi**2 * chi
    assert c.eta_star == pytest.approx(eta_enskog, rel=1e-12)
    assert c.kappa_star == pytest.approx(kappa_enskog, rel=1e-12)
    assert c.gamma_star == pytest.approx(16 * phi**2 * chi * 16 / (5 * math.pi), rel=1e-12)  # Enskog bulk
    assert c.mu_star == pytest.approx(0.0, abs=1e-14)  # no grad-n heat flux without dissipation
    assert c.zeta_star == 0.0


@pytest.mark.parametrize("e", [0.7, 0.8, 0.9, 0.95])
def test_dilute_limit_is_boltzmann(e: float) -> None:
    """phi -> 0: the Boltzmann (Brey-Dufty-Santos) values, which carry the same c* corrections."""
    c = dimensionless(1e-9, e)
    cs = float(c_star(e))
    zeta = (5 / 12) * (1 - e**2) * (1 + 3 * cs / 32)
    nu_eta = (1 + e) * (3 - e) / 4 * (1 - cs / 64)
    assert c.eta_star == pytest.approx(1 / (nu_eta - zeta / 2), rel=1e-7)
    nu_k = (1 + e) / 3 * (1 + 33 / 16 * (1 - e) + (19 - 3 * e) * cs / 1024)
    assert c.kappa_star == pytest.approx((2 / 3) * (1 + cs) / (nu_k - 2 * zeta), rel=1e-7)


def test_table_one_correction_of_mu_star() -> None:
    """docs/model.md section 2.3: at e = 0.8, phi = 0.5 the corrected (MFIX) form gives mu* = 20.3."""
    assert float(dimensionless(0.5, 0.8, mu_form="mfix").mu_star) == pytest.approx(20.3, abs=0.05)


def _kappa_eff(phi: np.ndarray, e: float, mu_form: str) -> np.ndarray:
    """Effective conductivity of plane shear at uniform pressure, in units of kappa0 (docs/model.md section 2.4)."""
    c = dimensionless(phi, e, mu_form=mu_form)
    h = 1e-7
    dp = (phi + h) * dimensionless(phi + h, e).p_star - (phi - h) * dimensionless(phi - h, e).p_star
    dp_star_dphi = (dp / (2 * h) - c.p_star) / phi  # d(phi p*)/dphi = p* + phi dp*/dphi
    return c.kappa_star - c.mu_star * c.p_star / (c.p_star + phi * dp_star_dphi)


@pytest.mark.parametrize("e, phi_negative", [(0.9, 0.613), (0.95, 0.622)])
def test_mfix_mu_form_makes_plane_shear_ill_posed_near_packing(e: float, phi_negative: float) -> None:
    with pytest.warns(NearPackingWarning):
        phi = np.linspace(0.55, 0.63, 801)
        mfix = _kappa_eff(phi, e, "mfix")
        gd99 = _kappa_eff(phi, e, "gd99")
    first_negative = phi[np.argmax(mfix < 0)]
    assert first_negative == pytest.approx(phi_negative, abs=0.002)
    assert np.all(gd99 > 0)


def test_k_forms_agree_with_x_sqrt_pi_tau() -> None:
    """docs/model.md section 3.2 (the paper's Fig. 2): 0.978/0.980 at tau_c = 0.01, 0.639/0.670 at 0.2."""
    assert float(k_of_tau(0.01, "luding")) == pytest.approx(0.978, abs=6e-4)
    assert float(k_of_tau(0.01)) == pytest.approx(0.980, abs=6e-4)
    assert float(k_of_tau(0.2, "luding")) == pytest.approx(0.639, abs=6e-4)
    assert float(k_of_tau(0.2)) == pytest.approx(0.670, abs=6e-4)
    assert float(k_of_tau(0.01, "luding-printed")) == pytest.approx(0.80, abs=6e-3)
    tau = np.linspace(0, 0.3, 31)
    assert np.max(np.abs(k_of_tau(tau, "luding") - k_of_tau(tau))) < 0.04


def test_contact_correction_uses_eq9_rate() -> None:
    phi, T, d, t_c = 0.4, 0.02, 0.008, 3e-5
    rate = 12 / d * phi * float(g0(phi)) * math.sqrt(T / math.pi)
    assert float(closures.contact_correction(phi, T, d, t_c)) == pytest.approx(math.exp(-2 * t_c * rate), rel=1e-14)
    assert float(closures.contact_correction(phi, T, d, 0.0)) == 1.0


def test_dissipation_units_and_form() -> None:
    """Gamma in W/m^3 for the paper's glass beads, typed from docs/model.md section 2.2 independently."""
    mat = Granular(d=0.008, rho=2700.0, e=0.9)
    phi, T = 0.3, 0.01
    cs = float(c_star(0.9))
    expected = 12 / math.sqrt(math.pi) * 2700 * phi**2 * float(g0(phi)) * 0.19 * (1 + 3 * cs / 32) * T**1.5 / 0.008
    assert float(closures.dissipation(phi, T, mat)) == pytest.approx(expected, rel=1e-13)
    tr = closures.transport(phi, T, mat)
    m = 2700 * math.pi * 0.008**3 / 6
    assert float(tr.shear_viscosity) == pytest.approx(
        5 * m / (16 * 0.008**2) * math.sqrt(T / math.pi) * float(dimensionless(phi, 0.9).eta_star), rel=1e-13
    )
    assert float(tr.pressure) == pytest.approx(2700 * phi * T * (1 + 2 * 1.9 * phi * float(g0(phi))), rel=1e-13)


@pytest.mark.plumbing
def test_vectorised_equals_scalar() -> None:
    mat = Granular(e=0.85)
    phis = np.array([0.05, 0.3, 0.52])
    Ts = np.array([1e-4, 3e-3, 0.2])
    vec = closures.transport(phis, Ts, mat)
    for i, (p, T) in enumerate(zip(phis, Ts)):
        one = closures.transport(float(p), float(T), mat)
        for field in (
            "pressure",
            "shear_viscosity",
            "bulk_viscosity",
            "conductivity",
            "phi_conductivity",
            "dissipation_kt",
        ):
            assert getattr(vec, field)[i] == pytest.approx(float(getattr(one, field)), rel=1e-15)
    assert closures.dissipation(phis, Ts, mat, t_c=1e-4) == pytest.approx(
        [float(closures.dissipation(float(p), float(T), mat, t_c=1e-4)) for p, T in zip(phis, Ts)], rel=1e-15
    )


def test_ekt_reduces_to_kt_without_c_star_when_length_is_d() -> None:
    """Dilute: L = d, so EKT's Gamma is KT's without the (1 + 3c*/32) factor."""
    mat = Granular(e=0.9)
    phi, T = 0.02, 0.01
    assert float(closures.ekt_length(phi, 0.9)) == 1.0
    kt_no_c = float(closures.dissipation(phi, T, mat)) / (1 + 3 * float(c_star(0.9)) / 32)
    assert float(closures.ekt_dissipation(phi, T, mat)) == pytest.approx(kt_no_c, rel=1e-13)
    # dense: a correlation length longer than d; SedFoam's form typed from its source
    expected = 0.5 * (30 * 0.1 * 0.58**2 * float(g0(0.58)) / (1 + math.pi / 12)) ** (1 / 3)
    assert float(closures.ekt_length(0.58, 0.9)) == pytest.approx(expected, rel=1e-14) and expected > 1.1
    assert float(closures.ekt_length(0.62, 0.7, form="f3-f2")) > 1.0


def test_lsd_contact_time_single_source() -> None:
    """t_DEM for the paper's beads from eq. 16 typed independently."""
    mat = Granular(d=0.008, rho=2700.0, e=0.9)
    k_n = 1e4
    m_eff = mat.mass / 2
    expected = math.pi / math.sqrt(
        2 * k_n / mat.mass - (-2 * math.log(0.9) / math.sqrt((math.pi**2 + math.log(0.9) ** 2) * m_eff / k_n)) ** 2 / 4
    )
    assert float(closures.lsd_contact_time(k_n, 0.9, mat)) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"d": -1.0}, "d"),
        ({"rho": 0.0}, "rho"),
        ({"e": 1.2}, "e"),
        ({"g0_form": "foo"}, "g0_form"),
        ({"mu_form": "x"}, "mu_form"),
    ],
)
def test_granular_refuses_bad_parameters(kwargs: dict, name: str) -> None:
    with pytest.raises(ParameterError, match=rf"^{name} = "):
        Granular(**kwargs)


def _by_hand(phi: float, e: float) -> dict[str, float]:
    """g0 (Torquato), c*, gamma* and eta* typed from docs/model.md sections 1-2 with plain floats."""
    if phi < 0.49:
        chi = (2 - phi) / (2 * (1 - phi) ** 3)
    else:
        chi = (2 - 0.49) / (2 * (1 - 0.49) ** 3) * (0.636 - 0.49) / (0.636 - phi)
    cs = 32 * (1 - e) * (1 - 2 * e * e) / (81 - 17 * e + 30 * e * e * (1 - e))
    zeta0 = 5 / 12 * chi * (1 - e * e) * (1 + 3 * cs / 32)
    nu_eta = chi * (1 - (1 - e) ** 2 / 4) * (1 - cs / 64)
    gamma = 128 / (5 * math.pi) * phi * phi * chi * (1 + e) * (1 - cs / 32)
    eta_k = (1 - 2 / 5 * (1 + e) * (1 - 3 * e) * phi * chi) / (nu_eta - zeta0 / 2)
    eta = eta_k * (1 + 4 / 5 * phi * chi * (1 + e)) + 3 / 5 * gamma
    return {"chi": chi, "c_star": cs, "gamma_star": gamma, "eta_star": eta}


def test_gamma_star_interior_value() -> None:
    """An interior (e, phi), where gamma* = (128/(5 pi)) phi^2 chi (1+e)(1 - c*/32) does not vanish and c* != 0:
    at e = 0.8, c* = -1.792/71.24 = -0.02515..., so a sign slip in (1 - c*/32) moves gamma* by 1.6e-3."""
    hand = _by_hand(0.4, 0.8)
    assert hand["c_star"] == pytest.approx(32 * 0.2 * (1 - 1.28) / (81 - 13.6 + 30 * 0.64 * 0.2), rel=1e-15)
    c = dimensionless(0.4, 0.8)
    assert float(c.gamma_star) == pytest.approx(hand["gamma_star"], rel=1e-12)
    assert float(c.eta_star) == pytest.approx(hand["eta_star"], rel=1e-12)


@pytest.mark.parametrize("phi, e", [(0.62, 0.7), (0.6, 0.5)])
def test_ekt_f3_f2_length_worked_by_hand(phi: float, e: float) -> None:
    """docs/model.md (EKT length, form f3-f2): L/d = max(1, (f3/f2)^(1/3) (L*/d)^(2/3)), L*/d = (1/4)(phi g0)^(1/3),
    f3 = (12/sqrt(pi))(1-e^2) phi^2 g0, f2 = (5 sqrt(pi)/96) eta*; at points where L > d (the max does not act)."""
    hand = _by_hand(phi, e)
    chi = hand["chi"]
    f3 = 12 / math.sqrt(math.pi) * (1 - e * e) * phi * phi * chi
    f2 = 5 * math.sqrt(math.pi) / 96 * hand["eta_star"]
    l_star = (phi * chi) ** (1 / 3) / 4
    expected = (f3 / f2) ** (1 / 3) * l_star ** (2 / 3)
    assert expected > 1.05  # the max(1, ...) does not hide the formula here
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NearPackingWarning)
        got = float(closures.ekt_length(phi, e, form="f3-f2"))
    assert got == pytest.approx(expected, rel=1e-12)
