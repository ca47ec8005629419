"""Probes: granular temperature, stress tensor (kinetic + contact virial), elastic energy, contact
durations and collision frequency, slice profiles, block-averaged error bars and a steady-state test.

T is the fluctuation about the local mean velocity: the imposed profile gammadot (y - yc) in simple
shear (positions are unwrapped between rebuilds, so y and vx stay consistent), the slice mean in plane
shear, zero in cooling (total momentum is removed at the start).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from .system import System


@njit(cache=True, parallel=True)
def _pair_sums(pos, vel, radius, mass, free, nb_off, nb_idx, nb_sx, nb_sy, nb_sz, box, shift_x, shear_vel,
               k_n, c_pref, yc, gammadot, out):
    """Per-particle partial sums, out[i] = (m C C: xx yy zz xy xz yz, virial r f: same 6, E_el, contacts)."""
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


@dataclass
class Snapshot:
    t: float
    T: float             # granular temperature per unit mass (m^2/s^2)
    stress: np.ndarray   # 3x3 total (kinetic + contact), positive in compression
    stress_kin: np.ndarray
    E_kin: float         # fluctuating kinetic energy
    E_el: float          # elastic energy stored in overlaps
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


def snapshot(sys: System, volume: float | None = None, yc: float | None = None,
             gammadot: float | None = None) -> Snapshot:
    """Homogeneous probes about the affine profile of the system's geometry (or the one given)."""
    g = sys.geo
    out = np.empty((sys.n, 14))
    shift = sys.shift0 + g.shear_velocity * (sys.t - sys.t_build)
    _pair_sums(sys.pos, sys.vel, sys.radius, sys.mass, sys.free, sys.nb_off, sys.nb_idx, sys.nb_sx, sys.nb_sy,
               sys.nb_sz, g.box, shift, g.shear_velocity, sys.k_n, sys.c_pref,
               g.yc if yc is None else yc, g.gammadot if gammadot is None else gammadot, out)
    s = out.sum(axis=0)
    V = g.volume if volume is None else volume
    kin = _tensor(s[0:6])
    vir = _tensor(s[6:12])
    mfree = float(sys.mass[sys.free != 0].sum())
    T = float(np.trace(kin) / (3.0 * mfree))
    return Snapshot(t=sys.t, T=T, stress=(kin + vir) / V, stress_kin=kin / V, E_kin=0.5 * float(np.trace(kin)),
                    E_el=float(s[12]), contacts=int(s[13]))


def contact_stats(sys: System, elapsed: float) -> tuple[float, float, int]:
    """(mean contact duration t'_DEM, collisions per particle per unit time, number of ended contacts)."""
    cnt = int(sys.dur_cnt.sum())
    nfree = int((sys.free != 0).sum())
    mean = float(sys.dur_sum.sum() / cnt) if cnt else float("nan")
    freq = 2.0 * cnt / (nfree * elapsed) if elapsed > 0 and nfree else float("nan")
    return mean, freq, cnt


def slice_profiles(sys: System, y0: float, y1: float, nslices: int) -> dict[str, np.ndarray]:
    """Per-slice mean u (x, y, z), T about the slice mean, solid fraction (exact sphere-slab volumes)."""
    f = sys.free != 0
    y = sys.pos[f, 1]
    v = sys.vel[f]
    m = sys.mass[f]
    r = sys.radius[f]
    edges = np.linspace(y0, y1, nslices + 1)
    k = np.clip(((y - y0) / (y1 - y0) * nslices).astype(np.int64), 0, nslices - 1)
    M = np.bincount(k, weights=m, minlength=nslices)
    u = np.stack([np.bincount(k, weights=m * v[:, c], minlength=nslices) for c in range(3)], axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = u / M[:, None]
    C2 = ((v - u[k]) ** 2).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        T = np.bincount(k, weights=m * C2, minlength=nslices) / (3.0 * M)
    # volume of each sphere inside each slab: integral of pi (r^2 - s^2) over the overlap
    vol = np.zeros(nslices)
    for s in range(nslices):
        a = np.clip(edges[s] - y, -r, r)
        b = np.clip(edges[s + 1] - y, -r, r)
        vol[s] = np.sum(math.pi * (r * r * (b - a) - (b ** 3 - a ** 3) / 3.0))
    area = sys.geo.Lx * sys.geo.Lz
    phi = vol / (area * np.diff(edges))
    yc = 0.5 * (edges[1:] + edges[:-1])
    return {"y": yc, "ux": u[:, 0], "uy": u[:, 1], "uz": u[:, 2], "T": T, "phi": phi, "mass": M}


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
    blocks shorter than the correlation time underestimate the error.
    """
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return float("nan"), float("nan")
    if min(nblocks, x.size) < 2:
        return float(x.mean()), float("nan")
    errs = [_block_error(x, nb) for nb in (max(2, nblocks // 2), nblocks, 2 * nblocks) if nb <= x.size]
    return float(x.mean()), max(errs)


def steady_state_test(x: np.ndarray, nblocks: int = 10, nsigma: float = 3.0) -> dict[str, float | bool]:
    """Steady if the two halves of the averaging window agree within nsigma combined block errors."""
    x = np.asarray(x, dtype=float)
    h = x.size // 2
    if h < 4:
        return {"steady": False, "drift": float("nan"), "drift_sigma": float("nan")}
    nb = max(2, nblocks // 2)
    m1, e1 = float(x[:h].mean()), _block_error(x[:h], nb)
    m2, e2 = float(x[h:].mean()), _block_error(x[h:], nb)
    sig = math.hypot(e1, e2)
    drift = m2 - m1
    return {"steady": bool(abs(drift) <= nsigma * sig) if sig > 0 else bool(drift == 0),
            "drift": float(drift), "drift_sigma": float(sig)}
