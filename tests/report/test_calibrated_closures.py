"""The calibrated-closures page: the fit recovers known constants, never sees a held-out row, and its
verdict words follow the numbers (pydriver.report.calibrated_closures)."""

import datetime as dt
from dataclasses import replace
from pathlib import Path

import pytest

from pydriver.report import calibrated_closures as cc
from pydriver.report import kstar_map
from pydriver.report.readings import Core
from pydriver.theory import calibrated

DATA = Path(__file__).resolve().parents[2] / "docs" / "data" / "dem-simple-shear.csv"
GRID = [(e, phi) for e in (0.7, 0.9, 0.95, 0.99) for phi in (0.4, 0.5, 0.55, 0.57)]


def synthetic(variant, constants, kstar=1e5):
    pts = []
    for e, phi in GRID:
        T = calibrated.t_star(variant, phi, e, kstar, constants)
        if T is None:  # a runaway: no synthetic DEM value there
            continue
        pts.append(cc.Point(kstar, e, phi, T, 0.01 * T, True))
    assert len(pts) >= 10
    return pts


@pytest.mark.parametrize("variant, constants", [("tdem", (0.4,)), ("shear", (0.0018, 0.3))])
def test_fit_recovers_known_constants(variant, constants):
    f = cc.fit(variant, synthetic(variant, constants))
    assert f.constants == pytest.approx(constants, rel=1e-5)
    assert f.chi2 < 1e-8


def test_split_is_by_kstar():
    train, held = cc.split(cc.read_points(DATA))
    assert train and held
    assert {p.kstar for p in train} == {1e5}
    assert 1e5 not in {p.kstar for p in held}


def test_changing_a_held_out_row_does_not_change_the_fit(tmp_path):
    text = DATA.read_text().splitlines()
    header = text[0].split(",")
    col_k, col_t = header.index("kstar"), header.index("T_star")
    changed = []
    for line in text:
        cells = line.split(",")
        if cells[0] != "kstar" and float(cells[col_k]) != 1e5:
            cells[col_t] = str(float(cells[col_t]) * 3.0)  # every held-out T* tripled
        changed.append(",".join(cells))
    other = tmp_path / "changed.csv"
    other.write_text("\n".join(changed) + "\n")
    a, b = cc.read_points(DATA), cc.read_points(other)
    assert [p.T for p in a if p.kstar != 1e5] != [p.T for p in b if p.kstar != 1e5]
    for v in calibrated.VARIANTS:
        assert cc.fit(v, cc.split(a)[0]).constants == cc.fit(v, cc.split(b)[0]).constants


def test_pairwise_and_standing_words():
    p = cc.Point(1e6, 0.9, 0.5, 1.0, 0.01, True)
    models = {"KT": 0.9, "MKT": 1.01, "EKT": None}
    assert cc.pairwise(p, models, "MKT", "KT") == "closer"
    assert cc.pairwise(p, models, "KT", "MKT") == "worse"
    assert cc.pairwise(p, models, "KT", "EKT") == "closer"  # a runaway is the further
    assert cc.standing(p, models, "MKT") == "closest"
    assert cc.standing(p, models, "KT") == "worse"
    models["KT"] = 0.995  # straddling within 2 sigma of the midpoint
    assert cc.pairwise(p, models, "MKT", "KT") == "not told apart"
    assert cc.standing(p, models, "MKT") == "not told apart"


def _fit(variant, name_constants):
    return cc.Fit(variant, name_constants, 0.0, 1)


def test_conclusion_flips():
    fits = [_fit("tdem", (1.0,)), _fit("shear", (0.002, 0.0))]
    rm = {calibrated.NAMES[f.variant]: (0.1, 10, 0) for f in fits}
    win, lose = cc.Score(5, 1, 2, 0), cc.Score(2, 1, 5, 0)
    scores = {(calibrated.NAMES[f.variant], b): lose for f in fits for b in cc.BASELINES}
    assert cc.conclusion(fits, scores, rm).startswith("No calibrated candidate beats both KT and EKT")
    name = calibrated.NAMES["shear"]
    scores[(name, "KT")] = win
    assert cc.conclusion(fits, scores, rm).startswith("No calibrated candidate")
    scores[(name, "EKT")] = win
    assert cc.conclusion(fits, scores, rm).startswith(f"On the held-out set, {name} beats both KT and EKT")


def test_cooling_reading_flips():
    assert "extra heating" in cc.cooling_reading(_fit("shear", (0.002, -0.1)))
    assert "unused" in cc.cooling_reading(_fit("shear", (0.002, 0.0)))
    assert "cools below KT" in cc.cooling_reading(_fit("shear", (0.002, 0.2)))


def test_page_renders_dated_and_names_the_sets(tmp_path):
    to = tmp_path / "page.md"
    page = cc.render(DATA, to, today=dt.date(2026, 12, 24))
    assert to.read_text() == page
    assert "Rendered on 2026-12-24" in page
    train, held = cc.split(cc.read_points(DATA))
    assert f"Training set: the {len(train)} run(s) at k* = 1e5" in page
    assert f"Held-out set: the {len(held)} run(s)" in page
    assert ", ".join(cc._k(k) for k in sorted({p.kstar for p in held})) in page
    assert "no plane-shear store was given" in page  # no --plane: the plane-shear cores are not judged
    assert "No plane-shear DEM box was given" in page
    assert "pydriver.theory.calibrated.FITTED) are this fit's" in page
    for name in calibrated.NAMES.values():
        assert "calibrated" in name and name in page


def test_point_with_no_error_is_left_out_of_the_fit():
    pts = synthetic("tdem", (0.4,))
    bad = [replace(pts[0], T=100.0, sigma=None)] + pts[1:]
    assert cc.fit("tdem", bad).constants == pytest.approx((0.4,), rel=1e-5)


def test_fit_quality_reading_flips():
    good = [cc.Fit("tdem", (1.0,), 9.0, 10), cc.Fit("shear", (0.002, 0.0), 8.0, 10)]
    assert "about within" in cc.fit_quality_reading(good)
    bad = [cc.Fit("tdem", (1.0,), 900.0, 10), cc.Fit("shear", (0.002, 0.0), 800.0, 10)]
    assert "neither describes" in cc.fit_quality_reading(bad)


def test_fitted_constants_are_the_fit():
    """calibrated.FITTED, what the case writer gives granularFoam, is the fit of the store's training set."""
    train, _ = cc.split(cc.read_points(DATA))
    for v in calibrated.VARIANTS:
        got = cc.fit(v, train).constants
        assert got == pytest.approx(calibrated.FITTED[v], rel=cc.FITTED_RTOL), (v, got)


def test_store_rows_give_the_same_points():
    """held_out_section takes the store's rows as kstar_map.read_store types them, or the csv's text."""
    assert cc.as_points(kstar_map.read_store(DATA)) == cc.read_points(DATA)


# ------------------------------------------------------------------ held out: plane shear (a fake granularFoam)
TDEM, SHEAR = calibrated.NAMES["tdem"], calibrated.NAMES["shear"]
FITS = [cc.Fit("tdem", calibrated.FITTED["tdem"], 0.0, 1), cc.Fit("shear", calibrated.FITTED["shear"], 0.0, 1)]


def _box(T=1.0, sigma=0.01, psi=0.1):
    row = {"e": 0.9, "phi_mean": 0.46, "kstar": 2e5, "wall": "staggered"}
    return cc.PlaneBox(row, Core(T=T, phi=0.58, T_err=sigma, steady=True), sigma, psi)


def _runner(cores, fine_shift=0.0):
    """A fake granularFoam: T per pydriver model; the coarse mesh's core shifted by fine_shift (the mesh error)."""
    calls = []

    def run(box, model, constants, cells):
        calls.append((model, constants, cells))
        T = cores[model]
        if T is None:
            return None
        return (T + (fine_shift if cells == cc.PLANE_COARSE_CELLS else 0.0), 0.58, 0.1)

    return run, calls


def test_plane_scores_follow_the_numbers():
    run, calls = _runner({"kt": 0.8, "mkt": 1.3, "ekt": 0.85, "mkt-cal-tdem": 0.99, "mkt-cal-shear": None})
    (s,) = cc.plane_scores([_box()], FITS, run=run)
    assert {m for m, _, _ in calls} == set(cc.FOAM_MODELS.values())
    assert {c for m, c, _ in calls if m == "mkt-cal-tdem"} == {calibrated.FITTED["tdem"]}  # the fit's constants
    assert {n for _, _, n in calls} == {cc.PLANE_CELLS, cc.PLANE_COARSE_CELLS}
    assert [cc.plane_pairwise(s, TDEM, b) for b in cc.BASELINES] == ["closer", "closer", "closer"]
    assert [cc.plane_pairwise(s, SHEAR, b) for b in cc.BASELINES] == ["worse", "worse", "worse"]  # a runaway
    assert s.models["KT"] is not None and s.models["KT"].T_err == 0.0


def test_plane_mesh_error_enters_the_verdict():
    cores = {"kt": 0.9, "mkt": 1.3, "ekt": 0.9, "mkt-cal-tdem": 0.97, "mkt-cal-shear": 0.97}
    (sharp,) = cc.plane_scores([_box()], FITS, run=_runner(cores)[0])
    assert cc.plane_pairwise(sharp, TDEM, "KT") == "closer"
    (blurred,) = cc.plane_scores([_box()], FITS, run=_runner(cores, fine_shift=0.1)[0])
    assert blurred.models["KT"] is not None and blurred.models["KT"].T_err == pytest.approx(0.1)
    assert cc.plane_pairwise(blurred, TDEM, "KT") == "not told apart"


def test_box_without_psi_is_undecided():
    run, calls = _runner(dict.fromkeys(cc.FOAM_MODELS.values(), 1.0))
    (s,) = cc.plane_scores([_box(psi=None)], FITS, run=run)
    assert not calls and s.models == {}
    assert cc.plane_pairwise(s, TDEM, "KT") == "undecided"


def test_held_out_section_says_what_the_numbers_say():
    held = [cc.Point(2e4, 0.9, 0.5, 1.0, 0.001, True)]
    train = synthetic("tdem", (0.4,))
    lose, _ = _runner({"kt": 1.0, "mkt": 1.3, "ekt": 1.0, "mkt-cal-tdem": 1.5, "mkt-cal-shear": 1.5})
    text = cc.held_out_section(train + held, [_box()] * 3, fits=FITS, run=lose)
    assert "No candidate beats EKT and KT on the held-out set." in text
    assert TDEM in text and SHEAR in text and "calibrated" in text
    assert text.count("| e = 0.9, phi_mean 0.46, staggered |") == 3
    win, _ = _runner({"kt": 0.5, "mkt": 2.0, "ekt": 0.5, "mkt-cal-tdem": 1.0, "mkt-cal-shear": 1.0})
    text = cc.held_out_section(train + held, [_box()] * 3, fits=FITS, run=win)
    assert "beat both EKT and KT" in text and "No candidate" not in text
    assert "closer / closer / closer" in text
    none = cc.held_out_section(train + held, [], fits=FITS)
    assert "No plane-shear DEM box was given" in none and "simple shear only" in none


def test_held_out_section_numbers_are_the_models():
    """Every number of the plane table comes from the runs: the DEM core and each model's deviation."""
    run, _ = _runner({"kt": 0.8, "mkt": 1.3, "ekt": 0.85, "mkt-cal-tdem": 0.99, "mkt-cal-shear": 1.02})
    text = cc.held_out_section(synthetic("tdem", (0.4,)), [_box(T=1.0)], fits=FITS, run=run)
    for T in (0.8, 1.3, 0.85, 0.99, 1.02):
        assert f"{cc._g(T)} +- 0 ({100 * (T - 1.0):+.1f}%)" in text


def test_a_box_with_its_foam_cores_keeps_them():
    """plane_shear_store.BoxCores that bring every model's granularFoam core: plane_scores runs nothing and
    shows those cores (the results page's plane table and this section agree); other constants than FITTED,
    or a BVP box, are run."""
    from types import SimpleNamespace

    def mc(T):
        return SimpleNamespace(T_core=T, phi_core=0.58, T_err=0.001)

    cores = {"kt": 0.8, "mkt": 1.3, "ekt": 0.85, "mkt-cal-tdem": 0.99, "mkt-cal-shear": None}
    b = _box()
    stored = SimpleNamespace(
        row=b.row,
        dem=b.dem,
        dem_sigma=b.dem_sigma,
        fit=SimpleNamespace(psi=0.1),
        solver="foam",
        models={m: mc(T) if T is not None else mc(None) for m, T in cores.items()},
    )
    (s,) = cc.plane_scores([stored], FITS)
    assert s.wall_s == {} and s.models[SHEAR] is None
    assert s.models[TDEM] == Core(T=0.99, phi=0.58, T_err=0.001)
    assert cc.as_box(SimpleNamespace(**{**vars(stored), "solver": "bvp"})).cores is None  # BVP cores: run
    other = [cc.Fit("tdem", (0.5,), 0.0, 1), FITS[1]]
    run, calls = _runner(dict.fromkeys(cc.FOAM_MODELS.values(), 1.0))
    assert cc.as_box(stored).cores is not None
    (s,) = cc.plane_scores([cc.as_box(stored)], other, run=run)
    assert {c for m, c, _ in calls if m == "mkt-cal-tdem"} == {(0.5,)}
