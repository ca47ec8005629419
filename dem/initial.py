"""Initial states: random overlap-free placement and Maxwellian velocities.

Below phi ~ 0.3 random sequential addition (truly random); above it a randomly depleted FCC lattice
with random jitter (random addition jams near 0.38), which the first strain units melt.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def _rsa(n, radius, lo, hi, periodic, seed_pts, max_tries):
    # cell grid of size >= largest diameter; periodic dims use nearest image
    np.random.seed(seed_pts)
    L = hi - lo
    dmax = 2.0 * radius.max()
    nc = np.empty(3, dtype=np.int64)
    for a in range(3):
        nc[a] = max(1, int(L[a] // dmax))
    cap = 64
    grid = -np.ones((nc[0], nc[1], nc[2], cap), dtype=np.int64)
    fill = np.zeros((nc[0], nc[1], nc[2]), dtype=np.int64)
    pos = np.empty((n, 3))
    for i in range(n):
        placed = False
        for _ in range(max_tries):
            p = np.empty(3)
            for a in range(3):
                w = L[a] - (0.0 if periodic[a] else 2.0 * radius[i])
                p[a] = lo[a] + (0.0 if periodic[a] else radius[i]) + np.random.random() * w
            c = np.empty(3, dtype=np.int64)
            for a in range(3):
                c[a] = min(nc[a] - 1, int((p[a] - lo[a]) / L[a] * nc[a]))
            ok = True
            for dx in range(-1, 2):
                for dy in range(-1, 2):
                    for dz in range(-1, 2):
                        cc = np.array([c[0] + dx, c[1] + dy, c[2] + dz])
                        skip = False
                        for a in range(3):
                            if cc[a] < 0 or cc[a] >= nc[a]:
                                if periodic[a]:
                                    cc[a] %= nc[a]
                                else:
                                    skip = True
                        if skip:
                            continue
                        for q in range(fill[cc[0], cc[1], cc[2]]):
                            j = grid[cc[0], cc[1], cc[2], q]
                            r2 = 0.0
                            for a in range(3):
                                dd = pos[j, a] - p[a]
                                if periodic[a]:
                                    dd -= math.floor(dd / L[a] + 0.5) * L[a]
                                r2 += dd * dd
                            if r2 < (radius[i] + radius[j]) ** 2:
                                ok = False
                                break
                        if not ok:
                            break
                    if not ok:
                        break
                if not ok:
                    break
            if ok:
                if fill[c[0], c[1], c[2]] >= cap:
                    return pos, i  # too crowded for this grid
                grid[c[0], c[1], c[2], fill[c[0], c[1], c[2]]] = i
                fill[c[0], c[1], c[2]] += 1
                pos[i] = p
                placed = True
                break
        if not placed:
            return pos, i
    return pos, n


def _lattice_sites(L: np.ndarray, dmax: float, periodic, fcc: bool) -> tuple[np.ndarray, float]:
    """Sites of an FCC (or simple cubic) lattice fitted to the box, nearest-neighbour distance >= dmax."""
    a_min = math.sqrt(2.0) * dmax if fcc else dmax
    ncell, a = [], []
    for k in range(3):
        if periodic[k]:
            nk = int(L[k] // a_min)
            ncell.append(max(nk, 0))
            a.append(L[k] / nk if nk > 0 else math.inf)
        else:
            usable = L[k] - dmax  # centres within [r, L - r]
            if fcc:
                nk = int(usable / a_min + 0.5)  # layers at 0 .. (nk - 1/2) a
                a.append(usable / max(nk - 0.5, 0.5))
            else:
                nk = int(usable / a_min) + 1  # layers at 0 .. (nk - 1) a
                a.append(usable / max(nk - 1, 1))
            ncell.append(nk)
    if min(ncell) < 1:
        return np.zeros((0, 3)), 0.0
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]]) if fcc else np.zeros((1, 3))
    grid = np.stack(np.meshgrid(*[np.arange(c) for c in ncell], indexing="ij"), axis=-1).reshape(-1, 3)
    sites = (grid[:, None, :] + basis[None, :, :]).reshape(-1, 3) * np.array(a)
    for k in range(3):
        if not periodic[k]:
            sites[:, k] += 0.5 * dmax
            sites = sites[sites[:, k] <= L[k] - 0.5 * dmax + 1e-12]
    nn = min(a) / math.sqrt(2.0) if fcc else min(a)
    return sites, nn


def _lattice(
    n: int,
    radius: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    periodic: tuple[bool, bool, bool],
    rng: np.random.Generator,
) -> np.ndarray:
    dmax = 2.0 * float(radius.max())
    L = hi - lo
    best = max((_lattice_sites(L, dmax, periodic, fcc) for fcc in (True, False)), key=lambda x: x[0].shape[0])
    sites, nn = best
    if sites.shape[0] < n:
        raise ValueError(
            f"phi is out of range for {n} particles: allowed a phi whose box holds {n} "
            f"overlap-free lattice sites for the start (this box holds {sites.shape[0]}); "
            f"lower phi, or use more particles (a larger box fits the lattice better)"
        )
    sites = sites + lo
    keep = rng.choice(sites.shape[0], size=n, replace=False)
    pts = sites[np.sort(keep)]
    # jitter inside a ball small enough to keep every pair apart
    jit = max(0.0, 0.5 * (nn - dmax)) * 0.999
    v = rng.normal(size=(n, 3))
    v /= np.linalg.norm(v, axis=1)[:, None]
    pts += v * (jit * rng.random(n) ** (1.0 / 3.0))[:, None]
    for k in range(3):
        if periodic[k]:
            pts[:, k] = lo[k] + np.mod(pts[:, k] - lo[k], L[k])
        else:
            pts[:, k] = np.clip(pts[:, k], lo[k] + 0.5 * dmax, hi[k] - 0.5 * dmax)
    return pts


def place(
    n: int, radius: np.ndarray, lo, hi, periodic: tuple[bool, bool, bool], rng: np.random.Generator
) -> np.ndarray:
    """n overlap-free centres in the box [lo, hi) (non-periodic walls keep centres >= r inside)."""
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    vol = float(np.prod(hi - lo))
    phi = float(np.sum(4.0 / 3.0 * math.pi * radius**3)) / vol
    if phi < 0.3:
        pos, k = _rsa(n, radius, lo, hi, np.array(periodic), int(rng.integers(2**31 - 1)), 20000)
        if k == n:
            return pos
    return _lattice(n, radius, lo, hi, periodic, rng)


def maxwellian(mass: np.ndarray, T: float, rng: np.random.Generator) -> np.ndarray:
    """Velocities with temperature T per unit mass, zero total momentum, rescaled to T exactly."""
    n = mass.shape[0]
    v = rng.normal(size=(n, 3)) * math.sqrt(T)
    v -= (mass[:, None] * v).sum(axis=0) / mass.sum()
    T_now = float((mass[:, None] * v**2).sum() / (3.0 * mass.sum()))
    if T_now > 0:
        v *= math.sqrt(T / T_now)
    return v
