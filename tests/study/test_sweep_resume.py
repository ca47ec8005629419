"""The resume rule of run_sweep with a failed case stored: a plain rerun skips it (and still lists it),
--retry-failed reruns it alone; the complete case is never rerun nor rewritten.

One sweep of two theory cases, e = 0.9 (completes) and e = 0.95 (fails in its run, as a solver may: the
sweep refuses an out-of-range e such as 1.5 before anything runs, so the failure is made in the run)."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from pydriver.study.backends import TheoryBackend
from pydriver.study.sweeps import read_result, run_sweep, sweep_from_dict

SPEC = {"scene": "simple-shear", "model": "kt", "backend": "theory", "parameters": {"e": [0.9, 0.95], "phi": 0.3}}


@pytest.fixture
def failing_at_095(monkeypatch: pytest.MonkeyPatch) -> None:
    real = TheoryBackend._run

    def run(self: TheoryBackend, scene: str, model: str, params: dict, case_dir: Path) -> dict:
        if params["e"] == 0.95:
            raise RuntimeError("the closures failed at e = 0.95")
        return real(self, scene, model, params, case_dir)

    monkeypatch.setattr(TheoryBackend, "_run", run)


def _first_run(out: Path) -> tuple[Path, Path, bytes]:
    """Run the sweep once; return the folders of the complete and the failed case and the complete case's
    result.json as bytes."""
    first = run_sweep(sweep_from_dict(SPEC), out, progress=False)
    assert (first.cases_done, first.cases_skipped, first.cases_failed) == (1, 0, 1)
    folders = {read_result(p)["params"]["e"]: p for p in (out / "cases").iterdir() if read_result(p) is not None}
    assert set(folders) == {0.9, 0.95}
    assert read_result(folders[0.9])["status"] == "done" and read_result(folders[0.95])["status"] == "failed"
    return folders[0.9], folders[0.95], (folders[0.9] / "result.json").read_bytes()


def _check_failure_listed(summary, failed: Path) -> None:
    assert [f["case_id"] for f in summary.failures] == [failed.name]
    assert "e = 0.95" in summary.failures[0]["reason"]
    with open(summary.table) as handle:
        rows = {row["e"]: row for row in csv.DictReader(handle)}
    assert rows["0.95"]["status"] == "failed" and "e = 0.95" in rows["0.95"]["error"]
    assert rows["0.9"]["status"] == "done"


def test_plain_resume_skips_the_failed_case_and_keeps_listing_it(tmp_path: Path, failing_at_095: None) -> None:
    complete, failed, before = _first_run(tmp_path)
    failed_before = (failed / "result.json").read_bytes()
    summary = run_sweep(sweep_from_dict(SPEC), tmp_path, progress=False)
    assert (summary.cases_done, summary.cases_skipped, summary.cases_failed) == (0, 2, 0)
    _check_failure_listed(summary, failed)
    assert (complete / "result.json").read_bytes() == before
    assert (failed / "result.json").read_bytes() == failed_before  # skipped: not rerun either


def test_retry_failed_reruns_only_the_failed_case(tmp_path: Path, failing_at_095: None) -> None:
    complete, failed, before = _first_run(tmp_path)
    summary = run_sweep(sweep_from_dict(SPEC), tmp_path, retry_failed=True, progress=False)
    assert (summary.cases_done, summary.cases_skipped, summary.cases_failed) == (0, 1, 1)
    _check_failure_listed(summary, failed)
    assert (complete / "result.json").read_bytes() == before
    assert read_result(failed)["status"] == "failed"
