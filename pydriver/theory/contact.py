"""The linear spring-dashpot's binary contact: duration t_DEM (paper eq. 16), damping and Campbell's k*.

One source for the DEM (which integrates this contact law) and for the theory (MKT's t_c = t_DEM):
the DEM imports these, the theory never imports the DEM.
"""

from __future__ import annotations

import math
from typing import cast

import numpy as np

from pydriver.theory.validation import check_range, check_restitution


def _as_input(value: float | np.ndarray, *inputs: float | np.ndarray) -> float | np.ndarray:
    # Plain floats in, plain float out (callers use it as a scalar); arrays stay arrays.
    return float(value) if all(np.ndim(v) == 0 for v in inputs) else value


def contact_time(k_n: float | np.ndarray, e: float | np.ndarray, m_eff: float | np.ndarray) -> float | np.ndarray:
    """Binary contact duration t_DEM = sqrt((pi^2 + ln^2 e) m_eff / k_n) of the LSD model (eq. 16).

    k_n > 0 (N/m), 0 < e <= 1, m_eff > 0 (kg; m/2 for a pair of equal spheres). Floats or arrays. For a direct
    caller: the inputs are checked here (e by check_restitution, the one check of e); a validated scene's
    derived quantities and the engines built from it call lsd_time, the formula alone.
    """
    k = check_range("k_n", k_n, 0.0, math.inf)
    ee = check_restitution(e)
    m = check_range("m_eff", m_eff, 0.0, math.inf)
    return _as_input(_t_dem(k, ee, m), k_n, e, m_eff)


def damping_coefficient(
    k_n: float | np.ndarray, e: float | np.ndarray, m_eff: float | np.ndarray
) -> float | np.ndarray:
    """gamma_n (1/s) of F = -gamma_n m_eff v_n so that a binary collision restitutes exactly e: -2 ln(e)/t_DEM.
    Checked as contact_time (once); lsd_damping is the formula alone."""
    k = check_range("k_n", k_n, 0.0, math.inf)
    ee = check_restitution(e)
    m = check_range("m_eff", m_eff, 0.0, math.inf)
    return _as_input(-2.0 * np.log(ee) / _t_dem(k, ee, m), k_n, e, m_eff)


def _t_dem(k: np.ndarray, e: np.ndarray, m: np.ndarray) -> np.ndarray:
    return cast(np.ndarray, np.sqrt((math.pi**2 + np.log(e) ** 2) * m / k))


def lsd_time(k_n: float | np.ndarray, e: float | np.ndarray, m_eff: float | np.ndarray) -> float | np.ndarray:
    """contact_time's formula on inputs already validated (a scene's fields, checked once at its construction):
    no range check, so that the walk of e from a scene to the DEM's system and to the solver's dictionary
    passes through one validation. Outside a scene, call contact_time."""
    return _as_input(
        _t_dem(np.asarray(k_n, dtype=float), np.asarray(e, dtype=float), np.asarray(m_eff, dtype=float)), k_n, e, m_eff
    )


def lsd_damping(k_n: float | np.ndarray, e: float | np.ndarray, m_eff: float | np.ndarray) -> float | np.ndarray:
    """damping_coefficient's formula on inputs already validated (a scene's); outside a scene, call that."""
    ee = np.asarray(e, dtype=float)
    return _as_input(
        -2.0 * np.log(ee) / _t_dem(np.asarray(k_n, dtype=float), ee, np.asarray(m_eff, dtype=float)), k_n, e, m_eff
    )


def sphere_mass(d: float | np.ndarray, rho: float | np.ndarray) -> float | np.ndarray:
    """The mass rho pi d^3/6 of a sphere (kg), the one formula (closures.Granular.mass, the scenes' mass)."""
    return rho * math.pi * d**3 / 6.0


def kn_from_kstar(kstar: float, rho: float, d: float, gammadot: float) -> float:
    """k_n = k* rho d^3 gammadot^2 (Campbell's stiffness parameter)."""
    return kstar * rho * d**3 * gammadot**2
