"""Probes against hand-computed answers: stress virial, elastic energy, slices, block errors, steady test."""
from __future__ import annotations

import math

import numpy as np
import pytest

from dem.boundaries import Geometry
from dem.probes import block_average, slice_profiles, snapshot, steady_state_test
from conftest import make_system


def test_virial_and_elastic_energy_of_one_contact():
    geo = Geometry(10.0, 10.0, 10.0)
    s = make_system([[4.0, 5.0, 5.0], [4.9, 5.0, 5.0]], np.zeros((2, 3)), geo, k_n=1e3, e=1.0)
    snap = snapshot(s)
    fn = 1e3 * 0.1
    assert snap.E_el == pytest.approx(0.5 * 1e3 * 0.01)
    assert snap.stress[0, 0] == pytest.approx(fn * 0.9 / 1000.0)  # r f / V, compressive positive
    assert snap.stress[1, 1] == pytest.approx(0.0, abs=1e-15)
    assert snap.p == pytest.approx(fn * 0.9 / 3000.0)
    assert snap.contacts == 1 and snap.T == 0.0


def test_kinetic_temperature_about_shear_profile():
    geo = Geometry(10.0, 10.0, 10.0, lees_edwards=True, gammadot=2.0)
    pos = [[1.0, 2.0, 1.0], [6.0, 8.0, 6.0]]
    vel = [[2.0 * (2.0 - 5.0) + 0.3, 0.0, 0.0], [2.0 * (8.0 - 5.0) - 0.3, 0.0, 0.0]]
    s = make_system(pos, vel, geo)
    snap = snapshot(s)
    assert snap.T == pytest.approx(0.09 / 3.0)
    assert snap.stress_kin[0, 0] == pytest.approx(2 * 0.09 / 1000.0)


def test_slice_profiles_volume_fraction_exact():
    geo = Geometry(4.0, 4.0, 4.0, periodic_y=False, ylo=-1.0, ylen=6.0)
    s = make_system([[1.0, 1.0, 1.0], [3.0, 2.0, 3.0]], [[1.0, 0, 0], [3.0, 0, 0]], geo)
    prof = slice_profiles(s, 0.0, 4.0, 4)
    vol = 2 * 4 / 3 * math.pi * 0.125
    assert np.sum(prof["phi"] * 16.0) == pytest.approx(vol)  # slab volumes are 4 x 1 x 4
    # each sphere straddles two slabs equally: slabs 0 and 2 hold half a sphere, slab 1 two halves
    assert prof["phi"][1] == pytest.approx(2 * prof["phi"][0]) and prof["phi"][2] == pytest.approx(prof["phi"][0])
    assert prof["ux"][1] == pytest.approx(1.0)


def test_block_average_and_steady_state():
    rng = np.random.default_rng(0)
    x = 1.0 + 0.1 * rng.normal(size=4000)
    m, e = block_average(x)
    assert m == pytest.approx(1.0, abs=4 * e)
    assert e == pytest.approx(0.1 / math.sqrt(4000), rel=0.5)
    assert steady_state_test(x)["steady"]
    assert not steady_state_test(x + np.linspace(0, 0.5, x.size))["steady"]
