"""Steady 1D plane shear between Johnson-Jackson bumpy walls, by scipy's solve_bvp (docs/model.md sections 2, 4, 6).

The independent reference the OpenFOAM solver is tested against, and the continuum side of the paper's
Sec. IV.B (Figs. 7-10). See docs/plane-shear.md.

Geometry: y in [0, H], the wall at y=0 moves at -U/2, the one at y=H at +U/2, x (flow) periodic.
Steady, fully developed: p(phi, T) = P and sigma_xy = eta du/dy = S are uniform, and

    d/dy (kappa dT/dy + kappa_phi dphi/dy) + eta (du/dy)^2 - Gamma(phi, T) = 0,   (1/H) int phi dy = phi_mean.

Unknowns (y scaled by H, u by U, T by T_s = (U d/H)^2, stresses by rho T_s, fluxes by rho T_s U):
    u, T, phi, Q = kappa dT/dy + kappa_phi dphi/dy (= -q_y), M = (1/H) int_0^y phi dy;  parameter S.
    du/dy = S/eta
    dT/dy = Q/kappa_eff,        kappa_eff = kappa - kappa_phi (dp/dT)/(dp/dphi)
    dphi/dy = -(dp/dT)/(dp/dphi) dT/dy       (the differentiated p = const; P = p(phi(0), T(0)) follows)
    dQ/dy = Gamma - S^2/eta
    dM/dy = phi/H
Walls (inward normal +y at y=0, -y at y=H; u_sl = u - u_wall):
    y=0: S = F u_sl,   y=H: -S = F u_sl                          (momentum)
    heat flux INTO the medium = G - D, on the conductive flux kappa dT/dn alone ("conductive", MFIX's
    choice, default) or on the whole flux q ("total"):  y=0: kappa dT/dy = D - G (or Q = D - G),
    y=H: kappa dT/dy = G - D (or Q = G - D).
    M(0) = 0, M(H) = phi_mean.
domain="half" (default) solves y in [0, H/2] with the mirror conditions u = 0, Q = 0 (dT/dy = dphi/dy = 0)
at mid-height, and returns the full profile by symmetry (u odd, T and phi even about H/2);
domain="full" solves [0, H] with both walls (used to test the symmetry).

Closures come only from pydriver.theory.closures (one source of truth). dp/dT = p/T exactly (p = rho phi T p*(phi));
dp/dphi is a 4th-order central difference of the closure's pressure at fixed T.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import time
import warnings
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from scipy.integrate import solve_bvp
from scipy.optimize import brentq

from pydriver.theory import walls
from pydriver.theory.closures import K_FORMS, Granular, KForm, dissipation, ekt_dissipation, transport
from pydriver.theory.validation import (
    PHI_MAX,
    PHI_NEAR_PACKING,
    NearPackingWarning,
    ParameterError,
    check_positive,
    check_range,
    check_restitution,
)

Model = Literal["kt", "mkt", "ekt"]
EnergyBC = Literal["conductive", "total"]
Domain = Literal["half", "full"]
MODELS = ("kt", "mkt", "ekt")
ENERGY_BCS = ("conductive", "total")
DOMAINS = ("half", "full")

_PHI_FLOOR = 1e-6
_PHI_CEIL = PHI_MAX - 1e-7
_TORQUATO_SWITCH = 0.49


_DEADLINE = [math.inf]  # monotonic time after which solve_bvp is interrupted (set by solve's time_limit)


class _OutOfTime(RuntimeError):
    pass


class PlaneShearError(RuntimeError):
    """A plane-shear solve that did not produce a solution; .status is one of the PlaneShearSolution statuses."""

    def __init__(self, status: str, message: str):
        self.status = status
        super().__init__(f"[{status}] {message}")


@dataclass(frozen=True)
class PlaneShearCase:
    """One steady plane-shear case (SI units). Defaults: the paper's Table II, 7500 particles, e = 0.9."""

    # fmt: off
    mat: Granular = field(default_factory=Granular)
    model: Model = "kt"
    t_c: float = 0.0                 # contact (cutoff) time of MKT, s; must be > 0 for "mkt", 0 otherwise
    H: float = 0.2                   # gap, m
    U: float = 0.2                   # relative wall speed, m/s (walls at -U/2 and +U/2)
    phi_mean: float = 0.456          # (1/H) int phi dy
    specularity: float = 0.1         # Johnson-Jackson Psi
    e_wall: float | None = None      # particle-wall restitution; None: mat.e
    wall_form: walls.WallForm = "mfix"
    energy_bc: EnergyBC = "conductive"
    k_form: KForm = "exponential"
    # fmt: on

    def __post_init__(self) -> None:
        if self.model not in MODELS:
            raise ParameterError("model", self.model, "one of " + ", ".join(MODELS))
        if self.energy_bc not in ENERGY_BCS:
            raise ParameterError("energy_bc", self.energy_bc, "one of " + ", ".join(ENERGY_BCS))
        if self.wall_form not in walls.WALL_FORMS:
            raise ParameterError("wall_form", self.wall_form, "one of " + ", ".join(walls.WALL_FORMS))
        if self.k_form not in K_FORMS:
            raise ParameterError("k_form", self.k_form, "one of " + ", ".join(K_FORMS))
        check_positive("H", self.H)
        check_positive("U", self.U)
        check_range("phi_mean", self.phi_mean, 0.0, PHI_NEAR_PACKING)
        walls.check_specularity(self.specularity)
        if self.specularity <= 0.0:
            raise ParameterError("specularity", self.specularity, "(0, 1] (Psi = 0: no shear is transmitted)")
        check_restitution(self.wall_restitution, "e_wall")
        check_range("t_c", self.t_c, 0.0, math.inf, low_open=False)
        if self.model == "mkt" and self.t_c <= 0.0:
            raise ParameterError("t_c", self.t_c, "> 0 for model 'mkt' (t_c = 0 is KT)")
        if self.model != "mkt" and self.t_c != 0.0:
            raise ParameterError("t_c", self.t_c, "0 unless model = 'mkt'")

    @property
    def wall_restitution(self) -> float:
        return self.mat.e if self.e_wall is None else float(self.e_wall)

    @property
    def T_scale(self) -> float:
        """T_s = (U d / H)^2, the temperature scale of the nondimensional problem."""
        return (self.U * self.mat.d / self.H) ** 2


@dataclass
class PlaneShearSolution:
    """Steady plane-shear profile on [0, H]. Trust it only if converged is True (status "converged").

    status: "converged", "ill_posed" (kappa_eff <= 0 reached: mu_form "mfix" near packing), "near_packing"
    (phi reaches PHI_MAX), "no_steady_state" (e.g. MKT thermal runaway), "not_converged".
    When not converged the arrays hold the last iterate, for diagnosis only (never NaN: empty if not finite).
    """

    # fmt: off
    case: PlaneShearCase
    y: np.ndarray
    u: np.ndarray
    T: np.ndarray
    phi: np.ndarray
    P: float                 # uniform pressure, Pa
    S: float                 # uniform shear stress sigma_xy, Pa
    slip_velocity: float     # |u_sl| at either wall, m/s (u(0) + U/2)
    phi_core: float          # phi at mid-height
    T_core: float            # T at mid-height, m^2/s^2
    converged: bool
    residual: float          # max relative collocation residual of solve_bvp (its tol criterion)
    message: str
    status: str = "converged"
    energy_balance_error: float = math.nan   # |S U - int Gamma - D_0 - D_H - (J_0 - J_H)| / (S U)
    phi_crit: float = math.inf               # phi above which kappa_eff < 0 (inf: never below PHI_MAX)
    kappa_eff_min_ratio: float = math.nan    # min over y of kappa_eff/kappa
    n_nodes: int = 0
    Q: np.ndarray = field(default_factory=lambda: np.empty(0))   # kappa dT/dy + kappa_phi dphi/dy = -q_y, W/m^2
    M: np.ndarray = field(default_factory=lambda: np.empty(0))   # (1/H) int_0^y phi dy
    segments: tuple[str, ...] = ()           # branches of the segments solved (split at phi = 0.49, Torquato)
    sol: object = None                       # scipy's result on the solved (segmented, scaled) problem
    # fmt: on

    def raise_if_failed(self) -> PlaneShearSolution:
        if not self.converged:
            raise PlaneShearError(self.status, self.message)
        return self


# ------------------------------------------------------------------ closures at (phi, T)
def _gamma(phi: np.ndarray, T: np.ndarray, case: PlaneShearCase) -> np.ndarray:
    if case.model == "ekt":
        return ekt_dissipation(phi, T, case.mat, 0.0)
    return dissipation(phi, T, case.mat, case.t_c, case.k_form)


def _dphip_dphi(phi: np.ndarray, mat: Granular) -> np.ndarray:
    """d(phi p*)/dphi (p = rho phi T p*) by 4th-order finite differences of the closure's p*.

    Torquato's g0 has a kink at phi = 0.49: there the stencil is one-sided (forward at and above 0.49,
    backward below), so it never straddles the kink; Carnahan-Starling uses a central stencil.
    """
    phi = np.asarray(phi, dtype=float)

    def f(x: np.ndarray) -> np.ndarray:
        phip: np.ndarray = x * mat.coefficients(x).p_star
        return phip

    if mat.g0_form != "torquato":
        h = np.minimum.reduce([np.full_like(phi, 1e-4), (PHI_MAX - phi) / 40.0, phi / 10.0])
        central: np.ndarray = (8.0 * (f(phi + h) - f(phi - h)) - (f(phi + 2 * h) - f(phi - 2 * h))) / (12.0 * h)
        return central
    high = phi >= _TORQUATO_SWITCH
    h = np.where(high, np.minimum(1e-4, (PHI_MAX - phi) / 40.0), np.minimum(1e-4, phi / 10.0))
    s = np.where(high, 1.0, -1.0)
    f0, f1, f2, f3, f4 = (f(phi + s * k * h) for k in range(5))
    one_sided: np.ndarray = s * (-25.0 * f0 + 48.0 * f1 - 36.0 * f2 + 16.0 * f3 - 3.0 * f4) / (12.0 * h)
    return one_sided


@dataclass(frozen=True)
class _Local:
    eta: np.ndarray
    kappa: np.ndarray
    kappa_eff: np.ndarray
    dphi_dT: np.ndarray  # -(dp/dT)/(dp/dphi) at uniform pressure
    pressure: np.ndarray
    gamma: np.ndarray


def _local(phi: np.ndarray, T: np.ndarray, case: PlaneShearCase, mu_blend: float = 1.0) -> _Local:
    """Coefficients at (phi, T). mu_blend < 1 (continuation only, mu_form "mfix"): kappa_phi is the blend
    (1 - mu_blend) kappa_phi[gd99] + mu_blend kappa_phi[mfix] of the two closures (nothing else depends on mu_form)."""
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore", NearPackingWarning)
        tr = transport(phi, T, case.mat)
        kappa_phi = tr.phi_conductivity
        if mu_blend < 1.0 and case.mat.mu_form != "gd99":
            kp_gd = transport(phi, T, dataclasses.replace(case.mat, mu_form="gd99")).phi_conductivity
            kappa_phi = (1.0 - mu_blend) * kp_gd + mu_blend * kappa_phi
        # p = rho phi T p*(phi): dp/dT = p/T exactly, dp/dphi = rho T d(phi p*)/dphi
        dp_dT = tr.pressure / T
        dp_dphi = case.mat.rho * T * _dphip_dphi(phi, case.mat)
        gam = _gamma(phi, T, case)
    with np.errstate(all="ignore"):
        dphi_dT = -dp_dT / dp_dphi
        kappa_eff = tr.conductivity + kappa_phi * dphi_dT
    return _Local(tr.shear_viscosity, tr.conductivity, kappa_eff, dphi_dT, tr.pressure, gam)


@functools.lru_cache(maxsize=64)
def critical_phi(e: float, g0_form: str = "torquato", mu_form: str = "gd99") -> float:
    """Smallest phi in (0, PHI_MAX) where kappa_eff = kappa - kappa_phi (dp/dT)/(dp/dphi) changes sign.

    kappa_eff/kappa0 depends on (phi, e) only. Returns math.inf when kappa_eff > 0 up to PHI_MAX - 1e-4.
    """
    mat = Granular(e=e, g0_form=g0_form, mu_form=mu_form)  # type: ignore[arg-type]
    case = PlaneShearCase(mat=mat)

    def ratio(phi: float | np.ndarray) -> np.ndarray:
        loc = _local(np.atleast_1d(phi), np.ones(np.size(phi)), case)
        r: np.ndarray = loc.kappa_eff / loc.kappa
        return r

    grid = np.linspace(0.01, PHI_MAX - 1e-4, 2000)
    r = ratio(grid)
    bad = np.nonzero(r <= 0.0)[0]
    if bad.size == 0:
        return math.inf
    i = bad[0]
    if i == 0:
        return float(grid[0])
    return float(brentq(lambda x: float(ratio(x)[0]), grid[i - 1], grid[i], xtol=1e-12))


# ------------------------------------------------------------------ the BVP on segments
class _Problem:
    """The scaled BVP on K+1 segments separated by the points where phi crosses Torquato's switch 0.49.

    g0 (Torquato) has a kink at 0.49, so phi(y) has a kink in slope where it crosses it; collocation
    across it stalls. Each segment is mapped to xi in [0, 1]; the interface positions are parameters,
    fixed by phi = 0.49 there, with continuity of all five unknowns. A "low" segment evaluates the
    closures with the Carnahan-Starling g0 (identical to Torquato's below 0.49), a "high" one with
    Torquato's dense branch (phi clipped to >= 0.49 in the iterates).
    """

    def __init__(
        self, case: PlaneShearCase, domain: Domain, branches: tuple[str, ...] = ("any",), mu_blend: float = 1.0
    ):
        self.case = case
        self.mu_blend = mu_blend
        self.domain = domain
        self.branches = branches
        self.K = len(branches) - 1
        self.Ts = case.T_scale
        self.Ss = case.mat.rho * self.Ts
        self.Qs = self.Ss * case.U
        self.y_end = 0.5 if domain == "half" else 1.0
        low_mat = (
            dataclasses.replace(case.mat, g0_form="carnahan-starling") if case.mat.g0_form == "torquato" else case.mat
        )
        self.seg_case = tuple(dataclasses.replace(case, mat=low_mat) if b == "low" else case for b in branches)

    def bounds(self, p: np.ndarray) -> tuple[list[float], list[float]]:
        cuts = [0.0, *list(np.asarray(p[1:], dtype=float)), self.y_end]
        return cuts[:-1], cuts[1:]

    def state(self, Yk: np.ndarray, k: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        c = self.case
        u = c.U * Yk[0]
        T = np.maximum(self.Ts * Yk[1], 1e-12 * self.Ts)
        phi = np.clip(Yk[2], _PHI_FLOOR, _PHI_CEIL)
        if self.branches[k] == "low":
            phi = np.minimum(phi, _TORQUATO_SWITCH)
        elif self.branches[k] == "high":
            phi = np.maximum(phi, _TORQUATO_SWITCH)
        return u, T, phi, self.Qs * Yk[3]

    def _rhs(self, Yk: np.ndarray, S: float, k: int) -> np.ndarray:
        c = self.case
        _, T, phi, Q = self.state(Yk, k)
        loc = _local(phi, T, self.seg_case[k], self.mu_blend)
        keff = np.maximum(loc.kappa_eff, 1e-6 * loc.kappa)  # kept finite; ill-posedness is flagged after
        dTdy = Q / keff
        dY = np.empty_like(Yk)
        dY[0] = c.H / c.U * S / loc.eta
        dY[1] = c.H / self.Ts * dTdy
        dY[2] = c.H * loc.dphi_dT * dTdy
        dY[3] = c.H / self.Qs * (loc.gamma - S * S / loc.eta)
        dY[4] = np.clip(Yk[2], _PHI_FLOOR, _PHI_CEIL)
        return dY

    def fun(self, x: np.ndarray, Y: np.ndarray, p: np.ndarray) -> np.ndarray:
        if time.monotonic() > _DEADLINE[0]:
            raise _OutOfTime("time limit of solve() reached")
        S = self.Ss * p[0]
        a, b = self.bounds(p)
        out = np.empty_like(Y)
        for k in range(self.K + 1):
            out[5 * k : 5 * k + 5] = (b[k] - a[k]) * self._rhs(Y[5 * k : 5 * k + 5], S, k)
        return out

    def wall_terms(self, Yw: np.ndarray, u_wall: float, k: int) -> tuple[float, float, float]:
        c = self.seg_case[k]
        u, T, phi, Q = self.state(Yw[:, None], k)
        loc = _local(phi, T, c, self.mu_blend)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", NearPackingWarning)
            usl = u - u_wall
            F = walls.friction_coefficient(phi, T, c.mat, c.specularity, c.wall_form)
            D = walls.wall_dissipation(phi, T, c.mat, c.wall_restitution, c.wall_form)
        G = F * usl**2
        Qbc = Q if c.energy_bc == "total" else Q * loc.kappa / np.maximum(loc.kappa_eff, 1e-6 * loc.kappa)
        return float(F[0] * usl[0]), float(Qbc[0]), float(G[0] - D[0])

    def bc(self, Ya: np.ndarray, Yb: np.ndarray, p: np.ndarray) -> np.ndarray:
        c = self.case
        S = self.Ss * p[0]
        K = self.K
        Y0, YE = Ya[0:5], Yb[5 * K : 5 * K + 5]
        Fu0, Q0, net0 = self.wall_terms(Y0, -0.5 * c.U, 0)
        res = [Y0[4], (S - Fu0) / self.Ss, (Q0 + net0) / self.Qs]  # flux into medium at y=0: -Q0 = G - D
        if self.domain == "half":
            res += [YE[4] - 0.5 * c.phi_mean, YE[0], YE[3]]
        else:
            FuH, QH, netH = self.wall_terms(YE, 0.5 * c.U, K)
            res += [YE[4] - c.phi_mean, (-S - FuH) / self.Ss, (QH - netH) / self.Qs]  # into medium at H: Q = G - D
        for k in range(K):
            res += list(Yb[5 * k : 5 * k + 5] - Ya[5 * k + 5 : 5 * k + 10])
            res.append(Yb[5 * k + 2] - _TORQUATO_SWITCH)
        return np.array(res)

    # ---- the solution as functions of the scaled position yhat in [0, y_end]
    def evaluate(self, res: Any, yhat: np.ndarray) -> np.ndarray:
        yhat = np.asarray(yhat, dtype=float)
        a, b = self.bounds(res.p)
        out = np.empty((5, yhat.size))
        k_of = np.clip(np.searchsorted(np.asarray(b), yhat, side="left"), 0, self.K)
        for k in range(self.K + 1):
            m = k_of == k
            if np.any(m):
                xi = (yhat[m] - a[k]) / (b[k] - a[k])
                out[:, m] = res.sol(xi)[5 * k : 5 * k + 5]
        return out

    def nodes(self, res: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(yhat, Y, segment index) at the collocation nodes, interfaces kept once."""
        a, b = self.bounds(res.p)
        ys, Ys, ks = [], [], []
        for k in range(self.K + 1):
            sl = slice(0, None) if k == 0 else slice(1, None)
            ys.append((a[k] + (b[k] - a[k]) * res.x)[sl])
            Ys.append(res.y[5 * k : 5 * k + 5, sl])
            ks.append(np.full(ys[-1].size, k))
        return np.concatenate(ys), np.concatenate(Ys, axis=1), np.concatenate(ks)

    def physical(self, Y: np.ndarray, ks: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        u, T, phi, Q = (np.empty(Y.shape[1]) for _ in range(4))
        for k in range(self.K + 1):
            m = ks == k
            u[m], T[m], phi[m], Q[m] = self.state(Y[:, m], k)
        return u, T, phi, Q


def uniform_guess(case: PlaneShearCase) -> tuple[float, float, float]:
    """The uniform-state estimate: phi = phi_mean, homogeneous-shear T, JJ slip. Returns (gammadot, T, u_slip).

    Exact steady solution of KT when the wall heat balance G = D holds (see tests): eta gammadot = F u_sl
    gives u_sl = lambda gammadot with lambda = eta/F (T-independent), gammadot = U/(H + 2 lambda), and
    Gamma(T) = eta(T) gammadot^2 fixes T (KT: both sides scale as T^1.5 and T^0.5).
    """
    phi = np.atleast_1d(case.phi_mean)
    one = np.atleast_1d(1.0)
    tr = transport(phi, one, case.mat)
    F1 = walls.friction_coefficient(phi, one, case.mat, case.specularity, case.wall_form)
    lam = float(tr.shear_viscosity[0] / F1[0])
    gd = case.U / (case.H + 2.0 * lam)
    g1 = float(tr.dissipation_kt[0])
    usl = lam * gd
    if g1 > 0:
        T = gd**2 * float(tr.shear_viscosity[0]) / g1
    elif case.wall_restitution < 1.0:  # elastic particles: the walls' G = D sets T
        T = (2.0 / 3.0) * case.specularity * usl**2 / (1.0 - case.wall_restitution**2)
    else:
        T = (gd * case.mat.d) ** 2
    return gd, T, usl


@dataclass
class _Guess:
    """A guess as a function of yhat (physical-scaled rows u/U, T/T_s, phi, Q/Q_s, M) plus S."""

    yhat: np.ndarray
    Y: np.ndarray
    S: float  # Pa
    from_solution: bool = False  # True: keep its nodes in the new mesh (steep layers stay resolved)
    xi: np.ndarray | None = None  # the segment mesh of the solve it came from
    n_segments: int = 0


def _uniform_guess(case: PlaneShearCase, domain: Domain, n_points: int) -> _Guess:
    gd, T, usl = uniform_guess(case)
    x = np.linspace(0.0, 0.5 if domain == "half" else 1.0, n_points)
    Y = np.zeros((5, n_points))
    Y[0] = (-0.5 * case.U + usl + gd * case.H * x) / case.U
    Y[1] = T / case.T_scale
    Y[2] = case.phi_mean
    Y[4] = case.phi_mean * x
    S = float(transport(np.atleast_1d(case.phi_mean), np.atleast_1d(T), case.mat).shear_viscosity[0]) * gd
    return _Guess(x, Y, S)


def _guess_from(prev: PlaneShearSolution, case: PlaneShearCase, domain: Domain) -> _Guess:
    """A previous solution re-expressed in the scales of `case` (phi shifted to the new phi_mean)."""
    pc = prev.case
    if domain == "half":
        m = prev.y <= 0.5 * pc.H * (1 + 1e-12)
    else:
        m = np.ones(prev.y.size, dtype=bool)
    yhat = prev.y[m] / pc.H
    Y = np.empty((5, yhat.size))
    Y[0] = prev.u[m] / case.U
    Y[1] = prev.T[m] / case.T_scale
    shift = case.phi_mean - pc.phi_mean
    Y[2] = np.clip(prev.phi[m] + shift, _PHI_FLOOR, 0.63)
    Y[3] = prev.Q[m] / (case.mat.rho * case.T_scale * case.U)
    Y[4] = prev.M[m] + shift * yhat
    xi = prev.sol.x if prev.sol is not None and hasattr(prev.sol, "x") else None
    return _Guess(yhat, Y, prev.S * (case.U / pc.U) ** 2, from_solution=True, xi=xi, n_segments=len(prev.segments))


def _branches_for(guess: _Guess, mat: Granular) -> tuple[tuple[str, ...], list[float]]:
    """Segments (branches, interface positions) from the crossings of phi = 0.49 in the guess."""
    if mat.g0_form != "torquato":
        return ("any",), []
    phi = guess.Y[2]
    side = phi >= _TORQUATO_SWITCH
    idx = np.nonzero(side[1:] != side[:-1])[0]
    cuts: list[float] = []
    for i in idx:
        y0, y1, f0, f1 = guess.yhat[i], guess.yhat[i + 1], phi[i] - _TORQUATO_SWITCH, phi[i + 1] - _TORQUATO_SWITCH
        cuts.append(float(y0 - f0 * (y1 - y0) / (f1 - f0)) if f1 != f0 else float(y0))
    # a crossing within a hair of an end or another crossing is dropped (its segment would be empty)
    kept: list[float] = []
    last = 0.0
    end = guess.yhat[-1]
    for c_ in cuts:
        if c_ - last > 1e-4 * end and end - c_ > 1e-4 * end:
            kept.append(c_)
            last = c_
    branches: list[str] = []
    cur = bool(side[0])
    for _ in range(len(kept) + 1):
        branches.append("high" if cur else "low")
        cur = not cur
    if len(kept) != len(cuts) or not kept or len(kept) > 4:
        # no crossing, or a garbage (oscillating) guess: one segment (also bounds the memory of the solve)
        return ("any",), []
    return tuple(branches), kept


def _mesh_for(
    guess: _Guess, prob: _Problem, cuts: list[float], n_points: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """solve_bvp's (x, Y, p) for the segmented problem, interpolating the guess onto each segment.

    The common mesh xi in [0, 1] is uniform, plus (for a guess from a solution) the guess's own nodes mapped
    into every segment, so that steep layers of the previous solution stay resolved.
    """
    K = prob.K
    p = np.array([guess.S / prob.Ss, *cuts])
    a, b = prob.bounds(p)
    xi = np.linspace(0.0, 1.0, max(n_points // (K + 1), 21))
    if guess.from_solution and guess.xi is not None and guess.n_segments == K + 1:
        xi = guess.xi
        if xi.size > 2 * n_points:  # thin by index: keeps the adapted relative density, not the node count
            xi = xi[np.unique(np.round(np.linspace(0, xi.size - 1, 2 * n_points)).astype(int))]
    elif guess.from_solution:
        parts = [xi]
        for k in range(K + 1):
            inside = (guess.yhat > a[k]) & (guess.yhat < b[k])
            parts.append((guess.yhat[inside] - a[k]) / (b[k] - a[k]))
        xi = np.unique(np.concatenate(parts))
        xi = xi[np.concatenate([[True], np.diff(xi) > 1e-12])]
    Y = np.empty((5 * (K + 1), xi.size))
    for k in range(K + 1):
        yk = a[k] + (b[k] - a[k]) * xi
        for r in range(5):
            Y[5 * k + r] = np.interp(yk, guess.yhat, guess.Y[r])
        if prob.branches[k] == "low":
            Y[5 * k + 2] = np.minimum(Y[5 * k + 2], _TORQUATO_SWITCH)
        elif prob.branches[k] == "high":
            Y[5 * k + 2] = np.maximum(Y[5 * k + 2], _TORQUATO_SWITCH)
    return xi, Y, p


def _guess_from_result(prob: _Problem, res: Any) -> _Guess:
    yhat, Y, ks = prob.nodes(res)
    G = Y.copy()
    G[2] = np.clip(G[2], _PHI_FLOOR, 0.63)
    G[1] = np.maximum(G[1], 1e-12)
    return _Guess(yhat, G, float(prob.Ss * res.p[0]), from_solution=True, xi=res.x, n_segments=prob.K + 1)


def _consistent(prob: _Problem, res: Any) -> bool:
    """Each segment stays on its side of phi = 0.49 (else the segmentation is redone)."""
    for k, br in enumerate(prob.branches):
        phi = res.y[5 * k + 2]
        if br == "low" and np.max(phi) > _TORQUATO_SWITCH + 1e-9:
            return False
        if br == "high" and np.min(phi) < _TORQUATO_SWITCH - 1e-9:
            return False
    a, b = prob.bounds(res.p)
    return all(bk > ak for ak, bk in zip(a, b))


def _run_bvp(prob: _Problem, guess: _Guess, cuts: list[float], n_points: int, tol: float, max_nodes: int) -> Any:
    """scipy's solve_bvp result (scipy ships no types: Any), or None when the solve raised."""
    x, Y, p = _mesh_for(guess, prob, cuts, n_points)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        try:
            return solve_bvp(prob.fun, prob.bc, x, Y, p=p, tol=tol, bc_tol=tol, max_nodes=max_nodes)
        except (
            ParameterError,
            ValueError,
            FloatingPointError,
            ArithmeticError,
            MemoryError,
            np.linalg.LinAlgError,
            RuntimeError,
        ):
            return None  # a diverged iterate (closure refused it, or the sparse LU failed): a failed try


def _attempt(
    case: PlaneShearCase,
    domain: Domain,
    guess: _Guess,
    tol: float,
    max_nodes: int,
    n_points: int,
    phi_crit: float,
    coarse_first: bool,
    mu_blend: float = 1.0,
) -> PlaneShearSolution | None:
    """Segment, solve, re-segment if the crossings moved; returns a packaged solution or None."""
    last = None
    if coarse_first:
        # Collocation across the kink at phi = 0.49 stalls near 1e-3. The coarse pass solves a regularised
        # problem instead: closures frozen at phi = 0.49 above it ("low" branch, Carnahan-Starling g0),
        # which is smooth, converges from the uniform state and locates the crossings well enough.
        coarse: tuple[str, ...] = ("low",) if case.mat.g0_form == "torquato" else ("any",)
        prob = _Problem(case, domain, coarse, mu_blend)
        res = _run_bvp(prob, guess, [], n_points, max(tol, 1e-4), min(max_nodes, 5000))
        if res is not None and np.all(np.isfinite(res.y)) and np.all(np.isfinite(res.p)):
            guess = _guess_from_result(prob, res)
    for _ in range(3):
        branches, cuts = _branches_for(guess, case.mat)
        prob = _Problem(case, domain, branches, mu_blend)
        res = _run_bvp(prob, guess, cuts, n_points, tol, max_nodes)
        if res is None or not (np.all(np.isfinite(res.y)) and np.all(np.isfinite(res.p))):
            break
        last = (prob, res)
        if res.success and _consistent(prob, res):
            break
        if not res.success and not np.max(res.rms_residuals) < 1.0:
            break  # diverged: fail fast, the continuation takes a smaller step
        guess = _guess_from_result(prob, res)
    if last is None:
        return None
    return _package(case, domain, last[1], last[0], tol, phi_crit)


def _package(
    case: PlaneShearCase, domain: Domain, res: Any, prob: _Problem, tol: float, phi_crit: float
) -> PlaneShearSolution:
    """Turn scipy's result into a PlaneShearSolution with the physical checks."""
    yhat, Y, ks = prob.nodes(res)
    u, T, phi, Q = prob.physical(Y, ks)
    S = float(prob.Ss * res.p[0])
    residual = float(np.max(res.rms_residuals)) if res.rms_residuals is not None else math.inf
    y = case.H * yhat
    M = Y[4]
    if domain == "half":
        y_full = np.concatenate([y, case.H - y[-2::-1]])
        u_full = np.concatenate([u, -u[-2::-1]])
        T_full = np.concatenate([T, T[-2::-1]])
        phi_full = np.concatenate([phi, phi[-2::-1]])
        Q_full = np.concatenate([Q, -Q[-2::-1]])
        M_full = np.concatenate([M, case.phi_mean - M[-2::-1]])
        T_core, phi_core = float(T[-1]), float(phi[-1])
    else:
        y_full, u_full, T_full, phi_full, Q_full, M_full = y, u, T, phi, Q, M
        mid = prob.evaluate(res, np.array([0.5]))[:, 0]
        T_core, phi_core = float(mid[1] * prob.Ts), float(mid[2])
    status, msgs = "converged", []
    locs = []
    for k in range(prob.K + 1):
        _, T_k, phi_k, _ = prob.state(Y[:, ks == k], k)
        locs.append(_local(phi_k, T_k, prob.seg_case[k], prob.mu_blend))
    keff_ratio = float(min(np.min(lc.kappa_eff / lc.kappa) for lc in locs))
    pressure = np.concatenate([lc.pressure for lc in locs])
    if not res.success:
        status = "not_converged"
        msgs.append(f"solve_bvp: {res.message} (max residual {residual:.2e})")
    elif not _consistent(prob, res):
        status = "not_converged"
        msgs.append("the segmentation at phi = 0.49 did not settle")
    if res.success and (keff_ratio <= 1e-5 or (prob.mu_blend >= 1.0 and np.max(phi) >= phi_crit)):
        status = "ill_posed"
        msgs.append(
            f"effective conductivity at uniform pressure kappa_eff = kappa - kappa_phi (dp/dT)/(dp/dphi) "
            f"reaches {keff_ratio:.3g} kappa (max phi in profile {np.max(phi):.4f}; kappa_eff < 0 above "
            f"phi_crit = {phi_crit:.4f} for e = {case.mat.e}, mu_form '{case.mat.mu_form}'): the steady "
            f"problem is ill-posed there"
        )
    if np.max(Y[2]) >= _PHI_CEIL:
        status = "near_packing" if status == "converged" else status
        msgs.append(f"phi reaches random close packing {PHI_MAX}")
    if np.min(Y[1]) <= 0.0:
        status = "not_converged" if status == "converged" else status
        msgs.append("T <= 0 in the iterate")
    prel = float(np.ptp(pressure) / np.mean(pressure))
    if status == "converged" and prel > 1e-6:
        status = "not_converged"
        msgs.append(f"pressure not uniform: relative spread {prel:.2e}")
    converged = status == "converged"
    eb = energy_balance_error(case, u_full, T_full, phi_full, Q_full, S, res, prob, domain)
    if converged:
        msgs.insert(
            0,
            f"converged on {res.x.size} x {prob.K + 1} segment nodes, residual {residual:.2e}, "
            f"energy balance error {eb:.1e}",
        )
        if np.max(phi) > PHI_NEAR_PACKING:
            msgs.append(f"note: phi reaches {np.max(phi):.4f} > {PHI_NEAR_PACKING} (near packing)")
    if not converged and not residual < 1e-3:
        msgs.append("iterate diverged: profiles discarded")
        return dataclasses.replace(_failure(case, status, "; ".join(msgs)), residual=residual, phi_crit=phi_crit)
    return PlaneShearSolution(
        case=case,
        y=y_full,
        u=u_full,
        T=T_full,
        phi=phi_full,
        P=float(np.mean(pressure)),
        S=S,
        slip_velocity=float(u_full[0] + 0.5 * case.U),
        phi_core=phi_core,
        T_core=T_core,
        converged=converged,
        residual=residual,
        message="; ".join(msgs),
        status=status,
        energy_balance_error=eb,
        phi_crit=phi_crit,
        kappa_eff_min_ratio=keff_ratio,
        n_nodes=int(y_full.size),
        Q=Q_full,
        M=M_full,
        segments=prob.branches,
        sol=res,
    )


def energy_balance_error(
    case: PlaneShearCase,
    u: np.ndarray,
    T: np.ndarray,
    phi: np.ndarray,
    Q: np.ndarray,
    S: float,
    res: Any,
    prob: _Problem,
    domain: Domain,
) -> float:
    """Relative error of the exact global balance  S U = int_0^H Gamma dy + D_0 + D_H + (J_0 - J_H).

    Derivation: integrate dQ/dy = Gamma - S du/dy over [0, H]: Q(H) - Q(0) = int Gamma - S (u(H) - u(0)).
    The walls give Q(0) = D_0 - G_0 + J_0, Q(H) = G_H - D_H + J_H, with J = kappa_phi dphi/dy the part of
    Q the "conductive" condition leaves out (J = 0 for "total"), and G = F u_sl^2 = S |u_sl| (momentum BC).
    Since U = (u(H) - u(0)) + |u_sl,0| + |u_sl,H|, the wall work S U = int Gamma + D_0 + D_H + J_0 - J_H.
    Gamma is recomputed from the closures on the BVP's interpolant, Gauss-Legendre on 256 x 16 points.
    """
    c = case
    xg, wg = np.polynomial.legendre.leggauss(16)
    edges = np.linspace(0.0, prob.y_end, 257)
    a, b = edges[:-1, None], edges[1:, None]
    xs = (0.5 * (b - a) * xg[None, :] + 0.5 * (a + b)).ravel()
    ws = (0.5 * (b - a) * wg[None, :]).ravel()
    Ys = prob.evaluate(res, xs)
    Ts = np.maximum(Ys[1] * prob.Ts, 1e-300)
    phis = np.clip(Ys[2], _PHI_FLOOR, _PHI_CEIL)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NearPackingWarning)
        gam = _gamma(phis, Ts, c)
        int_gamma = float(np.sum(ws * gam)) * c.H * (2.0 if domain == "half" else 1.0)
        D0 = float(walls.wall_dissipation(phi[0], T[0], c.mat, c.wall_restitution, c.wall_form))
        DH = float(walls.wall_dissipation(phi[-1], T[-1], c.mat, c.wall_restitution, c.wall_form))

    def J(i: int, k: int) -> float:
        if c.energy_bc == "total":
            return 0.0
        loc = _local(np.atleast_1d(phi[i]), np.atleast_1d(T[i]), prob.seg_case[k], prob.mu_blend)
        return float(Q[i] - loc.kappa[0] * Q[i] / loc.kappa_eff[0])

    J0 = J(0, 0)
    JH = J(-1, prob.K) if domain == "full" else -J0
    work = S * c.U
    return abs(work - int_gamma - D0 - DH - (J0 - JH)) / abs(work)


def solve(
    case: PlaneShearCase,
    n_points: int = 201,
    tol: float = 1e-8,
    domain: Domain = "half",
    max_nodes: int = 50000,
    initial: PlaneShearSolution | None = None,
    continuation: bool = True,
    max_steps: int = 80,
    time_limit: float = 120.0,
) -> PlaneShearSolution:
    """Steady plane shear for `case`; see _solve (this wrapper enforces time_limit inside solve_bvp too)."""
    saved = _DEADLINE[0]
    _DEADLINE[0] = min(saved, time.monotonic() + time_limit + 5.0)
    try:
        return _solve(case, n_points, tol, domain, max_nodes, initial, continuation, max_steps, time_limit)
    finally:
        _DEADLINE[0] = saved


def _solve(
    case: PlaneShearCase,
    n_points: int = 201,
    tol: float = 1e-8,
    domain: Domain = "half",
    max_nodes: int = 50000,
    initial: PlaneShearSolution | None = None,
    continuation: bool = True,
    max_steps: int = 80,
    time_limit: float = 120.0,
) -> PlaneShearSolution:
    """Steady plane shear for `case`. Returns a PlaneShearSolution; check .converged (or .raise_if_failed()).

    Strategy: (1) from `initial` (a previous solution, re-scaled), else (2) from the uniform state (after
    a coarse pre-solve), skipped for mu_form "mfix"; (3) if that fails, continuation from an easy case:
    KT (t_c = 0), mu_form "gd99", phi_mean = min(phi_mean, 0.3); phi_mean is marched to the target, then
    kappa_phi blended from the gd99 to the mfix closure (mu_form "mfix" only), then t_c marched up (MKT),
    each in adaptive steps (doubled on success, halved on failure).
    tol is solve_bvp's relative collocation tolerance (also used on the boundary conditions).
    Continuation stages use at most 10000 nodes; the whole call stops after time_limit seconds.
    A continuation that stalls with the core near the sign change of kappa_eff (min kappa_eff/kappa < 0.2 at the
    last converged stage, or its core within 0.01 of phi_crit) is reported "ill_posed".
    `initial` may also be the converged gd99-KT solution of the same case: the continuation then starts there.
    """
    t_start = time.monotonic()
    if domain not in DOMAINS:
        raise ParameterError("domain", domain, "one of " + ", ".join(DOMAINS))
    if n_points < 11:
        raise ParameterError("n_points", n_points, ">= 11")
    phi_crit = critical_phi(float(case.mat.e), case.mat.g0_form, case.mat.mu_form)
    stage_nodes = min(max_nodes, 5000)

    def try_from(
        c: PlaneShearCase, start: PlaneShearSolution | None, nodes: int = max_nodes, blend: float = 1.0
    ) -> PlaneShearSolution | None:
        pc = critical_phi(float(c.mat.e), c.mat.g0_form, c.mat.mu_form)  # of the stage's own closure
        if start is None:
            return _attempt(
                c,
                domain,
                _uniform_guess(c, domain, n_points),
                tol,
                nodes,
                n_points,
                pc,
                coarse_first=True,
                mu_blend=blend,
            )
        return _attempt(
            c, domain, _guess_from(start, c, domain), tol, nodes, n_points, pc, coarse_first=False, mu_blend=blend
        )

    if domain == "full" and (initial is None or not initial.y.size):
        # the half-domain problem is the robust one: its mirrored solution starts the full-domain solve
        half = solve(case, n_points, tol, "half", max_nodes, None, continuation, max_steps, time_limit)
        if half.converged:
            initial = half
    tried: list[PlaneShearSolution | None] = []
    if initial is not None and initial.y.size:
        tried.append(try_from(case, initial, stage_nodes if continuation else max_nodes))
        if tried[-1] is not None and tried[-1].converged:
            return tried[-1]
    if case.mat.mu_form == "gd99" or not continuation:
        tried.append(try_from(case, None, stage_nodes if continuation else max_nodes))
        if tried[-1] is not None and tried[-1].converged:
            return tried[-1]
    if not continuation:
        fails = [t for t in tried if t is not None]
        return fails[-1] if fails else _failure(case, "not_converged", "solve_bvp raised on every try")

    phi0 = min(case.phi_mean, 0.3)
    psi0 = max(case.specularity, 0.1)
    mfix = case.mat.mu_form != "gd99"
    gd_mat = dataclasses.replace(case.mat, mu_form="gd99")

    def stage(knob: str, s: float) -> tuple[PlaneShearCase, float]:
        """(case, blend) of a stage: knob "psi" (gd99, KT, phi0, log-Psi marched from psi0), "phi" (gd99, KT),
        "mu" (KT, blend s), "tc" (t_c = s t_c)."""
        if knob == "psi":
            c = dataclasses.replace(
                case,
                mat=gd_mat,
                model="kt" if case.model == "mkt" else case.model,
                t_c=0.0,
                phi_mean=phi0,
                specularity=psi0 * (case.specularity / psi0) ** s,
            )
            return c, 1.0
        if knob == "phi":
            c = dataclasses.replace(
                case,
                mat=gd_mat,
                model="kt" if case.model == "mkt" else case.model,
                t_c=0.0,
                phi_mean=phi0 + s * (case.phi_mean - phi0),
            )
            return c, 1.0
        if knob == "mu":
            c = dataclasses.replace(case, model="kt" if case.model == "mkt" else case.model, t_c=0.0)
            return c, s
        return dataclasses.replace(case, t_c=case.t_c * s), 1.0

    knobs = (
        (["psi"] if psi0 != case.specularity else [])
        + ["phi"]
        + (["mu"] if mfix else [])
        + (["tc"] if case.model == "mkt" else [])
    )
    b0 = 1.0
    current: PlaneShearSolution | None
    if initial is not None and initial.converged and initial.case == stage("phi", 1.0)[0]:
        current = initial  # e.g. the gd99 KT solution of the same case: march only mu and t_c from it
        knobs = [k for k in knobs if k not in ("psi", "phi")]
    else:
        c0, b0 = stage("psi", 0.0)
        current = try_from(c0, None, stage_nodes, b0)
    if current is None or not current.converged:
        return current if current is not None else _failure(case, "not_converged", "the continuation start failed")
    steps, trial, blend = 0, None, b0
    for knob in knobs:
        s = 1.0 if (knob == "phi" and phi0 == case.phi_mean) else 0.0
        ds = 0.25
        while s < 1.0:
            steps += 1
            out_of_time = time.monotonic() - t_start > time_limit
            if steps > max_steps or ds < 1e-3 or out_of_time:
                return _stalled(case, current, trial, knob, s, phi_crit, out_of_time, time_limit)
            s_try = min(1.0, s + ds)
            c_try, b_try = stage(knob, s_try)
            trial = try_from(c_try, current, stage_nodes, b_try)
            if trial is not None and trial.converged:
                current, s, blend = trial, s_try, b_try
                ds = min(2.0 * ds, 0.5)
            else:
                ds *= 0.5
    if current.case == case and blend >= 1.0:
        return current
    final = try_from(case, current)  # the target, full node budget
    if final is not None and final.converged:
        return final
    why = final.message if final is not None else "solve_bvp raised"
    return _with_message(
        current,
        case,
        final.status if final is not None else "not_converged",
        f"the final solve from the last continuation stage failed: {why}",
    )


def _stalled(
    case: PlaneShearCase,
    current: PlaneShearSolution,
    trial: PlaneShearSolution | None,
    knob: str,
    s: float,
    phi_crit: float,
    out_of_time: bool,
    time_limit: float,
) -> PlaneShearSolution:
    last = trial.message if trial is not None else "solve_bvp raised"
    status = trial.status if trial is not None and trial.status != "converged" else "not_converged"
    why = f"time limit {time_limit:g} s" if out_of_time else "step too small"
    name = {"psi": "specularity", "phi": "phi_mean", "mu": "the gd99 -> mfix blend of kappa_phi", "tc": "t_c"}[knob]
    msg = (
        f"continuation in {name} stalled ({why}) at fraction {s:.4f} (phi_mean {current.case.phi_mean:.4f}, "
        f"t_c {current.case.t_c:g}, max phi {np.max(current.phi):.4f}); last try: {last}"
    )
    near = current.kappa_eff_min_ratio < 0.2 or (
        current.case.mat.mu_form == case.mat.mu_form and np.max(current.phi) > phi_crit - 0.01
    )
    if status in ("not_converged", "ill_posed") and near:
        status = "ill_posed"
        msg = (
            f"no steady solution: the core approaches phi_crit = {phi_crit:.4f} where the effective conductivity "
            f"at uniform pressure kappa_eff = kappa - kappa_phi (dp/dT)/(dp/dphi) changes sign (e = {case.mat.e}, "
            f"mu_form '{case.mat.mu_form}'; min kappa_eff/kappa {current.kappa_eff_min_ratio:.3g} at the last "
            f"converged stage): the steady problem is ill-posed beyond it. " + msg
        )
    elif knob == "tc" and status == "not_converged":
        status = "no_steady_state"
        msg += (
            "; with MKT this is the signature of thermal runaway (dissipation ~ T^1.5 exp(-b sqrt T) "
            "cannot balance the heating)"
        )
    return _with_message(current, case, status, msg)


def _failure(case: PlaneShearCase, status: str, message: str) -> PlaneShearSolution:
    e = np.empty(0)
    return PlaneShearSolution(
        case=case,
        y=e,
        u=e,
        T=e,
        phi=e,
        P=math.nan,
        S=math.nan,
        slip_velocity=math.nan,
        phi_core=math.nan,
        T_core=math.nan,
        converged=False,
        residual=math.inf,
        message=message,
        status=status,
    )


def _with_message(last: PlaneShearSolution, case: PlaneShearCase, status: str, message: str) -> PlaneShearSolution:
    """A failure for `case`, carrying the last converged stage's profile (labelled) for diagnosis."""
    return dataclasses.replace(
        last,
        case=case,
        converged=False,
        status=status,
        message=f"{message} [arrays: last converged continuation stage, phi_mean "
        f"{last.case.phi_mean:.4f}, t_c {last.case.t_c:g}]",
    )


__all__ = [
    "PlaneShearCase",
    "PlaneShearSolution",
    "PlaneShearError",
    "solve",
    "critical_phi",
    "uniform_guess",
    "energy_balance_error",
    "MODELS",
    "ENERGY_BCS",
    "DOMAINS",
]


def _table(argv: list[str] | None = None) -> int:
    """Print phi_core, T_core and slip for KT and MKT, e = 0.9/0.95, Psi = 0.1/0.5, both wall forms."""
    import argparse

    from pydriver.theory.closures import lsd_contact_time

    ap = argparse.ArgumentParser(
        prog="python -m pydriver.theory.plane_shear_bvp", description="steady plane shear (paper Table II) by solve_bvp"
    )
    ap.add_argument("--phi-mean", type=float, default=0.456)
    ap.add_argument(
        "--kstar", type=float, default=1e5, help="k* = k_n/(rho d^3 (U/H)^2) fixing t_c = t_DEM of MKT (default 1e5)"
    )
    ap.add_argument("--energy-bc", default="conductive", choices=ENERGY_BCS)
    ap.add_argument("--mu-form", default="gd99", choices=("gd99", "mfix"))
    ap.add_argument("--time-limit", type=float, default=90.0)
    a = ap.parse_args(argv)
    print(
        f"# phi_mean {a.phi_mean}, H = 0.2 m, U = 0.2 m/s, d = 8 mm, rho = 2700, e_wall = e, "
        f"energy bc '{a.energy_bc}', mu_form '{a.mu_form}', k* = {a.kstar:g}"
    )
    print(
        f"{'e':>5} {'Psi':>4} {'walls':>6} {'model':>5} {'t_c[s]':>9} {'status':>14} {'phi_core':>8} "
        f"{'T_core[m2/s2]':>13} {'slip[m/s]':>9} {'S[Pa]':>9} {'P[Pa]':>9} {'time':>6}"
    )
    for e in (0.9, 0.95):
        mat = Granular(e=e, mu_form=a.mu_form)
        k_n = a.kstar * mat.rho * mat.d**3 * (0.2 / 0.2) ** 2
        t_dem = float(lsd_contact_time(k_n, e, mat))
        for psi in (0.1, 0.5):
            for form in walls.WALL_FORMS:
                kt = None
                runs: tuple[tuple[Model, float], ...] = (("kt", 0.0), ("mkt", t_dem))
                for model, t_c in runs:
                    c = PlaneShearCase(
                        mat=mat,
                        model=model,
                        t_c=t_c,
                        phi_mean=a.phi_mean,
                        specularity=psi,
                        wall_form=form,
                        energy_bc=a.energy_bc,
                    )
                    t0 = time.monotonic()
                    s = solve(c, initial=kt, time_limit=a.time_limit)
                    kt = s if model == "kt" and s.converged else kt
                    print(
                        f"{e:5.2f} {psi:4.1f} {form:>6} {model:>5} {t_c:9.3e} {s.status:>14} {s.phi_core:8.4f} "
                        f"{s.T_core:13.4e} {s.slip_velocity:9.5f} {s.S:9.4f} {s.P:9.4f} "
                        f"{time.monotonic() - t0:5.1f}s",
                        flush=True,
                    )
    return 0


if __name__ == "__main__":
    import sys

    sys.exit(_table())
