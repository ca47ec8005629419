"""The steady test on synthetic series whose answer is known: stationary AR(1) noise and the same noise
with a linear drift. The trend test must flag drifts that two halves miss, and keep false alarms rare."""
from __future__ import annotations

import math

import numpy as np
import pytest

from dem.probes import steady_state_test, trend_test


def ar1(n: int, a: float, rng: np.random.Generator) -> np.ndarray:
    """Stationary AR(1), unit variance, lag-1 correlation a."""
    eps = rng.normal(size=n) * math.sqrt(1.0 - a * a)
    x = np.empty(n)
    x[0] = rng.normal()
    for i in range(1, n):
        x[i] = a * x[i - 1] + eps[i]
    return x


def sem(n: int, a: float) -> float:
    """Standard error of the mean of n AR(1) samples (integrated correlation (1 + a)/(1 - a))."""
    return math.sqrt((1.0 + a) / (1.0 - a) / n)


N = 200  # the default window: 400 samples, second half


@pytest.mark.parametrize("a", [0.0, 0.9])
def test_trend_estimate_and_its_error_are_calibrated(a):
    # the fitted trend is unbiased and its stated error matches the spread over independent series
    rng = np.random.default_rng(11)
    D = 5.0 * sem(N, a)
    res = [trend_test(ar1(N, a, rng) + np.linspace(0.0, D, N)) for _ in range(300)]
    tr = np.array([r["trend"] for r in res])
    err = np.array([r["trend_err"] for r in res])
    spread = tr.std(ddof=1)
    assert abs(tr.mean() - D * (1 - 1 / 20)) < 4 * spread / math.sqrt(tr.size)  # block centres span (K-1)/K
    assert 0.6 < np.median(err) / spread < 1.5


@pytest.mark.parametrize("a", [0.0, 0.8, 0.9])
def test_stationary_series_are_mostly_steady(a):
    rng = np.random.default_rng(5)
    calls = [steady_state_test(1.0 + 0.05 * ar1(N, a, rng)) for _ in range(300)]
    false_alarm = np.mean([not c["steady"] for c in calls])
    assert false_alarm < 0.12, false_alarm


@pytest.mark.parametrize("a", [0.0, 0.9])
def test_slow_drift_is_caught_where_two_halves_miss_it(a):
    # a drift of 12 standard errors of the mean across the window: the halves test alone catches
    # under 2/3 of them, the trend test (and so steady_state_test) at least 3/4 and clearly more
    rng = np.random.default_rng(7)
    D = 12.0 * sem(N, a)
    calls = [steady_state_test(ar1(N, a, rng) + np.linspace(0.0, D, N)) for _ in range(300)]
    caught = np.mean([not c["steady"] for c in calls])
    halves = np.mean([not c["halves_agree"] for c in calls])
    assert caught >= 0.75 and halves < 0.65 and caught > halves + 0.15, (caught, halves)
    assert all(c["trend"] > 0 for c in calls if not c["no_trend"])


def test_short_or_constant_series():
    assert not steady_state_test(np.ones(6))["steady"]  # too short to judge
    assert steady_state_test(np.ones(200))["steady"]
    assert not steady_state_test(np.linspace(0.0, 1.0, 200))["steady"]
