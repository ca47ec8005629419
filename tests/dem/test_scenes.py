"""Scene set-up: the time step from the lightest pair of a polydisperse mix, and the particle-step budget."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dem.contact import contact_time
from dem.runner import check_budget, estimate_cost
from dem.scenes import Cooling, PlaneShear, SimpleShear, build


def _lightest_pair_brute(mass: np.ndarray, free: np.ndarray) -> float:
    # every pair that can touch, by brute force: free-free m_i m_j/(m_i + m_j), free-wall m_free
    mf = mass[free != 0]
    mm = mf[:, None] * mf[None, :] / (mf[:, None] + mf[None, :])
    np.fill_diagonal(mm, np.inf)
    best = float(mm.min())
    if np.any(free == 0):
        best = min(best, float(mf.min()))
    return best


@pytest.mark.parametrize(
    "params",
    [
        SimpleShear(d=1.0, rho=1.0, particles=300, phi=0.2, polydispersity=0.3, strain=1.0, kstar=2e4),
        Cooling(d=1.0, rho=6.0 / math.pi, T0=1.0, particles=300, polydispersity=0.4, time_tE=0.1),
        PlaneShear(particles=120, wall_count=0, L=0.08, H=0.08, W=0.064, polydispersity=0.3, time=0.1),
    ],
)
def test_time_step_from_the_lightest_pair(params):
    b = build(params)
    s = b.system
    t_min = contact_time(b.info["kn"], params.e, _lightest_pair_brute(s.mass, s.free))
    assert b.info["dt"] == pytest.approx(t_min / 50.0, rel=1e-12)
    assert b.info["dt"] < 0.95 * b.t_dem / 50.0  # the nominal pair's step would have been too long
    # a step between the two is refused, naming dt and the bound
    p2 = type(params)(**{**params.to_dict(), "dt": 0.5 * (t_min + b.t_dem) / 50.0})
    with pytest.raises(ValueError, match=r"dt=.* is too large: allowed 0 < dt <= t_DEM/50"):
        build(p2)


def test_monodisperse_step_is_unchanged():
    b = build(SimpleShear(d=1.0, rho=1.0, kstar=2e5, particles=100, phi=0.3, strain=1.0))
    assert b.info["dt"] == pytest.approx(b.t_dem / 50.0, rel=1e-12)


def test_paper_plane_shear_fits_the_default_budget():
    # the paper's case: 7500 particles, 60 s and 120 s of shear (and 300 s for the core's relaxation)
    for t in (60.0, 120.0, 300.0):
        p = PlaneShear(time=t)
        n, steps, ps = estimate_cost(p)
        assert n == 7505 and ps == n * steps
        check_budget(p, n, steps)  # no refusal
    # at this machine's ~1e7 particle-steps/s per thread, 1e11 particle-steps is ~3 h: refused, saying how
    with pytest.raises(ValueError) as exc:
        check_budget(PlaneShear(), 7505, int(2e7))
    msg = str(exc.value)
    assert "max_particle_steps=1e+11 is below the run's cost" in msg and "--set max_particle_steps=1e+12" in msg
    check_budget(PlaneShear(max_particle_steps=1e12), 7505, int(2e7))  # raised budget: allowed
