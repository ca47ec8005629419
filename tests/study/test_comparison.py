"""Profile comparison helpers against answers worked out by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pydriver.study.comparison import Profile, dem_wall_slip, profile_errors, relative_error, relative_l2


def test_relative_l2_known_value() -> None:
    ref = np.array([1.0, 2.0, 2.0])
    assert relative_l2(ref * 1.1, ref) == pytest.approx(0.1, rel=1e-14)
    assert relative_l2(ref + np.array([0.0, 0.0, 3.0]), ref) == pytest.approx(
        math.sqrt(3.0) / math.sqrt(3.0), rel=1e-14
    )


def test_dem_wall_slip_of_a_linear_profile() -> None:
    """u = -0.08 + 0.8 y on [0, 0.2] with walls at -0.1, +0.1: slip 0.02 at both walls."""
    y = (np.arange(20) + 0.5) * 0.01
    prof = Profile(y, -0.08 + 0.8 * y, np.ones(20), np.full(20, 0.4))
    assert dem_wall_slip(prof, U=0.2, H=0.2) == pytest.approx(0.02, rel=1e-12)


def test_profile_errors_interpolate_and_skip_wall_slices() -> None:
    y_dem = (np.arange(20) + 0.5) * 0.01
    dem = Profile(y_dem, y_dem.copy(), 1 + y_dem, np.full(20, 0.5))
    dem.T[0] = 100.0  # a wall-slice outlier that must not count
    y_fine = np.linspace(0, 0.2, 401)
    model = Profile(y_fine, y_fine.copy(), 1 + y_fine, np.full(401, 0.55))
    err = profile_errors(model, dem)
    assert err["L2_T"] == pytest.approx(0.0, abs=1e-14) and err["L2_u"] == pytest.approx(0.0, abs=1e-14)
    assert err["L2_phi"] == pytest.approx(0.1, rel=1e-12)


def test_relative_error_handles_missing() -> None:
    assert relative_error(1.1, 1.0) == pytest.approx(0.1)
    assert math.isnan(relative_error(None, 1.0)) and math.isnan(relative_error(1.0, float("nan")))


def test_dem_error_against_run_length_falls_as_one_over_root_length() -> None:
    """Independent samples of known spread: the error of the mean over L samples is sigma/sqrt(L)."""
    from pydriver.study.comparison import error_against_run_length, run_length_for_error

    rng = np.random.default_rng(7)
    t = np.arange(20000) * 0.01
    x = 2.0 + 0.2 * rng.standard_normal(t.size)
    rows = error_against_run_length(t, x, t_start=0.0)
    for r in rows:
        expected = 0.2 / math.sqrt(r["samples"]) / 2.0
        # the DEM's estimator is the largest of three block estimates: conservative, never far below the truth
        assert 0.7 < r["rel_error"] / expected < 2.0
    errors = [r["rel_error"] for r in rows]
    assert errors[0] > 3 * errors[-1]  # 16x the length: about 4x smaller
    length, extrapolated = run_length_for_error(rows, errors[-1] / 2)  # half the error: four times as long
    assert 0.5 < length / (4 * rows[-1]["length_s"]) < 2.0 and extrapolated  # error^2 of the estimator
