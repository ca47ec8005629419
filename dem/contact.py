"""Linear spring-dashpot (LSD) normal contact: the paper's eq. 17, model.md sections 3 and 8.

F_n = k_n delta + gamma_n m_eff v_app, with v_app = -(v_j - v_i).n the normal approach velocity
(positive while the pair closes), so the dashpot always opposes the normal relative motion.
For a pair tuned to restitution e the contact lasts exactly t_DEM = sqrt((pi^2 + ln^2 e) m_eff / k_n)
and restitutes exactly e when gamma_n = -2 ln(e) / t_DEM (the damped half-oscillation).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

ArrayOrFloat = "float | np.ndarray"


def _check(name: str, value, lo: float, hi: float, lo_open: bool, hi_open: bool, rng: str) -> np.ndarray:
    # Validate element-wise so arrays and floats share one path; the message names the parameter and its range.
    a = np.asarray(value, dtype=float)
    bad = ~np.isfinite(a)
    bad |= (a <= lo) if lo_open else (a < lo)
    bad |= (a >= hi) if hi_open else (a > hi)
    if np.any(bad):
        shown = a if a.ndim == 0 else a[bad].ravel()[0]
        raise ValueError(f"{name}={float(shown)!r} is out of range: allowed {rng}")
    return a


def _ret(x: np.ndarray, *inputs) -> float | np.ndarray:
    # Plain floats in, plain float out (callers like pydriver use it as a scalar).
    if all(np.ndim(v) == 0 for v in inputs):
        return float(x)
    return x


def contact_time(k_n, e, m_eff) -> float | np.ndarray:
    """Binary contact duration t_DEM = sqrt((pi^2 + ln^2 e) m_eff / k_n) of the LSD model (eq. 16).

    k_n > 0 (N/m), 0 < e <= 1, m_eff > 0 (kg; m/2 for a pair of equal spheres). Floats or arrays.
    """
    k = _check("k_n", k_n, 0.0, math.inf, True, True, "0 < k_n < inf")
    ee = _check("e", e, 0.0, 1.0, True, False, "0 < e <= 1")
    m = _check("m_eff", m_eff, 0.0, math.inf, True, True, "0 < m_eff < inf")
    t = np.sqrt((math.pi ** 2 + np.log(ee) ** 2) * m / k)
    return _ret(t, k_n, e, m_eff)


def damping_coefficient(k_n, e, m_eff) -> float | np.ndarray:
    """gamma_n (1/s) of F = -gamma_n m_eff v_n so that a binary collision restitutes exactly e: -2 ln(e)/t_DEM."""
    t = contact_time(k_n, e, m_eff)
    g = -2.0 * np.log(np.asarray(e, dtype=float)) / np.asarray(t)
    return _ret(g, k_n, e, m_eff)


def dashpot_prefactor(e: float) -> float:
    """c_ij / sqrt(k_n m_eff): the dashpot gamma_n m_eff = 2|ln e| sqrt(k_n m_eff/(pi^2+ln^2 e)) per pair."""
    _check("e", e, 0.0, 1.0, True, False, "0 < e <= 1")
    le = math.log(e)
    return 2.0 * abs(le) / math.sqrt(math.pi ** 2 + le * le)


def kn_from_kstar(kstar: float, rho: float, d: float, gammadot: float) -> float:
    """k_n = k* rho d^3 gammadot^2 (Campbell's stiffness parameter)."""
    return kstar * rho * d ** 3 * gammadot ** 2


@njit(cache=True, inline="always")
def normal_force(delta: float, v_app: float, k_n: float, c: float) -> float:
    """Magnitude along the line of centres (positive = repulsive); c = gamma_n m_eff of this pair.

    Not clipped at zero: the tensile tail at the end of the contact is part of the model whose
    restitution and duration are exactly e and t_DEM.
    """
    return k_n * delta + c * v_app


@njit(cache=True, parallel=True)
def compute_forces(pos, vel, radius, mass, free, force, nb_off, nb_idx, nb_sx, nb_sy, nb_sz,
                   box, shift_x, shear_vel, k_n, c_pref, t, track, nb_start, dur_sum, dur_cnt, buf,
                   inv_mass, kick_dt):
    """Half-list force kernel (each pair once, in the row of its lower index, Newton's third law applied).

    Race-free: rows are split into one contiguous block per thread and every block accumulates into its
    own buffer buf[b]; the buffers are then summed in a fixed order, so the result is deterministic for a
    given thread count (buf.shape[0] blocks).
    shift_x: x offset of the +y Lees-Edwards image now; shear_vel: its x velocity (gammadot*Ly).
    free[i] == 0 marks wall particles: infinite mass (m_eff = m of the free partner), prescribed motion.
    track: update contact-duration bookkeeping (nb_start per list entry, durations per particle).
    kick_dt > 0: also apply the closing half kick v += F dt/2 m (fused: one parallel region less per step).
    """
    n = pos.shape[0]
    nblk = buf.shape[0]
    Lx = box[0]
    Ly = box[1]
    Lz = box[2]
    per = (n + nblk - 1) // nblk
    for b in prange(nblk):
        f = buf[b]
        for q in range(n):
            f[q, 0] = 0.0
            f[q, 1] = 0.0
            f[q, 2] = 0.0
        lo = b * per
        hi = min(n, lo + per)
        for i in range(lo, hi):
            fx = 0.0
            fy = 0.0
            fz = 0.0
            xi = pos[i, 0]
            yi = pos[i, 1]
            zi = pos[i, 2]
            ri = radius[i]
            mi = mass[i]
            fi = free[i]
            for k in range(nb_off[i], nb_off[i + 1]):
                j = nb_idx[k]
                sy = nb_sy[k]
                dx = pos[j, 0] + nb_sx[k] * Lx + sy * shift_x - xi
                dy = pos[j, 1] + sy * Ly - yi
                dz = pos[j, 2] + nb_sz[k] * Lz - zi
                r2 = dx * dx + dy * dy + dz * dz
                rc = ri + radius[j]
                if r2 < rc * rc:
                    if fi == 0 and free[j] == 0:
                        continue
                    r = math.sqrt(r2)
                    inv = 1.0 / r
                    nx = dx * inv
                    ny = dy * inv
                    nz = dz * inv
                    dvx = vel[j, 0] + sy * shear_vel - vel[i, 0]
                    dvy = vel[j, 1] - vel[i, 1]
                    dvz = vel[j, 2] - vel[i, 2]
                    v_app = -(dvx * nx + dvy * ny + dvz * nz)
                    if fi == 0:
                        meff = mass[j]
                    elif free[j] == 0:
                        meff = mi
                    else:
                        meff = mi * mass[j] / (mi + mass[j])
                    c = c_pref * math.sqrt(k_n * meff)
                    fn = normal_force(rc - r, v_app, k_n, c)
                    fx -= fn * nx
                    fy -= fn * ny
                    fz -= fn * nz
                    f[j, 0] += fn * nx
                    f[j, 1] += fn * ny
                    f[j, 2] += fn * nz
                    if track and nb_start[k] < 0.0:
                        nb_start[k] = t
                elif track and nb_start[k] >= 0.0:
                    # contact ended this step: its duration to the step resolution (start and end both lag by U(0,dt))
                    dur_sum[i] += t - nb_start[k]
                    dur_cnt[i] += 1
                    nb_start[k] = -1.0
            f[i, 0] += fx
            f[i, 1] += fy
            f[i, 2] += fz
    # fixed-order reduction (kept for wall particles too: the wall-stress probe)
    for i in prange(n):
        sx = 0.0
        sy_ = 0.0
        sz = 0.0
        for b in range(nblk):
            sx += buf[b, i, 0]
            sy_ += buf[b, i, 1]
            sz += buf[b, i, 2]
        force[i, 0] = sx
        force[i, 1] = sy_
        force[i, 2] = sz
        if kick_dt > 0.0 and free[i] != 0:
            h = 0.5 * kick_dt * inv_mass[i]
            vel[i, 0] += h * sx
            vel[i, 1] += h * sy_
            vel[i, 2] += h * sz


@njit(cache=True, parallel=True)
def compute_forces_friction(pos, vel, omega, radius, mass, free, force, torque, nb_off, nb_idx, nb_sx, nb_sy,
                            nb_sz, box, shift_x, shear_vel, k_n, c_pref, t, track, nb_start, dur_sum, dur_cnt,
                            buf, tbuf, inv_mass, inv_inertia, kick_dt, nb_xi, k_t, mu, dt):
    """Half-list kernel with a tangential spring (paper eq. 18 with gamma_t = 0) and Coulomb's limit.

    xi (per contact, kept across rebuilds) integrates the tangential relative velocity at the contact
    point, rotated into the current tangent plane each step; F_t on i = k_t xi, capped at mu F_n (xi is
    then rescaled: sliding). Torques a_i n x F_t with lever arms a = r - delta/2. Same blocking and fixed-order reduction as compute_forces.
    kick_dt > 0 also applies the closing half kicks to v and omega.
    """
    n = pos.shape[0]
    nblk = buf.shape[0]
    Lx = box[0]
    Ly = box[1]
    Lz = box[2]
    per = (n + nblk - 1) // nblk
    for b in prange(nblk):
        f = buf[b]
        tq = tbuf[b]
        for q in range(n):
            for c3 in range(3):
                f[q, c3] = 0.0
                tq[q, c3] = 0.0
        lo = b * per
        hi = min(n, lo + per)
        for i in range(lo, hi):
            xi_ = pos[i, 0]
            yi = pos[i, 1]
            zi = pos[i, 2]
            ri = radius[i]
            mi = mass[i]
            fi = free[i]
            for k in range(nb_off[i], nb_off[i + 1]):
                j = nb_idx[k]
                sy = nb_sy[k]
                dx = pos[j, 0] + nb_sx[k] * Lx + sy * shift_x - xi_
                dy = pos[j, 1] + sy * Ly - yi
                dz = pos[j, 2] + nb_sz[k] * Lz - zi
                r2 = dx * dx + dy * dy + dz * dz
                rj = radius[j]
                rc = ri + rj
                if r2 < rc * rc and not (fi == 0 and free[j] == 0):
                    r = math.sqrt(r2)
                    nx = dx / r
                    ny = dy / r
                    nz = dz / r
                    # contact point mid-overlap: lever arms r - delta/2 sum to the distance, so angular
                    # momentum is conserved exactly; relative velocity of the contact points (j minus i)
                    ai = ri - 0.5 * (rc - r)
                    aj = rj - 0.5 * (rc - r)
                    wx = ai * omega[i, 0] + aj * omega[j, 0]
                    wy = ai * omega[i, 1] + aj * omega[j, 1]
                    wz = ai * omega[i, 2] + aj * omega[j, 2]
                    vx = vel[j, 0] + sy * shear_vel - vel[i, 0] - (wy * nz - wz * ny)
                    vy = vel[j, 1] - vel[i, 1] - (wz * nx - wx * nz)
                    vz = vel[j, 2] - vel[i, 2] - (wx * ny - wy * nx)
                    vn = vx * nx + vy * ny + vz * nz
                    if fi == 0:
                        meff = mass[j]
                    elif free[j] == 0:
                        meff = mi
                    else:
                        meff = mi * mass[j] / (mi + mass[j])
                    fn = normal_force(rc - r, -vn, k_n, c_pref * math.sqrt(k_n * meff))
                    # tangential spring: rotate the history into the tangent plane, then integrate v_t
                    sx_ = nb_xi[k, 0]
                    sy2 = nb_xi[k, 1]
                    sz_ = nb_xi[k, 2]
                    proj = sx_ * nx + sy2 * ny + sz_ * nz
                    sx_ -= proj * nx
                    sy2 -= proj * ny
                    sz_ -= proj * nz
                    sx_ += (vx - vn * nx) * dt
                    sy2 += (vy - vn * ny) * dt
                    sz_ += (vz - vn * nz) * dt
                    ftx = k_t * sx_
                    fty = k_t * sy2
                    ftz = k_t * sz_
                    ft = math.sqrt(ftx * ftx + fty * fty + ftz * ftz)
                    fmax = mu * max(fn, 0.0)
                    if ft > fmax:
                        sc = fmax / ft if ft > 0.0 else 0.0
                        sx_ *= sc
                        sy2 *= sc
                        sz_ *= sc
                        ftx *= sc
                        fty *= sc
                        ftz *= sc
                    nb_xi[k, 0] = sx_
                    nb_xi[k, 1] = sy2
                    nb_xi[k, 2] = sz_
                    # force on i: -fn n + F_t; on j the opposite
                    gx = -fn * nx + ftx
                    gy = -fn * ny + fty
                    gz = -fn * nz + ftz
                    f[i, 0] += gx
                    f[i, 1] += gy
                    f[i, 2] += gz
                    f[j, 0] -= gx
                    f[j, 1] -= gy
                    f[j, 2] -= gz
                    # torques: (r_i n) x F_t on i, (-r_j n) x (-F_t) on j
                    cx = ny * ftz - nz * fty
                    cy = nz * ftx - nx * ftz
                    cz = nx * fty - ny * ftx
                    tq[i, 0] += ai * cx
                    tq[i, 1] += ai * cy
                    tq[i, 2] += ai * cz
                    tq[j, 0] += aj * cx
                    tq[j, 1] += aj * cy
                    tq[j, 2] += aj * cz
                    if track and nb_start[k] < 0.0:
                        nb_start[k] = t
                else:
                    nb_xi[k, 0] = 0.0
                    nb_xi[k, 1] = 0.0
                    nb_xi[k, 2] = 0.0
                    if track and nb_start[k] >= 0.0:
                        dur_sum[i] += t - nb_start[k]
                        dur_cnt[i] += 1
                        nb_start[k] = -1.0
    for i in prange(n):
        s0 = 0.0
        s1 = 0.0
        s2 = 0.0
        u0 = 0.0
        u1 = 0.0
        u2 = 0.0
        for b in range(nblk):
            s0 += buf[b, i, 0]
            s1 += buf[b, i, 1]
            s2 += buf[b, i, 2]
            u0 += tbuf[b, i, 0]
            u1 += tbuf[b, i, 1]
            u2 += tbuf[b, i, 2]
        force[i, 0] = s0
        force[i, 1] = s1
        force[i, 2] = s2
        torque[i, 0] = u0
        torque[i, 1] = u1
        torque[i, 2] = u2
        if kick_dt > 0.0 and free[i] != 0:
            h = 0.5 * kick_dt * inv_mass[i]
            vel[i, 0] += h * s0
            vel[i, 1] += h * s1
            vel[i, 2] += h * s2
            g = 0.5 * kick_dt * inv_inertia[i]
            omega[i, 0] += g * u0
            omega[i, 1] += g * u1
            omega[i, 2] += g * u2
