"""Neighbour search: cell list + Verlet list with a skin, Lees-Edwards aware, built entirely inside numba.

The list is a half CSR list (each pair once, in the row of its lower index); an entry is the partner's
index (int32) and one image code (uint8): code = 25 (sx + 2) + 5 (sy + 2) + (sz + 2), the partner of i
sitting at r_j + (sx Lx + sy shift_x(t), sy Ly, sz Lz), shift_x(t) the current Lees-Edwards offset.
Positions are not wrapped between rebuilds, so the codes stay valid. Wall-wall pairs are left out (both
rigid: no force). Each rebuild wraps, sorts by cell (a counting sort: walls first, then cell order) and
fills the list in one pass into buffers reused across rebuilds.
Rebuild test (sheared frame, see `needs_rebuild`): a pair unlisted at the last build (r0 >= r_list)
can only reach contact (r < rc) after 2D + gammadot*tau*(rc + 2D) >= skin, D the largest displacement
relative to the affine flow u = gammadot (y - yc) x. Measuring in the sheared frame, not the lab frame,
is what keeps rebuilds rare in tall sheared boxes.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

N_CODES = 125  # image codes: sx in -2..2 (a one-cell x dimension under Lees-Edwards), sy, sz in -1..1


def encode(sx, sy, sz):
    """Image code of (sx, sy, sz); numpy arrays or ints."""
    return 25 * (np.asarray(sx) + 2) + 5 * (np.asarray(sy) + 2) + (np.asarray(sz) + 2)


def decode(code: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(sx, sy, sz) of image codes (int32 arrays)."""
    c = np.asarray(code, dtype=np.int32)
    return c // 25 - 2, (c // 5) % 5 - 2, c % 5 - 2


@njit(cache=True)
def image_tables(box, shift_x, shear_vel, tab):
    """Per image code c: the partner's position offset tab[0:3, c] and velocity offset in x tab[3, c] now."""
    for c in range(N_CODES):
        sx = c // 25 - 2
        sy = (c // 5) % 5 - 2
        sz = c % 5 - 2
        tab[0, c] = sx * box[0] + sy * shift_x
        tab[1, c] = sy * box[1]
        tab[2, c] = sz * box[2]
        tab[3, c] = sy * shear_vel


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


@njit(cache=True, inline="always")
def _scan_row(i, P, G, cstart, members, out_idx, out_img, base):
    """Store the partners j > i of particle i within r_i + r_j + skin (writes only below the buffer's end).

    The image of a visited cell follows from how its index wrapped, so the inner loop has no floor();
    a dimension with a single cell falls back to the nearest image per candidate. Returns the count.
    """
    pos = P.pos
    radius = P.radius
    free = P.free
    box = G.box
    ylo = G.ylo
    ylen = G.ylen
    ncell = G.ncell
    periodic_y = G.periodic_y
    le_shift = G.le_shift
    r_skin = G.skin
    Lx = box[0]
    Ly = box[1]
    Lz = box[2]
    cap = out_idx.shape[0]
    nx, ny, nz = ncell[0], ncell[1], ncell[2]
    cwx = Lx / nx
    xi = pos[i, 0]
    yi = pos[i, 1]
    zi = pos[i, 2]
    ri = radius[i] + r_skin
    wall_i = free[i] == 0
    cx = min(max(int(xi / Lx * nx), 0), nx - 1)
    cy = min(max(int((yi - ylo) / ylen * ny), 0), ny - 1)
    cz = min(max(int(zi / Lz * nz), 0), nz - 1)
    cnt = 0
    ylo_s = -1 if ny >= 3 else 0
    yhi_s = 1 if ny >= 3 else 0
    zlo_s = -1 if nz >= 3 else 0
    zhi_s = 1 if nz >= 3 else 0
    tiny = ny == 1 or nx == 1 or nz == 1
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
                if tiny:
                    # tiny box: nearest image per candidate
                    for m in range(cstart[c], cstart[c + 1]):
                        j = members[m]
                        if j <= i or (wall_i and free[j] == 0):
                            continue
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
                        if dx * dx + dy * dy + dz * dz < rl * rl:
                            if base + cnt < cap:
                                out_idx[base + cnt] = j
                                out_img[base + cnt] = 25 * (jx + 2) + 5 * (jy + 2) + (jz + 2)
                            cnt += 1
                    continue
                m1 = cstart[c + 1]
                # members of a cell are in index order: skip a cell with no partner above i (about half of
                # them once sorted by cell), start at its first member above i
                if m1 == cstart[c] or members[m1 - 1] <= i:
                    continue
                m0 = cstart[c]
                while members[m0] <= i:
                    m0 += 1
                ox = sx * Lx + sy * le_shift - xi
                oy = sy * Ly - yi
                oz = sz * Lz - zi
                code = 25 * (sx + 2) + 5 * (sy + 2) + (sz + 2)
                for m in range(m0, m1):
                    j = members[m]
                    dx = pos[j, 0] + ox
                    dy = pos[j, 1] + oy
                    dz = pos[j, 2] + oz
                    rl = ri + radius[j]
                    if dx * dx + dy * dy + dz * dz < rl * rl and not (wall_i and free[j] == 0):
                        if base + cnt < cap:
                            out_idx[base + cnt] = j
                            out_img[base + cnt] = code
                        cnt += 1
    return cnt


@njit(cache=True)
def _permute_rows(a, perm, tmp):
    n = perm.shape[0]
    for q in range(n):
        for c in range(a.shape[1]):
            tmp[q, c] = a[perm[q], c]
    for q in range(n):
        for c in range(a.shape[1]):
            a[q, c] = tmp[q, c]


@njit(cache=True)
def _permute(a, perm):
    b = a.copy()
    for q in range(perm.shape[0]):
        a[q] = b[perm[q]]


@njit(cache=True, parallel=True)
def build_list(P, G, sort, rot, tmp, perm, nb_off, nb_idx, nb_img, nblk, sc_idx, sc_img):
    """Wrap, sort by cell (if sort; walls first), fill the half list (nb_off, nb_idx, nb_img); return its length.

    P: dem.records.Particles (every per-particle array is permuted by the sort), G: dem.records.Grid.
    perm[new] = old index (identity without sort). rot: permute omega and torque too (zero without
    friction). The list is written only up to the buffers' length: a return value above it means the
    caller must grow the buffers and call again with sort=False (the arrays are sorted already).
    nblk > 1: the rows are scanned in nblk parallel blocks, each into its share of the scratch sc_idx,
    sc_img (as long as nb_idx), then copied into place; the list is the same as the serial one.
    The arrays it fills are arguments of their own: numba's parallel passes drop a write to an array taken
    out of a tuple or record argument outside a called function (the list's end, nb_off[n], was lost so).
    """
    pos = P.pos
    free = P.free
    n = pos.shape[0]
    box = G.box
    ncell = G.ncell
    wrap_positions(pos, P.vel, box, G.ylo, G.periodic_y, G.wrap_shift, G.shear_vel)
    cid = cell_index(pos, box, G.ylo, G.ylen, ncell)
    ncells = ncell[0] * ncell[1] * ncell[2]
    if sort:
        # key: walls before free particles (probes credit wall contacts by row), then the cell
        key = cid.copy()
        for i in range(n):
            if free[i] != 0:
                key[i] += ncells
        _, order = bin_particles(key, 2 * ncells)
        for q in range(n):
            perm[q] = order[q]
            cid[q] = key[order[q]] % ncells
        _permute_rows(pos, perm, tmp)
        _permute_rows(P.vel, perm, tmp)
        _permute_rows(P.force, perm, tmp)
        if rot:
            _permute_rows(P.omega, perm, tmp)
            _permute_rows(P.torque, perm, tmp)
        _permute(P.radius, perm)
        _permute(P.mass, perm)
        _permute(P.inv_mass, perm)
        _permute(free, perm)
        _permute(P.ids, perm)
        _permute(P.dur_sum, perm)
        _permute(P.dur_cnt, perm)
        _permute(P.inv_inertia, perm)
    else:
        for q in range(n):
            perm[q] = q
    cstart, members = bin_particles(cid, ncells)
    if nblk <= 1:
        m = 0
        for i in range(n):
            nb_off[i] = m
            m += _scan_row(i, P, G, cstart, members, nb_idx, nb_img, m)
        nb_off[n] = m
        return m if m <= nb_idx.shape[0] else -m
    per = (n + nblk - 1) // nblk
    capb = sc_idx.shape[0] // nblk
    used = np.zeros(nblk, dtype=np.int64)
    for b in prange(nblk):
        lo = b * per
        hi = min(n, lo + per)
        seg_i = sc_idx[b * capb : (b + 1) * capb]
        seg_c = sc_img[b * capb : (b + 1) * capb]
        m = 0
        for i in range(lo, hi):
            nb_off[i] = m  # block-local for now
            m += _scan_row(i, P, G, cstart, members, seg_i, seg_c, m)
        used[b] = m
    total = 0
    fits = True
    for b in range(nblk):
        if used[b] > capb:
            fits = False
        total += used[b]
    if not fits or total > nb_idx.shape[0]:
        return -max(total, nblk * used.max() + nblk)  # the caller grows the buffers (each block needs its share)
    start = np.zeros(nblk + 1, dtype=np.int64)
    for b in range(nblk):
        start[b + 1] = start[b] + used[b]
    for b in prange(nblk):
        lo = b * per
        hi = min(n, lo + per)
        for i in range(lo, hi):
            nb_off[i] += start[b]
        s0 = start[b]
        for q in range(used[b]):
            nb_idx[s0 + q] = sc_idx[b * capb + q]
            nb_img[s0 + q] = sc_img[b * capb + q]
    nb_off[n] = total
    return total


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


def brute_force_pairs(
    pos: np.ndarray, radius: np.ndarray, box: np.ndarray, cutoff_extra: float, periodic_y: bool, le_shift: float
) -> set[tuple[int, int]]:
    """All pairs i<j closer than r_i + r_j + cutoff_extra (nearest image, Lees-Edwards aware): the test oracle."""
    n = pos.shape[0]
    out: set[tuple[int, int]] = set()
    Lx, Ly, Lz = box
    for i in range(n):
        d = pos[i + 1 :] - pos[i]
        if periodic_y:
            sy = -np.floor(d[:, 1] / Ly + 0.5)
            d[:, 1] += sy * Ly
            d[:, 0] += sy * le_shift
        d[:, 0] -= np.floor(d[:, 0] / Lx + 0.5) * Lx
        d[:, 2] -= np.floor(d[:, 2] / Lz + 0.5) * Lz
        r = np.sqrt((d**2).sum(axis=1))
        hit = np.nonzero(r < radius[i] + radius[i + 1 :] + cutoff_extra)[0]
        out.update((i, i + 1 + int(k)) for k in hit)
    return out
