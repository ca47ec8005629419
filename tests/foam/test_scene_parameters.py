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


def _captured(monkeypatch, argv: list[str]) -> tuple[int, dict]:
    """`pydriver run ARGV` up to the case: the case parameters it would write (the run itself replaced)."""
    from pydriver.foam import command as run_cli

    seen: dict = {}

    def run_parameters(p, case=None, show_progress=None, force=False):
        seen.update(p)
        return {"scene": p["scene"]}

    monkeypatch.setattr(run_cli, "run_parameters", run_parameters)
    monkeypatch.setattr(run_cli, "air_check", lambda scene, p, out: {"gas_message": ""})
    return run_cli.main(argv), seen


@pytest.mark.parametrize("name", list(sc.SCENES))
def test_run_defaults_are_the_scenes(monkeypatch, capsys, name: str) -> None:
    """`pydriver run SCENE` with nothing set writes the scene's defaults (pydriver.theory.scene), the continuum
    model's and granularFoam's numerics'; T0 of the steady scenes is granularFoam's scale-free start."""
    rc, p = _captured(monkeypatch, [name, "--model", "mkt", "--json"])
    assert rc == 0
    s, m, f = sc.SCENES[name](), sc.ContinuumModel(), sc.FoamNumerics()
    for key in sc.specs(s):
        if key in p and getattr(s, key) is not None and key != "T0":  # derived ones (kn, tc, phi_mean) below
            assert p[key] == getattr(s, key), key
    for key in scenes.MODEL_KEYS[name]:
        assert p[key] == (getattr(m, key) if getattr(m, key) is not None else s.e), key
    for key in scenes.NUMERICS_KEYS[name]:
        if getattr(f, key) is not None:
            assert p[key] == getattr(f, key), key
    assert p["t_c"] == pytest.approx(s.t_dem, rel=1e-12)
    assert p.get("kn", s.kn_value) == pytest.approx(s.kn_value, rel=1e-12)
    if name == "cooling":
        assert p["T0"] == s.T0 and p["t_E0"] == pytest.approx(s.t_E0, rel=1e-12)
    else:
        assert p["T0"] == scenes.T_START[name] * (s.shear_rate * s.d) ** 2
        assert p["gammadot"] == s.shear_rate and p["tau"] == pytest.approx(s.tau, rel=1e-12)
    if name == "plane-shear":
        assert p["phi_mean"] == pytest.approx(s.mean_phi, rel=1e-15) and p["particles"] == s.particles
    # a given T0 is the start, in every scene
    rc, p = _captured(monkeypatch, [name, "--set", "T0=2e-4", "--json"])
    assert rc == 0 and p["T0"] == 2e-4


def test_a_value_is_checked_once_from_the_command_line_to_the_case(monkeypatch, capsys) -> None:
    """e's walk from `--set e=0.8` to the case dictionary passes through one range check, the scene's; and this
    module has no range table of its own (the physical keys' Specs are pydriver.theory.scene's)."""
    calls: list[object] = []
    check = sc.Spec.check

    def counted(self, value):
        if self.name == "e":
            calls.append(value)
        return check(self, value)

    monkeypatch.setattr(sc.Spec, "check", counted)
    rc, p = _captured(monkeypatch, ["plane-shear", "--model", "mkt", "--set", "e=0.8", "cells=20", "--json"])
    assert rc == 0 and p["e"] == 0.8 and p["e_wall"] == 0.8
    assert calls == [0.8]
    for name, value in vars(scenes).items():
        assert not (
            isinstance(value, dict)
            and isinstance(next(iter(value.values()), None), dict)
            and "e" in next(iter(value.values()))
        ), name  # no {scene: {key: range}} table
    assert not hasattr(scenes, "PARAMETERS") and not hasattr(scenes, "DEFAULTS")
    for name, cls in sc.SCENES.items():
        for key, spec in sc.specs(cls).items():
            assert scenes.keys(name)[key] == spec, (name, key)


def test_keys_of_all_three_kinds_and_unknown_keys_in_one_line(monkeypatch, capsys) -> None:
    rc, p = _captured(
        monkeypatch, ["plane-shear", "--model", "mkt", "--set", "U=0.4", "wall_form=paper", "cells=20", "--json"]
    )
    assert rc == 0 and (p["U"], p["wall_form"], p["cells"], p["gammadot"]) == (0.4, "paper", 20, 2.0)
    rc, _ = _captured(monkeypatch, ["simple-shear", "--set", "nonsense=1"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1
    for key in ("phi", "e", "kstar", "g0_form", "k_form", "end_time", "max_wall_s"):
        assert key in err[0], key
    assert "nonsense" in err[0] and "cells" not in err[0]  # plane shear's numerics only between walls
    rc, _ = _captured(monkeypatch, ["simple-shear", "--set", "e=1.5"])
    assert rc == 2 and "e = 1.5" in capsys.readouterr().err
