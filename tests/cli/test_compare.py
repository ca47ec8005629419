"""`pydriver compare` and `pydriver scene show` (pydriver/study/compare_engines.py).

Each engine's column is checked against that engine run directly on the same inputs, typed here (the theory's
functions, dem.run of the DEM's own dataclass, `pydriver run`); the verdict against synthetic numbers on both
sides of the 2-sigma rule; the command end to end at its defaults; and that `pydriver run`'s and `pydriver
dem`'s defaults are one physical state.
"""

from __future__ import annotations

import json
import math
import re
import shutil
import subprocess
import sys
from pathlib import Path
from unittest import mock

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pydriver.study import compare_engines as ce
from pydriver.theory import scene as sc
from pydriver.theory.validation import ParameterError

REPO = Path(__file__).resolve().parents[2]


def pydriver(*args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "pydriver", *args], capture_output=True, text=True, cwd=REPO, timeout=timeout
    )


def _solver_built() -> bool:
    from pydriver.foam import env as foam_env

    return foam_env.missing_build() is None


needs_foam = pytest.mark.skipif(not _solver_built(), reason="granularFoam not built: run `python3 -m pydriver setup`")


# ------------------------------------------------------------------ scene show
def test_scene_show_text_and_json() -> None:
    run = pydriver("scene", "show", "simple-shear", "--set", "phi=0.45", "kn=200")
    assert run.returncode == 0, run.stderr
    lines = run.stdout.splitlines()
    phi = next(line for line in lines if line.startswith("phi "))
    assert "0.45" in phi and phi.rstrip().endswith("*")  # changed from the default
    s = sc.SimpleShearScene(phi=0.45, kn=200.0)
    t_dem = next(line for line in lines if line.startswith("t_dem "))
    assert f"{s.t_dem:.6g}" in t_dem and " s " in t_dem
    assert f"identity {s.identity()}" in lines[0]
    run = pydriver("scene", "show", "plane-shear", "--set", "phi_mean=0.4", "--json")
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    want = sc.PlaneShearScene(phi_mean=0.4)
    assert out["identity"] == want.identity()
    assert out["derived"]["n_particles"]["value"] == want.n_particles
    assert out["derived"]["t_dem"]["unit"] == "s"
    assert out["fields"]["phi_mean"]["value"] == 0.4 and out["fields"]["particles"]["value"] is None


@pytest.mark.parametrize(
    "args, key",
    [
        (("simple-shear", "--set", "e=1.5"), "e"),
        (("simple-shear", "--set", "nope=1"), "nope"),
        (("simple-shear", "--set", "phi=abc"), "phi"),
        (("simple-shear", "--set", "kstar=1e5", "kn=100"), "kn"),
        (("cooling", "--set", "kstar=1e5"), "kstar"),
        (("planeshear",), "scene"),
        (("simple-shear", "--set", "phi"), "--set"),
    ],
)
def test_scene_show_bad_input_is_one_line_exit_2(args, key) -> None:
    run = pydriver("scene", "show", *args)
    assert run.returncode == 2, (run.stdout, run.stderr)
    assert run.stdout == "" and len(run.stderr.strip().splitlines()) == 1, run.stderr
    assert f"{key} = " in run.stderr


# ------------------------------------------------------------------ the keys
def test_sets_go_to_the_one_class_that_declares_them() -> None:
    scene, numerics = ce.split_sets(
        "simple-shear",
        ["phi=0.4", "g0_form=carnahan-starling", "cells=8", "strain=5", "dem.processes=3", "foam.steps=10"],
    )
    assert scene == sc.SimpleShearScene(phi=0.4)
    assert numerics.model == sc.ContinuumModel(g0_form="carnahan-starling")
    assert numerics.foam == sc.FoamNumerics(cells=8, steps=10)
    assert numerics.dem == sc.DemNumerics(strain=5.0, processes=3)
    plane = ce.split_sets("plane-shear", [])[1]
    assert plane.dem == sc.DemNumerics.for_scene("plane-shear")  # the DEM's 60 s of plane shear


@pytest.mark.parametrize(
    "sets, key, words",
    [
        (["processes=2"], "processes", "foam.processes, dem.processes"),
        (["steps=2"], "steps", "foam.steps, dem.steps"),
        (["model=kt"], "model", "--model-set"),
        (["dem.cells=3"], "cells", "a known key of the DEM's numerics"),
        (["x.phi=3"], "x.phi", "PREFIX"),
        (["nope=1"], "nope", "a key of scene simple-shear"),
        (["strain=-1"], "strain", "out of range"),
    ],
)
def test_bad_sets_refused_by_name(sets, key, words) -> None:
    with pytest.raises(ValueError) as exc:
        ce.split_sets("simple-shear", sets)
    assert str(exc.value).startswith(f"{key} = ") and words in str(exc.value)


@pytest.mark.parametrize(
    "args, key",
    [
        (("simple-shear", "--engines", "theory,fluent"), "engines"),
        (("simple-shear", "--engines", "theory", "--model-set", "kt,dem"), "model-set"),
        (("simple-shear", "--engines", "theory", "--set", "processes=2"), "processes"),
        (("cooling", "--engines", "theory,lammps"), "engines"),
        (("simple-shear", "--engines", "theory,openfoam", "--set", "mu=0.3"), "mu"),  # granularFoam is frictionless
        (("simple-shear", "--engines", "theory", "--model-set", "ekt", "--set", "ekt_form=f3-f2"), "ekt_form"),
    ],
)
def test_compare_bad_input_is_one_line_exit_2(args, key) -> None:
    run = pydriver("compare", *args)
    assert run.returncode == 2, (run.stdout, run.stderr)
    assert run.stdout == "" and len(run.stderr.strip().splitlines()) == 1, run.stderr
    assert f"{key} = " in run.stderr


# ------------------------------------------------------------------ each column against its engine run directly
@pytest.mark.plumbing
def test_theory_column_is_simple_shear() -> None:
    from pydriver.theory.homogeneous import simple_shear

    scene = sc.SimpleShearScene(phi=0.45, e=0.85, kstar=5e4)
    numerics = ce.Numerics(model=sc.ContinuumModel(g0_form="carnahan-starling"))
    c = ce.compare(scene, engines=("theory",), numerics=numerics)
    for model in ("kt", "mkt", "ekt"):
        want = simple_shear(0.45, 0.85, model, kstar=5e4 if model == "mkt" else None, g0_form="carnahan-starling")
        col = c.column("theory", model)
        assert want.steady and col.steady
        for key in ("T_star", "p_star", "mu"):
            assert col.values[key] == pytest.approx(getattr(want, key), rel=1e-12), (model, key)
        assert col.wall_s >= 0.0 and col.errors == {}
    assert c.deviations == () and c.verdicts == ()  # nothing to judge without a particle run


def test_theory_column_without_steady_state_says_why() -> None:
    c = ce.compare(sc.SimpleShearScene(phi=0.6, kstar=1e5), engines=("theory",), models=("mkt",))
    col = c.column("theory", "mkt")
    assert col.steady is False and col.values["T_star"] is None and "runaway" in col.note
    assert not c.failed


@pytest.mark.plumbing
def test_theory_column_is_the_plane_shear_bvp() -> None:
    from pydriver.theory import plane_shear_bvp as bvp
    from pydriver.theory.closures import Granular

    scene = sc.PlaneShearScene(phi_mean=0.4, U=0.3)
    c = ce.compare(scene, engines=("theory",), models=("mkt",))
    mat = Granular(d=0.008, rho=2700.0, e=0.9)
    kn = 2e5 * 2700.0 * 0.008**3 * (0.3 / 0.2) ** 2
    t_c = math.sqrt((math.pi**2 + math.log(0.9) ** 2) * mat.mass / 2.0 / kn)
    sol = bvp.solve(bvp.PlaneShearCase(mat=mat, model="mkt", t_c=t_c, H=0.2, U=0.3, phi_mean=0.4))
    assert sol.converged
    v = c.column("theory", "mkt").values
    assert v["phi_core"] == pytest.approx(sol.phi_core, rel=1e-9)
    assert v["T_core"] == pytest.approx(sol.T_core, rel=1e-9)
    assert v["slip"] == pytest.approx(sol.slip_velocity, rel=1e-9)
    assert v["T_star"] == pytest.approx(sol.T_core / (0.3 / 0.2 * 0.008) ** 2, rel=1e-9)
    assert v["mu"] == pytest.approx(sol.S / sol.P, rel=1e-9)


@pytest.mark.plumbing
def test_theory_column_is_the_cooling_ode() -> None:
    from pydriver.theory import closures, homogeneous

    scene = sc.CoolingScene(phi=0.1, T0=2e-4)
    c = ce.compare(
        scene, engines=("theory",), models=("kt", "mkt"), numerics=ce.Numerics(dem=sc.DemNumerics(time_tE=5.0))
    )
    mat = closures.Granular(d=0.008, rho=2700.0, e=0.9)
    t_e0 = 1.0 / float(closures.collision_rate(0.1, 2e-4, 0.008))
    kt = homogeneous.cooling(0.1, mat, 2e-4, 5.0 * t_e0, "kt")
    mkt = homogeneous.cooling(0.1, mat, 2e-4, 5.0 * t_e0, "mkt", t_c=0.01 * t_e0)
    assert c.column("theory", "kt").values["T_ratio"] == pytest.approx(kt.T[-1] / 2e-4, rel=1e-9)
    assert c.column("theory", "mkt").values["T_ratio"] == pytest.approx(mkt.T[-1] / 2e-4, rel=1e-9)
    # and KT is Haff's law (docs/model.md section 5.2)
    assert c.column("theory", "kt").values["T_ratio"] == pytest.approx(
        float(homogeneous.haff_ratio(5.0, 0.9)), rel=1e-6
    )


def test_dem_column_is_dem_run_of_the_same_scene() -> None:
    """The DEM column against dem.run of the DEM's own dataclass with the same physics typed here (N = 300,
    strain 4, one thread): the same seed and thread count give the same trajectory, so equal to the bit."""
    import dem
    from dem.scenes import SimpleShear

    scene = sc.SimpleShearScene(phi=0.3, e=0.8, particles=300, kstar=5e4)
    numerics = ce.Numerics(dem=sc.DemNumerics(strain=4.0, threads=1, seed=7, samples=40))
    c = ce.compare(scene, engines=("theory", "dem"), models=("kt", "mkt"), numerics=numerics)
    col = c.column("dem")
    assert not col.failed, col.note
    p = SimpleShear(
        phi=0.3,
        e=0.8,
        d=0.008,
        rho=2700.0,
        gammadot=1.0,
        particles=300,
        kstar=5e4,
        T0=6.4e-5 / (1.0 * 0.008) ** 2,
        strain=4.0,
        threads=1,
        seed=7,
        samples=40,
    )
    res = dem.run(p)
    assert col.values["T_star"] == res.T_star and col.errors["T_star"] == res.T_star_err
    assert col.values["p_star"] == res.p_star and col.errors["p_star"] == res.p_star_err
    assert col.values["mu"] == pytest.approx(res.tau_star / res.p_star, rel=1e-15)
    assert col.steady == res.steady and col.wall_s > 0.0
    # the deviations are the theory's against this run, judged against its error
    dev = next(d for d in c.deviations if d.model == "kt" and d.quantity == "T_star")
    assert dev.reference_value == res.T_star and dev.value == c.column("theory", "kt").values["T_star"]
    assert dev.sigma == (res.T_star_err if res.steady else dev.sigma)


@pytest.mark.parametrize(
    "kt, mkt, sigma, want",
    [  # the DEM at 1.0; numbers exact in binary
        (1.5, 1.125, 0.0625, "mkt"),  # errors 0.5 and 0.125 differ by 0.375 > 2 sigma
        (1.125, 1.5, 0.0625, "kt"),  # the other way round
        (0.5, 0.875, 0.0625, "mkt"),  # below the DEM: errors, not signed differences
        (1.375, 1.125, 0.125, "indistinguishable"),  # a difference of exactly 2 sigma is not enough
        (1.375, 1.125, 0.124, "mkt"),  # just above 2 sigma
        (1.5, 1.125, 0.25, "indistinguishable"),  # the same errors with a wider DEM error bar
        (0.6875, 1.125, 0.0625, "indistinguishable"),  # straddling: errors 0.1875 apart, the midpoint 1.5 sigma off
        (1.5, None, 0.0625, "kt"),  # MKT without a steady state: against MKT (readings.closer)
        (None, None, 0.0625, "undecided"),  # neither has one
        (1.5, 1.125, None, "undecided"),  # no DEM error bar
    ],
)
def test_verdict_flips_at_two_sigma(kt, mkt, sigma, want) -> None:
    dem = ce.Column("dem", None, {"T_star": 1.0}, {"T_star": sigma}, True, 1.0)
    cols = [
        ce.Column("theory", "kt", {"T_star": kt}, {}, True, 0.0),
        ce.Column("theory", "mkt", {"T_star": mkt}, {}, mkt is not None, 0.0),
        dem,
    ]
    (v,) = ce.verdicts(ce.deviations_of(cols, ["T_star"]))
    assert (v.a, v.b) == ("kt", "mkt")
    assert v.ranking == {"kt": "a", "mkt": "b"}.get(want, want)
    words = {
        "mkt": "MKT closer than KT",
        "kt": "KT closer than MKT",
        "indistinguishable": "not told apart",
        "undecided": "undecided",
    }[want]
    assert v.sentence.endswith(words) or words in v.sentence


def test_verdict_of_a_dem_run_not_shown_steady_uses_its_drift() -> None:
    """readings.judged_error: the larger of the block error and the drift; no drift measured: undecided."""
    cols = [
        ce.Column("theory", "kt", {"T_star": 1.5}, {}, True, 0.0),
        ce.Column("theory", "mkt", {"T_star": 1.125}, {}, True, 0.0),
    ]
    drifting = ce.Column("dem", None, {"T_star": 1.0}, {"T_star": 0.01}, False, 1.0, drift={"T_star": 0.25})
    (v,) = ce.verdicts(ce.deviations_of(cols + [drifting], ["T_star"]))
    assert v.sigma == 0.25 and v.ranking == "indistinguishable"
    small = ce.Column("dem", None, {"T_star": 1.0}, {"T_star": 0.01}, False, 1.0, drift={"T_star": 0.0625})
    (v,) = ce.verdicts(ce.deviations_of(cols + [small], ["T_star"]))
    assert v.sigma == 0.0625 and v.ranking == "b"
    unknown = ce.Column("dem", None, {"T_star": 1.0}, {"T_star": 0.01}, False, 1.0)
    (v,) = ce.verdicts(ce.deviations_of(cols + [unknown], ["T_star"]))
    assert v.ranking == "undecided"


def test_verdict_is_the_reports_rule() -> None:
    """One rule: compare_engines takes readings.closer, the function the report's verdicts use."""
    from pydriver.report import readings

    assert ce.closer is readings.closer and ce.judged_error is readings.judged_error


@pytest.mark.openfoam
@needs_foam
def test_openfoam_column_is_pydriver_run(tmp_path: Path) -> None:
    scene = sc.SimpleShearScene(phi=0.45, e=0.85, kstar=5e4)
    c = ce.compare(scene, engines=("openfoam",), models=("kt", "mkt"), out=tmp_path / "cmp")
    for model in ("kt", "mkt"):
        run = pydriver(
            "run",
            "simple-shear",
            "--model",
            model,
            "--set",
            "phi=0.45",
            "e=0.85",
            "kstar=5e4",
            "T0=6.4e-5",
            "--case",
            str(tmp_path / f"run-{model}"),
            "--json",
        )
        assert run.returncode == 0, run.stderr
        want = json.loads(run.stdout)
        col = c.column("openfoam", model)
        assert col.steady is True and not col.failed
        for key in ("T_star", "p_star", "mu"):
            assert col.values[key] == pytest.approx(want[key], rel=1e-12), (model, key)
    assert (tmp_path / "cmp" / "openfoam-mkt" / "log.granularFoam").is_file()


@pytest.mark.openfoam
@needs_foam
def test_compare_command_small_json(tmp_path: Path) -> None:
    """The command at small sizes (N = 500, strain 5): one JSON object, every engine's column, verdicts for
    each engine's every pair of models in every quantity."""
    run = pydriver(
        "compare",
        "simple-shear",
        "--engines",
        "theory,openfoam,dem",
        "--set",
        "particles=500",
        "strain=5",
        "samples=50",
        "--out",
        str(tmp_path / "c"),
        "--json",
    )
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    labels = [(col["engine"], col["model"]) for col in out["columns"]]
    assert labels == [("theory", m) for m in ("kt", "mkt", "ekt")] + [("openfoam", m) for m in ("kt", "mkt", "ekt")] + [
        ("dem", None)
    ]
    assert set(out["wall_s"]) == {"theory", "openfoam", "dem"} and out["wall_s"]["dem"] > 0
    assert len(out["verdicts"]) == 2 * 3 * 3  # 2 engines x 3 pairs x 3 quantities
    assert {v["ranking"] for v in out["verdicts"]} <= {"a", "b", "indistinguishable", "undecided"}
    theory = {c["model"]: c["values"] for c in out["columns"] if c["engine"] == "theory"}
    foam = {c["model"]: c["values"] for c in out["columns"] if c["engine"] == "openfoam"}
    for m in ("kt", "mkt", "ekt"):  # the one-cell solver is the homogeneous theory
        assert foam[m]["T_star"] == pytest.approx(theory[m]["T_star"], rel=1e-6)
    assert out["dem_numerics"]["strain"] == 5.0 and out["fields"]["particles"] == 500
    assert (tmp_path / "c" / "dem").is_dir()


@pytest.mark.slow
@pytest.mark.openfoam
@needs_foam
def test_compare_command_at_its_defaults() -> None:
    """`pydriver compare simple-shear --engines theory,openfoam,dem` as typed: the scene's defaults (N = 2000,
    strain 100: about 2 min of DEM on one thread of the shared 2-core machine)."""
    run = pydriver("compare", "simple-shear", "--engines", "theory,openfoam,dem", timeout=1200)
    assert run.returncode == 0, run.stderr
    text = run.stdout
    assert "theory KT" in text and "openfoam MKT" in text and "dem" in text
    assert "verdict (a model is called closer only where" in text
    assert "wall time: theory" in text and ", dem " in text
    assert (
        sum(line.startswith("T_star vs dem") or line.startswith("  T_star vs dem") for line in text.splitlines()) >= 2
    )


# ------------------------------------------------------------------ the two commands' defaults
@pytest.mark.parametrize("name", list(sc.SCENES))
def test_run_and_dem_defaults_are_one_physical_state(name: str, dem_build) -> None:
    """The scene each command builds from its defaults, in SI units: material, stiffness as t_DEM and k_n,
    geometry, driving; cooling's T0 too. The steady scenes' T0 is left out: it is where each engine starts
    (granularFoam 0.01 (gammadot d)^2, the DEM (gammadot d)^2), and the steady state does not depend on it."""
    import dem.cli
    from pydriver.foam import scenes as foam_scenes

    foam = foam_scenes.resolve(name, "mkt", {})
    p, _ = dem.cli.parse([name])
    b = dem_build(p)
    assert (foam["e"], foam["d"], foam["rho"]) == (p.e, p.d, p.rho)
    assert foam["t_c"] == pytest.approx(b.t_dem, rel=1e-12)  # t_c = t_DEM of a pair of equal spheres
    if name == "simple-shear":
        assert (foam["phi"], foam["gammadot"]) == (p.phi, b.gammadot)
    elif name == "plane-shear":
        assert (foam["U"], foam["H"], foam["L"], foam["W"]) == (p.U, p.H, p.L, p.W)
        assert foam["phi_mean"] == pytest.approx(b.info["phi_box"], rel=1e-12)
    else:
        assert foam["phi"] == p.phi and foam["T0"] == p.T0
        assert foam["t_E0"] == pytest.approx(b.info["t_E0"], rel=1e-12)


@pytest.mark.slow
@pytest.mark.openfoam
@needs_foam
def test_plane_shear_on_every_engine_small(tmp_path: Path) -> None:
    """A small box (770 particles, 170 of them on random walls, 1 s of shear) on theory, openfoam and dem: every
    quantity of the scene in every column where the engine gives it, the DEM's core from its own profile."""
    import dem
    from dem.scenes import from_scene
    from pydriver.study.comparison import Profile, dem_wall_slip

    scene = sc.PlaneShearScene(particles=770, wall_count=170, H=0.1, L=0.1, W=0.05, wall_lattice="random")
    _, numerics = ce.split_sets("plane-shear", ["time=1", "elastic_time=0.2", "samples=40", "cells=10"])
    c = ce.compare(scene, engines=("theory", "openfoam", "dem"), models=("kt",), numerics=numerics, out=tmp_path / "c")
    assert not c.failed, [col.note for col in c.columns]
    theory, foam, particles = c.column("theory", "kt"), c.column("openfoam", "kt"), c.column("dem")
    assert all(theory.values[q] is not None for q, _ in ce.QUANTITIES["plane-shear"])
    assert all(foam.values[q] is not None for q in ("T_star", "phi_core", "T_core", "slip"))
    res = dem.run(from_scene(scene, numerics.dem))  # the same run again: bit for bit
    prof = Profile(res.profiles["y"], res.profiles["ux"], res.profiles["T"], res.profiles["phi"])
    core = prof.core(0.1)
    assert particles.values["T_core"] == core["T_core"] and particles.values["phi_core"] == core["phi_core"]
    assert particles.values["slip"] == dem_wall_slip(prof, 0.2, 0.1)
    assert particles.errors["T_core"] == pytest.approx(math.sqrt(2.0) * res.T_star_err * (2.0 * 0.008) ** 2)
    assert {v.quantity for v in c.verdicts} == set()  # one model: no pair to rank
    assert {d.quantity for d in c.deviations} == {q for q, _ in ce.QUANTITIES["plane-shear"]}
    # granularFoam's p*: its field p at mid-gap, the BVP's uniform P; no mu (no shear-stress field)
    scale = 2700.0 * (2.0 * 0.008) ** 2
    assert foam.values["p_star"] == ce.core_pressure(tmp_path / "c" / "openfoam-kt", 0.1) / scale
    assert foam.values["p_star"] == pytest.approx(theory.values["p_star"], rel=0.05)
    assert foam.values["mu"] is None and particles.errors["slip"] is None
    assert any(n.startswith("openfoam: mu not given") for n in c.notes)
    assert any(n.startswith("dem: the wall slip has no error bar") for n in c.notes)
    assert all(n in ce.comparison_table(c) for n in c.notes) and c.to_dict()["notes"] == list(c.notes)


@pytest.mark.openfoam
@needs_foam
def test_cooling_on_theory_openfoam_and_dem(tmp_path: Path) -> None:
    """Cooling to 5 t_E0 (300 particles): the DEM column is dem.run of the DEM's dataclass for the scene (the
    same trajectory), granularFoam's time-accurate T/T0 is the cooling ODE's to 1e-3, and all end at one time."""
    import dem
    from dem.scenes import from_scene

    scene, numerics = ce.split_sets("cooling", ["particles=300", "time_tE=5", "samples=40"])
    c = ce.compare(
        scene, engines=("theory", "openfoam", "dem"), models=("kt", "mkt"), numerics=numerics, out=tmp_path / "c"
    )
    assert not c.failed, [col.note for col in c.columns]
    res = dem.run(from_scene(scene, numerics.dem))
    assert c.column("dem").values["T_ratio"] == res.T_star and c.column("dem").errors["T_ratio"] == res.T_star_err
    t_end = 5.0 * scene.t_E0
    assert float(res.series["t"][-1]) == pytest.approx(t_end, rel=1e-3)
    for model in ("kt", "mkt"):
        foam, theory = c.column("openfoam", model), c.column("theory", model)
        assert foam.raw["t_end"] == pytest.approx(t_end, rel=1e-9)
        assert foam.values["T_ratio"] == pytest.approx(theory.values["T_ratio"], rel=1e-3), model
    assert len(c.verdicts) == 2  # one pair on each continuum engine


KEYS = sorted(
    {k for cls in (sc.SimpleShearScene, sc.ContinuumModel, sc.FoamNumerics, sc.DemNumerics) for k in sc.specs(cls)}
    | {"nope", "foam.cells", "dem.steps", "scene.phi", "model.k_form", "x.y"}
)


@settings(max_examples=200, deadline=None, derandomize=True, database=None)
@given(st.lists(st.tuples(st.sampled_from(KEYS), st.text(max_size=12)), max_size=4))
def test_fuzz_sets_build_or_are_refused_by_name(items) -> None:
    """Any keys with any text: a scene and its numerics, or one ValueError line naming a key given."""
    texts = [f"{k}={v}" for k, v in items]
    try:
        ce.split_sets("simple-shear", texts)
    except ValueError as exc:
        line = str(exc)
        assert "\n" not in line
        named = line.split(" = ", 1)[0].split(", ")
        assert (
            any(n in {k for k, _ in items} | {k.rpartition(".")[2] for k, _ in items} | {"--set"} for n in named)
            or "derived" in line
        ), line


@pytest.mark.skipif(shutil.which("lmp") is None, reason="Debian's lammps is not installed (apt-get install lammps)")
def test_lammps_column_is_lammps_run_of_the_same_scene() -> None:
    """The lammps column against dem.lammps.run of the DEM's dataclass for the scene (one rank: the same run)."""
    from dem import lammps
    from dem.scenes import from_scene

    scene, numerics = ce.split_sets("simple-shear", ["particles=300", "phi=0.3", "strain=2", "samples=40"])
    c = ce.compare(scene, engines=("theory", "lammps"), models=("kt", "mkt"), numerics=numerics)
    col = c.column("lammps")
    assert not col.failed, col.note
    res = lammps.run(from_scene(scene, numerics.dem), processes=1)
    for key in ("T_star", "p_star"):
        assert col.values[key] == pytest.approx(getattr(res, key), rel=1e-12)
        assert col.errors[key] == pytest.approx(getattr(res, f"{key}_err"), rel=1e-9)
    assert {d.reference for d in c.deviations} == {"lammps"}


def test_one_check_of_e_on_compares_walk(e_checks, dem_build) -> None:
    """`pydriver compare --set e=0.8`: split_sets types it (Spec.parse), the scene's construction checks it;
    prepare, granularFoam's case parameters and the DEM's dataclass and build take it unchecked."""
    scene, numerics = ce.split_sets("simple-shear", ["e=0.8", "particles=50"])
    ce.prepare(scene, ("theory", "openfoam", "dem"), ("kt", "mkt"), numerics)
    p = ce.dem_parameters(scene, numerics)
    dem_build(p)
    assert ce.foam_parameters(scene, "mkt", numerics)["e"] == 0.8 and p.e == 0.8
    assert dem_build.systems[0].e == 0.8
    assert e_checks == ["theory/scene.py:check"]


@pytest.mark.parametrize(
    "name, sets, engines, refused",
    [
        (
            "plane-shear",
            ["cells=80"],
            ("theory", "dem"),
            "cells = 80 is out of range: allowed a setting of an engine compared (theory, dem): it is openfoam's",
        ),
        ("plane-shear", ["strain=5"], ("theory", "openfoam", "dem"), "no engine takes it in scene plane-shear"),
        ("simple-shear", ["cells=80"], ("theory", "openfoam"), "no engine takes it in scene simple-shear"),
        (
            "simple-shear",
            ["dem.processes=2"],
            ("theory", "dem"),
            "dem.processes = 2 is out of range: allowed a setting of an engine compared (theory, dem): it is lammps's",
        ),
        ("plane-shear", ["specularity=0.2"], ("dem",), "it is theory and openfoam's"),
        ("simple-shear", ["samples=40"], ("theory", "openfoam"), "it is dem and lammps's"),
        ("cooling", ["time_tE=3"], ("theory",), None),  # the cooling's end time: every engine's
        ("simple-shear", ["g0_form=carnahan-starling", "strain=4"], ("theory", "dem"), None),
        ("plane-shear", ["cells=20", "specularity=0.2", "slices=10"], ("openfoam", "dem"), None),
    ],
)
def test_a_setting_no_engine_compared_takes_is_refused_by_name(name, sets, engines, refused) -> None:
    """A numerics key that the chosen engines do not use is not silently ignored: one line naming the key and
    the engines that take it, before anything runs (compare calls check_numerics first)."""
    scene, numerics = ce.split_sets(name, sets)
    if refused is None:
        ce.check_numerics(scene, engines, numerics)
        return
    with pytest.raises(ParameterError, match=re.escape(refused)):
        ce.check_numerics(scene, engines, numerics)
    with (
        mock.patch.object(ce, "run_theory", side_effect=AssertionError("ran")),
        mock.patch.object(ce, "run_particles", side_effect=AssertionError("ran")),
        mock.patch.object(ce, "run_openfoam", side_effect=AssertionError("ran")),
    ):
        with pytest.raises(ParameterError, match=re.escape(refused)):
            ce.compare(scene, engines, ("kt",), numerics)


def test_a_setting_no_engine_compared_takes_is_one_line_exit_2() -> None:
    run = pydriver("compare", "plane-shear", "--engines", "theory,dem", "--set", "cells=80", timeout=120)
    lines = run.stderr.strip().splitlines()
    assert run.returncode == 2 and len(lines) == 1 and "Traceback" not in run.stderr, run.stderr
    assert "cells = 80" in lines[0] and "openfoam" in lines[0]
