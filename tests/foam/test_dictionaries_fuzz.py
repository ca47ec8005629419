"""The classes of hostile `run --existing` input of issue 23, by property-based testing (hypothesis), so that
the siblings of each found case are caught too: numbers of any size and spelling for a number entry, case
paths with white space or quotes anywhere, subdomain counts against a mesh's cells, and settings through
symbolic links. Nothing here runs a solver: every refusal happens before anything runs.

Independent answers: Python's float() for what a number text means, PyFoam's reader for what the written
file holds, and the bytes of the files (every byte but the value's text kept, or none changed)."""

from __future__ import annotations

import math
import os
import shutil
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pydriver.foam import case_writer, dictionaries, scenes
from pydriver.foam import command as run_cli
from pydriver.foam.dictionaries import DictionaryError
from pydriver.theory.validation import ParameterError

FUZZ = settings(
    max_examples=int(os.environ.get("FUZZ_EXAMPLES", "60")),
    deadline=None,
    derandomize=not os.environ.get("FUZZ_RANDOM"),
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)


@pytest.fixture(scope="module")
def template(tmp_path_factory):
    return case_writer.write_case(scenes.resolve("simple-shear", "kt", {}), tmp_path_factory.mktemp("t") / "case")


def _fresh(template: Path) -> Path:
    target = Path(tempfile.mkdtemp()) / "case"
    shutil.copytree(template, target)
    return target


number_texts = st.one_of(
    st.floats(allow_nan=False, allow_infinity=False, width=64).map(repr),
    st.tuples(st.sampled_from(["", "-", "+"]), st.integers(1, 9), st.integers(-999, 999)).map(
        lambda t: f"{t[0]}{t[1]}e{t[2]}"
    ),
    st.sampled_from(["1e999", "-1e999", "1e308", "1.7976931348623157e308", "2e308", "5e-324", "1e-400"]),
)


@settings(FUZZ, max_examples=min(FUZZ.max_examples, 30))
@given(text=number_texts)
def test_a_number_is_written_in_place_or_refused_naming_the_entry(template, text):
    """Any number text for `e` (a plain number): beyond a double it is refused in one line naming the entry and
    why, the file untouched; else the file differs in that line alone and PyFoam reads float(text) back."""
    case = _fresh(template)
    path = case / "constant" / "granularProperties"
    before = path.read_text()
    try:
        dictionaries.apply(case, [dictionaries.parse_assignment(f"constant/granularProperties:e={text}")])
    except DictionaryError as exc:
        assert not math.isfinite(float(text)), (text, str(exc))
        assert "constant/granularProperties:e" in str(exc) and "not a finite number" in str(exc)
        assert "\n" not in str(exc) and path.read_text() == before
        return
    assert math.isfinite(float(text))
    a, b = before.splitlines(), path.read_text().splitlines()
    assert len(a) == len(b) and sum(x != y for x, y in zip(a, b)) <= 1
    assert float(dictionaries.get(case, "constant/granularProperties", "e")) == float(text)
    shutil.rmtree(case.parent)


@FUZZ
@given(bad=st.sampled_from([" ", "\t", '"', "'", "\n", "\u00a0"]), where=st.integers(0, 8))
def test_a_case_path_with_white_space_or_quotes_is_refused(tmp_path, bad, where):
    name = "mycase"
    folder = tmp_path / (name[:where] + bad + name[where:])
    with pytest.raises(ParameterError) as err:
        run_cli.check_case_path(folder)
    assert "--case" in str(err.value) and "\n" not in str(err.value).strip()
    run_cli.check_case_path(tmp_path / name)  # the same path without it is accepted


@FUZZ
@given(cells=st.tuples(st.integers(1, 6), st.integers(1, 6), st.integers(1, 3)), n=st.integers(-3, 5000))
def test_a_subdomain_count_is_refused_above_cells_and_the_limit(tmp_path, cells, n):
    mesh = tmp_path / "case" / "system"
    mesh.mkdir(parents=True, exist_ok=True)
    (mesh / "blockMeshDict").write_text(
        "blocks ( hex (0 1 2 3 4 5 6 7) ({} {} {}) simpleGrading (1 1 1) );\n".format(*cells)
    )
    total = cells[0] * cells[1] * cells[2]
    setting = dictionaries.parse_assignment(f"{run_cli.DECOMPOSE}={n}")
    if 1 <= n <= min(total, run_cli.MAX_SUBDOMAINS):
        assert run_cli.existing_processes(tmp_path / "case", [setting]) == n
    else:
        with pytest.raises(DictionaryError) as err:
            run_cli.existing_processes(tmp_path / "case", [setting])
        assert run_cli.DECOMPOSE in str(err.value)


@FUZZ
@given(depth=st.integers(0, 3), inside=st.booleans())
def test_a_setting_through_a_link_changes_only_the_case(template, depth, inside):
    """A link (possibly a chain of links) to a folder inside the case is followed; one that leaves the case is
    refused and the file outside keeps its bytes."""
    case = _fresh(template)
    outside = case.parent / "outside"
    outside.mkdir()
    shutil.copy(case / "constant" / "granularProperties", outside / "granularProperties")
    target = case / "constant" if inside else outside
    link = case / "link0"
    link.symlink_to(target, target_is_directory=True)
    for i in range(depth):  # a chain: link{i+1} -> link{i}
        (case / f"link{i + 1}").symlink_to(case / f"link{i}", target_is_directory=True)
    name = f"link{depth}/granularProperties:e=0.5"
    kept = (outside / "granularProperties").read_bytes()
    if inside:
        dictionaries.apply(case, [dictionaries.parse_assignment(name)])
        assert float(dictionaries.get(case, "constant/granularProperties", "e")) == 0.5
    else:
        with pytest.raises(DictionaryError) as err:
            dictionaries.apply(case, [dictionaries.parse_assignment(name)])
        assert "outside the case" in str(err.value)
    assert (outside / "granularProperties").read_bytes() == kept
    shutil.rmtree(case.parent)
