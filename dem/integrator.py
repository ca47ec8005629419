"""Velocity Verlet (kick-drift-force-kick), as LAMMPS's fix nve: the dashpot sees the half-step velocity.

`kernels(fric, track)` gives the stepping kernels of one contact law, compiled for it: the law
(frictionless, or with tangential springs and rotation) and the contact-duration bookkeeping are
compile-time constants of the kernels, so neither costs anything where it is off (a run-time friction
branch in the pair loop, even never taken, cost 2.4x). `advance` runs many steps inside numba and
returns to Python only when the Verlet list must be rebuilt (mid-step, after the drift and before the
force) or when the requested steps are done.

One step is one sweep over the particles in one parallel region. The rows are cut into one block per
thread (static, over the spatially sorted order). Each block's sweep is fused: the half list puts each
pair in the row of its lower index, so once row i is done the force on i is complete and nothing later
in the block reads r_i or v_i; i is kicked (closing half), kicked again (next step's opening half),
drifted and tested for the rebuild right there. Forces on partners go into the block's own buffer.
A pair whose two particles lie in different blocks breaks that: its particles (`Contacts.defer`,
listed in `dlist` at each rebuild, none with one thread) keep their partial force in the buffers and
are finished after the region, each summing the buffers of the blocks up to its own in block order.
Every order is fixed, so a run is deterministic for a given thread count, the one-thread step is the
plain fused sweep, and a particle's force is summed in the same order as by the earlier two-region
step (per-block buffers, then a fixed-order sum): the trajectories are those of before, bit for bit.
The kicks are one expression whether fused or not, so a restart between chunks is bit-identical.
"""

from __future__ import annotations

import os

import numpy as np
from numba import literally, njit, prange

# Idle OpenMP threads sleep instead of spinning (read when numba first starts its threads; a user's setting
# wins): on a shared or oversubscribed machine a spinning thread steals the core its partner needs, and
# two threads ran 240x slower than with this (N = 2000, load 9 on 2 cores). On an idle machine
# OMP_WAIT_POLICY=ACTIVE can be faster for small N: measure with benchmarks/dem_throughput.py --spin.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

from .contact import row_forces  # noqa: E402
from .neighbour import image_tables  # noqa: E402


@njit(cache=True, inline="always")
def _kicked(v, h, f, nk):
    """The 3-vector v (scalars) after nk half kicks v += h f (h = dt/2 over the mass, or over the inertia)."""
    v0, v1, v2 = v
    for _ in range(nk):
        v0 += h * f[0]
        v1 += h * f[1]
        v2 += h * f[2]
    return v0, v1, v2


@njit(cache=True, inline="always")
def _arrays(P):
    """The arrays `_finish` touches, as one tuple taken once per sweep (not per particle: see `_finish`)."""
    return P.pos, P.vel, P.force, P.aff, P.ref, P.inv_mass, P.free, P.torque, P.omega, P.inv_inertia


@njit(cache=True, inline="always")
def _finish(i, A, F, f, tq, nk, drift, fric, dt):
    """Particle i once its force f (torque tq) is complete: nk half kicks v += (dt/2 / m) F, then the drift.

    F and the torque are stored too (read only after a run's last step, whose opening kick the next call
    does with them). Returns the squared displacement since the last build relative to the affine flow
    gammadot (y - yc) (0 for a wall, which is not kicked, and without drift).
    A = `_arrays(P)`, taken by the caller before its loop. Every array is read and written unconditionally,
    the branches act on scalars only: a store inside a run-time branch, or the record's fields taken for
    each particle, cost 50-60 ns a particle in numba (20x this whole function); and numba's parallel
    passes drop a write through a record's field (P.force[i] = ...) inside a parallel loop.
    """
    pos, vel, force, aff, ref, inv_mass, free, torque, omega, inv_inertia = A
    f0, f1, f2 = f
    fr = free[i] != 0
    h = 0.5 * dt * inv_mass[i]
    vx = vel[i, 0]
    vy = vel[i, 1]
    vz = vel[i, 2]
    x = pos[i, 0]
    y = pos[i, 1]
    z = pos[i, 2]
    a = aff[i]
    rx = ref[i, 0]
    ry = ref[i, 1]
    rz = ref[i, 2]
    if fr:
        vx, vy, vz = _kicked((vx, vy, vz), h, f, nk)
    d2 = 0.0
    if drift:
        a = a + (y - F.yc) * dt
        x += vx * dt
        y += vy * dt
        z += vz * dt
        ex = x - rx - F.gammadot * a
        ey = y - ry
        ez = z - rz
        d2 = ex * ex + ey * ey + ez * ez
    force[i, 0] = f0
    force[i, 1] = f1
    force[i, 2] = f2
    vel[i, 0] = vx
    vel[i, 1] = vy
    vel[i, 2] = vz
    pos[i, 0] = x
    pos[i, 1] = y
    pos[i, 2] = z
    aff[i] = a
    if fric:  # a compile-time constant: no run-time branch
        t0, t1, t2 = tq
        g = 0.5 * dt * inv_inertia[i]
        w0 = omega[i, 0]
        w1 = omega[i, 1]
        w2 = omega[i, 2]
        if fr:
            w0, w1, w2 = _kicked((w0, w1, w2), g, tq, nk)
        torque[i, 0] = t0
        torque[i, 1] = t1
        torque[i, 2] = t2
        omega[i, 0] = w0
        omega[i, 1] = w1
        omega[i, 2] = w2
    return d2 if fr else 0.0


@njit(cache=True)
def _opening(lo, hi, P, F, fric):
    """The opening half kick with F(t) and the drift of rows lo..hi-1, unfused (the first step after a return)."""
    literally(fric)
    m = 0.0
    A = _arrays(P)
    frc = P.force
    trq = P.torque
    dt = F.dt
    for i in range(lo, hi):
        tq = (trq[i, 0], trq[i, 1], trq[i, 2]) if fric else (0.0, 0.0, 0.0)
        d2 = _finish(i, A, F, (frc[i, 0], frc[i, 1], frc[i, 2]), tq, 1, True, fric, dt)
        if d2 > m:
            m = d2
    return m


@njit(cache=True)
def _sweep(b, lo, hi, P, C, law, W, F, S, fric, track):
    """The fused sweep of block b (rows lo..hi-1) for the step S = (t, dt, half kicks, drift).

    Forces on partners go into the block's buffer W.buf[b]; a row's force is complete at its row's end
    and it is finished at once, except a deferred row (a pair across blocks), whose partial force stays
    in the buffer for `_deferred`. Returns the block's largest squared displacement.
    fric and track are literal (numba compiles one version per value, the branches on them folded away).
    """
    literally(fric)
    literally(track)
    t, dt, nk, drift = S
    f = W.buf[b]
    tq = W.tbuf[b]
    tab = W.tab
    A = _arrays(P)
    defer = C.defer
    any_deferred = C.dlist.shape[0] > 0
    m = 0.0
    for i in range(lo, hi):
        fx, fy, fz, tx, ty, tz = row_forces(i, P, C, law, tab, f, tq, t, dt, fric, track)
        if any_deferred and defer[i] != 0:
            f[i, 0] += fx
            f[i, 1] += fy
            f[i, 2] += fz
            if fric:
                tq[i, 0] += tx
                tq[i, 1] += ty
                tq[i, 2] += tz
            continue
        f0 = f[i, 0] + fx
        f1 = f[i, 1] + fy
        f2 = f[i, 2] + fz
        f[i, 0] = 0.0
        f[i, 1] = 0.0
        f[i, 2] = 0.0
        t0 = 0.0
        t1 = 0.0
        t2 = 0.0
        if fric:
            t0 = tq[i, 0] + tx
            t1 = tq[i, 1] + ty
            t2 = tq[i, 2] + tz
            tq[i, 0] = 0.0
            tq[i, 1] = 0.0
            tq[i, 2] = 0.0
        d2 = _finish(i, A, F, (f0, f1, f2), (t0, t1, t2), nk, drift, fric, dt)
        if d2 > m:
            m = d2
    return m


@njit(cache=True)
def _deferred(P, C, W, F, S, fric):
    """Finish the deferred particles: each sums the buffers of the blocks up to its own (zeroing them), in order."""
    literally(fric)
    t, dt, nk, drift = S
    buf = W.buf
    tbuf = W.tbuf
    n = P.pos.shape[0]
    per = (n + buf.shape[0] - 1) // buf.shape[0]
    dlist = C.dlist
    A = _arrays(P)
    m = 0.0
    for q in range(dlist.shape[0]):
        i = dlist[q]
        f0 = 0.0
        f1 = 0.0
        f2 = 0.0
        t0 = 0.0
        t1 = 0.0
        t2 = 0.0
        for b in range(i // per + 1):  # blocks above i's never write row i
            f0 += buf[b, i, 0]
            f1 += buf[b, i, 1]
            f2 += buf[b, i, 2]
            buf[b, i, 0] = 0.0
            buf[b, i, 1] = 0.0
            buf[b, i, 2] = 0.0
            if fric:
                t0 += tbuf[b, i, 0]
                t1 += tbuf[b, i, 1]
                t2 += tbuf[b, i, 2]
                tbuf[b, i, 0] = 0.0
                tbuf[b, i, 1] = 0.0
                tbuf[b, i, 2] = 0.0
        d2 = _finish(i, A, F, (f0, f1, f2), (t0, t1, t2), nk, drift, fric, dt)
        if d2 > m:
            m = d2
    return m


@njit(cache=True, inline="always")
def _step(P, C, law, W, F, S, fric, track):
    """One step S = (t, dt, half kicks, drift) at the current positions: the block sweeps in one parallel
    region (inlined into a parallel kernel), then the deferred particles. Returns the largest squared
    non-affine displacement."""
    n = P.pos.shape[0]
    nblk = W.buf.shape[0]
    if nblk == 1:
        m = _sweep(0, 0, n, P, C, law, W, F, S, fric, track)
    else:
        per = (n + nblk - 1) // nblk
        d2blk = W.d2blk
        for b in prange(nblk):
            d2blk[b] = _sweep(b, b * per, min(n, b * per + per), P, C, law, W, F, S, fric, track)
        m = 0.0
        for b in range(nblk):
            m = max(m, d2blk[b])
    if C.dlist.shape[0] > 0:
        m = max(m, _deferred(P, C, W, F, S, fric))
    return m


def _compile(fric: bool, track: bool):
    """The kernels of one contact law (fric) with or without the contact-duration bookkeeping (track).

    Closures over two bools only: numba keys their on-disk cache on the closure's values (pickled), so each
    of the four variants is cached and loaded like a plain function (tests/dem/test_kernel_cache.py).
    Everything they call is a module-level function, specialised by numba's literal dispatch (`literally`):
    a closure that called another closure would pickle a dispatcher, whose identity differs per process,
    and be compiled afresh in each. The block sweeps are calls, not inlined into the parallel loop: numba
    dropped the writes of an inlined sweep through the records' fields there.
    """

    @njit(cache=True, parallel=True)
    def forces(P, C, law, W, F, shift, t):
        """Forces (and torques) at the current positions into P.force (P.torque), without a step."""
        image_tables(F.box, shift, F.le_shear, W.tab)
        _step(P, C, law, W, F, (t, 0.0, 0, False), fric, track)

    @njit(cache=True, parallel=True)
    def advance(nsteps, mid_step, P, C, law, W, F, t_now, t_build, shift0):
        """Run up to nsteps (>= 1) velocity-Verlet steps.

        mid_step: the first step's kick-drift was already done (the caller just rebuilt the list).
        Returns (steps completed, needs_rebuild, time). shift0: the image offset at the last build.
        Rebuild test: an unlisted pair reaches contact only after 2D + gammadot tau (rc + 2D) >= skin.
        """
        n = P.pos.shape[0]
        dt = F.dt
        t = t_now
        done = 0
        if not mid_step:
            nblk = W.buf.shape[0]
            if nblk == 1:
                d2 = _opening(0, n, P, F, fric)
            else:
                per = (n + nblk - 1) // nblk
                d2blk = W.d2blk
                for b in prange(nblk):
                    d2blk[b] = _opening(b * per, min(n, b * per + per), P, F, fric)
                d2 = 0.0
                for b in range(nblk):
                    d2 = max(d2, d2blk[b])
            t += dt
            dmax = np.sqrt(d2)
            if 2.0 * dmax + abs(F.gammadot) * (t - t_build) * (F.rc_max + 2.0 * dmax) >= F.skin:
                return done, True, t
        while True:
            last = done + 1 >= nsteps
            image_tables(F.box, shift0 + F.le_shear * (t - t_build), F.le_shear, W.tab)
            # the step's kind as constants (numba types them literal, so each kind is its own compiled sweep:
            # half kicks and drift decided at run time cost 5x, 86 against 17 ns a particle at N = 2e4)
            if last:
                d2 = _step(P, C, law, W, F, (t, dt, 1, False), fric, track)
            else:
                d2 = _step(P, C, law, W, F, (t, dt, 2, True), fric, track)
            done += 1
            if last:
                return done, False, t
            t += dt
            dmax = np.sqrt(d2)
            if 2.0 * dmax + abs(F.gammadot) * (t - t_build) * (F.rc_max + 2.0 * dmax) >= F.skin:
                return done, True, t

    return forces, advance


_KERNELS: dict[tuple[bool, bool], tuple] = {}


def kernels(fric: bool, track: bool) -> tuple:
    """(forces, advance) compiled for one contact law and bookkeeping option (made once per process)."""
    key = (bool(fric), bool(track))
    if key not in _KERNELS:
        _KERNELS[key] = _compile(*key)
    return _KERNELS[key]


@njit(cache=True)
def cross_block(off, idx, nblk, defer):
    """Mark (defer[i] = 1) the particles of pairs whose rows lie in different blocks of nblk; return them in order."""
    n = off.shape[0] - 1
    defer[:] = 0
    if nblk <= 1:
        return np.zeros(0, dtype=np.int64)
    per = (n + nblk - 1) // nblk
    cnt = 0
    for i in range(n):
        bi = i // per
        for k in range(off[i], off[i + 1]):
            j = idx[k]
            if j // per != bi:
                if defer[i] == 0:
                    cnt += 1
                defer[i] = 1
                if defer[j] == 0:
                    cnt += 1
                defer[j] = 1
    out = np.empty(cnt, dtype=np.int64)
    q = 0
    for i in range(n):
        if defer[i] != 0:
            out[q] = i
            q += 1
    return out
