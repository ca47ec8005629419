"""The dilute limit of uniform (simple) shear flow of inelastic hard spheres at Grad order and at
Navier-Stokes order: the reference the kinetic theory's dilute end is measured against.

Steady uniform shear u_x = gammadot y is not a Navier-Stokes state: the shear rate is fixed by the
inelasticity (gammadot / nu0 = a*(e)), so the normal stresses differ and the temperature departs from
the Navier-Stokes value even as phi -> 0. The 13-moment (Grad) closure of the collisional moment,
Lambda_ij = -nu0 [nu_eta* Pi_ij + zeta* p delta_ij], with (first Sonine order, a2 = 0)
    nu0 = (16/5) n d^2 sqrt(pi T),  nu_eta* = (3 - e)(1 + e)/4,  zeta* = (5/12)(1 - e^2),
gives from the balance of P_yy, P_xy and the energy (Santos, Garzo & Dufty, Phys. Rev. E 69, 061303 (2004))
    a*^2 = (3/2) zeta* nu_eta*^2 / (nu_eta* - zeta*)           (Grad),
while the Navier-Stokes viscosity eta = eta0 / (nu_eta* - zeta*/2) balanced against the cooling gives
    a*^2 = (3/2) zeta* (nu_eta* - zeta*/2)                      (Navier-Stokes).
With n = 6 phi / (pi d^3), nu0 = (96 phi / (5 sqrt(pi) d)) sqrt(T), so T / (gammadot d)^2 = 25 pi / (9216 phi^2 a*^2).
Dilute only: no Enskog factors; valid where phi g0 is small (phi <~ 0.1).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from pydriver.theory.validation import check_phi, check_range

Order = Literal["grad", "navier-stokes"]


def reduced_shear_rate_squared(e: float | np.ndarray, order: Order = "grad") -> np.ndarray:
    """(gammadot / nu0)^2 of the steady state; 0 at e = 1 (elastic spheres have no steady shear)."""
    e = check_range("e", e, 0.0, 1.0, high_open=False)
    zeta = (5.0 / 12.0) * (1.0 - e**2)
    nu_eta = (3.0 - e) * (1.0 + e) / 4.0
    if order == "grad":
        grad: np.ndarray = 1.5 * zeta * nu_eta**2 / (nu_eta - zeta)
        return grad
    if order == "navier-stokes":
        ns: np.ndarray = 1.5 * zeta * (nu_eta - 0.5 * zeta)
        return ns
    raise ValueError(f"order = {order!r} is not known: allowed grad, navier-stokes")


def temperature_star(phi: float | np.ndarray, e: float | np.ndarray, order: Order = "grad") -> np.ndarray:
    """T / (gammadot d)^2 of dilute steady simple shear at the given order (T per unit mass, <C^2>/3)."""
    phi = check_phi(phi)
    e = check_range("e", e, 0.0, 1.0)  # e = 1 excluded: no steady state
    T_star: np.ndarray = 25.0 * math.pi / (9216.0 * phi**2 * reduced_shear_rate_squared(e, order))
    return T_star


def grad_over_navier_stokes(e: float | np.ndarray) -> np.ndarray:
    """T_Grad / T_NS of dilute simple shear: how far the Navier-Stokes temperature (the kinetic theory's
    dilute end) lies above the Grad-order one at the same e."""
    ratio: np.ndarray = reduced_shear_rate_squared(e, "navier-stokes") / reduced_shear_rate_squared(e, "grad")
    return ratio
