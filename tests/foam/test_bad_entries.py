"""Bad dictionary entries stop granularFoam with a FatalError that names the entry (never a NaN run)."""

from __future__ import annotations

import re
import subprocess

import pytest

from pydriver.foam import case_writer, scenes
from pydriver.foam import command as run_cli
from pydriver.foam import env as foam_env
from pydriver.theory.validation import ParameterError

pytestmark = pytest.mark.openfoam


def _case(tmp_path, scene="simple-shear", model="mkt"):
    p = scenes.resolve(scene, model, {"phi": 0.49} if scene == "simple-shear" else {})  # alpha uniform 0.49
    case = case_writer.write_case(p, tmp_path / "case")
    env = foam_env.run_environment()
    subprocess.run([foam_env.program("blockMesh")], cwd=case, env=env, capture_output=True, check=True)
    return case, env


def _solve(case, env):
    proc = subprocess.run([foam_env.program("granularFoam")], cwd=case, env=env, capture_output=True, text=True)
    return proc.returncode, proc.stdout + proc.stderr


@pytest.mark.parametrize(
    "pattern,replacement,expect",
    [
        (r"^e .*$", "e           1.5;", "entry 'e' = 1.5 is out of range"),
        (r"^e .*$", "e           0;", "entry 'e' = 0 is out of range"),
        (r"^d .*$", "d           [0 1 0 0 0 0 0] -0.01;", "entry 'd' = -0.01 is out of range"),
        (r"^d .*$", "d           [0 2 0 0 0 0 0] 0.008;", "dimensions"),
        (r"^rho .*$", "", "rho"),
        (r"^model .*$", "model       XKT;", "entry 'model' = XKT"),
        (r"^g0Form .*$", "g0Form      hardSpheres;", "entry 'g0Form' = hardSpheres"),
        (r"^muForm .*$", "muForm      gd2000;", "entry 'muForm' = gd2000"),
        (r"^KForm .*$", "KForm       linear;", "entry 'KForm' = linear"),
        (r"^kn .*$", "kn          [1 0 -2 0 0 0 0] -5;", "entry 'kn' = -5 is out of range"),
        (r"^kn .*$", "", "exactly one of the entries 'kn'"),
        (r"^equations .*$", "equations   (Theta p);", "entry 'equations' names 'p'"),
        (r"^shearRate .*$", "shearRate   [0 0 -1 0 0 0 0] -1;", "entry 'shearRate' = -1 is out of range"),
    ],
)
def test_bad_granular_properties(tmp_path, pattern, replacement, expect):
    case, env = _case(tmp_path)
    path = case / "constant" / "granularProperties"
    text, n = re.subn(pattern, replacement, path.read_text(), flags=re.M)
    assert n == 1
    path.write_text(text)
    rc, out = _solve(case, env)
    assert rc != 0
    assert "FOAM FATAL" in out
    assert expect in out, out[-2000:]


def test_bad_field_values(tmp_path):
    case, env = _case(tmp_path)
    path = case / "0" / "alpha"
    path.write_text(path.read_text().replace("uniform 0.49", "uniform 0.64"))
    rc, out = _solve(case, env)
    assert rc != 0 and "field alpha" in out and "0.636" in out


def test_bad_wall_entries(tmp_path):
    case, env = _case(tmp_path, "plane-shear", "kt")
    path = case / "0" / "U"
    path.write_text(path.read_text().replace("specularity     0.1;", "specularity     1.7;", 1))
    rc, out = _solve(case, env)
    assert rc != 0 and "entry 'specularity' = 1.7 is out of range" in out
    path = case / "0" / "Theta"
    case2, _ = _case(tmp_path / "b", "plane-shear", "kt")
    path = case2 / "0" / "Theta"
    path.write_text(path.read_text().replace("fluxForm        conductive;", "fluxForm        radiative;", 1))
    rc, out = _solve(case2, env)
    assert rc != 0 and "entry 'fluxForm' = radiative" in out


@pytest.mark.parametrize(
    "argv,name",
    [
        (["simple-shear", "--set", "phi=0.7"], "phi"),
        (["simple-shear", "--set", "e=1.2"], "e"),
        (["simple-shear", "--set", "colour=red"], "colour"),
        (["plane-shear", "--set", "particles=100"], "particles"),
        (["plane-shear", "--set", "specularity=2"], "specularity"),
        (["plane-shear", "--set", "cells=1"], "cells"),
        (["cooling", "--model", "mkt", "--set", "kstar=1e5"], "kstar"),
        (["simple-shear", "--set", "kstar=1e5", "--set", "kn=3"], "kn"),
        (["plane-shear", "--set", "cells=4", "--set", "processes=8"], "processes"),  # more subdomains than cells
    ],
)
def test_cli_refuses_by_name(argv, name, capsys):
    rc = run_cli.main(argv)
    err = capsys.readouterr().err
    assert rc == 2
    assert err.count("\n") == 1 and name in err and "Traceback" not in err


def test_parameter_error_type():
    with pytest.raises(ParameterError):
        scenes.resolve("plane-shear", "kt", {"U": -1.0})


def test_hand_edited_case_shows_the_solvers_fatal_error(tmp_path):
    """`pydriver run --existing --case DIR` runs a case as the user left it; nonsense in a dictionary comes
    back as the solver's FatalError in one line, exit 1, no traceback."""
    import sys

    case = tmp_path / "case"
    run_cli.run_scene("simple-shear", "kt", {}, case=case, show_progress=False)
    props = case / "constant" / "granularProperties"
    props.write_text(re.sub(r"^e .*$", "e           1.5;", props.read_text(), flags=re.M))
    proc = subprocess.run(
        [sys.executable, "-m", "pydriver", "run", "--existing", "--case", str(case)],
        capture_output=True,
        text=True,
        cwd=foam_env.REPO,
    )
    assert proc.returncode == 1
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr
    assert "entry 'e' = 1.5 is out of range: allowed (0, 1]" in lines[0] and "granularProperties" in lines[0]
    props.write_text(re.sub(r"^e .*$", "e           0.9;", props.read_text(), flags=re.M))
    out = run_cli.run_existing(case, show_progress=False)  # the repaired case runs, as the user left it
    assert out["steady"] is True


def test_crash_summary_names_the_signal():
    from pydriver.foam.run import _summary

    text = "Time = 1480  residual = 0.5\nBOUNDING alpha: 2 cells\n#0  Foam::error::printStack(Foam::Ostream&)"
    assert _summary(text, -8).startswith("crashed with SIGFPE (floating-point exception) after 'Time = 1480'")
    fatal = "--> FOAM FATAL ERROR: \nTHERMAL RUNAWAY at time 6: no steady state\n\n    From function int main()"
    assert _summary(fatal, 1) == "THERMAL RUNAWAY at time 6: no steady state"
