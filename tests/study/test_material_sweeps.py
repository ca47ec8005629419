"""A scene whose particles come from a fluids size distribution runs in the DEM (which samples it) and in
the continuum (which takes its Sauter mean), both recording the diameters and the dry-granular check;
bad distributions are refused in one line naming the key, before anything runs."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from pydriver.study.sweeps import load_sweep, read_result, run_sweep, sweep_from_dict
from pydriver.theory.closures import collision_rate
from pydriver.theory.homogeneous import simple_shear
from pydriver.theory.material import air
from pydriver.theory.validation import ParameterError

REPO = Path(__file__).resolve().parents[2]
D50, S = 0.008, 0.15
D32 = D50 * math.exp(-0.5 * S * S)  # mass-median lognormal: the analytic Sauter mean
PSD = {"psd": "lognormal", "psd_d50": D50, "psd_spread": S}


def _only(out: Path) -> dict:
    (case,) = [p for p in (out / "cases").iterdir() if not p.name.endswith(".partial")]
    record = read_result(case)
    assert record is not None and record["status"] == "done", record
    return record


def test_a_psd_scene_runs_in_the_dem_and_in_the_continuum(tmp_path: Path) -> None:
    dem = run_sweep(
        sweep_from_dict(
            {
                "scene": "simple-shear",
                "model": "dem",
                "parameters": {
                    "e": 0.9,
                    "phi": 0.2,
                    "particles": 200,
                    "strain": 2.0,
                    "rho": 2500.0,
                    "gammadot": 1.0,
                    **PSD,
                },
            }
        ),
        tmp_path / "dem",
        progress=False,
    )
    theory = run_sweep(
        sweep_from_dict(
            {
                "scene": "simple-shear",
                "model": "kt",
                "backend": "theory",
                "parameters": {"e": 0.9, "phi": 0.2, "rho": 2500.0, "gammadot": 1.0, **PSD},
            }
        ),
        tmp_path / "theory",
        progress=False,
    )
    assert dem.cases_done == theory.cases_done == 1
    d_out, t_out = _only(tmp_path / "dem")["outputs"], _only(tmp_path / "theory")["outputs"]
    # one distribution, one Sauter mean: the analytic one, in both
    assert d_out["psd_d32"] == pytest.approx(D32, rel=2e-5) and t_out["psd_d32"] == pytest.approx(D32, rel=2e-5)
    # the DEM drew 200 diameters by number: their Sauter mean scatters ~1 % about d32 (3 % is 3 sigma)
    assert d_out["psd_sample_n"] == 200 and d_out["psd_sample_d32"] == pytest.approx(D32, rel=0.03)
    assert d_out["psd_sample_d_min"] < D50 < d_out["psd_sample_d_max"]
    meta = json.loads((Path(_only(tmp_path / "dem")["outputs"]["out"]) / "metadata.json").read_text())
    assert meta["params"]["d"] == pytest.approx(D32, rel=2e-5)  # the DEM's reference diameter is d32
    assert meta["derived"]["psd"]["psd_sample_d32"] == d_out["psd_sample_d32"]
    # the continuum ran at d32 (T* does not depend on d) and judged the gas there
    assert t_out["T_star"] == pytest.approx(simple_shear(0.2, 0.9, "kt").T_star, rel=1e-12)
    assert t_out["gas_d"] == pytest.approx(D32, rel=2e-5)
    # the DEM's gas check by hand, at the temperature it reached
    T = d_out["T_star"] * (1.0 * d_out["gas_d"]) ** 2
    _, mu = air(293.15, 101325.0)
    assert d_out["gas_T_granular"] == pytest.approx(T, rel=1e-12)
    assert d_out["gas_stokes"] == pytest.approx(2500.0 * D32 * 4 * math.sqrt(T / math.pi) / (9 * mu), rel=2e-5)
    assert d_out["gas_matters"] is False and t_out["gas_matters"] is False  # 8 mm glass in air: dry


def test_the_continuum_uses_the_sauter_mean(tmp_path: Path) -> None:
    out = run_sweep(
        sweep_from_dict(
            {
                "scene": "cooling",
                "model": "kt",
                "backend": "theory",
                "parameters": {"e": 0.9, "phi": 0.1, "T0": 1e-3, "t_end": 1.0, **PSD},
            }
        ),
        tmp_path,
        progress=False,
    )
    assert out.cases_done == 1
    outputs = _only(tmp_path)["outputs"]
    assert outputs["t_E0"] == pytest.approx(1.0 / float(collision_rate(0.1, 1e-3, D32)), rel=2e-5)


def test_fine_powder_in_air_is_warned_about(tmp_path: Path) -> None:
    out = run_sweep(
        sweep_from_dict(
            {
                "scene": "simple-shear",
                "model": "kt",
                "backend": "theory",
                "parameters": {"e": 0.9, "phi": 0.5, "d": 50e-6, "rho": 2500.0, "gammadot": 1.0},
            }
        ),
        tmp_path,
        progress=False,
    )
    assert _only(tmp_path)["outputs"]["gas_matters"] is True
    assert any("interstitial air matters" in w for w in out.warnings)


def test_broad_distribution_is_reported_not_hidden(tmp_path: Path) -> None:
    out = run_sweep(
        sweep_from_dict(
            {
                "scene": "simple-shear",
                "model": "kt",
                "backend": "theory",
                "parameters": {"e": 0.9, "phi": 0.3, "psd": "lognormal", "psd_d50": 1e-3, "psd_spread": 0.6},
            }
        ),
        tmp_path,
        progress=False,
    )
    outputs = _only(tmp_path)["outputs"]
    assert outputs["psd_single_d"] is False and outputs["psd_number_cov"] > 0.3
    assert any("polydisperse beyond one diameter" in w for w in out.warnings)


@pytest.mark.parametrize(
    "extra, fragment",
    [
        ('psd = "lognormal"\npsd_d50 = -0.001\npsd_spread = 0.2', "parameters.psd_d50 = -0.001"),
        ('psd = "ggs"\npsd_d50 = 0.001\npsd_spread = 2.0', "parameters.psd_spread = 2.0"),
        ('psd = "weibull"\npsd_d50 = 0.001\npsd_spread = 2.0', "parameters.psd = 'weibull'"),
        ('psd = "lognormal"\npsd_d50 = 0.001\npsd_spread = 0.2\nd = 0.002', "parameters.d = 0.002"),
    ],
)
def test_bad_distribution_in_a_sweep_is_one_line(tmp_path: Path, extra: str, fragment: str) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(
        f'scene = "simple-shear"\nmodel = "kt"\nbackend = "theory"\n[parameters]\ne = 0.9\nphi = 0.3\n{extra}\n'
    )
    with pytest.raises(ParameterError) as info:
        load_sweep(path)
    assert fragment in str(info.value)
    run = subprocess.run(
        [sys.executable, "-m", "pydriver", "sweep", str(path), "--out", str(tmp_path / "o")],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=120,
    )
    assert run.returncode == 2 and len(run.stderr.strip().splitlines()) == 1 and fragment in run.stderr


@pytest.mark.parametrize(
    "sets, fragment",
    [
        (["psd=lognormal", "psd_d50=-1", "psd_spread=0.2"], "psd_d50"),
        (["psd=weibull"], "psd = 'weibull'"),
        (["psd=lognormal", "psd_d50=1", "psd_spread=1.5", "phi=0.05"], "psd_spread = 1.5"),  # diameters of zero
    ],
)
def test_bad_distribution_in_the_dem_command_is_one_line(sets: list[str], fragment: str) -> None:
    run = subprocess.run(
        [sys.executable, "-m", "dem", "simple-shear", "--set", *sets, "--quiet"],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=120,
    )
    assert run.returncode == 2 and len(run.stderr.strip().splitlines()) == 1, run.stderr
    assert fragment in run.stderr and "Traceback" not in run.stderr


def test_gas_none_skips_the_check_for_reduced_units(tmp_path: Path) -> None:
    run_sweep(
        sweep_from_dict(
            {
                "scene": "simple-shear",
                "model": "kt",
                "backend": "theory",
                "parameters": {"e": 0.9, "phi": 0.5, "d": 50e-6, "gas": "none"},
            }
        ),
        tmp_path,
        progress=False,
    )
    outputs = _only(tmp_path)["outputs"]
    assert outputs["gas"] == "none" and outputs["gas_matters"] is None


def _solver_built() -> bool:
    from pydriver.setup_env import APPBIN

    return (APPBIN / "granularFoam").exists()


@pytest.mark.openfoam
@pytest.mark.skipif(not _solver_built(), reason="granularFoam not built: run `python3 -m pydriver setup`")
def test_openfoam_runs_a_psd_scene_at_its_sauter_mean(tmp_path: Path) -> None:
    run_sweep(
        sweep_from_dict({"scene": "simple-shear", "model": "kt", "parameters": {"e": 0.9, "phi": 0.3, **PSD}}),
        tmp_path,
        progress=False,
    )
    record = _only(tmp_path)
    props = (Path(record["outputs"]["case"]) / "constant" / "granularProperties").read_text()
    line = next(text for text in props.splitlines() if text.strip().startswith("d "))
    assert float(line.split()[-1].rstrip(";")) == pytest.approx(D32, rel=2e-5)  # the case's d is d32
    assert record["outputs"]["T_star"] == pytest.approx(simple_shear(0.3, 0.9, "kt").T_star, rel=1e-6)
    assert record["outputs"]["gas_matters"] is False
