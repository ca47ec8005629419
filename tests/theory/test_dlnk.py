"""d ln K/d ln tau_c, the derivative behind the MKT runaway limit, against finite differences of the Python K.

pydriver.theory.homogeneous types the derivative of each K form by hand (_dlnK_dlntau); the runaway limit is
where it reaches -2 (the peak of s^2 K(s), s = sqrt(T*)). Both are checked here against K itself
(pydriver.theory.closures.k_of_tau, contact_correction): a central difference and a direct maximisation.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pydriver.theory import closures
from pydriver.theory.homogeneous import _dlnK_dlntau, _log_tau_peak, _runaway_limit

K_FORMS = ("exponential", "luding", "luding-printed")
TAUS = np.logspace(-4, 1.2, 27)


FD_STEP = 1e-5
# the difference's rounding floor: ln K near K = 1 is known to ~eps absolutely, so the quotient to ~eps/h
# (1.1e-11), which is most of a small derivative at tau_c ~ 1e-4 (there d ln K/d ln tau_c ~ 3.6e-4)
FD_ROUNDING = 2.0 * np.finfo(float).eps / FD_STEP


def _fd_dlnK_dlntau(tau: float, form: str, h: float = FD_STEP) -> float:
    """Central difference of ln K in ln tau_c (truncation ~h^2 relative, rounding ~eps/h absolute)."""
    up = math.log(float(closures.k_of_tau(tau * math.exp(h), form)))
    down = math.log(float(closures.k_of_tau(tau * math.exp(-h), form)))
    return (up - down) / (2.0 * h)


@pytest.mark.parametrize("form", K_FORMS)
def test_dlnK_dlntau_against_finite_difference(form: str) -> None:
    for tau in TAUS:
        want = _fd_dlnK_dlntau(float(tau), form)
        assert _dlnK_dlntau(float(tau), form) == pytest.approx(want, rel=1e-8, abs=FD_ROUNDING), (form, tau)


@pytest.mark.parametrize("form", K_FORMS)
def test_dlnK_dT_of_the_field_against_finite_difference(form: str) -> None:
    """At fixed phi, tau_c = t_c/t_E grows as sqrt(T): d ln K/dT = (d ln K/d ln tau_c)/(2T), the quantity the
    solver's runaway test uses (1/T + d ln K/dT <= 0), against a difference of ln K(phi, T) in T."""
    d, t_c = 0.008, 3.3e-4
    for phi in (0.1, 0.45, 0.49, 0.57, 0.62):
        for T in (1e-6, 1e-4, 1e-2):
            tau = t_c * float(closures.collision_rate(phi, T, d))
            h = 1e-5 * T

            def lnK(t: float, phi: float = phi) -> float:
                return math.log(float(closures.contact_correction(phi, t, d, t_c, "torquato", form)))

            fd = (lnK(T + h) - lnK(T - h)) / (2.0 * h)
            assert _dlnK_dlntau(tau, form) / (2.0 * T) == pytest.approx(fd, rel=1e-7, abs=1e-9 / T), (phi, T)


@pytest.mark.parametrize("form", K_FORMS)
def test_runaway_limit_is_the_peak_of_tau2_K(form: str) -> None:
    """The steady branch ends at the maximum of tau_c^2 K(tau_c) (heating/dissipation at fixed phi):
    the root of d ln K/d ln tau_c = -2 against a brute-force maximisation on a fine grid."""
    tau = np.logspace(-3, 2, 400001)
    f = tau**2 * closures.k_of_tau(tau, form)
    i = int(np.argmax(f))
    assert 0 < i < tau.size - 1
    assert math.exp(_log_tau_peak(form)) == pytest.approx(tau[i], rel=1e-4)
    # the limit is tau_peak sqrt(K(tau_peak)) = sqrt(max tau^2 K)
    assert _runaway_limit(form) == pytest.approx(math.sqrt(f[i]), rel=1e-8)
