"""The package layout's contracts (import-linter, from pyproject.toml) and the absence of import cycles.

Both read the import statements themselves (grimp), function-level imports included, so a circle hidden
inside a function body counts. The contract check is shown to fail on a copy with one forbidden import.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import grimp
import pytest

REPO = Path(__file__).resolve().parents[2]
LINT = Path(sys.executable).with_name("lint-imports")


def _lint(root: Path) -> subprocess.CompletedProcess[str]:
    if not LINT.is_file():
        pytest.fail(f"import-linter is not installed in this environment ({LINT}): run `python3 -m pydriver setup`")
    return subprocess.run(
        [str(LINT), "--no-cache"],
        cwd=root,
        capture_output=True,
        text=True,
        timeout=300,
        env={"PATH": "/usr/bin:/bin", "PYTHONPATH": str(root)},
    )


def test_contracts_hold() -> None:
    run = _lint(REPO)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-2000:]
    assert "0 broken" in run.stdout


@pytest.mark.parametrize(
    "module, line, contract",
    [
        ("pydriver/theory/closures.py", "from pydriver.study import sweeps", "The theory is a leaf"),
        ("dem/probes.py", "from pydriver.foam import scenes", "The DEM takes only the theory"),
        ("pydriver/foam/scenes.py", "import pydriver.report.plots", "Layers"),
        ("pydriver/report/plots.py", "from dem import runner", "Only the studies and the CLI run the DEM"),
    ],
)
def test_a_forbidden_import_breaks_its_contract(tmp_path: Path, module: str, line: str, contract: str) -> None:
    for part in ("pydriver", "dem"):
        shutil.copytree(REPO / part, tmp_path / part, ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(REPO / "pyproject.toml", tmp_path / "pyproject.toml")
    target = tmp_path / module
    target.write_text(target.read_text() + f"\n\ndef _smuggled() -> None:\n    {line}  # noqa\n")
    run = _lint(tmp_path)
    assert run.returncode != 0, run.stdout[-3000:]
    broken = [ln for ln in run.stdout.splitlines() if ln.endswith("BROKEN")]
    assert any(ln.startswith(contract) for ln in broken), broken
    dotted = module.removesuffix(".py").replace("/", ".")
    assert dotted in run.stdout  # the report names the chain that starts at the smuggled import


def _cycles(graph: grimp.ImportGraph) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan), i.e. every import cycle."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.find_modules_directly_imported_by(v):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for module in sorted(graph.modules):
        if module not in index:
            visit(module)
    return found


def test_no_import_cycle_in_pydriver_or_dem() -> None:
    graph = grimp.build_graph("pydriver", "dem")
    cycles = _cycles(graph)
    chains = [graph.find_shortest_chain(c[0], c[1]) for c in cycles]
    assert not cycles, f"import cycles: {cycles}; e.g. {chains}"


def test_the_cycle_finder_finds_a_cycle() -> None:
    """The finder itself, on a graph with a known two-module cycle and a known three-module one."""
    graph = grimp.ImportGraph()
    for a, b in (("p.a", "p.b"), ("p.b", "p.a"), ("p.c", "p.d"), ("p.d", "p.e"), ("p.e", "p.c"), ("p.e", "p.f")):
        graph.add_import(importer=a, imported=b)
    assert sorted(_cycles(graph)) == [["p.a", "p.b"], ["p.c", "p.d", "p.e"]]
