"""Linear spring-dashpot (LSD) normal contact: the paper's eq. 17, docs/model.md sections 3.3 and 8.

F_n = k_n delta + gamma_n m_eff v_app, with v_app = -(v_j - v_i).n the normal approach velocity
(positive while the pair closes), so the dashpot always opposes the normal relative motion.
For a pair tuned to restitution e the contact lasts exactly t_DEM = sqrt((pi^2 + ln^2 e) m_eff / k_n)
and restitutes exactly e when gamma_n = -2 ln(e) / t_DEM (the damped half-oscillation).
"""

from __future__ import annotations

import math

from numba import njit

from pydriver.theory.contact import contact_time, damping_coefficient, kn_from_kstar  # noqa: F401  (the one t_DEM)
from pydriver.theory.validation import check_range


def dashpot_prefactor(e: float) -> float:
    """c_ij / sqrt(k_n m_eff): the dashpot gamma_n m_eff = 2|ln e| sqrt(k_n m_eff/(pi^2+ln^2 e)) per pair.
    Checks e (a direct caller's one-line error); lsd_prefactor is the formula alone."""
    check_range("e", e, 0.0, 1.0, high_open=False)
    return lsd_prefactor(e)


def lsd_prefactor(e: float) -> float:
    """dashpot_prefactor's formula on an e already validated (a scene's field, checked once at its construction,
    as pydriver.theory.contact.lsd_time): no range check, so that the walk of e from a scene to the DEM's
    system passes through one validation. Outside a scene, call dashpot_prefactor."""
    le = math.log(e)
    return 2.0 * abs(le) / math.sqrt(math.pi**2 + le * le)


@njit(cache=True, inline="always")
def normal_force(delta: float, v_app: float, k_n: float, c: float) -> float:
    """Magnitude along the line of centres (positive = repulsive); c = gamma_n m_eff of this pair.

    Not clipped at zero: the tensile tail at the end of the contact is part of the model whose
    restitution and duration are exactly e and t_DEM.
    """
    return k_n * delta + c * v_app


@njit(cache=True, inline="always")
def _pair_normal(i, j, c, d, r, meff, vel, ov, law):
    """Frictionless pair: the force on i (the partner j gets minus it). d = (dx, dy, dz) from i to j's image."""
    inv = 1.0 / r
    nx = d[0] * inv
    ny = d[1] * inv
    nz = d[2] * inv
    dvx = vel[j, 0] + ov[c] - vel[i, 0]
    dvy = vel[j, 1] - vel[i, 1]
    dvz = vel[j, 2] - vel[i, 2]
    v_app = -(dvx * nx + dvy * ny + dvz * nz)
    fn = normal_force(d[3] - r, v_app, law.k_n, law.c_pref * math.sqrt(law.k_n * meff))
    return -fn * nx, -fn * ny, -fn * nz


@njit(cache=True, inline="always")
def _pair_friction(i, j, k, d, r, rad, meff, vel, omega, xi, law, dt):
    """Frictional pair (paper eq. 18 with gamma_t = 0, Coulomb's limit): force on i and the torque lever terms.

    xi[k] (per contact, kept across rebuilds) integrates the tangential relative velocity at the contact
    point, rotated into the current tangent plane each step; F_t on i = k_t xi, capped at mu F_n (xi is
    then rescaled: sliding). Lever arms a = r - delta/2 (mid-overlap contact point: they sum to the
    distance, so angular momentum is conserved exactly). Returns (force on i, n x F_t, a_i, a_j).
    """
    rc = d[3]
    nx = d[0] / r
    ny = d[1] / r
    nz = d[2] / r
    ai = rad[0] - 0.5 * (rc - r)
    aj = rad[1] - 0.5 * (rc - r)
    # relative velocity of the contact points (j minus i)
    wx = ai * omega[i, 0] + aj * omega[j, 0]
    wy = ai * omega[i, 1] + aj * omega[j, 1]
    wz = ai * omega[i, 2] + aj * omega[j, 2]
    vx = vel[j, 0] + rad[2] - vel[i, 0] - (wy * nz - wz * ny)
    vy = vel[j, 1] - vel[i, 1] - (wz * nx - wx * nz)
    vz = vel[j, 2] - vel[i, 2] - (wx * ny - wy * nx)
    vn = vx * nx + vy * ny + vz * nz
    k_t = law.k_t
    mu = law.mu
    fn = normal_force(rc - r, -vn, law.k_n, law.c_pref * math.sqrt(law.k_n * meff))
    # tangential spring: rotate the history into the tangent plane, then integrate v_t
    sx_ = xi[k, 0]
    sy2 = xi[k, 1]
    sz_ = xi[k, 2]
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
    xi[k, 0] = sx_
    xi[k, 1] = sy2
    xi[k, 2] = sz_
    # force on i: -fn n + F_t; torques (a_i n) x F_t on i, (-a_j n) x (-F_t) on j
    return (
        -fn * nx + ftx,
        -fn * ny + fty,
        -fn * nz + ftz,
        ny * ftz - nz * fty,
        nz * ftx - nx * ftz,
        nx * fty - ny * ftx,
        ai,
        aj,
    )


@njit(cache=True, inline="always")
def row_forces(i, P, C, law, tab, f, tq, t, dt, fric, track):
    """Pairs of row i of the half list: adds the force (and torque) on each partner j to f[j] (tq[j]), returns i's.

    fric and track are compile-time constants of the calling kernel (dem.integrator.kernels): the frictionless
    law has no tangential force and no rotation at all, and without track the contact-duration bookkeeping
    (a start time per entry, ended durations summed per row) is not compiled in.
    Image code c of an entry: the partner sits at r_j + (ox, oy, oz)[c] and moves with v_j + (ov[c], 0, 0).
    Wall particles have infinite mass for the contact law (m_eff = m of the free partner); wall-wall
    pairs are not in the list. Returns (force on i, torque on i; zero without friction).
    """
    # every field bound here, unconditionally (a field read inside a branch of the hot loop costs
    # reference counting numba does not prune there, 300 ns a particle)
    pos = P.pos
    vel = P.vel
    omega = P.omega
    radius = P.radius
    mass = P.mass
    free = P.free
    off = C.off
    idx = C.idx
    img = C.img
    start = C.start
    hist = C.xi
    dur_sum = P.dur_sum
    dur_cnt = P.dur_cnt
    ox = tab[0]
    oy = tab[1]
    oz = tab[2]
    ov = tab[3]
    fx = 0.0
    fy = 0.0
    fz = 0.0
    txi = 0.0
    tyi = 0.0
    tzi = 0.0
    xi = pos[i, 0]
    yi = pos[i, 1]
    zi = pos[i, 2]
    ri = radius[i]
    mi = mass[i]
    wi = free[i] == 0
    for k in range(off[i], off[i + 1]):
        j = idx[k]
        c = img[k]
        dx = pos[j, 0] + ox[c] - xi
        dy = pos[j, 1] + oy[c] - yi
        dz = pos[j, 2] + oz[c] - zi
        r2 = dx * dx + dy * dy + dz * dz
        rj = radius[j]
        rc = ri + rj
        if r2 < rc * rc:
            r = math.sqrt(r2)
            mj = mass[j]
            if wi:
                meff = mj
            elif free[j] == 0:
                meff = mi
            else:
                meff = mi * mj / (mi + mj)
            if fric:
                gx, gy, gz, cx, cy, cz, ai, aj = _pair_friction(
                    i, j, k, (dx, dy, dz, rc), r, (ri, rj, ov[c]), meff, vel, omega, hist, law, dt
                )
                txi += ai * cx
                tyi += ai * cy
                tzi += ai * cz
                tq[j, 0] += aj * cx
                tq[j, 1] += aj * cy
                tq[j, 2] += aj * cz
            else:
                gx, gy, gz = _pair_normal(i, j, c, (dx, dy, dz, rc), r, meff, vel, ov, law)
            fx += gx
            fy += gy
            fz += gz
            f[j, 0] -= gx
            f[j, 1] -= gy
            f[j, 2] -= gz
            if track and start[k] < 0.0:
                start[k] = t
        else:
            if fric:
                hist[k, 0] = 0.0
                hist[k, 1] = 0.0
                hist[k, 2] = 0.0
            if track and start[k] >= 0.0:
                # contact ended this step: its duration to the step resolution (start and end both lag by U(0,dt))
                dur_sum[i] += t - start[k]
                dur_cnt[i] += 1
                start[k] = -1.0
    return fx, fy, fz, txi, tyi, tzi
