"""Probes: granular temperature, stress tensor (kinetic + contact virial), elastic energy, contact
durations and collision frequency, slice profiles, block-averaged error bars and a steady-state test.

T is the fluctuation about the local mean velocity: the imposed profile gammadot (y - yc) in simple
shear (positions are unwrapped between rebuilds, so y and vx stay consistent), in plane shear a linear
fit of u_x(y) inside each slice (the slice mean for u_y, u_z), zero in cooling (total momentum is
removed at the start).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from .neighbour import decode as nbm_decode
from .system import System


@njit(cache=True, parallel=True)
def _pair_sums(P, lst, frame, law, fric, out):
    """Per-particle partial sums, out[i] = (m C C: xx yy zz xy xz yz, virial r f: same 6, E_el, contacts).

    P: dem.records.Particles; lst = (off, idx, sx, sy, sz, xi) the list with decoded images; frame = (box,
    Lees-Edwards offset, image velocity, yc, gammadot) of the profile; law: dem.records.Law.
    fric: the tangential force on i, k_t xi with xi the history the last force evaluation stored (already
    capped at Coulomb's limit), enters the virial (its symmetric part) and its spring energy E_el."""
    pos = P.pos
    vel = P.vel
    radius = P.radius
    mass = P.mass
    free = P.free
    nb_off, nb_idx, nb_sx, nb_sy, nb_sz, nb_xi = lst
    box, shift_x, shear_vel, yc, gammadot = frame
    k_n = law.k_n
    c_pref = law.c_pref
    k_t = law.k_t
    n = pos.shape[0]
    Lx, Ly, Lz = box[0], box[1], box[2]
    for i in prange(n):
        for q in range(14):
            out[i, q] = 0.0
        if free[i] != 0:
            cx = vel[i, 0] - gammadot * (pos[i, 1] - yc)
            cy = vel[i, 1]
            cz = vel[i, 2]
            m = mass[i]
            out[i, 0] = m * cx * cx
            out[i, 1] = m * cy * cy
            out[i, 2] = m * cz * cz
            out[i, 3] = m * cx * cy
            out[i, 4] = m * cx * cz
            out[i, 5] = m * cy * cz
        for k in range(nb_off[i], nb_off[i + 1]):
            j = nb_idx[k]
            if j < i or (free[i] == 0 and free[j] == 0):
                continue
            sy = nb_sy[k]
            dx = pos[j, 0] + nb_sx[k] * Lx + sy * shift_x - pos[i, 0]
            dy = pos[j, 1] + sy * Ly - pos[i, 1]
            dz = pos[j, 2] + nb_sz[k] * Lz - pos[i, 2]
            r2 = dx * dx + dy * dy + dz * dz
            rc = radius[i] + radius[j]
            if r2 >= rc * rc:
                continue
            r = math.sqrt(r2)
            nx, ny, nz = dx / r, dy / r, dz / r
            dvx = vel[j, 0] + sy * shear_vel - vel[i, 0]
            v_app = -(dvx * nx + (vel[j, 1] - vel[i, 1]) * ny + (vel[j, 2] - vel[i, 2]) * nz)
            if free[i] == 0:
                meff = mass[j]
            elif free[j] == 0:
                meff = mass[i]
            else:
                meff = mass[i] * mass[j] / (mass[i] + mass[j])
            delta = rc - r
            fn = k_n * delta + c_pref * math.sqrt(k_n * meff) * v_app
            # r_ij (x) f_ij with r_ij = r_i - r_j and f_ij the (repulsive) force on i: both along -n
            out[i, 6] += fn * r * nx * nx
            out[i, 7] += fn * r * ny * ny
            out[i, 8] += fn * r * nz * nz
            out[i, 9] += fn * r * nx * ny
            out[i, 10] += fn * r * nx * nz
            out[i, 11] += fn * r * ny * nz
            out[i, 12] += 0.5 * k_n * delta * delta
            out[i, 13] += 1.0
            if fric:
                # r_ij (x) F_t with r_ij = -r n: symmetric part (a rotating pair's virial is not symmetric)
                tx = k_t * nb_xi[k, 0]
                ty = k_t * nb_xi[k, 1]
                tz = k_t * nb_xi[k, 2]
                out[i, 6] -= r * nx * tx
                out[i, 7] -= r * ny * ty
                out[i, 8] -= r * nz * tz
                out[i, 9] -= 0.5 * r * (nx * ty + ny * tx)
                out[i, 10] -= 0.5 * r * (nx * tz + nz * tx)
                out[i, 11] -= 0.5 * r * (ny * tz + nz * ty)
                out[i, 12] += 0.5 * (tx * tx + ty * ty + tz * tz) / k_t


@dataclass
class Snapshot:
    t: float
    T: float  # granular temperature per unit mass (m^2/s^2)
    stress: np.ndarray  # 3x3 total (kinetic + contact), positive in compression
    stress_kin: np.ndarray
    E_kin: float  # fluctuating kinetic energy
    E_el: float  # elastic energy stored in overlaps
    contacts: int

    @property
    def p(self) -> float:
        return float(np.trace(self.stress) / 3.0)

    @property
    def tau(self) -> float:
        # the shear stress that resists u_x = gammadot y is -sigma_xy in this sign convention
        return float(-self.stress[0, 1])

    @property
    def elastic_fraction(self) -> float:
        tot = self.E_el + self.E_kin
        return self.E_el / tot if tot > 0 else 0.0


def _tensor(s: np.ndarray) -> np.ndarray:
    return np.array([[s[0], s[3], s[4]], [s[3], s[1], s[5]], [s[4], s[5], s[2]]])


def snapshot(
    sys: System, volume: float | None = None, yc: float | None = None, gammadot: float | None = None
) -> Snapshot:
    """Homogeneous probes about the affine profile of the system's geometry (or the one given)."""
    g = sys.geo
    out = np.empty((sys.n, 14))
    fric = sys.mu > 0.0 and sys.nb_xi.shape[0] == sys.nb_idx.shape[0]
    shift = sys.shift0 + g.shear_velocity * (sys.t - sys.t_build)
    sx, sy, sz = nbm_decode(sys.nb_img)
    lst = (sys.nb_off, sys.nb_idx, sx, sy, sz, sys.nb_xi if fric else np.zeros((0, 3)))
    frame = (
        g.box,
        float(shift),
        float(g.shear_velocity),
        float(g.yc if yc is None else yc),
        float(g.gammadot if gammadot is None else gammadot),
    )
    _pair_sums(sys.particles(), lst, frame, sys.law(), fric, out)
    s = out.sum(axis=0)
    V = g.volume if volume is None else volume
    kin = _tensor(s[0:6])
    vir = _tensor(s[6:12])
    mfree = float(sys.mass[sys.free != 0].sum())
    T = float(np.trace(kin) / (3.0 * mfree))
    return Snapshot(
        t=sys.t,
        T=T,
        stress=(kin + vir) / V,
        stress_kin=kin / V,
        E_kin=0.5 * float(np.trace(kin)),
        E_el=float(s[12]),
        contacts=int(s[13]),
    )


@dataclass
class ContactStats:
    """Ended contacts since the last reset: between free particles, and with wall particles (apart)."""

    t_mean: float  # mean duration of free-free contacts (t'_DEM)
    frequency: float  # free-free collisions per free particle per unit time
    count: int  # ended free-free contacts
    wall_t_mean: float  # mean duration of free-wall contacts (m_eff = m: longer than t'_DEM)
    wall_count: int  # ended free-wall contacts


def contact_stats(sys: System, elapsed: float) -> ContactStats:
    """Contact durations and collision frequency, wall contacts kept apart.

    The kernels credit an ended contact to the row that lists the pair, i.e. to its lower index; the
    scenes and the spatial sort keep wall particles below every free one (`walls_first`), so a wall
    row holds exactly the free-wall contacts and a free row exactly the free-free ones.
    """
    if not walls_first(sys.free) and int(sys.dur_cnt.sum()) > 0:
        raise RuntimeError("wall particles must precede free ones for contact_stats to tell wall contacts apart")
    f = sys.free != 0
    cnt = int(sys.dur_cnt[f].sum())
    wcnt = int(sys.dur_cnt[~f].sum())
    nfree = int(f.sum())
    nan = float("nan")
    mean = float(sys.dur_sum[f].sum() / cnt) if cnt else nan
    wmean = float(sys.dur_sum[~f].sum() / wcnt) if wcnt else nan
    freq = 2.0 * cnt / (nfree * elapsed) if elapsed > 0 and nfree else nan
    return ContactStats(mean, freq, cnt, wmean, wcnt)


def walls_first(free: np.ndarray) -> bool:
    """True when every wall particle (free == 0) has a lower index than every free particle."""
    w = np.flatnonzero(free == 0)
    return w.size == 0 or int(w[-1]) == w.size - 1


def slice_profiles(sys: System, y0: float, y1: float, nslices: int) -> dict[str, np.ndarray]:
    """Per-slice mean u (x, y, z), in-slice shear rate dudy, T and solid fraction (exact sphere-slab volumes).

    T is about a mass-weighted linear fit u_x = ux + dudy (y - ybar) inside each slice (the slice mean
    for u_y and u_z): about the slice mean alone, the shear across a slice of width h would add
    (dudy h)^2/36 to T.
    """
    f = sys.free != 0
    y = sys.pos[f, 1]
    v = sys.vel[f]
    m = sys.mass[f]
    r = sys.radius[f]
    edges = np.linspace(y0, y1, nslices + 1)
    k = np.clip(((y - y0) / (y1 - y0) * nslices).astype(np.int64), 0, nslices - 1)
    M = np.bincount(k, weights=m, minlength=nslices)
    u: np.ndarray = np.stack([np.bincount(k, weights=m * v[:, c], minlength=nslices) for c in range(3)], axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = u / M[:, None]
        ybar = np.bincount(k, weights=m * y, minlength=nslices) / M
    dy = y - ybar[k]
    syy = np.bincount(k, weights=m * dy * dy, minlength=nslices)
    syu = np.bincount(k, weights=m * dy * (v[:, 0] - u[k, 0]), minlength=nslices)
    dudy = np.divide(syu, syy, out=np.zeros(nslices), where=syy > 0)  # one particle: no slope
    C = v - u[k]
    C[:, 0] -= dudy[k] * dy
    C2 = (C**2).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        T = np.bincount(k, weights=m * C2, minlength=nslices) / (3.0 * M)
    # volume of each sphere inside each slab: integral of pi (r^2 - s^2) over the overlap
    vol = np.zeros(nslices)
    for s in range(nslices):
        a = np.clip(edges[s] - y, -r, r)
        b = np.clip(edges[s + 1] - y, -r, r)
        vol[s] = np.sum(math.pi * (r * r * (b - a) - (b**3 - a**3) / 3.0))
    area = sys.geo.Lx * sys.geo.Lz
    phi = vol / (area * np.diff(edges))
    yc = 0.5 * (edges[1:] + edges[:-1])
    return {"y": yc, "ux": u[:, 0], "uy": u[:, 1], "uz": u[:, 2], "dudy": dudy, "T": T, "phi": phi, "mass": M}


def wall_forces(sys: System, y_mid: float) -> tuple[np.ndarray, np.ndarray]:
    """Total force on the lower and on the upper wall particles (from the last force evaluation)."""
    w = sys.free == 0
    low = w & (sys.pos[:, 1] < y_mid)
    up = w & (sys.pos[:, 1] >= y_mid)
    return sys.force[low].sum(axis=0), sys.force[up].sum(axis=0)


# --- statistics -----------------------------------------------------------------------------------
def _block_error(x: np.ndarray, nb: int) -> float:
    m = x.size // nb
    b = x[: m * nb].reshape(nb, m).mean(axis=1)
    return float(b.std(ddof=1) / math.sqrt(nb))


def block_average(x: np.ndarray, nblocks: int = 10) -> tuple[float, float]:
    """Mean and its standard error from contiguous block means.

    Conservative: the largest of the estimates with nblocks, 2 nblocks and nblocks/2 blocks, since
    blocks shorter than the correlation time underestimate the error. Fewer samples than nblocks/2: the
    plain standard error of the samples (which underestimates it for correlated samples).
    """
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return float("nan"), float("nan")
    if min(nblocks, x.size) < 2:
        return float(x.mean()), float("nan")
    counts = [nb for nb in (max(2, nblocks // 2), nblocks, 2 * nblocks) if nb <= x.size]
    # fewer samples than the smallest block count: each sample its own block (the plain standard error)
    errs = [_block_error(x, nb) for nb in counts or [x.size]]
    return float(x.mean()), max(errs)


def trend_test(x: np.ndarray, nblocks: int = 20, alpha: float = 0.05) -> dict[str, float | bool]:
    """Is the window's mean stable? Two t tests on nblocks block means, both against the noise of the
    window's second half (which a steady series shares with the whole window, and which a transient at
    the start cannot inflate):

    - trend: the least-squares slope of all block means (`trend` = the fitted change across the window);
    - start: the mean of the first fifth of the blocks against the mean of the second half (catches a
      relaxation that is over before the window's end, which a straight line fits badly).

    The noise is the scatter of the second half's block means about their own line; their lag-1
    correlation r1 inflates it and shrinks the sample to n_eff = K/2 (1 - r1)/(1 + r1) blocks
    (Santer et al. 2000, J. Geophys. Res. 105, 7337), which sets the t tests' degrees of freedom.
    Calibrated on AR(1) series in tests/dem/test_steady.py (false alarms, power on drifts and ramps).
    """
    from scipy.stats import t as student_t

    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    K = min(int(nblocks), x.size // 4)
    K -= K % 2
    nan = float("nan")
    if K < 8:
        return {
            "no_trend": False,
            "trend": nan,
            "trend_err": nan,
            "trend_t": nan,
            "start_offset": nan,
            "start_offset_err": nan,
            "start_t": nan,
            "dof": nan,
        }
    m = x.size // K
    b = x[x.size - m * K :].reshape(K, m).mean(axis=1)  # the window's end is kept whole
    h = K // 2
    bh = b[h:]
    th = np.arange(h) - 0.5 * (h - 1)
    res = bh - bh.mean() - float(np.sum(th * (bh - bh.mean())) / np.sum(th * th)) * th
    ss = float(np.sum(res * res))
    r1 = min(max(float(np.sum(res[1:] * res[:-1]) / ss), 0.0), 0.9) if ss > 0 else 0.0
    dof = max(h * (1.0 - r1) / (1.0 + r1) - 2.0, 1.0)
    var_b = ss / dof * (1.0 + r1) / (1.0 - r1)  # variance of one block mean
    tc = (np.arange(K) + 0.5) / K - 0.5
    stt = float(np.sum(tc * tc))
    slope = float(np.sum(tc * (b - b.mean())) / stt)
    err = math.sqrt(var_b / stt)
    na = max(1, K // 5)
    off = float(b[:na].mean() - bh.mean())
    off_err = math.sqrt(var_b * (1.0 / na + 1.0 / h))
    crit = float(student_t.ppf(1.0 - 0.5 * alpha, dof))

    def tv(v: float, e: float) -> float:
        return abs(v) / e if e > 0 else (0.0 if v == 0 else math.inf)

    t_tr, t_st = tv(slope, err), tv(off, off_err)
    return {
        "no_trend": bool(t_tr <= crit and t_st <= crit),
        "trend": slope,
        "trend_err": err,
        "trend_t": t_tr,
        "start_offset": off,
        "start_offset_err": off_err,
        "start_t": t_st,
        "dof": dof,
    }


def steady_state_test(x: np.ndarray) -> dict[str, float | bool]:
    """Steady if trend_test finds neither a trend nor a start that differs from the end (5 %, two-sided);
    `trend_rel` is the trend across the window relative to the window's mean."""
    x = np.asarray(x, dtype=float)
    out: dict[str, float | bool] = dict(trend_test(x))
    mean = float(np.nanmean(x)) if x.size else float("nan")
    out["trend_rel"] = float(out["trend"] / mean) if mean else float("nan")
    out["steady"] = bool(out.pop("no_trend"))
    return out


def steady_since(t: np.ndarray, x: np.ndarray, step_frac: float = 0.05, last_start: float = 2.0 / 3.0) -> float:
    """How long a run has to relax before averaging: the earliest start t0 (on a grid of step_frac of the
    run, up to last_start of it, so at least a third is judged) from which the series to the end passes
    steady_state_test, and from every later start on the grid as well (one chance pass among the
    starts does not count). NaN when no such start exists: the run never settled, or is too short."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if t.size < 16:
        return float("nan")
    starts = t[0] + np.arange(0.0, last_start + 1e-9, step_frac) * (t[-1] - t[0])
    ok = [bool(steady_state_test(x[t >= t0])["steady"]) for t0 in starts]
    for k in range(len(ok)):
        if all(ok[k:]):
            return float(t[t >= starts[k]][0])
    return float("nan")
