"""Optional tangential spring with Coulomb limit and rotation (mu > 0): conservation laws and limits."""

from __future__ import annotations

import numpy as np
import pytest

from dem.boundaries import Geometry
from dem.contact import contact_time
from dem.system import System


def _pair(mu: float, b: float = 0.5, e: float = 0.8):
    kn = 1e4
    dt = contact_time(kn, e, 0.5) / 100.3
    geo = Geometry(12.0, 12.0, 12.0)
    pos = np.array([[5.0, 6.0, 6.0], [6.05, 6.0 + b, 6.0]])
    vel = np.array([[0.5, 0, 0], [-0.5, 0, 0]])
    s = System(
        geo, pos, vel, np.full(2, 0.5), np.full(2, 1.0), np.ones(2, np.int8), kn, e, dt, 0.2, sort_every=0, mu=mu
    )
    return s


def _angular_momentum(s):
    I = 0.4 * s.mass * s.radius**2
    return (s.mass[:, None] * np.cross(s.pos, s.vel)).sum(axis=0) + (I[:, None] * s.omega).sum(axis=0)


@pytest.mark.parametrize("mu", [0.1, 0.5, 5.0])
def test_oblique_frictional_collision_conserves_momenta(mu):
    s = _pair(mu)
    P0 = (s.mass[:, None] * s.vel).sum(axis=0)
    L0 = _angular_momentum(s)
    s.run(int(0.2 / s.dt) + int(2 * 50.3 * 2))
    assert np.linalg.norm(s.omega) > 1e-3  # the collision spun the spheres
    np.testing.assert_allclose((s.mass[:, None] * s.vel).sum(axis=0), P0, atol=1e-12)
    np.testing.assert_allclose(_angular_momentum(s), L0, atol=1e-10)
    assert s.omega[0, 2] == pytest.approx(s.omega[1, 2], rel=1e-9)  # equal spheres spin alike
    # energy is not created
    E = 0.5 * (s.mass[:, None] * s.vel**2).sum() + 0.5 * (0.4 * s.mass * s.radius**2 * (s.omega**2).sum(axis=1)).sum()
    assert E < 0.25 + 1e-12


def test_coulomb_limit_and_frictionless_equivalence():
    # tiny mu: the tangential impulse is at most mu times the normal one
    s = _pair(0.05)
    v0 = s.vel.copy()
    s.run(int(0.3 / s.dt))
    n = np.array([np.sqrt(1 - 0.25), 0.5, 0.0])  # approximate contact normal (b = 0.5 d)
    J = (s.vel[1] - v0[1]) * s.mass[1]
    Jn = abs(J @ n)
    Jt = np.linalg.norm(J - (J @ n) * n)
    assert Jt <= 0.05 * Jn * 1.05 + 1e-12
    # mu = 0 takes the frictionless path: no rotation at all
    s0 = _pair(0.0)
    s0.run(int(0.3 / s0.dt))
    assert np.all(s0.omega == 0.0)


def test_frictional_shear_runs_and_restarts_bit_identically():
    from dem.scenes import SimpleShear, build

    p = SimpleShear(d=1.0, rho=1.0, phi=0.45, particles=300, kstar=1e4, strain=1.0, mu=0.5)
    a = build(p).system
    a.run(800)
    assert np.abs(a.omega).max() > 0 and a.nb_xi.shape == (a.nb_idx.shape[0], 3)
    state = {k: np.copy(v) for k, v in a.state_dict().items()}
    a.run(1200)
    b = build(p).system
    b.load_state(state)
    b.run(1200)
    assert a.n_builds > 2
    assert np.array_equal(a.pos, b.pos) and np.array_equal(a.omega, b.omega)
    # the history survives rebuilds: some listed pairs in contact carry a nonzero spring
    assert np.count_nonzero(np.linalg.norm(a.nb_xi, axis=1)) > 0
