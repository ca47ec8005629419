"""The LAMMPS engine (dem/lammps.py) against the bundled DEM: the same scene written as a deck must give
the same trajectory at first (same start, law, step) and the same T* in the statistics; plane-shear
profiles and particle frames come back in dem's files. LAMMPS is the independent method here.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import dem
from dem import lammps
from dem.cli import main
from dem.output import read_csv
from dem.scenes import PlaneShear, SimpleShear

needs_lmp = pytest.mark.skipif(
    lammps.lammps_binary() is None,
    reason="LAMMPS `lmp` not found: `python3 -m pydriver setup` installs Debian's lammps",
)
D = 0.008


def _small_plane(**kw) -> PlaneShear:
    # 10 d x 10 d x 6 d between staggered walls (120 wall spheres), 300 free; k* = 1e4: 3000 steps are a
    # strain of 0.9, short enough for both engines to stay on one trajectory
    base = dict(
        L=10 * D,
        H=10 * D,
        W=6 * D,
        particles=310,
        wall_count=10,
        kstar=1e4,
        elastic_time=0.02,
        steps=3000,
        samples=30,
        slices=5,
        e=0.8,
    )
    base.update(kw)
    return PlaneShear(**base)


SEEDS = (1, 2, 3, 4)
T_CRIT = 5.0  # |t| of the difference of two 4-seed means (6 degrees of freedom): P(|t| > 5) = 0.25 %


@needs_lmp
@pytest.mark.parametrize("mu", [0.0, 0.3])
def test_simple_shear_same_start_same_trajectory(mu):
    """Before chaos separates them, both engines follow one trajectory: the writer's start (positions,
    velocities, Lees-Edwards offset and stream), contact law (k_n, e; k_t, mu) and step are the same.
    Two MPI ranks, so mpirun and the domain decomposition are in the test.

    Frictionless, every sample through strain 0.6 agrees to 1e-8 (measured: 1e-13 at strain 0.5 and 1e-9
    at 2, N = 2000, roundoff growing by chaos): this needs LAMMPS's box one step ahead (fix deform tilts at
    the end of a step) and the reader's offset one step behind its dump; with either missing the engines
    part at the first contact across the Lees-Edwards boundary (~20 steps in) and the stress differs at once.
    With friction the lever arms differ (LAMMPS r, dem r - delta/2: docs/dem.md), so T to 1e-3 at the first
    sample only, the instantaneous p to 2 %."""
    p = SimpleShear(d=1.0, rho=1.0, phi=0.3, e=0.8, kstar=1e4, particles=500, strain=0.6, samples=12, mu=mu)
    rl = lammps.run(p, processes=2)
    rd = dem.run(p)
    assert rl.series["t"] == pytest.approx(rd.series["t"], rel=1e-12)
    if mu == 0.0:
        for key in ("T", "p", "tau"):
            assert np.allclose(rl.series[key], rd.series[key], rtol=1e-8, atol=0.0), key
    else:  # with friction the instantaneous stress is not symmetric: see the steady test below
        assert rl.series["T"][0] == pytest.approx(rd.series["T"][0], rel=1e-3)
        assert rl.series["p"][0] == pytest.approx(rd.series["p"][0], rel=0.02)


def _seed_statistics(**scene) -> dict[str, tuple[float, float, float]]:
    """Per quantity: the DEM's and LAMMPS's means over SEEDS (independent starts) and the error of their
    difference from the seeds' own spread (one run's block error understates it 1.5-2.7x, measured)."""
    runs = {"dem": [], "lammps": []}
    for seed in SEEDS:
        p = SimpleShear(seed=seed, **scene)
        runs["dem"].append(dem.run(p))
        runs["lammps"].append(lammps.run(p))
    out = {}
    for name in ("T_star", "p_star", "tau_star"):
        x = {k: np.array([getattr(r, name) for r in v]) for k, v in runs.items()}
        sig = math.sqrt(sum(a.var(ddof=1) / a.size for a in x.values()))
        out[name] = (float(x["dem"].mean()), float(x["lammps"].mean()), sig)
    return out


@needs_lmp
def test_simple_shear_steady_stress_agrees_between_engines():
    """N = 2000, phi = 0.3, e = 0.7, frictionless: steady T*, p*, tau* of the two engines, four seeds each,
    within T_CRIT of the difference's error from the seeds. Measured over 8 seeds each
    (benchmarks/engine_seed_spread.py --mu 0 --phi 0.3): LAMMPS - dem = +0.5 % (t = 0.5), -0.4 % (t = -0.5),
    -0.0 % (t = 0.0). Before the reader took the state's own Lees-Edwards offset, p* read +1.0 % and tau*
    +4.0 % (t = 5.1) on LAMMPS. (k* = 2e3 keeps it to ~8000 steps; the engines agree for any k*.)"""
    stats = _seed_statistics(d=1.0, rho=1.0, phi=0.3, e=0.7, kstar=2e3, particles=2000, strain=8, samples=160)
    for name, (d, lmp, sig) in stats.items():
        assert 0.0 < sig < 0.05 * abs(d), name
        assert abs(lmp - d) < T_CRIT * sig, (name, d, lmp, sig)


@needs_lmp
def test_frictional_steady_stress_agrees_between_engines():
    """With friction (mu = 0.5) the tangential forces carry a large part of the shear stress. dem's probe
    sums the symmetric part of r (x) F_t, LAMMPS's pressure the r_x F_y component: they differ while the
    particles spin up, and agree on average once the couple balances (steady shear); without the tangential
    forces tau* would be far outside. Four seeds each, within T_CRIT of the seeds' error plus 5 % of the
    value: over 8 seeds each (benchmarks/engine_seed_spread.py) LAMMPS reads T* +2.3 % (t = 2.9), p* +3.3 %
    (t = 3.1), tau* +4.1 % (t = 3.3) above dem. dem with LAMMPS's lever arm r explains 0.4 % of T*; the rest
    is measured, not explained (docs/dem.md, "The DEM against LAMMPS"). One trajectory's block errors had
    called the same gap 3.2 sigma on one CPU and within 3 on another."""
    stats = _seed_statistics(d=1.0, rho=1.0, phi=0.4, e=0.7, kstar=2e3, particles=2000, strain=8, samples=160, mu=0.5)
    for name, (d, lmp, sig) in stats.items():
        assert 0.0 < sig < 0.05 * abs(d), name
        assert abs(lmp - d) < T_CRIT * sig + 0.05 * abs(d), (name, d, lmp, sig)


@needs_lmp
def test_plane_shear_profiles_read_back_and_agree(tmp_path):
    """A plane-shear deck (bumpy walls moving at -+U/2, elastic phase first) runs 3000 shear steps; its
    profiles come back into profiles.csv and match the bundled DEM run of the same scene, and so do the
    wall stresses, which test the frozen-wall m_eff and the free-wall damping."""
    p = _small_plane(frames=1000)
    out = tmp_path / "ps"
    rl = lammps.run(p, out=out)
    rd = dem.run(p)
    prof = read_csv(out / "profiles.csv")
    assert len(prof["y"]) == p.slices
    for key in ("ux_over_U", "T_star", "phi"):
        assert np.allclose(prof[key], rl.profiles[key], rtol=1e-8, atol=1e-12)
    # the walls drag the fluid: negative velocity at the bottom, positive at the top
    assert rl.profiles["ux_over_U"][0] < 0.0 < rl.profiles["ux_over_U"][-1]
    assert np.allclose(rl.profiles["ux_over_U"], rd.profiles["ux_over_U"], atol=2e-3)
    assert np.allclose(rl.profiles["T_star"], rd.profiles["T_star"], rtol=0.02)
    assert np.allclose(rl.profiles["phi"], rd.profiles["phi"], rtol=2e-3)
    # the first shear sample: wall stresses (instantaneous, a few contacts) from the same trajectory
    k = int(np.argmax(np.abs(rd.series["p"]) > 0))
    assert rl.series["p"][k] == pytest.approx(rd.series["p"][k], rel=0.02)
    assert rl.series["tau"][k] == pytest.approx(rd.series["tau"][k], rel=0.02)
    meta = json.loads((out / "metadata.json").read_text())
    assert meta["engine"] == "lammps" and meta["files"]["checkpoint"] is None
    assert (out / "lammps" / "in.scene").is_file() and not list((out / "lammps" / "shear").glob("*.dump"))
    # ParaView frames: elastic phase and shear, every 1000 steps, with every particle
    import meshio

    vtus = sorted((out / "frames").glob("*.vtu"))
    assert len(vtus) >= 4 and 'file="frames/' in (out / "particles.pvd").read_text()
    m = meshio.read(vtus[-1])
    assert m.points.shape == (rl.info["n_free"] + rl.info["n_wall"], 3)
    assert int(m.point_data["wall"].sum()) == rl.info["n_wall"]


@needs_lmp
def test_plane_shear_with_friction_wall_forces_from_lammps():
    """With friction the wall forces come from LAMMPS (a dump has no tangential history); on the common
    trajectory they equal the bundled DEM's."""
    p = _small_plane(mu=0.3, steps=1200, samples=12)
    rl = lammps.run(p)
    rd = dem.run(p)
    k = int(np.argmax(np.abs(rd.series["p"]) > 0))
    assert rl.series["p"][k] == pytest.approx(rd.series["p"][k], rel=0.02)
    assert rl.series["tau"][k] == pytest.approx(rd.series["tau"][k], rel=0.02)


@needs_lmp
def test_cli_engine_lammps(tmp_path, capsys):
    out = tmp_path / "cli"
    rc = main(
        [
            "simple-shear",
            "--engine",
            "lammps",
            "--set",
            "phi=0.3",
            "d=1",
            "rho=1",
            "T0=1",
            "particles=300",
            "strain=0.5",
            "kstar=1e4",
            "samples=10",
            "processes=1",
            "--out",
            str(out),
            "--json",
            "--quiet",
        ]
    )
    assert rc == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["T_star"] > 0 and obj["chunks"] == 10 and obj["out"] == str(out)
    assert len(read_csv(out / "timeseries.csv")["T_star"]) == 10


@needs_lmp
def test_a_rerun_replaces_its_own_lammps_folder_and_nobody_elses(tmp_path, capsys):
    """`--out X` reruns into X/lammps (the last run's dumps removed first), but a lammps/ folder this engine did
    not write (no in.scene: a user's own LAMMPS work under the --out they gave) is refused and kept."""
    args = ["simple-shear", "--engine", "lammps", "--set", "phi=0.3", "d=1", "rho=1", "T0=1", "particles=100"]
    args += ["strain=0.1", "kstar=1e4", "samples=8", "processes=1", "--quiet"]
    out = tmp_path / "run"
    assert main([*args, "--out", str(out)]) == 0
    assert main([*args, "--out", str(out)]) == 0  # its own folder: replaced
    mine = tmp_path / "mine"
    (mine / "lammps").mkdir(parents=True)
    (mine / "lammps" / "in.melt").write_text("my own deck")
    capsys.readouterr()
    assert main([*args, "--out", str(mine)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "not one this engine wrote" in err
    assert (mine / "lammps" / "in.melt").read_text() == "my own deck"


@pytest.mark.parametrize(
    "args, words",
    [
        (["cooling", "--engine", "lammps"], ["scene=cooling", "allowed simple-shear, plane-shear"]),
        (["simple-shear", "--engine", "lammps", "--set", "polydispersity=0.1"], ["polydispersity=0.1", "allowed 0"]),
        (["simple-shear", "--engine", "lammps", "--set", "processes=0"], ["processes='0'", "1 <= processes"]),
        (["simple-shear", "--engine", "lammps", "--set", "processes=1.5"], ["processes='1.5'", "integer"]),
        (["simple-shear", "--set", "processes=2"], ["processes='2'", "--engine lammps"]),
        (["simple-shear", "--engine", "lammps", "--restart", "x.npz"], ["--restart", "--engine dem"]),
    ],
)
def test_cli_engine_bad_input_one_line(args, words, capsys):
    rc = main(args + ["--quiet"])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and len(err.splitlines()) == 1 and "Traceback" not in err
    for w in words:
        assert w in err


def test_missing_lmp_is_one_line(monkeypatch, tmp_path, capsys):
    monkeypatch.setattr(lammps, "lammps_binary", lambda: None)
    with pytest.raises(FileNotFoundError, match="lmp"):
        lammps.run(SimpleShear(phi=0.3, d=1.0, rho=1.0, kstar=2e5, particles=100, strain=0.1))
    rc = main(
        [
            "simple-shear",
            "--engine",
            "lammps",
            "--set",
            "phi=0.3",
            "particles=100",
            "strain=0.1",
            "--out",
            str(tmp_path / "x"),
            "--quiet",
        ]
    )
    err = capsys.readouterr().err.strip()
    assert rc == 2 and len(err.splitlines()) == 1 and "lmp" in err


def test_deck_damping_gives_e_for_each_pair(tmp_path):
    """The plane-shear deck's two dampings are -2 ln(e)/t_DEM for m_eff = m/2 (free-free) and m (free-wall),
    so both restitute e; the simple-shear deck's gran/hooke gamma_n is the free-free one."""
    from pydriver.theory.contact import contact_time

    p = _small_plane(steps=10, samples=8)
    b = dem.scenes.build(p)
    lammps.write_scene(p, b, tmp_path / "ps")
    deck = (tmp_path / "ps" / "in.scene").read_text()
    m = p.rho * math.pi * p.d**3 / 6
    kn = b.system.k_n
    coeff = {
        ln.split()[1] + ln.split()[2]: float(ln.split()[5])
        for ln in deck.splitlines()
        if ln.startswith("pair_coeff") and "hooke" in ln
    }
    assert coeff["11"] == pytest.approx(-2 * math.log(p.e) / contact_time(kn, p.e, m / 2), rel=1e-12)
    assert coeff["12"] == pytest.approx(-2 * math.log(p.e) / contact_time(kn, p.e, m), rel=1e-12)
    assert "fix 2 walls freeze" in deck and "units box" in deck
    data = (tmp_path / "ps" / "start.data").read_text()
    assert f"{b.system.n} atoms" in data and "2 atom types" in data


@needs_lmp
def test_sweep_case_on_lammps(tmp_path):
    """A sweep's DEM case takes engine = "lammps" (and processes) and records the engine with its result."""
    from pydriver.study.sweeps import read_result, run_sweep, sweep_from_dict

    sweep = sweep_from_dict(
        {
            "scene": "simple-shear",
            "model": "dem",
            "parameters": {
                "engine": "lammps",
                "processes": 1,
                "phi": 0.3,
                "particles": 200,
                "strain": 0.5,
                "kstar": 1e4,
                "samples": 10,
            },
        }
    )
    res = run_sweep(sweep, tmp_path / "sw", progress=False)
    assert res.cases_done == 1
    (case,) = [c for c in (tmp_path / "sw" / "cases").iterdir() if not c.name.endswith(".partial")]
    rec = read_result(case)
    assert rec["status"] == "done" and rec["outputs"]["engine"] == "lammps" and rec["outputs"]["T_star"] > 0
    meta = json.loads((Path(rec["outputs"]["out"]) / "metadata.json").read_text())
    assert meta["engine"] == "lammps"
