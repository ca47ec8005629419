"""Johnson-Jackson (1987) bumpy-wall conditions for the granular phase (docs/model.md section 6.2, paper eqs. 22-25).

All functions are vectorised over numpy arrays (phi, T, u_slip broadcast) and validate their inputs.
SI units; T is the granular temperature per unit mass (m^2/s^2).

Notation: u_sl = u_medium - u_wall (the slip of the medium relative to the wall, tangential), phi_c = 0.636.

Two forms of the wall "contact factor" chi_w:

* ``"mfix"`` (the team's default, as MFIX and OpenFOAM code it): chi_w = g0(phi) with the material's g0 form.
* ``"paper"`` (eqs. 22-25 as printed): chi_w = 1 / [1 - (phi/phi_c)^(1/3)].

With it:

    F = (pi sqrt(3) / (6 phi_c)) Psi rho phi chi_w sqrt(T)          (kg m^-2 s^-1)
    wall traction on the medium   tau_w = -F u_sl                      (Pa)
    slip generation               G = F |u_sl|^2                       (W/m^2)
    wall dissipation              D = (sqrt(3) pi / (4 phi_c)) (1 - e_w^2) rho phi chi_w T^1.5   (W/m^2)

Eq. 25 of the paper prints G with |u_sl| (not squared); that is dimensionally wrong (W/m^2 needs
velocity^3) and is a typo: G is the work of the wall friction F u_sl against the slip, F |u_sl|^2.

Eq. 24 reduces to the D above with chi_w = 1/[1-(phi/phi_c)^(1/3)]:

    D = [ (pi/4) rho d^3 T (1-e_w^2) ] [ sqrt(3T) / (d ((phi_c/phi)^(1/3) - 1)) ] [ 1 / (d^2 (phi_c/phi)^(2/3)) ]
      = (pi sqrt(3)/4) rho (1-e_w^2) T^1.5 / { ((phi_c/phi)^(1/3) - 1) (phi_c/phi)^(2/3) }
    and ((phi_c/phi)^(1/3) - 1)(phi_c/phi)^(2/3) = phi_c/phi - (phi_c/phi)^(2/3)
                                                  = (phi_c/phi) [1 - (phi/phi_c)^(1/3)],
    so D = (pi sqrt(3)/4) rho phi T^1.5 (1-e_w^2) / (phi_c [1 - (phi/phi_c)^(1/3)]).   (d cancels.)

tests/theory/test_walls.py checks this against eq. 24 typed literally.

Sign conventions of the plane-shear use (pydriver.theory.plane_shear_bvp): the wall at y=0 has inward normal +y,
the momentum condition there reads eta du/dy = F (u - u_wall); at y=H (inward normal -y)
-eta du/dy = F (u - u_wall). The heat flux INTO the medium at a wall is G - D.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from pydriver.theory.closures import Granular, g0
from pydriver.theory.validation import PHI_MAX, ParameterError, check_phi, check_range, check_restitution

WallForm = Literal["mfix", "paper"]
WALL_FORMS: tuple[WallForm, ...] = ("mfix", "paper")
PHI_C = 0.636  # packing fraction of the Johnson-Jackson wall terms (the paper's phi_c)

_F_PREFACTOR = math.pi * math.sqrt(3.0) / (6.0 * PHI_C)
_D_PREFACTOR = math.sqrt(3.0) * math.pi / (4.0 * PHI_C)


def _check_form(form: str) -> None:
    if form not in WALL_FORMS:
        raise ParameterError("wall_form", form, "one of " + ", ".join(WALL_FORMS))


def check_specularity(specularity: float | np.ndarray) -> np.ndarray:
    """Specularity coefficient Psi in [0, 1]."""
    return check_range("specularity", specularity, 0.0, 1.0, low_open=False, high_open=False)


def wall_contact_factor(phi: float | np.ndarray, mat: Granular, form: WallForm = "mfix") -> np.ndarray:
    """chi_w: g0(phi) ("mfix") or 1/[1 - (phi/phi_c)^(1/3)] ("paper"). Refuses phi outside (0, 0.636)."""
    _check_form(form)
    p = check_phi(phi)
    chi: np.ndarray = g0(p, mat.g0_form) if form == "mfix" else 1.0 / (1.0 - np.cbrt(p / PHI_C))
    return chi


def friction_coefficient(
    phi: float | np.ndarray, T: float | np.ndarray, mat: Granular, specularity: float = 0.1, form: WallForm = "mfix"
) -> np.ndarray:
    """F = (pi sqrt(3)/(6 phi_c)) Psi rho phi chi_w sqrt(T): wall traction on the medium is -F u_sl."""
    psi = check_specularity(specularity)
    T = check_range("T", T, 0.0, math.inf, low_open=False)
    chi = wall_contact_factor(phi, mat, form)
    F: np.ndarray = _F_PREFACTOR * psi * mat.rho * np.asarray(phi, dtype=float) * chi * np.sqrt(T)
    return F


def wall_traction(
    phi: float | np.ndarray,
    T: float | np.ndarray,
    u_slip: float | np.ndarray,
    mat: Granular,
    specularity: float = 0.1,
    form: WallForm = "mfix",
) -> np.ndarray:
    """Tangential traction of the wall on the medium, -F u_sl (Pa); u_sl = u_medium - u_wall."""
    u_slip = check_range("u_slip", u_slip, -math.inf, math.inf)
    traction: np.ndarray = -friction_coefficient(phi, T, mat, specularity, form) * u_slip
    return traction


def slip_generation(
    phi: float | np.ndarray,
    T: float | np.ndarray,
    u_slip: float | np.ndarray,
    mat: Granular,
    specularity: float = 0.1,
    form: WallForm = "mfix",
) -> np.ndarray:
    """G = F |u_sl|^2 (W/m^2), the pseudo-thermal energy the slipping wall feeds in (eq. 25 with |u_sl|^2)."""
    u_slip = check_range("u_slip", u_slip, -math.inf, math.inf)
    G: np.ndarray = friction_coefficient(phi, T, mat, specularity, form) * u_slip**2
    return G


def wall_dissipation(
    phi: float | np.ndarray, T: float | np.ndarray, mat: Granular, e_wall: float | None = None, form: WallForm = "mfix"
) -> np.ndarray:
    """D = (sqrt(3) pi/(4 phi_c)) (1-e_w^2) rho phi chi_w T^1.5 (W/m^2), the loss in particle-wall collisions.

    e_wall defaults to the particle restitution mat.e.
    """
    ew = check_restitution(mat.e if e_wall is None else e_wall, "e_wall")
    T = check_range("T", T, 0.0, math.inf, low_open=False)
    chi = wall_contact_factor(phi, mat, form)
    D: np.ndarray = _D_PREFACTOR * (1.0 - ew**2) * mat.rho * np.asarray(phi, dtype=float) * chi * T**1.5
    return D


def net_wall_heat_flux(
    phi: float | np.ndarray,
    T: float | np.ndarray,
    u_slip: float | np.ndarray,
    mat: Granular,
    specularity: float = 0.1,
    e_wall: float | None = None,
    form: WallForm = "mfix",
) -> np.ndarray:
    """G - D (W/m^2): the heat flux INTO the medium at the wall (paper eq. 23: -n.q = D - G, n into the medium)."""
    net: np.ndarray = slip_generation(phi, T, u_slip, mat, specularity, form) - wall_dissipation(
        phi, T, mat, e_wall, form
    )
    return net


def profile_wall_slip(y: np.ndarray, u: np.ndarray, U: float, H: float) -> float:
    """The wall slip of a sampled velocity profile (a DEM's slices at heights y, walls at y = 0 and H moving at
    -U/2 and +U/2): the mean over both walls of |u_wall - u|, u extrapolated linearly to each wall from its two
    nearest samples. Linear in u, so the mean of samples' slips is the slip of their mean profile (while no
    sample's wall side changes sign). The one definition of the DEM's slip: dem's probes, the stores, the
    comparisons."""
    bottom = u[0] - (u[1] - u[0]) / (y[1] - y[0]) * y[0]
    top = u[-1] + (u[-1] - u[-2]) / (y[-1] - y[-2]) * (H - y[-1])
    return float(0.5 * (abs(bottom + 0.5 * U) + abs(0.5 * U - top)))


__all__ = [
    "PHI_C",
    "PHI_MAX",
    "WALL_FORMS",
    "WallForm",
    "check_specularity",
    "wall_contact_factor",
    "friction_coefficient",
    "wall_traction",
    "slip_generation",
    "wall_dissipation",
    "net_wall_heat_flux",
    "profile_wall_slip",
]
