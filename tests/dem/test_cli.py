"""Command line: runs, --json output, output files, and one-line errors with exit code 2."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from dem.cli import main
from dem.output import read_csv

REQUIRED = (
    "T_star",
    "T_star_err",
    "p_star",
    "tau_star",
    "tc_ratio",
    "elastic_fraction",
    "particle_steps_per_s",
    "wall_s",
    "out",
)


def test_cli_simple_shear_json_and_files(tmp_path, capsys):
    out = tmp_path / "ss"
    rc = main(
        [
            "simple-shear",
            "--set",
            "phi=0.3",
            "particles=200",
            "strain=2",
            "kstar=2e4",
            "frames=2000",
            "--set",
            "samples=20",
            "--out",
            str(out),
            "--json",
            "--quiet",
        ]
    )
    assert rc == 0
    obj = json.loads(capsys.readouterr().out)
    for k in REQUIRED:
        assert k in obj
    assert obj["T_star"] > 0 and obj["out"] == str(out)
    meta = json.loads((out / "metadata.json").read_text())
    assert meta["params"]["phi"] == 0.3 and meta["seed"] == 1 and "version" in meta and meta["wall_s"] > 0
    ts = read_csv(out / "timeseries.csv")
    assert len(ts["T_star"]) == 20 and "strain" in ts
    assert (out / "particles.pvd").exists()
    vtus = sorted((out / "frames").glob("*.vtu"))
    assert len(vtus) >= 2
    import meshio

    m = meshio.read(vtus[0])
    assert m.points.shape == (200, 3) and "velocity" in m.point_data
    assert 'file="frames/' in (out / "particles.pvd").read_text()


@pytest.mark.parametrize(
    "args, words",
    [
        # scene keys: refused by the scene model (pydriver.theory.scene), once, naming the key and its range
        (["simple-shear", "--set", "phi=0.7"], ["phi = 0.7", "allowed (0, 0.636)"]),
        (["simple-shear", "--set", "phi=abc"], ["phi = 'abc'", "a number"]),
        (["simple-shear", "--set", "particles=2.5"], ["particles = '2.5'", "whole number"]),
        (["simple-shear", "--set", "e=0"], ["e = 0.0", "allowed (0, 1]"]),
        (["simple-shear", "--set", "kstar=1e5", "kn=3"], ["kn = 3.0", "not together with kstar"]),
        (["cooling", "--set", "phi=-1"], ["phi = -1.0"]),
        (["cooling", "--set", "kstar=1e5"], ["kstar", "not defined without a shear rate"]),
        (["cooling", "--set", "tc_tE0=2"], ["tc_tE0 = 2.0", "(0, 1]"]),
        # the DEM's own rules and numerics
        (["simple-shear", "--set", "phi=0.63"], ["phi = 0.63", "(0, 0.62] in the DEM"]),
        (["simple-shear", "--set", "dt=1e-3"], ["dt=0.001", "t_DEM/50"]),
        (["simple-shear", "--set", "skin=0"], ["skin=0.0", "0 < skin <= 2"]),
        (["simple-shear", "--set", "gas=helium"], ["gas = 'helium'", "air or none"]),
        # unknown keys: one line with every allowed key, the scene's and the numerics'
        (["simple-shear", "--set", "bogus=1"], ["unknown key 'bogus'", "allowed keys d, rho", "tc,", "strain", "gas"]),
        (["cooling", "--set", "strain=1"], ["unknown key 'strain'", "tc_tE0", "time_tE"]),
        (["nonsense"], ["invalid choice"]),
    ],
)
def test_cli_bad_input_one_line_exit_2(args, words, capsys):
    rc = main(args + ["--quiet"])
    err = capsys.readouterr().err
    assert rc == 2
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    for w in words:
        assert w in err


def test_python_m_dem_runs(tmp_path):
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "dem",
            "cooling",
            "--set",
            "particles=100",
            "time_tE=0.5",
            "samples=10",
            "--out",
            str(tmp_path / "c"),
            "--json",
            "--quiet",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    assert "T_star" in json.loads(r.stdout)
    r = subprocess.run(
        [sys.executable, "-m", "dem", "plane-shear", "--set", "U=-1"], capture_output=True, text=True, timeout=300
    )
    assert r.returncode == 2 and "U = -1.0" in r.stderr and "Traceback" not in r.stderr


def test_cli_refuses_an_absurd_run_and_an_unknown_wall(capsys):
    # 7500 particles for 1e4 s of shear: ~1e12 particle-steps, refused before any step, in one line
    rc = main(["plane-shear", "--set", "time=1e4", "--quiet"])
    err = capsys.readouterr().err
    assert rc == 2 and len(err.strip().splitlines()) == 1 and "--set max_particle_steps=" in err
    rc = main(["plane-shear", "--set", "wall_lattice=hex", "--quiet"])
    err = capsys.readouterr().err
    assert rc == 2 and "wall_lattice = 'hex' is out of range: allowed one of staggered, square, random" in err
    assert main(["plane-shear", "--keys"]) == 0
    keys = capsys.readouterr().out
    assert "one of staggered, square, random" in keys and "phi_mean" in keys and "elastic_time" in keys
