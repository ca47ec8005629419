"""Calibrated contact closures for homogeneous simple shear (the "When MKT helps" issue, section 3).

Two variants of MKT's contact factor, each a pure function of (phi, e, k*) and at most two constants, fitted
by pydriver.report.calibrated_closures on the k* = 1e5 DEM runs only and judged on the other k*. Both keep
MKT's structure, Gamma = Gamma_KT K with K = exp(-2 tau_c), tau_c = t_c / t_E (docs/model.md section 3),
and differ in what sets the cutoff t_c:

- "MKT-calibrated t_DEM" (`tdem`): t_c = c1 t_DEM. One constant. The effective cutoff is a multiple of the
  binary contact duration of the DEM's law (c1 = 1 is the paper's MKT, c1 = 0 is KT). Like MKT it only heats
  (K <= 1), so it cannot reach a DEM colder than KT.
- "MKT-calibrated shear-time" (`shear`): gammadot t_c = c1 (a cutoff fixed in units of the shear time, not of
  the contact), and the dissipation multiplied by (1 + c2 (1 - e^2)). Two constants. c2 = 0 is MKT with
  gammadot t_c = c1, c1 = c2 = 0 is KT. With c2 > 0 it can cool below KT.

In units d = rho = gammadot = 1 the steady balance eta gammadot^2 = Gamma reads s^2 B K(s) = s_KT^2 with
s = sqrt(T*), B the constant factor on the dissipation and K(s) = exp(-r s), r = 2 gammadot t_c (12/sqrt(pi))
phi g0 (tau_c = r s/2); with z = (r/2) s_KT/sqrt(B) its lower (stable) root is s = -W0(-z)/(r/2), as in
pydriver.theory.homogeneous (docs/model.md section 5.1). No root (z > 1/e): thermal runaway, returned as None.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from scipy.special import lambertw

from pydriver.theory import closures
from pydriver.theory.homogeneous import simple_shear
from pydriver.theory.validation import ParameterError

Variant = Literal["tdem", "shear"]
VARIANTS: tuple[Variant, ...] = ("tdem", "shear")
#: the names the report and the docs give them ("calibrated" in each)
NAMES: dict[Variant, str] = {"tdem": "MKT-calibrated t_DEM", "shear": "MKT-calibrated shear-time"}
#: the number of constants of each
N_CONSTANTS: dict[Variant, int] = {"tdem": 1, "shear": 2}
#: pydriver's model names of the variants (`pydriver run --model`, granularFoam's cases: docs/solver.md)
MODEL_NAMES: dict[Variant, str] = {"tdem": "mkt-cal-tdem", "shear": "mkt-cal-shear"}
VARIANT_OF: dict[str, Variant] = {name: v for v, name in MODEL_NAMES.items()}
#: the constants of pydriver.report.calibrated_closures.fit on the training set of docs/data/dem-simple-shear.csv,
#: the values the case writer gives granularFoam by default (its dictionary entries: `foam_entries`). Copied once
#: from the fit as it prints them (repr); tests/report/test_calibrated_closures.py refits the store and fails
#: when these are stale, and the page's plane-shear runs take the fit's own values.
FITTED: dict[Variant, tuple[float, ...]] = {
    "tdem": (0.228220815794093,),
    "shear": (0.0011560340578500624, -0.09297117756792878),
}
SQRT_PI = math.sqrt(math.pi)


@dataclass(frozen=True)
class Balance:
    """The steady balance of one variant at one point: s^2 boost K(s) = s_kt^2, K(s) = exp(-rate s)."""

    t_kt: float  # KT's steady T*
    boost: float  # the constant factor on the dissipation (1 for KT and MKT)
    rate: float  # 2 tau_c / s = 2 gammadot t_c (12/sqrt(pi)) phi g0, in units d = gammadot = 1

    @property
    def z(self) -> float:
        """(rate/2) s_KT/sqrt(boost): a steady state exists for z <= 1/e."""
        return 0.5 * self.rate * math.sqrt(self.t_kt / self.boost)


def tc_gammadot(variant: Variant, kstar: float, e: float, constants: tuple[float, ...]) -> float:
    """gammadot t_c of a variant: c1 gammadot t_DEM(k*, e) for `tdem`, c1 for `shear`."""
    _check(variant, constants)
    c1 = constants[0]
    if variant == "tdem":
        return c1 * float(closures.tau_from_kstar(kstar, e))
    return c1


def dissipation_factor(variant: Variant, e: float, constants: tuple[float, ...]) -> float:
    """The constant factor on the dissipation: 1 + c2 (1 - e^2) for `shear`, 1 for `tdem`."""
    _check(variant, constants)
    boost = 1.0 + constants[1] * (1.0 - e * e) if variant == "shear" else 1.0
    if boost <= 0.0:
        raise ParameterError("constants", constants, f"a positive dissipation factor 1 + c2 (1 - e^2) (got {boost})")
    return boost


def balance_at(phi: float, e: float, tc_gammadot: float, boost: float) -> Balance:
    """The steady balance at (phi, e) for a cutoff gammadot t_c and a dissipation factor."""
    kt = simple_shear(phi, e, "kt")
    if kt.T_star is None:
        raise ParameterError("e", e, "below 1: KT has no steady simple shear at e = 1")
    rate = 2.0 * tc_gammadot * float(closures.collision_rate(phi, 1.0, 1.0))
    return Balance(float(kt.T_star), boost, rate)


def balance(variant: Variant, phi: float, e: float, kstar: float, constants: tuple[float, ...]) -> Balance:
    """The steady balance of a variant at (phi, e, k*)."""
    boost = dissipation_factor(variant, e, constants)
    return balance_at(phi, e, tc_gammadot(variant, kstar, e, constants), boost)


def steady_root(b: Balance) -> float | None:
    """sqrt(T*) on the stable branch, or None where the balance has no root (thermal runaway)."""
    s0 = math.sqrt(b.t_kt / b.boost)
    if b.rate == 0.0:
        return s0
    if b.z > math.exp(-1.0):
        return None
    return float(-lambertw(-b.z, 0).real / (0.5 * b.rate))


def t_star(variant: Variant, phi: float, e: float, kstar: float, constants: tuple[float, ...]) -> float | None:
    """Steady T* of homogeneous simple shear under a calibrated variant; None: thermal runaway."""
    s = steady_root(balance(variant, phi, e, kstar, constants))
    return None if s is None else s * s


def t_star_penalised(variant: Variant, phi: float, e: float, kstar: float, constants: tuple[float, ...]) -> float:
    """T* for a fit: the steady value, or beyond the runaway a value continued from the peak and growing with
    z e (T* at the peak times (z e)^4), so that a fit sees a runaway as worse the further it is past it."""
    b = balance(variant, phi, e, kstar, constants)
    s = steady_root(b)
    if s is not None:
        return s * s
    s_peak = 2.0 / b.rate
    return s_peak * s_peak * (b.z * math.e) ** 4


def _check(variant: str, constants: tuple[float, ...]) -> None:
    if variant not in VARIANTS:
        raise ParameterError("variant", variant, "one of " + ", ".join(VARIANTS))
    want = N_CONSTANTS[variant]
    if len(constants) != want:
        raise ParameterError("constants", constants, f"{want} number(s) for variant {variant}")
    if constants[0] < 0.0 or not all(math.isfinite(c) for c in constants):
        raise ParameterError("constants", constants, "finite, with c1 >= 0 (a cutoff time is not negative)")


def foam_entries(variant: Variant, constants: tuple[float, ...]) -> dict[str, float]:
    """granularFoam's dictionary entries of a variant's constants (docs/solver.md): `tdem`: model MKT with
    KForm calibratedTDEM and tcFactor = c1 (t_c = c1 t_DEM); `shear`: model MKTcalibratedShearTime with
    gammadotTc = c1 and inelasticityFactor = c2."""
    _check(variant, constants)
    if variant == "tdem":
        return {"tcFactor": constants[0]}
    return {"gammadotTc": constants[0], "inelasticityFactor": constants[1]}
