"""One scene model for every engine: the physical state of simple shear, plane shear and cooling.

A scene is what the closures, granularFoam, the numba DEM and LAMMPS all compute: the material (d, rho,
or a size distribution), the contact law (e; one of k*, k_n, t_c; friction mu and k_t/k_n), the
geometry (a periodic box, or a gap between walls with their lattice and count), the driving (shear rate or
wall speed) and the initial temperature. Each field is declared once, with `param`, carrying its unit,
allowed range, default and a one-line doc; a scene is validated once, at construction, and a bad value
raises pydriver.theory.validation.ParameterError naming the key, its value as given and the allowed range
(`e = 1.5 is out of range: allowed (0, 1]`). Derived quantities (mass, k_n, k*, t_DEM, tau, the box side,
phi_mean or the particle count, t_E0) are properties, each from the project's one formula
(pydriver.theory.contact, pydriver.theory.closures, pydriver.theory.material). The construction is the one
validation of a field: the derived quantities take the formulas without their range checks (contact.lsd_time,
lsd_damping, sphere_mass), and the engines built from a scene (pydriver.foam.scenes, dem.scenes) do the same,
so that e, say, is checked once on its way from the command line to the DEM's system and the solver's
dictionary.

What is not physics lives beside it, declared the same way: `ContinuumModel` (the closure choices and the
continuum's wall model), `FoamNumerics` (granularFoam's mesh, steps and budget) and `DemNumerics` (the
DEM's step, run length, sampling and threads). `identity()` is a stable short hash of a scene (and, given,
its numerics): the key by which the report finds a run.

Units are SI throughout (docs/model.md section 0); t_c is a time in seconds in every scene, and the
cooling scene's dimensionless cutoff is a separate key, `tc_tE0` = t_DEM/t_E0.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import math
import sys
import warnings
from collections.abc import Iterable
from dataclasses import dataclass, field, fields
from typing import Any, ClassVar, Self, cast

import numpy as np

from pydriver.theory import calibrated, closures
from pydriver.theory.contact import kn_from_kstar, lsd_damping, lsd_time, sphere_mass
from pydriver.theory.material import PSD_FORMS, SizeDistribution, sauter_mean
from pydriver.theory.plane_shear_bvp import ENERGY_BCS
from pydriver.theory.validation import PHI_MAX, NearPackingWarning, ParameterError, check_range
from pydriver.theory.walls import WALL_FORMS

GROUPS = ("material", "contact", "geometry", "driving", "initial")
MODELS = ("kt", "mkt", "ekt")
#: granularFoam's models beyond MODELS: the calibrated MKT variants (pydriver.theory.calibrated, docs/solver.md)
FOAM_ONLY_MODELS = tuple(calibrated.MODEL_NAMES.values())
WALL_LATTICES = ("staggered", "square", "random")  # the DEM's walls (dem.boundaries.WALL_LATTICES)
MAX_PARTICLES = 10**8  # the DEM's limit on a particle count, also on the wall particles a box implies
MAX_STEPS = 10**15  # the DEM's limit on the steps of one run
#: plane shear: free particles at least this many (5 per slice of the DEM's 20 profile slices; with fewer,
#: slices in the core are often empty and T_core is NaN). The DEM checks its own slice count against it.
MIN_FREE_PER_SLICE = 5
MIN_FREE_PARTICLES = MIN_FREE_PER_SLICE * 20
ID_LENGTH = 16  # hex digits of identity()
#: the continuum's (granularFoam's) start of the steady scenes when `pydriver run` is not given T0, in
#: (gammadot d)^2: an initial guess of its pseudo-time iteration, scale-free (a fixed T0 in m^2/s^2 would
#: start a gammadot = 1e-6 1/s case above MKT's unstable root); the steady state does not depend on it.
#: pydriver.foam.scenes.T_START is this table. Scene.starts() says where every engine starts.
CONTINUUM_START = {"simple-shear": 0.01, "plane-shear": 1.0}


# ------------------------------------------------------------------ the one field helper
@dataclass(frozen=True)
class Spec:
    """What one field is: its unit, allowed values, default and doc."""

    name: str
    unit: str
    doc: str
    group: str
    kind: type  # float, int or str
    default: Any  # the documented default (None: not given unless chosen)
    low: float | None = None
    high: float | None = None
    low_open: bool = True
    high_open: bool = True
    choices: tuple[str, ...] = ()
    one_of: str = ""  # an exclusive group: at most one of its fields is given
    optional: bool = False  # None is a valid value (`not given`, or `derived`; the doc says which)
    fill: bool = False  # held as None unless given, then filled in (d: the default or the psd's d32)

    @property
    def allowed(self) -> str:
        """The allowed values in the words of ParameterError."""
        if self.kind is str:
            return "one of " + ", ".join(self.choices) if self.choices else "a text"
        lo = "(" if self.low_open else "["
        hi = ")" if self.high_open else "]"
        low = "-inf" if self.low is None else f"{self.low:g}"
        high = "inf" if self.high is None else f"{self.high:g}"
        return f"{'a whole number in ' if self.kind is int else ''}{lo}{low}, {high}{hi}"

    def check(self, value: Any) -> Any:
        """The value, typed (an int given for a float becomes a float), or ParameterError naming the key."""
        if value is None:
            if self.optional or self.one_of or self.fill:
                return None
            raise ParameterError(self.name, value, self.allowed)
        if self.kind is str:
            if not isinstance(value, str) or (self.choices and value not in self.choices):
                raise ParameterError(self.name, value, self.allowed)
            return value
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
            raise ParameterError(self.name, value, f"a number: {self.allowed}")
        low = -math.inf if self.low is None else self.low
        high = math.inf if self.high is None else self.high
        try:
            if self.kind is int and isinstance(value, (float, np.floating)) and not float(value).is_integer():
                raise ValueError  # 2.5 particles (nan and inf too)
            typed: Any = int(value) if self.kind is int else float(value) + 0.0  # -0.0 -> 0.0, one zero for identity
            check_range(self.name, float(typed), low, high, self.low_open, self.high_open)
            if self.kind is int and not (
                (typed > low if self.low_open else typed >= low) and (typed < high if self.high_open else typed <= high)
            ):
                raise ValueError  # past the doubles' resolution (2**63 against 2**63 - 1): Python compares exactly
        except (ParameterError, ValueError, OverflowError):  # OverflowError: an int beyond the doubles
            raise ParameterError(self.name, value, self.allowed) from None
        if self.kind is float and typed != 0.0 and abs(typed) < sys.float_info.min:
            # subnormal: the solver's dictionary reader may take it for 0
            raise ParameterError(
                self.name,
                value,
                f"a normal double, |{self.name}| >= {sys.float_info.min:.4g} (or 0 where allowed): {self.allowed}",
            )
        return typed


def param(
    default: Any,
    unit: str,
    doc: str,
    *,
    group: str,
    kind: type = float,
    low: float | None = 0.0,
    high: float | None = None,
    low_open: bool = True,
    high_open: bool = True,
    choices: Iterable[str] = (),
    one_of: str = "",
    optional: bool = False,
    fill: bool = False,
) -> Any:
    """A dataclass field with its Spec. A field of an exclusive group (`one_of`) holds None unless given; the
    group's field with a default is filled in when none of the group is given; so is a `fill` field (d)."""
    spec = Spec(
        "", unit, doc, group, kind, default, low, high, low_open, high_open, tuple(choices), one_of, optional, fill
    )
    return field(default=None if one_of or fill else default, metadata={"spec": spec})


def specs(cls_or_obj: Any) -> dict[str, Spec]:
    """Every field's Spec, by name, in declaration order."""
    return dict(_specs(cls_or_obj if isinstance(cls_or_obj, type) else type(cls_or_obj)))


@functools.cache
def _specs(cls: type) -> tuple[tuple[str, Spec], ...]:
    return tuple((f.name, dataclasses.replace(f.metadata["spec"], name=f.name)) for f in fields(cls))


def _canonical(value: Any) -> str:
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False, ensure_ascii=True)


class _Validated:
    """Validation at construction, to_dict/from_dict/with_, for frozen dataclasses declared with `param`."""

    KIND: ClassVar[str] = ""

    def __post_init__(self) -> None:
        table = specs(self)
        for name, spec in table.items():
            object.__setattr__(self, name, spec.check(getattr(self, name)))
        groups: dict[str, list[str]] = {}
        for name, spec in table.items():
            if spec.one_of:
                groups.setdefault(spec.one_of, []).append(name)
        for names in groups.values():
            given = [n for n in names if getattr(self, n) is not None]
            if len(given) > 1:
                raise ParameterError(
                    given[1], getattr(self, given[1]), f"not together with {given[0]}: give one of {', '.join(names)}"
                )
            if not given:
                for n in names:
                    if table[n].default is not None:
                        object.__setattr__(self, n, table[n].default)
        self._rules()

    def _rules(self) -> None:
        """Cross-field rules of the class (none here)."""

    # ---- dictionaries
    def to_dict(self) -> dict[str, Any]:
        """Every field by name (None where an alternative of an exclusive group is not given)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}  # type: ignore[arg-type]

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> Self:
        """A new validated object from field values; an unknown key is refused by name."""
        known = specs(cls)
        for key, value in values.items():
            if key not in known:
                raise ParameterError(str(key), value, f"a known key of {cls.KIND}: " + ", ".join(known))
        return cls(**values)

    def with_(self, **changes: Any) -> Any:
        """A new validated object with these fields changed; giving one field of an exclusive group (kn, say)
        drops the others of its group (the default kstar)."""
        known = specs(self)
        values = self.to_dict()
        for key in changes:
            if key not in known:
                raise ParameterError(key, changes[key], f"a known key of {self.KIND}: " + ", ".join(known))
            group = known[key].one_of
            if group:
                for name, spec in known.items():
                    if spec.one_of == group and name not in changes:
                        values[name] = None
        values.update(changes)
        return type(self)(**values)

    @classmethod
    def parse(cls, key: str, text: str) -> Any:
        """The typed value of a KEY=VALUE text (for a command line), refused by name when not of the field's kind
        (`abc` for a number, 2.5 particles). Not range-checked: the construction that takes it is the one
        validation (`e = 1.5` is refused there, by the same line)."""
        known = specs(cls)
        if key not in known:
            raise ParameterError(key, text, f"a known key of {cls.KIND}: " + ", ".join(known))
        spec = known[key]
        if spec.kind is str:
            return text
        try:
            value: Any = float(text)
            if spec.kind is int:
                try:
                    value = int(text)  # exact, past 2**53 too
                except ValueError:
                    if not (math.isfinite(value) and value.is_integer()):
                        raise
                    value = int(value)  # 3e2
        except (ValueError, OverflowError):
            raise ParameterError(key, text, f"a number: {spec.allowed}") from None
        return value

    def fields_described(self) -> dict[str, dict[str, Any]]:
        return {
            name: {
                "value": getattr(self, name),
                "unit": spec.unit,
                "doc": spec.doc,
                "group": spec.group,
                "default": spec.default,
                "allowed": spec.allowed,
            }
            for name, spec in specs(self).items()
        }


# ------------------------------------------------------------------ the scenes
@dataclass(frozen=True)
class _Scene(_Validated):
    """Material and contact fields shared by the three scenes; the scene classes add geometry and driving."""

    NAME: ClassVar[str] = ""
    KIND = "a scene"
    #: (property, unit, doc) of the derived quantities that describe() reports
    DERIVED: ClassVar[tuple[tuple[str, str, str], ...]] = (
        ("mass", "kg", "particle mass rho pi d^3/6 (at d; the Sauter mean with a psd)"),
        ("m_eff", "kg", "effective mass of a pair of equal spheres, m/2"),
        ("kn_value", "N/m", "normal spring stiffness k_n"),
        ("t_dem", "s", "binary contact duration t_DEM = sqrt((pi^2 + ln^2 e) m_eff/k_n) (eq. 16)"),
        ("damping", "1/s", "dashpot rate gamma_n = -2 ln(e)/t_DEM"),
        ("kt_value", "N/m", "tangential spring stiffness k_t = kt_ratio k_n (used with mu > 0)"),
    )

    # material
    d: float = param(
        0.008, "m", "particle diameter (with a psd: its Sauter mean, leave it out)", group="material", fill=True
    )
    rho: float = param(2700.0, "kg/m^3", "particle material density", group="material")
    psd: str = param(
        "none",
        "-",
        "size distribution (fluids): lognormal|ggs (psd_d50, psd_spread) or table "
        "(psd_table); d becomes its Sauter mean",
        group="material",
        kind=str,
        choices=PSD_FORMS,
    )
    psd_d50: float = param(
        0.0, "m", "mass median diameter of a lognormal|ggs psd (0: no psd)", group="material", low_open=False
    )
    psd_spread: float = param(
        0.0, "-", "psd spread: lognormal s (std of ln d), ggs exponent m (> 3)", group="material", low_open=False
    )
    psd_table: str = param(
        "", "-", "psd = table: CSV with columns d (m), passing (cumulative mass fraction)", group="material", kind=str
    )
    polydispersity: float = param(
        0.0,
        "-",
        "DEM diameters uniform in d (1 +- this) (0: monodisperse)",
        group="material",
        low_open=False,
        high=0.5,
        high_open=False,
    )
    # contact
    e: float = param(0.9, "-", "normal restitution coefficient", group="contact", high=1.0, high_open=False)
    kstar: float | None = param(
        None,
        "-",
        "Campbell's stiffness k* = k_n/(rho d^3 gammadot^2) (one of kstar, kn, tc)",
        group="contact",
        one_of="stiffness",
    )
    kn: float | None = param(
        None, "N/m", "normal spring stiffness k_n (one of kstar, kn, tc)", group="contact", one_of="stiffness"
    )
    tc: float | None = param(
        None,
        "s",
        "contact time t_c = t_DEM of a pair of equal spheres (one of kstar, kn, tc)",
        group="contact",
        one_of="stiffness",
    )
    mu: float = param(
        0.0,
        "-",
        "Coulomb friction (0: frictionless, no tangential force, no rotation)",
        group="contact",
        low_open=False,
        high=10.0,
        high_open=False,
    )
    kt_ratio: float = param(
        2.0 / 7.0, "-", "k_t/k_n of the tangential spring (with mu > 0)", group="contact", high=10.0, high_open=False
    )

    PSD_KEYS: ClassVar[tuple[str, ...]] = ("psd", "psd_d50", "psd_spread", "psd_table")

    def with_(self, **changes: Any) -> Any:
        """As _Validated.with_; a change of the size distribution also re-derives d (its Sauter mean; with
        psd = none the default d unless d is given), and psd = none drops the distribution's keys."""
        if any(k in changes for k in self.PSD_KEYS):
            changes.setdefault("d", None)
            if changes.get("psd") == "none":
                for key in self.PSD_KEYS[1:]:
                    changes.setdefault(key, specs(self)[key].default)
        return super().with_(**changes)

    # ---- validation
    def _rules(self) -> None:
        if self.psd == "none":
            for key in ("psd_d50", "psd_spread", "psd_table"):
                spec = specs(self)[key]
                if getattr(self, key) != spec.default:
                    raise ParameterError(
                        key,
                        getattr(self, key),
                        f"{spec.default!r} without a psd (psd = {', '.join(PSD_FORMS[1:])} takes it)",
                    )
            if self.d is None:
                object.__setattr__(self, "d", specs(self)["d"].default)
        else:
            if self.polydispersity != 0.0:
                raise ParameterError("polydispersity", self.polydispersity, f"0 with psd = {self.psd}")
            d32 = sauter_mean(self.size_distribution())  # refuses a bad psd key by name
            if self.d is not None and not math.isclose(self.d, d32, rel_tol=1e-9):
                raise ParameterError("d", self.d, f"the psd's Sauter mean {d32:.6g} m, or left out (psd = {self.psd})")
            object.__setattr__(self, "d", float(d32))
        if self.kstar is not None and self.shear_rate is None:
            raise ParameterError("kstar", self.kstar, "not defined without a shear rate: give kn, tc or tc_tE0")
        try:
            with np.errstate(all="ignore"):
                self._check_derived(_Scene.DERIVED)  # the material's and the contact's first
                self._scene_rules()
                self._check_derived(self.DERIVED)
        except ArithmeticError as exc:  # a derivation overflowed or divided by zero (float ** raises)
            self._refuse_derived([str(exc)])

    def _scene_rules(self) -> None:
        """Rules of one scene (geometry, driving)."""

    def _check_derived(self, derived: tuple[tuple[str, str, str], ...]) -> None:
        """Values inside their ranges whose derived quantities leave the doubles (d = 1e102 m) are refused by name."""
        bad: list[str] = []
        for name, _unit, _doc in derived:
            try:
                value = getattr(self, name)
            except (ArithmeticError, ParameterError) as exc:  # a formula's own range check on a derived input
                bad.append(f"{name}: {exc}")
                continue
            if value is None or isinstance(value, (int, np.integer)):
                continue
            if name == "damping" and self.e == 1.0 and value == 0.0:
                continue  # e = 1: no dashpot
            if not (math.isfinite(value) and value >= sys.float_info.min):  # a normal positive double
                bad.append(f"{name} = {value!r}")
        if bad:
            self._refuse_derived(bad)

    def _refuse_derived(self, bad: list[str]) -> None:
        """ParameterError naming the fields that differ from their defaults, for a derivation that failed."""
        table = specs(self)
        changed = [
            n
            for n, s in table.items()
            if s.kind is not str and getattr(self, n) is not None and getattr(self, n) != s.default
        ]
        changed = changed or [n for n, s in table.items() if s.kind is not str and getattr(self, n) is not None]
        shown = getattr(self, changed[0]) if len(changed) == 1 else tuple(getattr(self, n) for n in changed)
        raise ParameterError(
            ", ".join(changed), shown, f"values whose derived quantities are finite numbers ({'; '.join(bad)})"
        )

    # ---- derived quantities
    def size_distribution(self) -> SizeDistribution:
        return SizeDistribution(self.psd, self.psd_d50, self.psd_spread, self.psd_table)

    @property
    def mass(self) -> float:
        return float(sphere_mass(self.d, self.rho))

    @property
    def m_eff(self) -> float:
        return self.mass / 2.0

    @property
    def shear_rate(self) -> float | None:
        """The imposed shear rate in 1/s (None for cooling)."""
        return None

    @property
    def kn_value(self) -> float:
        """k_n in N/m from whichever of kstar, kn, tc (cooling: tc_tE0) the scene gives."""
        if self.kn is not None:
            return self.kn
        if self.kstar is not None:
            if self.shear_rate is None:
                raise ParameterError("kstar", self.kstar, "not defined without a shear rate: give kn or tc")
            return kn_from_kstar(self.kstar, self.rho, self.d, self.shear_rate)
        return self._kn_from_time(self._contact_time_given())

    def _contact_time_given(self) -> float:
        return float(self.tc)  # type: ignore[arg-type]

    def _kn_from_time(self, t: float) -> float:
        # t_DEM goes as k_n^-1/2 (contact_time's formula): k_n = (t_DEM at k_n = 1 / t)^2
        return (lsd_time(1.0, self.e, self.m_eff) / t) ** 2

    @property
    def t_dem(self) -> float:
        """t_DEM in s of a pair of equal spheres at d (m_eff = m/2); the given tc where tc is given."""
        if self.kn is None and self.kstar is None:
            return self._contact_time_given()
        return cast(float, lsd_time(self.kn_value, self.e, self.m_eff))  # float inputs: a float

    @property
    def damping(self) -> float:
        return lsd_damping(self.kn_value, self.e, self.m_eff) + 0.0  # e = 1: 0, not -0

    @property
    def kt_value(self) -> float:
        return self.kt_ratio * self.kn_value

    @property
    def kstar_value(self) -> float | None:
        """k* = k_n/(rho d^3 gammadot^2) (None without a shear rate)."""
        if self.kstar is not None:
            return self.kstar
        if self.shear_rate is None:
            return None
        return self.kn_value / kn_from_kstar(1.0, self.rho, self.d, self.shear_rate)

    @property
    def tau(self) -> float | None:
        """gammadot t_DEM, the dimensionless cutoff (None without a shear rate)."""
        return None if self.shear_rate is None else self.shear_rate * self.t_dem

    # ---- identity and description
    def identity(self, numerics: Any = None) -> str:
        """A short sha256 of the canonical JSON of the scene's name and fields and, given, the numerics (a
        ContinuumModel, FoamNumerics, DemNumerics, or a sequence of them): stable across Python runs and key order."""
        parts = [] if numerics is None else (list(numerics) if isinstance(numerics, (list, tuple)) else [numerics])
        doc = {
            "scene": self.NAME,
            "fields": self.to_dict(),
            "numerics": [{"kind": type(n).__name__, "fields": n.to_dict()} for n in parts],
        }
        return hashlib.sha256(_canonical(doc).encode("ascii")).hexdigest()[:ID_LENGTH]

    def derived(self) -> dict[str, Any]:
        """Every derived quantity by name (None where the scene has none, e.g. k* in cooling)."""
        out = {}
        for name, _unit, _doc in self.DERIVED:
            try:
                out[name] = getattr(self, name)
            except ParameterError:
                out[name] = None
        return out

    def describe(self) -> dict[str, Any]:
        """Every field with value, unit, doc, group, default and range, the derived quantities with units, and
        where each engine starts (`starts`)."""
        values = self.derived()
        return {
            "scene": self.NAME,
            "identity": self.identity(),
            "fields": self.fields_described(),
            "derived": {name: {"value": values[name], "unit": unit, "doc": doc} for name, unit, doc in self.DERIVED},
            "starts": self.starts(),
        }

    def starts(self) -> dict[str, str]:
        """Where each engine starts from this scene, in words (docs/model.md section 14): theory, openfoam
        (through the scene: `pydriver compare`, a sweep), openfoam_run (`pydriver run` without T0), dem (and
        lammps). They differ only where the physics lets them: a steady state does not depend on its start."""
        return {}

    def _continuum_start(self) -> str:
        scale = (self.shear_rate * self.d) ** 2  # type: ignore[operator]
        k = CONTINUUM_START[self.NAME]
        return (
            f"`pydriver run` without T0: T0 = {k:g} (gammadot d)^2 = {k * scale:.4g} m^2/s^2, the pseudo-time "
            f"iteration's scale-free initial guess (T0 given: that T0); the steady state does not depend on it "
            f"below MKT's unstable root"
        )


_SHEARED = (
    ("kstar_value", "-", "k* = k_n/(rho d^3 gammadot^2)"),
    ("tau", "-", "gammadot t_DEM, the dimensionless MKT cutoff"),
)


@dataclass(frozen=True)
class SimpleShearScene(_Scene):
    """Homogeneous simple shear in a periodic cubic box (Lees-Edwards in the DEM; one cell in granularFoam).

    Defaults: the paper's material (glass-like beads, d = 8 mm, rho = 2700 kg/m^3, e = 0.9) at phi = 0.5,
    gammadot = 1/s, with the reproduction's k* = 1e5 (K = 0.54 at phi = 0.57 matches the paper's "elastic
    energy > 45 %", docs/model.md section 5.1) and Chialvo and Sundaresan's 2000 particles. T0 is T* = 1 at
    these values (the DEM's start; the steady state does not depend on it below MKT's unstable root, T* ~ 90).
    """

    NAME = "simple-shear"
    KIND = "scene simple-shear"
    DERIVED = (
        _Scene.DERIVED
        + _SHEARED
        + (
            ("box_side", "m", "side of the cubic box: (N pi d^3/6/phi)^(1/3) (monodisperse at d)"),
            ("T0_star", "-", "initial temperature over (gammadot d)^2"),
        )
    )

    kstar: float | None = param(
        1e5,
        "-",
        "Campbell's stiffness k* = k_n/(rho d^3 gammadot^2) (one of kstar, kn, tc)",
        group="contact",
        one_of="stiffness",
    )
    phi: float = param(0.5, "-", "solid volume fraction", group="geometry", high=PHI_MAX)
    particles: int = param(
        2000,
        "-",
        "number of particles in the periodic box (DEM)",
        group="geometry",
        kind=int,
        low=2,
        low_open=False,
        high=MAX_PARTICLES,
        high_open=False,
    )
    gammadot: float = param(1.0, "1/s", "shear rate", group="driving")
    T0: float = param(
        6.4e-5, "m^2/s^2", "initial granular temperature (default (gammadot d)^2 at the defaults)", group="initial"
    )

    @property
    def shear_rate(self) -> float:
        return self.gammadot

    @property
    def box_side(self) -> float:
        return cast(float, (self.particles * math.pi * self.d**3 / 6.0 / self.phi) ** (1.0 / 3.0))  # a positive base

    @property
    def T0_star(self) -> float:
        return self.T0 / (self.gammadot * self.d) ** 2

    def starts(self) -> dict[str, str]:
        return {
            "theory": "no start: the steady state solved directly (section 5.1)",
            "openfoam": f"T0 = {self.T0:.4g} m^2/s^2 (T* = {self.T0_star:.4g}) in its one cell, the initial "
            f"state of its pseudo-time iteration to the steady state",
            "openfoam_run": self._continuum_start(),
            "dem": f"{self.particles} particles placed at random, Maxwellian velocities at T0 = {self.T0:.4g} "
            f"m^2/s^2 (T* = {self.T0_star:.4g}) about the linear shear profile, then sheared; the "
            f"average is taken over the second part of the run (avg_from)",
        }


@dataclass(frozen=True)
class PlaneShearScene(_Scene):
    """Plane shear between two walls at -U/2 and +U/2, periodic in x and z (the paper's Sec. IV.B).

    Defaults: the paper's Table II box (e = 0.9, d = 8 mm, rho = 2700 kg/m^3, U = 0.2 m/s, H = L = 0.2 m,
    W = 0.1 m, 7500 particles of which 695 glued to staggered-lattice walls), with k* = 2e5 as the
    reproduction's plane shear. T0 = 1e-4 m^2/s^2 is the DEM's elastic-phase temperature today.
    """

    NAME = "plane-shear"
    KIND = "scene plane-shear"
    DERIVED = (
        _Scene.DERIVED
        + _SHEARED
        + (
            ("gammadot", "1/s", "nominal shear rate U/H"),
            ("n_particles", "-", "particles including the wall particles (from phi_mean where given)"),
            ("n_free", "-", "free particles, n_particles - wall_count"),
            ("mean_phi", "-", "mean solid fraction of the free particles N_free pi d^3/6/(L H W) (or phi_mean)"),
        )
    )

    kstar: float | None = param(
        2e5,
        "-",
        "Campbell's stiffness k* = k_n/(rho d^3 (U/H)^2) (one of kstar, kn, tc)",
        group="contact",
        one_of="stiffness",
    )
    H: float = param(0.2, "m", "gap between the walls (y)", group="geometry")
    L: float = param(0.2, "m", "box length in the flow direction (x, periodic)", group="geometry")
    W: float = param(0.1, "m", "box width, spanwise (z, periodic)", group="geometry")
    particles: int | None = param(
        7500,
        "-",
        "particles including wall_count wall particles (one of particles, phi_mean)",
        group="geometry",
        kind=int,
        low=1,
        low_open=False,
        high=MAX_PARTICLES,
        high_open=False,
        one_of="filling",
    )
    phi_mean: float | None = param(
        None,
        "-",
        "mean solid fraction of the free particles (one of particles, phi_mean)",
        group="geometry",
        high=PHI_MAX,
        one_of="filling",
    )
    wall_count: int = param(
        695,
        "-",
        "wall particles counted in `particles` (the paper's Table II: 695)",
        group="geometry",
        kind=int,
        low_open=False,
        high=MAX_PARTICLES,
        high_open=False,
    )
    wall_lattice: str = param(
        "staggered",
        "-",
        "DEM wall spheres: staggered rows, square lattice, or random (wall_count in all)",
        group="geometry",
        kind=str,
        choices=WALL_LATTICES,
    )
    U: float = param(0.2, "m/s", "relative wall speed (walls at -U/2, +U/2)", group="driving")
    T0: float = param(1e-4, "m^2/s^2", "initial granular temperature", group="initial")

    def starts(self) -> dict[str, str]:
        return {
            "theory": "no start: the steady boundary-value problem solved from the solver's own initial "
            "guess (section 6.4)",
            "openfoam": f"uniform phi = phi_mean, T0 = {self.T0:.4g} m^2/s^2, the initial state of its "
            f"pseudo-time iteration to the steady state (a mesh finer than 80 cells starts from "
            f"the steady state on 4x fewer cells, itself started so)",
            "openfoam_run": self._continuum_start(),
            "dem": f"{self.n_free} free particles placed at random between the walls, Maxwellian velocities at "
            f"T0 = {self.T0:.4g} m^2/s^2, an elastic phase (e = 1, walls at rest, elastic_time) that "
            f"randomises it, then the shear; the average is taken over the second part of the run",
        }

    def _named(self, *keys: str) -> tuple[str, Any]:
        """(names, values) of those of KEYS that differ from their defaults (else the first): a rule on several
        fields names the ones the user changed."""
        table = specs(self)
        changed = [k for k in keys if getattr(self, k) is not None and getattr(self, k) != table[k].default]
        changed = changed or [keys[0]]
        shown = getattr(self, changed[0]) if len(changed) == 1 else tuple(getattr(self, k) for k in changed)
        return ", ".join(changed), shown

    def _scene_rules(self) -> None:
        v_p = math.pi * self.d**3 / 6.0
        volume = self.L * self.H * self.W
        need = self.wall_count + MIN_FREE_PARTICLES
        if self.phi_mean is None:
            assert self.particles is not None
            if self.particles < need:
                raise ParameterError(
                    *self._named("particles", "wall_count"),
                    f"particles >= wall_count + {MIN_FREE_PARTICLES} free = {need} "
                    f"(particles = {self.particles}, wall_count = {self.wall_count})",
                )
            phi = (self.particles - self.wall_count) * v_p / volume
            if not 0.0 < phi < PHI_MAX:
                raise ParameterError(
                    *self._named("particles", "wall_count", "d", "L", "H", "W"),
                    f"a count giving 0 < phi_mean < {PHI_MAX} (got {phi:.4g})",
                )
        else:
            n = self.n_particles
            if not need <= n <= MAX_PARTICLES:
                raise ParameterError(
                    *self._named("phi_mean", "wall_count", "d", "L", "H", "W"),
                    f"a fraction giving [{need}, {MAX_PARTICLES}] particles with wall_count = "
                    f"{self.wall_count} (got {n})",
                )
        if self.wall_lattice == "random":
            if self.wall_count < 2:
                raise ParameterError(
                    *self._named("wall_count", "wall_lattice"), "wall_count >= 2 with wall_lattice = random"
                )
        else:
            per_wall = (self.L / self.d) * (self.W / (math.sqrt(3.0) / 2.0 * self.d))
            if not 2.0 * per_wall <= MAX_PARTICLES:
                raise ParameterError(
                    *self._named("L", "W", "d", "wall_lattice"),
                    f"a box whose lattice walls hold at most {MAX_PARTICLES:.0e} particles (about "
                    f"{2.0 * per_wall:.3g})",
                )

    @property
    def shear_rate(self) -> float:
        return self.U / self.H

    @property
    def gammadot(self) -> float:
        return self.shear_rate

    @property
    def n_particles(self) -> int:
        if self.particles is not None:
            return self.particles
        n_free = self.phi_mean * self.L * self.H * self.W / (math.pi * self.d**3 / 6.0)  # type: ignore[operator]
        if not n_free <= 2 * MAX_PARTICLES:  # inf or nan too: a count past the limit, which the rules refuse
            return 2 * MAX_PARTICLES + 1
        return self.wall_count + int(round(n_free))

    @property
    def n_free(self) -> int:
        return self.n_particles - self.wall_count

    @property
    def mean_phi(self) -> float:
        if self.phi_mean is not None:
            return self.phi_mean
        return self.n_free * math.pi * self.d**3 / 6.0 / (self.L * self.H * self.W)


@dataclass(frozen=True)
class CoolingScene(_Scene):
    """Homogeneous cooling of a periodic box from T0 (Haff's law for KT, docs/model.md section 5.2).

    Defaults: the paper's material (d = 8 mm, rho = 2700 kg/m^3, e = 0.9) at foam's T0 = 1e-4 m^2/s^2, in
    the DEM's dilute box (phi = 0.05, 1000 particles) with its cutoff t_DEM = 0.01 t_E0. Both engines run
    it: the DEM follows Haff's law only in the dilute limit (tests/dem/test_cooling.py: phi = 0.05, t_DEM =
    0.01 t_E0, within 2-3 %), while granularFoam integrates the same KT/MKT/EKT ODE at any phi
    (tests/foam/test_homogeneous_foam.py) and needs a stiffness in seconds or N/m, which the scene derives
    (t_c = 0.01 t_E0 = 0.0208 s, k_n = 8.3 N/m). The stiffness is given as t_DEM/t_E0 because only that
    ratio (tau_c at T0) decides K; k* has no meaning without a shear rate.
    """

    NAME = "cooling"
    KIND = "scene cooling"
    DERIVED = _Scene.DERIVED + (
        ("t_E0", "s", "initial mean time between collisions, 1/t_E0 = (12/d) phi g0 sqrt(T0/pi) (eq. 9 at T0)"),
        ("tc_tE0_value", "-", "t_DEM/t_E0, MKT's tau_c at T0"),
        ("box_side", "m", "side of the cubic box: (N pi d^3/6/phi)^(1/3) (monodisperse at d)"),
    )

    kstar: float | None = param(
        None,
        "-",
        "not defined without a shear rate: give kn, tc or tc_tE0 instead",
        group="contact",
        one_of="stiffness",
    )
    tc_tE0: float | None = param(
        0.01,
        "-",
        "contact time over the initial collision time, t_DEM/t_E0 (one of kn, tc, tc_tE0)",
        group="contact",
        one_of="stiffness",
        high=1.0,
        high_open=False,
    )
    phi: float = param(0.05, "-", "solid volume fraction", group="geometry", high=PHI_MAX)
    particles: int = param(
        1000,
        "-",
        "number of particles in the periodic box (DEM)",
        group="geometry",
        kind=int,
        low=2,
        low_open=False,
        high=MAX_PARTICLES,
        high_open=False,
    )
    T0: float = param(1e-4, "m^2/s^2", "initial granular temperature", group="initial")

    def _contact_time_given(self) -> float:
        if self.tc is not None:
            return self.tc
        return float(self.tc_tE0) * self.t_E0  # type: ignore[arg-type]

    @property
    def t_E0(self) -> float:
        with warnings.catch_warnings():  # near packing: flagged where the theory is used, not on every look-up
            warnings.simplefilter("ignore", NearPackingWarning)
            return 1.0 / float(closures.collision_rate(self.phi, self.T0, self.d))

    def starts(self) -> dict[str, str]:
        state = f"T0 = {self.T0:.4g} m^2/s^2 at phi = {self.phi:g}, at rest"
        return {
            "theory": f"{state}: the ODE of section 5.2 from there (a transient: the start is the physics)",
            "openfoam": f"{state}, in its one cell, time-accurate",
            "openfoam_run": f"{state} (its default, the scene's)",
            "dem": f"{self.particles} particles placed at random, Maxwellian velocities at {state}",
        }

    @property
    def tc_tE0_value(self) -> float:
        return self.tc_tE0 if self.tc_tE0 is not None else self.t_dem / self.t_E0

    @property
    def box_side(self) -> float:
        return cast(float, (self.particles * math.pi * self.d**3 / 6.0 / self.phi) ** (1.0 / 3.0))  # a positive base


SCENES: dict[str, type[_Scene]] = {
    "simple-shear": SimpleShearScene,
    "plane-shear": PlaneShearScene,
    "cooling": CoolingScene,
}


def from_name(name: str, **values: Any) -> _Scene:
    """The scene NAME with these fields (the rest at its defaults), validated."""
    if name not in SCENES:
        raise ParameterError("scene", name, "one of " + ", ".join(SCENES))
    return SCENES[name].from_dict(values)


# ------------------------------------------------------------------ what is not the scene
@dataclass(frozen=True)
class ContinuumModel(_Validated):
    """The continuum's model options: the closures and the Johnson-Jackson wall model (plane shear)."""

    KIND = "the continuum model"

    model: str = param(
        "mkt",
        "-",
        "kinetic theory: kt, mkt (K-corrected dissipation) or ekt (Jenkins); granularFoam also "
        + ", ".join(FOAM_ONLY_MODELS)
        + " (calibrated MKT)",
        group="model",
        kind=str,
        choices=MODELS + FOAM_ONLY_MODELS,
    )
    g0_form: str = param(
        "torquato",
        "-",
        "radial distribution at contact (docs/model.md section 1)",
        group="model",
        kind=str,
        choices=closures.G0_FORMS,
    )
    mu_form: str = param(
        "gd99", "-", "density derivative in mu_k* (section 2.4)", group="model", kind=str, choices=closures.MU_FORMS
    )
    k_form: str = param(
        "exponential", "-", "form of K (section 3.2)", group="model", kind=str, choices=closures.K_FORMS
    )
    ekt_form: str = param(
        "sedfoam", "-", "EKT correlation length (section 7)", group="model", kind=str, choices=closures.EKT_FORMS
    )
    specularity: float = param(
        0.1,
        "-",
        "wall specularity Psi (plane shear; section 6.2)",
        group="walls",
        low_open=False,
        high=1.0,
        high_open=False,
    )
    e_wall: float | None = param(
        None,
        "-",
        "particle-wall restitution (None: the particles' e)",
        group="walls",
        high=1.0,
        high_open=False,
        optional=True,
    )
    wall_form: str = param(
        "mfix", "-", "wall contact factor chi_w (section 6.2)", group="walls", kind=str, choices=WALL_FORMS
    )
    flux_form: str = param(
        "conductive",
        "-",
        "flux the wall energy condition applies to (section 6.2)",
        group="walls",
        kind=str,
        choices=ENERGY_BCS,
    )


@dataclass(frozen=True)
class FoamNumerics(_Validated):
    """granularFoam's numerics (pydriver.foam.scenes' defaults today); None: derived there from the scene."""

    KIND = "granularFoam's numerics"

    cells: int = param(
        40, "-", "cells across the gap (plane shear)", group="numerics", kind=int, low=2, low_open=False, high=100_000
    )
    deltaT: float | None = param(
        None, "s", "pseudo-time step (None: 20/gammadot in plane shear)", group="numerics", optional=True
    )
    tolerance: float = param(
        1e-8, "-", "steady-state tolerance (relative change per step, plane shear)", group="numerics"
    )
    processes: int = param(
        1,
        "-",
        "MPI processes (plane shear)",
        group="numerics",
        kind=int,
        low=1,
        low_open=False,
        high=64,
        high_open=False,
    )
    end_time: float | None = param(
        None,
        "s",
        "end time (None: 2e7/gammadot in simple shear, 100 t_E0 in "
        "cooling, max(4e6/gammadot, 2e5 deltaT) in plane shear)",
        group="numerics",
        optional=True,
    )
    max_wall_s: float = param(900.0, "s", "wall-time budget of the solver run", group="numerics")
    coarse_start: str = param(
        "auto",
        "-",
        "auto: a mesh finer than 80 cells starts from the steady state on 4x fewer cells; off: from the uniform state",
        group="numerics",
        kind=str,
        choices=("auto", "off"),
    )
    steps: int = param(
        4000, "-", "time steps of the cooling run", group="numerics", kind=int, low=1, low_open=False, high=10_000_000
    )


@dataclass(frozen=True)
class DemNumerics(_Validated):
    """The DEM's numerics (dem.scenes' defaults today); the run length is the scene's: `for_scene`."""

    KIND = "the DEM's numerics"
    SCENE_DEFAULTS: ClassVar[dict[str, dict[str, Any]]] = {"plane-shear": {"time": 60.0}}

    dt: float = param(
        0.0, "s", "time step (0: t_DEM/50 of the lightest pair; at most that)", group="numerics", low_open=False
    )
    skin: float = param(0.1, "d", "Verlet skin in diameters", group="numerics", high=2.0, high_open=False)
    threads: int = param(
        0,
        "-",
        "numba threads (0: auto, one below 10000 particles, else every core; docs/dem.md)",
        group="numerics",
        kind=int,
        low=0,
        low_open=False,
        high=1024,
        high_open=False,
    )
    processes: int = param(
        1,
        "-",
        "MPI ranks of LAMMPS (engine lammps)",
        group="numerics",
        kind=int,
        low=1,
        low_open=False,
        high=4096,
        high_open=False,
    )
    seed: int = param(
        1, "-", "random seed", group="numerics", kind=int, low_open=False, high=2**63 - 1, high_open=False
    )
    samples: int = param(
        400,
        "-",
        "probe samples over the run",
        group="numerics",
        kind=int,
        low=8,
        low_open=False,
        high=10**7,
        high_open=False,
    )
    frames: int = param(
        0, "-", "a VTU frame every this many steps (0: none)", group="numerics", kind=int, low_open=False
    )
    avg_from: float = param(
        0.5,
        "-",
        "fraction of the run after which averages start",
        group="numerics",
        low_open=False,
        high=0.95,
        high_open=False,
    )
    checkpoint_every: int = param(
        0, "-", "checkpoint every this many steps (0: at the end only)", group="numerics", kind=int, low_open=False
    )
    sort_every: int = param(
        1,
        "-",
        "spatial sort every this many list rebuilds (0: never)",
        group="numerics",
        kind=int,
        low_open=False,
        high=10**6,
        high_open=False,
    )
    max_particle_steps: float = param(
        1e11, "-", "budget: a run costing more particle-steps is refused", group="numerics"
    )
    steps: int = param(
        0,
        "-",
        "steps of the run (0: from strain, time or time_tE)",
        group="numerics",
        kind=int,
        low_open=False,
        high=MAX_STEPS,
        high_open=False,
    )
    strain: float = param(100.0, "-", "total shear strain (simple shear)", group="numerics")
    time: float = param(
        0.0,
        "s",
        "simulated time (0: from strain or time_tE; plane shear: the shear time, 60 s)",
        group="numerics",
        low_open=False,
    )
    time_tE: float = param(20.0, "-", "run length in units of t_E0 (cooling)", group="numerics")
    elastic_time: float = param(
        1.0, "s", "elastic randomisation phase before the shear (plane shear)", group="numerics", low_open=False
    )
    slices: int = param(
        20,
        "-",
        "slices in y for the profiles (plane shear)",
        group="numerics",
        kind=int,
        low=1,
        low_open=False,
        high=10**4,
        high_open=False,
    )

    @classmethod
    def for_scene(cls, name: str, **changes: Any) -> DemNumerics:
        """The DEM's defaults for scene NAME (plane shear runs 60 s of shear by default), with these changes."""
        if name not in SCENES:
            raise ParameterError("scene", name, "one of " + ", ".join(SCENES))
        return cls.from_dict({**cls.SCENE_DEFAULTS.get(name, {}), **changes})


__all__ = [
    "GROUPS",
    "SCENES",
    "Spec",
    "param",
    "specs",
    "from_name",
    "SimpleShearScene",
    "PlaneShearScene",
    "CoolingScene",
    "ContinuumModel",
    "FoamNumerics",
    "DemNumerics",
    "MIN_FREE_PARTICLES",
]
