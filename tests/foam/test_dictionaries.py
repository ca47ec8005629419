"""pydriver.foam.dictionaries: entries of a case changed with PyFoam's ParsedParameterFile.

Independent answers: OpenFOAM's own reader (Debian's foamDictionary) reads what PyFoam wrote and reads
every entry PyFoam did not touch as it read it before; every dictionary the case writer writes reads the
same in PyFoam and in foamDictionary. Settings that cannot be applied are refused in one line naming the
file and the entry, before any file is written (the case's bytes are hashed before and after)."""

from __future__ import annotations

import re
import shutil
import subprocess
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from pydriver.foam import case_writer, dictionaries, scenes
from pydriver.foam import env as foam_env
from pydriver.foam.dictionaries import DictionaryError, parse_assignment, tree_digest

FLUIDISED = foam_env.CASES / "fluidisedBedMKT"
FOAM_DICTIONARY = shutil.which("foamDictionary", path="/usr/bin")
needs_foam_dictionary = pytest.mark.skipif(FOAM_DICTIONARY is None, reason="Debian's foamDictionary is not installed")


def _leaves(node, path=()):
    """(keyword path, value) of every non-dictionary entry, FoamFile left out."""
    from PyFoam.Basics.DataStructures import DictProxy

    for key in node.keys():
        if not isinstance(key, str) or key == "FoamFile" or key.startswith(("$", "#")):
            continue  # the header, macros and directives are not entries
        value = node[key]
        if isinstance(value, (dict, DictProxy)):
            yield from _leaves(value, path + (key,))
        else:
            yield path + (key,), value


def _parsed(path):
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile

    return ParsedParameterFile(str(path)).content


def _tokens(value) -> list[str]:
    """A PyFoam value as OpenFOAM's tokens (dictionaries inside lists spelt out)."""
    from PyFoam.Basics.DataStructures import DictProxy, TupleProxy

    if isinstance(value, (dict, DictProxy)):
        return ["{", *[t for k in value.keys() for t in (str(k), *_tokens(value[k]))], "}"]
    if isinstance(value, TupleProxy):
        return [t for v in value for t in _tokens(v)]
    if isinstance(value, list):
        return ["(", *[t for v in value for t in _tokens(v)], ")"]
    return _split(str(value))


def _split(text: str) -> list[str]:
    """OpenFOAM text as tokens; a list's leading element count (foamDictionary writes it) left out."""
    raw = re.sub(r"([(){};\[\]])", r" \1 ", text).split()
    return [
        t
        for i, t in enumerate(raw)
        if t != ";"
        and not (
            t.isdigit()
            and i + 1 < len(raw)
            and raw[i + 1] == "("
            and (i == 0 or raw[i - 1].startswith(("List<", "nonuniform")))
        )
    ]


def _same(a: list[str], b: list[str]) -> bool:
    """Token lists equal; numbers equal to a few ulps (OpenFOAM's list reader may round the last bit)."""
    if len(a) != len(b):
        return False
    for x, y in zip(a, b):
        try:
            fx, fy = float(x), float(y)
        except ValueError:
            if x.strip('"') != y.strip('"'):
                return False
            continue
        if abs(fx - fy) > 4 * np.spacing(max(abs(fx), abs(fy))):
            return False
    return True


def _foam_value(case, file: str, entry: tuple[str, ...]) -> list[str]:
    """What OpenFOAM's foamDictionary reads for FILE:ENTRY (-value, full precision), as tokens."""
    env = {**foam_env.run_environment(), "PWD": str(case)}
    proc = subprocess.run(
        [FOAM_DICTIONARY, "-precision", "17", "-entry", "/".join(entry), "-value", file],
        cwd=case,
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 0, (file, entry, proc.stdout[-500:] + proc.stderr[-500:])
    return _split(proc.stdout)


def _foam_values(case, entries) -> list[list[str]]:
    """_foam_value of many (file, entry), four foamDictionary processes at a time."""
    with ThreadPoolExecutor(4) as pool:
        return list(pool.map(lambda fe: _foam_value(case, *fe), entries))


@pytest.fixture
def plane_case(tmp_path):
    return case_writer.write_case(scenes.resolve("plane-shear", "mkt", {"cells": 20}), tmp_path / "plane")


@pytest.fixture
def bed_case(tmp_path):
    return dictionaries.clone_case(FLUIDISED, tmp_path / "bed")


def test_addresses():
    s = parse_assignment("0/Theta:boundaryField/top/specularity=0.2")
    assert (s.file, s.entry, s.text) == ("0/Theta", ("boundaryField", "top", "specularity"), "0.2")
    assert s.address == "0/Theta:boundaryField/top/specularity"
    for value in (0.95, 1e-5, 1 / 3, 138.24):  # a sweep's float written so that it reads back exactly
        assert float(dictionaries.setting("constant/granularProperties:e", value).text) == value
    assert dictionaries.setting("system/fvSolution:granularFoam/accelerate", False).text == "false"
    assert parse_assignment("0/U:internalField=uniform (1 0 0)").text == "uniform (1 0 0)"


GOOD = "constant/granularProperties:e=0.95"


@pytest.mark.parametrize(
    "assignment,named",
    [
        ("constant/granularPropertie:e=0.9", ["constant/granularPropertie", "no such dictionary file"]),
        ("constant/granularProperties:ee=0.9", ["constant/granularProperties:ee", "no entry 'ee'"]),
        ("0/Theta:boundaryField/topp/specularity=0.2", ["0/Theta:boundaryField/topp/specularity", "no entry 'topp'"]),
        ("constant/granularProperties:e=high", ["constant/granularProperties:e", "a number stands there", "word"]),
        ("0/Theta:boundaryField/top/specularity=rough", ["0/Theta:boundaryField/top/specularity", "a number stands"]),
        ("constant/granularProperties:model=3", ["constant/granularProperties:model", "a word stands there"]),
        ("0/Theta:boundaryField/top=0.2", ["0/Theta:boundaryField/top", "a dictionary stands there"]),
        ("constant/granularProperties:d=[0 2 0 0 0 0 0] 0.01", ["constant/granularProperties:d", "dimensions"]),
        ("system/fvSolution:granularFoam/accelerate=0.5", ["system/fvSolution:granularFoam/accelerate", "a switch"]),
        ("0/U:internalField=0.3", ["0/U:internalField", "a field value"]),
        ("constant/granularProperties:e/x=1", ["constant/granularProperties:e/x", "'e' is not a dictionary"]),
        ("../elsewhere:e=1", ["../elsewhere:e", "inside the case"]),
        ("constant/granularProperties=0.9", ["constant/granularProperties", "FILE:ENTRY"]),
        ("constant/granularProperties:e", ["constant/granularProperties:e", "FILE:ENTRY=VALUE"]),
        ("constant/granularProperties:e=(1 2", ["constant/granularProperties:e", "not one OpenFOAM value"]),
    ],
)
def test_refused_before_anything_is_written(plane_case, assignment, named):
    before = tree_digest(plane_case)
    with pytest.raises(DictionaryError) as err:
        dictionaries.apply(plane_case, [parse_assignment(GOOD), parse_assignment(assignment)])
    message = str(err.value)
    assert "\n" not in message
    for part in named:
        assert part in message, message
    assert tree_digest(plane_case) == before  # not even the good setting before it was written


def test_apply_keeps_every_other_entry(plane_case):
    files = [p for p in plane_case.rglob("*") if p.is_file() and not p.name.startswith("All")]
    before = {p: dict(_leaves(_parsed(p))) for p in files}
    raw = {p: p.read_bytes() for p in files}
    changes = {
        ("constant/granularProperties", ("e",)): "0.95",
        ("0/Theta", ("boundaryField", "top", "specularity")): "0.2",
        ("0/alpha", ("internalField",)): "uniform 0.4",
        ("system/fvSolution", ("granularFoam", "pseudoTransient")): "false",
        ("constant/granularProperties", ("d",)): "0.01",
    }
    written = dictionaries.apply(plane_case, [dictionaries.Setting(f, e, v) for (f, e), v in changes.items()])
    assert sorted(written) == sorted({plane_case / f for f, _ in changes})
    for p in files:
        rel = p.relative_to(plane_case).as_posix()
        if p not in written:
            assert p.read_bytes() == raw[p], rel  # files not addressed are not rewritten
            continue
        after = dict(_leaves(_parsed(p)))
        assert after.keys() == before[p].keys(), rel
        for entry, value in after.items():
            if (rel, entry) in changes:
                want = changes[(rel, entry)]
                got = " ".join(_tokens(value))
                assert got.endswith(want.split()[-1]) and got != " ".join(_tokens(before[p][entry])), (rel, entry, got)
            else:
                assert _tokens(value) == _tokens(before[p][entry]), (rel, entry)
        text = p.read_text()
        assert text.splitlines()[1] == raw[p].decode().splitlines()[1], "the banner of the file is kept"
        assert "PyFoam" not in text
    solution = (plane_case / "system" / "fvSolution").read_text()
    assert re.search(r"\baccelerate\s+true;", solution), "switch words stay as written (PyFoam writes yes/no)"
    # in place: the dimensions and the column alignment of the file kept (PyFoam wrote "d [ 0 1 0 0 0 0 0 ] 0.01 ;")
    assert re.search(
        r"^d           \[0 1 0 0 0 0 0\] 0\.01;", (plane_case / "constant/granularProperties").read_text(), re.M
    )


def _number_entries(path):
    """(keyword path, number) of every plain-number entry of a dictionary file, as PyFoam reads it."""
    return [
        (entry, value)
        for entry, value in _leaves(_parsed(path))
        if isinstance(value, (int, float)) and not isinstance(value, bool)
    ]


def _shipped_dictionaries():
    """Every dictionary of the committed cases and of the stock tutorial the fluidised bed comes from."""
    from pydriver import setup_env

    roots = [foam_env.CASES / name for name in ("simpleShear", "homogeneousCooling", "planeShear", "fluidisedBedMKT")]
    stock = setup_env.OPENFOAM_SRC / setup_env.FLUIDISED_BED
    if stock.is_dir():
        roots.append(stock)
    return [
        (root, p)
        for root in roots
        for p in sorted(root.rglob("*"))
        if p.is_file() and p.parent.name in ("system", "constant", "0") and not p.name.startswith(".")
    ]


def test_a_one_entry_setting_changes_that_entry_alone(tmp_path):
    """`--set FILE:ENTRY=VALUE` on each dictionary of the shipped cases and of the stock fluidisedBed tutorial:
    the new file is the old one with that one value's text replaced, every other byte as it was (before,
    PyFoam rewrote the whole file: alignment, blank lines, separators and number formats changed)."""
    tried = 0
    for root, path in _shipped_dictionaries():
        numbers = _number_entries(path)
        if not numbers:
            continue
        case = tmp_path / f"case{tried}"
        shutil.copytree(root, case, ignore=shutil.ignore_patterns("polyMesh", "[1-9]*", "log.*"))
        rel = path.relative_to(root).as_posix()
        entry, old = numbers[-1]
        new = "1234.5" if old != 1234.5 else "12.5"
        before = (case / rel).read_text()
        dictionaries.apply(case, [dictionaries.Setting(rel, entry, new)])
        after = (case / rel).read_text()
        a, b = before.splitlines(), after.splitlines()
        changed = [i for i, (x, y) in enumerate(zip(a, b)) if x != y]
        assert len(a) == len(b) and len(changed) == 1, (rel, entry, changed)
        line_a, line_b = a[changed[0]], b[changed[0]]
        head = line_a[: len(line_a) - len(line_a.lstrip())]
        assert line_b.startswith(head) and new in line_b, (rel, line_a, line_b)
        assert re.sub(re.escape(new), "X", line_b, count=1) == re.sub(r"(?<=\s)\S+(?=\s*;)", "X", line_a, count=1), (
            rel,
            line_a,
            line_b,
        )
        tried += 1
    assert tried >= 15


@needs_foam_dictionary
def test_foam_dictionary_reads_what_pyfoam_wrote(plane_case, bed_case):
    """New values as foamDictionary reads them; every other entry of the rewritten files as it read it before;
    the stock case's `$kineticTheoryCoeffs` macro and its comments survive PyFoam's writer."""
    cases = {
        plane_case: [
            "0/Theta:boundaryField/top/specularity=0.2",
            "constant/granularProperties:e=0.95",
            "0/U:boundaryField/bottom/wallVelocity=(-0.2 0 0)",
            "0/alpha:internalField=0.4",
            "system/fvSolution:granularFoam/accelerate=off",
        ],
        bed_case: [
            "constant/turbulenceProperties.particles:RAS/kineticTheoryCoeffs/e=0.7",
            "constant/turbulenceProperties.particles:RAS/MKTkineticTheoryCoeffs/tc=2e-05",
            "system/controlDict:endTime=0.001",
            "0/Theta.particles:internalField=uniform 1e-3",
        ],
    }
    for case, sets in cases.items():
        settings = [parse_assignment(s) for s in sets]
        files = sorted({s.file for s in settings})
        entries = [(f, e) for f in files for e, _ in _leaves(_parsed(case / f))]
        before = dict(zip(entries, _foam_values(case, entries)))
        dictionaries.apply(case, settings)
        changed = {(s.file, s.entry): s.text for s in settings}
        for ((f, e), old), now in zip(before.items(), _foam_values(case, entries)):
            if (f, e) in changed:
                want = _split(changed[(f, e)])
                assert _same(now[-len(want) :], want) and not _same(now, old), (f, e, now)
            else:
                assert _same(now, old), (f, e, old, now)
    # the macro: MKTkineticTheoryCoeffs takes e from kineticTheoryCoeffs, as OpenFOAM expands it
    assert _foam_value(bed_case, "constant/turbulenceProperties.particles", ("RAS", "MKTkineticTheoryCoeffs", "e")) == [
        "0.69999999999999996"
    ]
    text = (bed_case / "constant/turbulenceProperties.particles").read_text()
    assert "$kineticTheoryCoeffs" in text and "// MKT: was kineticTheory" in text
    assert re.search(r"\bturbulence\s+on;", text)


SCENES = [
    ("simple-shear", "mkt", {}),
    ("plane-shear", "mkt", {"cells": 8, "processes": 2}),
    ("cooling", "ekt", {}),
    ("simple-shear", "kt", {"g0_form": "carnahan-starling"}),
    ("plane-shear", "ekt", {"cells": 8, "wall_form": "paper", "flux_form": "total"}),
    ("cooling", "mkt", {"tc": 1e-5, "k_form": "luding"}),
]


@needs_foam_dictionary
@pytest.mark.parametrize("scene,model,sets", SCENES)
def test_case_writer_files_read_the_same_in_pyfoam_and_openfoam(tmp_path, scene, model, sets):
    case = case_writer.write_case(scenes.resolve(scene, model, sets), tmp_path / "case")
    files = [p for p in sorted(case.rglob("*")) if p.is_file() and not p.name.startswith("All")]
    assert any(p.name == "granularProperties" for p in files)
    leaves = [
        (p.relative_to(case).as_posix(), entry, value) for p in files for entry, value in _leaves(_parsed(p))
    ]  # PyFoam parses every file the writer writes
    read = _foam_values(case, [(rel, entry) for rel, entry, _ in leaves])
    for (rel, entry, value), foam in zip(leaves, read):
        assert _same(_tokens(value), foam), (rel, entry, _tokens(value)[:20], foam[:20])
    assert len(leaves) > 20


@needs_foam_dictionary
def test_include_directive_survives(tmp_path):
    """An `#include` of the user's stays where it was: OpenFOAM still reads the included entry."""
    case = case_writer.write_case(scenes.resolve("simple-shear", "kt", {}), tmp_path / "case")
    (case / "constant" / "extra").write_text("eWall 0.7;\n")
    props = case / "constant" / "granularProperties"
    props.write_text(re.sub(r"^e .*$", '#include "extra"\ne 0.9;', props.read_text(), flags=re.M))
    dictionaries.apply(case, [parse_assignment("constant/granularProperties:e=0.8")])
    assert _foam_values(
        case, [("constant/granularProperties", ("eWall",)), ("constant/granularProperties", ("e",))]
    ) == [["0.69999999999999996"], ["0.80000000000000004"]]
