"""The granularFoam case parameters of a pydriver.theory.scene scene (pydriver.foam.scenes.case_parameters)."""

from __future__ import annotations

import pytest

from pydriver.foam import scenes
from pydriver.theory import scene as sc
from pydriver.theory.validation import ParameterError


def _given(s: sc._Scene) -> dict:
    """The scene as `pydriver run --set` keys, written out by hand (tests/theory/test_scene.py's mapping)."""
    out = {k: getattr(s, k) for k in ("e", "d", "rho", "T0")}
    out.update({"kstar": s.kstar} if s.kstar is not None else {"tc": s.t_dem})
    if isinstance(s, sc.SimpleShearScene):
        out.update(phi=s.phi, gammadot=s.gammadot)
    elif isinstance(s, sc.PlaneShearScene):
        out.update(U=s.U, H=s.H, L=s.L, W=s.W, particles=s.n_particles)
    else:
        out.update(phi=s.phi)
    return out


@pytest.mark.plumbing
@pytest.mark.parametrize("name", list(sc.SCENES))
@pytest.mark.parametrize("model", ["kt", "mkt", "ekt"])
def test_case_parameters_are_resolves(name: str, model: str) -> None:
    s = sc.SCENES[name]()
    m = sc.ContinuumModel(model=model)
    f = sc.FoamNumerics()
    numerics = {k: getattr(f, k) for k in scenes.NUMERICS_KEYS[name] if getattr(f, k) is not None}
    walls = {k: getattr(m, k) for k in scenes.MODEL_KEYS[name] if getattr(m, k) is not None}
    want = scenes.resolve(name, model, {**_given(s), **walls, **numerics})
    assert scenes.case_parameters(s, m, f) == want


def test_case_parameters_refuse_friction() -> None:
    with pytest.raises(ParameterError, match="mu"):
        scenes.case_parameters(sc.SimpleShearScene(mu=0.3), sc.ContinuumModel(), sc.FoamNumerics())
