"""Velocity Verlet (kick-drift-force-kick), as LAMMPS's fix nve: the dashpot sees the half-step velocity.

`advance` runs many steps inside numba and returns to Python only when the Verlet list must be
rebuilt (mid-step, after the drift and before the force) or when the requested steps are done.

One step is one sweep over the particles. With one thread the sweep is fused: the half list puts each
pair in the row of its lower index, so once row i is done the force on i is complete and nothing later
in the sweep reads r_i or v_i; i is kicked (closing half), kicked again (next step's opening half),
drifted and tested for the rebuild right there, and a single pass over memory does the whole step.
With several threads: two parallel regions per step, (1) forces, each block of rows into its own
buffer, (2) the fixed-order sum of the buffers fused with both half kicks, the drift and the rebuild
test. A block only writes rows at or above its own first row, so row i sums only the buffers of the
blocks up to its own. Both orders are fixed, so a run is deterministic for a given thread count, and
the kicks are the same expressions whether fused or not, so a restart between chunks is bit-identical.
"""
from __future__ import annotations

import os

import numpy as np
from numba import njit, prange

# Idle OpenMP threads sleep instead of spinning (read when numba first starts its threads; a user's setting
# wins): on a shared or oversubscribed machine a spinning thread steals the core its partner needs, and
# two threads ran 240x slower than with this (N = 2000, load 9 on 2 cores). On an idle machine
# OMP_WAIT_POLICY=ACTIVE can be faster for small N: measure with benchmarks/dem_throughput.py --spin.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

from .contact import row_forces, row_forces_friction
from .neighbour import N_CODES, image_tables


@njit(cache=True, inline="always")
def _drift(x, y, z, vx, vy, vz, rx, ry, rz, a, yc, gammadot, dt):
    """Full drift (scalars only: array arguments to helpers cost reference counting in the hot loop).

    Returns the new position, the affine integral and the squared displacement since the last build
    relative to the affine flow gammadot (y - yc).
    """
    a += (y - yc) * dt
    x += vx * dt
    y += vy * dt
    z += vz * dt
    ex = x - rx - gammadot * a
    ey = y - ry
    ez = z - rz
    return x, y, z, a, ex * ex + ey * ey + ez * ez


@njit(cache=True, inline="always")
def _advance_particle(fr, nk, drift, h, f0, f1, f2, vx, vy, vz, x, y, z, rx, ry, rz, a, yc, gammadot, dt):
    """nk half kicks v += (dt/2 / m) F (closing, and the next opening when fused), then the drift.

    Scalars only (array arguments to an inlined helper cost reference counting in the hot loop). The
    kicks are this one expression fused or not, so a restart between chunks matches bit for bit.
    Returns the new v, r, affine integral and the squared non-affine displacement (0 for a wall).
    """
    if fr:
        for _ in range(nk):
            vx += h * f0
            vy += h * f1
            vz += h * f2
    d2 = 0.0
    if drift:
        x, y, z, a, d2 = _drift(x, y, z, vx, vy, vz, rx, ry, rz, a, yc, gammadot, dt)
    return vx, vy, vz, x, y, z, a, (d2 if fr else 0.0)


@njit(cache=True)
def _opening(i, pos, vel, omega, force, torque, inv_mass, inv_inertia, free, ref, aff, yc, gammadot, dt, fric):
    """Opening half kick with F(t) and the drift, unfused (the first step after a return to Python)."""
    f0 = force[i, 0]
    f1 = force[i, 1]
    f2 = force[i, 2]
    t0 = torque[i, 0] if fric else 0.0
    t1 = torque[i, 1] if fric else 0.0
    t2 = torque[i, 2] if fric else 0.0
    kick = False
    drift = True
    fr = free[i] != 0
    nk = (1 if kick else 0) + (1 if drift else 0)
    if not drift:  # F is read only after the run's last step (the opening kick used it already)
        force[i, 0] = f0
        force[i, 1] = f1
        force[i, 2] = f2
    vx, vy, vz, x, y, z, a, d2 = _advance_particle(fr, nk, drift, 0.5 * dt * inv_mass[i], f0, f1, f2, vel[i, 0],
                                                   vel[i, 1], vel[i, 2], pos[i, 0], pos[i, 1], pos[i, 2], ref[i, 0],
                                                   ref[i, 1], ref[i, 2], aff[i], yc, gammadot, dt)
    vel[i, 0] = vx
    vel[i, 1] = vy
    vel[i, 2] = vz
    pos[i, 0] = x
    pos[i, 1] = y
    pos[i, 2] = z
    aff[i] = a
    if fric:
        if not drift:
            torque[i, 0] = t0
            torque[i, 1] = t1
            torque[i, 2] = t2
        if fr:
            g = 0.5 * dt * inv_inertia[i]
            for _ in range(nk):
                omega[i, 0] += g * t0
                omega[i, 1] += g * t1
                omega[i, 2] += g * t2
    return d2


@njit(cache=True)
def _sweep_serial(pos, vel, omega, force, torque, acc, tacc, inv_mass, inv_inertia, radius, mass, free,
                  nb_off, nb_idx, nb_img, ox, oy, oz, ov, k_n, c_pref, t, track, nb_start, dur_sum, dur_cnt,
                  ref, aff, yc, gammadot, dt, kick, drift, fric, nb_xi, k_t, mu):
    """One fused step on one thread (see the module docstring); returns the largest squared displacement."""
    n = pos.shape[0]
    d2max = 0.0
    t0 = 0.0
    t1 = 0.0
    t2 = 0.0
    for i in range(n):
        # (frictional twin below: a friction branch in this loop, even untaken, costs 2.4x)
        fx, fy, fz = row_forces(i, pos, vel, radius, mass, free, nb_off, nb_idx, nb_img, ox, oy, oz, ov, k_n, c_pref,
                                t, track, nb_start, dur_sum, dur_cnt, acc)
        f0 = acc[i, 0] + fx
        f1 = acc[i, 1] + fy
        f2 = acc[i, 2] + fz
        acc[i, 0] = 0.0
        acc[i, 1] = 0.0
        acc[i, 2] = 0.0
        fr = free[i] != 0
        nk = (1 if kick else 0) + (1 if drift else 0)
        if not drift:  # F is read only after the run's last step (the opening kick used it already)
            force[i, 0] = f0
            force[i, 1] = f1
            force[i, 2] = f2
        vx, vy, vz, x, y, z, a, d2 = _advance_particle(fr, nk, drift, 0.5 * dt * inv_mass[i], f0, f1, f2, vel[i, 0],
                                                       vel[i, 1], vel[i, 2], pos[i, 0], pos[i, 1], pos[i, 2], ref[i, 0],
                                                       ref[i, 1], ref[i, 2], aff[i], yc, gammadot, dt)
        vel[i, 0] = vx
        vel[i, 1] = vy
        vel[i, 2] = vz
        pos[i, 0] = x
        pos[i, 1] = y
        pos[i, 2] = z
        aff[i] = a
        if fric:
            if not drift:
                torque[i, 0] = t0
                torque[i, 1] = t1
                torque[i, 2] = t2
            if fr:
                g = 0.5 * dt * inv_inertia[i]
                for _ in range(nk):
                    omega[i, 0] += g * t0
                    omega[i, 1] += g * t1
                    omega[i, 2] += g * t2
        if d2 > d2max:
            d2max = d2
    return d2max


@njit(cache=True)
def _sweep_serial_friction(pos, vel, omega, force, torque, acc, tacc, inv_mass, inv_inertia, radius, mass, free,
                  nb_off, nb_idx, nb_img, ox, oy, oz, ov, k_n, c_pref, t, track, nb_start, dur_sum, dur_cnt,
                  ref, aff, yc, gammadot, dt, kick, drift, fric, nb_xi, k_t, mu):
    """`_sweep_serial` with tangential springs and rotation."""
    n = pos.shape[0]
    d2max = 0.0
    t0 = 0.0
    t1 = 0.0
    t2 = 0.0
    for i in range(n):
        fx, fy, fz, tx, ty, tz = row_forces_friction(i, pos, vel, omega, radius, mass, free, nb_off, nb_idx, nb_img,
                                                     ox, oy, oz, ov, k_n, c_pref, t, track, nb_start, dur_sum,
                                                     dur_cnt, acc, tacc, nb_xi, k_t, mu, dt)
        t0 = tacc[i, 0] + tx
        t1 = tacc[i, 1] + ty
        t2 = tacc[i, 2] + tz
        tacc[i, 0] = 0.0
        tacc[i, 1] = 0.0
        tacc[i, 2] = 0.0
        f0 = acc[i, 0] + fx
        f1 = acc[i, 1] + fy
        f2 = acc[i, 2] + fz
        acc[i, 0] = 0.0
        acc[i, 1] = 0.0
        acc[i, 2] = 0.0
        fr = free[i] != 0
        nk = (1 if kick else 0) + (1 if drift else 0)
        if not drift:  # F is read only after the run's last step (the opening kick used it already)
            force[i, 0] = f0
            force[i, 1] = f1
            force[i, 2] = f2
        vx, vy, vz, x, y, z, a, d2 = _advance_particle(fr, nk, drift, 0.5 * dt * inv_mass[i], f0, f1, f2, vel[i, 0],
                                                       vel[i, 1], vel[i, 2], pos[i, 0], pos[i, 1], pos[i, 2], ref[i, 0],
                                                       ref[i, 1], ref[i, 2], aff[i], yc, gammadot, dt)
        vel[i, 0] = vx
        vel[i, 1] = vy
        vel[i, 2] = vz
        pos[i, 0] = x
        pos[i, 1] = y
        pos[i, 2] = z
        aff[i] = a
        if fric:
            if not drift:
                torque[i, 0] = t0
                torque[i, 1] = t1
                torque[i, 2] = t2
            if fr:
                g = 0.5 * dt * inv_inertia[i]
                for _ in range(nk):
                    omega[i, 0] += g * t0
                    omega[i, 1] += g * t1
                    omega[i, 2] += g * t2
        if d2 > d2max:
            d2max = d2
    return d2max


@njit(cache=True, parallel=True)
def _forces_blocks(pos, vel, omega, radius, mass, free, nb_off, nb_idx, nb_img, ox, oy, oz, ov, k_n, c_pref, t,
                   track, nb_start, dur_sum, dur_cnt, buf, tbuf, fric, nb_xi, k_t, mu, dt):
    """Parallel region 1: each block of rows accumulates into its own (zeroed) buffer buf[b]."""
    n = pos.shape[0]
    nblk = buf.shape[0]
    per = (n + nblk - 1) // nblk
    for b in prange(nblk):
        f = buf[b]
        tq = tbuf[b]
        lo = b * per
        hi = min(n, lo + per)
        for i in range(lo, hi):
            fx, fy, fz = row_forces(i, pos, vel, radius, mass, free, nb_off, nb_idx, nb_img, ox, oy, oz, ov,
                                    k_n, c_pref, t, track, nb_start, dur_sum, dur_cnt, f)
            f[i, 0] += fx
            f[i, 1] += fy
            f[i, 2] += fz


@njit(cache=True, parallel=True)
def _forces_blocks_friction(pos, vel, omega, radius, mass, free, nb_off, nb_idx, nb_img, ox, oy, oz, ov, k_n, c_pref, t,
                   track, nb_start, dur_sum, dur_cnt, buf, tbuf, fric, nb_xi, k_t, mu, dt):
    """`_forces_blocks` with tangential springs and rotation."""
    n = pos.shape[0]
    nblk = buf.shape[0]
    per = (n + nblk - 1) // nblk
    for b in prange(nblk):
        f = buf[b]
        tq = tbuf[b]
        lo = b * per
        hi = min(n, lo + per)
        for i in range(lo, hi):
            if True:  # (twin of _forces_blocks: see _sweep_serial)
                fx, fy, fz, tx, ty, tz = row_forces_friction(i, pos, vel, omega, radius, mass, free, nb_off,
                                                             nb_idx, nb_img, ox, oy, oz, ov, k_n, c_pref, t, track,
                                                             nb_start, dur_sum, dur_cnt, f, tq, nb_xi, k_t, mu, dt)
                tq[i, 0] += tx
                tq[i, 1] += ty
                tq[i, 2] += tz
            f[i, 0] += fx
            f[i, 1] += fy
            f[i, 2] += fz


@njit(cache=True, parallel=True)
def _reduce_finish(pos, vel, omega, force, torque, buf, tbuf, inv_mass, inv_inertia, free, ref, aff, yc, gammadot,
                   dt, kick, drift, fric, d2blk):
    """Parallel region 2: fixed-order sum of the buffers (zeroing them), both half kicks, drift, rebuild test."""
    n = pos.shape[0]
    nblk = buf.shape[0]
    per = (n + nblk - 1) // nblk
    for b in prange(nblk):
        lo = b * per
        hi = min(n, lo + per)
        m = 0.0
        for i in range(lo, hi):
            f0 = 0.0
            f1 = 0.0
            f2 = 0.0
            t0 = 0.0
            t1 = 0.0
            t2 = 0.0
            for q in range(b + 1):  # blocks above b never write row i
                f0 += buf[q, i, 0]
                f1 += buf[q, i, 1]
                f2 += buf[q, i, 2]
                buf[q, i, 0] = 0.0
                buf[q, i, 1] = 0.0
                buf[q, i, 2] = 0.0
                if fric:
                    t0 += tbuf[q, i, 0]
                    t1 += tbuf[q, i, 1]
                    t2 += tbuf[q, i, 2]
                    tbuf[q, i, 0] = 0.0
                    tbuf[q, i, 1] = 0.0
                    tbuf[q, i, 2] = 0.0
            fr = free[i] != 0
            nk = (1 if kick else 0) + (1 if drift else 0)
            if not drift:  # F is read only after the run's last step (the opening kick used it already)
                force[i, 0] = f0
                force[i, 1] = f1
                force[i, 2] = f2
            vx, vy, vz, x, y, z, a, d2 = _advance_particle(fr, nk, drift, 0.5 * dt * inv_mass[i], f0, f1, f2, vel[i, 0],
                                                           vel[i, 1], vel[i, 2], pos[i, 0], pos[i, 1], pos[i, 2], ref[i, 0],
                                                           ref[i, 1], ref[i, 2], aff[i], yc, gammadot, dt)
            vel[i, 0] = vx
            vel[i, 1] = vy
            vel[i, 2] = vz
            pos[i, 0] = x
            pos[i, 1] = y
            pos[i, 2] = z
            aff[i] = a
            if fric:
                if not drift:
                    torque[i, 0] = t0
                    torque[i, 1] = t1
                    torque[i, 2] = t2
                if fr:
                    g = 0.5 * dt * inv_inertia[i]
                    for _ in range(nk):
                        omega[i, 0] += g * t0
                        omega[i, 1] += g * t1
                        omega[i, 2] += g * t2
            if d2 > m:
                m = d2
        d2blk[b] = m


@njit(cache=True, parallel=True)
def _kick_drift_blocks(pos, vel, omega, force, torque, inv_mass, inv_inertia, free, ref, aff, yc, gammadot, dt,
                       fric, d2blk):
    """Opening half kick with F(t) and the drift, unfused (the first step after a return to Python)."""
    n = pos.shape[0]
    nblk = d2blk.shape[0]
    per = (n + nblk - 1) // nblk
    for b in prange(nblk):
        lo = b * per
        hi = min(n, lo + per)
        m = 0.0
        for i in range(lo, hi):
            d2 = _opening(i, pos, vel, omega, force, torque, inv_mass, inv_inertia, free, ref, aff, yc, gammadot, dt,
                          fric)
            if d2 > m:
                m = d2
        d2blk[b] = m


@njit(cache=True)
def step_forces(pos, vel, omega, force, torque, acc, tacc, buf, tbuf, d2blk, inv_mass, inv_inertia, radius, mass,
                free, nb_off, nb_idx, nb_img, box, shift, le_shear, k_n, c_pref, t, track, nb_start, dur_sum,
                dur_cnt, ref, aff, yc, gammadot, dt, kick, drift, fric, nb_xi, k_t, mu):
    """Forces at the current positions; kick: closing half kick; drift: then next opening kick and drift.

    buf.shape[0] blocks: 1 takes the fused serial sweep (acc/tacc the accumulators), more the two
    parallel regions. Returns the largest squared non-affine displacement since the build (drift only).
    """
    ox = np.empty(N_CODES)
    oy = np.empty(N_CODES)
    oz = np.empty(N_CODES)
    ov = np.empty(N_CODES)
    image_tables(box, shift, le_shear, ox, oy, oz, ov)
    if buf.shape[0] == 1:
        if fric:
            return _sweep_serial_friction(pos, vel, omega, force, torque, acc, tacc, inv_mass, inv_inertia, radius,
                                          mass, free, nb_off, nb_idx, nb_img, ox, oy, oz, ov, k_n, c_pref, t, track,
                                          nb_start, dur_sum, dur_cnt, ref, aff, yc, gammadot, dt, kick, drift, fric,
                                          nb_xi, k_t, mu)
        return _sweep_serial(pos, vel, omega, force, torque, acc, tacc, inv_mass, inv_inertia, radius, mass, free,
                             nb_off, nb_idx, nb_img, ox, oy, oz, ov, k_n, c_pref, t, track, nb_start, dur_sum,
                             dur_cnt, ref, aff, yc, gammadot, dt, kick, drift, fric, nb_xi, k_t, mu)
    if fric:
        _forces_blocks_friction(pos, vel, omega, radius, mass, free, nb_off, nb_idx, nb_img, ox, oy, oz, ov, k_n,
                                c_pref, t, track, nb_start, dur_sum, dur_cnt, buf, tbuf, fric, nb_xi, k_t, mu, dt)
    else:
        _forces_blocks(pos, vel, omega, radius, mass, free, nb_off, nb_idx, nb_img, ox, oy, oz, ov, k_n, c_pref, t,
                       track, nb_start, dur_sum, dur_cnt, buf, tbuf, fric, nb_xi, k_t, mu, dt)
    _reduce_finish(pos, vel, omega, force, torque, buf, tbuf, inv_mass, inv_inertia, free, ref, aff, yc, gammadot,
                   dt, kick, drift, fric, d2blk)
    return d2blk.max()


@njit(cache=True)
def advance(nsteps, mid_step, pos, vel, omega, force, torque, acc, tacc, buf, tbuf, d2blk, inv_mass, inv_inertia,
            radius, mass, free, nb_off, nb_idx, nb_img, nb_start, dur_sum, dur_cnt, ref, aff, box, yc, gammadot,
            le_shear, k_n, c_pref, dt, skin, rc_max, t_now, t_build, shift0, track, fric, nb_xi, k_t, mu):
    """Run up to nsteps (>= 1) velocity-Verlet steps.

    mid_step: the first step's kick-drift was already done (the caller just rebuilt the list).
    Returns (steps completed, needs_rebuild, time). le_shear: the Lees-Edwards image velocity gammadot*Ly
    (0 without Lees-Edwards); shift0 the image offset at the last build.
    Rebuild test: an unlisted pair reaches contact only after 2D + gammadot tau (rc + 2D) >= skin.
    """
    t = t_now
    done = 0
    if not mid_step:
        if buf.shape[0] == 1:
            d2 = 0.0
            for i in range(pos.shape[0]):
                e2 = _opening(i, pos, vel, omega, force, torque, inv_mass, inv_inertia, free, ref, aff, yc, gammadot,
                              dt, fric)
                if e2 > d2:
                    d2 = e2
        else:
            _kick_drift_blocks(pos, vel, omega, force, torque, inv_mass, inv_inertia, free, ref, aff, yc, gammadot,
                               dt, fric, d2blk)
            d2 = d2blk.max()
        t += dt
        dmax = np.sqrt(d2)
        if 2.0 * dmax + abs(gammadot) * (t - t_build) * (rc_max + 2.0 * dmax) >= skin:
            return done, True, t
    while True:
        last = done + 1 >= nsteps
        shift = shift0 + le_shear * (t - t_build)
        d2 = step_forces(pos, vel, omega, force, torque, acc, tacc, buf, tbuf, d2blk, inv_mass, inv_inertia, radius,
                         mass, free, nb_off, nb_idx, nb_img, box, shift, le_shear, k_n, c_pref, t, track, nb_start,
                         dur_sum, dur_cnt, ref, aff, yc, gammadot, dt, True, not last, fric, nb_xi, k_t, mu)
        done += 1
        if last:
            return done, False, t
        t += dt
        dmax = np.sqrt(d2)
        if 2.0 * dmax + abs(gammadot) * (t - t_build) * (rc_max + 2.0 * dmax) >= skin:
            return done, True, t
