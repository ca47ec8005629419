"""The simulated system: particle arrays, the neighbour list and its rebuilds, stepping, checkpoints.

All mutable state lives in numpy arrays and a few floats, so a checkpoint (np.savez of everything)
continues bit-identically. Every kernel is race-free (per-particle writes, or per-thread force buffers summed in a fixed
order), so a run is deterministic for a given seed and thread count. Scratch buffers (force accumulators, the list's
capacity) are not state: they are all-zero, or overwritten, between steps.
"""

from __future__ import annotations

from dataclasses import InitVar, dataclass, field

import numpy as np

from . import neighbour as nbm
from .boundaries import Geometry
from .contact import dashpot_prefactor, lsd_prefactor
from .integrator import cross_block, kernels
from .records import Contacts, Frame, Grid, Law, Particles, Work

_ARRAYS = (
    "pos",
    "vel",
    "force",
    "radius",
    "mass",
    "inv_mass",
    "free",
    "ids",
    "ref",
    "aff",
    "nb_off",
    "nb_idx",
    "nb_img",
    "nb_start",
    "dur_sum",
    "dur_cnt",
    "omega",
    "torque",
    "inv_inertia",
    "nb_xi",
)
_SCALARS = ("t", "t_build", "shift0", "steps", "n_builds", "pair_steps")
_EMPTY = np.zeros(0)
_EMPTY3 = np.zeros((0, 3))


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
    sort_every: int = 1  # spatial sort (cache locality) every this many rebuilds; 0 = never
    mu: float = 0.0  # Coulomb friction; 0 = frictionless: no tangential force, no rotation at all
    kt_ratio: float = 2.0 / 7.0  # k_t / k_n (paper: 2/7, gamma_t = 0)
    t: float = 0.0
    steps: int = 0
    n_builds: int = 0
    pair_steps: int = 0  # sum over steps of listed pairs (diagnostic)
    force: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))  # (n, 3) zeros unless given that shape
    # e already validated (dem.scenes.build: the scene's field, checked at its construction): the dashpot's
    # formula without a second range check; a direct caller keeps dashpot_prefactor's check
    e_checked: InitVar[bool] = False

    def __post_init__(self, e_checked: bool) -> None:
        n = self.pos.shape[0]
        self.pos = np.ascontiguousarray(self.pos, dtype=np.float64)
        self.vel = np.ascontiguousarray(self.vel, dtype=np.float64)
        self.radius = np.ascontiguousarray(self.radius, dtype=np.float64)
        self.mass = np.ascontiguousarray(self.mass, dtype=np.float64)
        self.free = np.ascontiguousarray(self.free, dtype=np.int8)
        self.inv_mass = np.where(self.free != 0, 1.0 / self.mass, 0.0)
        self.ids = np.arange(n, dtype=np.int64)
        if self.force.shape != (n, 3):
            self.force = np.zeros((n, 3))
        self.ref = self.pos.copy()
        self.aff = np.zeros(n)
        self.dur_sum = np.zeros(n)
        self.dur_cnt = np.zeros(n, dtype=np.int64)
        self.omega = np.zeros((n, 3))
        self.torque = np.zeros((n, 3))
        # solid spheres, I = 2/5 m r^2; walls do not rotate
        self.inv_inertia = np.where(self.free != 0, 1.0 / (0.4 * self.mass * self.radius**2), 0.0)
        self.nb_xi = np.zeros((0, 3))
        self.c_pref = lsd_prefactor(self.e) if e_checked else dashpot_prefactor(self.e)
        self.rc_max = 2.0 * float(self.radius.max())
        self.t_build = self.t
        self.shift0 = 0.0
        self.nb_off = np.zeros(n + 1, dtype=np.int64)
        self.nb_idx = np.zeros(0, dtype=np.int32)
        self.nb_img = np.zeros(0, dtype=np.uint8)
        self.nb_start = np.zeros(0)
        self._lists: list = []  # two (off, idx, img) buffer sets, alternated: the old list survives a rebuild
        self._cur = 0
        self._lists_n = n
        self._scratch: dict = {}
        self._defer_key: tuple | None = None
        self._list_gen = 0  # counts list changes (rebuilds, loaded states): the deferred set follows it
        self._dlist = np.zeros(0, dtype=np.int64)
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
        grid = Grid(box, g.ylo, g.ylen, ncell, g.periodic_y, shift, g.shear_velocity, le, self.skin)
        m = nbm.build_list(self.particles(), grid, bool(sort), fric, tmp, perm, off, idx, img, nblk, sc_idx, sc_img)
        if m < 0:  # rare: the list outgrew its buffers
            off, idx, img = self._list_buffers(-m)
            sc_idx, sc_img = self._scan_scratch(nblk, idx.shape[0])
            perm2 = np.empty(n, dtype=np.int64)  # the arrays are sorted already
            m = nbm.build_list(self.particles(), grid, False, fric, tmp, perm2, off, idx, img, nblk, sc_idx, sc_img)
        idx = idx[:m]
        img = img[:m]
        start = np.full(m, -1.0) if self.track_contacts else np.zeros(0)
        carry = (self.track_contacts or fric) and self.nb_idx.shape[0] > 0
        # without carry: empty, and read only where carry holds
        hmap = nbm.history_map(self.nb_off, self.nb_idx, off, idx, perm) if carry else np.zeros(0, np.int64)
        found = hmap >= 0
        if self.track_contacts and carry and self.nb_start.shape[0] == self.nb_idx.shape[0]:
            start[found] = self.nb_start[hmap[found]]
        if fric:
            xi = np.zeros((m, 3))
            if carry and self.nb_xi.shape[0] == self.nb_idx.shape[0]:
                xi[found] = self.nb_xi[hmap[found]]
            self.nb_xi = xi
        self.nb_off, self.nb_idx, self.nb_img, self.nb_start = off, idx, img, start
        self._list_gen += 1
        self._cur = 1 - self._cur
        self.ref = self.pos.copy()
        self.aff = np.zeros(n)
        self.t_build = self.t
        self.shift0 = shift
        self.n_builds += 1

    def particles(self) -> Particles:
        """The per-particle arrays as one record (views, not copies) for the kernels."""
        return Particles(
            self.pos,
            self.vel,
            self.force,
            self.omega,
            self.torque,
            self.inv_mass,
            self.inv_inertia,
            self.radius,
            self.mass,
            self.free,
            self.ids,
            self.ref,
            self.aff,
            self.dur_sum,
            self.dur_cnt,
        )

    def law(self) -> Law:
        return Law(float(self.k_n), float(self.c_pref), float(self.kt_ratio * self.k_n), float(self.mu))

    def frame(self) -> Frame:
        g = self.geo
        return Frame(
            g.box,
            float(g.yc),
            float(g.gammadot),
            float(g.shear_velocity),
            float(self.dt),
            float(self.skin),
            float(self.rc_max),
        )

    def _contacts(self, nblk: int, xi: np.ndarray | None = None) -> Contacts:
        """The list as one record; the particles of pairs across the nblk thread blocks (recomputed when the
        list or the block count changed since the last call)."""
        key = (nblk, self._list_gen)
        if self._defer_key != key:
            defer = self._tmp("defer", (self.n,), np.int8)
            self._dlist = cross_block(self.nb_off, self.nb_idx, nblk, defer)
            self._defer_key = key
        fric = self.mu > 0.0
        return Contacts(
            self.nb_off,
            self.nb_idx,
            self.nb_img,
            self.nb_start if self.track_contacts else _EMPTY,
            (self.nb_xi if xi is None else xi) if fric else _EMPTY3,
            self._scratch["defer"],
            self._dlist,
        )

    def _work(self, nblk: int) -> Work:
        """Scratch for the step: one force (and torque) buffer per thread block, all-zero between steps."""
        n = self.n
        nr = n if self.mu > 0.0 else 0
        return Work(
            self._tmp("buf", (nblk, n, 3)),
            self._tmp("tbuf", (nblk, nr, 3)),
            self._tmp("d2blk", (nblk,)),
            self._tmp("tab", (4, nbm.N_CODES)),
        )

    def _kernels(self, track: bool):
        return kernels(self.mu > 0.0, track)

    def _initial_forces(self) -> None:
        import numba

        nblk = numba.get_num_threads()
        g = self.geo
        fric = self.mu > 0.0
        xi = self.nb_xi.copy() if fric else None  # an evaluation, not a step: history untouched
        forces, _ = self._kernels(False)
        forces(
            self.particles(),
            self._contacts(nblk, xi),
            self.law(),
            self._work(nblk),
            self.frame(),
            self.shift0 + g.shear_velocity * (self.t - self.t_build),
            self.t,
        )

    def run(self, nsteps: int) -> None:
        """Advance nsteps velocity-Verlet steps (rebuilding the list whenever the skin test asks)."""
        import numba

        left = int(nsteps)
        mid = False
        _, advance = self._kernels(self.track_contacts)
        while left > 0:
            nblk = numba.get_num_threads()
            done, need, t = advance(
                left,
                mid,
                self.particles(),
                self._contacts(nblk),
                self.law(),
                self._work(nblk),
                self.frame(),
                self.t,
                self.t_build,
                self.shift0,
            )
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
        self._list_gen += 1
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
