"""The plane-shear store (pydriver/report/plane_shear_store.py): collect from sweep case folders written by
hand, round trip, idempotence, merge; the fit of Psi against a direct BVP solve; and each claim's verdict
flipped by nudging one box's numbers (the expected words follow from the 2-sigma rule worked by hand)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from pydriver.report import plane_shear_store as ps
from pydriver.report.readings import Core

H, U, D = 0.2, 0.2, 0.008
SCALE = (U / H * D) ** 2  # (gammadot d)^2, m^2/s^2 per unit T*


def _write_case(
    sweep: Path,
    name: str,
    e: float = 0.9,
    particles: int = 7499,
    phi_box: float = 0.45601,
    identity: str | None = "id-a",
    T_mid: tuple[float, float] = (1.0e-5, 1.2e-5),
    T_star_err: float = 0.01,
    trend: float = 0.02,
    steady: bool = True,
    slip: float | None = 0.031,
    wall: str = "staggered",
    status: str = "done",
    out_elsewhere: bool = False,
) -> Path:
    """A finished DEM plane-shear case as a sweep writes it: result.json, metadata.json, profiles.csv (20
    slices; the two middle ones carry T_mid and phi 0.56, 0.58)."""
    case = sweep / "cases" / name
    case.mkdir(parents=True)
    y = (np.arange(20) + 0.5) * H / 20
    ux = np.linspace(-0.07, 0.07, 20)
    T = np.full(20, 2e-5)
    phi = np.full(20, 0.4)
    T[9], T[10] = T_mid
    phi[9], phi[10] = 0.56, 0.58
    lines = ["y,y_over_H,ux,ux_over_U,T,T_star,phi"]
    for a, b, c, d in zip(y, ux, T, phi):
        lines.append(",".join(repr(float(v)) for v in (a, a / H, b, b / U, c, c / SCALE, d)))
    (case / "profiles.csv").write_text("\n".join(lines) + "\n")
    params = {"e": e, "particles": particles, "time": 360.0, "L": 0.2, "W": 0.1, "kstar": 2e5, "threads": 1}
    if wall != "staggered":
        params["wall_lattice"] = wall
    meta_params = {**params, "d": D, "rho": 2700.0, "U": U, "H": H, "wall_lattice": wall}
    (case / "metadata.json").write_text(json.dumps({"scene": "plane-shear", "params": meta_params}))
    outputs: dict[str, Any] = {
        "T_star": 1.5,
        "T_star_err": T_star_err,
        "steady": steady,
        "steady_detail": {"trend": trend, "steady": steady},
        "steady_since": 100.0 if steady else None,
        "t_avg0": 180.0,
        "phi_box": phi_box,
        "wall_lattice": wall,
        "out": "/nowhere/moved" if out_elsewhere else str(case),
    }
    if slip is not None:
        outputs.update(slip=slip, slip_err=0.001)
    record = {
        "scene": "plane-shear",
        "model": "dem",
        "backend": "dem",
        "params": params,
        "case_id": name,
        "identity": identity,
        "commit": "abc1234",
        "status": status,
        "outputs": outputs,
    }
    (case / "result.json").write_text(json.dumps(record))
    return case


# ------------------------------------------------------------------ the store
def test_box_row_scales_the_core_error_with_the_runs_own_shear_rate_and_diameter(tmp_path: Path) -> None:
    """T = T* (gammadot d)^2 with gammadot = U/H of the run itself: the paper's scene (1/s, 8 mm) from the
    scene's defaults, another from the run's parameters (4/s, 4 mm)."""
    y = (np.arange(20) + 0.5) / 20
    (tmp_path / "profiles.csv").write_text(
        "y,ux,T,phi\n" + "".join(f"{float(v * H)!r},0.0,1e-05,0.5\n" for v in y), encoding="utf-8"
    )
    outputs = {"T_star_err": 0.01, "steady_detail": {"trend": -0.02}, "phi_box": 0.456}
    run = {"e": 0.9, "particles": 100, "time": 1.0, "L": 0.2, "W": 0.1, "kstar": 2e5}
    paper, _ = ps.box_row({"params": run, "outputs": outputs}, tmp_path)
    assert paper["T_core_err"] == pytest.approx(2**0.5 * 0.01 * (1.0 * 0.008) ** 2, rel=1e-12)
    assert paper["T_core_drift"] == pytest.approx(0.02 * (1.0 * 0.008) ** 2, rel=1e-12)
    other, _ = ps.box_row({"params": {**run, "U": 0.6, "H": 0.15, "d": 0.004}, "outputs": outputs}, tmp_path)
    assert other["T_core_err"] == pytest.approx(2**0.5 * 0.01 * (4.0 * 0.004) ** 2, rel=1e-12)
    unmeasured, _ = ps.box_row({"params": run, "outputs": {**outputs, "T_star_err": float("nan")}}, tmp_path)
    assert unmeasured["T_core_err"] is None


def test_collect_reads_a_case_as_worked_by_hand(tmp_path: Path) -> None:
    sweep = tmp_path / "plane-shear-dem"
    _write_case(sweep, "c1", T_mid=(1.0e-5, 1.2e-5), T_star_err=0.01, trend=0.02)
    _write_case(sweep, "c2", status="failed", identity="id-b")
    store = tmp_path / "data" / "dem-plane-shear.csv"
    counts = ps.collect([sweep], store)
    assert counts == {"added": 1, "replaced": 0, "unchanged": 0, "skipped": 1}
    (row,) = ps.read_store(store)
    # y = H/2 lies midway between the two middle slice centres: the means of their values
    assert row["T_core"] == pytest.approx(1.1e-5)
    assert row["phi_core"] == pytest.approx(0.57)
    assert row["T_core_err"] == pytest.approx(math.sqrt(2) * 0.01 * (1.0 * 0.008) ** 2)
    assert row["T_core_drift"] == pytest.approx(0.02 * 0.008**2)
    assert (row["phi_mean"], row["wall"], row["particles"], row["steady"]) == (0.456, "staggered", 7499, True)
    assert (row["slip"], row["slip_err"], row["core"], row["commit"]) == (0.031, 0.001, ps.CORE, "abc1234")
    assert row["source"] == "plane-shear-dem/c1"
    profiles = ps.read_profiles(ps.profiles_path(store))
    prof = profiles[ps.box_id(row)]
    assert prof.y.size == 20 and prof.T[9] == pytest.approx(1.0e-5)


def test_old_case_without_slip_takes_the_profile_slip_and_moved_out(tmp_path: Path) -> None:
    sweep = tmp_path / "sw"
    _write_case(sweep, "c1", slip=None, out_elsewhere=True)
    row = ps.run_row(sweep / "cases" / "c1")
    assert row is not None
    # ux linear from -0.07 to 0.07 over the slice centres y = 0.005 ... 0.195: the wall values extrapolate to
    # -+ (0.07 + slope * 0.005), slope = 0.14 / 0.19; the walls move at -+ 0.1
    at_wall = 0.07 + 0.14 / 0.19 * 0.005
    assert row["slip"] == pytest.approx(0.1 - at_wall)
    assert row["slip_err"] is None


def test_commit_given_only_where_the_case_has_none(tmp_path: Path) -> None:
    sweep = tmp_path / "sw"
    case = _write_case(sweep, "c1")
    assert (ps.run_row(case, "given") or {})["commit"] == "abc1234"
    record = json.loads((case / "result.json").read_text())
    del record["commit"]
    (case / "result.json").write_text(json.dumps(record))
    assert (ps.run_row(case, "given") or {})["commit"] == "given"
    assert (ps.run_row(case) or {})["commit"] == "unknown"


def test_round_trip_and_idempotent(tmp_path: Path) -> None:
    sweep = tmp_path / "sw"
    _write_case(sweep, "c1")
    _write_case(sweep, "c2", e=0.95, identity="id-b", wall="square")
    store = tmp_path / "s.csv"
    ps.collect([sweep], store)
    first, first_prof = store.read_text(), ps.profiles_path(store).read_text()
    rows = ps.read_store(store)
    ps.write_store(store, rows)  # read then write: the same bytes
    assert store.read_text() == first
    again = ps.collect([sweep], store)
    assert again == {"added": 0, "replaced": 0, "unchanged": 2, "skipped": 0}
    assert store.read_text() == first and ps.profiles_path(store).read_text() == first_prof
    boxes = ps.stored_boxes(store)
    assert [(r["e"], r["wall"]) for r, _ in boxes] == [(0.9, "staggered"), (0.95, "square")]
    assert all(p is not None for _, p in boxes)


def test_merge_by_identity_then_by_point(tmp_path: Path) -> None:
    store = tmp_path / "s.csv"
    a = tmp_path / "a"
    _write_case(a, "c1", identity=None, T_mid=(1e-5, 1e-5))  # an old box without identity
    ps.collect([a], store)
    b = tmp_path / "b"
    _write_case(b, "c1", identity="id-new", T_mid=(2e-5, 2e-5))  # the same point, now with an identity
    assert ps.collect([b], store)["replaced"] == 1
    c = tmp_path / "c"
    _write_case(c, "c1", identity="id-new", T_mid=(3e-5, 3e-5))  # the same identity rerun
    _write_case(c, "c2", identity="id-other", e=0.95)  # another box
    assert ps.collect([c], store) == {"added": 1, "replaced": 1, "unchanged": 0, "skipped": 0}
    rows = {r["identity"]: r for r in ps.read_store(store)}
    assert set(rows) == {"id-new", "id-other"}
    assert rows["id-new"]["T_core"] == pytest.approx(3e-5)
    prof = ps.read_profiles(ps.profiles_path(store))
    assert set(prof) == {"id-new", "id-other"}  # the replaced box's profile went with it
    assert prof["id-new"].T[9] == pytest.approx(3e-5)


# ------------------------------------------------------------------ the claims, flipped
def _box(
    dem_T: float = 1.0,
    sigma: float | None = 0.01,
    kt: float | None = 0.8,
    mkt: float | None = 1.0,
    dem_phi: float = 0.57,
    e: float = 0.9,
    wall: str = "staggered",
    psi: float | None = 0.1,
) -> ps.BoxCores:
    row = {"e": e, "phi_mean": 0.456, "wall": wall, "time": 360.0, "slip": 0.03, "slip_err": 0.001}
    fit = ps.SpecularityFit(psi, 0.03, 0.03 if psi else None, "fitted" if psi else "fit failed: test")

    def core(name: str, T: float | None) -> ps.ModelCore:
        if T is None:
            return ps.ModelCore(name, "no_steady_state")
        return ps.ModelCore(name, "converged", 0.56, T, 0.0, 0.03)

    models = {"kt": core("kt", kt), "mkt": core("mkt", mkt)} if psi else {}
    dem = Core(T=dem_T, phi=dem_phi, T_err=sigma, steady=True)
    return ps.BoxCores(row, dem, sigma, fit, models)


def _t_verdict(**kw: Any) -> str:
    return ps.core_t_verdict(_box(**kw))[0]


def test_core_t_kt_too_cold_mkt_closer() -> None:
    # DEM 1.0 +- 0.01: KT 0.8 lies 20 sigma below; the midpoint 0.9 is 10 sigma below the DEM, on MKT's side
    assert _t_verdict().startswith("supported (KT too cold; MKT closer)")


def test_core_t_kt_closer() -> None:
    # MKT 1.5, KT 0.9: midpoint 1.2 lies 20 sigma above the DEM, on KT's side; KT still 10 sigma too cold
    assert _t_verdict(kt=0.9, mkt=1.5).startswith("partly supported (KT too cold; KT closer)")
    # KT 1.3 above: too hot, and KT closer than MKT at 1.5: neither part holds
    assert _t_verdict(kt=1.3, mkt=1.5).startswith("not supported (KT too hot; KT closer)")


def test_core_t_straddling_not_told_apart() -> None:
    # KT 0.96, MKT 1.03: midpoint 0.995, 0.5 sigma below the DEM; KT 4 sigma below: still too cold
    assert _t_verdict(kt=0.96, mkt=1.03).startswith("partly supported (KT too cold; not told apart)")
    # the same models with the DEM's error five times smaller: the midpoint is 2.5 sigma off, on MKT's side
    assert _t_verdict(kt=0.96, mkt=1.03, sigma=0.002).startswith("supported (KT too cold; MKT closer)")
    # mirrored about the DEM (KT 0.97, MKT 1.04: midpoint 1.005 above it): KT's side
    assert _t_verdict(kt=0.97, mkt=1.04, sigma=0.002).startswith("partly supported (KT too cold; KT closer)")


def test_core_t_runaway_and_undecided() -> None:
    # MKT without a steady state where the DEM has one: the further model
    assert "KT closer" in _t_verdict(mkt=None)
    assert _t_verdict(sigma=None).startswith("undecided")  # no DEM error bar
    verdict, evidence = ps.core_t_verdict(_box(psi=None))  # no Psi fitted: never assumed
    assert verdict == "undecided" and "no Psi" in evidence
    # KT within 2 sigma (0.985: 1.5 sigma) and the models straddling: nothing holds, nothing fails
    assert _t_verdict(kt=0.985, mkt=1.01).startswith("undecided (KT not told apart from the DEM; not told apart)")


def test_core_phi_within_and_outside() -> None:
    paper = ps.PAPER_CORE_PHI
    both = [_box(dem_phi=paper[0.9] - 0.009, e=0.9), _box(dem_phi=paper[0.95] + 0.009, e=0.95)]
    (claim, *_) = ps.plane_claims(both)
    assert claim.verdict.startswith("supported")
    nudged = [_box(dem_phi=paper[0.9] - 0.011, e=0.9), both[1]]
    (claim, *_) = ps.plane_claims(nudged)
    assert claim.verdict.startswith("partly supported (e = 0.9: outside; e = 0.95: within)")
    (claim, *_) = ps.plane_claims([_box(dem_phi=0.5, e=0.9)])
    assert claim.verdict.startswith("not supported") and "e = 0.95: no box" in claim.verdict
    walls = ps.plane_claims([both[0], _box(dem_phi=paper[0.9], e=0.9, wall="square")])
    assert [c.claim.endswith(f"[{w} wall]") for c, w in zip(walls[:2], ("square", "staggered"))] == [True, True]


def test_table_names_the_core_definition_and_every_model() -> None:
    text = ps.plane_table([_box(), _box(mkt=None, e=0.95)])
    assert ps.CORE_DEFINITIONS[ps.CORE] in text
    assert "KT slip" in text and "MKT slip" in text
    assert "no_steady_state" in text  # the runaway shown as such, not as a number
    assert len([ln for ln in text.splitlines() if ln.startswith("| 0.9")]) == 2


# ------------------------------------------------------------------ the continuum at a box
def test_box_cores_fits_the_slip_and_solves_each_model() -> None:
    """At phi_mean 0.19 (a few seconds): the fitted Psi gives the DEM's slip in a direct solve of the BVP, and
    each model's core is that of a direct solve at the fitted Psi."""
    from pydriver.theory.plane_shear_bvp import solve

    row = {
        "e": 0.9,
        "phi_mean": 0.19,
        "wall": "staggered",
        "H": H,
        "U": U,
        "d": D,
        "rho": 2700.0,
        "kstar": 2e5,
        "phi_core": 0.28,
        "T_core": 2.5e-5,
        "T_core_err": 1e-6,
        "steady": True,
        "slip": 0.05,
        "slip_err": None,
    }
    b = ps.box_cores(row, models=("kt", "mkt"), solver="bvp")
    assert b.fit.psi is not None and b.fit.note == "fitted"
    direct = solve(ps.bvp_case(row, "mkt", b.fit.psi))
    assert direct.converged and direct.slip_velocity == pytest.approx(0.05, rel=1e-3)
    kt = solve(ps.bvp_case(row, "kt", b.fit.psi))
    assert b.models["kt"].T_core == pytest.approx(kt.T_core, rel=1e-5)
    assert b.models["mkt"].T_err is not None and b.models["mkt"].T_err < 1e-3 * direct.T_core


@pytest.mark.openfoam
def test_foam_cores_agree_with_the_bvp_within_their_mesh_error(tmp_path: Path) -> None:
    """granularFoam's cores at the fitted Psi against the BVP's (the independent reference), phi_mean 0.19:
    within 4 x the mesh error box_cores states (second order: the change from the coarse mesh is about 4x
    the fine mesh's own error)."""
    row = {"e": 0.9, "phi_mean": 0.19, "wall": "staggered", "H": H, "U": U, "d": D, "rho": 2700.0, "kstar": 2e5}
    row.update(L=0.2, W=0.1, phi_core=0.28, T_core=2.5e-5, T_core_err=1e-6, steady=True, slip=0.05, slip_err=None)
    foam = ps.box_cores(row, models=("kt", "mkt"), workdir=tmp_path)
    bvp = ps.box_cores(row, models=("kt", "mkt"), solver="bvp")
    assert foam.fit == bvp.fit
    for m in ("kt", "mkt"):
        f, b = foam.models[m], bvp.models[m]
        assert f.T_core is not None and b.T_core is not None and f.T_err is not None
        assert 0 < f.T_err < 0.01 * f.T_core
        assert abs(f.T_core - b.T_core) <= 4 * f.T_err
    assert "granularFoam" in ps.plane_table([foam])


def test_box_cores_undecided_where_the_slip_cannot_be_fitted() -> None:
    row = {"e": 0.9, "phi_mean": 0.19, "wall": "staggered", "H": H, "U": U, "d": D, "rho": 2700.0, "kstar": 2e5}
    row.update(phi_core=0.28, T_core=2.5e-5, T_core_err=1e-6, steady=True, slip=0.12, slip_err=None)  # > U/2
    b = ps.box_cores(row)
    assert b.fit.psi is None and b.models == {}
    assert ps.core_t_verdict(b)[0] == "undecided"
