"""The specularity Psi that makes the plane-shear BVP give a measured wall slip (the DEM's), by brentq on ln Psi.

Separate from walls (the wall conditions) and plane_shear_bvp (the solver that uses them), which it needs both of.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from scipy.optimize import brentq

from pydriver.theory.plane_shear_bvp import PlaneShearCase, PlaneShearError, PlaneShearSolution, solve
from pydriver.theory.validation import ParameterError, check_range
from pydriver.theory.walls import check_specularity


def fit_specularity(
    case: PlaneShearCase,
    target_slip: float,
    bracket: tuple[float, float] = (0.01, 1.0),
    xtol: float = 1e-6,
    n_points: int = 101,
    **solve_kwargs: Any,
) -> tuple[float, PlaneShearSolution]:
    """Specularity Psi for which the plane-shear BVP gives the wall slip |u_sl| = target_slip (m/s).

    `case` is a pydriver.theory.plane_shear_bvp.PlaneShearCase (its own specularity is ignored); the slip of
    the steady solution decreases monotonically with Psi, so a bracketing root finder (brentq on
    ln Psi) is used. Returns (psi, solution). Raises ValueError if the target slip is outside the range
    the bracket reaches, and RuntimeError (PlaneShearError) if a solve inside fails.
    """
    lo, hi = (float(b) for b in bracket)
    check_specularity(lo)
    check_specularity(hi)
    if not 0.0 < lo < hi:
        raise ParameterError("bracket", bracket, "0 < low < high <= 1")
    target = float(check_range("target_slip", target_slip, 0.0, math.inf))
    if target >= case.U / 2.0:
        raise ParameterError("target_slip", target_slip, f"(0, U/2 = {case.U / 2.0:g})")
    cache: dict[float, PlaneShearSolution] = {}
    previous: list[PlaneShearSolution | None] = [None]

    def run(psi: float) -> PlaneShearSolution:
        if psi not in cache:
            sol = solve(
                dataclasses.replace(case, specularity=psi), n_points=n_points, initial=previous[0], **solve_kwargs
            )
            if not sol.converged:
                raise PlaneShearError(sol.status, f"at specularity {psi:g}: {sol.message}")
            cache[psi] = sol
            previous[0] = sol
        return cache[psi]

    def residual(log_psi: float) -> float:
        return run(math.exp(log_psi)).slip_velocity - target

    f_lo, f_hi = residual(math.log(lo)), residual(math.log(hi))
    if f_lo * f_hi > 0.0:
        raise ValueError(
            f"target slip {target:g} m/s is outside the slip range "
            f"[{run(hi).slip_velocity:g}, {run(lo).slip_velocity:g}] m/s of specularity in {bracket}"
        )
    log_psi = float(brentq(residual, math.log(lo), math.log(hi), xtol=xtol))
    psi = math.exp(log_psi)
    return psi, run(psi)
