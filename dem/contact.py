"""Linear spring-dashpot (LSD) normal contact: the paper's eq. 17, docs/model.md sections 3.3 and 8.

F_n = k_n delta + gamma_n m_eff v_app, with v_app = -(v_j - v_i).n the normal approach velocity
(positive while the pair closes), so the dashpot always opposes the normal relative motion.
For a pair tuned to restitution e the contact lasts exactly t_DEM = sqrt((pi^2 + ln^2 e) m_eff / k_n)
and restitutes exactly e when gamma_n = -2 ln(e) / t_DEM (the damped half-oscillation).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from pydriver.theory.contact import contact_time, damping_coefficient, kn_from_kstar  # noqa: F401  (the one t_DEM)
from pydriver.theory.validation import check_range


def dashpot_prefactor(e: float) -> float:
    """c_ij / sqrt(k_n m_eff): the dashpot gamma_n m_eff = 2|ln e| sqrt(k_n m_eff/(pi^2+ln^2 e)) per pair."""
    check_range("e", e, 0.0, 1.0, high_open=False)
    le = math.log(e)
    return 2.0 * abs(le) / math.sqrt(math.pi ** 2 + le * le)


@njit(cache=True, inline="always")
def normal_force(delta: float, v_app: float, k_n: float, c: float) -> float:
    """Magnitude along the line of centres (positive = repulsive); c = gamma_n m_eff of this pair.

    Not clipped at zero: the tensile tail at the end of the contact is part of the model whose
    restitution and duration are exactly e and t_DEM.
    """
    return k_n * delta + c * v_app


@njit(cache=True, inline="always")
def row_forces(i, pos, vel, radius, mass, free, nb_off, nb_idx, nb_img, ox, oy, oz, ov, k_n, c_pref, t, track,
               nb_start, dur_sum, dur_cnt, f):
    """Frictionless pairs of row i of the half list: adds the force on each partner j to f[j], returns i's.

    Image code c of an entry: the partner sits at r_j + (ox, oy, oz)[c] and moves with v_j + (ov[c], 0, 0).
    Wall particles have infinite mass for the contact law (m_eff = m of the free partner); wall-wall
    pairs are not in the list. track: contact-duration bookkeeping (nb_start per entry, sums per row).
    """
    fx = 0.0
    fy = 0.0
    fz = 0.0
    xi = pos[i, 0]
    yi = pos[i, 1]
    zi = pos[i, 2]
    ri = radius[i]
    mi = mass[i]
    wi = free[i] == 0
    for k in range(nb_off[i], nb_off[i + 1]):
        j = nb_idx[k]
        c = nb_img[k]
        dx = pos[j, 0] + ox[c] - xi
        dy = pos[j, 1] + oy[c] - yi
        dz = pos[j, 2] + oz[c] - zi
        r2 = dx * dx + dy * dy + dz * dz
        rc = ri + radius[j]
        if r2 < rc * rc:
            r = math.sqrt(r2)
            inv = 1.0 / r
            nx = dx * inv
            ny = dy * inv
            nz = dz * inv
            dvx = vel[j, 0] + ov[c] - vel[i, 0]
            dvy = vel[j, 1] - vel[i, 1]
            dvz = vel[j, 2] - vel[i, 2]
            v_app = -(dvx * nx + dvy * ny + dvz * nz)
            mj = mass[j]
            if wi:
                meff = mj
            elif free[j] == 0:
                meff = mi
            else:
                meff = mi * mj / (mi + mj)
            fn = normal_force(rc - r, v_app, k_n, c_pref * math.sqrt(k_n * meff))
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
    return fx, fy, fz


@njit(cache=True, inline="always")
def row_forces_friction(i, pos, vel, omega, radius, mass, free, nb_off, nb_idx, nb_img, ox, oy, oz, ov, k_n, c_pref,
                        t, track, nb_start, dur_sum, dur_cnt, f, tq, nb_xi, k_t, mu, dt):
    """`row_forces` with a tangential spring (paper eq. 18 with gamma_t = 0) and Coulomb's limit.

    xi (per contact, kept across rebuilds) integrates the tangential relative velocity at the contact
    point, rotated into the current tangent plane each step; F_t on i = k_t xi, capped at mu F_n (xi is
    then rescaled: sliding). Torques a_i n x F_t with lever arms a = r - delta/2. Returns i's force and torque.
    """
    gxi = 0.0
    gyi = 0.0
    gzi = 0.0
    txi = 0.0
    tyi = 0.0
    tzi = 0.0
    x0 = pos[i, 0]
    yi = pos[i, 1]
    zi = pos[i, 2]
    ri = radius[i]
    mi = mass[i]
    wi = free[i] == 0
    for k in range(nb_off[i], nb_off[i + 1]):
        j = nb_idx[k]
        c = nb_img[k]
        dx = pos[j, 0] + ox[c] - x0
        dy = pos[j, 1] + oy[c] - yi
        dz = pos[j, 2] + oz[c] - zi
        r2 = dx * dx + dy * dy + dz * dz
        rj = radius[j]
        rc = ri + rj
        if r2 < rc * rc:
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
            vx = vel[j, 0] + ov[c] - vel[i, 0] - (wy * nz - wz * ny)
            vy = vel[j, 1] - vel[i, 1] - (wz * nx - wx * nz)
            vz = vel[j, 2] - vel[i, 2] - (wx * ny - wy * nx)
            vn = vx * nx + vy * ny + vz * nz
            mj = mass[j]
            if wi:
                meff = mj
            elif free[j] == 0:
                meff = mi
            else:
                meff = mi * mj / (mi + mj)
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
            gxi += gx
            gyi += gy
            gzi += gz
            f[j, 0] -= gx
            f[j, 1] -= gy
            f[j, 2] -= gz
            # torques: (r_i n) x F_t on i, (-r_j n) x (-F_t) on j
            cx = ny * ftz - nz * fty
            cy = nz * ftx - nx * ftz
            cz = nx * fty - ny * ftx
            txi += ai * cx
            tyi += ai * cy
            tzi += ai * cz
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
    return gxi, gyi, gzi, txi, tyi, tzi
