"""Probes against hand-computed answers: stress virial, elastic energy, slices, block errors, steady test."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import make_system

from dem.boundaries import Geometry
from dem.probes import block_average, slice_profiles, snapshot, steady_state_test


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


@pytest.mark.parametrize("n", [2, 3, 4, 5, 9])
def test_block_average_of_a_few_samples_is_their_standard_error(n: int):
    """Short runs give 2-9 samples: below the smallest block count each sample is its own block, and the
    error is scipy's standard error of the mean (it used to raise for 2-4 samples)."""
    from scipy.stats import sem

    x = np.random.default_rng(n).normal(size=n)
    m, e = block_average(x)
    assert m == pytest.approx(float(np.mean(x)))
    if n < 5:
        assert e == pytest.approx(float(sem(x)))
    else:  # at least one block count fits: the block estimate
        assert math.isfinite(e) and e > 0.0


def _cloud(n_per_slice: int, nslices: int, H: float, G: float, T0: float, seed: int):
    """Free particles spread evenly in y over [0, H] with u_x = G (y - H/2) plus Maxwellian noise of T0."""
    from types import SimpleNamespace

    rng = np.random.default_rng(seed)
    n = n_per_slice * nslices
    y = rng.random(n) * H
    pos = np.column_stack([rng.random(n), y, rng.random(n)])
    vel = rng.normal(scale=math.sqrt(T0), size=(n, 3))
    vel[:, 0] += G * (y - 0.5 * H)
    return SimpleNamespace(
        pos=pos,
        vel=vel,
        mass=np.full(n, 2.0),
        radius=np.full(n, 1e-3),
        free=np.ones(n, np.int8),
        geo=Geometry(1.0, H, 1.0, periodic_y=False),
    )


def test_slice_temperature_is_about_the_in_slice_linear_profile():
    # a strong linear shear across each slice plus known thermal noise: T comes back as the noise alone,
    # where T about the slice mean would add (G h)^2/36 (h the slice width), here 9x the noise
    H, ns, T0 = 1.0, 5, 1e-2
    G = 6.0 * math.sqrt(9 * T0) / (H / ns)
    prof = slice_profiles(_cloud(4000, ns, H, G, T0, seed=3), 0.0, H, ns)
    err = T0 * math.sqrt(2.0 / (3 * 4000))  # standard error of a chi^2 mean, 3 components x n
    assert np.all(np.abs(prof["T"] - T0) < 5 * err), prof["T"]
    assert np.allclose(prof["dudy"], G, rtol=0.02)
    assert np.allclose(prof["ux"], G * (prof["y"] - 0.5 * H), atol=0.02 * G * H / ns)
    # the slice-mean temperature the probe used before differs by the in-slice shear, far outside the error
    excess = (G * H / ns) ** 2 / 36.0
    assert excess > 50 * err


def test_slice_temperature_without_shear_is_unchanged():
    prof = slice_profiles(_cloud(3000, 4, 1.0, 0.0, 4e-3, seed=4), 0.0, 1.0, 4)
    assert np.all(np.abs(prof["T"] / 4e-3 - 1.0) < 5 * math.sqrt(2.0 / 9000))
