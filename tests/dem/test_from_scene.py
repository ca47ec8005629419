"""dem.scenes.from_scene: the DEM dataclass for a pydriver.theory.scene scene, its derived values the scene's."""
from __future__ import annotations

from unittest import mock

import numpy as np
import pytest

import dem.scenes as ds
from pydriver.theory import scene as sc


class _FakeSystem:
    def __init__(self, geo, pos, vel, radius, mass, free, kn, e, dt, skin, **kw):
        self.geo, self.radius, self.mass, self.free, self.kn, self.dt = geo, radius, mass, free, kn, dt


def _build(p):
    """dem.scenes.build without numba (placement and System replaced): the derived values only."""
    with mock.patch.object(ds, "System", _FakeSystem), \
            mock.patch.object(ds, "place", lambda n, r, lo, hi, per, rng: np.zeros((int(n), 3))):
        return ds.build(p)


SCENES = [sc.SimpleShearScene(), sc.SimpleShearScene(tc=1e-4, mu=0.3, e=0.8, d=0.002, gammadot=3.0),
          sc.PlaneShearScene(), sc.PlaneShearScene(phi_mean=0.3, kn=2e4), sc.CoolingScene(),
          sc.CoolingScene(kn=50.0, phi=0.1), sc.CoolingScene(tc=0.02),
          sc.CoolingScene(psd="lognormal", psd_d50=0.008, psd_spread=0.2)]


@pytest.mark.parametrize("scene", SCENES, ids=lambda s: f"{s.NAME}-{s.identity()[:6]}")
def test_the_dem_builds_the_scenes_state(scene) -> None:
    p = ds.from_scene(scene)
    assert type(p) is ds.SCENES[scene.NAME]
    b = _build(p)
    assert b.t_dem == pytest.approx(scene.t_dem, rel=1e-12)
    assert b.info["kn"] == pytest.approx(scene.kn_value, rel=1e-12)
    assert (p.e, p.mu, p.kt_ratio, p.rho) == (scene.e, scene.mu, scene.kt_ratio, scene.rho)
    assert p.d == pytest.approx(scene.d, rel=1e-12)
    if isinstance(scene, sc.PlaneShearScene):
        assert (b.gammadot, b.n_free) == (scene.gammadot, scene.n_free)
        box = scene.L * scene.H * scene.W  # phi_mean's count rounds: the fraction of the count
        assert b.info["phi_box"] == pytest.approx(scene.n_free * np.pi * scene.d ** 3 / 6.0 / box, rel=1e-12)
    elif scene.psd == "none":  # with a psd the box holds the sampled volume, the scene's is at d
        assert b.info["L"] == pytest.approx(scene.box_side, rel=1e-12)
    if isinstance(scene, sc.SimpleShearScene):
        assert p.T0 * (p.gammadot * p.d) ** 2 == pytest.approx(scene.T0, rel=1e-15)  # the DEM's T0 is T0*
    if isinstance(scene, sc.CoolingScene):
        assert b.info["t_E0"] == pytest.approx(scene.t_E0, rel=1e-12)


def test_the_numerics_are_the_dems() -> None:
    n = sc.DemNumerics(threads=2, seed=9, strain=5.0, dt=1e-6, samples=40, time_tE=3.0, slices=8)
    p = ds.from_scene(sc.SimpleShearScene(), n)
    assert (p.threads, p.seed, p.strain, p.dt, p.samples) == (2, 9, 5.0, 1e-6, 40)
    assert ds.from_scene(sc.CoolingScene(), n).time_tE == 3.0
    plane = ds.from_scene(sc.PlaneShearScene(), n)
    assert (plane.slices, plane.time) == (8, 60.0)  # time = 0: the DEM's 60 s of shear
    assert ds.from_scene(sc.PlaneShearScene(), n.with_(time=5.0)).time == 5.0
    assert ds.from_scene(sc.PlaneShearScene()).time == sc.DemNumerics.for_scene("plane-shear").time
