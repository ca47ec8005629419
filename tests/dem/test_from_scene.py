"""dem.scenes.from_scene: the DEM dataclass for a pydriver.theory.scene scene, its derived values the scene's."""

from __future__ import annotations

import dataclasses
from unittest import mock

import numpy as np
import pytest
from conftest import make_system  # tests/dem/conftest.py: at import, while it is the conftest module named so

import dem.scenes as ds
from pydriver.theory import scene as sc
from pydriver.theory.validation import ParameterError

SCENES = [
    sc.SimpleShearScene(),
    sc.SimpleShearScene(tc=1e-4, mu=0.3, e=0.8, d=0.002, gammadot=3.0),
    sc.PlaneShearScene(),
    sc.PlaneShearScene(phi_mean=0.3, kn=2e4),
    sc.CoolingScene(),
    sc.CoolingScene(kn=50.0, phi=0.1),
    sc.CoolingScene(tc=0.02),
    sc.CoolingScene(psd="lognormal", psd_d50=0.008, psd_spread=0.2),
]


@pytest.mark.parametrize("scene", SCENES, ids=lambda s: f"{s.NAME}-{s.identity()[:6]}")
def test_the_dem_builds_the_scenes_state(scene, dem_build) -> None:
    p = ds.from_scene(scene)
    assert type(p) is ds.SCENES[scene.NAME]
    b = dem_build(p)
    assert b.t_dem == pytest.approx(scene.t_dem, rel=1e-12)
    assert b.info["kn"] == pytest.approx(scene.kn_value, rel=1e-12)
    assert (p.e, p.mu, p.kt_ratio, p.rho) == (scene.e, scene.mu, scene.kt_ratio, scene.rho)
    assert p.d == pytest.approx(scene.d, rel=1e-12)
    if isinstance(scene, sc.PlaneShearScene):
        assert (b.gammadot, b.n_free) == (scene.gammadot, scene.n_free)
        box = scene.L * scene.H * scene.W  # phi_mean's count rounds: the fraction of the count
        assert b.info["phi_box"] == pytest.approx(scene.n_free * np.pi * scene.d**3 / 6.0 / box, rel=1e-12)
    elif scene.psd == "none":  # with a psd the box holds the sampled volume, the scene's is at d
        assert b.info["L"] == pytest.approx(scene.box_side, rel=1e-12)
    if isinstance(scene, sc.SimpleShearScene):
        assert p.T0 * (p.gammadot * p.d) ** 2 == pytest.approx(scene.T0, rel=1e-15)  # the DEM's T0 is T0*
    if isinstance(scene, sc.CoolingScene):
        assert b.info["t_E0"] == pytest.approx(scene.t_E0, rel=1e-12)


def test_the_numerics_are_the_dems() -> None:
    n = sc.DemNumerics(threads=2, seed=9, strain=5.0, dt=1e-6, samples=40, time_tE=3.0, slices=8)
    p = ds.from_scene(sc.SimpleShearScene(), n)
    assert (p.threads, p.seed, p.strain, p.dt, p.samples) == (2, 9, 5.0, 1e-6, 40)
    assert ds.from_scene(sc.CoolingScene(), n).time_tE == 3.0
    plane = ds.from_scene(sc.PlaneShearScene(), n)
    assert (plane.slices, plane.time) == (8, 60.0)  # time = 0: the DEM's 60 s of shear
    assert ds.from_scene(sc.PlaneShearScene(), n.with_(time=5.0)).time == 5.0
    assert ds.from_scene(sc.PlaneShearScene()).time == sc.DemNumerics.for_scene("plane-shear").time


# ------------------------------------------------------------------ the DEM's physical fields are the scene's
@pytest.mark.parametrize("name", list(ds.SCENES))
def test_the_dems_defaults_are_the_scenes(name) -> None:
    cls = ds.SCENES[name]
    scene_cls = sc.SCENES[name]
    assert cls.SCENE_CLASS is scene_cls
    assert cls().to_scene() == scene_cls()  # one physical state
    assert ds.from_scene(scene_cls()).to_dict() == cls().to_dict()
    table = sc.specs(scene_cls)
    for f in dataclasses.fields(cls):
        if "scene" not in f.metadata:
            continue  # numerics: the DEM's own
        spec = table[f.metadata["scene"]]
        if f.name == "kn":
            assert f.default == 0.0  # 0: from kstar (cooling: tc_tE0), the scene's default stiffness
        elif (name, f.name) == ("simple-shear", "T0"):  # the DEM's T0 is T0/(gammadot d)^2
            assert f.default == scene_cls().T0_star == 1.0
        else:
            assert f.default == spec.default, f.name
            assert spec.unit in f.metadata["doc"] and spec.doc in f.metadata["doc"]
    assert "tc" not in {f.name for f in dataclasses.fields(cls)}  # tc is a time in s: a scene key, kn here


def test_the_scenes_defaults_in_numbers() -> None:
    """The deliberate change of the one-scene model: the DEM's defaults were reduced units (d = 1, rho = 1)."""
    s, c, p = ds.SimpleShear(), ds.Cooling(), ds.PlaneShear()
    assert (s.phi, s.d, s.rho, s.kstar, s.gammadot, s.T0, s.particles) == (0.5, 0.008, 2700.0, 1e5, 1.0, 1.0, 2000)
    assert (c.phi, c.d, c.rho, c.T0, c.tc_tE0, c.particles) == (0.05, 0.008, 2700.0, 1e-4, 0.01, 1000)
    assert (p.kstar, p.d, p.rho, p.U, p.H, p.particles, p.wall_count, p.T0) == (
        2e5,
        0.008,
        2700.0,
        0.2,
        0.2,
        7500,
        695,
        1e-4,
    )


def test_a_physical_value_is_validated_by_the_scene() -> None:
    with pytest.raises(ParameterError, match=r"^e = 1.5 is out of range: allowed \(0, 1\]$"):
        ds.SimpleShear(e=1.5)
    with pytest.raises(ParameterError, match=r"phi = 0.63 is out of range: allowed \(0, 0.62\] in the DEM"):
        ds.SimpleShear(phi=0.63)  # the scene allows it, the DEM's random start does not
    with pytest.raises(ParameterError, match="particles"):
        ds.PlaneShear(particles=790)  # the scene's rule: wall_count + 100 free
    with pytest.raises(ParameterError, match=r"^T0 = -1.0 is out of range"):
        ds.SimpleShear(T0=-1.0)  # named as the DEM's key, in its units
    p = ds.Cooling()
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.e = 0.0  # frozen: validated once, at construction
    with pytest.raises(ParameterError, match="e = 0.0"):
        dataclasses.replace(p, e=0.0)  # a changed copy is validated afresh
    assert ds.Cooling(kn=5.0).to_scene().kn == 5.0 and ds.Cooling(kn=5.0).to_scene().tc_tE0 is None
    assert ds.SimpleShear(kn=5.0).to_scene().kstar is None  # kn > 0 overrides kstar, as before


def test_the_command_line_takes_scene_and_numerics_keys(dem_build) -> None:
    from dem.cli import parse

    p, ns = parse(["simple-shear", "--set", "d=0.016", "T0=2.56e-4", "tc=1e-3", "threads=2", "strain=5"])
    scene = sc.SimpleShearScene(d=0.016, T0=2.56e-4, tc=1e-3)
    assert p.T0 == pytest.approx(1.0, rel=1e-15)  # m^2/s^2 on the command line, (gammadot d)^2 in the dataclass
    assert p.kn == scene.kn_value and (p.threads, p.strain) == (2, 5.0)
    assert dem_build(p).t_dem == pytest.approx(1e-3, rel=1e-12)  # t_c in s
    p, _ = parse(["cooling", "--set", "tc_tE0=0.02", "time_tE=3"])
    assert (p.tc_tE0, p.kn, p.time_tE) == (0.02, 0.0, 3.0)
    p, _ = parse(["plane-shear", "--set", "phi_mean=0.3", "slices=8"])
    assert p.particles == sc.PlaneShearScene(phi_mean=0.3).n_particles and p.slices == 8
    assert ns.gas is not None  # air judged by default: every scene is SI
    _, ns = parse(["simple-shear", "--set", "gas=none"])
    assert ns.gas is None


def _e_checks(monkeypatch):
    """A function giving the values the scene's range check of `e` saw (pydriver.theory.scene.Spec.check)."""
    spy = mock.create_autospec(sc.Spec.check, side_effect=sc.Spec.check)
    monkeypatch.setattr(sc.Spec, "check", spy)
    return lambda: [c.args[1] for c in spy.call_args_list if c.args[0].name == "e"]


def _counted_scenes(monkeypatch) -> list:
    """The scene constructions of the DEM dataclasses from now on."""
    scenes: list = []
    build_scene = ds.Common._build_scene
    monkeypatch.setattr(ds.Common, "_build_scene", lambda self: scenes.append(self) or build_scene(self))
    return scenes


def test_e_is_validated_once_from_the_command_line_to_the_built_system(monkeypatch, dem_build) -> None:
    """`pydriver dem simple-shear --set e=0.95`: one range check of e (the scene's, at its construction), no
    second scene from the DEM's dataclass, and one system built, which the run takes."""
    import dem.runner
    from pydriver.cli import main

    e_checks = _e_checks(monkeypatch)
    scenes, systems = _counted_scenes(monkeypatch), dem_build.systems
    ran: list = []

    class _Result:
        def summary(self) -> dict:
            return {}

    monkeypatch.setattr(dem.runner, "run", lambda p, **kw: ran.append((p, kw["built"])) or _Result())
    monkeypatch.setattr(dem.runner, "air_check", lambda res, p, gas: {"gas_message": ""})
    assert main(["dem", "simple-shear", "--set", "e=0.95", "--quiet", "--out", "unused"]) == 0
    assert e_checks() == [0.95] and scenes == []
    assert len(systems) == 1 and systems[0].e == 0.95
    assert len(ran) == 1 and ran[0][1].system is systems[0] and ran[0][0].e == 0.95


def test_e_is_validated_once_from_the_dataclass_to_the_built_system(monkeypatch, dem_build) -> None:
    """dem.run(SimpleShear(e=0.95, ...)) and from_scene: one range check of e, one scene, one build."""
    import dem
    import dem.runner

    e_checks = _e_checks(monkeypatch)
    scenes, systems = _counted_scenes(monkeypatch), dem_build.systems
    built: list = []

    class Built(Exception):
        """The run stops at its built system (the fake one cannot step)."""

    def build(p):
        built.append(ds.build(p))
        raise Built

    monkeypatch.setattr(dem.runner, "build", build)
    monkeypatch.setattr(dem.runner, "_set_threads", lambda n, particles=0: 1)
    with pytest.raises(Built):
        dem.run(ds.SimpleShear(e=0.95, particles=64, phi=0.3, strain=0.2, samples=10))
    assert e_checks() == [0.95] and len(scenes) == 1 and len(built) == 1 and systems[0].e == 0.95
    scenes.clear()
    p = ds.from_scene(sc.SimpleShearScene(e=0.95))
    dem_build(p)
    assert e_checks() == [0.95, 0.95] and scenes == [] and p.to_scene().e == 0.95  # the scene's, not again


SCENE_CHECK = "theory/scene.py:check"  # the one validation: the scene's construction (Spec.check of e)


@pytest.mark.parametrize("name", list(sc.SCENES))
def test_one_check_of_e_from_the_command_line_to_the_solvers_dictionary(e_checks, tmp_path, name) -> None:
    """`pydriver run NAME --set e=0.8`: parse_sets types it, the scene's construction checks it, the case
    parameters and the written dictionary take it unchecked: one range check of e in all (KT and MKT)."""
    from pydriver.foam import case_writer
    from pydriver.foam import scenes as foam_scenes

    places = e_checks
    for model in ("kt", "mkt"):
        p = foam_scenes.resolve(name, model, foam_scenes.parse_sets(name, ["e=0.8"]))
        case_writer.write_case(p, tmp_path / model)
        assert p["e"] == 0.8
    assert places == [SCENE_CHECK, SCENE_CHECK]  # one per walk


@pytest.mark.parametrize("name", list(sc.SCENES))
def test_one_check_of_e_from_the_command_line_to_the_dems_system(e_checks, name) -> None:
    """`pydriver dem NAME --set e=0.8`: dem.cli types it, the scene checks it, the DEM's dataclass, build() and
    the real dem.system.System it makes (the dashpot by dem.contact.lsd_prefactor, the formula alone) take it
    unchecked, and so does plane shear's switch to its shear phase: one range check of e on the DEM's walk."""
    from dem.cli import parse
    from dem.contact import lsd_prefactor

    places = e_checks
    extra = ["particles=1000"] if name == "plane-shear" else ["particles=50", "phi=0.3"]  # a small real box
    p, _ = parse([name, "--set", "e=0.8", *extra])
    built = ds.build(p)
    built.set_phase(True)  # plane shear: the shear phase's dashpot (nothing for the scenes of one phase)
    assert places == [SCENE_CHECK] and p.e == 0.8  # exactly one: the scene's construction
    assert built.system.c_pref == lsd_prefactor(0.8)  # the scene's e reached the System's dashpot
    places.clear()
    ds.from_scene(sc.SCENES[name](e=0.8))
    assert places == [SCENE_CHECK]  # the scene's construction; from_scene takes it as it is


def test_a_direct_caller_of_the_dashpot_or_the_system_still_gets_the_one_line_error(e_checks) -> None:
    """Outside a scene's walk: dem.contact.dashpot_prefactor and dem.system.System (without e_checked) check e
    once, with the scene's one-line message; lsd_prefactor is the same formula, bit for bit."""
    from dem.boundaries import Geometry
    from dem.contact import dashpot_prefactor, lsd_prefactor

    message = r"^e = 1.5 is out of range: allowed \(0, 1\]$"
    with pytest.raises(ParameterError, match=message):
        dashpot_prefactor(1.5)
    with pytest.raises(ParameterError, match=message):
        make_system([[1.0, 1.0, 1.0]], [[0.0, 0.0, 0.0]], Geometry(10.0, 10.0, 10.0), e=1.5, dt=1e-3)
    assert e_checks == ["dem/contact.py:dashpot_prefactor"] * 2  # one check each
    for e in (1e-6, 0.1, 0.5, 0.7, 0.8, 0.9, 0.95, 0.99, 1.0):
        assert lsd_prefactor(e) == dashpot_prefactor(e)


def test_a_formula_called_directly_still_refuses_a_bad_e() -> None:
    """Outside a scene the formulas keep their guard, check_restitution (the scene's interval, one call each)."""
    from pydriver.theory import contact

    for f in (contact.contact_time, contact.damping_coefficient):
        with pytest.raises(ParameterError, match=r"^e = 1.5 is out of range: allowed \(0, 1\]$"):
            f(1e3, 1.5, 1e-3)
    assert contact.lsd_time(1e3, 0.9, 1e-3) == contact.contact_time(1e3, 0.9, 1e-3)  # the same formula
    assert contact.lsd_damping(1e3, 0.9, 1e-3) == contact.damping_coefficient(1e3, 0.9, 1e-3)
    spec = sc.specs(sc.SimpleShearScene)["e"]
    assert (spec.low, spec.high, spec.low_open, spec.high_open) == (0.0, 1.0, True, False)  # check_restitution's


def test_the_dem_build_fixture_compiles_nothing_and_keeps_the_systems(dem_build) -> None:
    """tests/conftest.py's dem_build: dem.scenes.build with a stand-in System (no numba kernel), the systems
    it made listed, the derived values the real build's."""
    import dem.system

    p = ds.SimpleShear(particles=50)
    b = dem_build(p)
    assert dem_build.systems == [b.system] and not isinstance(b.system, dem.system.System)
    assert (b.system.e, b.system.kn, b.system.dt) == (p.e, b.info["kn"], b.info["dt"])
    assert b.t_dem == pytest.approx(p.to_scene().t_dem, rel=1e-12)


@pytest.mark.parametrize("backend, model", [("dem", "dem"), ("openfoam", "mkt")])
def test_one_check_of_e_from_a_sweep_file_to_the_run_input(e_checks, dem_build, tmp_path, backend, model) -> None:
    """A sweep file's e: the backend builds each case once at load (the scene's construction, the one check);
    the run takes the built input (the DEM's system, granularFoam's dictionary) without a second check."""
    from pydriver.foam import case_writer
    from pydriver.study.sweeps import load_sweep

    path = tmp_path / "s.toml"
    path.write_text(
        f'scene = "simple-shear"\nmodel = "{model}"\nbackend = "{backend}"\n[parameters]\n'
        "e = [0.8, 0.7]\nparticles = 50\n"
        if backend == "dem"
        else f'scene = "simple-shear"\nmodel = "{model}"\nbackend = "{backend}"\n[parameters]\ne = [0.8, 0.7]\n'
    )
    sweep = load_sweep(path)
    assert e_checks == [SCENE_CHECK, SCENE_CHECK]  # one per case
    for case_id, built in sweep.built.items():
        if backend == "dem":
            dem_build(built.run_input)
        else:
            case_writer.write_case(dict(built.run_input), tmp_path / case_id)
    assert e_checks == [SCENE_CHECK, SCENE_CHECK]
