"""Sweeps on a real dask.distributed LocalCluster (two worker processes): the same table as the local
pool, a worker SIGKILLed mid-case leaves the case to finish elsewhere, recorded once; bad --scheduler
input is one line. Cases run on the theory backend, so each number is checked against the closures."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

distributed = pytest.importorskip("distributed")

sys.path.insert(0, str(Path(__file__).parent))  # dask_gate, importable here and (via PYTHONPATH) in workers
import dask_gate  # noqa: E402

from pydriver.study import dask_runner  # noqa: E402
from pydriver.study.sweeps import Sweep, read_result, run_case, run_sweep, sweep_from_dict  # noqa: E402
from pydriver.theory.homogeneous import simple_shear  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
GRID = {"e": (0.8, 0.9), "phi": (0.1, 0.3, 0.5), "kstar": (1e5,)}


@pytest.fixture(scope="module")
def cluster():
    here = str(Path(__file__).parent)
    old = os.environ.get("PYTHONPATH")
    os.environ["PYTHONPATH"] = here + (os.pathsep + old if old else "")  # the spawned workers import dask_gate
    try:
        with distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as local:
            yield local
    finally:
        if old is None:
            os.environ.pop("PYTHONPATH", None)
        else:
            os.environ["PYTHONPATH"] = old


def _rows(table: str) -> list[dict[str, str]]:
    with open(table) as handle:
        return list(csv.DictReader(handle))


def _check_against_theory(rows: list[dict[str, str]]) -> None:
    for row in rows:
        expected = simple_shear(
            float(row["phi"]), float(row["e"]), row["model"], kstar=1e5 if row["model"] == "mkt" else None
        )
        assert float(row["T_star"]) == pytest.approx(expected.T_star, rel=1e-14)


def test_dask_sweep_gives_the_local_pools_table(cluster, tmp_path: Path) -> None:
    sweep = sweep_from_dict(
        {
            "scene": "simple-shear",
            "model": ["kt", "mkt"],
            "backend": "theory",
            "parameters": {k: list(v) for k, v in GRID.items()},
        }
    )
    local = run_sweep(sweep, tmp_path / "local", workers=2, progress=False)
    on_dask = run_sweep(sweep, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=False)
    assert (on_dask.cases_total, on_dask.cases_done, on_dask.cases_failed) == (12, 12, 0)
    strip = lambda rows: sorted({k: v for k, v in r.items() if k != "wall_s"}.items() for r in rows)  # noqa: E731
    assert strip(_rows(on_dask.table)) == strip(_rows(local.table))
    _check_against_theory(_rows(on_dask.table))
    again = run_sweep(sweep, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=False)
    assert (again.cases_skipped, again.cases_done) == (12, 0)  # resumed from the folder: nothing rerun


def test_worker_killed_mid_case_finishes_elsewhere_once(cluster, tmp_path: Path) -> None:
    gate = tmp_path / "gate"
    gate.mkdir()
    dask_gate.install(gate)
    with distributed.Client(cluster.scheduler_address, set_as_default=False) as client:
        client.register_plugin(dask_gate.GatePlugin(str(gate)))
    sweep = Sweep("simple-shear", ("kt", "mkt"), GRID, backend=dask_gate.NAME)
    out = tmp_path / "out"
    box: dict[str, object] = {}

    def sweep_thread() -> None:
        try:
            box["summary"] = run_sweep(sweep, out, scheduler=cluster.scheduler_address, progress=False)
        except BaseException as exc:  # re-raised in the test thread
            box["error"] = exc

    runner = threading.Thread(target=sweep_thread)
    runner.start()
    try:
        deadline = time.monotonic() + 60
        while not list(gate.glob("*.running")) and time.monotonic() < deadline:
            time.sleep(0.02)
        first = sorted(gate.glob("*.running"))[0]
        victim_case, victim_pid = first.stem.split("@")[0], int(first.stem.split("@")[1])
        assert (out / "cases" / f"{victim_case}.partial").is_dir()  # the case is running on that worker
        os.kill(victim_pid, signal.SIGKILL)
        time.sleep(1.0)  # let the scheduler see the worker gone before the gate opens
    finally:
        (gate / "release").touch()
        runner.join(timeout=120)
    assert not runner.is_alive()
    if "error" in box:
        raise box["error"]  # type: ignore[misc]
    summary = box["summary"]
    assert (summary.cases_total, summary.cases_done, summary.cases_failed) == (12, 12, 0)
    pids = {int(p.stem.split("@")[1]) for p in gate.glob(f"{victim_case}@*.running")}
    assert len(pids) == 2 and victim_pid in pids  # run twice: the killed attempt, then in another process
    rows = _rows(summary.table)
    assert sorted(r["case_id"] for r in rows) == sorted(c.case_id for c in sweep.cases())  # each case once
    _check_against_theory(rows)
    assert not list((out / "cases").glob("*.partial"))  # the killed attempt's folder did not survive
    assert read_result(out / "cases" / victim_case)["status"] == "done"


def test_client_killed_mid_sweep_resumes_with_each_case_once(cluster, tmp_path: Path) -> None:
    """The client dies while its cases run; the rerun submits them again while the orphaned attempts still
    run on the workers: the case lock makes each rerun wait and return the orphan's result."""
    gate = tmp_path / "gate"
    gate.mkdir()
    dask_gate.install(gate)
    with distributed.Client(cluster.scheduler_address, set_as_default=False) as client:
        client.register_plugin(dask_gate.GatePlugin(str(gate)))
    out = tmp_path / "out"
    code = (
        f"import sys; sys.path.insert(0, {str(Path(__file__).parent)!r}); import dask_gate, pathlib\n"
        f"dask_gate.install(pathlib.Path({str(gate)!r}))\n"
        "from pydriver.study.sweeps import Sweep, run_sweep\n"
        f"run_sweep(Sweep('simple-shear', ('kt', 'mkt'), {GRID!r}, backend=dask_gate.NAME), {str(out)!r}, "
        f"scheduler={cluster.scheduler_address!r}, progress=False)\n"
    )
    child = subprocess.Popen([sys.executable, "-c", code])
    try:
        deadline = time.monotonic() + 60
        while len(list(gate.glob("*.running"))) < 2 and time.monotonic() < deadline:
            time.sleep(0.02)
        orphans = {p.stem.split("@")[0] for p in gate.glob("*.running")}
        assert len(orphans) == 2  # one case running on each worker
        child.send_signal(signal.SIGKILL)
        child.wait(timeout=30)
    finally:
        if child.poll() is None:
            child.kill()
    sweep = Sweep("simple-shear", ("kt", "mkt"), GRID, backend=dask_gate.NAME)
    opener = threading.Timer(2.0, (gate / "release").touch)  # the orphans finish after the rerun resubmits
    opener.start()
    summary = run_sweep(sweep, out, scheduler=cluster.scheduler_address, progress=False)
    opener.join()
    assert (summary.cases_total, summary.cases_failed) == (12, 0)
    assert summary.cases_done + summary.cases_skipped == 12
    rows = _rows(summary.table)
    assert sorted(r["case_id"] for r in rows) == sorted(c.case_id for c in sweep.cases())  # each case once
    _check_against_theory(rows)
    for case_id in orphans:  # run once each: the rerun's attempt found the orphan's result under the lock
        assert len(list(gate.glob(f"{case_id}@*.running"))) == 1


def test_an_attempt_finding_the_case_recorded_returns_it_without_rerunning(tmp_path: Path) -> None:
    sweep = sweep_from_dict(
        {"scene": "simple-shear", "model": "kt", "backend": "theory", "parameters": {"e": 0.9, "phi": 0.3}}
    )
    case = sweep.cases()[0]
    folder = tmp_path / "cases" / case.case_id
    folder.parent.mkdir(parents=True)
    first = run_case(case, folder)
    stamp = (folder / "result.json").stat().st_mtime_ns
    # submitted before the first attempt wrote its result (stale=None): a second run would rewrite the file
    assert dask_runner.run_case_once(run_case, case, str(folder), "result.json", None) == json.loads(json.dumps(first))
    assert (folder / "result.json").stat().st_mtime_ns == stamp
    # a failed result seen at submission (stale = its text) is retried, as --retry-failed asks
    retried = dask_runner.run_case_once(
        run_case, case, str(folder), "result.json", (folder / "result.json").read_text()
    )
    assert retried["status"] == "done" and (folder / "result.json").stat().st_mtime_ns != stamp


@pytest.mark.parametrize(
    "extra, fragment",
    [
        (["--scheduler", "no-such-scheduler-file.json"], "--scheduler = 'no-such-scheduler-file.json'"),
        (["--scheduler", "tcp://127.0.0.1:8786", "--workers", "2"], "workers = 2"),
    ],
)
def test_bad_scheduler_input_is_one_line(tmp_path: Path, extra: list[str], fragment: str) -> None:
    path = tmp_path / "s.toml"
    path.write_text('scene = "simple-shear"\nmodel = "kt"\nbackend = "theory"\n[parameters]\ne = 0.9\nphi = 0.3\n')
    run = subprocess.run(
        [sys.executable, "-m", "pydriver", "sweep", str(path), "--out", str(tmp_path / "o"), *extra],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=120,
    )
    assert run.returncode == 2 and len(run.stderr.strip().splitlines()) == 1, run.stderr
    assert fragment in run.stderr and "Traceback" not in run.stderr
