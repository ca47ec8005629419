"""The C++ closures library equals pydriver.theory.closures to 1e-12 relative (through the granularClosures utility)."""

from __future__ import annotations

import math
import subprocess
import warnings

import numpy as np
import pytest

from pydriver.foam import env as foam_env
from pydriver.theory import closures as cl
from pydriver.theory.validation import NearPackingWarning

pytestmark = pytest.mark.openfoam

RTOL = 1e-12


def _case(
    tmp_path,
    model="MKT",
    g0_form="torquato",
    mu_form="gd99",
    k_form="exponential",
    tc=3.3e-4,
    d=0.008,
    rho=2700.0,
    ekt_form="sedfoam",
):
    (tmp_path / "constant").mkdir(parents=True)
    (tmp_path / "system").mkdir()
    (tmp_path / "system" / "controlDict").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary; object controlDict; }\n"
        "application granularClosures; startFrom startTime; startTime 0; stopAt endTime; endTime 1;\n"
        "deltaT 1; writeControl timeStep; writeInterval 1;\n"
    )
    g0_word = {"torquato": "torquato", "carnahan-starling": "carnahanStarling"}[g0_form]
    k_word = {"exponential": "exponential", "luding": "luding", "luding-printed": "ludingPrinted"}[k_form]
    mkt = f"KForm {k_word};\ntc [0 0 1 0 0 0 0] {tc!r};\n" if model == "MKT" else ""
    if model == "EKT":
        mkt = f"ektForm {ekt_form.replace('-', '')};\n"
    (tmp_path / "constant" / "granularProperties").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary; object granularProperties; }\n"
        f"model {model};\nd [0 1 0 0 0 0 0] {d!r};\nrho [1 -3 0 0 0 0 0] {rho!r};\ne 0.9;\n"
        f"g0Form {g0_word};\nmuForm {mu_form};\n{mkt}"
    )
    return tmp_path


def _run(case, points):
    pts = case / "points"
    pts.write_text("".join(f"{float(p)!r} {float(e)!r} {float(T)!r} {float(du)!r}\n" for p, e, T, du in points))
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


def _points(seed=1, n=60):
    rng = np.random.default_rng(seed)
    phi = np.concatenate([rng.uniform(0.01, 0.62, n), [0.05, 0.3, 0.489999, 0.49, 0.5, 0.57, 0.6, 0.62, 0.63]])
    e = np.concatenate([rng.uniform(0.3, 1.0, n), [0.7, 0.8, 0.9, 0.95, 0.99, 1.0, 0.5, 0.9, 0.9]])
    T = np.concatenate([10 ** rng.uniform(-8, 1, n), [1e-4, 1e-3, 0.1, 1.0, 1e-6, 2.0, 1e-5, 1e-4, 3e-4]])
    du = np.concatenate([rng.uniform(-1, 1, n), np.zeros(9)])
    return list(zip(phi, e, T, du))


def _close(name, got, want):
    got, want = np.asarray(got, float), np.broadcast_to(np.asarray(want, float), np.shape(got))
    scale = np.maximum(np.abs(got), np.abs(want))
    bad = np.abs(got - want) > RTOL * scale + 1e-300
    assert not bad.any(), (
        f"{name}: C++ differs from pydriver.theory.closures at {np.flatnonzero(bad)[:5]}: "
        f"{got[bad][:3]} vs {want[bad][:3]}"
    )


@pytest.mark.parametrize(
    "g0_form,mu_form,ekt_form",
    [
        ("torquato", "gd99", "sedfoam"),
        ("torquato", "mfix", "f3-f2"),
        ("carnahan-starling", "gd99", "f3-f2"),
        ("carnahan-starling", "mfix", "sedfoam"),
    ],
)
def test_transport_matches_python(tmp_path, g0_form, mu_form, ekt_form):
    pts = _points()
    out = _run(_case(tmp_path, "EKT", g0_form, mu_form, ekt_form=ekt_form), pts)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NearPackingWarning)
        for i, (phi, e, T, du) in enumerate(pts):
            mat = cl.Granular(d=0.008, rho=2700.0, e=e, g0_form=g0_form, mu_form=mu_form)
            c = mat.coefficients(phi)
            tr = cl.transport(phi, T, mat)
            want = {
                "g0": cl.g0(phi, g0_form),
                "dg0": cl.dg0_dphi(phi, g0_form),
                "cStar": cl.c_star(e),
                "pStar": c.p_star,
                "etaStar": c.eta_star,
                "gammaStar": c.gamma_star,
                "kappaStar": c.kappa_star,
                "muStar": c.mu_star,
                "zetaStar": c.zeta_star,
                "pressure": tr.pressure,
                "eta": tr.shear_viscosity,
                "lambda": tr.bulk_viscosity,
                "kappa": tr.conductivity,
                "kappaPhi": tr.phi_conductivity,
                "GammaKT": tr.dissipation_kt,
                "collisionRate": cl.collision_rate(phi, T, 0.008, g0_form),
                "ektLength": cl.ekt_length(phi, e, g0_form, mu_form, ekt_form),
                "GammaEKT": cl.ekt_dissipation(phi, T, mat, du, ekt_form),
                "Gamma": cl.ekt_dissipation(phi, T, mat, du, ekt_form),
                "K": 1.0,
            }
            for name, value in want.items():
                _close(f"{name} at (phi, e, T) = ({phi}, {e}, {T})", out[name][i], value)
            # dp/dphi at fixed T, against a central difference of the Python pressure
            h = 1e-6 * phi
            fd = (cl.transport(phi + h, T, mat).pressure - cl.transport(phi - h, T, mat).pressure) / (2 * h)
            if not (phi - h < 0.49 < phi + h):
                assert out["dpdphi"][i] == pytest.approx(float(fd), rel=1e-6)


@pytest.mark.parametrize("k_form", ["exponential", "luding", "luding-printed"])
def test_mkt_correction_matches_python(tmp_path, k_form):
    tc = 3.3e-4
    pts = _points(seed=2)
    out = _run(_case(tmp_path, "MKT", k_form=k_form, tc=tc), pts)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NearPackingWarning)
        for i, (phi, e, T, _du) in enumerate(pts):
            mat = cl.Granular(d=0.008, rho=2700.0, e=e)
            K = cl.contact_correction(phi, T, 0.008, tc, "torquato", k_form)
            _close("K", out["K"][i], K)
            _close("Gamma", out["Gamma"][i], cl.dissipation(phi, T, mat, tc, k_form))
            # the analytic T-derivative used to linearise the dissipation, against a central difference
            h = 1e-5 * T
            fd = (cl.dissipation(phi, T + h, mat, tc, k_form) - cl.dissipation(phi, T - h, mat, tc, k_form)) / (2 * h)
            assert out["dGammadT"][i] == pytest.approx(float(fd), rel=1e-7, abs=1e-300)


def test_contact_time_from_kn(tmp_path):
    """tc from kn in the dictionary equals the DEM's t_DEM (m_eff = m/2)."""
    case = _case(tmp_path, "MKT")
    text = (
        (case / "constant" / "granularProperties")
        .read_text()
        .replace("tc [0 0 1 0 0 0 0] 0.00033;", "kn [1 0 -2 0 0 0 0] 12345.6;")
    )
    (case / "constant" / "granularProperties").write_text(text)
    pts = case / "points"
    pts.write_text("0.3 0.9 1e-3 0\n")
    out = subprocess.run(
        [foam_env.program("granularClosures"), "-case", str(case), "-points", str(pts)],
        env=foam_env.run_environment(),
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    tc = float(next(ln for ln in out.splitlines() if ln.startswith("# model")).split()[-1])
    mat = cl.Granular(d=0.008, rho=2700.0, e=0.9)
    want = math.sqrt((math.pi**2 + math.log(0.9) ** 2) * mat.mass / 2 / 12345.6)
    assert tc == pytest.approx(want, rel=1e-13)
