"""The one scene model (pydriver/theory/scene.py): fields, validation, derived quantities, identity, engines.

The derived relations are checked against formulas typed here, independently of the code (docs/model.md
sections 3.3, 5.2, 6.1, 8). The last tests construct today's engine inputs (dem.scenes' dataclasses and
pydriver.foam.scenes.resolve) from each scene's defaults: they document what the wiring step must keep, and
that the defaults are one physical state both engines accept.
"""

from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pydriver.theory import scene as sc
from pydriver.theory.validation import PHI_MAX, ParameterError

REPO = Path(__file__).resolve().parents[2]
FUZZ = settings(
    max_examples=int(os.environ.get("FUZZ_EXAMPLES", "150")),
    deadline=None,
    derandomize=not os.environ.get("FUZZ_RANDOM"),
    database=None,
    suppress_health_check=[HealthCheck.too_slow],
)

SCENE_CLASSES = list(sc.SCENES.values())
OTHER_CLASSES = [sc.ContinuumModel, sc.FoamNumerics, sc.DemNumerics]
ALL_CLASSES = SCENE_CLASSES + OTHER_CLASSES


def _numeric(cls) -> list[tuple[type, str, sc.Spec]]:
    return [(cls, name, spec) for name, spec in sc.specs(cls).items() if spec.kind is not str]


NUMERIC = [item for cls in ALL_CLASSES for item in _numeric(cls)]
NUMERIC_IDS = [f"{cls.__name__}.{name}" for cls, name, _ in NUMERIC]


def _default(cls):
    return cls()


def assert_refused(excinfo: pytest.ExceptionInfo, key: str) -> None:
    text = str(excinfo.value)
    assert "\n" not in text, text
    names = text.split(" = ", 1)[0].split(", ")
    assert key in names, text
    assert "is out of range: allowed" in text, text


# ------------------------------------------------------------------ the fields
@pytest.mark.parametrize("cls", ALL_CLASSES, ids=lambda c: c.__name__)
def test_every_field_has_unit_doc_default_and_range(cls) -> None:
    groups: dict[str, list[str]] = {}
    for name, spec in sc.specs(cls).items():
        assert spec.name == name
        assert spec.unit, name
        assert spec.doc and "\n" not in spec.doc, name
        assert spec.kind in (float, int, str), name
        if cls in SCENE_CLASSES:
            assert spec.group in sc.GROUPS, name
        if spec.kind is str:
            assert spec.choices or name == "psd_table", name  # the one free text: a file name
            assert spec.default in spec.choices or not spec.choices, name
        else:
            assert spec.low is not None or spec.high is not None, name
            assert spec.allowed.startswith(("(", "[", "a whole number in")), name
        if spec.one_of:
            groups.setdefault(spec.one_of, []).append(name)
        elif spec.default is None:
            assert spec.optional and "None" in spec.doc, name  # `None: ...` says what it means
        else:
            assert spec.check(spec.default) == spec.default, name  # the default is inside its own range
    for group, names in groups.items():  # exactly one member of an exclusive group is the default
        assert sum(sc.specs(cls)[n].default is not None for n in names) == 1, (group, names)


@pytest.mark.parametrize("name", ["simple-shear", "plane-shear", "cooling"])
def test_scenes_have_material_contact_geometry_driving(name: str) -> None:
    groups = {spec.group for spec in sc.specs(sc.SCENES[name]).values()}
    assert {"material", "contact", "geometry", "initial"} <= groups
    assert ("driving" in groups) == (name != "cooling")  # cooling is not driven
    keys = set(sc.specs(sc.SCENES[name]))
    assert {
        "e",
        "d",
        "rho",
        "psd",
        "psd_d50",
        "psd_spread",
        "psd_table",
        "polydispersity",
        "kstar",
        "kn",
        "tc",
        "mu",
        "kt_ratio",
        "T0",
    } <= keys
    extra = {
        "simple-shear": {"phi", "particles", "gammadot"},
        "plane-shear": {"U", "H", "L", "W", "particles", "phi_mean", "wall_count", "wall_lattice"},
        "cooling": {"phi", "particles", "tc_tE0"},
    }[name]
    assert extra <= keys
    numerics = set(sc.specs(sc.DemNumerics)) | set(sc.specs(sc.FoamNumerics)) | set(sc.specs(sc.ContinuumModel))
    assert not keys & numerics, keys & numerics  # the numerics and the model options are not scene fields


@pytest.mark.parametrize("cls", ALL_CLASSES, ids=lambda c: c.__name__)
def test_defaults_construct_and_round_trip(cls) -> None:
    obj = cls()
    assert cls.from_dict(obj.to_dict()) == obj
    assert cls.from_dict(dict(reversed(list(obj.to_dict().items())))) == obj
    assert obj.with_() == obj
    with pytest.raises(dataclasses_frozen_error()):
        setattr(obj, next(iter(obj.to_dict())), 1.0)
    if cls in SCENE_CLASSES:
        described = obj.describe()
        json.dumps(described, allow_nan=False)  # for `pydriver scene show NAME --json`
        assert set(described["fields"]) == set(sc.specs(cls))
        for entry in described["fields"].values():
            assert {"value", "unit", "doc", "allowed", "default", "group"} <= set(entry)
        for name, entry in described["derived"].items():
            assert entry["unit"] and entry["doc"], name
        assert described["identity"] == obj.identity()


def dataclasses_frozen_error() -> type[Exception]:
    import dataclasses

    return dataclasses.FrozenInstanceError


def test_scene_by_name_and_unknown_keys() -> None:
    assert sc.from_name("cooling") == sc.CoolingScene()
    assert sc.from_name("plane-shear", U=0.4).gammadot == pytest.approx(2.0)
    with pytest.raises(ParameterError) as exc:
        sc.from_name("couette")
    assert_refused(exc, "scene")
    with pytest.raises(ParameterError) as exc:
        sc.from_name("simple-shear", cells=40)  # a numerics key is not a scene field
    assert_refused(exc, "cells")
    with pytest.raises(ParameterError) as exc:
        sc.SimpleShearScene().with_(U=0.2)
    assert_refused(exc, "U")


# ------------------------------------------------------------------ one-line refusals
def _bad_values(spec: sc.Spec) -> list[object]:
    out: list[object] = [math.nan, math.inf, -math.inf]
    if spec.low is not None:
        below = (
            spec.low
            if spec.low_open
            else (spec.low - 1 if spec.kind is int else float(np.nextafter(spec.low, -math.inf)))
        )
        out.append(int(below) if spec.kind is int else below)
        out.append(-1e300)
    if spec.high is not None:
        above = (
            spec.high
            if spec.high_open
            else (spec.high + 1 if spec.kind is int else float(np.nextafter(spec.high, math.inf)))
        )
        out.append(int(above) if spec.kind is int else above)
    if spec.kind is int:
        out += [2.5, 10**400]
    out += ["0.5", True, [0.5]]
    return out


@pytest.mark.parametrize("cls,name,spec", NUMERIC, ids=NUMERIC_IDS)
def test_each_bad_value_refused_in_one_line(cls, name: str, spec: sc.Spec) -> None:
    base = _default(cls)
    for value in _bad_values(spec):
        with pytest.raises(ParameterError) as exc:
            base.with_(**{name: value})
        assert_refused(exc, name)
        assert str(exc.value).startswith(f"{name} = {value!r} is out of range: allowed "), str(exc.value)


def test_the_projects_one_line() -> None:
    with pytest.raises(ParameterError) as exc:
        sc.SimpleShearScene(e=1.5)
    assert str(exc.value) == "e = 1.5 is out of range: allowed (0, 1]"
    with pytest.raises(ParameterError) as exc:
        sc.CoolingScene(particles=2.5)
    assert str(exc.value) == "particles = 2.5 is out of range: allowed a whole number in [2, 1e+08]"
    with pytest.raises(ParameterError) as exc:
        sc.ContinuumModel(k_form="linear")
    assert str(exc.value) == "k_form = 'linear' is out of range: allowed one of exponential, luding, luding-printed"
    with pytest.raises(ParameterError) as exc:
        sc.SimpleShearScene(d=5e-324)
    assert "a normal double" in str(exc.value)


@pytest.mark.parametrize("cls", ALL_CLASSES, ids=lambda c: c.__name__)
def test_choices_refused_by_name(cls) -> None:
    for name, spec in sc.specs(cls).items():
        if spec.kind is str and spec.choices:
            for value in ("bogus", "", 1.0, None):
                with pytest.raises(ParameterError) as exc:
                    cls().with_(**{name: value})
                assert_refused(exc, name)


def test_parse_text() -> None:
    assert sc.SimpleShearScene.parse("e", "0.7") == 0.7
    assert sc.SimpleShearScene.parse("particles", "300") == 300
    assert sc.SimpleShearScene.parse("particles", "3e2") == 300
    assert sc.DemNumerics.parse("seed", str(2**63 - 1)) == 2**63 - 1
    assert sc.DemNumerics.parse("seed", "1e18") == 10**18
    assert sc.PlaneShearScene.parse("wall_lattice", "square") == "square"
    for key, text in (
        ("e", "abc"),
        ("particles", "2.5"),
        ("particles", "1e999"),
        ("cells", "40"),
        ("particles", ""),
    ):  # no value of the field's kind (cells: no field of the scene)
        with pytest.raises(ParameterError) as exc:
            sc.PlaneShearScene.parse(key, text)
        assert_refused(exc, key)
    for key, text in (("e", "1.5"), ("e", "nan"), ("wall_lattice", "hex")):  # typed; the construction refuses
        with pytest.raises(ParameterError) as exc:
            sc.PlaneShearScene.from_dict({key: sc.PlaneShearScene.parse(key, text)})
        assert_refused(exc, key)


def _fuzz_keys(cls) -> list[str]:
    return [n for n in sc.specs(cls) if n != "psd"]  # psd alone needs its d50/spread: tested below


ANY_VALUE = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.integers().map(lambda i: i * 10**300),
    st.text(max_size=8),
    st.booleans(),
    st.none(),
    st.sampled_from(["staggered", "random", "lognormal", "ggs", "mkt"]),
)


@pytest.mark.filterwarnings("error::RuntimeWarning")  # no overflow left to a later use of a valid scene
@pytest.mark.parametrize("cls", ALL_CLASSES, ids=lambda c: c.__name__)
@FUZZ
@given(data=st.data())
def test_fuzz_any_value_constructs_or_is_refused_by_name(cls, data) -> None:
    """One field at a time, any value: a valid scene with finite derived quantities, or one line naming it."""
    key = data.draw(st.sampled_from(_fuzz_keys(cls)), label="key")
    spec = sc.specs(cls)[key]
    inside = _inside(spec)
    value = data.draw(st.one_of(ANY_VALUE, inside) if inside is not None else ANY_VALUE, label="value")
    try:
        obj = cls().with_(**{key: value})
    except ParameterError as exc:
        text = str(exc)
        assert "\n" not in text and "Traceback" not in text
        assert key in text.split(" = ", 1)[0].split(", "), text
        return
    assert cls.from_dict(obj.to_dict()) == obj
    if isinstance(obj, sc._Scene):
        for name, got in obj.derived().items():
            assert got is None or math.isfinite(got), (name, got)
        json.dumps(obj.describe(), allow_nan=False)
        assert cls.from_dict(obj.to_dict()).identity() == obj.identity()


def _inside(spec: sc.Spec):
    """Values inside a numeric field's range (the fuzz's valid half)."""
    if spec.kind is str:
        return st.sampled_from(spec.choices) if spec.choices else None
    low = -1e300 if spec.low is None else spec.low
    high = 1e300 if spec.high is None else spec.high
    if spec.kind is int:
        return st.integers(
            min_value=int(low) + (1 if spec.low_open else 0),
            max_value=int(min(high, 10**18)) - (1 if spec.high_open else 0),
        )
    return st.floats(
        min_value=low,
        max_value=high,
        exclude_min=spec.low_open,
        exclude_max=spec.high_open,
        allow_nan=False,
        allow_infinity=False,
    )


# ------------------------------------------------------------------ cross-field rules
def test_one_stiffness() -> None:
    s = sc.SimpleShearScene()
    assert (s.kstar, s.kn, s.tc) == (1e5, None, None)
    assert sc.SimpleShearScene(kn=50.0).kstar is None  # the default kstar is not taken with kn
    assert s.with_(tc=0.01).to_dict()["kstar"] is None
    for a, b in (("kstar", "kn"), ("kstar", "tc"), ("kn", "tc")):
        with pytest.raises(ParameterError) as exc:
            sc.SimpleShearScene(**{a: 1.0, b: 1.0})
        assert_refused(exc, b)
        assert f"not together with {a}" in str(exc.value)
    with pytest.raises(ParameterError) as exc:
        sc.CoolingScene(kn=1.0, tc_tE0=0.01)
    assert_refused(exc, "tc_tE0")
    with pytest.raises(ParameterError) as exc:
        sc.CoolingScene(kstar=1e5)
    assert_refused(exc, "kstar")
    assert "without a shear rate" in str(exc.value)


def test_particles_or_phi_mean() -> None:
    p = sc.PlaneShearScene()
    q = p.with_(phi_mean=0.35)
    assert q.particles is None and q.mean_phi == 0.35
    with pytest.raises(ParameterError) as exc:
        sc.PlaneShearScene(particles=7500, phi_mean=0.35)
    assert_refused(exc, "phi_mean")
    need = p.wall_count + sc.MIN_FREE_PARTICLES
    assert p.with_(particles=need).n_free == sc.MIN_FREE_PARTICLES
    with pytest.raises(ParameterError) as exc:
        p.with_(particles=need - 1)
    assert_refused(exc, "particles")
    with pytest.raises(ParameterError) as exc:
        p.with_(wall_count=7500 - sc.MIN_FREE_PARTICLES + 1)
    assert_refused(exc, "wall_count")
    with pytest.raises(ParameterError) as exc:
        p.with_(particles=10**6)  # phi_mean above packing
    assert_refused(exc, "particles")
    with pytest.raises(ParameterError) as exc:
        p.with_(H=0.01)  # the same count in a thin gap: above packing, the changed key is named
    assert_refused(exc, "H")
    with pytest.raises(ParameterError) as exc:
        p.with_(phi_mean=1e-6)
    assert_refused(exc, "phi_mean")
    with pytest.raises(ParameterError) as exc:
        p.with_(wall_lattice="random", wall_count=1, particles=200)
    assert_refused(exc, "wall_count")
    with pytest.raises(ParameterError) as exc:
        p.with_(d=1e-5)  # lattice walls of 4.6e8 spheres
    assert_refused(exc, "d")


@pytest.mark.parametrize(
    "cls,changes,names",
    [
        (sc.SimpleShearScene, {"d": 1e102}, "d"),
        (sc.SimpleShearScene, {"d": 1e-120}, "d"),
        (sc.SimpleShearScene, {"d": 1e5, "rho": 1e300}, "d, rho"),
        (sc.SimpleShearScene, {"gammadot": 1e-300}, "gammadot"),
        (sc.PlaneShearScene, {"U": 1e-300}, "U"),
        (sc.CoolingScene, {"T0": 1e300, "phi": 0.6, "d": 1e-300}, "d"),
        (sc.CoolingScene, {"tc": 1e160}, "tc"),  # k_n subnormal: its dashpot would overflow to 0 (found by the fuzz)
        (sc.PlaneShearScene, {"tc": 1e160}, "tc"),
    ],
)
def test_overflowing_derived_quantities_refused_by_name(cls, changes, names) -> None:
    with pytest.raises(ParameterError) as exc:
        cls(**changes)
    text = str(exc.value)
    assert "\n" not in text
    assert set(names.split(", ")) <= set(text.split(" = ", 1)[0].split(", ")), text
    assert "derived" in text or "out of range" in text


def test_size_distribution_sets_d_to_the_sauter_mean(tmp_path: Path) -> None:
    from pydriver.theory.material import SizeDistribution, sauter_mean

    s = sc.SimpleShearScene(psd="lognormal", psd_d50=0.008, psd_spread=0.2)
    assert s.d == pytest.approx(sauter_mean(SizeDistribution("lognormal", 0.008, 0.2)), rel=1e-12)
    assert s.d != 0.008
    assert sc.SimpleShearScene.from_dict(s.to_dict()) == s  # d as stored is accepted back
    assert s.mass == pytest.approx(2700.0 * math.pi * s.d**3 / 6.0, rel=1e-14)
    for changes, key in (({"d": 0.008}, "d"), ({"polydispersity": 0.1}, "polydispersity"), ({}, "psd_d50")):
        base = {"psd": "lognormal", "psd_d50": 0.008, "psd_spread": 0.2, **changes}
        if key == "psd_d50":
            base.pop("psd_d50")
        with pytest.raises(ParameterError) as exc:
            sc.SimpleShearScene(**base)
        assert_refused(exc, key)
    with pytest.raises(ParameterError) as exc:
        sc.SimpleShearScene(psd_d50=0.008)  # meaningless without a psd
    assert_refused(exc, "psd_d50")
    table = tmp_path / "sieve.csv"
    table.write_text("d,passing\n0.004,0\n0.008,0.5\n0.012,1\n")
    t = sc.CoolingScene(psd="table", psd_table=str(table))
    assert 0.004 < t.d < 0.012
    # with_: a new distribution re-derives d; psd = none drops the distribution's keys (d: the default or given)
    assert s.with_(psd_spread=0.3).d != s.d
    assert s.with_(psd="none") == sc.SimpleShearScene()
    assert s.with_(psd="none", d=s.d).d == s.d
    assert sc.SimpleShearScene().with_(psd="ggs", psd_d50=0.008, psd_spread=4.0).d < 0.008


# ------------------------------------------------------------------ derived quantities, independent formulas
def _t_dem(kn: float, e: float, m: float) -> float:
    return math.sqrt((math.pi**2 + math.log(e) ** 2) * (m / 2.0) / kn)


def _g0_cs(phi: float) -> float:  # Carnahan-Starling (below phi = 0.49 Torquato is this)
    return (2.0 - phi) / (2.0 * (1.0 - phi) ** 3)


@pytest.mark.parametrize(
    "given",
    [
        {},
        {"e": 0.7, "d": 0.002, "rho": 1000.0, "gammadot": 3.0, "kstar": 5e4},
        {"kn": 80.0, "phi": 0.3, "particles": 500},
        {"tc": 1e-3, "e": 1.0},
    ],
)
def test_simple_shear_derived(given) -> None:
    s = sc.SimpleShearScene(**given)
    m = s.rho * math.pi * s.d**3 / 6.0
    assert s.mass == pytest.approx(m, rel=1e-14)
    assert s.m_eff == pytest.approx(m / 2.0, rel=1e-14)
    if "kn" in given:
        kn = given["kn"]
    elif "tc" in given:
        kn = (math.pi**2 + math.log(s.e) ** 2) * (m / 2.0) / given["tc"] ** 2
        assert s.t_dem == given["tc"]
    else:
        kn = s.kstar * s.rho * s.d**3 * s.gammadot**2
    assert s.kn_value == pytest.approx(kn, rel=1e-12)
    assert s.t_dem == pytest.approx(_t_dem(kn, s.e, m), rel=1e-12)
    assert s.kstar_value == pytest.approx(kn / (s.rho * s.d**3 * s.gammadot**2), rel=1e-12)
    assert s.tau == pytest.approx(s.gammadot * _t_dem(kn, s.e, m), rel=1e-12)
    assert s.damping == pytest.approx(-2.0 * math.log(s.e) / _t_dem(kn, s.e, m), abs=1e-300)
    assert math.copysign(1.0, s.damping) == 1.0  # e = 1: +0
    assert s.kt_value == pytest.approx(s.kt_ratio * kn, rel=1e-12)
    assert s.box_side**3 * s.phi == pytest.approx(s.particles * math.pi * s.d**3 / 6.0, rel=1e-12)
    assert s.T0_star == pytest.approx(s.T0 / (s.gammadot * s.d) ** 2, rel=1e-14)


def test_simple_shear_tau_from_kstar_is_the_theorys() -> None:
    """gammadot t_DEM depends on k* and e only (docs/model.md section 3.3): sqrt((pi^2 + ln^2 e)(pi/12)/k*)."""
    for d, rho, g in ((0.008, 2700.0, 1.0), (1.0, 1.0, 1.0), (3e-4, 8000.0, 40.0)):
        s = sc.SimpleShearScene(d=d, rho=rho, gammadot=g, kstar=1e5, e=0.9)
        assert s.tau == pytest.approx(math.sqrt((math.pi**2 + math.log(0.9) ** 2) * (math.pi / 12.0) / 1e5), rel=1e-12)


def test_plane_shear_derived() -> None:
    p = sc.PlaneShearScene()
    assert p.gammadot == p.U / p.H == 1.0
    n_free = 7500 - 695
    assert p.n_free == n_free
    assert p.mean_phi == pytest.approx(n_free * math.pi * 0.008**3 / 6.0 / (0.2 * 0.2 * 0.1), rel=1e-14)
    assert p.mean_phi == pytest.approx(0.456, abs=5e-4)  # the paper's Table II phi_mean 0.46
    assert p.kn_value == pytest.approx(2e5 * 2700.0 * 0.008**3 * (0.2 / 0.2) ** 2, rel=1e-14)
    assert p.kstar_value == 2e5
    # phi_mean -> particles -> phi_mean (to one particle)
    q = p.with_(phi_mean=0.35)
    volume_each = math.pi * 0.008**3 / 6.0
    assert q.n_particles == 695 + round(0.35 * 0.2 * 0.2 * 0.1 / volume_each)
    back = p.with_(particles=q.n_particles)
    assert abs(back.mean_phi - 0.35) <= volume_each / (0.2 * 0.2 * 0.1)
    fast = p.with_(U=2.0)
    assert fast.gammadot == 10.0
    assert fast.kn_value == pytest.approx(2e5 * 2700.0 * 0.008**3 * 100.0, rel=1e-14)


@pytest.mark.parametrize("given", [{}, {"phi": 0.3, "T0": 1.0, "tc_tE0": 0.05}, {"kn": 1e3}, {"tc": 0.002}])
def test_cooling_derived(given) -> None:
    c = sc.CoolingScene(**given)
    m = c.rho * math.pi * c.d**3 / 6.0
    t_e0 = 1.0 / ((12.0 / c.d) * c.phi * _g0_cs(c.phi) * math.sqrt(c.T0 / math.pi))  # eq. 9 at T0
    assert c.t_E0 == pytest.approx(t_e0, rel=1e-13)
    if "kn" in given:
        t = _t_dem(given["kn"], c.e, m)
    elif "tc" in given:
        t = given["tc"]
    else:
        t = given.get("tc_tE0", 0.01) * t_e0
    assert c.t_dem == pytest.approx(t, rel=1e-12)
    assert c.tc_tE0_value == pytest.approx(t / t_e0, rel=1e-12)
    assert c.kn_value == pytest.approx((math.pi**2 + math.log(c.e) ** 2) * (m / 2.0) / t**2, rel=1e-12)
    assert c.kstar_value is None and c.tau is None and c.shear_rate is None
    assert c.box_side**3 * c.phi == pytest.approx(c.particles * math.pi * c.d**3 / 6.0, rel=1e-12)


# ------------------------------------------------------------------ identity
def _another(spec: sc.Spec, value):
    """A different valid value of the field."""
    if spec.kind is str:
        return next(c for c in spec.choices if c != value)
    if value is None:
        return 0.5 if spec.high is None or spec.high >= 1 else spec.high / 2
    if spec.kind is int:
        return value + 1 if spec.high is None or value + 1 <= spec.high else value - 1
    if value == 0.0:
        return 0.01
    return value * 1.001 if spec.high is None or value * 1.001 <= spec.high else value * 0.999


@pytest.mark.parametrize("cls", SCENE_CLASSES, ids=lambda c: c.__name__)
def test_identity_sensitive_to_every_field(cls, tmp_path: Path) -> None:
    base = cls()
    seen = {base.identity()}
    table = tmp_path / "sieve.csv"
    table.write_text("d,passing\n0.004,0\n0.008,0.5\n0.012,1\n")
    for name, spec in sc.specs(cls).items():
        if name in ("psd", "psd_d50", "psd_spread", "psd_table") or (name == "kstar" and cls is sc.CoolingScene):
            continue
        if name == "wall_count":
            changed = base.with_(wall_count=700)
        elif name == "tc":
            changed = base.with_(tc=base.t_dem * 1.01)
        elif name == "kn":
            changed = base.with_(kn=base.kn_value * 1.01)
        elif name == "particles" and cls is sc.PlaneShearScene:
            changed = base.with_(particles=7501)
        elif name == "phi_mean":
            changed = base.with_(phi_mean=0.3)
        else:
            changed = base.with_(**{name: _another(spec, getattr(base, name))})
        assert changed.identity() not in seen, name
        seen.add(changed.identity())
    for psd in (
        base.with_(psd="lognormal", psd_d50=0.008, psd_spread=0.2),
        base.with_(psd="lognormal", psd_d50=0.008, psd_spread=0.25),
        base.with_(psd="lognormal", psd_d50=0.009, psd_spread=0.2),
        base.with_(psd="ggs", psd_d50=0.008, psd_spread=4.0),
        base.with_(psd="table", psd_table=str(table)),
    ):
        assert psd.identity() not in seen
        seen.add(psd.identity())
    assert cls.__name__ and len(base.identity()) == sc.ID_LENGTH


def test_identity_sensitive_to_the_scene_name_and_numerics() -> None:
    s = sc.SimpleShearScene()
    c = sc.CoolingScene()
    assert s.identity() != sc.CoolingScene().identity()
    ids = {s.identity()}
    for cls in OTHER_CLASSES:
        base = cls()
        assert s.identity(base) not in ids
        ids.add(s.identity(base))
        for name, spec in sc.specs(cls).items():
            value = getattr(base, name)
            other = 7.0 if name in ("deltaT", "end_time") else _another(spec, value)
            ident = s.identity(base.with_(**{name: other}))
            assert ident not in ids, (cls.__name__, name)
            ids.add(ident)
    assert s.identity((sc.ContinuumModel(), sc.FoamNumerics())) not in ids
    assert c.identity(sc.DemNumerics()) != c.identity(sc.DemNumerics.for_scene("plane-shear"))


def test_identity_stable_across_runs_and_order() -> None:
    s = sc.PlaneShearScene(e=0.95, particles=5913)
    assert sc.PlaneShearScene.from_dict(dict(reversed(list(s.to_dict().items())))).identity() == s.identity()
    assert sc.PlaneShearScene(e=0.95, particles=5913.0).identity() == s.identity()  # 5913.0 is 5913
    assert sc.SimpleShearScene(gammadot=1).identity() == sc.SimpleShearScene().identity()  # 1 is 1.0
    assert sc.SimpleShearScene(mu=-0.0).identity() == sc.SimpleShearScene().identity()
    code = (
        "from pydriver.theory import scene as sc; s = sc.PlaneShearScene(e=0.95, particles=5913); "
        "print(s.identity(), s.identity((sc.ContinuumModel(), sc.FoamNumerics())))"
    )
    got = set()
    for seed in ("1", "2"):
        run = subprocess.run(
            [sys.executable, "-c", code],
            cwd=REPO,
            capture_output=True,
            text=True,
            timeout=120,
            env={**os.environ, "PYTHONHASHSEED": seed},
        )
        assert run.returncode == 0, run.stderr[-2000:]
        got.add(run.stdout.strip())
    assert got == {f"{s.identity()} {s.identity((sc.ContinuumModel(), sc.FoamNumerics()))}"}


# ------------------------------------------------------------------ the numerics and the model options
def test_numerics_and_model_defaults_are_todays() -> None:
    import dem.scenes as dem_scenes
    from pydriver.foam import scenes as foam_scenes

    m = sc.ContinuumModel()
    # pydriver.foam.scenes' defaults before the scene model became their source (git 1a77068)
    defaults = {
        "g0_form": "torquato",
        "mu_form": "gd99",
        "k_form": "exponential",
        "ekt_form": "sedfoam",
        "specularity": 0.1,
        "wall_form": "mfix",
        "flux_form": "conductive",
        "cells": 40,
        "tolerance": 1e-8,
        "processes": 1,
        "coarse_start": "auto",
    }
    for key in ("g0_form", "mu_form", "k_form", "ekt_form", "specularity", "wall_form", "flux_form"):
        assert getattr(m, key) == defaults[key], key
    assert m.e_wall is None  # the particles' e, as resolve sets it
    assert foam_scenes.resolve("plane-shear", "kt", {"e": 0.8})["e_wall"] == 0.8
    f = sc.FoamNumerics()
    assert (f.cells, f.tolerance, f.processes, f.coarse_start) == (
        defaults["cells"],
        defaults["tolerance"],
        defaults["processes"],
        defaults["coarse_start"],
    )
    assert f.steps == 4000  # foam's cooling steps
    for key in ("cells", "deltaT", "tolerance", "processes", "end_time", "max_wall_s", "coarse_start", "steps"):
        assert key in foam_scenes.keys("plane-shear") or key in foam_scenes.keys("cooling"), key
    dem_fields = {}
    for cls in (dem_scenes.SimpleShear, dem_scenes.PlaneShear, dem_scenes.Cooling):
        dem_fields.update({(cls.scene, k): v for k, v in cls().to_dict().items()})
    for name in sc.specs(sc.DemNumerics):
        if name == "processes":
            continue  # LAMMPS's ranks, a command-line setting of the DEM today
        for scene_name in sc.SCENES:
            if (scene_name, name) in dem_fields:
                want = dem_fields[(scene_name, name)]
                assert getattr(sc.DemNumerics.for_scene(scene_name), name) == want, (scene_name, name)


# ------------------------------------------------------------------ the engines accept the defaults
def dem_inputs(s: sc._Scene) -> dict:
    """The scene as today's DEM dataclass keys (what the wiring must map)."""
    out = {k: getattr(s, k) for k in ("e", "d", "rho", "mu", "kt_ratio", "polydispersity")}
    if s.kstar is not None:
        out["kstar"] = s.kstar
    elif isinstance(s, sc.CoolingScene) and s.tc_tE0 is not None:
        out["tc_tE0"] = s.tc_tE0  # the DEM's cooling takes t_DEM/t_E0 by the same name
    else:
        out["kn"] = s.kn_value
    if isinstance(s, sc.SimpleShearScene):
        out.update(phi=s.phi, particles=s.particles, gammadot=s.gammadot, T0=s.T0_star)  # T0 in (gammadot d)^2
    elif isinstance(s, sc.PlaneShearScene):
        out.update(
            U=s.U,
            H=s.H,
            L=s.L,
            W=s.W,
            particles=s.n_particles,
            wall_count=s.wall_count,
            wall_lattice=s.wall_lattice,
            T0=s.T0,
        )
    else:
        out.update(phi=s.phi, particles=s.particles, T0=s.T0)
    return out


def foam_inputs(s: sc._Scene) -> dict:
    """The scene as today's `pydriver run --set` keys."""
    out = {k: getattr(s, k) for k in ("e", "d", "rho", "T0")}
    out.update({"kstar": s.kstar} if s.kstar is not None else {"tc": s.t_dem})
    if isinstance(s, sc.SimpleShearScene):
        out.update(phi=s.phi, gammadot=s.gammadot)
    elif isinstance(s, sc.PlaneShearScene):
        out.update(U=s.U, H=s.H, L=s.L, W=s.W, phi_mean=s.mean_phi)  # foam's particles assume 695 wall particles
    else:
        out.update(phi=s.phi)
    return out


@pytest.mark.parametrize("name", list(sc.SCENES))
def test_defaults_are_one_state_both_engines_accept(name: str, dem_build) -> None:
    import dem.scenes as dem_scenes
    from pydriver.foam import scenes as foam_scenes

    s = sc.SCENES[name]()
    p = dem_scenes.SCENES[name](**dem_inputs(s))
    b = dem_build(p)
    assert b.t_dem == pytest.approx(s.t_dem, rel=1e-12)
    assert b.info["kn"] == pytest.approx(s.kn_value, rel=1e-12)
    if name == "cooling":
        assert b.info["t_E0"] == pytest.approx(s.t_E0, rel=1e-12)
        assert b.info["L"] == pytest.approx(s.box_side, rel=1e-12)
    elif name == "simple-shear":
        assert b.info["L"] == pytest.approx(s.box_side, rel=1e-12)
        assert b.gammadot == s.gammadot
    else:
        assert b.gammadot == s.gammadot and b.n_free == s.n_free
        assert b.info["phi_box"] == pytest.approx(s.mean_phi, rel=1e-12)
    for model in ("kt", "mkt", "ekt"):
        r = foam_scenes.resolve(name, model, foam_inputs(s))
        if model == "mkt":
            assert r["t_c"] == pytest.approx(s.t_dem, rel=1e-12)
    r = foam_scenes.resolve(name, "mkt", foam_inputs(s))
    if name == "cooling":
        assert r["t_E0"] == pytest.approx(s.t_E0, rel=1e-12)
    else:
        assert r["tau"] == pytest.approx(s.tau, rel=1e-12)
        assert r["gammadot"] == pytest.approx(s.gammadot, rel=1e-15)
    if name == "plane-shear":
        by_count = {k: v for k, v in foam_inputs(s).items() if k != "phi_mean"}
        r = foam_scenes.resolve(name, "mkt", {**by_count, "particles": s.n_particles})
        assert r["phi_mean"] == pytest.approx(s.mean_phi, rel=1e-12)  # the same box by its count


def test_the_physical_state_the_engines_disagreed_on() -> None:
    """The engines' defaults differed (the open issue): the scene's are one choice; here is what changed for each
    (foam's: its defaults before the scene model became their source, git 1a77068; foam's now are the scene's)."""
    import dem.scenes as dem_scenes
    from pydriver.foam import scenes as foam_scenes

    s = sc.SimpleShearScene()
    foam = {"phi": 0.49, "d": 0.008, "kstar": 1e5}  # before the scene model (git 1a77068)
    dem_then = {"phi": 0.3, "d": 1.0, "kstar": 2e5}  # before the scene model (git 4bb8e05)
    dem = dem_scenes.SimpleShear()
    assert (foam["phi"], dem_then["phi"], dem.phi, s.phi) == (0.49, 0.3, 0.5, 0.5)
    assert (foam["d"], dem_then["d"], dem.d, s.d) == (0.008, 1.0, 0.008, 0.008)
    assert (foam["kstar"], dem_then["kstar"], dem.kstar, s.kstar) == (1e5, 2e5, 1e5, 1e5)
    c = sc.CoolingScene()
    assert (0.3, dem_scenes.Cooling().phi, c.phi) == (0.3, 0.05, 0.05)
    now = foam_scenes.resolve("simple-shear", "kt", {})
    assert (now["phi"], now["d"], now["kstar"]) == (s.phi, s.d, s.kstar)
    assert foam_scenes.resolve("cooling", "kt", {})["phi"] == c.phi
    assert c.phi < PHI_MAX


def test_foams_builder_of_built_objects_is_resolves() -> None:
    """pydriver.foam.scenes.resolve_objects (what a sweep's backend calls on the objects it keeps) gives resolve's
    case parameters, T0's start included; the backend calls it, not the module's private builder."""
    from pydriver.foam import scenes as foam_scenes
    from pydriver.study.backends import OpenFoamBackend

    for name, sets in [
        ("simple-shear", {"e": 0.8}),
        ("simple-shear", {"T0": 1e-4}),
        ("cooling", {}),
        ("plane-shear", {"e": 0.7, "cells": 40}),
        ("plane-shear", {"T0": 2e-4}),
    ]:
        objects = foam_scenes.scene_objects(name, "mkt", sets)
        assert foam_scenes.resolve_objects(*objects, sets) == foam_scenes.resolve(name, "mkt", sets)
        assert OpenFoamBackend().build(name, "mkt", dict(sets)).run_input == foam_scenes.resolve(name, "mkt", sets)
    with pytest.raises(ParameterError, match=r"^mu = 0.5 is out of range"):
        foam_scenes.resolve_objects(*foam_scenes.scene_objects("simple-shear", "kt", {"mu": 0.5}), {"mu": 0.5})
    source = (REPO / "pydriver" / "study" / "backends.py").read_text()
    assert "scenes._" not in source


def test_foams_wall_particles_are_the_scenes_wall_count() -> None:
    """granularFoam records a plane shear's particle count only with the paper's walls: PlaneShearScene's
    wall_count default, the one source (no second 695 in pydriver/foam/scenes.py)."""
    from pydriver.foam import scenes as foam_scenes

    default = sc.specs(sc.PlaneShearScene)["wall_count"].default
    assert foam_scenes.resolve("plane-shear", "kt", {"particles": 7000})["particles"] == 7000
    assert "particles" not in foam_scenes.resolve("plane-shear", "kt", {"particles": 7000, "wall_count": default - 1})
    source = (REPO / "pydriver" / "foam" / "scenes.py").read_text()
    assert "WALL_PARTICLES" not in source and not re.search(r"[=(,]\s*695\b", source)


@pytest.mark.parametrize("name", list(sc.SCENES))
def test_each_engines_start_is_said_and_is_what_it_does(name: str, dem_build) -> None:
    """describe()'s `starts`: every engine's starting state in words, and each is what that engine does with
    the scene: granularFoam from the scene at its T0, `pydriver run` without T0 at CONTINUUM_START (the
    steady scenes), the DEM's Maxwellian at T0 (dem.initial rescales it to T0 exactly)."""
    import dem.scenes as dem_scenes
    from pydriver.foam import scenes as foam_scenes

    s = sc.SCENES[name]()
    starts = s.describe()["starts"]
    assert set(starts) == {"theory", "openfoam", "openfoam_run", "dem"} and all(starts.values())
    assert f"T0 = {s.T0:.4g} m^2/s^2" in starts["openfoam"] and f"{s.T0:.4g} m^2/s^2" in starts["dem"]
    assert foam_scenes.T_START is sc.CONTINUUM_START  # one table
    p = foam_scenes.case_parameters(s, sc.ContinuumModel(model="kt"), sc.FoamNumerics())
    assert p["T0"] == s.T0  # through the scene: the scene's T0
    run = foam_scenes.resolve(name, "kt", {})
    if name in sc.CONTINUUM_START:
        k = sc.CONTINUUM_START[name]
        assert run["T0"] == k * (s.shear_rate * s.d) ** 2 and f"T0 = {k:g} (gammadot d)^2" in starts["openfoam_run"]
    else:
        assert run["T0"] == s.T0  # cooling: the start is the physics, the scene's everywhere
    b = dem_build(dem_scenes.from_scene(s))
    system = dem_build.systems[0]
    free = system.free != 0
    m, v = system.mass[free], system.vel[free]
    T = float((m[:, None] * v**2).sum() / (3.0 * m.sum()))
    if name == "simple-shear":  # about the linear profile: the fluctuation is T0
        y = np.asarray(system.pos)[:, 1]
        v = v - np.column_stack([s.gammadot * (y - b.system.geo.yc), 0 * y, 0 * y])
        T = float((m[:, None] * v**2).sum() / (3.0 * m.sum()))
    assert T == pytest.approx(s.T0, rel=1e-9)


def test_the_theory_backends_cooling_starts_at_the_scenes_T0(tmp_path: Path) -> None:
    """A theory cooling case without T0 starts where granularFoam and the DEM do: the scene's T0 (was 1e-3)."""
    from pydriver.study.backends import TheoryBackend

    out = TheoryBackend().run("cooling", "kt", {"phi": 0.1, "e": 0.9, "t_end": 0.01}, tmp_path)
    t, T = np.loadtxt(tmp_path / out["series"], delimiter=",", skiprows=1, unpack=True)
    assert T[0] == sc.CoolingScene().T0
