"""granularFoam's formerly silent corners (issue 13), each against an independent answer or a refusal.

- Gravity: a bed at rest (e = e_wall = 1, walls at rest, so Theta stays uniform and nothing moves) settles to
  the hydrostatic profile d p(alpha, Theta)/dy = -rho alpha g that scipy integrates with pydriver's pressure;
  pseudoTransient with gravity is refused (its inertial mobility let the bed's weight drive a runaway).
- g0 beyond random close packing: a FatalError naming the value, as the Python closures refuse it.
- The MKT thermal runaway says what is known: from a start above the unstable upper root it names both roots
  (the stable one equal to pydriver.theory.homogeneous' steady state), else that no steady state exists.
- Limits that change an answer (alpha's wall-gradient clamp, the kappa_eff floor, the dropped negative EKT
  dissipation) are said per step and counted in the driver's result (limited_steps).
"""

from __future__ import annotations

import re
import subprocess

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from pydriver.foam import case_writer, scenes
from pydriver.foam import command as run_cli
from pydriver.foam import env as foam_env
from pydriver.foam import read as foam_read
from pydriver.theory import closures as cl
from pydriver.theory import homogeneous

pytestmark = pytest.mark.openfoam

G = 1e-4  # m/s^2: the bed (H = 0.2 m, Theta ~ 6.4e-5 m^2/s^2) stratifies by ~1 % in alpha


def _bed_at_rest(tmp_path, pseudo: bool, end_time: float = 20000.0):
    """Plane-shear geometry with both walls at rest, e = e_wall = 1 (no dissipation), gravity along -y."""
    p = scenes.resolve("plane-shear", "kt", {"cells": 20, "e": 1.0})
    case = case_writer.write_case(p, tmp_path / "bed")
    U = case / "0" / "U"
    t = re.sub(r"wallVelocity\s+\([^)]*\);", "wallVelocity    (0 0 0);", U.read_text())
    t = re.sub(
        r"internalField\s+nonuniform List<vector>.*?\)\s*;\s*\n", "internalField   uniform (0 0 0);\n", t, flags=re.S
    )
    U.write_text(re.sub(r"value\s+uniform \([^)]*\);", "value           uniform (0 0 0);", t))
    theta = case / "0" / "Theta"
    theta.write_text(re.sub(r"restitution\s+[^;]*;", "restitution     1;", theta.read_text()))
    assert "restitution     1;" in theta.read_text()
    props = case / "constant" / "granularProperties"
    props.write_text(props.read_text() + f"g           [0 1 -2 0 0 0 0] (0 {-G!r} 0);\n")
    fv = case / "system" / "fvSolution"
    fv.write_text(
        re.sub(r"pseudoTransient\s+\w+;", f"pseudoTransient  {'true' if pseudo else 'false'};", fv.read_text())
    )
    control = case / "system" / "controlDict"
    text = re.sub(r"^endTime .*$", f"endTime         {end_time!r};", control.read_text(), flags=re.M)
    control.write_text(re.sub(r"^writeInterval .*$", f"writeInterval   {end_time!r};", text, flags=re.M))
    env = foam_env.run_environment()
    subprocess.run([foam_env.program("blockMesh")], cwd=case, env=env, capture_output=True, check=True)
    proc = subprocess.run([foam_env.program("granularFoam")], cwd=case, env=env, capture_output=True, text=True)
    return p, case, proc


def _hydrostatic(p: dict, T: float, n: int) -> np.ndarray:
    """alpha at the n cell centres of d p(alpha, T)/dy = -rho alpha g with the mean alpha = phi_mean (scipy)."""
    H = p["H"]

    def dp_dphi(phi):  # of p = rho phi T (1 + 2 (1 + e) phi g0(phi)) at fixed T, e = 1
        return p["rho"] * T * (1.0 + 4.0 * (2.0 * phi * cl.g0(phi) + phi**2 * cl.dg0_dphi(phi)))

    def dalpha_dy(_y, a):
        return [-p["rho"] * a[0] * G / float(dp_dphi(float(a[0])))]

    def profile(a0):
        return solve_ivp(dalpha_dy, (0.0, H), [a0], rtol=1e-12, atol=1e-14, dense_output=True)

    def mean_error(a0):
        ys = np.linspace(0.0, H, 2001)
        a = profile(a0).sol(ys)[0]
        return float(np.sum((a[1:] + a[:-1]) / 2) / (len(ys) - 1)) - p["phi_mean"]

    a0 = brentq(mean_error, p["phi_mean"], p["phi_mean"] + 0.05, xtol=1e-15)
    y = (np.arange(n) + 0.5) * H / n
    return profile(a0).sol(y)[0]


def test_bed_at_rest_is_hydrostatic(tmp_path):
    p, case, proc = _bed_at_rest(tmp_path, pseudo=False)
    assert proc.returncode == 0, proc.stdout[-2000:]
    t = foam_read.latest_time(case)
    alpha = foam_read.read_internal_field(case, str(t), "alpha")
    Theta = foam_read.read_internal_field(case, str(t), "Theta")
    U = foam_read.read_internal_field(case, str(t), "U")
    assert np.max(np.abs(U)) < 1e-12  # at rest (measured 3e-17 m/s)
    assert np.ptp(Theta) < 1e-12 * Theta.mean()  # uniform: no dissipation, no heat flux (measured 1.6e-14)
    want = _hydrostatic(p, float(Theta.mean()), len(alpha))
    assert want[0] - want[-1] > 3e-3  # the bed is stratified: the comparison can fail
    # second-order FV against the exact ODE: measured max error 1.01e-8 at 20 cells (the former cell-centred
    # gravity left 6.6e-6 m/s in the wall cells and grad p 12 % off rho alpha g next to the walls)
    assert np.max(np.abs(alpha - want)) < 2e-8, np.max(np.abs(alpha - want))


def test_pseudo_transient_with_gravity_is_refused(tmp_path):
    _p, _case, proc = _bed_at_rest(tmp_path, pseudo=True, end_time=200.0)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "entry 'pseudoTransient' = true" in out and "gravity (entry 'g'" in out, out[-1500:]


def test_g0_refuses_random_close_packing(tmp_path):
    (tmp_path / "constant").mkdir()
    (tmp_path / "system").mkdir()
    (tmp_path / "system" / "controlDict").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary; object controlDict; }\n"
        "application granularClosures; startFrom startTime; startTime 0; stopAt endTime; endTime 1;\n"
        "deltaT 1; writeControl timeStep; writeInterval 1;\n"
    )
    (tmp_path / "constant" / "granularProperties").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary; object granularProperties; }\n"
        "model KT;\nd [0 1 0 0 0 0 0] 0.008;\nrho [1 -3 0 0 0 0 0] 2700;\ne 0.9;\n"
        "g0Form carnahanStarling;\n"
    )
    for phi in ("0.64", "0.636"):
        (tmp_path / "points").write_text(f"{phi} 0.9 1e-3 0\n")
        proc = subprocess.run(
            [foam_env.program("granularClosures"), "-case", str(tmp_path), "-points", str(tmp_path / "points")],
            env=foam_env.run_environment(),
            capture_output=True,
            text=True,
        )
        assert proc.returncode != 0
        assert f"g0: phi = {phi} is out of range: allowed (0, 0.636)" in proc.stdout + proc.stderr
        with pytest.raises(Exception, match="phi"):  # the Python closures refuse the same value
            cl.g0(float(phi), "carnahan-starling")


def test_runaway_above_the_upper_root_names_both_roots(tmp_path):
    sets = {"phi": 0.49, "e": 0.9, "kstar": 1e5}
    p = scenes.resolve("simple-shear", "mkt", sets)
    mat = cl.Granular(d=p["d"], rho=p["rho"], e=p["e"])

    def net(T):
        return float(cl.transport(p["phi"], T, mat).shear_viscosity) * p["gammadot"] ** 2 - float(
            cl.dissipation(p["phi"], T, mat, p["t_c"], "exponential")
        )

    upper = brentq(net, 1e-3, 10.0, xtol=1e-300, rtol=1e-13)
    lower = homogeneous.simple_shear(p["phi"], p["e"], "mkt", kstar=p["kstar"]).T_star * (p["gammadot"] * p["d"]) ** 2
    assert net(0.5 * upper) < 0 < net(2 * upper)
    out = run_cli.run_scene("simple-shear", "mkt", {**sets, "T0": 3 * upper}, tmp_path / "run", show_progress=False)
    reason = out["reason"]
    assert out["steady"] is False and "runaway" in reason.lower()
    assert "lies above the unstable steady state" in reason and "a stable steady state exists" in reason, reason
    got_upper = float(re.search(r"unstable steady state Theta = ([0-9.eE+-]+)", reason).group(1))
    got_lower = float(re.search(r"a stable steady state exists at Theta = ([0-9.eE+-]+):", reason).group(1))
    # the C++ scan bisects the same balance to round-off; measured agreement ~1e-15 relative
    assert got_upper == pytest.approx(upper, rel=1e-10)
    assert got_lower == pytest.approx(lower, rel=1e-10)
    assert "no steady state exists" not in reason


def test_runaway_without_a_root_says_no_steady_state(tmp_path):
    sets = {"phi": 0.6, "e": 0.9, "kstar": 1e5}
    assert not homogeneous.simple_shear(0.6, 0.9, "mkt", kstar=1e5).steady
    out = run_cli.run_scene("simple-shear", "mkt", sets, tmp_path / "run", show_progress=False)
    assert out["steady"] is False
    assert "no steady state exists at these parameters" in out["reason"], out["reason"]


def test_kappa_floor_is_counted_and_reported(tmp_path):
    """Dense KT plane shear with the MFIX form of mu_k* (kappa_eff < 0 above phi ~ 0.61): the solver says in
    which steps the kappa/10 floor acted and in how many cells; the counts equal those of pydriver's closures
    on the written alpha (kappa_eff/kappa depends on phi alone), and the driver's result says so."""
    p = scenes.resolve("plane-shear", "kt", {"cells": 20, "particles": 9000, "mu_form": "mfix"})
    case = case_writer.write_case(p, tmp_path / "case")
    control = case / "system" / "controlDict"
    # the floor first acts at t = 580-620 (momentum predictor; 3140 without it); the run ends in NO CONVERGENCE
    # at t ~ 720, so it stops at 660, where kappa_eff < 0 in 4 cells
    text = re.sub(r"^endTime .*$", "endTime         660;", control.read_text(), flags=re.M)
    control.write_text(re.sub(r"^writeInterval .*$", "writeInterval   660;", text, flags=re.M))
    with pytest.warns(UserWarning, match="limits of the solver changed the answer"):
        out = run_cli.run_existing(case, show_progress=False)
    assert out["limited_steps"] >= 1
    m = re.search(r"kappa_eff raised to kappa/10 in (\d+) cells \(kappa_eff < 0 in (\d+)\)", out["last_limits"])
    assert m, out["last_limits"]
    alpha = foam_read.read_internal_field(case, foam_read.latest_time(case), "alpha")
    mat = cl.Granular(d=p["d"], rho=p["rho"], e=p["e"], mu_form="mfix")
    T = 1e-4  # any T: kappa_eff/kappa does not depend on it
    tr = cl.transport(alpha, T, mat)
    dp_dphi = p["rho"] * T * (1.0 + 2.0 * (1.0 + p["e"]) * (2.0 * alpha * cl.g0(alpha) + alpha**2 * cl.dg0_dphi(alpha)))
    ratio = 1.0 - tr.phi_conductivity * (tr.pressure / T) / dp_dphi / tr.conductivity
    assert (int(m.group(1)), int(m.group(2))) == (int(np.sum(ratio < 0.1)), int(np.sum(ratio < 0)))
    assert int(m.group(2)) > 0
    assert "LIMITS ACTED in" in (case / "log.granularFoam").read_text()


def test_wall_gradient_clamp_is_counted_and_reported(tmp_path):
    """Two cells between the walls (paper wall form): the wall gradient of alpha that dp/dn = 0 asks for,
    -(p_T/p_alpha) dTheta/dn from pydriver's closures at the written wall values, exceeds the clamp
    (the wall value at most (alpha_c + 0.636)/2), so the steady state rests on the clamp: the solver says so on
    both faces, and the written gradient is the clamp's."""
    p = scenes.resolve("plane-shear", "kt", {"cells": 2, "wall_form": "paper", "e_wall": 0.8, "specularity": 0.3})
    case = case_writer.write_case(p, tmp_path / "case")
    with pytest.warns(UserWarning, match="limits of the solver changed the answer"):
        out = run_cli.run_existing(case, show_progress=False)
    assert out["steady"] is True
    assert out["last_limits"] == "alpha wall gradient clamped on 2 faces"
    t = foam_read.latest_time(case)
    mat = cl.Granular(d=p["d"], rho=p["rho"], e=p["e"])
    alpha_c = foam_read.read_internal_field(case, t, "alpha")
    theta_c = foam_read.read_internal_field(case, t, "Theta")
    delta = 2.0 * p["cells"] / p["H"]
    for patch, i in (("bottom", 0), ("top", -1)):
        grad = float(foam_read.read_patch_entry(case, t, "alpha", patch, "gradient")[0])
        theta_b = float(foam_read.read_patch_entry(case, t, "Theta", patch, "value")[0])
        hi = 0.5 * (0.636 - alpha_c[i]) * delta
        assert grad == pytest.approx(hi, rel=1e-12)
        a_b = alpha_c[i] + grad / delta
        dp_dphi = (
            p["rho"] * theta_b * (1.0 + 2.0 * (1.0 + p["e"]) * (2.0 * a_b * cl.g0(a_b) + a_b**2 * cl.dg0_dphi(a_b)))
        )
        free = -float(cl.transport(a_b, theta_b, mat).pressure) / theta_b / dp_dphi * (theta_b - theta_c[i]) * delta
        assert free > 1.5 * hi  # measured 3.09 against the clamp 1.80
