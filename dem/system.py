"""The simulated system: particle arrays, the neighbour list and its rebuilds, stepping, checkpoints.

All mutable state lives in numpy arrays and a few floats, so a checkpoint (np.savez of everything)
continues bit-identically. Every kernel is race-free (per-particle writes, or per-thread force buffers summed in a fixed
order), so a run is deterministic for a given seed and thread count. Scratch buffers (force accumulators, the list's
capacity) are not state: they are all-zero, or overwritten, between steps.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import neighbour as nbm
from .boundaries import Geometry
from .contact import dashpot_prefactor
from .integrator import advance

_ARRAYS = ("pos", "vel", "force", "radius", "mass", "inv_mass", "free", "ids", "ref", "aff",
           "nb_off", "nb_idx", "nb_img", "nb_start", "dur_sum", "dur_cnt",
           "omega", "torque", "inv_inertia", "nb_xi")
_SCALARS = ("t", "t_build", "shift0", "steps", "n_builds", "pair_steps")


@dataclass
class System:
    geo: Geometry
    pos: np.ndarray
    vel: np.ndarray
    radius: np.ndarray
    mass: np.ndarray
    free: np.ndarray
    k_n: float
    e: float
    dt: float
    skin: float
    track_contacts: bool = False
    sort_every: int = 1           # spatial sort (cache locality) every this many rebuilds; 0 = never
    mu: float = 0.0               # Coulomb friction; 0 = frictionless: no tangential force, no rotation at all
    kt_ratio: float = 2.0 / 7.0   # k_t / k_n (paper: 2/7, gamma_t = 0)
    t: float = 0.0
    steps: int = 0
    n_builds: int = 0
    pair_steps: int = 0           # sum over steps of listed pairs (diagnostic)
    force: np.ndarray = field(default=None)  # type: ignore[assignment]

    def __post_init__(self) -> None:
        n = self.pos.shape[0]
        self.pos = np.ascontiguousarray(self.pos, dtype=np.float64)
        self.vel = np.ascontiguousarray(self.vel, dtype=np.float64)
        self.radius = np.ascontiguousarray(self.radius, dtype=np.float64)
        self.mass = np.ascontiguousarray(self.mass, dtype=np.float64)
        self.free = np.ascontiguousarray(self.free, dtype=np.int8)
        self.inv_mass = np.where(self.free != 0, 1.0 / self.mass, 0.0)
        self.ids = np.arange(n, dtype=np.int64)
        if self.force is None:
            self.force = np.zeros((n, 3))
        self.ref = self.pos.copy()
        self.aff = np.zeros(n)
        self.dur_sum = np.zeros(n)
        self.dur_cnt = np.zeros(n, dtype=np.int64)
        self.omega = np.zeros((n, 3))
        self.torque = np.zeros((n, 3))
        # solid spheres, I = 2/5 m r^2; walls do not rotate
        self.inv_inertia = np.where(self.free != 0, 1.0 / (0.4 * self.mass * self.radius ** 2), 0.0)
        self.nb_xi = np.zeros((0, 3))
        self.c_pref = dashpot_prefactor(self.e)
        self.rc_max = 2.0 * float(self.radius.max())
        self.t_build = self.t
        self.shift0 = 0.0
        self.nb_off = np.zeros(n + 1, dtype=np.int64)
        self.nb_idx = np.zeros(0, dtype=np.int32)
        self.nb_img = np.zeros(0, dtype=np.uint8)
        self.nb_start = np.zeros(0)
        self._lists: list = []      # two (off, idx, img) buffer sets, alternated: the old list survives a rebuild
        self._cur = 0
        self._lists_n = n
        self._scratch: dict = {}
        self._check_box()
        self.rebuild(sort=self.sort_every > 0)
        self._initial_forces()

    @property
    def n(self) -> int:
        return self.pos.shape[0]

    def _check_box(self) -> None:
        r_list = self.rc_max + self.skin
        g = self.geo
        for name, L, per in (("Lx", g.Lx, True), ("Ly", g.Ly, g.periodic_y), ("Lz", g.Lz, True)):
            if per and L < 2.0 * r_list:
                raise ValueError(f"{name}={L!r} too small: need {name} >= 2 (d_max + skin) = {2 * r_list:.4g}")

    @property
    def nb_sx(self) -> np.ndarray:
        """x image of each list entry (decoded from nb_img; for probes and tests)."""
        return nbm.decode(self.nb_img)[0]

    @property
    def nb_sy(self) -> np.ndarray:
        return nbm.decode(self.nb_img)[1]

    @property
    def nb_sz(self) -> np.ndarray:
        return nbm.decode(self.nb_img)[2]

    def _list_buffers(self, need: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The buffer set not holding the current list, with room for `need` entries (grown by 1/4 when short)."""
        n = self.n
        if len(self._lists) != 2 or self._lists_n != n:
            self._lists = [None, None]
            self._lists_n = n
        k = 1 - self._cur
        bs = self._lists[k]
        if bs is None or bs[1].shape[0] < need:
            cap = max(need + need // 4, 64)
            bs = (np.zeros(n + 1, dtype=np.int64), np.zeros(cap, dtype=np.int32), np.zeros(cap, dtype=np.uint8))
            self._lists[k] = bs
        return bs

    def _tmp(self, name: str, shape: tuple, dtype=np.float64) -> np.ndarray:
        a = self._scratch.get(name)
        if a is None or a.shape != shape:
            a = np.zeros(shape, dtype=dtype)
            self._scratch[name] = a
        return a

    def _scan_scratch(self, nblk: int, cap: int) -> tuple[np.ndarray, np.ndarray]:
        """Per-block scratch of the parallel list fill (at least the list's capacity; empty with one thread)."""
        if nblk <= 1:
            return np.zeros(0, np.int32), np.zeros(0, np.uint8)
        a = self._scratch.get("sc_idx")
        if a is None or a.shape[0] < cap:
            self._scratch["sc_idx"] = np.zeros(cap, np.int32)
            self._scratch["sc_img"] = np.zeros(cap, np.uint8)
        return self._scratch["sc_idx"], self._scratch["sc_img"]

    def rebuild(self, sort: bool = False) -> None:
        """Wrap into the box, optionally sort spatially, rebuild the Verlet list, carry contact history."""
        g = self.geo
        box = g.box
        shift = g.le_shift(self.t)
        r_list = self.rc_max + self.skin
        ncell = nbm.cell_grid(box, g.ylen, r_list, g.lees_edwards and g.gammadot != 0.0)
        n = self.n
        # the LE offset enters only through the x stencil of image rows; 0 disables the shifted stencil
        le = shift if (g.lees_edwards and g.gammadot != 0.0) else 0.0
        perm = self._tmp("perm", (n,), np.int64)
        tmp = self._tmp("rows", (n, 3))
        need = max(int(self.nb_off[-1]) + int(self.nb_off[-1]) // 8, 8 * n)
        fric = self.mu > 0.0
        import numba
        nblk = numba.get_num_threads()
        off, idx, img = self._list_buffers(need)
        sc_idx, sc_img = self._scan_scratch(nblk, idx.shape[0])
        m = nbm.build_list(self.pos, self.vel, self.force, self.radius, self.mass, self.inv_mass, self.free,
                           self.ids, self.dur_sum, self.dur_cnt, self.omega, self.torque, self.inv_inertia, box,
                           g.ylo, g.ylen, ncell, g.periodic_y, shift, g.shear_velocity, le, self.skin, bool(sort),
                           fric, tmp, perm, off, idx, img, nblk, sc_idx, sc_img)
        if m < 0:  # rare: the list outgrew its buffers
            off, idx, img = self._list_buffers(-m)
            sc_idx, sc_img = self._scan_scratch(nblk, idx.shape[0])
            perm2 = np.empty(n, dtype=np.int64)  # the arrays are sorted already
            m = nbm.build_list(self.pos, self.vel, self.force, self.radius, self.mass, self.inv_mass, self.free,
                               self.ids, self.dur_sum, self.dur_cnt, self.omega, self.torque, self.inv_inertia, box,
                               g.ylo, g.ylen, ncell, g.periodic_y, shift, g.shear_velocity, le, self.skin, False,
                               fric, tmp, perm2, off, idx, img, nblk, sc_idx, sc_img)
        idx = idx[:m]
        img = img[:m]
        start = np.full(m, -1.0) if self.track_contacts else np.zeros(0)
        carry = (self.track_contacts or fric) and self.nb_idx.shape[0] > 0
        hmap = nbm.history_map(self.nb_off, self.nb_idx, off, idx, perm) if carry else None
        found = hmap >= 0 if carry else None
        if self.track_contacts and carry and self.nb_start.shape[0] == self.nb_idx.shape[0]:
            start[found] = self.nb_start[hmap[found]]
        if fric:
            xi = np.zeros((m, 3))
            if carry and self.nb_xi.shape[0] == self.nb_idx.shape[0]:
                xi[found] = self.nb_xi[hmap[found]]
            self.nb_xi = xi
        self.nb_off, self.nb_idx, self.nb_img, self.nb_start = off, idx, img, start
        self._cur = 1 - self._cur
        self.ref = self.pos.copy()
        self.aff = np.zeros(n)
        self.t_build = self.t
        self.shift0 = shift
        self.n_builds += 1

    def _buffers(self) -> tuple[np.ndarray, ...]:
        """Scratch for the force kernels: per-thread buffers (one block of rows per numba thread), or with one
        thread the serial sweep's accumulators; all-zero between steps."""
        import numba
        nt = numba.get_num_threads()
        n = self.n
        nr = n if self.mu > 0.0 else 0
        if nt == 1:
            buf = self._tmp("buf1", (1, 0, 3))
            tbuf = buf
        else:
            buf = self._tmp("buf", (nt, n, 3))
            tbuf = self._tmp("tbuf", (nt, nr, 3))
        acc = self._tmp("acc", (n if nt == 1 else 0, 3))
        tacc = self._tmp("tacc", (nr if nt == 1 else 0, 3))
        d2blk = self._tmp("d2blk", (nt,))
        return acc, tacc, buf, tbuf, d2blk

    def _initial_forces(self) -> None:
        from .integrator import step_forces
        g = self.geo
        fric = self.mu > 0.0
        acc, tacc, buf, tbuf, d2blk = self._buffers()
        nb_xi = self.nb_xi.copy() if fric else np.zeros((0, 3))  # an evaluation, not a step: history untouched
        step_forces(self.pos, self.vel, self.omega, self.force, self.torque, acc, tacc, buf, tbuf, d2blk,
                    self.inv_mass, self.inv_inertia, self.radius, self.mass, self.free, self.nb_off, self.nb_idx,
                    self.nb_img, g.box, self.shift0 + g.shear_velocity * (self.t - self.t_build), g.shear_velocity,
                    self.k_n, self.c_pref, self.t, False, self.nb_start, self.dur_sum, self.dur_cnt, self.ref,
                    self.aff, g.yc, g.gammadot, 0.0, False, False, fric, nb_xi, self.kt_ratio * self.k_n, self.mu)

    def run(self, nsteps: int) -> None:
        """Advance nsteps velocity-Verlet steps (rebuilding the list whenever the skin test asks)."""
        g = self.geo
        left = int(nsteps)
        mid = False
        while left > 0:
            acc, tacc, buf, tbuf, d2blk = self._buffers()
            fric = self.mu > 0.0
            done, need, t = advance(left, mid, self.pos, self.vel, self.omega, self.force, self.torque, acc, tacc, buf,
                                    tbuf, d2blk, self.inv_mass, self.inv_inertia, self.radius, self.mass, self.free,
                                    self.nb_off, self.nb_idx, self.nb_img,
                                    self.nb_start if self.track_contacts else np.zeros(0), self.dur_sum,
                                    self.dur_cnt, self.ref, self.aff, g.box, g.yc, g.gammadot, g.shear_velocity,
                                    self.k_n, self.c_pref, self.dt, self.skin, self.rc_max, self.t, self.t_build,
                                    self.shift0, self.track_contacts, fric,
                                    self.nb_xi if fric else np.zeros((0, 3)), self.kt_ratio * self.k_n, self.mu)
            self.t = t
            self.steps += done
            self.pair_steps += done * int(self.nb_off[-1])
            left -= done
            mid = False
            if need:
                sort = self.sort_every > 0 and (self.n_builds % self.sort_every == 0)
                self.rebuild(sort=sort)
                mid = True  # this step's kick-drift is done; it continues with the force

    # --- checkpoint / restart -------------------------------------------------------------------
    def state_dict(self) -> dict[str, np.ndarray]:
        d = {name: getattr(self, name) for name in _ARRAYS}
        for name in _SCALARS:
            d[name] = np.array(getattr(self, name))
        d["c_pref"] = np.array(self.c_pref)
        d["geo_gammadot"] = np.array(self.geo.gammadot)
        return d

    def load_state(self, d) -> None:
        for name in _ARRAYS:
            setattr(self, name, np.ascontiguousarray(d[name]))
        self.t = float(d["t"])
        self.t_build = float(d["t_build"])
        self.shift0 = float(d["shift0"])
        self.steps = int(d["steps"])
        self.n_builds = int(d["n_builds"])
        self.pair_steps = int(d["pair_steps"])
        self.c_pref = float(d["c_pref"])
        self.geo.gammadot = float(d["geo_gammadot"])

    def reset_contact_stats(self) -> None:
        self.dur_sum[:] = 0.0
        self.dur_cnt[:] = 0

    def kinetic_energy(self) -> float:
        f = self.free != 0
        return 0.5 * float(np.sum(self.mass[f, None] * self.vel[f] ** 2))
