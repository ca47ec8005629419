"""Bad input by property-based testing (hypothesis): every command, every key of every scene.

Out-of-range, non-finite, non-numeric and empty values must give exit 2 and one line on stderr naming the
key, with no traceback; valid random values inside the ranges must never crash (an answer, or a one-line
refusal when the combination is impossible). The commands are called in-process through `pydriver.cli.main`,
as a user would type them; what would run a solver or the DEM is replaced by a sentinel, so only the
validation is exercised (it runs before anything expensive, which the sentinel also checks).
"""

from __future__ import annotations

import contextlib
import io
import math
import os
import warnings
from collections.abc import Iterator
from dataclasses import fields
from pathlib import Path
from typing import Any
from unittest import mock

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dem import scenes as dem_scenes
from pydriver import cli
from pydriver.foam import scenes as foam_scenes
from pydriver.theory.scene import Spec
from pydriver.theory.validation import PHI_MAX

# deterministic examples (CI reruns the same ones); modest counts keep the file well under a minute.
# A longer hunt with fresh random examples: FUZZ_EXAMPLES=2000 FUZZ_RANDOM=1 pytest tests/cli/test_bad_input_fuzz.py
FUZZ = settings(
    max_examples=int(os.environ.get("FUZZ_EXAMPLES", "60")),
    deadline=None,
    derandomize=not os.environ.get("FUZZ_RANDOM"),
    database=None,
    suppress_health_check=[HealthCheck.too_slow],
)

NON_FINITE = ("nan", "NaN", "inf", "-inf", "Infinity", "1e999", "-1e999")


class WouldRun(Exception):
    """Raised where the command would start the solver or the DEM: validation has passed."""


def _would_run(*_args: Any, **_kwargs: Any) -> Any:
    raise WouldRun


@contextlib.contextmanager
def _no_runs(build: bool = False, reproduce: bool = False) -> Iterator[None]:
    """Every solver, DEM and reproduction start replaced by the sentinel; with build, the DEM's scene is still
    built (its step count and derived values are checked there), only the run is replaced."""
    with contextlib.ExitStack() as patches:
        for target in (
            "pydriver.foam.command.run_scene",
            "pydriver.foam.command.run_parameters",
            "pydriver.foam.command.run_existing",
            "dem.runner.run",
            "dem.lammps.run",
            *(() if build else ("dem.scenes.build",)),
            *(("pydriver.study.reproduce._say",) if reproduce else ()),
        ):
            patches.enter_context(mock.patch(target, _would_run))
        yield


def call(argv: list[str], build: bool = False, reproduce: bool = False) -> tuple[int | None, str, str]:
    """(exit code or None when it would run, stdout, stderr) of `pydriver ARGV`, in-process."""
    out, err = io.StringIO(), io.StringIO()
    with (
        warnings.catch_warnings(),
        _no_runs(build, reproduce),
        contextlib.redirect_stdout(out),
        contextlib.redirect_stderr(err),
    ):
        try:
            rc: int | None = cli.main(argv)
        except WouldRun:
            rc = None
    return rc, out.getvalue(), err.getvalue()


def assert_refused(argv: list[str], key: str) -> None:
    rc, _, err = call(argv)
    lines = err.strip().splitlines()
    assert rc == 2, (argv, rc, err)
    assert len(lines) == 1, (argv, err)
    assert key in lines[0], (argv, err)
    assert "Traceback" not in err


def assert_no_crash(argv: list[str], build: bool = False) -> int | None:
    """Valid input: it would run, answers (0; 3 = no steady state) or refuses in one line (2)."""
    rc, _, err = call(argv, build)  # an unexpected exception propagates out of cli.main and fails the test
    assert rc in (None, 0, 2, 3), (argv, rc, err)
    assert "Traceback" not in err
    if rc == 2:  # the refusal is one line; the project's own warnings (near packing) may precede it
        lines = err.strip().splitlines()
        assert all(line.startswith("warning: ") for line in lines[:-1]), (argv, err)
        assert not any("encountered in" in line for line in lines), (argv, err)  # numpy noise, not a message
    return rc


# ------------------------------------------------------------------ value strategies
def non_numeric() -> st.SearchStrategy[str]:
    def not_a_float(text: str) -> bool:
        try:
            float(text)
        except ValueError:
            return bool(text.strip()) and "\x00" not in text
        return False

    return st.one_of(
        st.sampled_from(["abc", "0.5.1", "1,5", "one", "0x10", "1e", "--", "=1", "[0.3]", "'0.3'"]),
        st.text(min_size=1, max_size=12).filter(not_a_float),
    )


def outside(
    low: float | None, high: float | None, low_open: bool, high_open: bool, integer: bool = False
) -> st.SearchStrategy[float]:
    """Finite numbers outside [low, high] (the open ends themselves included)."""
    options = []
    if low is not None and math.isfinite(low):
        below = st.floats(max_value=low, exclude_max=not low_open, allow_nan=False, allow_infinity=False)
        options.append(st.integers(max_value=math.ceil(low) - (0 if low_open else 1)).map(float) if integer else below)
    if high is not None and math.isfinite(high):
        above = st.floats(min_value=high, exclude_min=not high_open, allow_nan=False, allow_infinity=False)
        options.append(
            st.integers(min_value=math.floor(high) + (0 if high_open else 1)).map(float) if integer else above
        )
    return st.one_of(*options)


def inside(
    low: float | None, high: float | None, low_open: bool, high_open: bool, integer: bool = False
) -> st.SearchStrategy[float]:
    low = 0.0 if low is None else low
    high = math.inf if high is None else high
    if integer:
        lo = math.floor(low) + 1 if low_open else math.ceil(low)
        hi = (math.ceil(high) - 1 if high_open else math.floor(high)) if math.isfinite(high) else 10**9
        return st.integers(min_value=lo, max_value=hi).map(float)
    hi_ = high if math.isfinite(high) else None
    return st.floats(
        min_value=low,
        max_value=hi_,
        exclude_min=low_open,
        exclude_max=high_open and hi_ is not None,
        allow_nan=False,
        allow_infinity=False,
    )


def text_of(value: float, integer: bool) -> str:
    return str(int(value)) if integer and value == int(value) else repr(value)


def bad_text(
    low: float | None, high: float | None, low_open: bool, high_open: bool, integer: bool = False
) -> st.SearchStrategy[str]:
    kinds = [st.sampled_from(NON_FINITE), non_numeric(), st.just(""), st.just("   ")]
    if (low is not None and math.isfinite(low)) or (high is not None and math.isfinite(high)):
        kinds.append(outside(low, high, low_open, high_open, integer).map(lambda v: text_of(v, integer)))
    if integer:
        kinds.append(st.sampled_from(["2.5", "0.1", "1e-3", "7.75"]))
    return st.one_of(*kinds)


# ------------------------------------------------------------------ pydriver theory simple-shear
THEORY_NUMBERS = {
    "phi": (0.0, PHI_MAX, True, True),
    "e": (0.0, 1.0, True, False),
    "kstar": (0.0, math.inf, True, True),
    "tc-gammadot": (0.0, math.inf, True, True),
}
THEORY_CHOICES = ("model", "g0", "mu-form", "k-form")


def test_theory_fuzz_covers_every_option() -> None:
    """A new option of `pydriver theory simple-shear` must be added here, else it would go unfuzzed."""
    parser = cli._build_parser()
    theory = parser._subparsers._group_actions[0].choices["theory"]  # type: ignore[union-attr]
    shear = theory._subparsers._group_actions[0].choices["simple-shear"]
    options = {a.dest.replace("_", "-") for a in shear._actions if a.option_strings and a.dest not in ("help", "json")}
    assert options == set(THEORY_NUMBERS) | set(THEORY_CHOICES)


def _theory_argv(key: str, text: str, model: str) -> list[str]:
    given = {"phi": "0.3", "e": "0.9", key: text}
    argv = ["theory", "simple-shear", "--model", model]
    for k, v in given.items():
        argv += [f"--{k}", v] if not v.startswith("-") else [f"--{k}={v}"]
    return argv


@FUZZ
@given(data=st.data())
def test_theory_bad_values_refused(data: st.DataObject) -> None:
    key = data.draw(st.sampled_from(sorted(THEORY_NUMBERS) + list(THEORY_CHOICES)))
    model = data.draw(st.sampled_from(["kt", "mkt", "ekt"])) if key != "model" else "kt"
    if key in THEORY_CHOICES:
        text = data.draw(st.one_of(non_numeric(), st.just(""), st.sampled_from(["KT", "mkt2", "torquato "])))
        argv = ["theory", "simple-shear", "--phi", "0.3", "--e", "0.9", f"--{key}={text}"]
    else:
        text = data.draw(bad_text(*THEORY_NUMBERS[key]))
        argv = _theory_argv(key, text, model if key not in ("kstar", "tc-gammadot") else "mkt")
    assert_refused(argv, key)


@FUZZ
@given(data=st.data())
def test_theory_out_of_range_value_shown_as_typed(data: st.DataObject) -> None:
    """`--e 1.0000001` said "e = 1": the refusal shows the text typed, whatever its digits."""
    key = data.draw(st.sampled_from(sorted(THEORY_NUMBERS)))
    value = data.draw(outside(*THEORY_NUMBERS[key]))
    text = data.draw(st.sampled_from([repr(value), f"{value:.17g}", f"{value:.3e}"]))
    if float(text) == value:  # the spelling still lies outside (a short one may round inside)
        rc, _, err = call(_theory_argv(key, text, "mkt"))
        assert rc == 2 and f"{key} = {text} is out of range" in err, (text, err)


@FUZZ
@given(
    phi=inside(*THEORY_NUMBERS["phi"]),
    e=inside(*THEORY_NUMBERS["e"]),
    model=st.sampled_from(["kt", "mkt", "ekt"]),
    stiffness=st.sampled_from(["", "kstar", "tc-gammadot"]),
    value=inside(0.0, None, True, True),
    forms=st.tuples(
        st.sampled_from(["torquato", "carnahan-starling"]),
        st.sampled_from(["gd99", "mfix"]),
        st.sampled_from(["exponential", "luding", "luding-printed"]),
    ),
)
def test_theory_valid_values_answer_or_refuse(
    phi: float, e: float, model: str, stiffness: str, value: float, forms: tuple[str, str, str]
) -> None:
    argv = [
        "theory",
        "simple-shear",
        f"--phi={phi!r}",
        f"--e={e!r}",
        "--model",
        model,
        "--g0",
        forms[0],
        "--mu-form",
        forms[1],
        "--k-form",
        forms[2],
        "--json",
    ]
    if stiffness:
        argv.append(f"--{stiffness}={value!r}")
    rc, out, err = call(argv)
    assert rc in (0, 2, 3), (argv, rc, err)
    assert "Traceback" not in err
    if rc == 2:
        lines = err.strip().splitlines()
        assert all(line.startswith("warning: ") for line in lines[:-1]), (argv, err)
        assert not any("encountered in" in line for line in lines), (argv, err)
        return
    import json

    answer = json.loads(out)
    if rc == 0:  # a steady state: every number finite, T* and p* positive
        assert answer["steady"] is True
        for k in ("T_star", "p_star", "tau_star", "mu", "K"):
            assert answer[k] is not None and math.isfinite(answer[k]), (argv, k, answer[k])
        assert answer["T_star"] > 0 and answer["p_star"] > 0
    else:
        assert answer["steady"] is False and answer["reason"]


# ------------------------------------------------------------------ pydriver run (OpenFOAM), every scene and key
# every key of the scene, the continuum model and granularFoam's numerics (pydriver.theory.scene's Specs), but
# free text (a psd table's file name), which is judged where the file is read
RUN_TABLES = {scene: foam_scenes.keys(scene) for scene in foam_scenes.SCENES}
RUN_KEYS = [
    (scene, key)
    for scene, table in RUN_TABLES.items()
    for key, spec in table.items()
    if spec.kind is not str or spec.choices
]


def _run_argv(scene: str, key: str, text: str, model: str = "kt") -> list[str]:
    return ["run", scene, "--model", model, "--set", f"{key}={text}"]


SUBNORMAL = ("1e-320", "5e-324", "2e-310", "-1e-315")  # below the smallest normal double: the solver reads 0


def _run_bad(p: Spec) -> st.SearchStrategy[str]:
    if p.kind is str:
        return st.one_of(non_numeric(), st.just(""), st.sampled_from(["KT", "1.0"])).filter(
            lambda t: t.strip() not in p.choices
        )
    if p.kind is float:
        return st.one_of(bad_text(p.low, p.high, p.low_open, p.high_open), st.sampled_from(SUBNORMAL))
    return bad_text(p.low, p.high, p.low_open, p.high_open, p.kind is int)


@FUZZ
@given(data=st.data())
def test_run_bad_values_refused_before_running(data: st.DataObject) -> None:
    scene, key = data.draw(st.sampled_from(RUN_KEYS))
    p = RUN_TABLES[scene][key]
    text = data.draw(_run_bad(p))
    assert_refused(_run_argv(scene, key, text, data.draw(st.sampled_from(["kt", "mkt", "ekt"]))), key)


def _run_good(p: Spec) -> st.SearchStrategy[str]:
    if p.kind is str:
        return st.sampled_from(p.choices)
    return inside(p.low, p.high, p.low_open, p.high_open, p.kind is int).map(lambda v: text_of(v, p.kind is int))


@FUZZ
@given(data=st.data())
def test_run_valid_values_never_crash(data: st.DataObject) -> None:
    scene = data.draw(st.sampled_from(foam_scenes.SCENES))
    table = RUN_TABLES[scene]
    keys = data.draw(
        st.lists(st.sampled_from(sorted(k for s, k in RUN_KEYS if s == scene)), min_size=1, max_size=4, unique=True)
    )
    sets = [f"{k}={data.draw(_run_good(table[k]))}" for k in keys]
    assert_no_crash(["run", scene, "--model", data.draw(st.sampled_from(["kt", "mkt", "ekt"])), "--set", *sets])


# ------------------------------------------------------------------ pydriver dem, every scene and key
# every numeric and word key; free-text keys (file names) are judged where the file is read, not here
DEM_KEYS = [
    (scene, f)
    for scene, cls in dem_scenes.SCENES.items()
    for f in fields(cls)
    if f.metadata and "text" not in f.metadata
]


def _dem_bad(md: dict) -> st.SearchStrategy[str]:
    if "choices" in md:
        return st.one_of(non_numeric(), st.just(""), st.just("Staggered")).filter(
            lambda t: t.strip() not in md["choices"]
        )
    return bad_text(md["lo"], md["hi"], md["lo_open"], False, md["int"])


@FUZZ
@given(data=st.data())
def test_dem_bad_values_refused_before_running(data: st.DataObject) -> None:
    scene, f = data.draw(st.sampled_from(DEM_KEYS))
    text = data.draw(_dem_bad(f.metadata))
    assert_refused(["dem", scene, "--set", f"{f.name}={text}"], f.name)


def _dem_good(md: dict) -> st.SearchStrategy[str]:
    if "choices" in md:
        return st.sampled_from(md["choices"])
    return inside(md["lo"], md["hi"], md["lo_open"], False, md["int"]).map(lambda v: text_of(v, md["int"]))


@FUZZ
@given(data=st.data())
def test_dem_valid_values_never_crash(data: st.DataObject) -> None:
    scene = data.draw(st.sampled_from(sorted(dem_scenes.SCENES)))
    flds = {f.name: f for s, f in DEM_KEYS if s == scene}
    keys = data.draw(st.lists(st.sampled_from(sorted(flds)), min_size=1, max_size=4, unique=True))
    sets = [f"{k}={data.draw(_dem_good(flds[k].metadata))}" for k in keys]
    assert_no_crash(["dem", scene, "--set", *sets])


# values inside a key's range at the doubles' edge: the step count and the derived values (kn from gammadot^2,
# the walls a box implies) are computed when the scene is built, so these run with the build (small scenes)
EXTREME = ("1e308", "1.7976931348623157e308", "1e300", "1e16", "1e15", "1e-300", "5e-324", "1e-320")
SIZE_KEYS = ("particles", "wall_count", "slices", "samples", "threads")  # what makes a build itself big
SMALL = {"simple-shear": ["particles=64"], "cooling": ["particles=64"], "plane-shear": ["particles=800"]}


def _inside_text(md: dict, text: str) -> bool:
    x = float(text)
    return not ((x <= md["lo"] if md["lo_open"] else x < md["lo"]) or x > md["hi"] or (md["int"] and x != int(x)))


@FUZZ
@given(data=st.data())
def test_dem_extreme_values_inside_the_ranges_never_crash(data: st.DataObject) -> None:
    """strain=1e308, steps=1e308, time_tE=1e308, dt=1e-300 and their siblings: built, or refused in one line
    naming a key (never an OverflowError traceback, nor a 300-digit step count)."""
    scene = data.draw(st.sampled_from(sorted(SMALL)))
    flds = {f.name: f for s, f in DEM_KEYS if s == scene and "choices" not in f.metadata and f.name not in SIZE_KEYS}
    keys = data.draw(st.lists(st.sampled_from(sorted(flds)), min_size=1, max_size=2, unique=True))
    sets = []
    for k in keys:
        texts = [t for t in EXTREME if _inside_text(flds[k].metadata, t)]
        if texts:
            sets.append(f"{k}={data.draw(st.sampled_from(texts))}")
    rc = assert_no_crash(["dem", scene, "--set", *SMALL[scene], *sets], build=True)
    if rc == 2:
        _, _, err = call(["dem", scene, "--set", *SMALL[scene], *sets], build=True)
        line = err.strip().splitlines()[-1]
        assert any(k in line for k in keys + ["d", "dt", "kn", "kstar"]) and len(line) < 500, (sets, line)


def test_known_cases() -> None:
    """The two that a user found by hand (issue 13): both now refused in one line naming the key."""
    assert_refused(["theory", "simple-shear", "--phi", "1e-300", "--e", "0.9", "--model", "kt"], "phi")
    assert_refused(["dem", "plane-shear", "--set", "particles=700"], "particles")
    rc, _, _ = call(["dem", "plane-shear", "--set", "particles=795"])  # 100 free: 5 per slice, allowed
    assert rc is None


# ------------------------------------------------------------------ pydriver sweep
def _sweep_file(tmp: Path, model: str, backend: str, scene: str, key: str, value: Any) -> Path:
    import json

    path = tmp / "s.toml"
    if isinstance(value, dict):  # a TOML inline table
        literal = "{" + ", ".join(f"{k} = {json.dumps(v)}" for k, v in value.items()) + "}"
    elif isinstance(value, float):
        literal = (
            "nan"
            if math.isnan(value)
            else ("inf" if value == math.inf else ("-inf" if value == -math.inf else repr(value)))
        )
    else:  # the characters themselves: TOML has no surrogate-pair escapes (json's for U+10000 and up)
        literal = json.dumps(value, ensure_ascii=False)
    path.write_text(
        f'scene = "{scene}"\nmodel = "{model}"\nbackend = "{backend}"\n[parameters]\n{key} = {literal}\n',
        encoding="utf-8",
    )
    return path


@FUZZ
@given(
    data=st.data(),
    value=st.one_of(
        st.booleans(),
        st.just([]),
        st.lists(st.booleans(), min_size=1, max_size=2),
        st.dictionaries(st.sampled_from(["a", "b"]), st.integers(), min_size=1),
    ),
)
def test_sweep_values_that_are_not_numbers_or_words_refused(
    tmp_path_factory: pytest.TempPathFactory, data: st.DataObject, value: Any
) -> None:
    scene, f = data.draw(st.sampled_from(DEM_KEYS))
    tmp = tmp_path_factory.mktemp("sweep")
    path = _sweep_file(tmp, "dem", "dem", scene, f.name, value)
    assert_refused(["sweep", str(path), "--out", str(tmp / "out")], f.name)
    assert not (tmp / "out").exists()


@FUZZ
@given(data=st.data())
def test_sweep_bad_values_refused_before_running(tmp_path_factory: pytest.TempPathFactory, data: st.DataObject) -> None:
    scene, f = data.draw(st.sampled_from(DEM_KEYS))
    md = f.metadata
    if "choices" in md:
        value: Any = data.draw(st.text(max_size=5).filter(lambda t: t not in md["choices"]))
    else:
        value = data.draw(
            st.one_of(
                st.sampled_from([math.nan, math.inf, -math.inf]),
                outside(md["lo"], md["hi"], md["lo_open"], False, md["int"]),
            )
        )
    tmp = tmp_path_factory.mktemp("sweep")
    path = _sweep_file(tmp, "dem", "dem", scene, f.name, value)
    assert_refused(["sweep", str(path), "--out", str(tmp / "out")], f.name)


# every backend checks its cases at load, alike: a number written as a string, a non-finite number in a list
SWEEP_KEYS = (
    [("theory", "kt", "simple-shear", k) for k in ("phi", "e", "kstar", "gammadot", "d", "rho")]
    + [("theory", "kt", "cooling", k) for k in ("phi", "e", "T0", "t_end", "kn")]
    + [("openfoam", m, scene, k) for scene, k in RUN_KEYS for m in ("kt",) if RUN_TABLES[scene][k].kind is not str]
    + [("dem", "dem", scene, f.name) for scene, f in DEM_KEYS if "choices" not in f.metadata]
)


@FUZZ
@given(data=st.data())
def test_sweep_numbers_of_the_wrong_kind_refused_on_every_backend(
    tmp_path_factory: pytest.TempPathFactory, data: st.DataObject
) -> None:
    backend, model, scene, key = data.draw(st.sampled_from(SWEEP_KEYS))
    good = "0.3" if key in ("phi", "phi_mean") else "0.9" if key == "e" else "2"
    value = data.draw(
        st.sampled_from(
            [f'"{good}"', f"[{good}, nan]", f'[{good}, "{good}"]', f"[inf, {good}]", f"[{good}, -inf, {good}]"]
        )
    )
    tmp = tmp_path_factory.mktemp("kind")
    path = tmp / "s.toml"
    path.write_text(f'scene = "{scene}"\nmodel = "{model}"\nbackend = "{backend}"\n[parameters]\n{key} = {value}\n')
    assert_refused(["sweep", str(path), "--out", str(tmp / "out")], key)
    assert not (tmp / "out").exists()


@FUZZ
@given(
    content=st.one_of(
        st.binary(min_size=1, max_size=64),
        st.binary(min_size=1, max_size=16).map(lambda b: b'scene = "simple-shear"\n' + b),
    )
)
def test_sweep_file_of_any_bytes_refused_in_one_line(tmp_path_factory: pytest.TempPathFactory, content: bytes) -> None:
    """A binary file gave a utf-8 codec error naming nothing: any bytes give one line naming the file or a key."""
    tmp = tmp_path_factory.mktemp("bytes")
    path = tmp / "s.toml"
    path.write_bytes(content)
    rc, _, err = call(["sweep", str(path), "--out", str(tmp / "out")])
    lines = err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and "Traceback" not in err, (content, err)
    assert "sweep file" in lines[0] or " = " in lines[0], (content, err)


@FUZZ
@given(
    text=st.text(min_size=1, max_size=8).filter(lambda t: any(ord(c) < 32 or ord(c) == 127 for c in t)),
    where=st.sampled_from(["parameters.psd_table", "points"]),
)
def test_sweep_control_characters_in_strings_refused(
    tmp_path_factory: pytest.TempPathFactory, text: str, where: str
) -> None:
    """A NUL byte in a value gave "embedded null byte": every control character is refused naming the key."""
    tmp = tmp_path_factory.mktemp("nul")
    path = tmp / "s.toml"
    # a TOML basic string: control characters (DEL too) and quotes escaped, the rest as written
    literal = '"' + "".join(f"\\u{ord(c):04x}" if ord(c) < 32 or ord(c) == 127 or c in '"\\' else c for c in text) + '"'
    body = (
        f'[parameters]\ne = 0.9\nphi = 0.3\npsd = "table"\npsd_table = {literal}\n'
        if where != "points"
        else f"[parameters]\ne = 0.9\n[[points]]\nphi = 0.3\nk_form = {literal}\n"
    )
    path.write_text('scene = "simple-shear"\nmodel = "kt"\nbackend = "theory"\n' + body, encoding="utf-8")
    assert_refused(["sweep", str(path), "--out", str(tmp / "out")], "psd_table" if where != "points" else "k_form")


# ------------------------------------------------------------------ pydriver reproduce --set SIZE=VALUE
def _size_fields() -> list[tuple[str, Any]]:
    import dataclasses

    from pydriver.study.reproduce import QUICK, Sizes

    return [(f.name, getattr(QUICK, f.name)) for f in dataclasses.fields(Sizes) if f.name != "name"]


@FUZZ
@given(data=st.data())
def test_reproduce_bad_sizes_refused_before_it_starts(
    tmp_path_factory: pytest.TempPathFactory, data: st.DataObject
) -> None:
    """shear_phi= said "min() arg is an empty sequence"; dem_shear_particles=-5 and stability=bogus started
    the reproduction: every size refuses an empty list, a number <= 0 or not finite, an unknown word."""
    key, default = data.draw(st.sampled_from(_size_fields()))
    if isinstance(default, str) or key == "plane_walls":
        text = data.draw(st.sampled_from(["bogus", "Quick", "1", "staggered,bogus"]).filter(lambda t: t != "staggered"))
    elif isinstance(default, tuple) and key not in ("plane_density_phi",):
        text = data.draw(st.sampled_from(["", ",", "nan", "0.5,-1", "0", "inf,0.3", "abc"]))
    else:
        text = data.draw(st.sampled_from(["-5", "0", "nan", "inf", "-1e-3", "abc", ""]))
        if key == "plane_density_phi" and text == "":
            return  # an empty list is allowed there (no extra boxes)
    tmp = tmp_path_factory.mktemp("repro")
    rc, _, err = call(["reproduce", "--out", str(tmp / "r"), "--set", f"{key}={text}"], reproduce=True)
    lines = err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and key in lines[0] and "Traceback" not in err, (key, text, rc, err)
