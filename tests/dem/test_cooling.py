"""Homogeneous cooling follows Haff's law in the dilute limit (docs/model.md section 9)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import dem
from dem.scenes import Cooling, g0_torquato, haff


def test_haff_reference_values():
    # docs/model.md section 9: T/T0 at t/t_E0 = 100
    assert haff(100.0, 0.7) == pytest.approx(3.085e-3, rel=2e-3)
    assert haff(100.0, 0.9) == pytest.approx(1.868e-2, rel=2e-3)
    assert haff(100.0, 0.99) == pytest.approx(0.3616, rel=2e-3)


def test_cooling_follows_haff():
    n, phi, e = 2000, 0.05, 0.9
    r = dem.run(
        Cooling(
            d=1.0,
            rho=6.0 / math.pi,
            T0=1.0,
            phi=phi,
            e=e,
            particles=n,
            tc_tE0=0.01,
            time_tE=20.0,
            samples=40,
            skin=0.3,
            avg_from=0.25,
        )
    )
    tE = r.info["t_E0"]
    t = r.series["t"] / tE
    ratio = (r.series["T"] / 1.0) / haff(t, e)
    sigma = math.sqrt(2.0 / (3.0 * n))  # relative fluctuation of one sample of T
    late = t > 5.0
    assert haff(t[-1], e) < 0.25  # the gas cooled by more than a factor 4
    assert np.max(np.abs(ratio - 1.0)) < 4.0 * sigma
    # the soft contact (t_DEM = 0.01 t_E0) dissipates slightly less than hard spheres: allow +2 %
    assert -0.02 < np.mean(ratio[late]) - 1.0 < 0.03
    # collision count against Enskog's rate 24/d phi g0 sqrt(T/pi) (twice eq. 9's 1/t_E)
    ts, Ts = r.series["t"], r.series["T"]
    w = ts >= ts[0] + (ts[-1] - ts[0]) * 0.25 - 1e-12
    rate = 24.0 * phi * g0_torquato(phi) * np.sqrt(Ts / math.pi)
    mean_rate = np.trapezoid(rate[w], ts[w]) / (ts[w][-1] - ts[w][0])
    assert r.collision_frequency == pytest.approx(mean_rate, rel=0.06)
    assert r.tc_ratio == pytest.approx(1.0, abs=0.05)  # binary collisions last t_DEM
