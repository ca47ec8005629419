"""The results page (pydriver.report.results_page): rendered from a small synthetic data folder whose DEM T*
are real theory values (KT's, scaled), it has every section in order, its DEM table repeats the stored
numbers, its claim verdicts are the claim functions' words (and flip with a row's T*), the same stores give
the same bytes, and a folder without a plane-shear store says so in one line. Also the k* map's off-grid
rows (kstar_map.grid_split) and the `pydriver report results | calibrated` commands."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest

from pydriver.report import kstar_map as km
from pydriver.report import readings
from pydriver.report import results_page as rp
from pydriver.theory.homogeneous import simple_shear

SECTIONS = [
    "# When MKT helps: the paper's claims against the stored runs",
    "## The paper's claims, one by one",
    "## The k* map: where MKT helps",
    "## Plane shear between bumpy walls",
    "## The MKT validity map at k* = 1e5",
    "## The DEM simple shear at k* = 1e5",
    "## The calibrated closures, held out",
    "## What this says",
    "## Provenance",
]


def _row(kstar: float, e: float, phi: float, scale: float = 1.0, **changes: Any) -> dict[str, Any]:
    """A stored run whose T* is KT's times scale (a real theory value), error 1 %."""
    T = float(simple_shear(phi, e, "kt").T_star) * scale
    row = {
        "kstar": kstar,
        "e": e,
        "phi": phi,
        "particles": 2000,
        "strain": 100.0,
        "T_star": T,
        "T_star_err": 0.01 * T,
        "steady": True,
        "trend_rel": 0.001,
        "tc_ratio": 1.0 + phi / 4,
        "elastic_fraction": phi / 10,
        "commit": "abc1234",
        "date": "2026-12-20",
        "units": "reduced (d = 1, rho = 1, gammadot = 1)",
        "source": "synthetic",
    }
    return {**row, **changes}


def _rows(dilute_scale: float = 1.0) -> list[dict[str, Any]]:
    rows = [_row(1e5, 0.9, phi, dilute_scale) for phi in (0.2, 0.3, 0.4)]
    rows += [_row(1e5, 0.9, phi, 1.15) for phi in (0.5, 0.55, 0.57)]
    rows += [_row(1e6, 0.9, phi, 1.1, date="2026-12-24", commit="def5678") for phi in (0.5, 0.57)]
    return rows


def _data(folder: Path, rows: list[dict[str, Any]]) -> Path:
    km.write_store(folder / rp.SIMPLE_STORE, rows)
    return folder


@pytest.fixture(scope="module")
def page(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    root = tmp_path_factory.mktemp("results")
    data = _data(root / "data", _rows())
    out = rp.render(data, root / "results.md")
    return root, out.read_text()


def test_the_page_has_every_section_in_order(page: tuple[Path, str]) -> None:
    root, text = page
    at = [text.index(s) for s in SECTIONS]
    assert at == sorted(at)
    assert "do not edit by hand" in text and "pydriver report results --data" in text
    assert "dated 2026-12-20 to 2026-12-24" in text and "abc1234, def5678" in text
    # the regime figure, linked relatively, written beside the page
    assert "![regime map](figures/results-regime-map.png)" in text
    assert (root / "figures" / rp.FIGURE).read_bytes()[:4] == b"\x89PNG"
    # the k* map's per-e threshold and counts, the provenance's groups
    assert "| e | threshold k* | reading |" in text and "Verdicts over the" in text
    assert "| dem-simple-shear.csv | 6 | 1e5 | abc1234 | 2026-12-20 |" in text


def test_the_dem_table_repeats_the_stored_numbers(page: tuple[Path, str]) -> None:
    _, text = page
    section = text.split("## The DEM simple shear at k* = 1e5", 1)[1].split("\n## ", 1)[0]
    lines = [line for line in section.splitlines() if line.startswith("| 0.9 |")]
    stored = [r for r in _rows() if r["kstar"] == 1e5]
    assert len(lines) == len(stored)
    for line, row in zip(lines, sorted(stored, key=lambda r: r["phi"])):
        cells = [c.strip() for c in line.strip("|").split("|")]
        assert float(cells[1]) == row["phi"] and int(cells[2]) == 2000
        assert float(cells[4]) == pytest.approx(row["T_star"], rel=5e-4)
        assert float(cells[5]) == pytest.approx(row["T_star_err"], rel=5e-2)
        assert cells[6] == "yes" and cells[12] == row["date"]
        kt, mkt, ekt = km.theory_at(1e5, 0.9, row["phi"])
        assert float(cells[7]) == pytest.approx(kt, rel=5e-4)
        assert cells[8] == "runaway" if mkt is None else float(cells[8]) == pytest.approx(mkt, rel=5e-4)
        assert float(cells[10]) == pytest.approx(row["tc_ratio"], abs=5e-4)
        assert float(cells[11]) == pytest.approx(row["elastic_fraction"], abs=5e-4)


def _verdict(text: str, claim: str) -> str:
    """The verdict cell of the claim table's row for `claim` (cells split at unescaped bars)."""
    row = next(line for line in text.splitlines() if line.startswith(f"| {claim} |"))
    return re.split(r"(?<!\\)\|", row)[2].strip().strip("*")


def test_the_claim_verdicts_are_the_claim_functions_and_flip_with_the_numbers(
    page: tuple[Path, str], tmp_path: Path
) -> None:
    _, text = page
    for claim in rp.simple_claims(_rows()):
        assert _verdict(text, rp._cell(claim.claim)) == rp._cell(claim.verdict)
    # KT exactly at the DEM below phi = 0.4; then the DEM 30 % colder there: the verdict flips
    if not hasattr(readings, "claim_kt_dilute"):
        pytest.skip("readings.claim_kt_dilute is not in this checkout yet")
    before = readings.claim_kt_dilute(_rows(), kstar=1e5)
    after = readings.claim_kt_dilute(_rows(0.7), kstar=1e5)
    assert before.support == "confirmed" and after.support == "refuted" and before.verdict != after.verdict
    flipped = rp.render(_data(tmp_path / "data", _rows(0.7)), tmp_path / "results.md").read_text()
    assert _verdict(text, rp._cell(before.claim)) == rp._cell(before.verdict)
    assert _verdict(flipped, rp._cell(after.claim)) == rp._cell(after.verdict)


def test_the_same_stores_give_the_same_bytes(page: tuple[Path, str]) -> None:
    root, text = page
    figure = (root / "figures" / rp.FIGURE).read_bytes()
    (root / "figures" / rp.FIGURE).unlink()
    assert rp.render(root / "data", root / "results.md").read_text() == text
    assert (root / "figures" / rp.FIGURE).read_bytes() == figure


def test_no_plane_store_is_one_line(page: tuple[Path, str]) -> None:
    _, text = page
    section = text.split("## Plane shear between bumpy walls", 1)[1].split("\n## ", 1)[0]
    assert [line for line in section.splitlines() if line] == [
        f"No plane-shear runs are stored (`{rp.PLANE_STORE}` is not in the data folder)."
    ]


def test_the_k_star_map_row_is_the_map_claim(page: tuple[Path, str]) -> None:
    _, text = page
    points, _ = km.grid_split(km.map_points(_rows()))
    claim = km.map_claim(km.thresholds_per_e(points))
    assert _verdict(text, rp._cell(claim.claim)) == claim.verdict


def test_the_k_star_map_judges_only_its_grid() -> None:
    """An off-grid run (e = 0.8 is not on the grid; neither is k* = 5e4) changes neither the threshold nor the
    counts, and is tabled apart."""
    grid = {1e6: ((0.9,), (0.5, 0.57))}
    rows = [_row(1e6, 0.9, 0.5), _row(1e6, 0.9, 0.57)]
    extra = [_row(1e6, 0.8, 0.5, 1.5), _row(5e4, 0.9, 0.5, 1.5)]
    base, _ = km.render_page(rows, "d.csv", "f.png", "cmd", grid=grid)
    text, points = km.render_page(rows + extra, "d.csv", "f.png", "cmd", grid=grid)
    assert len(points) == 2 and "2 run(s) of that size lie off the grid and are left out of the map" in text
    section = text.split("## Stored runs off the grid", 1)[1]
    assert "### k* = 5e4 (off the grid)" in section and "| 0.8 | 0.5 |" in section
    head = text.split("## The regime map", 1)[0]
    assert head.split("Over the", 1)[1] == base.split("## The regime map", 1)[0].split("Over the", 1)[1]
    all_points = km.map_points(rows + extra)
    assert km.thresholds_per_e(all_points, grid) == km.thresholds_per_e(km.map_points(rows), grid)
    assert km.verdict_counts(km.grid_split(all_points, grid)[0]) == km.verdict_counts(km.map_points(rows))


def test_bad_data_folder_is_refused_by_name(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="--data .*no such folder"):
        rp.render(tmp_path / "nowhere", tmp_path / "page.md")
    (tmp_path / "empty").mkdir()
    with pytest.raises(ValueError, match="no dem-simple-shear.csv"):
        rp.render(tmp_path / "empty", tmp_path / "page.md")


def test_cli_results_and_calibrated(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    from pydriver.cli import main

    assert main(["report", "results", "--data", str(tmp_path / "nowhere"), "--to", str(tmp_path / "p.md")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--data" in err[0] and "Traceback" not in err[0]
    assert main(["report", "calibrated", "--data", str(tmp_path / "none.csv"), "--to", str(tmp_path / "c.md")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--data" in err[0]
    data = _data(tmp_path / "data", _rows())
    page = tmp_path / "docs" / "results.md"
    assert main(["report", "results", "--data", str(data), "--to", str(page), "--no-plane-models"]) == 0
    assert "# When MKT helps" in page.read_text() and "--no-plane-models" in page.read_text()
    assert main(["report", "calibrated", "--data", str(data / rp.SIMPLE_STORE), "--to", str(tmp_path / "c.md")]) == 0
    assert "# Calibrated contact closures" in (tmp_path / "c.md").read_text()


def _plane_row(**changes: Any) -> dict[str, Any]:
    """One stored plane-shear box: the paper's e = 0.9 box at its 2026-12-18 numbers (docs/results.md of then)."""
    row = {
        "e": 0.9,
        "phi_mean": 0.456,
        "wall": "staggered",
        "particles": 7500,
        "L": 0.2,
        "W": 0.1,
        "H": 0.2,
        "U": 0.2,
        "d": 0.008,
        "rho": 2700.0,
        "kstar": 2e5,
        "time": 360.0,
        "t_avg0": 180.0,
        "phi_core": 0.588,
        "T_core": 8.36e-6,
        "T_core_err": 0.10e-6,
        "T_core_drift": 0.28e-6,
        "steady": False,
        "slip": 0.0343,
        "slip_err": 0.0005,
        "core": "H/2-interp",
        "commit": "3c41dae",
        "date": "2026-12-18",
        "units": "SI",
        "source": "plane-shear-dem/box",
    }
    return {**row, **changes}


def test_a_stored_plane_box_is_tabled_and_dated(tmp_path: Path) -> None:
    store = pytest.importorskip("pydriver.report.plane_shear_store")
    data = _data(tmp_path / "data", _rows())
    store.write_store(data / rp.PLANE_STORE, [_plane_row()])
    text = rp.render(data, tmp_path / "results.md", plane_models=False).read_text()
    section = text.split("## Plane shear between bumpy walls", 1)[1].split("\n## ", 1)[0]
    assert "1 stored DEM box(es)" in section and "`H/2-interp`" in section and "--no-plane-models" in section
    box = next(line for line in section.splitlines() if line.startswith("| 0.9 | 0.456 | staggered |"))
    assert "| no |" in box and "0.588" in box and "undecided (not fitted: --no-plane-models)" in box
    assert "1 DEM plane shear" in text and "| dem-plane-shear.csv | 1 | 2e5 | 3c41dae | 2026-12-18 |" in text
    # the plane-shear claims are rows of the claim table, undecided without the models
    for claim in store.plane_claims(rp.load(data, plane_models=False).boxes):
        assert _verdict(text, rp._cell(claim.claim)) == rp._cell(claim.verdict)


def test_cli_collect_makes_no_plane_store_without_plane_cases(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    import json

    from pydriver.cli import main

    case = tmp_path / "sweep" / "cases" / "a"
    case.mkdir(parents=True)
    record = {
        "scene": "simple-shear",
        "model": "dem",
        "status": "done",
        "case_id": "a",
        "identity": "id-a",
        "params": {"e": 0.9, "kstar": 1e5, "particles": 2000, "phi": 0.5, "strain": 100.0},
        "outputs": {"T_star": 0.94, "T_star_err": 0.004, "steady": True, "tc_ratio": 1.03},
    }
    (case / "result.json").write_text(json.dumps(record))
    to = tmp_path / "data" / rp.SIMPLE_STORE
    assert main(["report", "collect", str(tmp_path / "sweep"), "--to", str(to)]) == 0
    assert "1 added" in capsys.readouterr().out
    assert to.is_file() and not (to.parent / rp.PLANE_STORE).exists()
    assert main(["report", "collect", str(tmp_path / "nowhere"), "--to", str(to)]) == 2  # bad input
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
