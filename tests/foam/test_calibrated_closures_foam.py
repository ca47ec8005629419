"""The calibrated MKT variants in granularFoam against pydriver.theory.calibrated.

- The closures (K, d ln K/dT, Gamma, dGamma/dT) of KForm calibratedTDEM and of model MKTcalibratedShearTime
  equal the Python formulas to 1e-12 relative through the granularClosures utility, as tests/foam/test_closures.py
  checks the other closures.
- Homogeneous simple shear: granularFoam's steady T* equals the Lambert-W root of calibrated.t_star to 1e-10
  at training and held-out k*, with the fitted constants the case writer takes from calibrated.FITTED.
- Plane shear: both converge; the shear-time variant takes the local shear rate sqrt(2 D:D), not U/H.
- The model names: accepted where kt/mkt/ekt are, and a bad name's one-line error lists them.
"""

from __future__ import annotations

import math
import re
import subprocess
import warnings

import numpy as np
import pytest

from pydriver.foam import case_writer, scenes
from pydriver.foam import command as run_cli
from pydriver.foam import env as foam_env
from pydriver.theory import calibrated
from pydriver.theory import closures as cl
from pydriver.theory.validation import NearPackingWarning, ParameterError

pytestmark = pytest.mark.openfoam

RTOL = 1e-12


def _utility_case(tmp_path, extra: str, model: str):
    (tmp_path / "constant").mkdir(parents=True)
    (tmp_path / "system").mkdir()
    (tmp_path / "system" / "controlDict").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary; object controlDict; }\n"
        "application granularClosures; startFrom startTime; startTime 0; stopAt endTime; endTime 1;\n"
        "deltaT 1; writeControl timeStep; writeInterval 1;\n"
    )
    (tmp_path / "constant" / "granularProperties").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary; object granularProperties; }\n"
        f"model {model};\nd [0 1 0 0 0 0 0] 0.008;\nrho [1 -3 0 0 0 0 0] 2700.0;\ne 0.9;\n{extra}"
    )
    return tmp_path


def _run_utility(case, points):
    pts = case / "points"
    pts.write_text("".join(f"{float(p)!r} {float(e)!r} {float(T)!r} 0.0\n" for p, e, T in points))
    out = subprocess.run(
        [foam_env.program("granularClosures"), "-case", str(case), "-points", str(pts)],
        env=foam_env.run_environment(),
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    lines = out.splitlines()
    lines = lines[next(i for i, ln in enumerate(lines) if ln.startswith("phi e T ")) :]
    header = lines[0].split()
    rows = np.array([[float(v) for v in ln.split()] for ln in lines[1:]])
    return {name: rows[:, i] for i, name in enumerate(header)}


def _points(seed, n=40):
    rng = np.random.default_rng(seed)
    phi = np.concatenate([rng.uniform(0.01, 0.62, n), [0.3, 0.49, 0.5, 0.57, 0.6]])
    e = np.concatenate([rng.uniform(0.5, 0.99, n), [0.7, 0.9, 0.95, 0.99, 0.8]])
    T = np.concatenate([10 ** rng.uniform(-8, 0, n), [1e-4, 1e-3, 0.1, 1e-6, 1e-5]])
    return list(zip(phi, e, T, strict=True))


def _close(name, got, want):
    assert abs(got - want) <= RTOL * max(abs(got), abs(want)) + 1e-300, f"{name}: C++ {got!r} vs Python {want!r}"


def test_calibrated_tdem_closures_match_python(tmp_path):
    """KForm calibratedTDEM: K = exp(-2 c1 tau_c), tau_c = t_DEM times the collision frequency."""
    tc, (c1,) = 3.3e-4, calibrated.FITTED["tdem"]
    entries = calibrated.foam_entries("tdem", (c1,))
    case = _utility_case(
        tmp_path, f"KForm calibratedTDEM;\ntcFactor {entries['tcFactor']!r};\ntc [0 0 1 0 0 0 0] {tc!r};\n", "MKT"
    )
    pts = _points(3)
    out = _run_utility(case, pts)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NearPackingWarning)
        for i, (phi, e, T) in enumerate(pts):
            mat = cl.Granular(d=0.008, rho=2700.0, e=e)
            rate = float(cl.collision_rate(phi, T, 0.008))
            _close("K", out["K"][i], float(cl.contact_correction(phi, T, 0.008, c1 * tc)))
            _close("dlnKdT", out["dlnKdT"][i], -2.0 * c1 * tc * rate / (2.0 * T))
            _close("Gamma", out["Gamma"][i], float(cl.dissipation(phi, T, mat, c1 * tc)))
            h = 1e-5 * T
            fd = (cl.dissipation(phi, T + h, mat, c1 * tc) - cl.dissipation(phi, T - h, mat, c1 * tc)) / (2 * h)
            assert out["dGammadT"][i] == pytest.approx(float(fd), rel=1e-7, abs=1e-300)


def test_calibrated_shear_time_closures_match_python(tmp_path):
    """model MKTcalibratedShearTime with a shearRate entry: Gamma = (1 + c2 (1 - e^2)) Gamma_KT exp(-2 tau_c),
    tau_c = (c1/gammadot) times the collision frequency; the utility sets e per point, so the factor too."""
    gammadot = 7.5
    c = calibrated.FITTED["shear"]
    entries = calibrated.foam_entries("shear", c)
    extra = "".join(f"{k} {v!r};\n" for k, v in entries.items()) + f"shearRate [0 0 -1 0 0 0 0] {gammadot!r};\n"
    case = _utility_case(tmp_path, extra, "MKTcalibratedShearTime")
    pts = _points(4)
    out = _run_utility(case, pts)
    tc = c[0] / gammadot
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NearPackingWarning)
        for i, (phi, e, T) in enumerate(pts):
            mat = cl.Granular(d=0.008, rho=2700.0, e=e)
            boost = calibrated.dissipation_factor("shear", e, c)
            rate = float(cl.collision_rate(phi, T, 0.008))
            _close("K", out["K"][i], boost * float(cl.contact_correction(phi, T, 0.008, tc)))
            _close("dlnKdT", out["dlnKdT"][i], -2.0 * tc * rate / (2.0 * T))
            _close("Gamma", out["Gamma"][i], boost * float(cl.dissipation(phi, T, mat, tc)))
            h = 1e-5 * T
            fd = boost * (cl.dissipation(phi, T + h, mat, tc) - cl.dissipation(phi, T - h, mat, tc)) / (2 * h)
            assert out["dGammadT"][i] == pytest.approx(float(fd), rel=1e-7, abs=1e-300)


def test_shear_time_needs_a_shear_rate(tmp_path):
    """Without a shearRate entry or a velocity field, the model says what it needs (one FatalError)."""
    entries = calibrated.foam_entries("shear", calibrated.FITTED["shear"])
    case = _utility_case(tmp_path, "".join(f"{k} {v!r};\n" for k, v in entries.items()), "MKTcalibratedShearTime")
    pts = case / "points"
    pts.write_text("0.3 0.9 1e-3 0\n")
    res = subprocess.run(
        [foam_env.program("granularClosures"), "-case", str(case), "-points", str(pts)],
        env=foam_env.run_environment(),
        capture_output=True,
        text=True,
    )
    assert res.returncode != 0
    assert "needs the local shear rate" in res.stdout + res.stderr


# ------------------------------------------------------------------ homogeneous simple shear: granularFoam = Lambert W
SHEAR_CASES = [
    ("mkt-cal-tdem", 0.5, 0.9, 1e5),
    ("mkt-cal-tdem", 0.57, 0.7, 2e4),
    ("mkt-cal-tdem", 0.55, 0.95, 1e6),
    ("mkt-cal-tdem", 0.4, 0.99, 1e7),
    ("mkt-cal-shear", 0.5, 0.9, 1e5),
    ("mkt-cal-shear", 0.57, 0.7, 2e4),
    ("mkt-cal-shear", 0.6, 0.99, 1e6),
    ("mkt-cal-shear", 0.4, 0.95, 1e7),
]


@pytest.mark.parametrize("model,phi,e,kstar", SHEAR_CASES)
def test_simple_shear_equals_lambert_w_root(tmp_path, model, phi, e, kstar):
    variant = calibrated.VARIANT_OF[model]
    p = scenes.resolve("simple-shear", model, {"phi": phi, "e": e, "kstar": kstar})
    assert tuple(p["calibrated"]) == calibrated.FITTED[variant]  # the case writer's constants: the fit's
    out = run_cli.run_parameters(p, tmp_path / "case", show_progress=False)
    want = calibrated.t_star(variant, phi, e, kstar, calibrated.FITTED[variant])
    assert want is not None and out["steady"]
    assert out["T_star"] == pytest.approx(want, rel=1e-10)
    # the reported K is the model's factor on Gamma_KT at the steady state
    t_kt = float(calibrated.balance(variant, phi, e, kstar, calibrated.FITTED[variant]).t_kt)
    assert out["K"] == pytest.approx(t_kt / out["T_star"], rel=1e-9)


def test_simple_shear_runaway_is_reported(tmp_path):
    """Where the Lambert-W balance has no root (the t_DEM variant at k* = 1e3), granularFoam stops on its
    thermal runaway and the driver says so."""
    phi, e, kstar = 0.57, 0.99, 1e3
    assert calibrated.t_star("tdem", phi, e, kstar, calibrated.FITTED["tdem"]) is None
    p = scenes.resolve("simple-shear", "mkt-cal-tdem", {"phi": phi, "e": e, "kstar": kstar})
    out = run_cli.run_parameters(p, tmp_path / "case", show_progress=False)
    assert out["steady"] is False and out["reason"].startswith("thermal runaway")


def test_case_dictionary_holds_the_fitted_constants():
    for model, variant in calibrated.VARIANT_OF.items():
        p = scenes.resolve("simple-shear", model, {"kstar": 2e4})
        text = case_writer.granular_properties(p)
        for key, value in calibrated.foam_entries(variant, calibrated.FITTED[variant]).items():
            m = re.search(rf"^{key}\s+(\S+);$", text, re.M)
            assert m is not None and float(m.group(1)) == value  # repr: the double itself
        word = re.search(r"^model\s+(\S+);$", text, re.M)
        assert word is not None and word.group(1) == {"tdem": "MKT", "shear": "MKTcalibratedShearTime"}[variant]


def test_model_names_accepted_and_listed(capsys):
    for model in calibrated.MODEL_NAMES.values():
        assert model in scenes.MODELS
        for scene in ("simple-shear", "plane-shear"):
            assert scenes.resolve(scene, model, {})["model"] == model
    with pytest.raises(ParameterError) as err:
        scenes.resolve("simple-shear", "mkt-cal", {})
    assert all(m in str(err.value) for m in calibrated.MODEL_NAMES.values())
    assert run_cli.main(["simple-shear", "--model", "mkt-cal"]) == 2
    line = capsys.readouterr().err.strip()
    assert "\n" not in line and all(m in line for m in calibrated.MODEL_NAMES.values())
    with pytest.raises(ParameterError, match="not cooling"):
        scenes.resolve("cooling", "mkt-cal-shear", {})
    with pytest.raises(ParameterError, match="exponential"):
        scenes.resolve("simple-shear", "mkt-cal-tdem", {"k_form": "luding"})


# ------------------------------------------------------------------ plane shear
def test_plane_shear_converges_and_uses_the_local_shear_rate(tmp_path):
    """Both variants reach a steady plane shear. The shear-time one takes t_c = c1/gammadot with the local
    gammadot = sqrt(2 D:D) of U: its core differs from MKT with the fixed cutoff c1/(U/H) (the wall speed over
    the gap, which slip and the profile's shape make unlike the core's rate)."""
    cores = {}
    for model in ("mkt-cal-tdem", "mkt-cal-shear"):
        p = scenes.resolve("plane-shear", model, {"cells": 20})
        out = run_cli.run_parameters(p, tmp_path / model, show_progress=False)
        assert out["steady"] and out["bounded_steps"] == 0
        cores[model] = out["T_core"]
        assert math.isfinite(out["T_core"]) and out["T_core"] > 0
    # c2 = 0 against MKT with t_c = c1/(U/H): only the cutoff's shear rate differs
    c1 = calibrated.FITTED["shear"][0]
    p = scenes.resolve("plane-shear", "mkt-cal-shear", {"cells": 20})
    p["calibrated"] = (c1, 0.0)
    local = run_cli.run_parameters(p, tmp_path / "local", show_progress=False)
    p = scenes.resolve("plane-shear", "mkt", {"cells": 20})
    p.pop("kn", None)
    p["tc"] = c1 / p["gammadot"]
    fixed = run_cli.run_parameters(p, tmp_path / "fixed", show_progress=False)
    assert local["steady"] and fixed["steady"]
    assert abs(local["T_core"] / fixed["T_core"] - 1.0) > 0.05  # measured 26 % at 20 cells
    log = (tmp_path / "mkt-cal-shear" / "log.granularFoam").read_text()
    assert "model MKTcalibratedShearTime" in log


def test_plane_scores_run_every_model_through_granularfoam(tmp_path):
    """pydriver.report.calibrated_closures.plane_scores on one box (the paper's e = 0.9 box at k* = 2e5 and a
    Psi, with a DEM core made up for the test): the five models through granularFoam, each core with its mesh
    error (320 against 160 cells), the calibrated variants at the constants given."""
    from pydriver.report import calibrated_closures as cc
    from pydriver.report.readings import Core

    row = {"e": 0.9, "phi_mean": 0.46, "kstar": 2e5}
    box = cc.PlaneBox(row, Core(T=8e-6, phi=0.58, T_err=1e-7, steady=True), 1e-7, 0.1)
    fits = [cc.Fit(v, calibrated.FITTED[v], 0.0, 1) for v in calibrated.VARIANTS]
    (s,) = cc.plane_scores([box], fits)
    assert set(s.models) == set(cc.FOAM_MODELS)
    for name, core in s.models.items():
        assert core is not None and core.T > 0 and core.T_err is not None and core.T_err < 0.1 * core.T, name
    # the same core as a direct run of the scene at the box's point and Psi
    sets = {"e": 0.9, "phi_mean": 0.46, "kstar": 2e5, "specularity": 0.1, "cells": cc.PLANE_CELLS}
    direct = run_cli.run_parameters(
        scenes.resolve("plane-shear", "mkt-cal-shear", sets), tmp_path / "direct", show_progress=False
    )
    core = s.models[cc.NAMES["shear"]]
    assert core is not None and direct["T_core"] == pytest.approx(core.T, rel=1e-12)
