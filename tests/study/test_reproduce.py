"""The reproduction end to end at seconds-scale sizes: every figure and table from real runs, numbers in
the error table recomputed from the stored results, resumption, and the specularity calibration."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from pydriver.setup_env import APPBIN
from pydriver.study.reproduce import TEST

pytestmark = [
    pytest.mark.openfoam,
    pytest.mark.skipif(not (APPBIN / "granularFoam").exists(), reason="granularFoam not built: run the setup"),
]

FIGURES = [
    "fig1_collision_frequency",
    "fig2_K_forms",
    "fig3_contact_time_ratio",
    "fig4_simple_shear",
    "fig4_simple_shear_theory",
    "fig7_9_plane_shear_profiles",
    "fig10_temperature_models",
    "error_vs_runtime",
    "fig_validity_map",
    "fig_stiffness_scan",
    "fig_error_tradeoff",
    "fig_dilute_reference",
]


def _rows(path: Path) -> list[dict[str, str]]:
    with open(path) as handle:
        return list(csv.DictReader(handle))


@pytest.fixture(scope="module")
def reproduction(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from pydriver.study.reproduce import reproduce

    out = tmp_path_factory.mktemp("reproduction")
    assert reproduce(out, "test") == 0
    return out


def test_every_figure_and_table_is_written(reproduction: Path) -> None:
    report = (reproduction / "report.md").read_text()
    for name in FIGURES:
        png, table = reproduction / f"{name}.png", reproduction / f"{name}.csv"
        assert png.read_bytes()[:4] == b"\x89PNG" and png.stat().st_size > 5000, name
        assert len(_rows(table)) > 0, name
        assert f"{name}.png" in report, name
    assert (reproduction / "fig6_sections.png").stat().st_size > 5000
    assert "## 6. Error against run time" in report and "ParaView" in report


def _results(reproduction: Path, sweep: str) -> list[dict]:
    return [
        json.loads((case / "result.json").read_text())
        for case in sorted((reproduction / "sweeps" / sweep / "cases").iterdir())
    ]


def _plane_dem(reproduction: Path, wall: str = "staggered", main: bool = True) -> list[dict]:
    """The plane-shear DEM boxes at e = 0.9 on `wall`; main: the box of the e list (it writes frames)."""
    return [
        r
        for r in _results(reproduction, "plane-shear-dem")
        if r["params"]["e"] == 0.9
        and r["params"].get("wall_lattice", "staggered") == wall
        and ("frames" in r["params"]) == main
    ]


def test_fig4_curves_come_from_the_solver_runs(reproduction: Path) -> None:
    from pydriver.theory.homogeneous import simple_shear

    rows = [r for r in _rows(reproduction / "fig4_simple_shear.csv") if r["source"] == "openfoam"]
    assert rows
    for row in rows:
        theory = simple_shear(
            float(row["phi"]), float(row["e"]), row["model"], kstar=1e5 if row["model"] == "mkt" else None
        )
        assert float(row["T_star"]) == pytest.approx(theory.T_star, rel=1e-6)


@pytest.mark.plumbing
def test_error_table_equals_errors_recomputed_from_stored_results(reproduction: Path) -> None:
    dem = {(r["params"]["e"], r["params"]["phi"]): r["outputs"] for r in _results(reproduction, "simple-shear-dem")}
    foam = _results(reproduction, "simple-shear-openfoam-at-dem")
    table = [r for r in _rows(reproduction / "error_vs_runtime.csv") if r["scene"] == "simple-shear"]
    assert len(table) == len(foam)
    for rec in foam:
        key = (rec["params"]["e"], rec["params"]["phi"])
        expected = abs(rec["outputs"]["T_star"] - dem[key]["T_star"]) / dem[key]["T_star"]
        row = next(r for r in table if r["model"] == rec["model"] and r["case"] == f"e={key[0]:g} phi={key[1]:g}")
        assert float(row["error"]) == pytest.approx(expected, rel=1e-12)
        assert float(row["reference_wall_s"]) == pytest.approx(dem[key]["wall_s"], rel=1e-12)


def test_plane_shear_profile_errors_recomputed(reproduction: Path) -> None:
    from pydriver.study.comparison import Profile, profile_errors

    [dem_case] = _plane_dem(reproduction)
    dem = Profile.from_dem(Path(dem_case["outputs"]["out"]) / "profiles.csv")
    table = {
        (r["model"], r["quantity"]): float(r["error"])
        for r in _rows(reproduction / "error_vs_runtime.csv")
        if r["scene"] == "plane-shear"
    }
    for rec in _results(reproduction, "plane-shear-openfoam-e0.9"):
        errs = profile_errors(Profile.from_continuum(rec["outputs"]["profiles"]), dem)
        for q in ("T", "u", "phi"):
            assert table[(rec["model"], q)] == pytest.approx(errs[f"L2_{q}"], rel=1e-12)


def test_rerun_resumes_without_running_anything(reproduction: Path, capsys: pytest.CaptureFixture) -> None:
    from pydriver.study.reproduce import reproduce

    before = (reproduction / "error_vs_runtime.csv").read_text()
    assert reproduce(reproduction, "test") == 0
    log = capsys.readouterr().out
    assert " 0 run," in log and not any(" 1 run," in line or " 2 run," in line for line in log.splitlines())
    assert (reproduction / "error_vs_runtime.csv").read_text() == before


def test_report_has_the_stability_section(reproduction: Path) -> None:
    report = (reproduction / "report.md").read_text()
    section = report.split("## 7. Numerical stability", 1)[1].split("## 8.", 1)[0]
    rows = _rows(reproduction / "stability" / "stability.csv")
    assert {r["outcome"] for r in rows} == {"converged", "no steady state", "refused"}
    counts = {o: sum(r["outcome"] == o for r in rows) for o in ("converged", "no steady state", "refused")}
    assert "Outcomes: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())) in section
    assert "No case ended in an error" in section


def _physics(out: Path) -> dict[str, dict]:
    """Every stored case's outputs, less what depends on the machine (wall times, paths, rates)."""
    skip = (
        "wall_s",
        "total_s",
        "particle_steps_per_s",
        "case",
        "log",
        "out",
        "profiles",
        "series",
        "resumed_from_chunk",
    )
    found = {}
    for result in sorted(out.glob("**/cases/*/result.json")):
        rec = json.loads(result.read_text())
        found[str(result.parent.relative_to(out))] = {k: v for k, v in rec.get("outputs", {}).items() if k not in skip}
    return found


def test_killed_reproduction_resumes_to_the_same_numbers(reproduction: Path, tmp_path: Path) -> None:
    """SIGKILL the reproduction while its DEM sweep runs, rerun it: every case ends with the numbers of the
    uninterrupted run, nothing half-written is taken for a result."""
    import os
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "killed"
    cmd = [sys.executable, "-c", f"from pydriver.study.reproduce import reproduce; reproduce({str(out)!r}, 'test')"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    deadline = time.monotonic() + 300
    try:
        assert proc.stdout is not None
        for line in proc.stdout:  # kill once the DEM plane-shear part has started
            if "plane shear, DEM" in line or time.monotonic() > deadline:
                time.sleep(1.0)
                break
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    assert not (out / "report.md").exists()
    from pydriver.study.reproduce import reproduce

    assert reproduce(out, "test") == 0
    assert _physics(out) == _physics(reproduction)


def test_specularity_fit_recovers_known_psi_from_continuum_fake_dem(tmp_path: Path) -> None:
    """A plane-shear OpenFOAM run at Psi = 0.3, sampled on 20 slices like the DEM, must give Psi back."""
    from pydriver.foam.command import run_scene
    from pydriver.study.comparison import Profile
    from pydriver.study.reproduce import QUICK, _fit_specularity

    out = run_scene(
        "plane-shear",
        "mkt",
        {"e": 0.9, "phi_mean": 0.456, "specularity": 0.3, "kstar": 2e5, "cells": 80},
        case=tmp_path / "case",
        show_progress=False,
    )
    prof = Profile.from_continuum(out["profiles"])
    y = (np.arange(20) + 0.5) * 0.01
    fake = prof.at(y)
    dem_dir = tmp_path / "fake_dem"
    dem_dir.mkdir()
    with open(dem_dir / "profiles.csv", "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["y", "ux", "T", "phi"])
        writer.writerows(zip(fake.y, fake.u, fake.T, fake.phi))
    box = {"e": 0.9, "particles": 7500, "time": 1.0, "L": 0.2, "W": 0.1, "kstar": 2e5}
    fit = _fit_specularity({"status": "done", "params": box, "outputs": {"out": str(dem_dir), "phi_box": 0.456}}, QUICK)
    assert fit["note"] == "fitted"
    # the slip of 20 slice means extrapolated to the wall differs slightly from the true wall slip
    assert fit["dem_slip"] == pytest.approx(out["slip"], rel=0.03)
    assert fit["psi"] == pytest.approx(0.3, rel=0.06)
    assert math.isfinite(fit["bvp_slip"])


def test_report_tables_the_dem_points_beside_the_theory(reproduction: Path) -> None:
    """Each stored DEM point is a row of the report: its T* and error as stored, KT's T* as the closures
    give it at that (e, phi), the steady count; and the plane shear ran on the second wall lattice."""
    from pydriver.theory.homogeneous import simple_shear

    report = (reproduction / "report.md").read_text()
    dem = [r for r in _results(reproduction, "simple-shear-dem") if r["status"] == "done"]
    assert dem
    for r in dem:
        e, phi = r["params"]["e"], r["params"]["phi"]
        kt = simple_shear(phi, e, "kt").T_star
        row = next(line for line in report.splitlines() if line.startswith(f"| {e:g} | {phi:g} | "))
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert float(cells[2]) == pytest.approx(r["outputs"]["T_star"], rel=1e-3)
        assert float(cells[5]) == pytest.approx(kt, rel=1e-3)
        mkt = simple_shear(phi, e, "mkt", kstar=r["params"]["kstar"])
        assert cells[6] == "runaway" if not mkt.steady else float(cells[6]) == pytest.approx(mkt.T_star, rel=1e-3)
    steady = sum(bool(r["outputs"]["steady"]) for r in dem)
    assert f"{steady} of the {len(dem)} DEM points pass their steady test" in report
    assert "| square | DEM |" in report and "square wall (DEM" in report
    square = _plane_dem(reproduction, "square", main=False)
    assert square[0]["params"]["wall_lattice"] == "square"
    # the looser box runs its own shear time (plane_density_time), the others plane_time
    [looser] = [r for r in _plane_dem(reproduction, main=False)]
    assert looser["params"]["time"] == TEST.plane_density_time != TEST.plane_time == square[0]["params"]["time"]
    # every plane-shear core verdict is judged against the DEM's block error, none left without one
    assert "carries no error bar" not in report and report.count("DEM error ") >= 3


def test_kstar_map_collects_every_dem_simple_shear_case_and_renders_its_page(reproduction: Path) -> None:
    """The k* map part: its own sweep at TEST.kmap_kstars, then every finished DEM simple-shear case of the
    reproduction in the store, each row's T* the case's own result, and the page and figure rendered."""
    cases = [
        json.loads(p.read_text())
        for p in (reproduction / "sweeps").glob("simple-shear-dem*/cases/*/result.json")
        if json.loads(p.read_text()).get("status") == "done"
    ]
    rows = _rows(reproduction / "dem-simple-shear.csv")
    assert len(rows) == len(
        {
            (
                c["params"]["kstar"],
                c["params"]["e"],
                c["params"]["phi"],
                c["params"]["particles"],
                c["params"]["strain"],
            )
            for c in cases
        }
    )
    (k,) = TEST.kmap_kstars
    (row,) = [r for r in rows if float(r["kstar"]) == k]
    (kmap_case,) = list((reproduction / "sweeps" / f"simple-shear-dem-kmap-{k:g}" / "cases").glob("*/result.json"))
    assert float(row["e"]) == TEST.kmap_e[0] and float(row["phi"]) == TEST.kmap_phi[0]
    # the stiffness scan runs the same point (the same scene and numerics): the store keeps one row of the two
    same = [c["outputs"]["T_star"] for c in cases if c["params"]["kstar"] == k]
    assert json.loads(kmap_case.read_text())["outputs"]["T_star"] in same
    assert any(math.isclose(float(row["T_star"]), t, rel_tol=1e-6) for t in same)
    page = (reproduction / "kstar-map.md").read_text()
    assert "# The k* map" in page and "figures/kstar-regime-map.png" in page
    assert (reproduction / "figures" / "kstar-regime-map.png").read_bytes()[:4] == b"\x89PNG"


def test_results_page_is_rendered_from_the_runs_own_stores(reproduction: Path) -> None:
    """results.md: the page of docs/results.md, rendered from this run's own stores (out/data/); its DEM table
    at k* = 1e5 holds every DEM simple-shear case at that k*, each T* and error the case's own result."""
    from pydriver.report.results_page import PLANE_STORE, SIMPLE_STORE

    page = (reproduction / "results.md").read_text()
    assert page.startswith("# When MKT helps") and "do not edit by hand" in page
    assert (reproduction / "data" / SIMPLE_STORE).is_file()
    plane = [r for r in _results(reproduction, "plane-shear-dem") if r["status"] == "done"]
    if (reproduction / "data" / PLANE_STORE).is_file():
        assert len(_rows(reproduction / "data" / PLANE_STORE)) == len(plane)
    table = page.split("## The DEM simple shear at k* = 1e5", 1)[1].split("\n## ", 1)[0]
    lines = [line for line in table.splitlines() if line.startswith("| ") and not line.startswith("| e |")]
    cases = [
        json.loads(p.read_text())
        for p in (reproduction / "sweeps").glob("simple-shear-dem*/cases/*/result.json")
        if json.loads(p.read_text()).get("status") == "done" and json.loads(p.read_text())["params"]["kstar"] == 1e5
    ]
    points = {
        (c["params"]["e"], c["params"]["phi"], c["params"]["particles"], c["params"]["strain"]): c["outputs"]
        for c in cases
    }
    assert cases and len(lines) == len(points)
    for line in lines:
        cells = [c.strip() for c in line.strip("|").split("|")]
        o = points[(float(cells[0]), float(cells[1]), int(cells[2]), float(cells[3]))]
        assert float(cells[4]) == pytest.approx(o["T_star"], rel=5e-4)
        assert float(cells[5]) == pytest.approx(o["T_star_err"], rel=5e-2)
        assert cells[6] == ("yes" if o["steady"] else "no")


def test_report_collect_fills_both_stores_as_the_reproduction_did(
    reproduction: Path, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    """`pydriver report collect` of the run's DEM sweeps: the simple-shear store at --to and the plane-shear
    store beside it, row for row those the reproduction collected into out/data/."""
    from pydriver.cli import main
    from pydriver.report.results_page import PLANE_STORE, SIMPLE_STORE

    sweeps = sorted(str(p) for p in (reproduction / "sweeps").glob("*-dem*") if (p / "cases").is_dir())
    to = tmp_path / "data" / SIMPLE_STORE
    assert main(["report", "collect", *sweeps, "--to", str(to)]) == 0
    assert _rows(to) == _rows(reproduction / "data" / SIMPLE_STORE)
    if (reproduction / "data" / PLANE_STORE).is_file():
        assert _rows(tmp_path / "data" / PLANE_STORE) == _rows(reproduction / "data" / PLANE_STORE)
        assert f"{tmp_path / 'data' / PLANE_STORE}:" in capsys.readouterr().out
