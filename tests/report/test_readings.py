"""Every verdict of the report flips when its numbers cross the line it is drawn at.

The numbers are made up on purpose, one set on each side of each verdict; the sentence must follow them."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import pytest

from pydriver.report import readings as rd


def test_closer_needs_the_dem_beyond_twice_sigma_of_the_midpoint() -> None:
    # DEM at 1.0 +- 0.01; both models above it (same side): A at 1.1, B at 1.2, midpoint 1.15, 15 sigma away
    assert rd.closer(1.0, 0.01, 1.1, 1.2) == "a"
    assert rd.closer(1.0, 0.01, 1.2, 1.1) == "b"
    # both below the DEM: the side of the midpoint, not the sign of the deviations
    assert rd.closer(1.0, 0.01, 0.9, 0.8) == "a" and rd.closer(1.0, 0.01, 0.8, 0.9) == "b"
    # same side, the DEM just beyond / just within 2 sigma of the midpoint (1.15 - 1.0 = 0.15)
    assert rd.closer(1.0, 0.074, 1.1, 1.2) == "a"
    assert rd.closer(1.0, 0.076, 1.1, 1.2) == "indistinguishable"
    # the same errors with the pair swapped in sign: 0.15 from the midpoint, where the old rule saw 0.1 apart
    assert rd.closer(1.0, 0.06, 1.1, 1.2) == "a"


def test_closer_where_the_models_straddle_the_dem() -> None:
    # A 0.10 below, B 0.14 above the DEM: the errors differ by 0.04, the midpoint is 0.02 from the DEM
    # old rule (|0.10 - 0.14| > 2 sigma_DEM, sigma 0.015): "A closer"; the new rule: 0.02 <= 2 x 0.015
    assert rd.closer(1.0, 0.015, 0.90, 1.14) == "indistinguishable"
    assert abs(0.10 - 0.14) > rd.SEPARATION_SIGMAS * 0.015  # what the old rule decided on
    # with a DEM error below half of that the straddling pair is told apart, both ways round
    assert rd.closer(1.0, 0.009, 0.90, 1.14) == "a"
    assert rd.closer(1.0, 0.009, 1.14, 0.90) == "b"
    assert rd.closer(1.0, 0.011, 0.90, 1.14) == "indistinguishable"


def test_closer_counts_the_models_own_errors() -> None:
    # sigma_m^2 = sigma_D^2 + (sigma_A^2 + sigma_B^2)/4: midpoint 0.15 from the DEM, sigma_D 0.01
    assert rd.closer(1.0, 0.01, 1.1, 1.2, a_sigma=0.1, b_sigma=0.1) == "a"  # sigma_m 0.073
    assert rd.closer(1.0, 0.01, 1.1, 1.2, a_sigma=0.15, b_sigma=0.1) == "indistinguishable"  # 0.091
    assert rd.closer(1.0, 0.01, 1.1, 1.2, a_sigma=None, b_sigma=None) == "a"  # None: an algebraic model
    assert rd.closer(1.0, 0.01, 1.1, 1.2, a_sigma=math.nan) == "undecided"  # an unknown model error


def test_closer_runaway_counts_against_the_model() -> None:
    # a model without a steady state, where the DEM has one (value and error bar): the other is closer
    assert rd.closer(1.0, 0.01, None, 1.5) == "b" and rd.closer(1.0, 0.01, 1.5, None) == "a"
    assert rd.closer(1.0, 0.01, math.inf, 1.5) == "b" and rd.closer(1.0, 0.01, 1.5, math.nan) == "a"
    # both running away, no DEM error bar, no DEM value: undecided
    assert rd.closer(1.0, 0.01, None, math.nan) == "undecided"
    assert rd.closer(1.0, None, None, 1.5) == "undecided"
    assert rd.closer(1.0, math.nan, 1.1, 1.5) == "undecided"
    assert rd.closer(None, 0.01, 1.1, 1.5) == "undecided"
    # equal models are never told apart
    assert rd.closer(1.0, 0.01, 1.2, 1.2) == "indistinguishable"


def test_judged_error_uses_the_drift_of_a_run_not_shown_steady() -> None:
    assert rd.judged_error(0.03, True, 0.5) == 0.03
    assert rd.judged_error(0.03, False, 0.01) == 0.03 and rd.judged_error(0.03, False, -0.05) == 0.05
    assert rd.judged_error(0.03, False, None) is None


def test_fig1_reading_follows_the_ratio() -> None:
    assert "We reproduce that agreement" in rd.collision_frequency_reading(1.05, 1.02)
    assert "We do not reproduce" in rd.collision_frequency_reading(2.5, 1.6)
    assert "We do not reproduce" in rd.collision_frequency_reading(0.90, 1.0)


def test_fig2_reading_follows_the_gaps() -> None:
    text = rd.k_forms_reading(0.005, 0.3)
    assert "eq. 12 and the Luding fit agree" in text and "they differ by up to 0.300" in text
    text = rd.k_forms_reading(0.3, 0.005)
    assert "fit differ by up to 0.300" in text and "they agree" in text


def _point(kt: float, mkt: float | None, err: float, phi: float = 0.5) -> rd.ShearPoint:
    return rd.ShearPoint(e=0.9, phi=phi, kt=kt, mkt=mkt, ekt=0.3, dem_rel_err=err)


def test_shear_verdict_ranks_only_beyond_the_dem_error() -> None:
    assert "MKT is closer at 1 point(s), KT at 0" in rd.shear_verdicts([_point(0.3, 0.05, 0.01)])
    assert "MKT is closer at 0 point(s), KT at 1" in rd.shear_verdicts([_point(0.05, 0.3, 0.01)])
    # the signed deviations count: KT 5 % cold, MKT 4 % hot straddle the DEM (midpoint -0.5 %, within 2 x 2 %)
    text = rd.shear_verdicts([_point(-0.05, 0.04, 0.02)])
    assert "not told apart at 1" in text and "| not told apart |" in text
    # the same sizes on one side: the DEM is 4.5 % from the midpoint, beyond 2 x 2 %: MKT closer
    assert "MKT is closer at 1 point(s)" in rd.shear_verdicts([_point(0.05, 0.04, 0.02)])
    # MKT without a steady state where the DEM has one counts against MKT
    text = rd.shear_verdicts([_point(0.1, None, 0.01)])
    assert "KT at 1" in text and "| KT closer (MKT has no steady state) |" in text
    both = rd.ShearPoint(e=0.9, phi=0.5, kt=None, mkt=None, ekt=None, dem_rel_err=0.01)
    assert "| both have no steady state |" in rd.shear_verdicts([both])
    failed = rd.ShearPoint(e=0.9, phi=0.5, kt=0.1, mkt=None, ekt=0.1, dem_rel_err=0.01, failed=("mkt",))
    text = rd.shear_verdicts([failed])
    assert "| MKT run failed |" in text and "1 cannot be judged" in text
    assert "claim is supported" in rd.shear_verdicts([_point(0.3, 0.05, 0.01), _point(0.2, 0.02, 0.01, 0.57)])
    assert "claim is not supported" in rd.shear_verdicts([_point(0.05, 0.3, 0.01)])
    assert "partly supported (1/2)" in rd.shear_verdicts([_point(0.3, 0.05, 0.01), _point(0.05, 0.3, 0.01, 0.4)])

    # a DEM run not shown steady is judged against its drift across the window (where larger than its block
    # error), and decides nothing without one, however small its block error
    def unsteady(drift):
        return rd.ShearPoint(
            e=0.99, phi=0.1, kt=0.3, mkt=0.05, ekt=0.3, dem_rel_err=0.01, dem_steady=False, dem_drift_rel=drift
        )

    text = rd.shear_verdicts([unsteady(None)])
    assert "MKT is closer at 0 point(s)" in text and "| DEM not shown steady |" in text
    text = rd.shear_verdicts([unsteady(-0.05)])
    assert "MKT is closer at 1 point(s)" in text and "| 0.05 | MKT closer (DEM not shown steady: judged against" in text
    assert "not told apart at 1" in rd.shear_verdicts([unsteady(0.2)])
    # a point above 0.57 does not count for or against the paper's claim up to 0.57
    assert "claim is undecided (no point)" in rd.shear_verdicts([_point(0.3, 0.05, 0.01, 0.6)])


def test_regime_reading_finds_the_crossings_and_the_elastic_share() -> None:
    pts = {0.9: [(0.3, 1.1, 0.1), (0.5, 1.3, 0.3), (0.57, 1.58, 0.5), (0.6, 2.0, 0.7)]}
    text = rd.regime_reading(pts)
    assert "passes 1.5 at phi ~ 0.550" in text and "2 at phi ~ 0.600" in text
    assert "50.0 %, above the paper's 45 %" in text
    low = rd.regime_reading({0.9: [(0.3, 1.05, 0.1), (0.57, 1.3, 0.2)]})
    assert "stays below 1.5" in low and "never reaches 2" in low and "not above" in low


def test_core_phi_reading_flips_at_the_tolerance() -> None:
    assert "within 0.01" in rd.core_phi_reading(0.9, 0.57, rd.Core(T=1e-5, phi=0.575))
    assert "outside 0.01" in rd.core_phi_reading(0.9, 0.57, rd.Core(T=1e-5, phi=0.59))


def test_core_temperature_reading_uses_the_dem_error_when_there_is_one() -> None:
    dem = rd.Core(T=1.0e-5, phi=0.57, T_err=0.1e-5)
    under = rd.core_temperature_reading(0.9, dem, {"kt": rd.Core(0.5e-5, 0.58), "mkt": rd.Core(0.95e-5, 0.57)})
    assert "KT underpredicts it and MKT is closer to it than KT" in under and "Nearest in the core: MKT" in under
    over = rd.core_temperature_reading(0.9, dem, {"kt": rd.Core(1.5e-5, 0.58), "mkt": rd.Core(2.5e-5, 0.57)})
    assert "KT overpredicts it and MKT is further from it than KT" in over and "Nearest in the core: KT" in over
    close = rd.core_temperature_reading(0.9, dem, {"kt": rd.Core(0.9e-5, 0.58), "mkt": rd.Core(1.05e-5, 0.57)})
    assert "KT is not told apart from it and MKT is not told apart from KT" in close
    no_bar = rd.core_temperature_reading(
        0.9, rd.Core(T=1e-5, phi=0.57), {"kt": rd.Core(0.5e-5, 0.58), "mkt": rd.Core(0.95e-5, 0.57)}
    )
    assert "indicative only" in no_bar
    # a box not shown steady is judged against its drift across the window where that exceeds its block error
    drifting = {"kt": rd.Core(0.5e-5, 0.58), "mkt": rd.Core(0.95e-5, 0.57)}
    small = rd.core_temperature_reading(
        0.9, rd.Core(1.0e-5, 0.57, T_err=0.01e-5, steady=False, T_drift=0.05e-5), drifting
    )
    assert "KT underpredicts it and MKT is closer to it than KT (DEM error 5e-07: the box is not shown steady" in small
    large = rd.core_temperature_reading(
        0.9, rd.Core(1.0e-5, 0.57, T_err=0.01e-5, steady=False, T_drift=0.3e-5), drifting
    )
    assert "KT is not told apart from it and MKT is not told apart from KT (DEM error 3e-06" in large
    unknown = rd.core_temperature_reading(0.9, rd.Core(1.0e-5, 0.57, T_err=0.01e-5, steady=False), drifting)
    assert "no verdict, since the DEM box is not shown steady" in unknown
    # the continuum's own (mesh) error widens sigma_m: KT 0.8, MKT 1.15, the DEM 1.0 +- 0.01 (x 1e-5);
    # midpoint 0.975, 0.025 from the DEM: decided with exact cores, not with a 5 % mesh error on each
    pair = {"kt": rd.Core(0.8e-5, 0.58), "mkt": rd.Core(1.15e-5, 0.57)}
    sharp = rd.core_temperature_reading(0.9, rd.Core(1.0e-5, 0.57, T_err=0.01e-5), pair)
    assert "MKT is closer to it than KT" in sharp
    meshed = {"kt": rd.Core(0.8e-5, 0.58, T_err=0.04e-5), "mkt": rd.Core(1.15e-5, 0.57, T_err=0.0575e-5)}
    blurred = rd.core_temperature_reading(0.9, rd.Core(1.0e-5, 0.57, T_err=0.01e-5), meshed)
    assert "KT underpredicts it and MKT is not told apart from KT" in blurred
    # KT's own error also enters "underpredicts": 0.2 below the DEM, sigma sqrt(0.01^2 + 0.12^2) x 1e-5
    wide = {"kt": rd.Core(0.8e-5, 0.58, T_err=0.12e-5), "mkt": rd.Core(1.15e-5, 0.57)}
    assert "KT is not told apart from it" in rd.core_temperature_reading(
        0.9, rd.Core(1.0e-5, 0.57, T_err=0.01e-5), wide
    )


def test_validity_reading_sorts_points_by_where_one_lies() -> None:
    rows = [
        {"e": 0.9, "phi": 0.3, "ratio": 1.1, "ratio_low": 0.8, "ratio_high": 1.4},
        {"e": 0.9, "phi": 0.5, "ratio": 3.0, "ratio_low": 2.5, "ratio_high": 3.5},
        {"e": 0.9, "phi": 0.57, "ratio": 0.3, "ratio_low": 0.2, "ratio_high": 0.4},
        {"e": 0.7, "phi": 0.2, "ratio": math.nan, "ratio_low": math.nan, "ratio_high": math.nan},
    ]
    text = rd.validity_reading(rows)
    assert "within the DEM's error at 1 of 4 point(s): (e = 0.9, phi = 0.3)" in text
    assert "longer t_c is needed at (e = 0.9, phi = 0.5) 3" in text
    assert "shorter t_c is needed at (e = 0.9, phi = 0.57) 0.3" in text
    assert "colder than KT, so no t_c >= 0 fits, at (e = 0.7, phi = 0.2)" in text


def test_size_effect_reading() -> None:
    assert "no size effect resolved" in rd.size_effect_reading([(500, 1.00, 0.02), (1000, 1.02, 0.02)])
    assert "a size effect" in rd.size_effect_reading([(500, 0.90, 0.01), (1000, 1.00, 0.01)])
    assert "Fewer than two" in rd.size_effect_reading([(1000, 1.0, 0.01)])


@pytest.mark.parametrize("dem_s, says", [(1.0, "Not worth it"), (100.0, "Worth using"), (math.nan, "longest DEM run")])
def test_tradeoff_reading_compares_wall_times(dem_s: float, says: str) -> None:
    row = {"model": "kt", "case": "e=0.9 phi=0.5", "error": 0.2, "wall_s": 10.0, "dem_wall_s_same_error": dem_s}
    assert says in rd.tradeoff_reading([row])


def test_dilute_reading_says_which_reference_the_dem_matches() -> None:
    grad = {0.7: 0.70}
    text = rd.dilute_reading({0.7: (0.2, 0.76, 0.02)}, grad)
    assert "not consistent with KT" in text and "0.700 is outside" in text
    text = rd.dilute_reading({0.7: (0.2, 0.71, 0.02)}, grad)
    assert "not consistent with KT" in text and "0.700 is within" in text
    text = rd.dilute_reading({0.7: (0.2, 0.99, 0.02)}, grad)
    assert "(consistent with KT" in text and "outside" in text


def test_stiffness_response_reading() -> None:
    row = {"phi": 0.5, "kstar_a": 1e5, "kstar_b": 2e5, "dem_ratio": 0.90, "dem_ratio_err": 0.01, "mkt_ratio": 0.91}
    assert "matches the DEM's within twice its error at 1 of 1" in rd.stiffness_response_reading([row])
    far = dict(row, mkt_ratio=0.80)
    assert "at 0 of 1" in rd.stiffness_response_reading(
        [far]
    ) and "it does not at phi = 0.5" in rd.stiffness_response_reading([far])


def test_tradeoff_reading_says_when_the_dem_lengths_are_missing() -> None:
    row = {
        "model": "kt",
        "case": "c",
        "error": 0.2,
        "wall_s": 1.0,
        "dem_wall_s_same_error": math.nan,
        "dem_lengths": False,
    }
    assert "was not recorded" in rd.tradeoff_reading([row]) and "longest DEM run" not in rd.tradeoff_reading([row])


def test_stiffness_scan_reading_flips_with_the_dem_response() -> None:
    """MKT's premise is that T* rises as particles soften: the reading says whether the DEM's does, and
    whether MKT's rise matches it, both against twice the DEM's error."""
    mkt = {2e4: 1.63, 1e6: 0.95}
    flat = rd.stiffness_scan_reading([(2e4, 0.941, 0.008), (1e6, 0.929, 0.008)], mkt, 0.894)
    assert "does not change beyond twice its error" in flat and "MKT with t_c = t_DEM rises by 71.6 %" in flat
    assert "outside twice the error of the DEM's change" in flat
    rising = rd.stiffness_scan_reading([(2e4, 1.60, 0.01), (1e6, 0.94, 0.01)], mkt, 0.894)
    assert "rises by 70.2 %" in rising and "matches the DEM's change within twice its error" in rising
    falling = rd.stiffness_scan_reading([(2e4, 0.80, 0.004), (1e6, 0.94, 0.004)], mkt, 0.894)
    assert "falls by" in falling
    runaway = rd.stiffness_scan_reading([(2e4, 0.94, 0.004), (1e6, 0.93, 0.004)], {2e4: None, 1e6: 0.95}, 0.9)
    assert "no steady state at the softest" in runaway
    assert "no stiffness scan reading" in rd.stiffness_scan_reading([(1e5, 0.94, 0.004)], {}, 0.9)


# ------------------------------------------------------------------ the results page's claims, from stored rows
def _row(
    e: float,
    phi: float,
    T: float,
    rel_err: float | None = 0.002,
    steady: bool | None = True,
    trend: float | None = None,
    kstar: float = 1e5,
    tc: float | None = None,
    elastic: float | None = None,
) -> dict:
    """One stored run as kstar_map.read_store gives it (N = 2000, strain 100)."""
    return {
        "kstar": kstar,
        "e": e,
        "phi": phi,
        "particles": 2000,
        "strain": 100.0,
        "T_star": T,
        "T_star_err": None if rel_err is None else rel_err * T,
        "steady": steady,
        "trend_rel": trend,
        "tc_ratio": tc,
        "elastic_fraction": elastic,
        "date": "2026-12-24",
    }


def _kt(e: float, phi: float) -> float:
    t = rd.model_T("kt", phi, e)
    assert t is not None
    return t


def _mkt(e: float, phi: float, kstar: float = 1e5) -> float:
    t = rd.model_T("mkt", phi, e, kstar)
    assert t is not None
    return t


def test_share_support_thirds() -> None:
    assert rd.share_support(3, 3) == "confirmed"
    assert rd.share_support(1, 3) == "partly" and rd.share_support(2, 3) == "partly"
    assert rd.share_support(1, 4) == "refuted" and rd.share_support(0, 5) == "refuted"
    assert rd.share_support(0, 0) == "undecided"


def test_dem_sigma_is_the_judged_error() -> None:
    assert rd.dem_sigma(_row(0.9, 0.5, 2.0, 0.01)) == pytest.approx(0.02)
    # not shown steady: the drift where larger than the block error; no drift, or the test not stored: None
    assert rd.dem_sigma(_row(0.9, 0.5, 2.0, 0.01, steady=False, trend=-0.05)) == pytest.approx(0.1)
    assert rd.dem_sigma(_row(0.9, 0.5, 2.0, 0.01, steady=False)) is None
    assert rd.dem_sigma(_row(0.9, 0.5, 2.0, 0.01, steady=None)) is None


def test_stored_points_take_the_paper_size_and_the_longest_then_latest_run() -> None:
    short = dict(_row(0.9, 0.5, 1.0), strain=50.0)
    small = dict(_row(0.9, 0.5, 1.1), particles=1000)
    old, new = dict(_row(0.9, 0.5, 1.2), date="2026-12-18"), _row(0.9, 0.5, 1.3)
    other = _row(0.9, 0.5, 1.4, kstar=2e4)
    got = rd.stored_points([short, small, new, old, other], 1e5)
    assert list(got) == [(0.9, 0.5)] and got[(0.9, 0.5)]["T_star"] == 1.3


def test_claim_collision_frequency_flips_with_the_ratio() -> None:
    assert rd.claim_collision_frequency([(0.5, 1.02), (0.62, 0.95)]).support == "confirmed"
    part = rd.claim_collision_frequency([(0.5, 1.02), (0.62, 1.5)])
    assert part.support == "partly" and part.verdict.startswith("partly (within 7.0 % at 1 of 2 phi")
    off = rd.claim_collision_frequency([(0.5, 3.8), (0.62, 2.5)])
    assert off.support == "refuted" and off.verdict.startswith("refuted (outside 7.0 %")
    assert "Kumaran / eq. 9 = 2.50 at phi = 0.62" in off.evidence and "1.25x Enskog's" in off.evidence


def test_claim_collision_frequency_from_the_theory() -> None:
    from pydriver.theory.closures import g0

    c = rd.claim_collision_frequency()
    eq9 = 12 * 0.62 * float(g0(0.62)) / math.sqrt(math.pi)  # eq. 9 at d = T = 1, written out here
    assert c.numbers["ratio_top"] == pytest.approx(11.039 / 0.02 / eq9, rel=1e-12)
    assert c.support == ("confirmed" if abs(11.039 / 0.02 / eq9 - 1) <= 0.07 else c.support)
    assert f"{11.039 / 0.02 / eq9:.2f} at phi = 0.62" in c.evidence


def test_claim_k_forms_flips_with_the_gaps() -> None:
    assert rd.claim_k_forms((0.01, 0.015)).support == "confirmed"
    one = rd.claim_k_forms((0.01, 0.3))
    assert one.support == "partly" and "only when eq. 15 is read with x = sqrt(pi) tau_c" in one.verdict
    other = rd.claim_k_forms((0.3, 0.01))
    assert other.support == "partly" and "x = sqrt(pi tau_c)" in other.verdict
    assert rd.claim_k_forms((0.039, 0.325)).support == "refuted"
    gaps = rd.k_forms_gaps()
    assert rd.claim_k_forms().numbers["gap_sqrt_pi"] == gaps[0] and gaps[0] < gaps[1]


def test_claim_kt_dilute_flips_at_twice_the_dem_error() -> None:
    # the DEM 0.2 % off KT with a 0.2 % error: within 2 sigma; 5 % off: outside
    near = [_row(e, phi, _kt(e, phi) / 1.002) for e in (0.9, 0.99) for phi in (0.2, 0.4)]
    c = rd.claim_kt_dilute(near)
    assert c.support == "confirmed" and c.verdict.startswith("confirmed at every e")
    far = [_row(e, phi, _kt(e, phi) / 1.05) for e in (0.9, 0.99) for phi in (0.2, 0.4)]
    c = rd.claim_kt_dilute(far)
    assert c.support == "refuted" and "5.0 % at e = 0.9" in c.verdict
    assert "KT is above the DEM at 4 of 4" in c.evidence
    mixed = near[:2] + far[2:]
    c = rd.claim_kt_dilute(mixed)
    assert c.support == "partly" and c.verdict.startswith("holds at e = 0.9; refuted at e = 0.99")
    # a point above 0.4 does not count, a run not shown steady without a drift decides nothing
    assert rd.claim_kt_dilute(near + [_row(0.9, 0.5, 2 * _kt(0.9, 0.5))]).support == "confirmed"
    c = rd.claim_kt_dilute(near + [_row(0.7, 0.1, 0.5 * _kt(0.7, 0.1), steady=False)])
    assert c.support == "confirmed" and "undecided at e = 0.7" in c.verdict
    assert rd.claim_kt_dilute([]).support == "undecided"


def test_claim_kt_dense_flips_with_the_departure_and_its_order_in_e() -> None:
    def rows(dev: dict[float, float]) -> list[dict]:
        return [_row(e, phi, _kt(e, phi) * (1 + d)) for e, d in dev.items() for phi in (0.55, 0.57)]

    c = rd.claim_kt_dense(rows({0.9: 0.2, 0.99: 0.5}))
    assert c.support == "confirmed" and "largest at the highest e (0.99) at phi = 0.55, 0.57" in c.verdict
    c = rd.claim_kt_dense(rows({0.9: 0.5, 0.99: 0.2}))
    assert c.support == "partly" and "at no phi; at e = 0.9 at phi = 0.55" in c.verdict
    c = rd.claim_kt_dense(rows({0.9: 0.001, 0.99: 0.001}))
    assert c.support == "refuted" and "at no e" in c.verdict
    c = rd.claim_kt_dense(rows({0.9: 0.001, 0.99: 0.5}))
    assert c.support == "partly" and "at e = 0.99 (not at e = 0.9)" in c.verdict
    # KT too cold where the DEM is hotter than KT, too hot where it is colder
    assert "too cold) at 4 of 4" in rd.claim_kt_dense(rows({0.9: 0.2, 0.99: 0.5})).evidence
    assert "too cold) at 0 of 4" in rd.claim_kt_dense(rows({0.9: -0.2, 0.99: -0.5})).evidence


def test_claim_mkt_dense_counts_and_flips_by_thirds() -> None:
    at_mkt = [_row(0.9, phi, _mkt(0.9, phi), 0.002) for phi in (0.4, 0.5, 0.55)]
    c = rd.claim_mkt_dense(at_mkt)
    assert c.support == "confirmed" and "MKT closer at 3 of 3 decided" in c.verdict
    at_kt = [_row(0.9, phi, _kt(0.9, phi), 0.002) for phi in (0.4, 0.5, 0.55)]
    c = rd.claim_mkt_dense(at_kt)
    assert c.support == "refuted" and c.verdict.startswith("refuted at k* = 1e5 (MKT closer at 0 of 3")
    c = rd.claim_mkt_dense(at_mkt[:1] + at_kt[1:])
    assert c.support == "partly" and "MKT closer at 1 of 3" in c.verdict
    # MKT runs away at (0.99, 0.55) where the DEM is steady: against MKT, so 1 of 4 is under a third
    assert rd.model_T("mkt", 0.55, 0.99, 1e5) is None
    c = rd.claim_mkt_dense(at_mkt[:1] + at_kt[1:] + [_row(0.99, 0.55, 16.6)])
    assert c.support == "refuted" and "MKT runs away at 1: (0.99, 0.55)" in c.evidence
    # a run not shown steady without a drift is undecided and not counted; above 0.57 nothing counts
    c = rd.claim_mkt_dense(at_mkt + [_row(0.9, 0.3, 1.0, steady=False), _row(0.9, 0.6, 1.5)])
    assert c.support == "confirmed" and c.numbers["n_undecided"] == 1 and c.numbers["n_decided"] == 3
    assert c.numbers["n_runaway_all"] == 1  # (0.9, 0.6) has no MKT steady state at k* = 1e5
    # the midpoint rule: the DEM between the two, within 2 sigma of their midpoint: not told apart
    mid = 0.5 * (_kt(0.9, 0.5) + _mkt(0.9, 0.5))
    c = rd.claim_mkt_dense([_row(0.9, 0.5, mid, 0.05)])
    assert c.numbers["n_tie"] == 1 and c.support == "refuted"


def test_claim_softness_flips_with_the_dem_rise() -> None:
    phi, e = 0.5, 0.9
    follows = [_row(e, phi, _mkt(e, phi, k), 0.003, kstar=k) for k in (2e4, 1e6)]
    c = rd.claim_softness(follows)
    assert c.support == "confirmed" and c.numbers["mkt_rise"] == pytest.approx(c.numbers["dem_rise"])
    flat = [_row(e, phi, 0.94, 0.003, kstar=k) for k in (2e4, 1e6)]
    c = rd.claim_softness(flat)
    assert c.support == "refuted" and "within 2 sigma of no change" in c.verdict
    small = [_row(e, phi, 0.94 * 1.05, 0.003, kstar=2e4), _row(e, phi, 0.94, 0.003, kstar=1e6)]
    c = rd.claim_softness(small)
    assert c.support == "partly" and "rises, by less than MKT's" in c.verdict
    # the endpoints are the softest and stiffest k* with a judged error: an unjudged middle run is listed only
    c = rd.claim_softness(small + [_row(e, phi, 2.0, 0.003, steady=None, kstar=1e5)])
    assert c.support == "partly" and "(block error; not judged)" in c.evidence
    assert rd.claim_softness(small[:1]).support == "undecided"


def test_claim_stiffness_response_flips_with_mkt_against_the_dem() -> None:
    phi, e = 0.5, 0.9
    like_mkt = [_row(e, phi, _mkt(e, phi, k), 0.003, kstar=k) for k in (2e4, 1e5, 1e6)]
    c = rd.claim_stiffness_response(like_mkt)
    assert c.support == "confirmed" and "within 2 sigma of the DEM's at 2 of 2" in c.verdict
    flat = [_row(e, phi, 0.94, 0.003, kstar=k) for k in (2e4, 1e5, 1e6)]
    c = rd.claim_stiffness_response(flat)
    assert c.support == "refuted" and "at 0 of 2" in c.verdict and "beyond 2 sigma at 0 of 2" in c.evidence
    c = rd.claim_stiffness_response(like_mkt[:2] + flat[2:])
    assert c.support == "partly" and "at 1 of 2" in c.verdict
    # no judged error at the reference: undecided
    c = rd.claim_stiffness_response([like_mkt[0], _row(e, phi, 1.0, steady=False), like_mkt[2]])
    assert c.support == "undecided" and "undecided at 2" in c.evidence


def test_claim_elastic_share_flips_at_45_percent() -> None:
    assert rd.claim_elastic_share([_row(e, 0.57, 1.0, elastic=0.5) for e in (0.7, 0.9)]).support == "confirmed"
    c = rd.claim_elastic_share([_row(e, 0.57, 1.0, elastic=0.2) for e in (0.7, 0.9)])
    assert c.support == "refuted" and "20.0 % (e = 0.7)" in c.evidence
    c = rd.claim_elastic_share([_row(0.7, 0.57, 1.0, elastic=0.2), _row(0.9, 0.57, 1.0, elastic=0.5)])
    assert c.support == "partly" and c.verdict.startswith("holds at e = 0.9; refuted at e = 0.7")
    assert rd.claim_elastic_share([_row(0.7, 0.5, 1.0, elastic=0.9)]).support == "undecided"


def test_claim_contact_time_flips_with_the_rise_and_the_departure() -> None:
    def rows(values: tuple[float, float, float]) -> list[dict]:
        return [_row(0.9, phi, 1.0, tc=v) for phi, v in zip((0.1, 0.5, 0.57), values)]

    c = rd.claim_contact_time(rows((1.0, 1.3, 2.1)))
    assert c.support == "confirmed" and "1.5 at phi ~ 0.517" in c.evidence and "2 at phi ~ 0.561" in c.evidence
    c = rd.claim_contact_time(rows((1.0, 1.1, 1.3)))
    assert c.support == "partly" and "no departure by 0.57" in c.verdict and "below 1.5 throughout" in c.evidence
    c = rd.claim_contact_time(rows((1.3, 1.3, 1.3)))
    assert c.support == "refuted" and "holds at 0 of 1 e" in c.verdict
    assert rd.claim_contact_time([_row(0.9, 0.5, 1.0)]).support == "undecided"


def test_validity_range_reading_uses_the_judged_error() -> None:
    e, phi = 0.9, 0.5
    t = _mkt(e, phi) * 1.05  # needs a t_c about 1.5 % longer than t_DEM... judged against the error below
    sharp = rd.validity_range_reading([_row(e, phi, t, 0.001)])
    assert "within the DEM's error at 0 of 1" in sharp and "longer t_c is needed" in sharp
    # the same run not shown steady, drifting by 10 %: the range from T* -+ drift contains t_c = t_DEM
    drifting = rd.validity_range_reading([_row(e, phi, t, 0.001, steady=False, trend=0.1)])
    assert "within the DEM's error at 1 of 1 point(s): (e = 0.9, phi = 0.5)" in drifting
    # without a drift stored it has no error bar: undecided, not counted
    none = rd.validity_range_reading([_row(e, phi, t, 0.001, steady=False), _row(e, 0.55, 1.0)])
    assert "at 0 of 1 point(s)" in none and "undecided (a run not shown steady" in none
    row = rd.validity_rows([_row(e, phi, t, 0.001, steady=False, trend=0.1)])[0]
    assert row["sigma"] == pytest.approx(0.1 * t) and row["ratio_low"] < 1.0 < row["ratio_high"]


def _claim(key: str, support: rd.Support, verdict: str = "v", **numbers: float) -> rd.Claim:
    return rd.Claim(f"claim {key}", verdict, "evidence", support, key, numbers)


def test_what_this_says_mkt_sentence_follows_the_support() -> None:
    n = {"n_mkt": 3.0, "n_decided": 32.0, "kstar": 1e5}
    assert "DEM does not support MKT" in rd.what_this_says([_claim("mkt_dense", "refuted", **n)])
    text = rd.what_this_says([_claim("mkt_dense", "confirmed", n_mkt=32.0, n_decided=32.0, kstar=1e5)])
    assert "DEM supports MKT" in text and "at 32 of 32 decided" in text


def test_what_this_says_dilute_sentence_follows_the_numbers() -> None:
    hot = {"n_hot": 17.0, "n_points": 20.0, "worst_dev": 0.36, "worst_e": 0.7, "worst_phi": 0.1}
    text = rd.what_this_says([_claim("kt_dilute", "refuted", n_e_holds=0.0, n_e_decided=5.0, **hot)])
    assert "outside 2 sigma of the DEM at some point at every e" in text and "too hot, not too cold) at 17" in text
    cold = dict(hot, n_hot=3.0, worst_dev=-0.1)
    text = rd.what_this_says([_claim("kt_dilute", "confirmed", n_e_holds=5.0, n_e_decided=5.0, **cold)])
    assert "within 2 sigma of the DEM at every point, at every e" in text and "below the DEM (too cold)" in text
    text = rd.what_this_says([_claim("kt_dilute", "partly", n_e_holds=2.0, n_e_decided=5.0, **cold)])
    assert "at 2 of 5 e only" in text and "by up to 10.0 %" in text


def test_what_this_says_dense_sentence_follows_the_numbers() -> None:
    n = {"n_cold": 15.0, "n_points": 15.0, "n_phi_most_at_high_e": 2.0, "n_phi_compared": 3.0}
    text = rd.what_this_says([_claim("kt_dense", "partly", n_e_depart=5.0, n_e_decided=5.0, **n)])
    assert "beyond 2 sigma at every point at every e" in text and "too cold at 15 of 15" in text
    assert "highest e at 2 of 3" in text
    text = rd.what_this_says([_claim("kt_dense", "refuted", n_e_depart=0.0, n_e_decided=5.0, **n)])
    assert "at every point at no e" in text


def test_what_this_says_mkt_excess_sentence_follows_the_numbers() -> None:
    over = {"n_mkt": 0.0, "n_decided": 1.0, "max_excess": 1.2, "max_excess_e": 0.95, "max_excess_phi": 0.57}
    text = rd.what_this_says([_claim("mkt_dense", "refuted", n_runaway_all=5.0, n_runaway_dem_steady=4.0, **over)])
    assert "largest excess over the DEM at phi <= 0.57 is 120 %" in text and "5 point(s), 4 of them steady" in text
    under = dict(over, max_excess=-0.1)
    text = rd.what_this_says([_claim("mkt_dense", "refuted", **under)])
    assert "shortfall below the DEM" in text and "has a steady state at every point" in text


def test_what_this_says_ekt_sentence_follows_the_count() -> None:
    text = rd.what_this_says([_claim("mkt_dense", "refuted", n_decided=32.0, n_ekt_closest=2.0)])
    assert "closest of the three models at 2 of 32 decided point(s)" in text
    assert "closest of the three at no point" in rd.what_this_says([_claim("mkt_dense", "refuted", n_decided=3.0)])


def test_claim_mkt_dense_counts_where_ekt_is_closest() -> None:
    at_ekt = _row(0.7, 0.57, rd.model_T("ekt", 0.57, 0.7) or math.nan, 0.002)
    c = rd.claim_mkt_dense([at_ekt])
    assert c.numbers["n_ekt_closest"] == 1 and "EKT is closer than both at 1: (0.7, 0.57) (+0.0 %)" in c.evidence
    assert rd.claim_mkt_dense([_row(0.7, 0.57, _kt(0.7, 0.57))]).numbers["n_ekt_closest"] == 0


def test_what_this_says_softness_sentence_follows_the_support() -> None:
    n = {"dem_rise": 0.007, "dem_rise_err": 0.004, "kstar_soft": 2e4, "kstar_stiff": 1e7, "phi": 0.5, "e": 0.9}
    text = rd.what_this_says([_claim("softness", "refuted", mkt_rise=0.79, **n)])
    assert "changes by +0.7 % +- 0.4 % between k* = 1e7 and 2e4, against +79 % for MKT" in text
    assert "is not what the DEM shows" in text
    assert "is what the DEM shows" in rd.what_this_says([_claim("softness", "confirmed", mkt_rise=0.008, **n)])
    assert "but not by MKT's amount" in rd.what_this_says([_claim("softness", "partly", mkt_rise=0.79, **n)])


def test_what_this_says_response_and_map_sentences_follow_the_numbers() -> None:
    resp = _claim("stiffness_response", "refuted", n_match=1.0, n_decided=40.0)
    assert "within 2 sigma of the DEM's at 1 of 40" in rd.what_this_says([resp])
    found = rd.what_this_says([], {0.9: 1e7, 0.99: None}, {"MKT closer": 3, "KT closer": 20, "undecided": 0})
    assert "from k* = 1e7 at e = 0.9; no threshold is found (none in the range, or not decided yet) at e = 0.99" in (
        found
    )
    assert "Of the map's 23 point(s): MKT closer 3, KT closer 20." in found
    none = rd.what_this_says([], {0.9: None, 0.99: None})
    assert "no threshold k* is found at any e" in none


def test_what_this_says_quotes_the_other_claims_verdicts() -> None:
    claims = [
        _claim("elastic_share", "refuted", "refuted at every e"),
        rd.Claim("Plane shear: KT is too cold in the core", "split: confirmed at e = 0.9", "ev", "partly"),
    ]
    text = rd.what_this_says(claims)
    assert "claim elastic_share: refuted at every e." in text
    assert "Plane shear: KT is too cold in the core: split: confirmed at e = 0.9." in text
    assert "confirmed at e = 0.95" in rd.what_this_says([_claim("elastic_share", "partly", "confirmed at e = 0.95")])


# ------------------------------------------------------------------ the stored runs, checked independently
STORE = Path(__file__).resolve().parents[2] / "docs" / "data" / "dem-simple-shear.csv"


def _stored() -> list[dict]:
    """docs/data/dem-simple-shear.csv read with csv here (not read_store): k* = 1e5, N = 2000, strain 100."""
    with STORE.open(newline="") as handle:
        return [
            r
            for r in csv.DictReader(handle)
            if float(r["kstar"]) == 1e5 and r["particles"] == "2000" and float(r["strain"]) >= 100
        ]


def _sigma(r: dict) -> float | None:
    t, err = float(r["T_star"]), float(r["T_star_err"])
    if r["steady"] == "true":
        return err
    return max(abs(float(r["trend_rel"])) * t, err) if r["trend_rel"] else None


def test_kt_dilute_on_the_store_against_a_direct_computation() -> None:
    from pydriver.report.kstar_map import read_store
    from pydriver.theory.homogeneous import simple_shear

    largest: dict[float, float] = {}
    for r in _stored():
        e, phi, t = float(r["e"]), float(r["phi"]), float(r["T_star"])
        if phi <= 0.4 and _sigma(r) is not None:
            kt = simple_shear(phi, e, "kt").T_star
            assert kt is not None
            largest[e] = max(largest.get(e, 0.0), abs(kt / t - 1))
    c = rd.claim_kt_dilute(read_store(STORE))
    assert sorted(largest) == [0.7, 0.8, 0.9, 0.95, 0.99]
    for e, dev in largest.items():
        assert c.numbers[f"max_abs_dev@{e:g}"] == pytest.approx(dev, rel=1e-12)
        assert f"{100 * dev:.1f} % at e = {e:g}" in c.verdict
    assert largest[0.95] > 0.04  # the hand-written page's "within 4 % for e >= 0.95" is not what the rows say


def test_mkt_dense_on_the_store_against_a_direct_count() -> None:
    from pydriver.report.kstar_map import read_store
    from pydriver.theory.homogeneous import simple_shear

    mkt_closer = decided = 0
    for r in _stored():
        e, phi, t, s = float(r["e"]), float(r["phi"]), float(r["T_star"]), _sigma(r)
        if phi > 0.57 or s is None:
            continue
        decided += 1
        kt, mkt = simple_shear(phi, e, "kt").T_star, simple_shear(phi, e, "mkt", kstar=1e5)
        assert kt is not None
        if mkt.steady and mkt.T_star is not None:
            mid = 0.5 * (kt + mkt.T_star)  # closer's midpoint rule, written out here
            mkt_closer += abs(t - mid) > 2 * s and (t > mid) == (mkt.T_star > mid)
    c = rd.claim_mkt_dense(read_store(STORE))
    assert (c.numbers["n_mkt"], c.numbers["n_decided"]) == (mkt_closer, decided)
    assert c.support == rd.share_support(mkt_closer, decided)
    assert f"MKT closer at {mkt_closer} of {decided} decided" in c.verdict
