"""Every verdict of the report flips when its numbers cross the line it is drawn at.

The numbers are made up on purpose, one set on each side of each verdict; the sentence must follow them."""

from __future__ import annotations

import math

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
