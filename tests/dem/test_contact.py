"""Binary collisions of the LSD model against its analytic solution (docs/model.md sections 3.3 and 9)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import make_system

from dem.boundaries import Geometry
from dem.contact import contact_time, damping_coefficient


def test_contact_time_formula_and_arrays():
    kn, e, m = 2.0e5, 0.9, 0.5
    t = contact_time(kn, e, m)
    assert isinstance(t, float)
    assert t == pytest.approx(math.sqrt((math.pi**2 + math.log(e) ** 2) * m / kn), rel=1e-14)
    g = damping_coefficient(kn, e, m)
    # eq. 16 of the paper with m_eff = m/2: t_DEM = pi (2 k/m - gamma^2/4)^-1/2, here with m = 2 m_eff
    assert t == pytest.approx(math.pi / math.sqrt(kn / m - g**2 / 4), rel=1e-12)
    arr = contact_time(np.array([1e4, 1e5]), np.array([0.7, 1.0]), 1.0)
    assert arr.shape == (2,)
    assert arr[1] == pytest.approx(math.pi * math.sqrt(1.0 / 1e5))
    assert damping_coefficient(1e4, 1.0, 1.0) == 0.0


@pytest.mark.parametrize(
    "kw, name",
    [
        ({"k_n": -1.0}, "k_n"),
        ({"e": 0.0}, "e"),
        ({"e": 1.2}, "e"),
        ({"m_eff": 0.0}, "m_eff"),
        ({"e": np.array([0.5, 2.0])}, "e"),
        ({"k_n": float("nan")}, "k_n"),
    ],
)
def test_contact_validation(kw, name):
    args = {"k_n": 1e4, "e": 0.9, "m_eff": 1.0}
    args.update(kw)
    with pytest.raises(ValueError, match=rf"^{name} = .*allowed"):
        contact_time(**args)
    with pytest.raises(ValueError, match=rf"^{name} = "):
        damping_coefficient(**args)


def _collide(e: float, steps_per_contact: float, speed: float = 1.0, b: float = 0.0):
    """Head-on (b = 0) or oblique collision of two unit-mass spheres; returns (restitution, contact time / t_DEM,
    tangential velocity change). Contact times from linear interpolation of the overlap's zero crossings."""
    kn = 1e4
    tD = contact_time(kn, e, 0.5)
    dt = tD / steps_per_contact
    geo = Geometry(12.0, 12.0, 12.0)
    pos = [[5.0, 6.0, 6.0], [6.05, 6.0 + b, 6.0]]
    vel = [[0.5 * speed, 0, 0], [-0.5 * speed, 0, 0]]
    s = make_system(pos, vel, geo, k_n=kn, e=e, dt=dt)
    n_hat0 = np.array([1.05, b, 0.0]) / math.hypot(1.05, b)
    vn0 = (s.vel[1] - s.vel[0]) @ n_hat0
    vt0 = (s.vel[1] - s.vel[0]) - vn0 * n_hat0
    ov_prev, t_prev, t_in, t_out = None, None, None, None
    for _ in range(int(3 * (0.05 + tD * speed) / (speed * dt)) + 200):
        r = np.linalg.norm(s.pos[1] - s.pos[0])
        ov = 1.0 - r
        if ov_prev is not None:
            if ov_prev <= 0 < ov:
                t_in = t_prev + dt * (-ov_prev) / (ov - ov_prev)
            if ov_prev > 0 >= ov and t_in is not None:
                t_out = t_prev + dt * ov_prev / (ov_prev - ov)
                break
        ov_prev, t_prev = ov, s.t
        s.run(1)
    s.run(5)
    rel = s.pos[1] - s.pos[0]
    nh = rel / np.linalg.norm(rel)
    dv = s.vel[1] - s.vel[0]
    vn1 = dv @ nh
    vt1 = dv - vn1 * nh
    return -vn1 / vn0, (t_out - t_in) / tD, np.linalg.norm(vt1 - vt0) / max(np.linalg.norm(vt0), 1e-300)


@pytest.mark.parametrize("e", [0.5, 0.9, 1.0])
def test_binary_collision_restitution_and_duration_converge(e):
    errs_e, errs_t = [], []
    for nd in (50.3, 100.3, 200.3):
        eps, tc, _ = _collide(e, nd)
        errs_e.append(abs(eps - e))
        errs_t.append(abs(tc - 1.0))
    # first order in dt (the dashpot sees the half-step velocity), so errors halve with dt
    assert errs_e[0] < 0.02 and errs_t[0] < 0.02, (errs_e, errs_t)
    if e < 1.0:
        assert errs_e[2] < 0.6 * errs_e[0] and errs_e[1] < 0.6 * errs_e[0], errs_e
    else:
        assert max(errs_e) < 1e-3
    assert errs_t[2] < 0.01


def test_restitution_independent_of_speed():
    # linear spring-dashpot: e does not depend on the impact speed
    e1, t1, _ = _collide(0.8, 100.3, speed=0.3)
    e2, t2, _ = _collide(0.8, 100.3, speed=3.0)
    assert e1 == pytest.approx(e2, rel=2e-3)
    assert t1 == pytest.approx(t2, rel=2e-3)
