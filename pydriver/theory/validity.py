"""The MKT validity map: the contact time t_c that would make MKT's simple-shear T* equal a measured one.

A diagnostic beside the paper's model (t_c = t_DEM), never a substitute for it. In steady simple shear
MKT balances eta gammadot^2 = Gamma_KT K(tau_c), and both sides scale as T* times a function of phi, so a
measured T* fixes K = T*_KT / T*: then tau_c (= t_c / t_E) follows from K, and t_c from t_E at that T*.
K <= 1 needs T* >= T*_KT: a DEM colder than KT has no t_c >= 0 (MKT only ever heats).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.optimize import brentq

from pydriver.theory import closures
from pydriver.theory.closures import G0Form, KForm, MuForm
from pydriver.theory.homogeneous import _log_tau_peak, simple_shear


@dataclass(frozen=True)
class ContactTimeFit:
    """tc_gammadot = gammadot t_c reproducing T*; ratio = t_c / t_DEM; nan where none exists (reason says)."""

    T_star: float
    T_star_kt: float
    tc_gammadot: float
    ratio: float
    stable: bool  # the state lies on MKT's stable (lower) branch: tau_c below the runaway peak
    reason: str


def _tau_c_for_k(k: float, k_form: KForm) -> float:
    """tau_c with K(tau_c) = k, on the branch below the peak of s^2 K(s) (K decreases there)."""
    if k_form == "exponential":
        return -0.5 * math.log(k)
    hi = 1.0
    while float(closures.k_of_tau(hi, k_form)) > k and hi < 1e6:
        hi *= 2.0
    return float(brentq(lambda t: float(closures.k_of_tau(t, k_form)) - k, 0.0, hi, xtol=1e-14))


def contact_time_for(
    T_star: float,
    phi: float,
    e: float,
    kstar: float | None = None,
    g0_form: G0Form = "torquato",
    mu_form: MuForm = "gd99",
    k_form: KForm = "exponential",
) -> ContactTimeFit:
    """The gammadot t_c for which MKT's steady T* equals T_star (and t_c / t_DEM when kstar is given)."""
    kt = simple_shear(phi, e, "kt", g0_form=g0_form, mu_form=mu_form)
    if kt.T_star is None:  # e = 1: KT itself has no steady state
        return ContactTimeFit(T_star, math.nan, math.nan, math.nan, False, f"KT has no steady state: {kt.reason}")
    t_kt = float(kt.T_star)
    if not (math.isfinite(T_star) and T_star > 0):
        return ContactTimeFit(T_star, t_kt, math.nan, math.nan, False, "no measured T*")
    if T_star < t_kt:
        return ContactTimeFit(
            T_star,
            t_kt,
            math.nan,
            math.nan,
            False,
            f"T* = {T_star:.4g} is below KT's {t_kt:.4g}: no t_c >= 0 (K <= 1 only heats)",
        )
    tau_c = _tau_c_for_k(t_kt / T_star, k_form)
    rate = float(closures.collision_rate(phi, T_star, 1.0, g0_form))  # t_E^-1 / gammadot at d = gammadot = 1
    tc_gd = tau_c / rate
    stable = tau_c <= math.exp(_log_tau_peak(k_form))
    ratio = tc_gd / float(closures.tau_from_kstar(kstar, e)) if kstar is not None else math.nan
    return ContactTimeFit(
        T_star, t_kt, tc_gd, ratio, stable, "" if stable else "on MKT's unstable upper branch (beyond the runaway peak)"
    )
