"""The command line as a user runs it: output, exit codes, and one clean line for bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from pydriver.theory.homogeneous import simple_shear

REPO = Path(__file__).resolve().parents[2]


def pydriver(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "pydriver", *args], capture_output=True, text=True, cwd=REPO, timeout=120
    )


@pytest.mark.plumbing
def test_theory_json_matches_library() -> None:
    run = pydriver(
        "theory", "simple-shear", "--phi", "0.49", "--e", "0.95", "--model", "mkt", "--kstar", "1e5", "--json"
    )
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    expected = simple_shear(0.49, 0.95, "mkt", kstar=1e5)
    for key in ("T_star", "p_star", "tau_star", "K"):
        assert out[key] == pytest.approx(getattr(expected, key), rel=1e-14)
    assert out["steady"] is True and out["T_star"] == pytest.approx(2.477, abs=6e-4)


def test_theory_runaway_exits_3_with_reason() -> None:
    run = pydriver("theory", "simple-shear", "--phi", "0.6", "--e", "0.9", "--model", "mkt", "--json")
    assert run.returncode == 3
    out = json.loads(run.stdout)
    assert out["steady"] is False and "runaway" in out["reason"] and out["T_star"] is None


def test_theory_text_output() -> None:
    run = pydriver("theory", "simple-shear", "--phi", "0.3", "--e", "0.9")
    assert run.returncode == 0 and "T*  = 1.23636" in run.stdout


@pytest.mark.plumbing
def test_tc_gammadot_equals_kstar_route() -> None:
    from pydriver.theory.closures import tau_from_kstar

    tau = float(tau_from_kstar(2e5, 0.9))
    a = json.loads(
        pydriver(
            "theory",
            "simple-shear",
            "--phi",
            "0.5",
            "--e",
            "0.9",
            "--model",
            "mkt",
            "--tc-gammadot",
            repr(tau),
            "--json",
        ).stdout
    )
    b = json.loads(
        pydriver(
            "theory", "simple-shear", "--phi", "0.5", "--e", "0.9", "--model", "mkt", "--kstar", "2e5", "--json"
        ).stdout
    )
    assert a["T_star"] == pytest.approx(b["T_star"], rel=1e-14)


@pytest.mark.parametrize(
    "args, fragment",
    [
        (["--phi", "0.7", "--e", "0.9"], "phi = 0.7 is out of range: allowed (0, 0.636)"),
        (["--phi", "0", "--e", "0.9"], "phi = 0 is out of range: allowed (0, 0.636)"),
        (["--phi", "abc", "--e", "0.9"], "phi = 'abc' is not a number"),
        (["--phi", "0.3", "--e", "1.5"], "e = 1.5 is out of range: allowed (0, 1]"),
        (["--phi", "0.3", "--e", "0"], "e = 0 is out of range: allowed (0, 1]"),
        (
            ["--phi", "0.3", "--e", "0.9", "--model", "mkt", "--kstar", "0"],
            "kstar = 0 is out of range: allowed (0, inf)",
        ),
        (["--phi", "0.3", "--e", "0.9", "--model", "mkt", "--kstar", "-3"], "kstar = -3 is out of range"),
        (["--phi", "0.3", "--e", "0.9", "--model", "mkt", "--tc-gammadot", "nan"], "tc-gammadot = nan is out of range"),
        (["--phi", "0.3", "--e", "0.9", "--model", "foo"], "invalid choice: 'foo'"),
    ],
)
def test_bad_input_one_line_no_traceback(args: list[str], fragment: str) -> None:
    run = pydriver("theory", "simple-shear", *args)
    assert run.returncode == 2
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and fragment in lines[0], run.stderr
    assert "Traceback" not in run.stderr


def test_near_packing_warns_once() -> None:
    run = pydriver("theory", "simple-shear", "--phi", "0.63", "--e", "0.9")
    assert run.returncode == 0
    assert run.stderr.count("near random close packing") == 1


def test_version() -> None:
    from pydriver import __version__

    assert pydriver("--version").stdout.strip() == f"pydriver {__version__}"


def test_run_never_overwrites_a_folder_that_holds_something(tmp_path: Path) -> None:
    (tmp_path / "thesis.txt").write_text("precious")
    run = pydriver("run", "simple-shear", "--case", str(tmp_path), "--json")
    assert (
        run.returncode == 2
        and "--force replaces an OpenFOAM case" in run.stderr
        and len(run.stderr.strip().splitlines()) == 1
    )
    assert (tmp_path / "thesis.txt").read_text() == "precious"


def test_test_command_passes_options_to_pytest(tmp_path: Path) -> None:
    """README's test command forwards pytest options (CI runs `python3 -m pydriver test -q`)."""
    target = REPO / "tests" / "study" / "test_comparison.py"
    expected = target.read_text().count("\ndef test_")  # no parametrised tests in that file
    run = pydriver("test", "-q", "--collect-only", str(target.relative_to(REPO)))
    assert run.returncode == 0, run.stderr
    assert f"{expected} tests collected" in run.stdout


def test_dem_and_run_print_the_air_check(tmp_path: Path) -> None:
    """`pydriver dem` and `pydriver run` judge the air at the state they reached, as sweeps do: a 50 um powder
    sheared at 1/s in air is not dry granular (collision Stokes number rho_p d v / 9 mu_air, v = 4 sqrt(T/pi),
    by hand here at the run's T); a run meant in reduced units (gas=none) is not judged; the continuum's default 8 mm
    glass is dry."""
    import math

    from pydriver.theory.material import air

    d, rho = 5e-5, 2500.0
    run = pydriver(
        "dem",
        "simple-shear",
        "--set",
        "particles=64",
        "phi=0.3",
        "strain=1",
        "kstar=1e3",
        f"d={d}",
        f"rho={rho}",
        "threads=1",
        "--quiet",
        "--json",
        "--out",
        str(tmp_path / "powder"),
    )
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout.strip().splitlines()[-1])
    T = out["T_star"] * (1.0 * d) ** 2
    _, mu = air(293.15, 101325.0)
    assert out["gas_stokes"] == pytest.approx(rho * d * 4.0 * math.sqrt(T / math.pi) / (9.0 * mu), rel=1e-9)
    assert out["gas_matters"] is True and "gas matters" in out["gas_message"]
    reduced = pydriver(
        "dem",
        "simple-shear",
        "--set",
        "particles=64",
        "phi=0.3",
        "strain=1",
        "kstar=1e3",
        "d=1",
        "rho=1",
        "gas=none",
        "threads=1",
        "--quiet",
        "--out",
        str(tmp_path / "reduced"),
    )
    assert reduced.returncode == 0, reduced.stderr
    assert any(line.startswith("air") and "no gas judged" in line for line in reduced.stdout.splitlines())
    from pydriver.setup_env import APPBIN

    if not (APPBIN / "granularFoam").exists():
        return  # the continuum half needs the solver (the setup builds it)
    glass = pydriver("run", "simple-shear", "--model", "kt", "--case", str(tmp_path / "glass"), "--json")
    assert glass.returncode == 0, glass.stderr
    out = json.loads(glass.stdout.strip().splitlines()[-1])
    assert out["gas_matters"] is False and out["gas_T_granular"] == pytest.approx(out["Theta"], rel=1e-12)
