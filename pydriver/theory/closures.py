"""Kinetic-theory closures of the granular phase: g0, Garzo-Dufty (1999) transport, the MKT K-correction, EKT.

The single source of truth for every formula of docs/model.md sections 1-3 and 7. The OpenFOAM closures
library (foam_cases/src/granularKineticTheory) is tested
against these functions to 1e-12 relative. SI units; T is the granular temperature per unit mass (m^2/s^2).
All functions are vectorised over numpy arrays and validate their inputs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, cast

import numpy as np

from pydriver.theory.contact import contact_time, sphere_mass
from pydriver.theory.validation import PHI_MAX, check_phi, check_positive, check_range, check_restitution

G0Form = Literal["torquato", "carnahan-starling"]
MuForm = Literal["gd99", "mfix"]
KForm = Literal["exponential", "luding", "luding-printed"]

G0_FORMS: tuple[str, ...] = ("torquato", "carnahan-starling")
MU_FORMS: tuple[str, ...] = ("gd99", "mfix")
K_FORMS: tuple[str, ...] = ("exponential", "luding", "luding-printed")

PHI_TORQUATO_SWITCH = 0.49  # Torquato (1995): Carnahan-Starling below, a pole at PHI_MAX above
_G0_AT_SWITCH = (2.0 - PHI_TORQUATO_SWITCH) / (2.0 * (1.0 - PHI_TORQUATO_SWITCH) ** 3)
SQRT_PI = math.sqrt(math.pi)


def _check_form(name: str, value: str, allowed: tuple[str, ...]) -> None:
    if value not in allowed:
        from pydriver.theory.validation import ParameterError

        raise ParameterError(name, value, "one of " + ", ".join(allowed))


# ------------------------------------------------------------------ section 1: radial distribution at contact
def g0(phi: float | np.ndarray, form: G0Form = "torquato") -> np.ndarray:
    """Radial distribution at contact (paper eq. A1 for Torquato). Refuses phi outside (0, 0.636)."""
    _check_form("g0_form", form, G0_FORMS)
    p = check_phi(phi)
    carnahan = (2.0 - p) / (2.0 * (1.0 - p) ** 3)
    if form == "carnahan-starling":
        return cast(np.ndarray, carnahan)
    dense = _G0_AT_SWITCH * (PHI_MAX - PHI_TORQUATO_SWITCH) / (PHI_MAX - p)
    return cast(np.ndarray, np.where(p < PHI_TORQUATO_SWITCH, carnahan, dense))


def dg0_dphi(phi: float | np.ndarray, form: G0Form = "torquato") -> np.ndarray:
    """Analytic dg0/dphi of g0(phi, form)."""
    _check_form("g0_form", form, G0_FORMS)
    p = check_phi(phi)
    carnahan = (5.0 - 2.0 * p) / (2.0 * (1.0 - p) ** 4)
    if form == "carnahan-starling":
        return cast(np.ndarray, carnahan)
    dense = _G0_AT_SWITCH * (PHI_MAX - PHI_TORQUATO_SWITCH) / (PHI_MAX - p) ** 2
    return cast(np.ndarray, np.where(p < PHI_TORQUATO_SWITCH, carnahan, dense))


# ------------------------------------------------------------------ section 2: Garzo-Dufty, dimensionless
def c_star(e: float | np.ndarray) -> np.ndarray:
    """Sonine coefficient of the homogeneous cooling state (first-order estimate)."""
    e = check_restitution(e)
    return cast(np.ndarray, 32.0 * (1.0 - e) * (1.0 - 2.0 * e**2) / (81.0 - 17.0 * e + 30.0 * e**2 * (1.0 - e)))


@dataclass(frozen=True)
class Dimensionless:
    """The dimensionless Garzo-Dufty coefficients at one (phi, e) (arrays broadcast)."""

    p_star: np.ndarray  # p / (rho phi T)
    eta_star: np.ndarray  # shear viscosity / eta0
    gamma_star: np.ndarray  # bulk viscosity / eta0
    kappa_star: np.ndarray  # conductivity / kappa0
    mu_star: np.ndarray  # grad-n heat-flux coefficient: mu_n = T kappa0 mu_star / n
    zeta_star: np.ndarray  # dissipation Gamma_KT = rho zeta_star T^1.5 / d: (12/sqrt(pi)) phi^2 chi (1-e^2)(1+3c*/32)


def dimensionless(
    phi: float | np.ndarray, e: float | np.ndarray, g0_form: G0Form = "torquato", mu_form: MuForm = "gd99"
) -> Dimensionless:
    """Garzo-Dufty (1999) coefficients as MFIX's GD_99 codes them, with the paper's Table I corrected.

    Corrections to the printed Table I (each checked against MFIX's GD_99 code, docs/model.md section 2.3):
    nu_eta* is defined here (the table uses it undefined); kappa_k* has chi in its (3/5) phi (1+e)^2 term;
    kappa* has its collisional part; mu_k* has the factor 2; the cooling rate has (1 + 3c*/32).
    mu_form selects the density derivative in mu_k*: "gd99" uses d ln chi/d phi = chi'/chi, as the
    derivative of zeta0 ~ n chi in GD99 gives (the default); "mfix" uses chi' as MFIX codes it, which makes
    the plane-shear effective conductivity negative near packing (ill-posed steady problem).
    """
    _check_form("mu_form", mu_form, MU_FORMS)
    phi = check_phi(phi)
    e = check_restitution(e)
    chi = g0(phi, g0_form)
    dchi = dg0_dphi(phi, g0_form)
    cs = c_star(e)
    p_star = 1.0 + 2.0 * (1.0 + e) * phi * chi
    zeta0 = (5.0 / 12.0) * chi * (1.0 - e**2) * (1.0 + 3.0 * cs / 32.0)
    nu_eta = chi * (1.0 - (1.0 - e) ** 2 / 4.0) * (1.0 - cs / 64.0)
    gamma_star = (128.0 / (5.0 * math.pi)) * phi**2 * chi * (1.0 + e) * (1.0 - cs / 32.0)
    eta_k = (1.0 - 0.4 * (1.0 + e) * (1.0 - 3.0 * e) * phi * chi) / (nu_eta - 0.5 * zeta0)
    eta_star = eta_k * (1.0 + 0.8 * phi * chi * (1.0 + e)) + 0.6 * gamma_star
    nu_k = (chi / 3.0) * (1.0 + e) * (1.0 + (33.0 / 16.0) * (1.0 - e) + (19.0 - 3.0 * e) * cs / 1024.0)
    kappa_k = (
        (2.0 / 3.0)
        * (
            1.0
            + 0.5 * (1.0 + p_star) * cs
            + 0.6 * phi * chi * (1.0 + e) ** 2 * (2.0 * e - 1.0 + (0.5 * (1.0 + e) - 5.0 / (3.0 * (1.0 + e))) * cs)
        )
        / (nu_k - 2.0 * zeta0)
    )
    kappa_star = kappa_k * (1.0 + 1.2 * phi * chi * (1.0 + e)) + (256.0 / 25.0) * (phi**2 / math.pi) * chi * (
        1.0 + e
    ) * (1.0 + 7.0 * cs / 32.0)
    # the density derivative of the cooling rate: GD99 gives d ln chi / d phi, MFIX codes d chi / d phi
    dln = dchi / chi if mu_form == "gd99" else dchi
    mu_k = (
        2.0
        * (
            (1.0 + phi * dln) * zeta0 * kappa_k
            + (p_star / 3.0 + (2.0 / 3.0) * phi * (1.0 + e) * (chi + phi * dchi)) * cs
            - 0.8
            * phi
            * chi
            * (1.0 + 0.5 * phi * dln)
            * (1.0 + e)
            * (e * (1.0 - e) + 0.25 * (4.0 / 3.0 + e * (1.0 - e)) * cs)
        )
        / (2.0 * nu_k - 3.0 * zeta0)
    )
    mu_star = mu_k * (1.0 + 1.2 * phi * chi * (1.0 + e))
    zeta_star = (12.0 / SQRT_PI) * phi**2 * chi * (1.0 - e**2) * (1.0 + 3.0 * cs / 32.0)
    return Dimensionless(p_star, eta_star, gamma_star, kappa_star, mu_star, zeta_star)


# ------------------------------------------------------------------ section 2: dimensional transport
@dataclass(frozen=True)
class Granular:
    """Material and model options of the granular phase (SI units)."""

    d: float = 0.008  # particle diameter, m
    rho: float = 2700.0  # particle material density, kg/m^3
    e: float = 0.9  # normal restitution coefficient, (0, 1]
    g0_form: G0Form = "torquato"
    mu_form: MuForm = "gd99"

    def __post_init__(self) -> None:
        check_positive("d", self.d)
        check_positive("rho", self.rho)
        check_restitution(self.e)
        _check_form("g0_form", self.g0_form, G0_FORMS)
        _check_form("mu_form", self.mu_form, MU_FORMS)

    @property
    def mass(self) -> float:
        return cast(float, sphere_mass(self.d, self.rho))  # float d and rho: a float

    def coefficients(self, phi: float | np.ndarray) -> Dimensionless:
        return dimensionless(phi, self.e, self.g0_form, self.mu_form)


def eta0(T: float | np.ndarray, mat: Granular) -> np.ndarray:
    """Dilute (Boltzmann) shear viscosity in Pa s: (5 m / (16 d^2)) sqrt(T/pi), with the mass m."""
    T = check_range("T", T, 0.0, math.inf, low_open=False)
    return cast(np.ndarray, 5.0 * mat.mass / (16.0 * mat.d**2) * np.sqrt(T / math.pi))


@dataclass(frozen=True)
class Transport:
    """Dimensional transport coefficients at (phi, T); T-equation terms in W/m^3."""

    # fmt: off
    pressure: np.ndarray           # p = rho phi T p*, Pa
    shear_viscosity: np.ndarray    # eta = eta0 eta*, Pa s
    bulk_viscosity: np.ndarray     # lambda = eta0 gamma*, Pa s
    conductivity: np.ndarray       # kappa = (15/4) eta0 kappa*, kg/(m s): q = -kappa grad T - ...
    phi_conductivity: np.ndarray   # kappa_phi = T kappa0 mu*/phi: q = ... - kappa_phi grad phi, kg/s^3 m
    dissipation_kt: np.ndarray     # Gamma with K = 1, W/m^3
    # fmt: on


def transport(phi: float | np.ndarray, T: float | np.ndarray, mat: Granular) -> Transport:
    c = mat.coefficients(phi)
    phi = np.asarray(phi, dtype=float)
    T = np.asarray(T, dtype=float)
    visc0 = eta0(T, mat)
    kappa0 = 3.75 * visc0
    return Transport(
        pressure=mat.rho * phi * T * c.p_star,
        shear_viscosity=visc0 * c.eta_star,
        bulk_viscosity=visc0 * c.gamma_star,
        conductivity=kappa0 * c.kappa_star,
        phi_conductivity=T * kappa0 * c.mu_star / phi,
        dissipation_kt=mat.rho * c.zeta_star * T**1.5 / mat.d,
    )


# ------------------------------------------------------------------ section 3: the contact-duration correction
def collision_rate(
    phi: float | np.ndarray, T: float | np.ndarray, d: float, g0_form: G0Form = "torquato"
) -> np.ndarray:
    """1/t_E = (12/d) phi g0 sqrt(T/pi), paper eq. 9 as printed (Enskog's collision rate is twice this)."""
    T = check_range("T", T, 0.0, math.inf, low_open=False)
    return cast(np.ndarray, 12.0 / check_positive("d", d) * np.asarray(phi) * g0(phi, g0_form) * np.sqrt(T / math.pi))


def luding_psi(x: float | np.ndarray) -> np.ndarray:
    """Luding-McNamara fit psi(x) of ln K (paper eq. 14)."""
    x = np.asarray(x, dtype=float)
    return cast(np.ndarray, -1.268 * x + 0.01682 * x**2 - 0.000578 * x**3)


def k_of_tau(tau_c: float | np.ndarray, form: KForm = "exponential") -> np.ndarray:
    """K as a function of tau_c = t_c / t_E.

    "exponential": K = exp(-2 tau_c) (paper eq. 12, the default).
    "luding": exp(psi(x)) with x = sqrt(pi) tau_c, the reading under which the fit agrees with eq. 12
    as the paper's Fig. 2 shows. "luding-printed": x = sqrt(pi tau_c) as eq. 15 is printed (0.80 vs 0.98
    at tau_c = 0.01: contradicts Fig. 2; kept for comparison).
    """
    _check_form("k_form", form, K_FORMS)
    tau_c = check_range("tau_c", tau_c, 0.0, math.inf, low_open=False)
    if form == "exponential":
        return cast(np.ndarray, np.exp(-2.0 * tau_c))
    x = SQRT_PI * tau_c if form == "luding" else np.sqrt(math.pi * tau_c)
    return cast(np.ndarray, np.exp(luding_psi(x)))


def contact_correction(
    phi: float | np.ndarray,
    T: float | np.ndarray,
    d: float,
    t_c: float,
    g0_form: G0Form = "torquato",
    form: KForm = "exponential",
) -> np.ndarray:
    """K(phi, T) with cutoff time t_c: tau_c = t_c / t_E. K = 1 when t_c = 0 (classical KT)."""
    cutoff = check_range("t_c", t_c, 0.0, math.inf, low_open=False)
    return k_of_tau(cutoff * collision_rate(phi, T, d, g0_form), form)


def dissipation(
    phi: float | np.ndarray, T: float | np.ndarray, mat: Granular, t_c: float = 0.0, k_form: KForm = "exponential"
) -> np.ndarray:
    """Collisional dissipation Gamma * K in W/m^3 (K multiplies Gamma only; t_c = 0 is KT)."""
    kt = transport(phi, T, mat).dissipation_kt
    return cast(np.ndarray, kt * contact_correction(phi, T, mat.d, t_c, mat.g0_form, k_form))


def lsd_contact_time(k_n: float | np.ndarray, e: float | np.ndarray, mat: Granular) -> float | np.ndarray:
    """t_DEM of the linear spring-dashpot for a pair of equal spheres (paper eq. 16, m_eff = m/2)."""
    return contact_time(k_n, e, mat.mass / 2.0)


def tau_from_kstar(kstar: float | np.ndarray, e: float | np.ndarray) -> float | np.ndarray:
    """gammadot * t_DEM from Campbell's stiffness k* = k_n / (rho d^3 gammadot^2), for equal spheres.

    Uses contact_time (pydriver.theory.contact) in units rho = d = gammadot = 1, so that t_DEM has one formula.
    """
    kstar = check_positive("kstar", kstar)
    return contact_time(kstar, e, math.pi / 12.0)  # rho = d = gammadot = 1: k_n = k*, m_eff = pi/12


# ------------------------------------------------------------------ section 7: EKT (Jenkins 2007)
EKT_FORMS: tuple[str, ...] = ("sedfoam", "f3-f2")


def ekt_length(
    phi: float | np.ndarray,
    e: float | np.ndarray,
    g0_form: G0Form = "torquato",
    mu_form: MuForm = "gd99",
    form: str = "sedfoam",
) -> np.ndarray:
    """EKT correlation length L/d (Jenkins 2007), two readings.

    "sedfoam" (default): L/d = max(1, (1/2) [30 (1-e) phi^2 g0 / (1 + pi/12)]^(1/3)), as SedFoam's
    kineticTheoryModel.C codes it (the form the paper's EKT comparison most likely used).
    "f3-f2": docs/model.md section 7, L/d = max(1, (f3/f2)^(1/3) (L*/d)^(2/3)), L*/d = (1/4)(phi g0)^(1/3),
    f3 = (12/sqrt(pi))(1-e^2) phi^2 g0 and f2 = eta/(rho d sqrt(T)) = (5 sqrt(pi)/96) eta* (Garzo-Dufty).
    """
    _check_form("ekt_form", form, EKT_FORMS)
    phi = check_phi(phi)
    e = check_restitution(e)
    chi = g0(phi, g0_form)
    if form == "sedfoam":
        return cast(
            np.ndarray, np.maximum(1.0, 0.5 * (30.0 * (1.0 - e) * phi**2 * chi / (1.0 + math.pi / 12.0)) ** (1.0 / 3.0))
        )
    f3 = (12.0 / SQRT_PI) * (1.0 - e**2) * phi**2 * chi
    f2 = (5.0 * SQRT_PI / 96.0) * dimensionless(phi, e, g0_form, mu_form).eta_star
    l_star = 0.25 * (phi * chi) ** (1.0 / 3.0)
    return cast(np.ndarray, np.maximum(1.0, (f3 / f2) ** (1.0 / 3.0) * l_star ** (2.0 / 3.0)))


def ekt_dissipation(
    phi: float | np.ndarray,
    T: float | np.ndarray,
    mat: Granular,
    div_u: float | np.ndarray = 0.0,
    form: str = "sedfoam",
) -> np.ndarray:
    """EKT dissipation 3(1-e^2) phi^2 rho g0 [(4/L) sqrt(T/pi) - div u] T in W/m^3 (SedFoam's form)."""
    phi_a = check_phi(phi)
    T = check_range("T", T, 0.0, math.inf, low_open=False)
    length = ekt_length(phi_a, mat.e, mat.g0_form, mat.mu_form, form) * mat.d
    chi = g0(phi_a, mat.g0_form)
    return cast(
        np.ndarray,
        3.0 * (1.0 - mat.e**2) * phi_a**2 * mat.rho * chi * (4.0 / length * np.sqrt(T / math.pi) - div_u) * T,
    )
