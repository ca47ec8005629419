"""Homogeneous simple shear and cooling against independent answers: docs/model.md section 9's numbers,
a direct scan of the energy balance, a dimensional root solve, Haff's law and MKT cooling's exact integral."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import expi

from pydriver.theory import closures
from pydriver.theory.closures import Granular
from pydriver.theory.homogeneous import _mkt_root_bracketed, cooling, haff_temperature, minimum_kstar, simple_shear
from pydriver.theory.validation import ParameterError


@pytest.mark.parametrize(
    "phi, e, kt, mkt", [(0.30, 0.9, 1.236, 1.311), (0.49, 0.9, 0.902, 1.104), (0.49, 0.95, 1.831, 2.477)]
)
def test_simple_shear_reference_values(phi: float, e: float, kt: float, mkt: float) -> None:
    """docs/model.md section 9, from an independent prototype (KT, and MKT at k* = 1e5)."""
    assert simple_shear(phi, e, "kt").T_star == pytest.approx(kt, abs=6e-4)
    assert simple_shear(phi, e, "mkt", kstar=1e5).T_star == pytest.approx(mkt, abs=6e-4)


def test_no_steady_state_at_dense_soft_point() -> None:
    state = simple_shear(0.60, 0.9, "mkt", kstar=1e5)
    assert not state.steady and state.T_star is None and "runaway" in state.reason


@pytest.mark.parametrize("e, kmin", [(0.7, 1.2e4), (0.9, 3.8e4), (0.99, 3.9e5)])
def test_runaway_threshold_matches_model_reference(e: float, kmin: float) -> None:
    assert minimum_kstar(0.57, e) == pytest.approx(kmin, rel=0.02)


def _scan_steady(phi: float, e: float, tau: float) -> tuple[bool, float | None]:
    """Brute force: heating - dissipation on a fine log grid of T*, first sign change from + to -."""
    mat = Granular(d=1.0, rho=1.0, e=e)
    T = np.logspace(-4, 6, 200001)
    heat = closures.transport(phi, T, mat).shear_viscosity
    loss = closures.dissipation(phi, T, mat, t_c=tau)
    net = heat - loss
    crossing = np.nonzero((net[:-1] > 0) & (net[1:] <= 0))[0]
    if crossing.size == 0:
        return False, None
    i = crossing[0]
    return True, float(T[i] - net[i] * (T[i + 1] - T[i]) / (net[i + 1] - net[i]))


@pytest.mark.parametrize("factor", [0.98, 1.02])
@pytest.mark.parametrize("phi, e", [(0.57, 0.9), (0.45, 0.99), (0.6, 0.7)])
def test_runaway_threshold_against_direct_scan(phi: float, e: float, factor: float) -> None:
    kmin = minimum_kstar(phi, e)
    kstar = kmin * factor
    state = simple_shear(phi, e, "mkt", kstar=kstar)
    steady, t_scan = _scan_steady(phi, e, float(closures.tau_from_kstar(kstar, e)))
    assert state.steady == steady == (factor > 1)
    if steady:
        assert state.T_star == pytest.approx(t_scan, rel=2e-4)


@pytest.mark.parametrize("phi, e, kstar", [(0.2, 0.8, 1e4), (0.5, 0.95, 3e5), (0.58, 0.9, 1e6)])
def test_lambert_w_root_equals_bracketed_root(phi: float, e: float, kstar: float) -> None:
    state = simple_shear(phi, e, "mkt", kstar=kstar)
    mat = Granular(d=1.0, rho=1.0, e=e)
    s = _mkt_root_bracketed(phi, state.tau, math.sqrt(state.T_star_kt), mat, "exponential")
    assert s**2 == pytest.approx(state.T_star, rel=1e-12)


def test_luding_form_root_balances_energy() -> None:
    state = simple_shear(0.5, 0.9, "mkt", kstar=1e5, k_form="luding")
    mat = Granular(d=1.0, rho=1.0, e=0.9)
    heat = float(closures.transport(0.5, state.T_star, mat).shear_viscosity)
    loss = float(closures.dissipation(0.5, state.T_star, mat, t_c=state.tau, k_form="luding"))
    assert heat == pytest.approx(loss, rel=1e-11)
    assert state.T_star > simple_shear(0.5, 0.9, "kt").T_star


@pytest.mark.parametrize("model", ["kt", "mkt", "ekt"])
def test_dimensional_balance_gives_the_scaled_answer(model: str) -> None:
    """Solve eta gammadot^2 = Gamma in SI units for glass beads and scale: must equal T*."""
    mat = Granular(d=0.008, rho=2700.0, e=0.9)
    phi, gammadot, k_n = 0.45, 5.0, 2e3
    t_c = float(closures.lsd_contact_time(k_n, 0.9, mat)) if model == "mkt" else 0.0
    kstar = k_n / (mat.rho * mat.d**3 * gammadot**2)

    def net(T: float) -> float:
        heat = float(closures.transport(phi, T, mat).shear_viscosity) * gammadot**2
        loss = (
            float(closures.ekt_dissipation(phi, T, mat))
            if model == "ekt"
            else float(closures.dissipation(phi, T, mat, t_c=t_c))
        )
        return heat - loss

    T = brentq(net, 1e-8, 1e-3 * (gammadot * mat.d) ** 2 * 1e4, xtol=1e-16, rtol=1e-14)
    state = simple_shear(phi, 0.9, model, kstar=kstar if model == "mkt" else None)
    assert T / (gammadot * mat.d) ** 2 == pytest.approx(state.T_star, rel=1e-10)
    p = float(closures.transport(phi, T, mat).pressure)
    assert p / (mat.rho * mat.d**2 * gammadot**2) == pytest.approx(state.p_star, rel=1e-10)


@pytest.mark.parametrize("e, phi2T", [(0.7, 3.069e-2), (0.8, 4.140e-2), (0.9, 7.492e-2), (0.95, 0.1428)])
def test_dilute_shear_navier_stokes_limit(e: float, phi2T: float) -> None:
    """docs/model.md section 9: phi^2 T* -> 8.522e-3/a*^2 with a*^2 = (3/2) zeta* (beta - zeta*/2) at NS order.
    Garzo-Dufty carry small c* corrections on top, below 1 % for these e."""
    phi = 1e-6
    assert phi**2 * simple_shear(phi, e).T_star == pytest.approx(phi2T, rel=0.01)


def test_elastic_limit_has_no_steady_state() -> None:
    assert not simple_shear(0.3, 1.0).steady
    assert "e = 1" in simple_shear(0.3, 1.0, "mkt", kstar=1e5).reason
    near = [simple_shear(0.3, e).T_star for e in (0.99, 0.999, 0.9999)]
    assert near[1] / near[0] == pytest.approx(10, rel=0.05)  # T* ~ 1/(1-e^2) as e -> 1


@pytest.mark.plumbing
def test_stress_ratio_and_scaled_stresses() -> None:
    s = simple_shear(0.4, 0.8)
    assert s.mu == pytest.approx(s.tau_star / s.p_star, rel=1e-15)
    eta_star = float(closures.dimensionless(0.4, 0.8).eta_star)
    assert s.tau_star == pytest.approx(5 * math.sqrt(math.pi) / 96 * eta_star * math.sqrt(s.T_star), rel=1e-13)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"phi": 0.7, "e": 0.9}, "phi"),
        ({"phi": 0.3, "e": 0.0}, "e"),
        ({"phi": 0.3, "e": 0.9, "model": "mkt"}, "kstar"),
        ({"phi": 0.3, "e": 0.9, "model": "xx"}, "model"),
        ({"phi": 0.3, "e": 0.9, "model": "mkt", "kstar": -5}, "kstar"),
    ],
)
def test_simple_shear_refuses_bad_input(kwargs: dict, name: str) -> None:
    with pytest.raises(ParameterError, match=rf"^{name} = "):
        simple_shear(**kwargs)


@pytest.mark.parametrize("e, ratio", [(0.7, 3.085e-3), (0.9, 1.868e-2), (0.99, 0.3616)])
def test_haff_reference_numbers(e: float, ratio: float) -> None:
    mat = Granular(e=e)
    t_e0 = 1 / float(closures.collision_rate(0.1, 1e-3, mat.d))
    assert float(haff_temperature(100 * t_e0, 0.1, mat, 1e-3)) / 1e-3 == pytest.approx(ratio, rel=1e-3)


@pytest.mark.parametrize("e", [0.7, 0.95])
def test_kt_cooling_ode_follows_haff(e: float) -> None:
    mat = Granular(e=e)
    phi, T0 = 0.25, 2e-3
    t_e0 = 1 / float(closures.collision_rate(phi, T0, mat.d))
    hist = cooling(phi, mat, T0, 100 * t_e0)
    assert hist.t_E0 == pytest.approx(t_e0, rel=1e-14)
    assert hist.T == pytest.approx(haff_temperature(hist.t, phi, mat, T0), rel=1e-8)


def test_mkt_cooling_satisfies_exact_integral() -> None:
    """dT/dt = -a T^1.5 exp(-b sqrt T): with s = sqrt T, -exp(bs)/s + b Ei(bs) = const - (a/2) t."""
    mat = Granular(e=0.8)
    phi, T0, t_c = 0.5, 0.05, 2e-4
    hist = cooling(phi, mat, T0, 0.05, model="mkt", t_c=t_c)
    a = 2 * float(closures.dissipation(phi, 1.0, mat)) / (3 * mat.rho * phi)
    b = 2 * t_c * float(closures.collision_rate(phi, 1.0, mat.d))
    s = np.sqrt(hist.T)
    invariant = -np.exp(b * s) / s + b * expi(b * s) + 0.5 * a * hist.t
    assert invariant == pytest.approx(invariant[0], rel=1e-8)
    kt = cooling(phi, mat, T0, 0.05)
    assert np.all(hist.T[1:] > kt.T[1:])  # K < 1 dissipates less
