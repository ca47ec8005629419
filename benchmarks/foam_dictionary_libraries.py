"""PyFoam against foamlib on the project's case dictionaries: which parses what, how fast, and what a one-entry
edit does to the file (the measurement behind pydriver.foam.dictionaries' choice; docs/solver.md).

Files: every dictionary under system/, constant/ and 0/ of foam_cases/{simpleShear,homogeneousCooling,
planeShear,fluidisedBedMKT} and of Debian's stock fluidisedBed tutorial (extracted by the setup). For each file:
  * parse: does the library read it (PyFoam's ParsedParameterFile, foamlib's FoamFile.as_dict), and in what
    wall time (best of 3);
  * agree: do both read the same number for every plain-number entry PyFoam finds;
  * edit: the last plain-number entry set to 1234.5 by PyFoam (assign, str(file)), by foamlib (FoamFile[...]
    = 1234.5, its own in-place writer) and by pydriver.foam.dictionaries.apply (foamlib's entry location,
    the value's text replaced, PyFoam's read-back check); the number of lines `diff` shows changed (removed
    + added) and whether the other lines kept their bytes.
Not a test: prints one table and the totals.

    .venv/bin/python benchmarks/foam_dictionary_libraries.py
"""

from __future__ import annotations

import difflib
import shutil
import tempfile
import time
import warnings
from pathlib import Path

from pydriver import setup_env
from pydriver.foam import dictionaries
from pydriver.foam import env as foam_env

CASES = [foam_env.CASES / n for n in ("simpleShear", "homogeneousCooling", "planeShear", "fluidisedBedMKT")]
STOCK = setup_env.OPENFOAM_SRC / setup_env.FLUIDISED_BED


def _files():
    roots = CASES + ([STOCK] if STOCK.is_dir() else [])
    return [
        (root, p)
        for root in roots
        for p in sorted(root.rglob("*"))
        if p.is_file() and p.parent.name in ("system", "constant", "0") and not p.name.startswith(".")
    ]


def _best(f, n=3):
    best, out = float("inf"), None
    for _ in range(n):
        t0 = time.perf_counter()
        try:
            out = f()
        except Exception as exc:  # the library's own error types
            return None, repr(exc)[:80]
        best = min(best, time.perf_counter() - t0)
    return best, out


def _numbers(node, path=()):
    from PyFoam.Basics.DataStructures import DictProxy

    for key in node.keys():
        if not isinstance(key, str) or key == "FoamFile" or key.startswith(("$", "#")):
            continue
        value = node[key]
        if isinstance(value, (dict, DictProxy)):
            yield from _numbers(value, path + (key,))
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            yield path + (key,), value


def _changed(a: str, b: str) -> int:
    return sum(1 for ln in difflib.ndiff(a.splitlines(), b.splitlines()) if ln[:2] in ("- ", "+ "))


def main() -> None:
    from foamlib import FoamFile
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile

    warnings.simplefilter("ignore")
    tmp = Path(tempfile.mkdtemp())
    rows, totals = (
        [],
        {
            "pf_s": 0.0,
            "fl_s": 0.0,
            "pf_ok": 0,
            "fl_ok": 0,
            "files": 0,
            "agree": 0,
            "numbers": 0,
            "edits": 0,
            "pf_lines": 0,
            "fl_lines": 0,
            "ours_lines": 0,
        },
    )
    for k, (root, path) in enumerate(_files()):
        rel = path.relative_to(root).as_posix()
        name = f"{'stock/' if root == STOCK else root.name + '/'}{rel}"
        pf_s, pf = _best(lambda path=path: ParsedParameterFile(str(path)))
        fl_s, fl = _best(lambda path=path: FoamFile(path).as_dict())
        totals["files"] += 1
        totals["pf_ok"] += pf_s is not None
        totals["fl_ok"] += fl_s is not None
        totals["pf_s"] += pf_s or 0.0
        totals["fl_s"] += fl_s or 0.0
        nums = list(_numbers(pf.content)) if pf_s is not None else []
        agree = 0
        if fl_s is not None:
            for entry, value in nums:
                node = fl
                try:
                    for key in entry:
                        node = node[key]
                    agree += float(node) == float(value)
                except (KeyError, TypeError, ValueError):
                    pass
        totals["agree"] += agree
        totals["numbers"] += len(nums)
        lines = ["-", "-", "-"]
        if nums:
            entry, _ = nums[-1]
            before = path.read_text()
            case = tmp / f"c{k}"
            shutil.copytree(root, case, ignore=shutil.ignore_patterns("polyMesh", "[1-9]*", "log.*"))
            target = case / rel
            parsed = ParsedParameterFile(str(target))
            node = parsed.content
            for key in entry[:-1]:
                node = node[key]
            node[entry[-1]] = 1234.5
            lines[0] = _changed(before, str(parsed))
            try:
                f = FoamFile(target)
                f[entry] = 1234.5
                lines[1] = _changed(before, target.read_text())
            except Exception as exc:
                lines[1] = f"fails ({type(exc).__name__})"
            target.write_text(before)
            dictionaries.apply(case, [dictionaries.Setting(rel, entry, "1234.5")])
            lines[2] = _changed(before, target.read_text())
            totals["edits"] += 1
            for key, v in zip(("pf_lines", "fl_lines", "ours_lines"), lines):
                totals[key] += v if isinstance(v, int) else 0
        rows.append(
            (
                name,
                "ok" if pf_s is not None else pf,
                "ok" if fl_s is not None else fl,
                f"{1e3 * pf_s:.1f}" if pf_s else "-",
                f"{1e3 * fl_s:.1f}" if fl_s else "-",
                f"{agree}/{len(nums)}",
                *lines,
            )
        )
    head = (
        "file",
        "PyFoam",
        "foamlib",
        "PyFoam ms",
        "foamlib ms",
        "numbers agree",
        "lines PyFoam",
        "lines foamlib",
        "lines apply",
    )
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        print("| " + " | ".join(str(x) for x in r) + " |")
    print(
        f"\nfiles {totals['files']}: parsed by PyFoam {totals['pf_ok']}, by foamlib {totals['fl_ok']}; parse time "
        f"PyFoam {totals['pf_s']:.2f} s, foamlib {totals['fl_s']:.2f} s; numbers read alike "
        f"{totals['agree']}/{totals['numbers']}; one-entry edits {totals['edits']}: lines changed PyFoam "
        f"{totals['pf_lines']}, foamlib {totals['fl_lines']}, apply {totals['ours_lines']}"
    )
    shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
