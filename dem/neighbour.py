"""Neighbour search: cell list + Verlet list with a skin, Lees-Edwards aware.

The list is a half CSR list (each pair once, in the row of its lower index) with integer image codes (sx, sy, sz):
the partner of i in entry k sits at r_j + (sx Lx + sy shift_x(t), sy Ly, sz Lz), with shift_x(t) the
current Lees-Edwards offset. Positions are not wrapped between rebuilds, so the codes stay valid.
Rebuild test (sheared frame, see `needs_rebuild`): a pair unlisted at the last build (r0 >= r_list)
can only reach contact (r < rc) after 2D + gammadot*tau*(rc + 2D) >= skin, D the largest displacement
relative to the affine flow u = gammadot (y - yc) x. Measuring in the sheared frame, not the lab frame,
is what keeps rebuilds rare in tall sheared boxes.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange


@njit(cache=True)
def wrap_positions(pos, vel, box, ylo, periodic_y, le_shift, shear_vel):
    """Map particles back into the box; crossing y under Lees-Edwards shifts x by the offset and vx by gammadot*Ly."""
    n = pos.shape[0]
    Lx = box[0]
    Ly = box[1]
    Lz = box[2]
    for i in range(n):
        if periodic_y:
            while pos[i, 1] >= ylo + Ly:
                pos[i, 1] -= Ly
                pos[i, 0] -= le_shift
                vel[i, 0] -= shear_vel
            while pos[i, 1] < ylo:
                pos[i, 1] += Ly
                pos[i, 0] += le_shift
                vel[i, 0] += shear_vel
        pos[i, 0] -= math.floor(pos[i, 0] / Lx) * Lx
        if pos[i, 0] >= Lx:  # floor rounding at the edge
            pos[i, 0] = 0.0
        pos[i, 2] -= math.floor(pos[i, 2] / Lz) * Lz
        if pos[i, 2] >= Lz:
            pos[i, 2] = 0.0


def cell_grid(box: np.ndarray, ylen: float, r_list: float, lees_edwards: bool) -> np.ndarray:
    """Cells per dimension: >= 3 (>= 4 in x under Lees-Edwards, whose shifted stencil spans 4 cells) or else 1.

    One cell in a dimension means: search the whole extent there by minimum image (only tiny boxes).
    """
    nx = int(box[0] // r_list)
    ny = int(ylen // r_list)
    nz = int(box[2] // r_list)
    if nx < (4 if lees_edwards else 3):
        nx = 1
    if ny < 3:
        ny = 1
        if lees_edwards:
            nx = 1
    if nz < 3:
        nz = 1
    return np.array([nx, ny, nz], dtype=np.int64)


@njit(cache=True)
def cell_index(pos, box, ylo, ylen, ncell):
    n = pos.shape[0]
    cid = np.empty(n, dtype=np.int64)
    nx, ny, nz = ncell[0], ncell[1], ncell[2]
    for i in range(n):
        cx = int(pos[i, 0] / box[0] * nx)
        cy = int((pos[i, 1] - ylo) / ylen * ny)
        cz = int(pos[i, 2] / box[2] * nz)
        cx = min(max(cx, 0), nx - 1)
        cy = min(max(cy, 0), ny - 1)
        cz = min(max(cz, 0), nz - 1)
        cid[i] = (cx * ny + cy) * nz + cz
    return cid


@njit(cache=True)
def bin_particles(cid, ncells):
    """Counting sort of particles by cell (serial, so the order inside a cell is by particle index)."""
    counts = np.zeros(ncells + 1, dtype=np.int64)
    for i in range(cid.shape[0]):
        counts[cid[i] + 1] += 1
    for c in range(ncells):
        counts[c + 1] += counts[c]
    fill = counts[:-1].copy()
    members = np.empty(cid.shape[0], dtype=np.int64)
    for i in range(cid.shape[0]):
        members[fill[cid[i]]] = i
        fill[cid[i]] += 1
    return counts, members


@njit(cache=True)
def _scan_row(i, pos, radius, box, ylo, ylen, ncell, periodic_y, le_shift, cstart, members, r_skin,
              write, out_idx, out_sx, out_sy, out_sz, base):
    """Visit the candidate cells of particle i; count (write=False) or store its partners within rc + skin.

    The image of a visited cell follows from how its index wrapped, so the inner loop has no floor();
    a dimension with a single cell falls back to the nearest image per candidate.
    """
    Lx = box[0]
    Ly = box[1]
    Lz = box[2]
    nx, ny, nz = ncell[0], ncell[1], ncell[2]
    cwx = Lx / nx
    xi = pos[i, 0]
    yi = pos[i, 1]
    zi = pos[i, 2]
    ri = radius[i] + r_skin
    cx = min(max(int(xi / Lx * nx), 0), nx - 1)
    cy = min(max(int((yi - ylo) / ylen * ny), 0), ny - 1)
    cz = min(max(int(zi / Lz * nz), 0), nz - 1)
    cnt = 0
    ylo_s = -1 if ny >= 3 else 0
    yhi_s = 1 if ny >= 3 else 0
    zlo_s = -1 if nz >= 3 else 0
    zhi_s = 1 if nz >= 3 else 0
    for ddy in range(ylo_s, yhi_s + 1):
        cyy = cy + ddy
        sy = 0
        if cyy < 0:
            if not periodic_y:
                continue
            cyy += ny
            sy = -1
        elif cyy >= ny:
            if not periodic_y:
                continue
            cyy -= ny
            sy = 1
        # x stencil: 3 cells, or 4 cells shifted by the Lees-Edwards offset for an image row
        if nx == 1:
            xs0 = 0
            nxs = 1
        elif sy != 0 and le_shift != 0.0:
            xs0 = int(math.floor((cx * cwx - cwx - sy * le_shift) / cwx))
            nxs = 4
        else:
            xs0 = cx - 1
            nxs = 3
        for a in range(nxs):
            craw = xs0 + a
            sx = craw // nx  # floor division: how many boxes the visited x cell lies to the right
            cxx = craw - sx * nx
            for ddz in range(zlo_s, zhi_s + 1):
                czr = cz + ddz
                sz = czr // nz
                czz = czr - sz * nz
                c = (cxx * ny + cyy) * nz + czz
                if ny == 1 or nx == 1 or nz == 1:
                    # tiny box: nearest image per candidate
                    for m in range(cstart[c], cstart[c + 1]):
                        j = members[m]
                        dy = pos[j, 1] - yi
                        jy = 0
                        if periodic_y:
                            jy = -int(math.floor(dy / Ly + 0.5))
                            dy += jy * Ly
                        dx = pos[j, 0] + jy * le_shift - xi
                        jx = -int(math.floor(dx / Lx + 0.5))
                        dx += jx * Lx
                        dz = pos[j, 2] - zi
                        jz = -int(math.floor(dz / Lz + 0.5))
                        dz += jz * Lz
                        rl = ri + radius[j]
                        if j > i and dx * dx + dy * dy + dz * dz < rl * rl:
                            if write:
                                out_idx[base + cnt] = j
                                out_sx[base + cnt] = jx
                                out_sy[base + cnt] = jy
                                out_sz[base + cnt] = jz
                            cnt += 1
                    continue
                ox = sx * Lx + sy * le_shift - xi
                oy = sy * Ly - yi
                oz = sz * Lz - zi
                for m in range(cstart[c], cstart[c + 1]):
                    j = members[m]
                    dx = pos[j, 0] + ox
                    dy = pos[j, 1] + oy
                    dz = pos[j, 2] + oz
                    rl = ri + radius[j]
                    if j > i and dx * dx + dy * dy + dz * dz < rl * rl:
                        if write:
                            out_idx[base + cnt] = j
                            out_sx[base + cnt] = sx
                            out_sy[base + cnt] = sy
                            out_sz[base + cnt] = sz
                        cnt += 1
    return cnt


@njit(cache=True, parallel=True)
def count_neighbours(pos, radius, box, ylo, ylen, ncell, periodic_y, le_shift, cstart, members, skin):
    n = pos.shape[0]
    counts = np.zeros(n, dtype=np.int64)
    d_i = np.zeros(1, dtype=np.int32)
    d_b = np.zeros(1, dtype=np.int8)
    for i in prange(n):
        counts[i] = _scan_row(i, pos, radius, box, ylo, ylen, ncell, periodic_y, le_shift, cstart, members,
                              skin, False, d_i, d_i, d_b, d_b, 0)
    return counts


@njit(cache=True, parallel=True)
def fill_neighbours(pos, radius, box, ylo, ylen, ncell, periodic_y, le_shift, cstart, members, skin,
                    nb_off, nb_idx, nb_sx, nb_sy, nb_sz):
    n = pos.shape[0]
    for i in prange(n):
        _scan_row(i, pos, radius, box, ylo, ylen, ncell, periodic_y, le_shift, cstart, members, skin,
                  True, nb_idx, nb_sx, nb_sy, nb_sz, nb_off[i])


@njit(cache=True, parallel=True)
def history_map(old_off, old_idx, new_off, new_idx, perm):
    """For each new list entry, the old entry of the same pair (or -1): carries per-contact state.

    perm[new] = old particle index (spatial sorting); a pair sits in the row of its lower index, in the
    old list as in the new, and is matched by the partner's identity.
    """
    n = new_off.shape[0] - 1
    out = np.full(new_idx.shape[0], -1, dtype=np.int64)
    for i in prange(n):
        for k in range(new_off[i], new_off[i + 1]):
            io = perm[i]
            jo = perm[new_idx[k]]
            if jo < io:
                io, jo = jo, io
            for ko in range(old_off[io], old_off[io + 1]):
                if old_idx[ko] == jo:
                    out[k] = ko
                    break
    return out


@njit(cache=True)
def max_norm(disp2, free):
    m = 0.0
    for i in range(disp2.shape[0]):
        if free[i] != 0 and disp2[i] > m:
            m = disp2[i]
    return math.sqrt(m)


def brute_force_pairs(pos: np.ndarray, radius: np.ndarray, box: np.ndarray, cutoff_extra: float,
                      periodic_y: bool, le_shift: float) -> set[tuple[int, int]]:
    """All pairs i<j closer than r_i + r_j + cutoff_extra (nearest image, Lees-Edwards aware): the test oracle."""
    n = pos.shape[0]
    out: set[tuple[int, int]] = set()
    Lx, Ly, Lz = box
    for i in range(n):
        d = pos[i + 1:] - pos[i]
        if periodic_y:
            sy = -np.floor(d[:, 1] / Ly + 0.5)
            d[:, 1] += sy * Ly
            d[:, 0] += sy * le_shift
        d[:, 0] -= np.floor(d[:, 0] / Lx + 0.5) * Lx
        d[:, 2] -= np.floor(d[:, 2] / Lz + 0.5) * Lz
        r = np.sqrt((d ** 2).sum(axis=1))
        hit = np.nonzero(r < radius[i] + radius[i + 1:] + cutoff_extra)[0]
        out.update((i, i + 1 + int(k)) for k in hit)
    return out
