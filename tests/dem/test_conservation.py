"""Elastic gas conserves energy (kinetic + spring) to the integrator's order; momentum is conserved."""

from __future__ import annotations

import math

import numpy as np

from dem.probes import snapshot
from dem.scenes import Cooling, SimpleShear, build


def _energy(s) -> float:
    return s.kinetic_energy() + snapshot(s).E_el


def test_elastic_gas_conserves_energy():
    b = build(Cooling(d=1.0, rho=6.0 / math.pi, phi=0.3, e=1.0, particles=400, tc_tE0=0.05, T0=1.0))
    s = b.system
    E0 = _energy(s)
    es = []
    for _ in range(40):
        s.run(250)
        es.append(_energy(s))
    es = np.array(es)
    assert s.dur_cnt.sum() > 5 * s.n  # many collisions per particle
    # velocity Verlet: bounded O(dt^2) fluctuation, no drift
    assert np.max(np.abs(es / E0 - 1.0)) < 2e-3
    assert abs(np.mean(es[-10:]) - np.mean(es[:10])) / E0 < 5e-4


def test_momentum_conserved_dissipative():
    for scene in (
        Cooling(d=1.0, rho=6.0 / math.pi, T0=1.0, phi=0.4, e=0.7, particles=400, tc_tE0=0.05),
        SimpleShear(d=1.0, rho=1.0, phi=0.4, e=0.7, particles=400, kstar=1e4),
    ):
        s = build(scene).system
        g = s.geo
        P0 = (s.mass[:, None] * s.vel).sum(axis=0)
        Pp0 = (s.mass * (s.vel[:, 0] - g.gammadot * (s.pos[:, 1] - g.yc))).sum()
        s.run(3000)
        P1 = (s.mass[:, None] * s.vel).sum(axis=0)
        scale = np.sqrt((s.mass[:, None] * s.vel**2).sum() * s.mass.sum())
        if isinstance(scene, Cooling):
            np.testing.assert_allclose(P1, P0, atol=1e-11 * scale)
        else:
            # Lees-Edwards: a crossing changes vx by -+gammadot Ly, so lab x-momentum is not conserved, but the
            # peculiar one is exactly (pair forces cancel; d/dt sum m gammadot (y - yc) = gammadot P_y = 0)
            np.testing.assert_allclose(P1[1:], P0[1:], atol=1e-11 * scale)
            assert s.n_builds > 2
            Pp1 = (s.mass * (s.vel[:, 0] - g.gammadot * (s.pos[:, 1] - g.yc))).sum()
            assert abs(Pp1 - Pp0) < 1e-10 * scale
