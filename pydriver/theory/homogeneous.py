"""Homogeneous scenes from the closures alone: steady simple shear (paper Sec. IV.A) and homogeneous cooling.

Simple shear balances viscous heating eta gammadot^2 against dissipation. Both come from pydriver.theory.closures
evaluated in units d = rho = gammadot = 1, where eta = A sqrt(T) and Gamma_KT = B T^1.5, so that
T*_KT = A/B with no formula typed twice. MKT multiplies Gamma by K(T) and may have no steady state
(thermal runaway, docs/model.md section 5.1); that is reported, never returned as NaN or a wrong root.
"""

from __future__ import annotations

import math
import sys
from dataclasses import asdict, dataclass
from typing import Any, Literal

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq
from scipy.special import lambertw

from pydriver.theory import closures
from pydriver.theory.closures import G0Form, Granular, KForm, MuForm
from pydriver.theory.validation import PHI_MAX, ParameterError, check_phi, check_range, check_restitution

Model = Literal["kt", "mkt", "ekt"]
MODELS: tuple[str, ...] = ("kt", "mkt", "ekt")
SQRT_PI = math.sqrt(math.pi)


@dataclass(frozen=True)
class SimpleShearState:
    """Steady homogeneous simple shear, scaled by rho, d and gammadot (Campbell's scaling)."""

    model: str
    phi: float
    e: float
    tau: float  # gammadot * t_c (0 for KT and EKT)
    steady: bool
    T_star: float | None  # T / (gammadot d)^2
    p_star: float | None  # p / (rho d^2 gammadot^2)
    tau_star: float | None  # shear stress / (rho d^2 gammadot^2)
    mu: float | None  # tau_star / p_star
    K: float | None  # K at the steady state (1 for KT and EKT)
    T_star_kt: float  # the classical-KT value at the same (phi, e), for reference
    reason: str | None = None

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def _model_check(model: str) -> None:
    if model not in MODELS:
        raise ParameterError("model", model, "one of " + ", ".join(MODELS))


def _unit_material(e: float, g0_form: G0Form, mu_form: MuForm) -> Granular:
    return Granular(d=1.0, rho=1.0, e=e, g0_form=g0_form, mu_form=mu_form)


def _dlnK_dlntau(tau_c: float, k_form: KForm) -> float:
    """d ln K / d ln tau_c: monotone decreasing for every K form, so s^2 K(s) is unimodal."""
    if k_form == "exponential":
        return -2.0 * tau_c
    x = SQRT_PI * tau_c if k_form == "luding" else math.sqrt(math.pi * tau_c)
    dpsi = -1.268 + 2 * 0.01682 * x - 3 * 0.000578 * x**2
    return x * dpsi if k_form == "luding" else 0.5 * x * dpsi


def simple_shear(
    phi: float,
    e: float,
    model: Model = "kt",
    tau: float | None = None,
    kstar: float | None = None,
    g0_form: G0Form = "torquato",
    mu_form: MuForm = "gd99",
    k_form: KForm = "exponential",
) -> SimpleShearState:
    """Steady state of homogeneous simple shear for KT, MKT (needs tau = gammadot t_c or kstar) or EKT."""
    _model_check(model)
    phi = float(check_phi(phi))
    e = float(check_restitution(e))
    if model == "mkt":
        if tau is not None and kstar is not None:
            raise ParameterError("kstar", kstar, "not together with tc_gammadot: give one of them")
        if tau is None:
            if kstar is None:
                raise ParameterError("kstar", None, "a positive number (or give tc_gammadot) for model mkt")
            with np.errstate(over="ignore", divide="ignore"):
                tau = float(closures.tau_from_kstar(kstar, e))
            if not math.isfinite(tau):  # a vanishing k*: t_c beyond a double, named by what was given
                raise ParameterError(
                    "kstar", kstar, f"(0, inf) with a finite gammadot t_c (got {tau}): a stiffer kstar"
                )
        tau = float(check_range("tc_gammadot", tau, 0.0, math.inf))
    else:
        tau = 0.0
    mat = _unit_material(e, g0_form, mu_form)
    with np.errstate(over="ignore", divide="ignore"):  # extreme dilution: refused below, not warned about
        unit = closures.transport(phi, 1.0, mat)
    heating = float(unit.shear_viscosity)  # eta gammadot^2 = heating * sqrt(T*)
    if e == 1.0:
        return SimpleShearState(
            model,
            phi,
            e,
            tau,
            False,
            None,
            None,
            None,
            None,
            None,
            math.inf,
            "no steady state: elastic particles (e = 1) do not dissipate, so simple shear heats without bound",
        )
    dissipation = float(unit.dissipation_kt)
    t_kt = heating / dissipation if dissipation > 0.0 else math.inf
    if not math.isfinite(t_kt):
        _refuse_overflow(phi, e, mat)
    K = 1.0
    if model == "ekt":
        T_star = heating / float(closures.ekt_dissipation(phi, 1.0, mat))
    elif model == "kt" or tau == 0.0:
        T_star = t_kt
    elif tau < 1.0 and float(closures.contact_correction(phi, t_kt, 1.0, tau, g0_form, k_form)) == 1.0:
        T_star = t_kt  # a contact so short that K = 1 in double precision (tau = 1e-323): KT's answer exactly
    else:
        root = _mkt_root(phi, tau, math.sqrt(t_kt), mat, k_form)
        if root is None:
            tau_c_kt = tau * float(closures.collision_rate(phi, t_kt, 1.0, g0_form))
            return SimpleShearState(
                model,
                phi,
                e,
                tau,
                False,
                None,
                None,
                None,
                None,
                None,
                t_kt,
                f"no steady state: thermal runaway (MKT dissipation ~ T^1.5 K(T) cannot balance heating "
                f"~ T^0.5; tau_c at the KT temperature = {tau_c_kt:.4g} exceeds the limit "
                f"{_runaway_limit(k_form):.4g}; stiffen the particles: raise kstar)",
            )
        T_star = root**2
        K = float(closures.contact_correction(phi, T_star, 1.0, tau, g0_form, k_form))
    c = mat.coefficients(phi)
    p_star = phi * float(c.p_star) * T_star
    tau_star = heating * math.sqrt(T_star)
    if not all(math.isfinite(v) for v in (T_star, p_star, tau_star)):
        _refuse_overflow(phi, e, mat)
    return SimpleShearState(model, phi, e, tau, True, T_star, p_star, tau_star, tau_star / p_star, K, t_kt)


def _refuse_overflow(phi: float, e: float, mat: Granular) -> None:
    """Dilute enough that T* ~ 1/phi^2 is beyond the largest double: refuse, naming the smallest phi that works."""
    ref = 1e-6  # dilute: T* phi^2 is constant here to many digits
    unit = closures.transport(ref, 1.0, mat)
    c = float(unit.shear_viscosity) / float(unit.dissipation_kt) * ref**2
    phi_min = math.sqrt(c / sys.float_info.max) * 1.01
    raise ParameterError(
        "phi", phi, f"[{phi_min:.2g}, {PHI_MAX}) for e = {e:g}: more dilute, T* ~ {c:.3g}/phi^2 overflows a double"
    )


def _log_tau_peak(k_form: KForm) -> float:
    """ln tau_c where s^2 K(s) peaks (d ln K / d ln tau_c = -2): the edge of the stable branch."""
    return float(brentq(lambda lt: _dlnK_dlntau(math.exp(lt), k_form) + 2.0, -20.0, 10.0, xtol=1e-14))


def _runaway_limit(k_form: KForm) -> float:
    """tau_c at the peak of s^2 K(s): a steady state needs tau_c(T_KT) below s^2 K at the peak."""
    tau_peak = math.exp(_log_tau_peak(k_form))
    limit: float = tau_peak * float(closures.k_of_tau(tau_peak, k_form)) ** 0.5
    return limit


def _mkt_root(phi: float, tau: float, s_kt: float, mat: Granular, k_form: KForm) -> float | None:
    """Lower (stable) root s = sqrt(T*) of s^2 K(s) = s_KT^2, or None if the peak lies below s_KT^2."""
    rate_per_s = tau * float(closures.collision_rate(phi, 1.0, 1.0, mat.g0_form))  # tau_c = rate_per_s * s
    if k_form == "exponential":  # closed form, docs/model.md section 5.1: s = -(2/b) W0(-(b/2) s_KT)
        z = rate_per_s * s_kt  # = (b/2) s_KT
        if z > math.exp(-1.0):
            return None
        return float(-lambertw(-z, 0).real / rate_per_s)
    return _mkt_root_bracketed(phi, tau, s_kt, mat, k_form)


def _mkt_root_bracketed(phi: float, tau: float, s_kt: float, mat: Granular, k_form: KForm) -> float | None:
    """Any K form: bracket the lower root between s_KT and the peak of s^2 K(s) (unimodal)."""
    rate_per_s = tau * float(closures.collision_rate(phi, 1.0, 1.0, mat.g0_form))
    s_peak = math.exp(_log_tau_peak(k_form)) / rate_per_s

    def balance(s: float) -> float:  # ln(dissipation/heating), zero at a steady state
        return 2.0 * math.log(s) + math.log(float(closures.k_of_tau(rate_per_s * s, k_form))) - 2.0 * math.log(s_kt)

    if s_peak <= s_kt or balance(s_peak) < 0.0:
        return None
    if balance(s_kt) >= 0.0:
        return s_kt
    return float(brentq(balance, s_kt, s_peak, xtol=1e-15, rtol=4 * np.finfo(float).eps))


def minimum_kstar(
    phi: float, e: float, g0_form: G0Form = "torquato", mu_form: MuForm = "gd99", k_form: KForm = "exponential"
) -> float:
    """Smallest k* with an MKT steady state (docs/model.md section 5.1), by bisection on log k*."""

    def steady(log_k: float) -> float:
        return (
            1.0
            if simple_shear(
                phi, e, "mkt", kstar=math.exp(log_k), g0_form=g0_form, mu_form=mu_form, k_form=k_form
            ).steady
            else -1.0
        )

    lo, hi = math.log(1e-2), math.log(1e14)
    if steady(lo) > 0:
        return math.exp(lo)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if steady(mid) > 0:
            hi = mid
        else:
            lo = mid
        if hi - lo < 1e-12:
            break
    return math.exp(hi)


# ------------------------------------------------------------------ homogeneous cooling
@dataclass(frozen=True)
class CoolingHistory:
    t: np.ndarray  # s
    T: np.ndarray  # m^2/s^2
    t_E0: float  # initial collision time of eq. 9, s


def cooling(
    phi: float,
    mat: Granular,
    T0: float,
    t_end: float,
    model: Model = "kt",
    t_c: float = 0.0,
    k_form: KForm = "exponential",
    n_out: int = 200,
) -> CoolingHistory:
    """T(t) of a homogeneous cooling state: (3/2) rho phi dT/dt = -Gamma K (or EKT's Gamma), by scipy."""
    _model_check(model)
    phi = float(check_phi(phi))
    T0 = float(check_range("T0", T0, 0.0, math.inf))
    t_end = float(check_range("t_end", t_end, 0.0, math.inf))
    tc = t_c if model == "mkt" else 0.0

    def rate(_t: float, y: np.ndarray) -> np.ndarray:
        T = max(float(y[0]), 0.0)
        if model == "ekt":
            gamma = float(closures.ekt_dissipation(phi, T, mat))
        else:
            gamma = float(closures.dissipation(phi, T, mat, tc, k_form))
        return np.array([-2.0 * gamma / (3.0 * mat.rho * phi)])

    t_out = np.linspace(0.0, t_end, n_out)
    sol = solve_ivp(rate, (0.0, t_end), [T0], method="LSODA", t_eval=t_out, rtol=1e-11, atol=1e-14 * T0)
    if not sol.success:
        raise RuntimeError(f"cooling ODE failed: {sol.message}")
    t_e0 = 1.0 / float(closures.collision_rate(phi, T0, mat.d, mat.g0_form))
    return CoolingHistory(sol.t, sol.y[0], t_e0)


def haff_ratio(t_over_tE0: np.ndarray | float, e: float) -> np.ndarray:
    """Haff's law, the exact KT solution: T/T0 = [1 + (1-e^2)(1+3c*/32) t/(3 t_E0)]^-2 (docs/model.md section 5.2),
    with t_E0 the collision time of eq. 9 at T0."""
    rate = (1.0 - e**2) * (1.0 + 3.0 * float(closures.c_star(e)) / 32.0) / 3.0
    ratio: np.ndarray = 1.0 / (1.0 + rate * np.asarray(t_over_tE0, dtype=float)) ** 2
    return ratio


def haff_temperature(t: np.ndarray | float, phi: float, mat: Granular, T0: float) -> np.ndarray:
    """Haff's law in SI units: T(t) for a gas of solid fraction phi starting at T0."""
    t_e0 = 1.0 / float(closures.collision_rate(phi, T0, mat.d, mat.g0_form))
    T: np.ndarray = T0 * haff_ratio(np.asarray(t, dtype=float) / t_e0, mat.e)
    return T
