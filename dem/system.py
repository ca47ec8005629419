"""The simulated system: particle arrays, the neighbour list and its rebuilds, stepping, checkpoints.

All mutable state lives in numpy arrays and a few floats, so a checkpoint (np.savez of everything)
continues bit-identically. Every kernel is race-free (per-particle writes, or per-thread force buffers summed in a fixed
order), so a run is deterministic for a given seed and thread count.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import neighbour as nbm
from .boundaries import Geometry
from .contact import dashpot_prefactor
from .integrator import advance

_ARRAYS = ("pos", "vel", "force", "radius", "mass", "inv_mass", "free", "ids", "ref", "aff", "disp2",
           "nb_off", "nb_idx", "nb_sx", "nb_sy", "nb_sz", "nb_start", "dur_sum", "dur_cnt",
           "omega", "torque", "inv_inertia", "nb_xi")
_PER_PARTICLE = ("pos", "vel", "force", "radius", "mass", "inv_mass", "free", "ids", "dur_sum", "dur_cnt",
                 "omega", "torque", "inv_inertia")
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
    sort_every: int = 20          # spatial sort (cache locality) every this many rebuilds; 0 = never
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
        self.disp2 = np.zeros(n)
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
        self.nb_sx = np.zeros(0, dtype=np.int32)
        self.nb_sy = np.zeros(0, dtype=np.int8)
        self.nb_sz = np.zeros(0, dtype=np.int8)
        self.nb_start = np.zeros(0)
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

    def rebuild(self, sort: bool = False) -> None:
        """Wrap into the box, optionally sort spatially, rebuild the Verlet list, carry contact history."""
        g = self.geo
        box = g.box
        shift = g.le_shift(self.t)
        nbm.wrap_positions(self.pos, self.vel, box, g.ylo, g.periodic_y, shift, g.shear_velocity)
        r_list = self.rc_max + self.skin
        ncell = nbm.cell_grid(box, g.ylen, r_list, g.lees_edwards and g.gammadot != 0.0)
        cid = nbm.cell_index(self.pos, box, g.ylo, g.ylen, ncell)
        n = self.n
        if sort:
            perm = np.argsort(cid, kind="stable")
            for name in _PER_PARTICLE:
                setattr(self, name, np.ascontiguousarray(getattr(self, name)[perm]))
            cid = cid[perm]
        else:
            perm = np.arange(n, dtype=np.int64)
        cstart, members = nbm.bin_particles(cid, int(ncell.prod()))
        # the LE offset enters only through the x stencil of image rows; 0 disables the shifted stencil
        le = shift if (g.lees_edwards and g.gammadot != 0.0) else 0.0
        counts = nbm.count_neighbours(self.pos, self.radius, box, g.ylo, g.ylen, ncell, g.periodic_y, le,
                                      cstart, members, self.skin)
        off = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(counts, out=off[1:])
        m = int(off[-1])
        idx = np.empty(m, dtype=np.int32)
        sx = np.empty(m, dtype=np.int32)
        sy = np.empty(m, dtype=np.int8)
        sz = np.empty(m, dtype=np.int8)
        nbm.fill_neighbours(self.pos, self.radius, box, g.ylo, g.ylen, ncell, g.periodic_y, le, cstart, members,
                            self.skin, off, idx, sx, sy, sz)
        start = np.full(m, -1.0)
        carry = (self.track_contacts or self.mu > 0.0) and self.nb_idx.shape[0] > 0
        hmap = nbm.history_map(self.nb_off, self.nb_idx, off, idx, perm) if carry else None
        found = hmap >= 0 if carry else None
        if self.track_contacts and carry:
            start[found] = self.nb_start[hmap[found]]
        if self.mu > 0.0:
            xi = np.zeros((m, 3))
            if carry and self.nb_xi.shape[0] == self.nb_idx.shape[0]:
                xi[found] = self.nb_xi[hmap[found]]
            self.nb_xi = xi
        self.nb_off, self.nb_idx, self.nb_sx, self.nb_sy, self.nb_sz, self.nb_start = off, idx, sx, sy, sz, start
        self.ref = self.pos.copy()
        self.aff = np.zeros(n)
        self.t_build = self.t
        self.shift0 = shift
        self.n_builds += 1

    def _buffer(self) -> np.ndarray:
        """Per-thread force buffers (one block of rows per numba thread)."""
        import numba
        nt = numba.get_num_threads()
        if getattr(self, "_buf", None) is None or self._buf.shape[0] != nt or self._buf.shape[1] != self.n:
            self._buf = np.zeros((nt, self.n, 3))
        return self._buf

    def _tbuffer(self) -> np.ndarray:
        b = self._buffer()
        if getattr(self, "_tbuf", None) is None or self._tbuf.shape != b.shape:
            self._tbuf = np.zeros(b.shape)
        return self._tbuf

    def _initial_forces(self) -> None:
        from .contact import compute_forces, compute_forces_friction
        g = self.geo
        if self.mu > 0.0:
            compute_forces_friction(self.pos, self.vel, self.omega, self.radius, self.mass, self.free, self.force,
                                    self.torque, self.nb_off, self.nb_idx, self.nb_sx, self.nb_sy, self.nb_sz, g.box,
                                    self.shift0, g.shear_velocity, self.k_n, self.c_pref, self.t, False,
                                    self.nb_start, self.dur_sum, self.dur_cnt, self._buffer(), self._tbuffer(),
                                    self.inv_mass, self.inv_inertia, 0.0, self.nb_xi.copy(),
                                    self.kt_ratio * self.k_n, self.mu, 0.0)
            return
        compute_forces(self.pos, self.vel, self.radius, self.mass, self.free, self.force, self.nb_off, self.nb_idx,
                       self.nb_sx, self.nb_sy, self.nb_sz, g.box, self.shift0, g.shear_velocity, self.k_n,
                       self.c_pref, self.t, False, self.nb_start, self.dur_sum, self.dur_cnt, self._buffer(),
                       self.inv_mass, 0.0)

    def run(self, nsteps: int) -> None:
        """Advance nsteps velocity-Verlet steps (rebuilding the list whenever the skin test asks)."""
        g = self.geo
        box = g.box
        left = int(nsteps)
        mid = False
        while left > 0:
            if self.mu > 0.0:
                done, need, t = self._advance_friction(left, mid)
            else:
                done, need, t = advance(left, mid, self.pos, self.vel, self.force, self.inv_mass, self.radius, self.mass,
                                    self.free, self.nb_off, self.nb_idx, self.nb_sx, self.nb_sy, self.nb_sz,
                                    self.nb_start, self.dur_sum, self.dur_cnt, self.ref, self.aff, self.disp2, box,
                                    g.yc, g.gammadot, g.shear_velocity, self.k_n, self.c_pref, self.dt, self.skin,
                                    self.rc_max, self.t, self.t_build, self.shift0, self.track_contacts,
                                    self._buffer())
            # (frictional runs take the branch above)
            self.t = t
            self.steps += done
            self.pair_steps += done * int(self.nb_off[-1])
            left -= done
            mid = False
            if need:
                sort = self.sort_every > 0 and (self.n_builds % self.sort_every == 0)
                self.rebuild(sort=sort)
                mid = True  # this step's kick-drift is done; it continues with the force

    def _advance_friction(self, left: int, mid: bool):
        from .integrator import advance_friction
        g = self.geo
        return advance_friction(left, mid, self.pos, self.vel, self.force, self.inv_mass, self.radius, self.mass,
                                self.free, self.nb_off, self.nb_idx, self.nb_sx, self.nb_sy, self.nb_sz,
                                self.nb_start, self.dur_sum, self.dur_cnt, self.ref, self.aff, self.disp2, g.box,
                                g.yc, g.gammadot, g.shear_velocity, self.k_n, self.c_pref, self.dt, self.skin,
                                self.rc_max, self.t, self.t_build, self.shift0, self.track_contacts,
                                self._buffer(), self.omega, self.torque, self.inv_inertia, self._tbuffer(),
                                self.nb_xi, self.kt_ratio * self.k_n, self.mu)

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
