"""The work behind `pydriver sweep` and `pydriver stability`: run, then print a summary or one JSON object."""

from __future__ import annotations

import json
from pathlib import Path

from pydriver.arguments import EXIT_FAILED
from pydriver.report.stability_table import summary_markdown
from pydriver.study.stability import run_matrix
from pydriver.study.sweeps import load_sweep, run_sweep


def sweep(
    file: str, out: str | None, workers: int, retry_failed: bool, as_json: bool, scheduler: str | None = None
) -> int:
    spec = load_sweep(file)
    folder = Path(out) if out else Path("runs") / Path(file).stem
    summary = run_sweep(
        spec, folder, workers=workers, retry_failed=retry_failed, progress=not as_json, scheduler=scheduler
    )
    failed = EXIT_FAILED if summary.failures else 0  # a failed case (this run's or a kept one) fails the sweep
    if as_json:
        print(json.dumps(summary.as_dict()))
        return failed
    print(
        f"sweep {file}: {summary.cases_total} cases, {summary.cases_done} run, "
        f"{summary.cases_skipped} found complete, {summary.cases_failed} failed; table {summary.table}"
    )
    for failure in summary.failures:
        print(f"  failed: {failure['case_id']}: {failure['reason']}")
    for text in summary.warnings:
        print(f"  warning (some cases): {text}")
    return failed


def stability(out: str, level: str, as_json: bool) -> int:
    rows = run_matrix(out, level)
    if as_json:
        counts: dict[str, int] = {}
        for r in rows:
            counts[r["outcome"]] = counts.get(r["outcome"], 0) + 1
        print(json.dumps({"cases": len(rows), "outcomes": counts, "table": str(Path(out) / "stability.csv")}))
    else:
        print(summary_markdown(rows))
    return EXIT_FAILED if any(r["outcome"] == "error" for r in rows) else 0
