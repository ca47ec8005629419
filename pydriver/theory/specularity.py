"""The specularity Psi that makes the plane-shear BVP give a measured wall slip (the DEM's).

The steady slip falls monotonically with Psi (docs/model.md 6.3). Psi is marched down from the top of its
bracket in steps of a factor 2, each solve started from the last (a continuation in Psi, which reaches small
Psi where a cold start at Psi = 0.01 stalls, as at phi_mean 0.35), until the slip passes the target; then
brentq on ln Psi inside that step, each solve from the nearest solved Psi. Separate from walls (the wall
conditions) and plane_shear_bvp (the solver that uses them), which it needs both of.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field

from scipy.optimize import brentq

from pydriver.theory.plane_shear_bvp import PlaneShearCase, PlaneShearError, PlaneShearSolution, solve
from pydriver.theory.validation import ParameterError, check_range
from pydriver.theory.walls import check_specularity

#: seconds of a first try of each start before the full time limit (most solves converge in well under it)
QUICK_LIMIT = 1.0
#: brentq's tolerance on ln Psi (Psi to 0.01 %: the cores move far less than the slip's own error moves them)
PSI_XTOL = 1e-4
#: the Psi bracket the march covers by default
BRACKET = (1e-3, 1.0)


def solve_from(
    case: PlaneShearCase,
    initial: PlaneShearSolution | None,
    time_limit: float,
    tol: float = 1e-8,
    n_points: int = 201,
) -> PlaneShearSolution:
    """The BVP's steady solution of `case`: from `initial` (a neighbour's solution) and from the uniform state
    (the solver's own continuation), each first within QUICK_LIMIT seconds, then within time_limit; the last
    try's solution if none converged."""
    starts = [initial, None] if initial is not None else [None]
    sol = None
    for limit in (QUICK_LIMIT, time_limit):
        for start in starts:
            sol = solve(case, n_points, tol, initial=start, time_limit=limit)
            if sol.converged:
                return sol
    assert sol is not None
    return sol


@dataclass
class SpecularityMarch:
    """Psi against slip for one plane-shear case (its own specularity ignored), solved by continuation in
    Psi within `bracket`, `time_limit` seconds for every solve of the march together (each solve gets at
    least 5 s). `anchors` keeps every converged solution by Psi: later roots (a slip's error band) and other
    models at the same Psi start from them."""

    case: PlaneShearCase
    bracket: tuple[float, float] = BRACKET
    time_limit: float = 120.0
    tol: float = 1e-8
    n_points: int = 201
    xtol: float = PSI_XTOL
    anchors: dict[float, PlaneShearSolution] = field(default_factory=dict)

    def __post_init__(self) -> None:
        lo, hi = (float(b) for b in self.bracket)
        check_specularity(lo)
        check_specularity(hi)
        if not 0.0 < lo < hi:
            raise ParameterError("bracket", self.bracket, "0 < low < high <= 1")
        self._deadline = time.monotonic() + self.time_limit

    def nearest(self, psi: float) -> PlaneShearSolution | None:
        """The converged solution at the Psi nearest psi (in ln Psi), None before any."""
        near = min(self.anchors, key=lambda p: abs(math.log(p / psi)), default=None)
        return None if near is None else self.anchors[near]

    def solution(self, psi: float) -> PlaneShearSolution:
        """The converged solution at psi, from the nearest one solved (PlaneShearError if it fails)."""
        if psi in self.anchors:
            return self.anchors[psi]
        left = max(5.0, self._deadline - time.monotonic())
        sol = solve_from(
            dataclasses.replace(self.case, specularity=psi), self.nearest(psi), left, self.tol, self.n_points
        )
        if not sol.converged:
            raise PlaneShearError(sol.status, f"{self.case.model.upper()} at Psi = {psi:.3g}: {sol.message}")
        self.anchors[psi] = sol
        return sol

    def psi_for(self, slip: float) -> float:
        """The Psi at which the slip is `slip` (m/s), marching down as far as needed; ValueError where the
        bracket does not reach it."""
        lowest, highest = (float(b) for b in self.bracket)
        psis = sorted(self.anchors)
        if not psis:
            psis = [highest]
            self.solution(highest)
        while self.anchors[psis[0]].slip_velocity < slip:  # the smallest Psi still slips too little: go lower
            if psis[0] <= lowest or time.monotonic() > self._deadline:
                raise ValueError(f"slip {slip:.3g} m/s not reached down to Psi = {psis[0]:.3g}")
            self.solution(psis[0] / 2)
            psis = sorted(self.anchors)
        if self.anchors[psis[-1]].slip_velocity > slip:
            raise ValueError(f"slip {slip:.3g} m/s exceeds the {self.case.model.upper()} slip at Psi = {psis[-1]:g}")
        lo = max(p for p in psis if self.anchors[p].slip_velocity >= slip)
        hi = min(p for p in psis if p > lo)

        def residual(log_psi: float) -> float:
            return float(self.solution(math.exp(log_psi)).slip_velocity) - slip

        return math.exp(float(brentq(residual, math.log(lo), math.log(hi), xtol=self.xtol)))


def fit_specularity(
    case: PlaneShearCase,
    target_slip: float,
    bracket: tuple[float, float] = BRACKET,
    xtol: float = PSI_XTOL,
    n_points: int = 201,
    time_limit: float = 120.0,
    tol: float = 1e-8,
) -> tuple[float, PlaneShearSolution]:
    """Specularity Psi for which the plane-shear BVP of `case` gives the wall slip |u_sl| = target_slip (m/s),
    by SpecularityMarch. Returns (psi, solution). Raises ValueError if the target slip is outside what the
    bracket reaches, and PlaneShearError (a RuntimeError) if a solve inside fails."""
    target = float(check_range("target_slip", target_slip, 0.0, math.inf))
    if target >= case.U / 2.0:
        raise ParameterError("target_slip", target_slip, f"(0, U/2 = {case.U / 2.0:g})")
    march = SpecularityMarch(case, bracket, time_limit, tol, n_points, xtol)
    psi = march.psi_for(target)
    return psi, march.anchors[psi]
