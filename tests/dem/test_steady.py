"""The steady test on synthetic series whose answer is known: stationary AR(1) noise, and the same noise
plus a linear drift, a ramp that ends early, or an exponential relaxation. The test must flag those that
two halves of the window miss, and keep false alarms rare where the window is long against the noise's
correlation time."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dem.probes import _block_error, steady_since, steady_state_test, trend_test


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


def halves_agree(x: np.ndarray) -> bool:
    """The test dem used before: the two halves agree within 3 combined block errors (5 blocks each)."""
    h = x.size // 2
    return abs(x[h:].mean() - x[:h].mean()) <= 3.0 * math.hypot(_block_error(x[:h], 5), _block_error(x[h:], 5))


N = 200  # the default window: 400 samples, second half
t01 = np.linspace(0.0, 1.0, N)


def rate(make, test, n=300, seed=7) -> float:
    rng = np.random.default_rng(seed)
    return float(np.mean([not test(make(rng)) for _ in range(n)]))


def steady(x) -> bool:
    return bool(steady_state_test(x)["steady"])


@pytest.mark.parametrize("a", [0.0, 0.9])
def test_trend_estimate_is_unbiased_and_its_error_calibrated(a):
    rng = np.random.default_rng(11)
    D = 5.0 * sem(N, a)
    res = [trend_test(ar1(N, a, rng) + np.linspace(0.0, D, N)) for _ in range(300)]
    tr = np.array([r["trend"] for r in res])
    err = np.array([r["trend_err"] for r in res])
    spread = tr.std(ddof=1)
    assert abs(tr.mean() - D * (1 - 1 / 20)) < 4 * spread / math.sqrt(tr.size)  # block centres span (K-1)/K
    assert 0.6 < np.median(err) / spread < 1.6


@pytest.mark.parametrize("a, n, most", [(0.0, N, 0.10), (0.8, N, 0.17), (0.9, N, 0.24), (0.9, 4 * N, 0.12)])
def test_stationary_series_are_mostly_steady(a, n, most):
    # false alarms grow as the window shortens against the correlation time (0.9: 19 samples): run longer
    fa = rate(lambda rng: 1.0 + 0.05 * ar1(n, a, rng), steady, seed=5)
    assert fa < most, fa


@pytest.mark.parametrize("a", [0.0, 0.9])
def test_slow_linear_drift_is_caught(a):
    # 12 standard errors of the mean across the window: caught in at least 70 % of the series, more
    # often than by two halves
    D = 12.0 * sem(N, a)
    caught = rate(lambda rng: ar1(N, a, rng) + D * t01, steady)
    assert caught >= 0.7 and caught > rate(lambda rng: ar1(N, a, rng) + D * t01, halves_agree) + 0.1, caught


@pytest.mark.parametrize("a", [0.0, 0.9])
def test_a_relaxation_at_the_start_is_caught_where_two_halves_miss_it(a):
    # a ramp over the first 30 % (40 standard errors high at the start), or an exponential relaxation
    # (time constant a quarter of the window, 20 standard errors): the halves test is fooled by the
    # ramp inflating its own first-half error; the start-against-end test is not
    S = sem(N, a)

    def ramp(rng):
        return ar1(N, a, rng) + 40.0 * S * np.clip(1.0 - t01 / 0.3, 0.0, None)

    def relax(rng):
        return ar1(N, a, rng) + 20.0 * S * np.exp(-t01 / 0.25)

    assert rate(ramp, steady) >= 0.85 and rate(ramp, halves_agree) < 0.5
    assert rate(relax, steady) >= 0.75


def test_short_or_constant_series():
    assert not steady(np.ones(6))  # too short to judge
    assert steady(np.ones(200))
    assert not steady(np.linspace(0.0, 1.0, 200))


def test_steady_since_finds_the_end_of_a_ramp():
    # a ramp of 40 noise units over the first 30 % of the run, then stationary AR(1): the first start
    # from which every later start passes lies near the ramp's end (90 s)
    rng = np.random.default_rng(3)
    n = 2000
    t = np.linspace(0.0, 300.0, n)
    found = np.array([steady_since(t, ar1(n, 0.9, rng) + 40.0 * np.clip(1.0 - t / 90.0, 0.0, None)) for _ in range(20)])
    ok = found[np.isfinite(found)]  # NaN: some later window failed by chance (a false alarm)
    assert ok.size >= 17 and np.all(ok >= 60.0) and np.median(ok) <= 135.0, found
    assert np.isnan(steady_since(t, np.linspace(0.0, 50.0, n) + ar1(n, 0.9, rng)))  # never settles
