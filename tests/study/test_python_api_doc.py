"""docs/python-api.md runs as written: its ```python blocks, in order, in one namespace, from an empty folder.
Their asserts are the checks (granularFoam's one cell against the closed form, the solids conserved in the
plane-shear fields read with meshio, a resumed sweep running nothing twice), so the page cannot drift from
the API without this failing."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from pydriver.foam import env as foam_env

PAGE = Path(__file__).resolve().parents[2] / "docs" / "python-api.md"


def blocks(text: str) -> list[str]:
    return re.findall(r"^```python\n(.*?)^```$", text, flags=re.S | re.M)


def test_the_page_has_the_blocks_it_names() -> None:
    found = blocks(PAGE.read_text())
    assert len(found) == 5 and all("assert " in block for block in found)


@pytest.mark.skipif(foam_env.missing_build() is not None, reason="granularFoam not built: run the setup")
def test_every_block_of_the_python_api_page_runs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, object] = {"__name__": "python_api_doc"}
    for number, block in enumerate(blocks(PAGE.read_text()), start=1):
        try:
            exec(compile(block, f"{PAGE.name}, block {number}", "exec"), namespace)
        except Exception as exc:
            raise AssertionError(f"docs/python-api.md block {number} fails: {exc!r}") from exc
