"""Velocity Verlet (kick-drift-force-kick), as LAMMPS's fix nve: the dashpot sees the half-step velocity.

`advance` runs many steps inside numba and returns to Python only when the Verlet list must be
rebuilt (mid-step, after the drift and before the force) or when the requested steps are done.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from .contact import compute_forces, compute_forces_friction
from .neighbour import max_norm


@njit(cache=True, parallel=True)
def kick_drift(pos, vel, force, inv_mass, free, dt, ref, aff, yc, gammadot, disp2):
    """Half kick with F(t), full drift; accumulate the affine x-displacement integral for the rebuild test."""
    n = pos.shape[0]
    h = 0.5 * dt
    for i in prange(n):
        if free[i] != 0:
            im = inv_mass[i]
            vel[i, 0] += h * force[i, 0] * im
            vel[i, 1] += h * force[i, 1] * im
            vel[i, 2] += h * force[i, 2] * im
        aff[i] += (pos[i, 1] - yc) * dt
        pos[i, 0] += vel[i, 0] * dt
        pos[i, 1] += vel[i, 1] * dt
        pos[i, 2] += vel[i, 2] * dt
        # displacement since the last build, relative to the affine flow gammadot (y - yc)
        ex = pos[i, 0] - ref[i, 0] - gammadot * aff[i]
        ey = pos[i, 1] - ref[i, 1]
        ez = pos[i, 2] - ref[i, 2]
        disp2[i] = ex * ex + ey * ey + ez * ez


@njit(cache=True, parallel=True)
def kick(vel, force, inv_mass, free, dt):
    n = vel.shape[0]
    h = 0.5 * dt
    for i in prange(n):
        if free[i] != 0:
            im = inv_mass[i]
            vel[i, 0] += h * force[i, 0] * im
            vel[i, 1] += h * force[i, 1] * im
            vel[i, 2] += h * force[i, 2] * im


@njit(cache=True)
def advance(nsteps, mid_step, pos, vel, force, inv_mass, radius, mass, free,
            nb_off, nb_idx, nb_sx, nb_sy, nb_sz, nb_start, dur_sum, dur_cnt,
            ref, aff, disp2, box, yc, gammadot, le_shear, k_n, c_pref, dt, skin, rc_max,
            t_now, t_build, shift0, track, buf):
    """Run up to nsteps velocity-Verlet steps.

    mid_step: the first step's kick-drift was already done (the caller just rebuilt the list).
    Returns (steps completed, needs_rebuild, time). le_shear: the Lees-Edwards image velocity gammadot*Ly
    (0 without Lees-Edwards); shift0 the image offset at the last build.
    """
    t = t_now
    done = 0
    while done < nsteps:
        if not mid_step:
            kick_drift(pos, vel, force, inv_mass, free, dt, ref, aff, yc, gammadot, disp2)
            t += dt
            dmax = max_norm(disp2, free)
            tau = t - t_build
            if 2.0 * dmax + abs(gammadot) * tau * (rc_max + 2.0 * dmax) >= skin:
                return done, True, t
        mid_step = False
        shift = shift0 + le_shear * (t - t_build)
        compute_forces(pos, vel, radius, mass, free, force, nb_off, nb_idx, nb_sx, nb_sy, nb_sz,
                       box, shift, le_shear, k_n, c_pref, t, track, nb_start, dur_sum, dur_cnt, buf,
                       inv_mass, dt)  # with the closing half kick
        done += 1
    return done, False, t


@njit(cache=True, parallel=True)
def kick_omega(omega, torque, inv_inertia, free, dt):
    n = omega.shape[0]
    h = 0.5 * dt
    for i in prange(n):
        if free[i] != 0:
            g = h * inv_inertia[i]
            omega[i, 0] += g * torque[i, 0]
            omega[i, 1] += g * torque[i, 1]
            omega[i, 2] += g * torque[i, 2]


@njit(cache=True)
def advance_friction(nsteps, mid_step, pos, vel, force, inv_mass, radius, mass, free,
                     nb_off, nb_idx, nb_sx, nb_sy, nb_sz, nb_start, dur_sum, dur_cnt,
                     ref, aff, disp2, box, yc, gammadot, le_shear, k_n, c_pref, dt, skin, rc_max,
                     t_now, t_build, shift0, track, buf, omega, torque, inv_inertia, tbuf, nb_xi, k_t, mu):
    """`advance` with tangential springs and rotation (velocity Verlet for omega as well)."""
    t = t_now
    done = 0
    while done < nsteps:
        if not mid_step:
            kick_drift(pos, vel, force, inv_mass, free, dt, ref, aff, yc, gammadot, disp2)
            kick_omega(omega, torque, inv_inertia, free, dt)
            t += dt
            dmax = max_norm(disp2, free)
            tau = t - t_build
            if 2.0 * dmax + abs(gammadot) * tau * (rc_max + 2.0 * dmax) >= skin:
                return done, True, t
        mid_step = False
        shift = shift0 + le_shear * (t - t_build)
        compute_forces_friction(pos, vel, omega, radius, mass, free, force, torque, nb_off, nb_idx, nb_sx, nb_sy,
                                nb_sz, box, shift, le_shear, k_n, c_pref, t, track, nb_start, dur_sum, dur_cnt,
                                buf, tbuf, inv_mass, inv_inertia, dt, nb_xi, k_t, mu, dt)
        done += 1
    return done, False, t
