"""Fixtures shared by every test folder.

`dem_build`: dem.scenes.build without numba (no kernel compiles): the random placement and dem.system.System
are replaced, so a scene's dataclass gives its derived values (t_DEM, k_n, the box, the wall particles) in
milliseconds; the systems it made are in `dem_build.systems`.
`e_checks`: the places (folder/file:function, the first caller outside validation.py) of every range check of
the restitution e from the fixture's start: pydriver.theory.validation.check_range named e, however it is
reached (a scene's construction, a formula's guard, check_restitution).
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest


class FakeSystem:
    """dem.system.System's stand-in: keeps what build() gave it."""

    def __init__(self, geo, pos, vel, radius, mass, free, kn, e, dt, skin, **kw):
        self.geo, self.pos, self.vel, self.radius, self.mass, self.free = geo, pos, vel, radius, mass, free
        self.kn, self.e, self.dt, self.skin, self.options = kn, e, dt, skin, kw


@pytest.fixture
def dem_build(monkeypatch: pytest.MonkeyPatch) -> Callable[[Any], Any]:
    """dem.scenes.build(p) with the numba placement and System replaced (FakeSystem); `.systems` lists them."""
    import dem.scenes as ds

    made: list[FakeSystem] = []

    class Counted(FakeSystem):
        def __init__(self, *args: Any, **kw: Any) -> None:
            super().__init__(*args, **kw)
            made.append(self)

    monkeypatch.setattr(ds, "System", Counted)
    monkeypatch.setattr(ds, "place", lambda n, radius, lo, hi, periodic, rng: np.zeros((int(n), 3)))

    def build(p: Any) -> Any:
        return ds.build(p)

    build.systems = made  # type: ignore[attr-defined]
    return build


@pytest.fixture
def e_checks(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """Where e's range was checked from now on (see the module's doc); the list grows as checks happen."""
    from pydriver.theory import validation

    original = validation.check_range
    places: list[str] = []

    def counted(name: str, value: Any, *args: Any, **kwargs: Any) -> Any:
        if name == "e":
            frame = sys._getframe(1)
            while frame.f_back is not None and frame.f_code.co_filename.endswith("validation.py"):
                frame = frame.f_back
            path = Path(frame.f_code.co_filename)
            places.append(f"{path.parent.name}/{path.name}:{frame.f_code.co_name}")
        return original(name, value, *args, **kwargs)

    for module in list(sys.modules.values()):
        if (
            getattr(module, "__name__", "").startswith(("pydriver", "dem"))
            and getattr(module, "check_range", None) is original
        ):
            monkeypatch.setattr(module, "check_range", counted)
    return places
