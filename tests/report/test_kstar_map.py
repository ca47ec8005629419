"""The k* map: the store's collect is idempotent and merges by identity or point; every sentence of the page
flips when its numbers cross the line it is drawn at; missing grid points are listed, never skipped.

The numbers are made up on purpose, one set on each side of each verdict."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from pydriver.report import kstar_map as km


# ------------------------------------------------------------------ one point
@pytest.mark.parametrize(
    "sigma, kt, mkt, ekt, want",
    [
        (0.01, 0.80, 1.05, 0.80, "MKT closer"),  # DEM 1.0: MKT 5 % hot, KT 20 % cold, midpoint 0.925
        (0.01, 0.95, 1.30, 0.95, "KT closer"),  # midpoint 1.125: the DEM on KT's side
        (0.01, 0.95, 1.30, 0.99, "EKT closest"),  # EKT beyond 2 sigma closer than both
        (0.01, 0.95, 1.30, 1.06, "KT closer"),  # EKT and KT straddle the DEM, not told apart: no "closest"
        (0.05, 0.90, 1.14, 0.90, "not told apart"),  # straddling: midpoint 1.02, within 2 x 0.05
        (0.005, 0.90, 1.14, 0.90, "KT closer"),  # the same, the DEM sharper: midpoint 4 sigma off
        (0.01, 0.90, None, 0.90, "MKT runs away"),  # no steady state: counts against MKT
        (None, 0.90, 1.05, 0.90, "undecided"),  # no DEM error bar
    ],
)
def test_point_verdict_flips(sigma, kt, mkt, ekt, want) -> None:
    assert km.verdict(1.0, sigma, kt, mkt, ekt) == want


def test_within_two_sigma() -> None:
    assert km.within(1.0, 0.01, 1.019) is True and km.within(1.0, 0.01, 0.981) is True
    assert km.within(1.0, 0.01, 1.021) is False and km.within(1.0, 0.01, None) is False
    assert km.within(1.0, None, 1.0) is None


def test_map_point_judges_an_unsteady_run_against_its_drift() -> None:
    row = {
        "kstar": 1e6,
        "e": 0.9,
        "phi": 0.5,
        "T_star": 2.0,
        "T_star_err": 0.002,
        "steady": False,
        "trend_rel": -0.03,
        "tc_ratio": 1.01,
    }
    theory = lambda k, e, phi: (1.6, 2.05, 1.6)  # noqa: E731
    p = km.map_point(row, theory=theory)
    assert p.sigma == pytest.approx(0.06)  # 3 % of 2.0, larger than the block error
    assert p.verdict == "MKT closer" and p.mkt_within is True  # 0.05 off, within 2 x 0.06
    steady = km.map_point(dict(row, steady=True), theory=theory)
    assert steady.sigma == pytest.approx(0.002) and steady.mkt_within is False
    unknown = km.map_point(dict(row, trend_rel=None), theory=theory)
    assert unknown.verdict == "undecided" and unknown.mkt_within is None


def test_theory_at_uses_mkt_with_the_dems_contact_time() -> None:
    from pydriver.theory.homogeneous import simple_shear

    kt, mkt, ekt = km.theory_at(1e6, 0.9, 0.5)
    assert kt == simple_shear(0.5, 0.9, "kt").T_star and ekt == simple_shear(0.5, 0.9, "ekt").T_star
    assert mkt == simple_shear(0.5, 0.9, "mkt", kstar=1e6).T_star
    assert km.theory_at(2e4, 0.99, 0.6)[1] is None  # a thermal runaway: None


# ------------------------------------------------------------------ the sentences
GRID_PHIS = {1e5: (0.4, 0.5, 0.57, 0.6), 1e6: (0.4, 0.5, 0.57, 0.6), 1e7: (0.5, 0.57)}


def test_threshold_reading_flips() -> None:
    ok = {0.4: True, 0.5: True, 0.57: True}
    bad = {0.4: True, 0.5: False, 0.57: True}
    text = km.threshold_reading(0.9, {1e5: bad, 1e6: ok, 1e7: {0.5: True, 0.57: True}}, GRID_PHIS)
    assert text.startswith("e = 0.9: from k* = 1e6:") and "at k* = 1e6, 1e7;" in text
    assert "at k* = 1e5 it is outside 2 sigma of the DEM at phi = 0.5." in text
    # holding everywhere: the softest k*, with nothing below
    text = km.threshold_reading(0.9, {1e5: ok, 1e6: ok, 1e7: {0.5: True, 0.57: True}}, GRID_PHIS)
    assert (
        text == "e = 0.9: from k* = 1e5: MKT is within 2 sigma of the DEM at every phi <= 0.57 at k* = 1e5, 1e6, 1e7."
    )
    # the stiffest fails: none in the range, however well the softer do
    text = km.threshold_reading(0.9, {1e5: ok, 1e6: ok, 1e7: {0.5: False, 0.57: True}}, GRID_PHIS)
    assert (
        text == "e = 0.9: none in the range: at the stiffest k* = 1e7 MKT is outside 2 sigma of the DEM at phi = 0.5."
    )
    # with the deviations said
    text = km.threshold_reading(0.9, {1e7: {0.5: False, 0.57: True}}, GRID_PHIS, {1e7: {0.5: "-2.5% against 0.4%"}})
    assert text.endswith("outside 2 sigma of the DEM at phi = 0.5 (-2.5% against 0.4%).")
    # the stiffest missing a point: not decided, never silently dropped
    text = km.threshold_reading(0.9, {1e5: ok, 1e6: ok, 1e7: {0.5: True}}, GRID_PHIS)
    assert (
        "not decided yet: at the stiffest k* = 1e7 the DEM point is missing or without an error bar at phi = 0.57"
        in text
    )
    # a softer k* missing a point below a holding one: the threshold may be lower
    text = km.threshold_reading(0.9, {1e5: {0.4: True}, 1e6: ok, 1e7: {0.5: True, 0.57: None}}, GRID_PHIS)
    assert "not decided yet" in text and "phi = 0.57" in text
    text = km.threshold_reading(0.9, {1e5: {0.4: True}, 1e6: ok, 1e7: {0.5: True, 0.57: True}}, GRID_PHIS)
    assert (
        "from k* = 1e6" in text
        and "at k* = 1e5 the DEM point is missing or without an error bar at phi = 0.5, 0.57, so the threshold may "
        "be lower"
        in text
    )
    # phi above 0.57 never counts
    text = km.threshold_reading(0.9, {1e7: {0.5: True, 0.57: True, 0.6: False}}, {1e7: (0.5, 0.57, 0.6)})
    assert "from k* = 1e7" in text
    assert "no k* with points" in km.threshold_reading(0.9, {}, {})


def test_claim_reading_flips() -> None:
    assert km.threshold(0.9, {1e7: {0.5: True, 0.57: True}}, {1e7: (0.5, 0.57)})[0] == "holds"
    assert km.threshold(0.9, {1e7: {0.5: False, 0.57: True}}, {1e7: (0.5, 0.57)})[0] == "none"
    assert km.threshold(0.9, {1e7: {0.5: True}}, {1e7: (0.5, 0.57)})[0] == "open"
    assert "holds in the map at e = 0.9" in km.claim_reading({0.9: "holds", 0.7: "none"})
    text = km.claim_reading({0.7: "none", 0.99: "open"})
    assert "holds nowhere in the map; undecided at e = 0.99 until the missing points are run." in text
    assert km.claim_reading({0.7: "none"}).endswith("holds nowhere in the map.")


def _p(kstar, phi, verdict_args, tc=1.0):
    sigma, kt, mkt, ekt = verdict_args
    return km.MapPoint(kstar, 0.9, phi, 1.0, sigma, True, tc, kt, mkt, ekt, {})


MKT_BETTER = (0.01, 0.80, 1.05, 0.80)
KT_BETTER = (0.01, 0.95, 1.30, 0.95)


def test_boundary_reading_and_segments_follow_the_verdicts() -> None:
    pts = [_p(1e6, 0.4, KT_BETTER), _p(1e6, 0.5, MKT_BETTER), _p(1e6, 0.57, KT_BETTER), _p(1e5, 0.5, KT_BETTER)]
    text = km.boundary_reading(0.9, pts)
    assert "at k* = 1e5 nowhere" in text and "at k* = 1e6 at phi = 0.5 (not above: from phi = 0.57 it is not)" in text
    grid = {1e5: ((0.9,), (0.4, 0.5, 0.57)), 1e6: ((0.9,), (0.4, 0.5, 0.57))}
    segs = km.boundary_segments(pts, grid)
    # between (1e6, 0.4) and (1e6, 0.5), (1e6, 0.5) and (1e6, 0.57), and (1e5, 0.5) and (1e6, 0.5); none to
    # the missing (1e5, 0.4) and (1e5, 0.57)
    horizontal = sorted(round(ys[0], 4) for xs, ys in segs if ys[0] == ys[1])
    vertical = [xs[0] for xs, ys in segs if xs[0] == xs[1]]
    assert horizontal == [0.45, 0.535] and vertical == [pytest.approx(10**5.5)]
    # all MKT-better: no boundary
    assert km.boundary_segments([_p(1e6, 0.5, MKT_BETTER), _p(1e6, 0.57, MKT_BETTER)], grid) == []
    # an EKT-closest point where MKT also beats KT counts as MKT better
    ekt = (0.01, 0.80, 1.05, 1.0)
    assert km.verdict(1.0, *ekt) == "EKT closest"
    assert "at k* = 1e6 at phi = 0.5" in km.boundary_reading(0.9, [_p(1e6, 0.5, ekt)])


# ------------------------------------------------------------------ the store and collect
def _case(
    root: Path, name: str, *, kstar=1e6, e=0.9, phi=0.5, T=1.0, status="done", model="dem", identity="abc123"
) -> Path:
    case = root / "cases" / name
    case.mkdir(parents=True)
    record = {
        "scene": "simple-shear",
        "model": model,
        "status": status,
        "case_id": name,
        "identity": identity,
        "params": {"e": e, "kstar": kstar, "particles": 2000, "phi": phi, "strain": 100.0},
        "outputs": {
            "T_star": T,
            "T_star_err": 0.004,
            "p_star": 6.8,
            "p_star_err": 0.1,
            "tau_star": 2.1,
            "tau_star_err": 0.05,
            "tc_ratio": 1.008,
            "elastic_fraction": 0.01,
            "steady": True,
            "steady_detail": {"trend_rel": -0.007},
        },
    }
    (case / "result.json").write_text(json.dumps(record))
    (case / "metadata.json").write_text(json.dumps({"params": {"d": 0.008, "rho": 2700.0, "gammadot": 1.0}}))
    return case


def test_a_run_and_the_copy_another_sweep_reused_make_one_row_credited_where_it_ran(tmp_path: Path) -> None:
    """A sweep that reused a sibling's case holds a copy (sweeps.reuse_finished): collected with the original,
    it is the same row, not a replacement, and the row's source is the sweep that ran it, in either order."""
    import shutil

    from pydriver.study import sweeps

    ran = _case(tmp_path / "grid", "a", identity="id-a")
    copy = tmp_path / "scan" / "cases" / "a"
    shutil.copytree(ran, copy)
    sweeps._relocate_copy(copy, ran, copy)  # as reuse_finished makes it
    assert json.loads((copy / "result.json").read_text())["reused_from"] == str(ran)
    for order in ([tmp_path / "grid", tmp_path / "scan"], [tmp_path / "scan", tmp_path / "grid"]):
        store = tmp_path / f"store-{order[0].name}.csv"
        assert km.collect(order, store) == {"added": 1, "replaced": 0, "unchanged": 1, "skipped": 0}
        (row,) = km.read_store(store)
        assert row["source"] == "grid/a" and row["date"] == km.run_row(ran)["date"]


def test_collect_is_idempotent_and_merges_by_identity_or_point(tmp_path: Path) -> None:
    sweep = tmp_path / "out"
    _case(sweep, "a", phi=0.5, identity="id-a")
    _case(sweep, "b", phi=0.57, identity="id-b", status="failed")  # unfinished: skipped
    _case(sweep, "c", phi=0.4, identity="id-c", model="kt")  # not a DEM run: skipped
    (sweep / "cases" / "d.partial").mkdir()  # running: no result.json
    store = tmp_path / "data" / "runs.csv"
    # a stored row of the same point without identity (a seeded run) is replaced by the collected one
    km.write_store(
        store,
        [
            {
                "kstar": 1e6,
                "e": 0.9,
                "phi": 0.5,
                "particles": 2000,
                "strain": 100.0,
                "T_star": 0.93,
                "T_star_err": 0.004,
                "steady": True,
                "commit": "2210e10",
                "date": "2026-12-20",
            },
            {
                "kstar": 2e4,
                "e": 0.9,
                "phi": 0.5,
                "particles": 2000,
                "strain": 100.0,
                "T_star": 0.94,
                "T_star_err": 0.004,
                "steady": True,
                "commit": "2210e10",
                "date": "2026-12-20",
            },
        ],
    )
    counts = km.collect([sweep], store, commit="b4f12fb")
    assert counts == {"added": 0, "replaced": 1, "unchanged": 0, "skipped": 2}
    rows = km.read_store(store)
    assert len(rows) == 2
    row = next(r for r in rows if r["kstar"] == 1e6)
    assert row["identity"] == "id-a" and row["commit"] == "b4f12fb" and row["T_star"] == 1.0
    assert row["trend_rel"] == -0.007 and row["units"].startswith("SI (d = 0.008 m") and row["steady"] is True
    first = store.read_bytes()
    mtime = os.stat(store).st_mtime_ns
    assert km.collect([sweep], store, commit="b4f12fb") == {"added": 0, "replaced": 0, "unchanged": 1, "skipped": 2}
    assert store.read_bytes() == first and os.stat(store).st_mtime_ns == mtime  # not even rewritten
    # a rerun of the same identity replaces its row; a new identity at another point is added
    (sweep / "cases" / "a" / "result.json").unlink()
    import shutil

    shutil.rmtree(sweep / "cases" / "a")
    _case(sweep, "a", phi=0.5, identity="id-a", T=1.01)
    _case(sweep, "e", phi=0.55, identity="id-e")
    assert km.collect([sweep], store, commit="b4f12fb") == {"added": 1, "replaced": 1, "unchanged": 0, "skipped": 2}
    assert [r["T_star"] for r in km.read_store(store) if r["kstar"] == 1e6] == [1.01, 1.0]  # sorted by phi
    with pytest.raises(ValueError, match="nowhere'?: no such sweep output folder"):
        km.collect([tmp_path / "nowhere"], store)


# ------------------------------------------------------------------ the page
def _row(kstar, e, phi, T=1.0, err=0.004, tc=1.01, commit="c1", date="2026-12-20"):
    return {
        "kstar": kstar,
        "e": e,
        "phi": phi,
        "particles": 2000,
        "strain": 100.0,
        "T_star": T,
        "T_star_err": err,
        "steady": True,
        "trend_rel": 0.001,
        "tc_ratio": tc,
        "commit": commit,
        "date": date,
        "units": "reduced (d = 1, rho = 1, gammadot = 1)",
        "source": "somewhere",
    }


def test_page_lists_missing_points_and_says_where_the_data_came_from(tmp_path: Path) -> None:
    grid = {1e6: ((0.9,), (0.5, 0.57)), 1e7: ((0.9,), (0.5, 0.57))}
    rows = [
        _row(1e6, 0.9, 0.5),
        _row(1e6, 0.9, 0.57, date="2026-12-24", commit="c2"),
        _row(1e7, 0.9, 0.5),
        dict(_row(1e6, 0.9, 0.5), particles=500),
    ]  # another size: stored, not on the map
    theory = lambda k, e, phi: (0.9, 1.0 if k == 1e7 else 1.003, 0.9)  # noqa: E731
    text, points = km.render_page(rows, "data/x.csv", "figures/y.png", "pydriver report kmap", theory, grid)
    assert len(points) == 3
    assert "Data as of 2026-12-24: 4 stored run(s), 3 on the map's grid size" in text
    assert "the grid has 4 points, 3 of them run and 1 still missing" in text
    assert "- k* = 1e7: (e = 0.9, phi = 0.57)" in text
    assert "| 3 | c1 | 2026-12-20 |" in text and "| 1 | c2 | 2026-12-24 |" in text
    assert "not decided yet: at the stiffest k* = 1e7" in text and "![regime map](figures/y.png)" in text
    # the last point in: the threshold is decided, and nothing is missing
    rows.append(_row(1e7, 0.9, 0.57))
    text, _ = km.render_page(rows, "data/x.csv", "figures/y.png", "pydriver report kmap", theory, grid)
    assert "None: every grid point is stored." in text
    assert "- e = 0.9: from k* = 1e6: MKT is within 2 sigma" in text
    assert "holds in the map at e = 0.9" in text
    png = tmp_path / "fig" / "map.png"
    km.regime_figure(km.map_points(rows, theory), png, grid)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_cli_collects_and_renders(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    from pydriver.cli import main

    sweep = tmp_path / "out"
    _case(sweep, "a", phi=0.5, identity="id-a", T=0.93)
    store, page = tmp_path / "docs" / "data" / "runs.csv", tmp_path / "docs" / "map.md"
    assert main(["report", "collect", str(sweep), "--to", str(store), "--commit", "abc"]) == 0
    assert "1 added" in capsys.readouterr().out
    assert main(["report", "kmap", "--data", str(store), "--to", str(page)]) == 0
    text = page.read_text()
    assert "k* = 1e6" in text and "(e = 0.99, phi = 0.6)" in text  # the rest of the grid: missing
    assert (tmp_path / "docs" / "figures" / "kstar-regime-map.png").is_file()
    assert (
        main(["report", "kmap", "--data", str(tmp_path / "none.csv"), "--to", str(page)]) == 2
    )  # bad input, named (tests/cli/test_hostile_input.py)
