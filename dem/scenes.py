"""Scene parameters (dataclasses) and builders: Lees-Edwards simple shear, plane shear between
glued-particle walls (paper Sec. IV.B), homogeneous cooling.

The physical fields (material, contact, geometry, driving, initial state) are pydriver.theory.scene's: a
DEM dataclass takes each one's default, unit, range and doc from that scene class (`_phys`; the material
and contact fields every scene has are declared once, in Common). The dataclasses are frozen and
validated once, at construction: the scene of the physical fields is built (a bad value raises
pydriver.theory.validation.ParameterError naming the key) and kept (`to_scene()`), then the numerics and
the DEM-only rules are checked. A changed copy is `dataclasses.replace(p, ...)`, validated afresh. Their
names are the scene's, with three differences the DEM keeps: simple shear's `T0` is the initial
temperature over (gammadot d)^2 (the scene's T0 / (gammadot d)^2; 1 at the defaults); `kn` = 0 means
"from kstar" (cooling: from `tc_tE0`) and a `kn` > 0 overrides them; a scene's contact time `tc` in s
reaches the DEM as its `kn` (from_scene).
The numerics (dt, skin, seed, threads, samples, run length, budget) are the DEM's own fields with their
ranges (`_f`), checked at construction with the DEM-only rules: phi <= 0.62 for the random placement and
at least 5 free particles per profile slice; build() checks dt <= t_DEM/50 and the runners the
particle-step budget.
`from_scene(scene, numerics)` gives the dataclass for a scene and a DemNumerics (the scene is not
validated again).
"""

from __future__ import annotations

import math
from dataclasses import InitVar, dataclass, field, fields
from typing import Any, ClassVar

import numpy as np

from pydriver.theory import scene as sc
from pydriver.theory.contact import lsd_time  # t_DEM's formula: e was checked once, by the scene
from pydriver.theory.material import SizeDistribution
from pydriver.theory.validation import PHI_MAX, ParameterError

from .boundaries import Geometry, wall_layer
from .contact import kn_from_kstar, lsd_prefactor
from .initial import maxwellian, place
from .system import System

INF = math.inf


def _f(default: Any, lo: float, hi: float, doc: str, integer: bool = False, lo_open: bool = False) -> Any:
    """A numerics field of the DEM, with its range (checked at construction, _check_numerics)."""
    return field(default=default, metadata={"lo": lo, "hi": hi, "doc": doc, "int": integer, "lo_open": lo_open})


_SAME = object()


def _phys(scene_cls: type, name: str, default: Any = _SAME, doc: str = "", lo_open: bool | None = None) -> Any:
    """A physical field: default, unit, range and doc from pydriver.theory.scene's `scene_cls` (the scene
    validates it); `default`/`doc`/`lo_open` only where the DEM's field means something more (kn = 0: from
    kstar). The metadata gives the range as the numerics' check does (lo, hi, lo_open, int), for --keys
    and callers that list the keys; `hi_open` says whether hi itself is allowed."""
    spec = sc.specs(scene_cls)[name]
    md: dict[str, Any] = {"doc": f"{spec.doc} ({spec.unit}){doc}", "unit": spec.unit, "scene": name}
    if spec.kind is str:
        md.update({"choices": spec.choices} if spec.choices else {"text": True})
    else:
        md.update(
            lo=-INF if spec.low is None else spec.low,
            hi=INF if spec.high is None else spec.high,
            lo_open=spec.low_open if lo_open is None else lo_open,
            hi_open=spec.high_open,
            int=spec.kind is int,
        )
    return field(default=spec.default if default is _SAME else default, metadata=md)


# The default budget stops only what is absurd here: 1e11 particle-steps is about 3 hours at the
# ~1e7 particle-steps/s one thread of this 2-core machine gives; the paper's 7500-particle plane shear
# costs 1.3e10 for 120 s of shear (about 20 min), 3.1e10 for 300 s.
MAX_PARTICLE_STEPS = 1e11
MAX_PARTICLES = sc.MAX_PARTICLES  # the particle keys' upper bound, also for the walls a box's size implies
MAX_STEPS = sc.MAX_STEPS  # steps of one run: years at any size; beyond it the step counters' doubles lose steps
MIN_FREE_PER_SLICE = sc.MIN_FREE_PER_SLICE  # plane shear: with fewer, slices are often empty and T_core is NaN
PHI_PLACE = 0.62  # the DEM's random overlap-free start fits up to about this solid fraction


_KN_DOC = "; 0: from kstar, > 0 overrides it"


@dataclass(frozen=True)
class Common:
    """The DEM's numerics and the physical fields every scene has (shared by the scenes), and what a scene's
    dataclass does with its physical fields. Frozen: validated once, at construction."""

    dt: float = _f(0.0, 0.0, INF, "time step (0: t_DEM/50; at most t_DEM/50)")
    skin: float = _f(0.1, 0.0, 2.0, "Verlet skin in diameters", lo_open=True)
    seed: int = _f(1, 0, 2**63 - 1, "random seed", integer=True)
    threads: int = _f(0, 0, 1024, "numba threads (0: auto, one below 10000 particles, else every core)", integer=True)
    frames: int = _f(0, 0, INF, "write a VTU frame every this many steps (0: none)", integer=True)
    samples: int = _f(400, 8, 10**7, "number of probe samples over the run", integer=True)
    avg_from: float = _f(0.5, 0.0, 0.95, "fraction of the run after which averages start")
    checkpoint_every: int = _f(0, 0, INF, "checkpoint every this many steps (0: at the end only)", integer=True)
    sort_every: int = _f(1, 0, 10**6, "spatial sort every this many list rebuilds (0: never)", integer=True)
    max_particle_steps: float = _f(
        MAX_PARTICLE_STEPS, 0.0, INF, "budget: refuse a run costing more particle-steps (raise to allow)", lo_open=True
    )
    # the material and contact fields of every scene (pydriver.theory.scene._Scene's; cooling's kn says tc_tE0)
    e: float = _phys(sc._Scene, "e")
    kn: float = _phys(sc._Scene, "kn", 0.0, _KN_DOC, lo_open=False)
    mu: float = _phys(sc._Scene, "mu")
    kt_ratio: float = _phys(sc._Scene, "kt_ratio")
    polydispersity: float = _phys(sc._Scene, "polydispersity")
    psd: str = _phys(sc._Scene, "psd")
    psd_d50: float = _phys(sc._Scene, "psd_d50")
    psd_spread: float = _phys(sc._Scene, "psd_spread")
    psd_table: str = _phys(sc._Scene, "psd_table")
    d: float = _phys(sc._Scene, "d")
    rho: float = _phys(sc._Scene, "rho")
    #: from_scene's scene of these fields, already validated (None: built from the fields and validated)
    validated_scene: InitVar[Any] = None

    scene = "common"
    SCENE_CLASS: ClassVar[type[sc._Scene]] = sc._Scene
    #: the DEM's stiffness keys: kn > 0 overrides; else kstar (sheared scenes) or tc_tE0 (cooling)
    STIFFNESS: ClassVar[tuple[str, ...]] = ("kn",)

    def __post_init__(self, validated_scene: Any) -> None:
        """The one validation: the scene (unless given), then the numerics, then the DEM's own rules."""
        object.__setattr__(self, "_scene", self._build_scene() if validated_scene is None else validated_scene)
        self._check_numerics()
        self._dem_rules()

    # ---- the physical fields: the scene's
    @classmethod
    def physical_keys(cls) -> tuple[str, ...]:
        return tuple(f.name for f in fields(cls) if "scene" in f.metadata)

    @classmethod
    def numerics_keys(cls) -> tuple[str, ...]:
        return tuple(f.name for f in fields(cls) if "scene" not in f.metadata)

    def _scene_values(self) -> dict[str, Any]:
        """The scene's keyword arguments for this dataclass's physical fields."""
        v = {k: getattr(self, k) for k in self.physical_keys()}
        kn = v.pop("kn")
        alternatives = {k: v.pop(k) for k in self.STIFFNESS[1:]}
        if not (isinstance(kn, (int, float, np.integer, np.floating)) and not isinstance(kn, bool) and kn == 0):
            v["kn"] = kn  # the scene refuses a bad kn by name
        else:
            v.update(alternatives)
        if v["psd"] != "none" and v["d"] == sc.specs(self.SCENE_CLASS)["d"].default:
            v["d"] = None  # d left out: the psd's Sauter mean
        return v

    def _build_scene(self) -> Any:
        """The validated pydriver.theory.scene scene of these physical fields (ParameterError naming a bad key).
        The dataclass takes the scene's typed values back (d is a psd's Sauter mean)."""
        scene = self.SCENE_CLASS(**self._scene_values())
        for k in self.physical_keys():
            if k in ("kn", "T0") or k in self.STIFFNESS:
                continue
            object.__setattr__(self, k, getattr(scene, k))
        for k in self.STIFFNESS:
            if getattr(scene, k, None) is not None:
                object.__setattr__(self, k, getattr(scene, k))
        return scene

    def to_scene(self) -> Any:
        """The pydriver.theory.scene scene of these physical fields, validated at construction (from_scene's
        scene where it made this dataclass)."""
        return self._scene  # type: ignore[attr-defined]

    def size_distribution(self) -> SizeDistribution:
        return SizeDistribution(self.psd, self.psd_d50, self.psd_spread, self.psd_table)

    # ---- validation: the scene, then the numerics and the DEM's own rules, all at construction
    def _check_numerics(self) -> None:
        for f in fields(self):
            md = f.metadata
            if not md or "scene" in md:
                continue
            v = getattr(self, f.name)
            lo, hi = md["lo"], md["hi"]
            rng = f"{'integer ' if md['int'] else ''}{lo:g} {'<' if md['lo_open'] else '<='} {f.name} <= {hi:g}"
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
                raise ValueError(f"{f.name}={v!r} is not a finite number: allowed {rng}")
            if md["int"] and float(v) != int(v):
                raise ValueError(f"{f.name}={v!r} is not an integer: allowed {rng}")
            if (v <= lo if md["lo_open"] else v < lo) or v > hi:
                shown = f"{v:.6g}" if isinstance(v, int) and abs(v) >= 10**16 else repr(v)  # not 300 digits
                raise ValueError(f"{f.name}={shown} is out of range: allowed {rng}")

    def _dem_rules(self) -> None:
        """The DEM's own rules beyond the scene's (none here)."""

    def _placement_rule(self, phi: float) -> None:
        if phi > PHI_PLACE:
            raise ParameterError(
                "phi",
                phi,
                f"(0, {PHI_PLACE:g}] in the DEM (its random overlap-free start; the scene allows phi < {PHI_MAX:g})",
            )

    def to_dict(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    @classmethod
    def keys(cls) -> dict[str, str]:
        return {f.name: f.metadata.get("doc", "") for f in fields(cls)}


def _check_dt(dt: float, t_min: float) -> float:
    """The step: t_min/50 by default, refused above it; t_min is the contact time of the lightest pair."""
    if dt == 0.0:
        return t_min / 50.0
    if dt > t_min / 50.0 * (1 + 1e-12):
        raise ValueError(
            f"dt={dt!r} is too large: allowed 0 < dt <= t_DEM/50 = {t_min / 50.0:.6g} "
            f"(t_DEM = {t_min:.6g} s of the lightest pair, from k_n and e)"
        )
    return dt


def _lightest_pair(m_free: np.ndarray, walls: bool) -> float:
    """Smallest m_eff of any pair that can touch: the two lightest free particles (or a free one and a wall)."""
    ms = np.sort(m_free)
    best = float(ms[0]) if walls else math.inf  # a wall counts as infinitely heavy: m_eff = m
    if ms.size >= 2:
        best = min(best, float(ms[0] * ms[1] / (ms[0] + ms[1])))
    return best


def _diameters(n: int, d: float, pd: float, rng: np.random.Generator, p: Common | None = None) -> np.ndarray:
    if p is not None and p.psd != "none":  # drawn by number from the fluids distribution, with the scene's seed
        from pydriver.theory.material import sample_diameters

        return sample_diameters(p.size_distribution(), n, rng)
    if pd == 0.0:
        return np.full(n, d)
    return d * (1.0 + pd * (2.0 * rng.random(n) - 1.0))


@dataclass(frozen=True)
class SimpleShear(Common):
    """Homogeneous simple shear in a periodic cubic box with Lees-Edwards boundaries (paper Sec. IV.A)."""

    S = sc.SimpleShearScene
    kstar: float = _phys(S, "kstar")
    phi: float = _phys(S, "phi")
    gammadot: float = _phys(S, "gammadot")
    particles: int = _phys(S, "particles")
    # the DEM's T0 is T0/(gammadot d)^2: the scene's default at its gammadot and d (1)
    T0: float = field(
        default=sc.SimpleShearScene().T0_star,
        metadata={
            "doc": "initial temperature over (gammadot d)^2 (the scene's T0 / (gammadot d)^2)",
            "unit": "-",
            "scene": "T0",
            "lo": 0.0,
            "hi": INF,
            "lo_open": True,
            "hi_open": True,
            "int": False,
        },
    )
    strain: float = _f(100.0, 0.0, INF, "total shear strain", lo_open=True)
    steps: int = _f(0, 0, MAX_STEPS, "number of steps (0: from strain or time)", integer=True)
    time: float = _f(0.0, 0.0, INF, "simulated time (0: from strain)")
    del S

    scene = "simple-shear"
    SCENE_CLASS = sc.SimpleShearScene
    STIFFNESS = ("kn", "kstar")

    def _scene_values(self) -> dict[str, Any]:
        v = super()._scene_values()
        try:
            v["T0"] = self.T0 * (self.gammadot * self.d) ** 2
        except (TypeError, ArithmeticError):
            pass  # a non-number: the scene names the key
        return v

    def _build_scene(self) -> Any:
        try:
            return super()._build_scene()
        except ParameterError as exc:
            if exc.name != "T0":
                raise
            raise ParameterError(
                "T0", self.T0, f"a T0 whose T0 (gammadot d)^2 in m^2/s^2 is in range ({exc})"
            ) from None

    def _dem_rules(self) -> None:
        self._placement_rule(self.phi)


@dataclass(frozen=True)
class PlaneShear(Common):
    """Plane shear between two walls of glued particles moving at -U/2 and +U/2 (paper Table II)."""

    S = sc.PlaneShearScene
    kstar: float = _phys(S, "kstar")
    U: float = _phys(S, "U")
    L: float = _phys(S, "L")
    H: float = _phys(S, "H")
    W: float = _phys(S, "W")
    particles: int = _phys(S, "particles")
    wall_count: int = _phys(S, "wall_count")
    wall_lattice: str = _phys(S, "wall_lattice")
    T0: float = _phys(S, "T0", doc=" of the elastic phase")
    time: float = _f(60.0, 0.0, INF, "shear time after the elastic phase (s)", lo_open=True)
    steps: int = _f(0, 0, MAX_STEPS, "shear steps (0: from time)", integer=True)
    elastic_time: float = _f(1.0, 0.0, INF, "elastic (e = 1, walls at rest) randomisation phase (s)")
    slices: int = _f(20, 1, 10**4, "slices in y for the profiles", integer=True)
    del S

    scene = "plane-shear"
    SCENE_CLASS = sc.PlaneShearScene
    STIFFNESS = ("kn", "kstar")

    def _dem_rules(self) -> None:
        # fewer free particles leave slices (the four core ones among them) empty: T_core and the steady test are NaN
        need = int(self.wall_count) + MIN_FREE_PER_SLICE * int(self.slices)
        if int(self.particles) < need:
            raise ValueError(
                f"particles={self.particles!r} is out of range: allowed particles >= wall_count + "
                f"{MIN_FREE_PER_SLICE} x slices = {need} (at least {MIN_FREE_PER_SLICE} free "
                f"particles per slice; wall_count = {self.wall_count}, slices = {self.slices})"
            )


@dataclass(frozen=True)
class Cooling(Common):
    """Homogeneous cooling in a periodic box (Haff's law check)."""

    S = sc.CoolingScene
    kn: float = _phys(S, "kn", 0.0, "; 0: from tc_tE0, > 0 overrides it", lo_open=False)
    tc_tE0: float = _phys(S, "tc_tE0", doc="; used when kn = 0")
    phi: float = _phys(S, "phi")
    particles: int = _phys(S, "particles")
    T0: float = _phys(S, "T0")
    time_tE: float = _f(20.0, 0.0, INF, "run length in units of t_E0", lo_open=True)
    time: float = _f(0.0, 0.0, INF, "run length in s (0: from time_tE)")
    steps: int = _f(0, 0, MAX_STEPS, "number of steps (0: from time)", integer=True)
    del S

    scene = "cooling"
    SCENE_CLASS = sc.CoolingScene
    STIFFNESS = ("kn", "tc_tE0")

    def _dem_rules(self) -> None:
        self._placement_rule(self.phi)


SCENES: dict[str, type[Common]] = {"simple-shear": SimpleShear, "plane-shear": PlaneShear, "cooling": Cooling}


def g0_torquato(phi: float) -> float:
    """Torquato's g0, from the theory package (one source for every formula)."""
    from pydriver.theory.closures import g0

    return float(g0(phi))


def haff(t_over_tE: np.ndarray, e: float) -> np.ndarray:
    """Haff's law T/T0 with t_E0 of eq. 9 as printed (docs/model.md section 9), from the theory package."""
    from pydriver.theory.homogeneous import haff_ratio

    return haff_ratio(t_over_tE, e)


@dataclass
class Built:
    """A constructed system plus what the runner needs to know about its scene."""

    system: System
    t_dem: float
    gammadot: float  # scale of the stars (0 for cooling)
    total_steps: int
    elastic_steps: int = 0
    wall_velocity: float = 0.0
    n_free: int = 0
    n_wall: int = 0
    info: dict = field(default_factory=dict)
    shear_e: float | None = None  # plane shear: the restitution of the shear phase (None: one phase only)
    y_mid: float = 0.0  # plane shear: the plane between the walls (lower and upper wall)

    def set_phase(self, shearing: bool) -> None:
        """Plane shear: the elastic phase (e = 1, walls at rest) or the shear (e, walls at -+U/2, the affine
        reference flow gammadot = U/H on); a change of frame rebuilds the list, which restarts the
        displacement test in it. Set before every chunk (a restart continues with the phase of its chunk);
        nothing for the scenes of one phase."""
        if self.shear_e is None:
            return
        s = self.system
        s.c_pref = lsd_prefactor(self.shear_e) if shearing else 0.0  # the scene's e, validated once
        w = s.free == 0
        want = self.wall_velocity if shearing else 0.0
        new_vx = np.where(s.pos[:, 1] > self.y_mid, want, -want)
        if np.any(s.vel[w, 0] != new_vx[w]) or (s.geo.gammadot != (self.gammadot if shearing else 0.0)):
            s.vel[w, 0] = new_vx[w]
            s.geo.gammadot = self.gammadot if shearing else 0.0
            s.rebuild(sort=False)


def build(p: Common) -> Built:
    """The system of a scene's dataclass (validated at its construction); dt is checked here."""
    rng = np.random.default_rng(int(p.seed))
    if isinstance(p, SimpleShear):
        return _record_sizes(p, _build_shear(p, rng))
    if isinstance(p, PlaneShear):
        return _record_sizes(p, _build_plane(p, rng))
    if isinstance(p, Cooling):
        return _record_sizes(p, _build_cooling(p, rng))
    raise TypeError(f"unknown scene {type(p).__name__}")


def _record_sizes(p: Common, b: Built) -> Built:
    """With a psd, the sample drawn and the distribution's diameters go into the run's derived record."""
    if p.psd != "none":
        from pydriver.theory.material import describe

        b.info["psd"] = describe(p.size_distribution(), 2.0 * b.system.radius[b.system.free != 0]).as_dict()
    return b


def _steps(p, dt: float, t_total: float, length: str, given: bool = True) -> int:
    """`steps` (if given), or t_total/dt steps; above MAX_STEPS a ValueError naming the key `length` that set
    t_total and dt (a strain of 1e308 would overflow int(), a dt of 1e-300 print a 300-digit count)."""
    if given and p.steps:
        return int(p.steps)
    if t_total == 0.0:
        return 0
    n = t_total / dt if dt > 0 else math.inf
    if not n <= MAX_STEPS:  # nan too
        raise ValueError(
            f"{length}={getattr(p, length)!r} is too large for dt={dt:.6g} s: it gives {n:.3g} steps, "
            f"allowed at most {MAX_STEPS:.0e} (a shorter {length}, or a larger dt: dt, kn or kstar)"
        )
    return max(1, int(round(n)))


def _system(p: Common, geo, pos, vel, radius, mass, free, kn: float, e: float, dt: float) -> System:
    """The System of a scene's particles: its skin, sort, friction, contact tracking; e validated by the scene."""
    return System(
        geo, pos, vel, radius, mass, free, kn, e, dt, p.skin * p.d,
        track_contacts=True, sort_every=p.sort_every, mu=p.mu, kt_ratio=p.kt_ratio, e_checked=True,
    )  # fmt: skip


def _build_shear(p: SimpleShear, rng: np.random.Generator) -> Built:
    n = int(p.particles)
    dia = _diameters(n, p.d, p.polydispersity, rng, p)
    vol = float(np.sum(math.pi * dia**3 / 6.0))
    L = (vol / p.phi) ** (1.0 / 3.0)
    m = p.rho * math.pi * dia**3 / 6.0
    m0 = p.rho * math.pi * p.d**3 / 6.0
    kn = p.kn if p.kn > 0 else kn_from_kstar(p.kstar, p.rho, p.d, p.gammadot)
    t_dem = float(lsd_time(kn, p.e, m0 / 2.0))
    t_min = float(lsd_time(kn, p.e, _lightest_pair(m, walls=False)))
    dt = _check_dt(p.dt, t_min)
    geo = Geometry(L, L, L, periodic_y=True, lees_edwards=True, gammadot=p.gammadot)
    pos = place(n, 0.5 * dia, [0, 0, 0], [L, L, L], (True, True, True), rng)
    vel = maxwellian(m, p.T0 * (p.gammadot * p.d) ** 2, rng)
    vel[:, 0] += p.gammadot * (pos[:, 1] - geo.yc)  # on the linear profile
    sysm = _system(p, geo, pos, vel, 0.5 * dia, m, np.ones(n, np.int8), kn, p.e, dt)
    t_total = p.time if p.time > 0 else p.strain / p.gammadot
    return Built(
        sysm,
        t_dem,
        p.gammadot,
        _steps(p, dt, t_total, "time" if p.time > 0 else "strain"),
        n_free=n,
        info={"L": L, "kn": kn, "dt": dt, "t_dem": t_dem, "t_dem_min": t_min, "phi": vol / L**3},
    )


def _build_plane(p: PlaneShear, rng: np.random.Generator) -> Built:
    d = p.d
    nfree = int(p.particles) - int(p.wall_count)  # the scene's rules: enough free particles, the walls' sizes
    if p.wall_lattice == "random":
        # the paper's count, split between the walls; each wall from its own stream of the seed
        n_low = int(p.wall_count) // 2
        wrng = np.random.default_rng([int(p.seed), 1])
        try:
            low = wall_layer(p.L, p.W, d, 0.0, "random", n_low, wrng)
            up = wall_layer(p.L, p.W, d, p.H, "random", int(p.wall_count) - n_low, wrng)
        except ValueError as exc:
            raise ValueError(f"wall_count={p.wall_count!r} with wall_lattice=random: {exc}") from None
    else:
        low = wall_layer(p.L, p.W, d, 0.0, p.wall_lattice)
        up = wall_layer(p.L, p.W, d, p.H, p.wall_lattice)
    walls = np.vstack([low, up])
    nw = walls.shape[0]
    dia = _diameters(nfree, d, p.polydispersity, rng, p)
    pos_f = place(nfree, 0.5 * dia, [0.0, 0.5 * d, 0.0], [p.L, p.H - 0.5 * d, p.W], (True, False, True), rng)
    m_f = p.rho * math.pi * dia**3 / 6.0
    m0 = p.rho * math.pi * d**3 / 6.0
    gd = p.U / p.H
    kn = p.kn if p.kn > 0 else kn_from_kstar(p.kstar, p.rho, d, gd)
    t_dem = float(lsd_time(kn, p.e, m0 / 2.0))
    t_min = float(lsd_time(kn, p.e, _lightest_pair(m_f, walls=nw > 0)))
    dt = _check_dt(p.dt, t_min)
    vel_f = maxwellian(m_f, p.T0, rng)
    # wall particles first: the half list then puts every free-wall pair in a wall row, which is how
    # probes.contact_stats keeps wall contacts apart (the spatial sort keeps this order)
    pos = np.vstack([walls, pos_f])
    vel = np.vstack([np.zeros((nw, 3)), vel_f])
    radius = np.concatenate([np.full(nw, 0.5 * d), 0.5 * dia])
    mass = np.concatenate([np.full(nw, m0), m_f])
    free = np.concatenate([np.zeros(nw, np.int8), np.ones(nfree, np.int8)])
    # cells span the wall particles' full extent; the affine reference is switched on with the shear
    geo = Geometry(p.L, p.H, p.W, periodic_y=False, lees_edwards=False, gammadot=0.0, ylo=-d, ylen=p.H + 2 * d)
    sysm = _system(p, geo, pos, vel, radius, mass, free, kn, 1.0, dt)  # e = 1 in the elastic phase
    el_steps = _steps(p, dt, p.elastic_time, "elastic_time", given=False)
    phi_box = float(np.sum(math.pi * dia**3 / 6.0)) / (p.L * p.H * p.W)
    return Built(
        sysm,
        t_dem,
        gd,
        _steps(p, dt, p.time, "time"),
        elastic_steps=el_steps,
        wall_velocity=0.5 * p.U,
        n_free=nfree,
        n_wall=nw,
        shear_e=p.e,
        y_mid=0.5 * p.H,
        info={
            "kn": kn,
            "dt": dt,
            "t_dem": t_dem,
            "t_dem_min": t_min,
            "phi_box": phi_box,
            "wall_particles": nw,
            "wall_particles_per_wall": [int(low.shape[0]), int(up.shape[0])],
            "wall_lattice": p.wall_lattice,
        },
    )


def _build_cooling(p: Cooling, rng: np.random.Generator) -> Built:
    n = int(p.particles)
    dia = _diameters(n, p.d, p.polydispersity, rng, p)
    vol = float(np.sum(math.pi * dia**3 / 6.0))
    L = (vol / p.phi) ** (1.0 / 3.0)
    m = p.rho * math.pi * dia**3 / 6.0
    m0 = p.rho * math.pi * p.d**3 / 6.0
    from pydriver.theory.closures import collision_rate

    tE0 = 1.0 / float(collision_rate(p.phi, p.T0, p.d))  # eq. 9 as printed
    if p.kn > 0:
        kn = p.kn
    else:
        # invert t_DEM = tc_tE0 * t_E0 for k_n
        kn = (math.pi**2 + math.log(p.e) ** 2) * (m0 / 2.0) / (p.tc_tE0 * tE0) ** 2
    t_dem = float(lsd_time(kn, p.e, m0 / 2.0))
    t_min = float(lsd_time(kn, p.e, _lightest_pair(m, walls=False)))
    dt = _check_dt(p.dt, t_min)
    geo = Geometry(L, L, L, periodic_y=True, lees_edwards=False, gammadot=0.0)
    pos = place(n, 0.5 * dia, [0, 0, 0], [L, L, L], (True, True, True), rng)
    vel = maxwellian(m, p.T0, rng)
    sysm = _system(p, geo, pos, vel, 0.5 * dia, m, np.ones(n, np.int8), kn, p.e, dt)
    t_total = p.time if p.time > 0 else p.time_tE * tE0
    return Built(
        sysm,
        t_dem,
        0.0,
        _steps(p, dt, t_total, "time" if p.time > 0 else "time_tE"),
        n_free=n,
        info={"L": L, "kn": kn, "dt": dt, "t_dem": t_dem, "t_dem_min": t_min, "t_E0": tE0, "phi": vol / L**3},
    )


# ------------------------------------------------------------------ from the one scene model
#: pydriver.theory.scene's contact and material keys that the DEM dataclasses hold under the same name
_SCENE_COMMON = ("e", "d", "rho", "mu", "kt_ratio", "polydispersity", "psd", "psd_d50", "psd_spread", "psd_table")


def _scene_kwargs(scene: Any) -> dict[str, Any]:
    """The DEM dataclass's physical keyword arguments for a pydriver.theory.scene scene: the same names,
    except the stiffness (kstar where the scene gives k*; cooling's t_DEM/t_E0 where it gives that; else
    k_n in N/m, which a scene's t_c in s becomes), simple shear's T0 (the DEM's is T0/(gammadot d)^2) and
    plane shear's particles (the count, also where the scene gives phi_mean)."""
    out: dict[str, Any] = {k: getattr(scene, k) for k in _SCENE_COMMON}
    if scene.kstar is not None:
        out["kstar"] = scene.kstar
    elif isinstance(scene, sc.CoolingScene) and scene.tc_tE0 is not None:
        out["tc_tE0"] = scene.tc_tE0
    else:
        out["kn"] = scene.kn_value
    if isinstance(scene, sc.SimpleShearScene):
        out.update(phi=scene.phi, particles=scene.particles, gammadot=scene.gammadot, T0=scene.T0_star)
    elif isinstance(scene, sc.PlaneShearScene):
        out.update(
            U=scene.U,
            H=scene.H,
            L=scene.L,
            W=scene.W,
            particles=scene.n_particles,
            wall_count=scene.wall_count,
            wall_lattice=scene.wall_lattice,
            T0=scene.T0,
        )
    elif isinstance(scene, sc.CoolingScene):
        out.update(phi=scene.phi, particles=scene.particles, T0=scene.T0)
    else:
        raise TypeError(f"not a scene of pydriver.theory.scene: {type(scene).__name__}")
    return out


def _numerics_kwargs(cls: type, numerics: Any) -> dict[str, Any]:
    """The DEM dataclass's numerics keyword arguments from a DemNumerics: the keys the scene's dataclass has
    (strain only in simple shear, time_tE only in cooling, ...); `processes` (LAMMPS's ranks) is not one of
    them but dem.lammps.run's argument. Plane shear's time = 0 keeps the DEM's 60 s of shear."""
    names = {f.name for f in fields(cls)}
    out = {k: v for k, v in numerics.to_dict().items() if k in names and k != "processes"}
    if cls is PlaneShear and out.get("time") == 0.0:
        del out["time"]
    return out


def from_scene(scene: Any, numerics: Any = None) -> Common:
    """The DEM dataclass (SimpleShear, PlaneShear or Cooling) for a pydriver.theory.scene scene and the DEM's
    numerics (a pydriver.theory.scene.DemNumerics; None: DemNumerics.for_scene(scene.NAME), the DEM's
    defaults). Nothing physical comes from the DEM's own defaults: every physical field is the scene's.
    The scene is not validated again, the numerics and the DEM's rules are (ValueError naming the key);
    dem.runner.run and dem.lammps.run take the result."""
    if numerics is None:
        numerics = sc.DemNumerics.for_scene(scene.NAME)
    cls = SCENES[scene.NAME]
    return cls(**_scene_kwargs(scene), **_numerics_kwargs(cls, numerics), validated_scene=scene)
