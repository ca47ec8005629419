"""granularFoam's homogeneous scenes against pydriver's independent theory (pydriver.theory.homogeneous).

Simple shear: the one-cell OpenFOAM steady state equals the algebraic steady state to 1e-6 relative for
KT, MKT and EKT, and the solver reports the thermal runaway where the theory has no steady state.
Cooling: T(t) equals the Python ODE (and Haff's law for KT) to 1e-4.
"""

from __future__ import annotations

import numpy as np
import pytest

from pydriver.foam import command as run_cli
from pydriver.foam import read as foam_read
from pydriver.theory import homogeneous
from pydriver.theory.closures import Granular

pytestmark = pytest.mark.openfoam

SHEAR_CASES = [
    ("kt", 0.05, 0.7, None),
    ("kt", 0.30, 0.9, None),
    ("kt", 0.49, 0.95, None),
    ("kt", 0.60, 0.99, None),
    ("mkt", 0.30, 0.9, 1e5),
    ("mkt", 0.49, 0.9, 1e5),
    ("mkt", 0.49, 0.95, 1e5),
    ("mkt", 0.57, 0.7, 3e4),
    ("mkt", 0.57, 0.9, 1e6),
    ("mkt", 0.2, 0.8, 1e3),
    ("ekt", 0.30, 0.9, None),
    ("ekt", 0.55, 0.8, None),
    ("ekt", 0.1, 0.95, None),
]


@pytest.mark.parametrize("model,phi,e,kstar", SHEAR_CASES)
def test_simple_shear_equals_theory(tmp_path, model, phi, e, kstar):
    sets = {"phi": phi, "e": e}
    if kstar is not None:
        sets["kstar"] = kstar
    out = run_cli.run_scene("simple-shear", model, sets, tmp_path / "case", show_progress=False)
    theory = homogeneous.simple_shear(phi, e, model, kstar=kstar)
    assert theory.steady and out["steady"], out
    for key in ("T_star", "p_star", "tau_star", "K"):
        # required 1e-6; measured ~1e-15 (fields read at full precision from the time directory)
        assert out[key] == pytest.approx(getattr(theory, key), rel=1e-9), key


def test_simple_shear_model_md_numbers(tmp_path):
    """docs/model.md section 9: KT T* = 1.236 (0.30, 0.9), MKT at k* = 1e5: 1.311."""
    kt = run_cli.run_scene("simple-shear", "kt", {"phi": 0.30, "e": 0.9}, tmp_path / "kt", show_progress=False)
    mkt = run_cli.run_scene(
        "simple-shear", "mkt", {"phi": 0.30, "e": 0.9, "kstar": 1e5}, tmp_path / "mkt", show_progress=False
    )
    assert kt["T_star"] == pytest.approx(1.236, abs=6e-4)
    assert mkt["T_star"] == pytest.approx(1.311, abs=6e-4)


@pytest.mark.parametrize("phi,e,kstar", [(0.60, 0.9, 1e5), (0.57, 0.9, 3e4), (0.57, 0.7, 1e4)])
def test_simple_shear_runaway_reported(tmp_path, phi, e, kstar):
    theory = homogeneous.simple_shear(phi, e, "mkt", kstar=kstar)
    assert not theory.steady
    out = run_cli.run_scene(
        "simple-shear", "mkt", {"phi": phi, "e": e, "kstar": kstar}, tmp_path / "case", show_progress=False
    )
    assert out["steady"] is False
    assert "runaway" in out["reason"].lower()
    assert out["T_star"] is None


def test_runaway_exit_code_and_message(tmp_path, capsys):
    rc = run_cli.main(
        [
            "simple-shear",
            "--model",
            "mkt",
            "--set",
            "phi=0.6",
            "--set",
            "kstar=1e5",
            "--case",
            str(tmp_path / "c"),
            "--json",
        ]
    )
    assert rc == 0
    assert '"steady": false' in capsys.readouterr().out


def _cooling(tmp_path, model, sets):
    out = run_cli.run_scene("cooling", model, sets, tmp_path / "case", show_progress=False)
    series = foam_read.read_series(out["case"])
    return out, series[:, 0], series[:, 1]


@pytest.mark.parametrize("e", [0.7, 0.9, 0.99])
def test_cooling_kt_is_haff(tmp_path, e):
    out, t, T = _cooling(tmp_path, "kt", {"phi": 0.3, "e": e, "T0": 1e-4})
    mat = Granular(d=0.008, rho=2700.0, e=e)
    haff = homogeneous.haff_temperature(t, 0.3, mat, 1e-4)
    assert np.max(np.abs(T / haff - 1.0)) < 1e-4
    ref = homogeneous.cooling(0.3, mat, 1e-4, t[-1], "kt", n_out=len(t) + 1)
    assert T[-1] == pytest.approx(ref.T[-1], rel=1e-4)
    # docs/model.md section 9: T/T0 at t = 100 t_E0
    want = {0.7: 3.085e-3, 0.9: 1.868e-2, 0.99: 0.3616}[e]
    assert T[-1] / 1e-4 == pytest.approx(want, rel=2e-3)


@pytest.mark.parametrize(
    "model,sets",
    [
        ("mkt", {"kn": 50.0}),
        ("mkt", {"tc": 0.01, "k_form": "luding"}),
        ("ekt", {}),
        ("ekt", {"ekt_form": "f3-f2", "phi": 0.5}),
    ],
)
def test_cooling_equals_python_ode(tmp_path, model, sets):
    params = {"phi": 0.3, "e": 0.9, "T0": 1e-4, **sets}
    out, t, T = _cooling(tmp_path, model, params)
    mat = Granular(d=0.008, rho=2700.0, e=0.9)
    phi = params["phi"]
    if model == "mkt":
        t_c = params.get("tc") or float(np.sqrt((np.pi**2 + np.log(0.9) ** 2) * mat.mass / 2 / params["kn"]))
        ref = homogeneous.cooling(
            phi, mat, 1e-4, t[-1], "mkt", t_c=t_c, k_form=params.get("k_form", "exponential"), n_out=2001
        )
    else:
        if params.get("ekt_form", "sedfoam") != "sedfoam":
            pytest.importorskip("inspect")
            import inspect

            if "ekt_form" not in inspect.signature(homogeneous.cooling).parameters:
                # the Python ODE with the f3-f2 length, integrated here
                from scipy.integrate import solve_ivp

                from pydriver.theory.closures import ekt_dissipation

                def rate(_t, y):
                    return [-2.0 * float(ekt_dissipation(phi, max(y[0], 0.0), mat, 0.0, "f3-f2")) / (3 * 2700.0 * phi)]

                sol = solve_ivp(rate, (0, t[-1]), [1e-4], t_eval=t, rtol=1e-11, atol=1e-18, method="LSODA")
                assert np.max(np.abs(T / sol.y[0] - 1.0)) < 1e-4
                return
        ref = homogeneous.cooling(phi, mat, 1e-4, t[-1], "ekt", n_out=2001)
    want = np.interp(t, ref.t, ref.T)
    # compare where the reference grid resolves T(t) (interpolation error below 1e-5 there)
    sel = t > ref.t[1]
    assert np.max(np.abs(T[sel] / want[sel] - 1.0)) < 1e-4
    assert T[-1] == pytest.approx(ref.T[-1], rel=1e-4)
