"""A user's own dissipation model, in a library of its own (tests/foam/userModel, built by the setup), selected
by `model constantK;` and loaded by `libs (...)` in controlDict: granularFoam runs it without any change to
the solver, and the steady homogeneous simple shear it gives equals the closed form.

With Gamma = K Gamma_KT and the shear heating eta gammadot^2 (eta ~ sqrt(T)), the steady balance gives
T* = 5 sqrt(pi) eta*(phi) / (96 zeta*(phi) K): the Garzo-Dufty coefficients of pydriver.theory.closures
(independent of the C++), i.e. the KT answer of pydriver.theory.homogeneous divided by K.
"""

from __future__ import annotations

import math
import re
import subprocess

import pytest

from pydriver.foam import case_writer, scenes
from pydriver.foam import command as run_cli
from pydriver.foam import env as foam_env
from pydriver.theory import homogeneous
from pydriver.theory.closures import Granular

pytestmark = pytest.mark.openfoam

LIB = foam_env.LIBBIN / "libgranularUserModels.so"


def _user_case(tmp_path, phi: float, e: float, K: float, load: bool = True):
    p = scenes.resolve("simple-shear", "kt", {"phi": phi, "e": e})
    case = case_writer.write_case(p, tmp_path / "case")
    props = case / "constant" / "granularProperties"
    text, n = re.subn(r"^model .*$", f"model       constantK;\nK           {K!r};", props.read_text(), flags=re.M)
    assert n == 1
    props.write_text(text)
    if load:
        control = case / "system" / "controlDict"
        control.write_text(control.read_text() + '\nlibs ("libgranularUserModels.so");\n')
    return p, case


@pytest.mark.skipif(not LIB.is_file(), reason=f"{LIB} is not built: run `python3 -m pydriver setup`")
@pytest.mark.parametrize("phi,e,K", [(0.3, 0.9, 0.5), (0.55, 0.8, 0.05)])
def test_constant_k_model_from_a_user_library(tmp_path, phi, e, K):
    p, case = _user_case(tmp_path, phi, e, K)
    out = run_cli.run_existing(case, show_progress=False)
    assert out["steady"] is True
    T_star = out["Theta_max"] / (p["gammadot"] * p["d"]) ** 2
    c = Granular(d=p["d"], rho=p["rho"], e=e).coefficients(phi)
    closed = 5.0 * math.sqrt(math.pi) * c.eta_star / (96.0 * c.zeta_star * K)
    assert closed == pytest.approx(homogeneous.simple_shear(phi, e, "kt").T_star / K, rel=1e-12)
    # the solver's steady state to its steady tolerance (1e-13 per step); measured ~1e-15
    assert T_star == pytest.approx(closed, rel=1e-9)
    log = (case / "log.granularFoam").read_text()
    assert "model constantK" in log and "constant K = " in log


@pytest.mark.skipif(not LIB.is_file(), reason=f"{LIB} is not built: run `python3 -m pydriver setup`")
def test_unloaded_user_model_names_the_entry(tmp_path):
    """Without the libs entry the name is unknown: a FatalIOError naming 'model' and the models on offer."""
    _p, case = _user_case(tmp_path, 0.3, 0.9, 0.5, load=False)
    env = foam_env.run_environment()
    subprocess.run([foam_env.program("blockMesh")], cwd=case, env=env, capture_output=True, check=True)
    proc = subprocess.run([foam_env.program("granularFoam")], cwd=case, env=env, capture_output=True, text=True)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "entry 'model' = constantK is not one of EKT, KT, MKT" in out, out[-1500:]
