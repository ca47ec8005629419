"""Hostile input and faults (issue 23, section 3): each defect a hostile pass found, as the user met it.

Bad input is one line naming the key (or the file) and the allowed range, exit 2, no traceback; a failed
run exits 1, no steady state 3, Ctrl-C 130 with what was complete kept; the README's table says so.
In-process where nothing would run (the fuzz's sentinel), a subprocess where a signal, a file-size limit
or a second process is the point.
"""

from __future__ import annotations

import csv
import fcntl
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

from pydriver import arguments
from pydriver.study import sweeps
from pydriver.study.backends import TheoryBackend
from pydriver.study.sweeps import Case, read_result, run_case, run_sweep, sweep_from_dict
from tests.cli.test_bad_input_fuzz import assert_refused, call

REPO = Path(__file__).resolve().parents[2]


def pydriver(*args: str, timeout: float = 300, **kwargs: Any) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "pydriver", *args], capture_output=True, text=True, cwd=REPO, timeout=timeout, **kwargs
    )


def one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err[-3000:]
    return lines[0]


def _solver_built() -> bool:
    from pydriver.setup_env import APPBIN

    return (APPBIN / "granularFoam").exists()


needs_solver = pytest.mark.skipif(not _solver_built(), reason="granularFoam not built: run `python3 -m pydriver setup`")


# ------------------------------------------------------------------ tracebacks
@pytest.mark.parametrize(
    "argv, key",
    [
        (["dem", "simple-shear", "--set", "particles=200", "strain=1e308"], "strain"),
        (["dem", "simple-shear", "--set", "particles=200", "steps=1e308"], "steps"),
        (["dem", "cooling", "--set", "particles=200", "time_tE=1e308"], "time_tE"),
        (["dem", "simple-shear", "--engine", "lammps", "--set", "particles=200", "steps=1e308"], "steps"),
        (["dem", "plane-shear", "--set", "particles=800", "elastic_time=1e308"], "elastic_time"),
        (["dem", "simple-shear", "--set", "particles=200", "gammadot=1e308"], "gammadot"),
    ],
)
def test_dem_run_lengths_that_overflow_are_refused(argv: list[str], key: str) -> None:
    """Was OverflowError with a traceback (rc 1): int() of an infinite step count, or kn from gammadot^2."""
    rc, _, err = call(argv, build=True)
    line = one_line(err)
    assert rc == 2 and key in line, err
    assert len(line) < 400  # no 300-digit step count


def test_dem_tiny_dt_names_the_keys_not_a_300_digit_count() -> None:
    rc, _, err = call(["dem", "simple-shear", "--set", "particles=200", "dt=1e-300"], build=True)
    line = one_line(err)
    assert rc == 2 and "dt=1e-300" in line and "strain" in line and "1e+302 steps" in line
    assert not re.search(r"\d{20}", line)


def test_sweep_string_value_refused_on_every_backend(tmp_path: Path) -> None:
    """e = "0.9" raised TypeError on the openfoam backend (the theory backend ran it)."""
    for backend, model in (("openfoam", "kt"), ("theory", "kt"), ("dem", "dem")):
        path = tmp_path / f"{backend}.toml"
        path.write_text(
            f'scene = "simple-shear"\nmodel = "{model}"\nbackend = "{backend}"\n[parameters]\ne = "0.9"\nphi = 0.3\n'
        )
        assert_refused(["sweep", str(path), "--out", str(tmp_path / backend)], "e")
        assert not (tmp_path / backend).exists()


def test_theory_backend_checks_every_case_at_load(tmp_path: Path) -> None:
    """A list with nan in the middle ran on the theory backend; openfoam and dem refused it at load."""
    path = tmp_path / "s.toml"
    path.write_text(
        'scene = "simple-shear"\nmodel = "kt"\nbackend = "theory"\n[parameters]\ne = 0.9\nphi = [0.2, nan, 0.4]\n'
    )
    assert_refused(["sweep", str(path), "--out", str(tmp_path / "out")], "phi")
    assert not (tmp_path / "out").exists()


# ------------------------------------------------------------------ Ctrl-C
def _sigint_default() -> None:
    """In the child: Ctrl-C as a terminal delivers it, where this run was started with SIGINT ignored (a
    background job of a non-interactive shell), which the command would inherit and keep."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _interrupt_when(proc: subprocess.Popen, ready: Any, limit: float = 120.0) -> tuple[int, str, str]:
    """SIGINT to the process group (as a terminal's Ctrl-C) once ready() holds; (rc, stdout, stderr)."""
    start = time.monotonic()
    while not ready():
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - start < limit, "never got ready"
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    return proc.returncode, out, err


def _theory_grid(path: Path, n: int = 400) -> None:
    phis = ", ".join(f"{0.05 + 0.5 * i / n:.6f}" for i in range(n))
    path.write_text(
        f'scene = "simple-shear"\nmodel = "kt"\nbackend = "theory"\n[parameters]\ne = 0.9\nphi = [{phis}]\n'
    )


def _children(pid: int) -> list[int]:
    """The live child processes of `pid` (Linux /proc)."""
    kids: list[int] = []
    for task in Path(f"/proc/{pid}/task").glob("*/children"):
        try:
            kids += [int(k) for k in task.read_text().split()]
        except OSError:  # the thread ended
            pass
    return kids


def _has_written(pid: int) -> bool:
    """Whether the process wrote anything (/proc/PID/io wchar): a pool worker writes only once its initializer
    ran (a result on the result pipe, a case's files), so it is past the point where Ctrl-C would reach
    Python's default handler and print a traceback."""
    try:
        text = Path(f"/proc/{pid}/io").read_text()
    except OSError:
        return False
    return int(re.search(r"^wchar: (\d+)$", text, re.M).group(1)) > 0  # type: ignore[union-attr]


@pytest.mark.parametrize("workers", ["1", "2"])
def test_ctrl_c_during_a_sweep_is_one_line_exit_130_and_resumes(tmp_path: Path, workers: str) -> None:
    """Ctrl-C once every worker runs cases and some are complete, the sweep being unfinished: all three are
    checked, and the SIGINT sent, with the sweep's process group stopped, so that no timing decides them (a
    loaded machine made the two-worker case fail 1 in 3: a worker not yet started, or the sweep done first).
    The grid (1000 cases, seconds of work) leaves the 50 ms polls many chances to see the unfinished state."""
    n = 1000
    sweep_file = tmp_path / "s.toml"
    _theory_grid(sweep_file, n)
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "pydriver", "sweep", str(sweep_file), "--out", str(out), "--workers", workers],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        preexec_fn=_sigint_default,
    )

    def ready() -> bool:
        done = len(list((out / "cases").glob("*/result.json")))
        if done >= n:
            raise AssertionError(f"the sweep finished all {n} cases before it could be interrupted")
        workers_up = int(workers) == 1 or sum(map(_has_written, _children(proc.pid))) >= int(workers)
        return workers_up and done >= 5

    start = time.monotonic()
    while True:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - start < 300, "never got ready"
        os.killpg(proc.pid, signal.SIGSTOP)
        try:
            if ready():
                os.killpg(proc.pid, signal.SIGINT)  # delivered at SIGCONT, the state as checked
                break
        finally:
            os.killpg(proc.pid, signal.SIGCONT)
        time.sleep(0.05)
    _, err = proc.communicate(timeout=120)
    rc = proc.returncode
    line = one_line(err)
    assert rc == 130 and "interrupted" in line and "resumes" in line, err
    kept = {p.parent.name for p in (out / "cases").glob("*/result.json") if ".partial" not in p.parent.name}
    assert kept and len(kept) < n and all(read_result(out / "cases" / k)["status"] == "done" for k in kept)
    again = pydriver("sweep", str(sweep_file), "--out", str(out), "--json", "--workers", "2")
    assert again.returncode == 0, again.stderr
    summary = json.loads(again.stdout)
    assert summary["cases_skipped"] >= len(kept) and summary["cases_failed"] == 0
    assert summary["cases_skipped"] + summary["cases_done"] == n


def test_ctrl_c_during_stability_is_one_line_exit_130(tmp_path: Path) -> None:
    """The real matrix, interrupted in its first cases (OpenFOAM's, or their failures where it is not built)."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "pydriver", "stability", "--out", str(tmp_path / "st")],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        preexec_fn=_sigint_default,
    )
    rc, _, err = _interrupt_when(proc, lambda: (tmp_path / "st" / "cases").is_dir(), limit=60)
    assert rc == 130 and "interrupted" in one_line(err), err


@pytest.mark.parametrize(
    ("cli", "patched", "argv"),
    [
        ("pydriver.cli", "pydriver.study.commands.run_matrix", ["stability", "--out", "st"]),
        ("dem.cli", "dem.runner.run", ["simple-shear", "--quiet", "--out", "dem-out"]),
    ],
)
def test_ctrl_c_inside_a_string_exec_still_exits_130(tmp_path: Path, cli: str, patched: str, argv: list[str]) -> None:
    """The stability test above failed 1 in 8: a Ctrl-C that reaches Python inside exec() of a string (a
    dataclass made during a lazy import) is marked unhandled by CPython, and `python -m` then died by SIGINT
    (-2) after printing the line. Here the interrupt is raised there on purpose, so no timing decides it."""
    module, name = patched.rsplit(".", 1)
    (tmp_path / "interrupted_in_exec.py").write_text(
        "import importlib, sys\n"
        f"cli = importlib.import_module({cli!r})\n"
        "def interrupted(*args, **kwargs):\n"
        "    exec('raise KeyboardInterrupt')\n"
        f"setattr(importlib.import_module({module!r}), {name!r}, interrupted)\n"
        f"sys.exit(cli.main({argv!r}))\n"
    )
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO), str(tmp_path)])}
    done = subprocess.run(
        [sys.executable, "-m", "interrupted_in_exec"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 130 and "interrupted" in one_line(done.stderr), (done.returncode, done.stderr)


@needs_solver
def test_ctrl_c_during_run_is_one_line_exit_130(tmp_path: Path) -> None:
    case = tmp_path / "case"
    proc = subprocess.Popen(
        [sys.executable, "-m", "pydriver", "run", "plane-shear", "--model", "kt", "--case", str(case)],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        preexec_fn=_sigint_default,
    )
    rc, _, err = _interrupt_when(proc, lambda: (case / "log.granularFoam").is_file())
    assert rc == 130 and "interrupted" in one_line(err), err


# ------------------------------------------------------------------ results and scale
def _strict_json(text: str) -> Any:
    def refuse(name: str) -> None:
        raise ValueError(f"not JSON: {name}")

    return json.loads(text, parse_constant=refuse)


def test_result_files_are_strict_json(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """DEM results held bare NaN (steady_since, tc_ratio, t_dem_measured): JSON.parse fails on that."""
    import numpy as np

    monkeypatch.setattr(
        TheoryBackend,
        "run",
        lambda self, *a: {"tc_ratio": float("nan"), "t": np.float64("inf"), "series": [1.0, float("nan")], "ok": 1.5},
    )
    (case,) = sweep_from_dict(
        {"scene": "simple-shear", "model": "kt", "backend": "theory", "parameters": {"e": 0.9, "phi": 0.3}}
    ).cases()
    record = run_case(case, tmp_path / case.case_id)
    stored = _strict_json((tmp_path / case.case_id / "result.json").read_text())
    assert stored["outputs"] == {"tc_ratio": None, "t": None, "series": [1.0, None], "ok": 1.5}
    assert record["outputs"] == stored["outputs"]  # what the sweep saw is what a resumed one reads


def test_table_grows_by_appending_not_by_rereading_every_case(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The table was rebuilt from every result file after each case: n^2/2 reads. Now each result file is read
    once at the start and once for the final table, and the table is current after every case."""
    n = 40
    sweep = sweep_from_dict(
        {
            "scene": "simple-shear",
            "model": "kt",
            "backend": "theory",
            "parameters": {"e": 0.9, "phi": [0.05 + 0.01 * i for i in range(n)]},
        }
    )
    reads = [0]
    real = sweeps.read_result

    def counted(case_dir: Path) -> Any:
        reads[0] += 1
        return real(case_dir)

    rows_seen: list[int] = []

    def table_rows(_record: dict) -> None:
        with open(tmp_path / "results.csv") as handle:
            rows_seen.append(len(list(csv.DictReader(handle))))

    monkeypatch.setattr(sweeps, "read_result", counted)
    summary = run_sweep(sweep, tmp_path, progress=False, on_case=table_rows)
    assert summary.cases_done == n and reads[0] <= 2 * n
    assert rows_seen == list(range(1, n + 1))
    with open(summary.table) as handle:
        final = list(csv.DictReader(handle))
    assert [r["case_id"] for r in final] == [c.case_id for c in sweep.cases()]  # in the grid's order at the end


def test_huge_grid_refused_before_cases_are_made(monkeypatch: pytest.MonkeyPatch) -> None:
    values = [0.1 + 1e-6 * i for i in range(1000)]
    spec = {
        "scene": "simple-shear",
        "model": "kt",
        "backend": "theory",
        "parameters": {"phi": values, "e": [0.5 + 1e-4 * i for i in range(1000)]},
    }
    made = []
    monkeypatch.setattr(sweeps.Sweep, "cases", lambda self: made.append(1) or [])
    with pytest.raises(sweeps.ParameterError, match=f"at most {sweeps.MAX_CASES} cases"):
        sweep_from_dict(spec)
    assert not made
    monkeypatch.undo()
    monkeypatch.setattr(sweeps, "WARN_CASES", 3)
    with pytest.warns(UserWarning, match="4 cases"):
        sweep_from_dict(
            {
                "scene": "simple-shear",
                "model": "kt",
                "backend": "theory",
                "parameters": {"phi": [0.1, 0.2], "e": [0.8, 0.9]},
            }
        )


# ------------------------------------------------------------------ lost work, locks and exit codes
def test_dem_rerun_into_its_out_continues_from_the_checkpoint(tmp_path: Path) -> None:
    """Was: a rerun after SIGKILL started from zero and overwrote the checkpoint."""
    from dem.runner import run
    from dem.scenes import SimpleShear

    sets = ["particles=64", "phi=0.3", "kstar=1e3", "strain=2", "samples=20", "threads=1"]
    out = tmp_path / "run"
    run(SimpleShear(particles=64, phi=0.3, kstar=1e3, strain=2.0, samples=20, threads=1), out=out, stop_after_chunks=7)
    again = pydriver("dem", "simple-shear", "--set", *sets, "--out", str(out), "--json")
    assert again.returncode == 0, again.stderr
    assert json.loads(again.stdout.strip().splitlines()[-1])["resumed_from_chunk"] == 7
    assert "continuing from" in again.stderr
    before = (out / "checkpoint.npz").read_bytes()
    other = pydriver("dem", "simple-shear", "--set", *sets[:-2], "samples=30", "--out", str(out), "--quiet")
    line = one_line(other.stderr)
    assert other.returncode == 2 and "--out" in line and "checkpoint" in line
    assert (out / "checkpoint.npz").read_bytes() == before  # not overwritten


def test_second_sweep_into_a_held_folder_is_refused_in_one_line(tmp_path: Path) -> None:
    sweep_file = tmp_path / "s.toml"
    _theory_grid(sweep_file, 3)
    out = tmp_path / "out"
    out.mkdir()
    with open(out / sweeps.LOCK_FILE, "w") as held:  # as a running sweep holds it
        fcntl.flock(held, fcntl.LOCK_EX)
        held.write("4242\n")
        held.flush()
        busy = pydriver("sweep", str(sweep_file), "--out", str(out))
        line = one_line(busy.stderr)
        assert busy.returncode == 2 and "in use by another sweep" in line and "4242" in line
        assert not (out / "cases").exists() or not any((out / "cases").iterdir())
    free = pydriver("sweep", str(sweep_file), "--out", str(out))
    assert free.returncode == 0, free.stderr


def test_two_sweeps_at_once_one_runs_one_is_refused(tmp_path: Path) -> None:
    sweep_file = tmp_path / "s.toml"
    _theory_grid(sweep_file, 40)
    out = tmp_path / "out"
    slow = (
        "import sys, time\nfrom pydriver import cli\nfrom pydriver.study.backends import TheoryBackend\n"
        "real = TheoryBackend.run\n"
        "TheoryBackend.run = lambda self, *a: (time.sleep(0.25), real(self, *a))[1]  # 10 s in all\n"
        "sys.exit(cli.main(sys.argv[1:]))\n"
    )
    first = subprocess.Popen(
        [sys.executable, "-c", slow, "sweep", str(sweep_file), "--out", str(out)],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    start = time.monotonic()
    while not list((out / "cases").glob("*/result.json")):
        assert first.poll() is None and time.monotonic() - start < 120, first.communicate()
        time.sleep(0.05)
    second = pydriver("sweep", str(sweep_file), "--out", str(out))
    first.communicate(timeout=300)
    assert first.returncode == 0
    assert second.returncode == 2 and "in use by another sweep" in one_line(second.stderr)


def test_sweep_with_a_failed_case_exits_1(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from pydriver import cli

    real = TheoryBackend._run
    monkeypatch.setattr(
        TheoryBackend,
        "_run",
        lambda self, scene, model, params, case_dir: (
            real(self, scene, model, params, case_dir)
            if params["phi"] != 0.2
            else (_ for _ in ()).throw(RuntimeError("no answer at phi = 0.2"))
        ),
    )
    sweep_file = tmp_path / "s.toml"
    sweep_file.write_text(
        'scene = "simple-shear"\nmodel = "kt"\nbackend = "theory"\n[parameters]\ne = 0.9\nphi = [0.1, 0.2]\n'
    )
    assert cli.main(["sweep", str(sweep_file), "--out", str(tmp_path / "out")]) == arguments.EXIT_FAILED
    assert "1 failed" in capsys.readouterr().out
    # rerun: the failed case is kept (not retried) and still fails the sweep, in --json too
    assert cli.main(["sweep", str(sweep_file), "--out", str(tmp_path / "out"), "--json"]) == arguments.EXIT_FAILED


@needs_solver
@pytest.mark.openfoam
def test_run_without_steady_state_exits_3_as_theory_does(tmp_path: Path) -> None:
    run = pydriver("run", "simple-shear", "--model", "kt", "--set", "e=1", "--case", str(tmp_path / "c"))
    theory = pydriver("theory", "simple-shear", "--phi", "0.3", "--e", "1")
    assert theory.returncode == arguments.EXIT_NO_STEADY_STATE
    assert run.returncode == arguments.EXIT_NO_STEADY_STATE, run.stderr[-2000:]


def test_readme_exit_code_table_matches_the_code() -> None:
    text = (REPO / "README.md").read_text()
    table = dict(re.findall(r"^\| `(\d+)` \| (.+?) \|$", text, flags=re.M))
    codes = {getattr(arguments, name): name for name in dir(arguments) if name.startswith("EXIT_")}
    assert set(map(int, table)) == {0, *codes}, table


# ------------------------------------------------------------------ messages that name nothing
def _limited(args: list[str], limit: int) -> subprocess.CompletedProcess:
    import resource

    def apply() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    return subprocess.run(
        [sys.executable, "-m", "pydriver", *args],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=300,
        preexec_fn=apply,
    )


def test_dem_past_a_file_size_limit_names_the_file(tmp_path: Path) -> None:
    """Was: `cannot write : File too large`."""
    out = tmp_path / "d"
    run = _limited(
        [
            "dem",
            "simple-shear",
            "--set",
            "particles=64",
            "phi=0.3",
            "kstar=1e3",
            "strain=1",
            "samples=20",
            "threads=1",
            "--quiet",
            "--out",
            str(out),
        ],
        2048,
    )
    line = one_line(run.stderr)
    assert run.returncode == 1 and f"cannot write {out}" in line and "File too large" in line, line
    assert not list(out.glob(".*.tmp"))


def test_lammps_past_a_file_size_limit_leaves_no_truncated_start_data(tmp_path: Path) -> None:
    from dem.lammps import lammps_binary

    if lammps_binary() is None:
        pytest.skip("LAMMPS not installed")
    out = tmp_path / "l"
    run = _limited(
        [
            "dem",
            "simple-shear",
            "--engine",
            "lammps",
            "--set",
            "particles=200",
            "strain=1",
            "--quiet",
            "--out",
            str(out),
        ],
        8192,
    )
    line = one_line(run.stderr)
    assert run.returncode == 1 and "start.data" in line and "File too large" in line, line
    assert not list(out.rglob("start.data")) and not list(out.rglob("*.tmp"))


@needs_solver
@pytest.mark.openfoam
def test_run_past_a_file_size_limit_names_the_case(tmp_path: Path) -> None:
    case = tmp_path / "c"
    run = _limited(["run", "simple-shear", "--model", "kt", "--case", str(case)], 1024)  # a dictionary is larger
    line = one_line(run.stderr)
    assert run.returncode == 1 and str(case) in line, line


def test_theory_prints_the_value_as_given() -> None:
    rc, _, err = call(["theory", "simple-shear", "--phi", "0.5", "--e", "1.0000001"])
    assert rc == 2 and "e = 1.0000001 is out of range" in one_line(err)


@pytest.mark.parametrize(
    "key, text",
    [
        ("shear_phi", ""),
        ("dem_shear_particles", "-5"),
        ("stability", "bogus"),
        ("plane_walls", "hexagonal"),
        ("dem_shear_e", "0.9,nan"),
    ],
)
def test_reproduce_bad_sizes_refused_before_it_starts(tmp_path: Path, key: str, text: str) -> None:
    rc, _, err = call(["reproduce", "--out", str(tmp_path / "r"), "--set", f"{key}={text}"], reproduce=True)
    assert rc == 2 and key in one_line(err), err
    assert "min() arg" not in err


def test_sweep_file_faults_name_the_file_or_key(tmp_path: Path) -> None:
    binary = tmp_path / "b.toml"
    binary.write_bytes(b"scene = \xff\xfe\x00\x01")
    assert_refused(["sweep", str(binary), "--out", str(tmp_path / "o1")], str(binary))
    folder = tmp_path / "sw"
    folder.mkdir()
    assert_refused(["sweep", str(folder), "--out", str(tmp_path / "o2")], str(folder))
    nul = tmp_path / "n.toml"
    nul.write_text(
        'scene = "simple-shear"\nmodel = "kt"\nbackend = "theory"\n[parameters]\ne = 0.9\nphi = 0.3\n'
        'psd = "table"\npsd_table = "a\\u0000b.csv"\n'
    )
    assert_refused(["sweep", str(nul), "--out", str(tmp_path / "o3")], "psd_table")


def test_run_subnormal_T0_refused(tmp_path: Path) -> None:
    assert_refused(["run", "simple-shear", "--set", "T0=1e-320"], "T0")


def test_stability_json_is_alone_on_stdout_and_quick_full_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from pydriver import cli
    from pydriver.study import stability

    real = stability.corners
    monkeypatch.setattr(stability, "corners", lambda level: real("smoke")[:2])
    monkeypatch.setattr(
        stability,
        "run_case_here",
        lambda case, folder: {
            "status": "done",
            "outputs": {"T_star": 1.0, "steady": True},
            "wall_s": 0.0,
            "warnings": [],
        },
    )
    import contextlib
    import io

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = cli.main(["stability", "--json", "--out", str(tmp_path / "st")])
    assert rc == 0 and json.loads(out.getvalue())["cases"] == 2 and len(out.getvalue().splitlines()) == 1
    assert err.getvalue().count("[stability]") == 2  # the progress, on stderr
    rc, _, err_text = call(["stability", "--quick", "--full"])
    assert rc == 2 and "--full" in one_line(err_text)


def test_failed_case_reason_names_the_final_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A failed template-case row pointed at .partial/case/log.granularFoam, gone after the rename."""

    def fails(self: TheoryBackend, scene: str, model: str, params: dict, case_dir: Path) -> dict:
        (case_dir / "case").mkdir()
        (case_dir / "case" / "log.granularFoam").write_text("FOAM FATAL ERROR\n")
        raise RuntimeError(f"granularFoam failed (log: {case_dir / 'case' / 'log.granularFoam'})")

    monkeypatch.setattr(TheoryBackend, "run", fails)
    (case,) = sweep_from_dict(
        {"scene": "simple-shear", "model": "kt", "backend": "theory", "parameters": {"e": 0.9, "phi": 0.3}}
    ).cases()
    record = run_case(case, tmp_path / case.case_id)
    log = Path(re.search(r"log: (\S+)\)", record["reason"]).group(1))
    assert ".partial" not in record["reason"] and log.is_file()


def test_sweep_case_folder_names_are_portable() -> None:
    """`case_constant-turbulenceProperties.particles:RAS-...`: a ':' is no portable file name character."""
    case = Case(
        "/x/tmpl",
        "case",
        "case",
        {"constant/turbulenceProperties.particles:RAS/kineticTheoryCoeffs/e": 0.9, "system/controlDict:endTime": 2},
    )
    assert re.fullmatch(r"[A-Za-z0-9._+-]+", case.case_id), case.case_id
    assert case.case_id != Case("/x/tmpl", "case", "case", {"system/controlDict:endTime": 2}).case_id


def test_dem_threads_above_the_cores_are_said(tmp_path: Path) -> None:
    run = pydriver(
        "dem",
        "simple-shear",
        "--set",
        "particles=64",
        "phi=0.3",
        "kstar=1e3",
        "strain=0.2",
        "samples=10",
        "threads=1024",
        "--quiet",
        "--out",
        str(tmp_path / "t"),
    )
    assert run.returncode == 0, run.stderr
    assert "threads=1024 is more than numba's" in run.stderr and "running" in run.stderr


# ------------------------------------------------------------------ one validation of e, every entry point
BAD_E = "e = 1.5 is out of range: allowed (0, 1]"


@pytest.mark.parametrize(
    "argv",
    [
        ["run", "simple-shear", "--set", "e=1.5"],
        ["run", "plane-shear", "--model", "mkt", "--set", "e=1.5"],
        ["dem", "simple-shear", "--set", "e=1.5"],
        ["dem", "cooling", "--set", "e=1.5"],
        ["compare", "simple-shear", "--set", "e=1.5"],
        ["compare", "plane-shear", "--engines", "theory,dem", "--set", "e=1.5"],
        ["scene", "show", "cooling", "--set", "e=1.5"],
    ],
    ids=lambda a: "-".join(a[:2]),
)
def test_a_bad_e_is_the_scenes_one_line_on_every_command(argv: list[str]) -> None:
    """The scene's construction is the one validation of e: each command says the same line, exit 2."""
    run = pydriver(*argv, timeout=120)
    assert run.returncode == 2 and BAD_E in one_line(run.stderr), run.stderr


@pytest.mark.parametrize("backend, model", [("dem", "dem"), ("openfoam", "mkt"), ("theory", "kt")])
def test_a_bad_e_in_a_sweep_file_is_one_line_before_anything_runs(tmp_path: Path, backend: str, model: str) -> None:
    path = tmp_path / "s.toml"
    path.write_text(f'scene = "simple-shear"\nmodel = "{model}"\nbackend = "{backend}"\n[parameters]\ne = [0.9, 1.5]\n')
    run = pydriver("sweep", str(path), "--out", str(tmp_path / "out"), timeout=120)
    line = one_line(run.stderr)
    assert run.returncode == 2 and "e = 1.5 is out of range: allowed (0, 1]" in line, run.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    ("argv", "named"),
    [
        (["report", "kmap", "--data", "{tmp}/none.csv", "--to", "{tmp}/page.md"], "--data"),
        (["report", "collect", "{tmp}/nowhere", "--to", "{tmp}/page.csv"], "nowhere"),
        (["report", "results", "--data", "{tmp}/none", "--to", "{tmp}/page.md"], "--data"),
        (["report", "calibrated", "--data", "{tmp}/none.csv", "--to", "{tmp}/page.md"], "--data"),
    ],
    ids=["kmap", "collect", "results", "calibrated"],
)
def test_report_from_a_missing_input_is_refused_naming_it(tmp_path: Path, argv: list[str], named: str) -> None:
    """A missing store or sweep folder is bad input (exit 2, naming it): it was 'cannot write <input>', exit 1,
    from the handler of unwritable outputs. Nothing is written."""
    assert_refused([a.format(tmp=tmp_path) for a in argv], named)
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize(
    ("text", "named"),
    [("", "scene is missing"), ('scene = "simple-shear"\n[parameters]\ne = 0.9\n', "model is missing")],
    ids=["empty-file", "no-model"],
)
def test_a_sweep_file_without_scene_or_model_says_which_is_missing(tmp_path: Path, text: str, named: str) -> None:
    """An empty sweep file said `scene = None is out of range`, a file without a model `model = () is out of
    range`: the key is missing, and the line says so and what it may be."""
    (tmp_path / "s.toml").write_text(text)
    assert_refused(["sweep", str(tmp_path / "s.toml"), "--out", str(tmp_path / "out")], named)
    assert not (tmp_path / "out").exists()


def test_workers_beyond_twice_the_cores_are_refused_and_a_pool_never_outnumbers_its_cases(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """--workers 100000 forked 100000 processes for a sweep of two cases (a forked pool starts all its workers
    at once): now more than twice the cores is refused by name, and a pool has at most one worker per case."""
    import os

    most = max(2, 2 * (os.cpu_count() or 1))
    sweep_file = tmp_path / "s.toml"
    _theory_grid(sweep_file, 3)
    assert_refused(["sweep", str(sweep_file), "--out", str(tmp_path / "a"), "--workers", str(most + 1)], "workers")
    sizes: list[int] = []
    real_pool = sweeps._pool

    def counted(workers: int, cases: list[Case]) -> Any:
        sizes.append(workers)
        return real_pool(workers, cases)

    monkeypatch.setattr(sweeps, "_pool", counted)
    summary = run_sweep(sweeps.load_sweep(sweep_file), tmp_path / "b", workers=most, progress=False)
    assert summary.cases_done == 3 and sizes == [min(most, 3)]


def test_force_replaces_an_openfoam_case_and_never_deletes_anything_else(tmp_path: Path) -> None:
    """`run --case X --force` deleted X whatever it was: a file (unlinked) or any folder (`--case ~ --force`
    took the home folder). It now replaces only a folder with system/controlDict; a file or another folder is
    refused by name and left as it was. The replaced case is checked by the solver's own run where built."""
    paper = tmp_path / "thesis.tex"
    paper.write_text("keep me")
    home = tmp_path / "home"
    (home / "notes").mkdir(parents=True)
    (home / "notes" / "a.txt").write_text("keep me too")

    def refused(*args: str) -> str:
        done = pydriver("run", "simple-shear", "--model", "kt", *args)
        assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1, done.stderr
        return done.stderr

    for target in (paper, home):
        assert "case" in refused("--case", str(target), "--force")
    assert paper.read_text() == "keep me" and (home / "notes" / "a.txt").read_text() == "keep me too"
    case = tmp_path / "case"
    (case / "system").mkdir(parents=True)
    (case / "system" / "controlDict").write_text("FoamFile {}\n")
    (case / "stale.txt").write_text("from an earlier run")
    assert "--force" in refused("--case", str(case))  # a case, but without --force
    from pydriver.foam.command import _clear_for_writing

    _clear_for_writing(case, force=True)
    assert not case.exists()
    cut_short = tmp_path / "cut-short"  # write_case's first file only: an interrupted write is a case too
    (cut_short / "constant").mkdir(parents=True)
    (cut_short / "constant" / "granularProperties").write_text("FoamFile {}\n")
    _clear_for_writing(cut_short, force=True)
    assert not cut_short.exists()
