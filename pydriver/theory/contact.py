"""The linear spring-dashpot's binary contact: duration t_DEM (paper eq. 16), damping and Campbell's k*.

One source for the DEM (which integrates this contact law) and for the theory (MKT's t_c = t_DEM):
the DEM imports these, the theory never imports the DEM.
"""
from __future__ import annotations

import math

import numpy as np

from pydriver.theory.validation import check_range


def _as_input(value: float | np.ndarray, *inputs: float | np.ndarray) -> float | np.ndarray:
    # Plain floats in, plain float out (callers use it as a scalar); arrays stay arrays.
    return float(value) if all(np.ndim(v) == 0 for v in inputs) else value


def contact_time(k_n: float | np.ndarray, e: float | np.ndarray, m_eff: float | np.ndarray) -> float | np.ndarray:
    """Binary contact duration t_DEM = sqrt((pi^2 + ln^2 e) m_eff / k_n) of the LSD model (eq. 16).

    k_n > 0 (N/m), 0 < e <= 1, m_eff > 0 (kg; m/2 for a pair of equal spheres). Floats or arrays.
    """
    k = check_range("k_n", k_n, 0.0, math.inf)
    ee = check_range("e", e, 0.0, 1.0, high_open=False)
    m = check_range("m_eff", m_eff, 0.0, math.inf)
    return _as_input(np.sqrt((math.pi ** 2 + np.log(ee) ** 2) * m / k), k_n, e, m_eff)


def damping_coefficient(k_n: float | np.ndarray, e: float | np.ndarray,
                        m_eff: float | np.ndarray) -> float | np.ndarray:
    """gamma_n (1/s) of F = -gamma_n m_eff v_n so that a binary collision restitutes exactly e: -2 ln(e)/t_DEM."""
    t = contact_time(k_n, e, m_eff)
    return _as_input(-2.0 * np.log(np.asarray(e, dtype=float)) / np.asarray(t), k_n, e, m_eff)


def kn_from_kstar(kstar: float, rho: float, d: float, gammadot: float) -> float:
    """k_n = k* rho d^3 gammadot^2 (Campbell's stiffness parameter)."""
    return kstar * rho * d ** 3 * gammadot ** 2
