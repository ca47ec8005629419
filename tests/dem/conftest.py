"""Shared helpers for the DEM tests (small scenes: numba compiles once and caches)."""

from __future__ import annotations

import numpy as np
import pytest

from dem.boundaries import Geometry
from dem.system import System


def make_system(
    pos, vel, geo: Geometry, k_n=1e4, e=0.9, dt=None, skin=0.2, radius=0.5, mass=1.0, track=False
) -> System:
    from dem.contact import contact_time

    n = len(pos)
    if dt is None:
        dt = contact_time(k_n, e, mass / 2) / 50.0
    return System(
        geo,
        np.array(pos, float),
        np.array(vel, float),
        np.full(n, radius),
        np.full(n, mass),
        np.ones(n, np.int8),
        k_n,
        e,
        dt,
        skin,
        track_contacts=track,
    )


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)
