"""Sweeps: grid expansion, resumption after SIGKILL, failures recorded, bad files refused by name.

The cases run on the theory backend (the closures), so every stored number can be checked against
pydriver.theory.homogeneous directly."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from pydriver.study.sweeps import load_sweep, read_result, run_sweep, sweep_from_dict
from pydriver.theory.homogeneous import simple_shear
from pydriver.theory.validation import ParameterError

REPO = Path(__file__).resolve().parents[2]
SWEEP = textwrap.dedent("""
    scene = "simple-shear"
    model = ["kt", "mkt"]
    backend = "theory"
    [parameters]
    e = [0.8, 0.9]
    phi = [0.1, 0.3, 0.5]
    kstar = [1e5]
""")


def _table(path: Path) -> list[dict[str, str]]:
    with open(path) as handle:
        return list(csv.DictReader(handle))


@pytest.mark.plumbing
def test_sweep_runs_every_case_and_table_matches_theory(tmp_path: Path) -> None:
    (tmp_path / "s.toml").write_text(SWEEP)
    summary = run_sweep(load_sweep(tmp_path / "s.toml"), tmp_path / "out", progress=False)
    assert (summary.cases_total, summary.cases_done, summary.cases_failed) == (12, 12, 0)
    rows = _table(Path(summary.table))
    assert len(rows) == 12
    for row in rows:
        expected = simple_shear(
            float(row["phi"]), float(row["e"]), row["model"], kstar=1e5 if row["model"] == "mkt" else None
        )
        assert float(row["T_star"]) == pytest.approx(expected.T_star, rel=1e-14)
        assert row["status"] == "done"


def _kill_after(n_cases: int, sweep_file: Path, out: Path) -> subprocess.CompletedProcess:
    """Run the sweep in a child that SIGKILLs itself right after its n-th case completes."""
    code = textwrap.dedent(f"""
        import os, signal
        from pydriver.study.sweeps import load_sweep, run_sweep
        done = []
        def hook(result):
            done.append(result)
            if len(done) == {n_cases}:
                os.kill(os.getpid(), signal.SIGKILL)
        run_sweep(load_sweep({str(sweep_file)!r}), {str(out)!r}, progress=False, on_case=hook)
    """)
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)


def test_sweep_killed_resumes_without_rerunning(tmp_path: Path) -> None:
    sweep_file = tmp_path / "s.toml"
    sweep_file.write_text(SWEEP)
    out = tmp_path / "out"
    child = _kill_after(5, sweep_file, out)
    assert child.returncode == -9
    finished = {
        p.name: p.joinpath("result.json").read_text() for p in (out / "cases").iterdir() if (p / "result.json").exists()
    }
    assert len(finished) == 5
    # a case caught mid-way leaves only a .partial folder: simulate one, it must be cleared and rerun
    (out / "cases" / "kt_stale.partial").mkdir()
    summary = run_sweep(load_sweep(sweep_file), out, progress=False)
    assert (summary.cases_skipped, summary.cases_done, summary.cases_failed) == (5, 7, 0)
    for name, text in finished.items():  # untouched: not rerun, not rewritten
        assert (out / "cases" / name / "result.json").read_text() == text
    assert len(_table(Path(summary.table))) == 12
    again = run_sweep(load_sweep(sweep_file), out, progress=False)
    assert (again.cases_skipped, again.cases_done) == (12, 0)


def test_failed_case_is_recorded_and_others_finish(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from pydriver.study.backends import TheoryBackend

    real = TheoryBackend._run

    def fails_at_095(self: TheoryBackend, scene: str, model: str, params: dict, case_dir: Path) -> dict:
        if params["e"] == 0.95:  # valid at load, failing in the run (as a solver may)
            raise RuntimeError("the closures failed at e = 0.95")
        return real(self, scene, model, params, case_dir)

    monkeypatch.setattr(TheoryBackend, "_run", fails_at_095)
    sweep = sweep_from_dict(
        {"scene": "simple-shear", "model": "kt", "backend": "theory", "parameters": {"e": [0.9, 0.95], "phi": 0.3}}
    )
    summary = run_sweep(sweep, tmp_path, progress=False)
    assert (summary.cases_done, summary.cases_failed) == (1, 1)
    rows = {row["e"]: row for row in _table(Path(summary.table))}
    assert rows["0.95"]["status"] == "failed" and "e = 0.95" in rows["0.95"]["error"]
    assert float(rows["0.9"]["T_star"]) == pytest.approx(1.236, abs=6e-4)


@pytest.mark.plumbing
def test_parallel_workers_give_the_same_table(tmp_path: Path) -> None:
    sweep = sweep_from_dict(
        {
            "scene": "simple-shear",
            "model": ["kt", "ekt"],
            "backend": "theory",
            "parameters": {"e": [0.7, 0.95], "phi": [0.2, 0.4]},
        }
    )
    serial = run_sweep(sweep, tmp_path / "a", progress=False)
    parallel = run_sweep(sweep, tmp_path / "b", workers=2, progress=False)
    strip = lambda rows: sorted((r["case_id"], r["T_star"]) for r in rows)  # noqa: E731
    assert strip(_table(Path(serial.table))) == strip(_table(Path(parallel.table)))


def test_points_run_once_per_grid_combination_each_with_its_values(tmp_path: Path) -> None:
    """`points` are cases that are no grid: (e, phi) pairs here, each crossed with the grid's models and kstar."""
    sweep = sweep_from_dict(
        {
            "scene": "simple-shear",
            "model": ["kt", "mkt"],
            "backend": "theory",
            "parameters": {"kstar": [1e5, 1e6]},
            "points": [{"e": 0.7, "phi": 0.2}, {"e": 0.95, "phi": 0.5}],
        }
    )
    summary = run_sweep(sweep, tmp_path, progress=False)
    rows = _table(Path(summary.table))
    assert (summary.cases_done, len(rows)) == (8, 8)
    assert {(r["e"], r["phi"]) for r in rows} == {("0.7", "0.2"), ("0.95", "0.5")}
    for row in rows:
        expected = simple_shear(
            float(row["phi"]),
            float(row["e"]),
            row["model"],
            kstar=float(row["kstar"]) if row["model"] == "mkt" else None,
        )
        assert float(row["T_star"]) == pytest.approx(expected.T_star, rel=1e-14)
    assert json.loads((tmp_path / "sweep.json").read_text())["points"][1] == {"e": 0.95, "phi": 0.5}


def test_cooling_sweep_writes_series(tmp_path: Path) -> None:
    sweep = sweep_from_dict(
        {
            "scene": "cooling",
            "model": "kt",
            "backend": "theory",
            "parameters": {"e": 0.9, "phi": 0.1, "T0": 1e-3, "t_end": 2.0},
        }
    )
    summary = run_sweep(sweep, tmp_path, progress=False)
    case = next((tmp_path / "cases").iterdir())
    assert read_result(case)["status"] == "done"
    assert (case / "cooling.csv").read_text().startswith("t,T")
    assert summary.cases_done == 1


@pytest.mark.parametrize(
    "text, fragment",
    [
        ('scene = "simple-shear"\nmodel = "kt"\nbackend = "theory"\n[parameters]\nfoo = 1', "parameters.foo = 1"),
        ('scene = "simple-shear"\nmodel = "kt"\n[parameters\n', "valid TOML"),
        ('scene = "nope"\nmodel = "kt"', "scene = 'nope'"),
        ('scene = "cooling"\nmodel = ["kt", "xx"]', "model = 'xx'"),
        ('scene = "cooling"\nmodel = "kt"\nextra = 1', "extra = 1"),
        (
            'scene = "simple-shear"\nmodel = "kt"\nbackend = "theory"\n[parameters]\ne = 0.9\n[[points]]\ne = 0.8',
            "points[0].e = 0.8",
        ),
        (
            'scene = "simple-shear"\nmodel = "kt"\nbackend = "theory"\n[[points]]\nphi = 0.3\n[[points]]\nfoo = 2',
            "points[1].foo = 2",
        ),
        ('scene = "simple-shear"\nmodel = "kt"\nbackend = "theory"\n[[points]]\nphi = [0.3, 0.4]', "points[0].phi"),
    ],
)
def test_bad_sweep_files_are_refused_by_name(tmp_path: Path, text: str, fragment: str) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ParameterError) as info:
        load_sweep(path)
    assert fragment in str(info.value)
    run = subprocess.run(
        [sys.executable, "-m", "pydriver", "sweep", str(path), "--out", str(tmp_path / "o")],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=120,
    )
    assert run.returncode == 2 and len(run.stderr.strip().splitlines()) == 1 and fragment in run.stderr


@pytest.mark.plumbing
def test_sweep_command_json(tmp_path: Path) -> None:
    path = tmp_path / "s.toml"
    path.write_text(SWEEP)
    run = subprocess.run(
        [sys.executable, "-m", "pydriver", "sweep", str(path), "--out", str(tmp_path / "o"), "--json"],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    assert (out["cases_total"], out["cases_done"], out["cases_skipped"], out["cases_failed"]) == (12, 12, 0, 0)
    assert Path(out["table"]).is_file()


def _solver_built() -> bool:
    from pydriver.setup_env import APPBIN

    return (APPBIN / "granularFoam").exists()


@pytest.mark.openfoam
@pytest.mark.skipif(not _solver_built(), reason="granularFoam not built: run `python3 -m pydriver setup`")
def test_openfoam_sweep_equals_theory_sweep(tmp_path: Path) -> None:
    """The same grid on both backends: OpenFOAM's one-cell simple shear against the closures' root."""
    grid = {"e": [0.9], "phi": [0.3, 0.6]}
    foam = run_sweep(
        sweep_from_dict({"scene": "simple-shear", "model": ["kt", "mkt"], "parameters": grid}),
        tmp_path / "foam",
        progress=False,
    )
    theory = run_sweep(
        sweep_from_dict(
            {
                "scene": "simple-shear",
                "model": ["kt", "mkt"],
                "backend": "theory",
                "parameters": {**grid, "kstar": [1e5]},
            }
        ),
        tmp_path / "theory",
        progress=False,
    )
    assert foam.cases_done == theory.cases_done == 4
    by_key = lambda rows: {(r["model"], r["phi"]): r for r in rows}  # noqa: E731
    f, t = by_key(_table(Path(foam.table))), by_key(_table(Path(theory.table)))
    for key, row in t.items():
        assert f[key]["steady"] == row["steady"]
        if row["steady"] == "True":
            assert float(f[key]["T_star"]) == pytest.approx(float(row["T_star"]), rel=1e-6)
        else:
            assert "runaway" in f[key]["reason"]


def test_unwritable_output_folder_is_one_clear_line(tmp_path: Path) -> None:
    path = tmp_path / "s.toml"
    path.write_text(SWEEP)
    run = subprocess.run(
        [sys.executable, "-m", "pydriver", "sweep", str(path), "--out", "/proc/no/such/folder"],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=120,
    )
    assert run.returncode == 1 and "Traceback" not in run.stderr
    assert run.stderr.strip().startswith("pydriver: error: cannot write /proc/no")


def test_a_dem_sweep_after_a_dem_case_in_this_process_keeps_its_workers() -> None:
    """A sweep of one DEM case runs it without workers; a later two-worker DEM sweep forks this process.
    Once numba's GNU OpenMP layer has run a kernel here, a forked worker aborts in its first kernel and the
    pool breaks (BrokenProcessPool: the full reproduction died this way between the system-size and the
    second-stiffness sweeps). Run in a fresh interpreter, so that the parent's state is this test's own."""
    script = textwrap.dedent("""
        import sys, tempfile
        from pathlib import Path
        from pydriver.study.sweeps import run_sweep, sweep_from_dict
        out = Path(tempfile.mkdtemp())
        base = {"scene": "simple-shear", "model": "dem",
                "parameters": {"phi": 0.3, "e": 0.9, "kstar": 1e3, "particles": 64, "strain": 0.5, "threads": 2}}
        one = run_sweep(sweep_from_dict(base), out / "one", workers=1, progress=False)
        two = sweep_from_dict({**base, "parameters": {**base["parameters"], "phi": [0.2, 0.25]}})
        summary = run_sweep(two, out / "two", workers=2, progress=False)
        import numba
        numba.set_num_threads(2)  # now the threads have started here: the workers come from a forkserver
        three = sweep_from_dict({**base, "parameters": {**base["parameters"], "phi": [0.15, 0.35]}})
        late = run_sweep(three, out / "three", workers=2, progress=False)
        print(one.cases_done, summary.cases_done, summary.cases_failed, late.cases_done, late.cases_failed)
    """)
    run = subprocess.run(
        [sys.executable, "-c", script],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=Path(__file__).resolve().parents[2],
    )
    assert run.returncode == 0, run.stderr[-2000:]
    assert run.stdout.split()[-5:] == ["1", "2", "0", "2", "0"], run.stdout


def test_each_case_records_the_commit_of_the_code_that_ran_it(tmp_path: Path) -> None:
    """result.json says what code made the run (`git describe --always --dirty` of this checkout), and the
    k* map's store takes it from there when `collect` is given no --commit."""
    from pydriver.report.kstar_map import run_row

    (tmp_path / "s.toml").write_text(SWEEP)
    run_sweep(load_sweep(tmp_path / "s.toml"), tmp_path / "out", progress=False)
    records = [json.loads(p.read_text()) for p in (tmp_path / "out" / "cases").glob("*/result.json")]
    head = subprocess.run(
        ["git", "rev-parse", "--short=7", "HEAD"], cwd=Path(__file__).parent, capture_output=True, text=True
    ).stdout.strip()
    assert records and all(r["commit"].startswith(head) for r in records), (head, records[0]["commit"])
    case = tmp_path / "dem-case"
    case.mkdir()
    fake = {"status": "done", "scene": "simple-shear", "model": "dem", "commit": "abc1234-dirty", "case_id": "x",
            "params": {"kstar": 1e5, "e": 0.9, "phi": 0.5, "particles": 64, "strain": 2.0},
            "outputs": {"T_star": 1.0, "T_star_err": 0.01, "steady": True}}  # fmt: skip
    (case / "result.json").write_text(json.dumps(fake))
    assert run_row(case)["commit"] == "abc1234-dirty"
    assert run_row(case, commit="given")["commit"] == "given"


def test_the_commit_is_read_as_git_describe_dirty_names_it_without_touching_the_index(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """describe_checkout against `git describe --always --dirty` itself, clean, stat-only touched, edited and
    staged; and it leaves .git/index as it was (describe --dirty rewrites it under a lock that a Ctrl-C could
    leave behind): a stat-only change is what makes git want to rewrite it."""
    import os

    from pydriver.study.sweeps import describe_checkout

    def git(*args: str) -> str:
        env = {**os.environ, "GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@t", "GIT_COMMITTER_NAME": "t",
               "GIT_COMMITTER_EMAIL": "t@t"}  # fmt: skip
        return subprocess.run(["git", *args], cwd=tmp_path, env=env, capture_output=True, text=True, check=True).stdout

    git("init", "-q")
    (tmp_path / "a.txt").write_text("one\n")
    git("add", "a.txt")
    git("commit", "-q", "-m", "first")
    index = tmp_path / ".git" / "index"
    for change in ("clean", "touched", "edited", "staged"):
        if change == "touched":
            os.utime(tmp_path / "a.txt", (1e9, 1e9))  # same content, other stat: git would refresh the index
        if change == "edited":
            (tmp_path / "a.txt").write_text("two\n")
        if change == "staged":
            git("add", "a.txt")
        before = (index.read_bytes(), index.stat().st_mtime_ns)
        ours = describe_checkout(tmp_path)
        assert (index.read_bytes(), index.stat().st_mtime_ns) == before, change
        assert not (tmp_path / ".git" / "index.lock").exists()
        assert ours == git("describe", "--always", "--dirty", "--abbrev=7").strip(), change
        assert ours is not None and ours.endswith("-dirty") == (change in ("edited", "staged")), (change, ours)
    outside = tmp_path / "nogit"
    outside.mkdir()
    monkeypatch.setenv("GIT_CEILING_DIRECTORIES", str(tmp_path.parent))  # no checkout above, wherever /tmp is
    monkeypatch.setenv("GIT_DIR", str(outside / "none"))
    assert describe_checkout(outside) is None


def test_a_case_another_sweep_finished_is_copied_not_rerun(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """run_sweep's reuse_from: the cases a sibling sweep finished (same case id) are copied whole and count as
    found complete; the others run; a failed case there is run again here; results equal a fresh sweep's."""
    from pydriver.study.backends import TheoryBackend

    real = TheoryBackend._run
    ran: list[float] = []

    def counted(self: TheoryBackend, scene: str, model: str, params: dict, case_dir: Path) -> dict:
        ran.append(params["phi"])
        if params["phi"] == 0.3 and case_dir.parent.parent.name == "first":
            raise RuntimeError("failed in the first sweep")
        return {**real(self, scene, model, params, case_dir), "folder": str(case_dir)}  # a path, as the DEM's out

    monkeypatch.setattr(TheoryBackend, "_run", counted)
    spec = {"scene": "simple-shear", "model": "kt", "backend": "theory", "parameters": {"e": 0.9, "phi": [0.1, 0.3]}}
    first = run_sweep(sweep_from_dict(spec), tmp_path / "first", progress=False)
    assert (first.cases_done, first.cases_failed) == (1, 1)
    ran.clear()
    wider = {**spec, "parameters": {"e": 0.9, "phi": [0.1, 0.3, 0.5]}}
    second = run_sweep(sweep_from_dict(wider), tmp_path / "second", progress=False, reuse_from=[tmp_path / "first"])
    assert sorted(ran) == [0.3, 0.5]  # phi = 0.1 copied; 0.3 failed there, so run here
    assert (second.cases_skipped, second.cases_reused, second.cases_done) == (1, 1, 2)
    fresh = run_sweep(sweep_from_dict(wider), tmp_path / "fresh", progress=False)
    timeless = [
        [{k: v for k, v in r.items() if k not in ("wall_s", "folder")} for r in _table(Path(s.table))]
        for s in (second, fresh)
    ]
    assert timeless[0] == timeless[1]
    assert not list((tmp_path / "second" / "cases").glob("*.copying"))
    # the copy names its own folder and the one it ran in; its date (mtime) is the run's
    (copied,) = [c for c in (tmp_path / "first" / "cases").iterdir() if read_result(c)["status"] == "done"]
    copy = tmp_path / "second" / "cases" / copied.name
    record = read_result(copy)
    assert record["outputs"]["folder"] == str(copy) and record["reused_from"] == str(copied)
    assert (copy / "result.json").stat().st_mtime_ns == (copied / "result.json").stat().st_mtime_ns


def test_ctrl_c_during_a_pool_wait_leaves_no_future_locked_and_the_handler_restored() -> None:
    """sweeps._wait_for_some's contract: a SIGINT while waiting on 200 futures comes out as KeyboardInterrupt
    after the wait, every future's lock free, Python's SIGINT handler back. (The race it closes, a
    KeyboardInterrupt inside concurrent.futures.wait's lock taking that left locks held and hung the exit of
    1 in 8 two-worker sweeps, is timing; the Ctrl-C sweep test above meets it, and 60 of 60 loops passed.)"""
    import os
    import signal
    import threading
    from concurrent.futures import ThreadPoolExecutor

    from pydriver.study.sweeps import _wait_for_some

    before = signal.getsignal(signal.SIGINT)
    release = threading.Event()
    with ThreadPoolExecutor(max_workers=2) as pool:
        futures = {pool.submit(release.wait, 30) for _ in range(200)}
        threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        with pytest.raises(KeyboardInterrupt):
            _wait_for_some(futures)
        assert signal.getsignal(signal.SIGINT) is before
        for fut in futures:
            assert fut._condition.acquire(blocking=False), "a future's lock is still held"
            fut._condition.release()
        release.set()
