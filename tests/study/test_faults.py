"""Faults: a DEM case killed mid-way resumes from its checkpoint and ends bit-identical to an uninterrupted
run; a full or read-only disk stops the sweep with one clear line and never leaves a half-written case
counted as complete (issue 6, "Faults")."""

from __future__ import annotations

import csv
import errno
import json
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path
from typing import Any

import pytest

from dem.runner import run as dem_run
from dem.scenes import SimpleShear
from pydriver import cli
from pydriver.study import backends, sweeps
from pydriver.study.backends import TheoryBackend
from pydriver.study.sweeps import StorageFault, load_sweep, read_result, run_sweep, sweep_from_dict

REPO = Path(__file__).resolve().parents[2]
PHYSICS = (
    "T_star",
    "T_star_err",
    "p_star",
    "p_star_err",
    "tau_star",
    "tau_star_err",
    "tc_ratio",
    "t_dem",
    "t_dem_measured",
    "elastic_fraction",
    "collision_frequency",
    "steady",
    "particle_steps",
)
# about 3 s of DEM on an idle core (1.6e5 steps of 200 particles): long enough to be killed mid-way
DEM_SWEEP = textwrap.dedent("""
    scene = "simple-shear"
    model = "dem"
    [parameters]
    phi = 0.4
    particles = 200
    kstar = 1e4
    strain = 50
    samples = 200
""")
THEORY_SWEEP = textwrap.dedent("""
    scene = "simple-shear"
    model = ["kt", "mkt"]
    backend = "theory"
    [parameters]
    e = [0.8, 0.9]
    phi = [0.1, 0.3, 0.5]
    kstar = [1e5]
""")
COMPILE_ALLOWANCE_S = 300.0  # numba's first compile (no cache yet) on a busy 2-core machine


def _table(path: Path) -> list[dict[str, str]]:
    with open(path) as handle:
        return list(csv.DictReader(handle))


def _results(out: Path) -> dict[str, str]:
    return {
        p.name: (p / "result.json").read_text()
        for p in (out / "cases").iterdir()
        if not p.name.endswith(".partial") and (p / "result.json").exists()
    }


# ------------------------------------------------------------------ a DEM case killed mid-way
def test_killed_dem_case_resumes_bit_identically(tmp_path: Path) -> None:
    sweep_file = tmp_path / "dem.toml"
    sweep_file.write_text(DEM_SWEEP)
    (case,) = load_sweep(sweep_file).cases()
    killed = tmp_path / "killed"
    partial = killed / "cases" / f"{case.case_id}.partial"
    code = textwrap.dedent("""
        import sys
        from pydriver.study.backends import BACKENDS
        from pydriver.study.sweeps import load_sweep, run_sweep
        BACKENDS["dem"].checkpoint_wall_s = 0.2  # checkpoint often, so that the kill finds one
        run_sweep(load_sweep(sys.argv[1]), sys.argv[2], progress=False)
    """)
    child = subprocess.Popen(
        [sys.executable, "-c", code, str(sweep_file), str(killed)],
        cwd=REPO,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )
    try:
        deadline = time.monotonic() + COMPILE_ALLOWANCE_S
        while not (partial / "checkpoint.npz").exists() and child.poll() is None and time.monotonic() < deadline:
            time.sleep(0.01)
    finally:
        os.killpg(child.pid, signal.SIGKILL)
        _, err = child.communicate(timeout=60)
    assert (partial / "checkpoint.npz").exists(), f"no checkpoint appeared: {err.decode()[-2000:]}"
    assert not (killed / "cases" / case.case_id).exists(), "the case finished before the kill: lengthen the scene"
    from dem.output import load_checkpoint

    _, meta = load_checkpoint(partial / "checkpoint.npz")
    assert 0 < meta["chunk"] < 200

    resumed = run_sweep(load_sweep(sweep_file), killed, progress=False)
    reference = run_sweep(load_sweep(sweep_file), tmp_path / "uninterrupted", progress=False)
    assert resumed.cases_done == reference.cases_done == 1 and resumed.warnings == []
    a = read_result(killed / "cases" / case.case_id)
    b = read_result(tmp_path / "uninterrupted" / "cases" / case.case_id)
    assert a is not None and b is not None and a["status"] == b["status"] == "done"
    assert (a["outputs"]["resumed_from_chunk"], a["outputs"]["chunks"]) == (meta["chunk"], 200)
    assert b["outputs"]["resumed_from_chunk"] == 0
    assert {k: a["outputs"][k] for k in PHYSICS} == {k: b["outputs"][k] for k in PHYSICS}
    series = "timeseries.csv"
    assert (killed / "cases" / case.case_id / series).read_bytes() == (
        tmp_path / "uninterrupted" / "cases" / case.case_id / series
    ).read_bytes()


@pytest.mark.parametrize("spoil", ["garbage", "other parameters"])
def test_unusable_dem_checkpoint_starts_afresh_with_a_warning(tmp_path: Path, spoil: str) -> None:
    params = {"phi": 0.4, "particles": 100, "kstar": 1e4, "strain": 0.3, "samples": 10}
    sweep = sweep_from_dict({"scene": "simple-shear", "model": "dem", "parameters": params})
    (case,) = sweep.cases()
    partial = tmp_path / "a" / "cases" / f"{case.case_id}.partial"
    if spoil == "garbage":
        partial.mkdir(parents=True)
        (partial / "checkpoint.npz").write_bytes(b"PK\x03\x04 torn")
    else:
        dem_run(SimpleShear(**params, seed=7), out=partial, stop_after_chunks=3)
    summary = run_sweep(sweep, tmp_path / "a", progress=False)
    fresh = run_sweep(sweep, tmp_path / "b", progress=False)
    assert summary.cases_done == 1 and summary.cases_failed == 0
    a = read_result(tmp_path / "a" / "cases" / case.case_id)
    b = read_result(tmp_path / "b" / "cases" / case.case_id)
    assert a is not None and b is not None
    assert a["outputs"]["resumed_from_chunk"] == 0
    assert any("checkpoint was not used" in w for w in a["warnings"]) and fresh.warnings == []
    assert {k: a["outputs"][k] for k in PHYSICS} == {k: b["outputs"][k] for k in PHYSICS}


# ------------------------------------------------------------------ a full disk, injected
class _Fault:
    """Raises its error on the n-th call of the wrapped function, once; passes every other call through."""

    def __init__(self, real: Any, n: int, error: Exception, only: str | None = None) -> None:
        self.real, self.n, self.error, self.only, self.calls = real, n, error, only, 0

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        if self.only is None or (args and isinstance(args[0], Path) and args[0].name == self.only):
            self.calls += 1
            if self.calls == self.n:
                raise self.error
        return self.real(*args, **kwargs)


def _enospc() -> OSError:
    return OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


@pytest.mark.parametrize("where", ["backend", "result file"])
def test_full_disk_stops_the_sweep_and_rerun_completes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, where: str
) -> None:
    (tmp_path / "s.toml").write_text(THEORY_SWEEP)
    sweep = load_sweep(tmp_path / "s.toml")
    out = tmp_path / "out"
    if where == "backend":
        fault = _Fault(TheoryBackend.run, 4, _enospc())
        monkeypatch.setattr(TheoryBackend, "run", lambda self, *a: fault(self, *a))
    else:
        monkeypatch.setattr(
            sweeps, "_write_json_atomic", _Fault(sweeps._write_json_atomic, 4, _enospc(), only="result.json")
        )
    with pytest.raises(StorageFault) as info:
        run_sweep(sweep, out, progress=False)
    message = str(info.value.strerror)
    interrupted = sweep.cases()[3]
    assert info.value.errno == errno.ENOSPC and "\n" not in str(info.value)
    assert info.value.filename == str(out / "cases" / f"{interrupted.case_id}.partial")
    assert "no space left on device" in message and "rerunning the same command resumes" in message
    kept = _results(out)
    assert sorted(kept) == sorted(c.case_id for c in sweep.cases()[:3])  # nothing recorded for the 4th
    assert (out / "cases" / f"{interrupted.case_id}.partial").is_dir()
    assert not list(out.rglob("*.tmp"))  # no half-written temporary left behind
    assert len(_table(out / "results.csv")) == 3
    monkeypatch.undo()  # room on the disk again
    again = run_sweep(sweep, out, progress=False)
    assert (again.cases_skipped, again.cases_done, again.cases_failed) == (3, 9, 0)
    assert {k: v for k, v in _results(out).items() if k in kept} == kept  # untouched
    assert len(_table(out / "results.csv")) == 12 and not list((out / "cases").glob("*.partial"))


def test_full_disk_is_one_line_from_the_command(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "s.toml").write_text(THEORY_SWEEP)
    fault = _Fault(TheoryBackend.run, 2, _enospc())
    monkeypatch.setattr(TheoryBackend, "run", lambda self, *a: fault(self, *a))
    rc = cli.main(["sweep", str(tmp_path / "s.toml"), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert rc == 1 and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert err.startswith(f"pydriver: error: cannot write {tmp_path / 'out' / 'cases'}")
    assert "no space left on device (ENOSPC)" in err


def test_solver_failure_with_no_room_left_counts_as_a_full_disk(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """OpenFOAM reports a failed write as its own FATAL IO ERROR (a FoamRunError, no errno): judged by the space."""

    def solver_cannot_write(self: TheoryBackend, *args: Any) -> dict[str, Any]:
        raise RuntimeError('granularFoam failed: error in IOstream "50000/uniform/time" (log: log.granularFoam)')

    monkeypatch.setattr(TheoryBackend, "run", solver_cannot_write)
    sweep = sweep_from_dict(
        {"scene": "simple-shear", "model": "kt", "backend": "theory", "parameters": {"e": 0.9, "phi": 0.3}}
    )
    monkeypatch.setattr(sweeps, "_free_bytes", lambda path: 0)
    with pytest.raises(StorageFault, match="no space left on device"):
        run_sweep(sweep, tmp_path / "full", progress=False)
    assert _results(tmp_path / "full") == {}
    monkeypatch.setattr(sweeps, "_free_bytes", lambda path: 10**12)  # room: the solver's own failure
    summary = run_sweep(sweep, tmp_path / "roomy", progress=False)
    assert summary.cases_failed == 1 and "IOstream" in summary.failures[0]["reason"]


def test_full_disk_with_parallel_workers(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Workers (forked: they see the patched backend) stop taking cases; what finished is kept and complete."""
    real = TheoryBackend.run

    def full_for_phi_03(self: TheoryBackend, scene: str, model: str, params: dict[str, Any], case_dir: Path):
        if params["phi"] == 0.3 and params["e"] == 0.8:
            raise _enospc()
        return real(self, scene, model, params, case_dir)

    monkeypatch.setattr(TheoryBackend, "run", full_for_phi_03)
    (tmp_path / "s.toml").write_text(THEORY_SWEEP)
    sweep = load_sweep(tmp_path / "s.toml")
    with pytest.raises(StorageFault):
        run_sweep(sweep, tmp_path / "out", workers=2, progress=False)
    for text in _results(tmp_path / "out").values():
        assert json.loads(text)["status"] == "done"
    monkeypatch.undo()
    again = run_sweep(sweep, tmp_path / "out", workers=2, progress=False)
    assert again.cases_skipped + again.cases_done == 12 and again.cases_failed == 0


# ------------------------------------------------------------------ a real write failure without root: RLIMIT_FSIZE
# A file-size limit set in the child makes the kernel refuse a write past it: SIGXFSZ, which Python ignores,
# so the write fails with EFBIG (errno 27, "File too large"). No privilege, no mount: runs in any container.
def _file_size_limit(limit: int):
    import resource

    def apply() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    return apply


def _limited_sweep(args: list[str], limit: int, code: str | None = None) -> subprocess.CompletedProcess:
    command = [sys.executable, "-c", code, *args] if code else [sys.executable, "-m", "pydriver", *args]
    return subprocess.run(
        command, capture_output=True, text=True, cwd=REPO, timeout=600, preexec_fn=_file_size_limit(limit)
    )


def test_file_size_limit_stops_the_sweep_then_rerun_completes(tmp_path: Path) -> None:
    """The table outgrows a 4 KiB limit after a few cases: one line (EFBIG), what is kept is complete, no
    temporary; without the limit the same command finishes the rest and leaves the kept cases untouched."""
    sweep_file = tmp_path / "s.toml"
    sweep_file.write_text(THEORY_SWEEP)
    out = tmp_path / "out"
    limited = _limited_sweep(["sweep", str(sweep_file), "--out", str(out)], 4096)
    assert limited.returncode == 1, limited.stdout + limited.stderr
    lines = limited.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in limited.stderr, limited.stderr
    assert lines[0].startswith(f"pydriver: error: cannot write {out}")
    assert "file too large (EFBIG)" in lines[0] and "rerunning the same command resumes" in lines[0]
    kept = _results(out)
    assert 0 < len(kept) < 12, sorted(kept)  # it stopped part-way (lower the limit if the table got smaller)
    for text in kept.values():
        assert json.loads(text)["status"] == "done"
    if (out / "results.csv").exists():
        assert {r["case_id"] for r in _table(out / "results.csv")} <= set(kept)
    assert not list(out.rglob("*.tmp*"))
    again = _sweep_command(sweep_file, out)
    assert again.returncode == 0, again.stderr
    assert "12 cases" in again.stdout and "0 failed" in again.stdout
    assert {k: v for k, v in _results(out).items() if k in kept} == kept
    assert len(_table(out / "results.csv")) == 12


def test_dem_checkpoint_past_a_file_size_limit_keeps_the_last_whole_one(tmp_path: Path) -> None:
    """The checkpoint grows with the series it carries; a limit between its first and last size fails a
    later write: the previous checkpoint stays whole, no temporary, and the rerun resumes from it and ends
    as the uninterrupted run did."""
    from dem.output import load_checkpoint

    params = {"phi": 0.4, "particles": 200, "kstar": 1e4, "strain": 2.0, "samples": 50}
    sweep_file = tmp_path / "dem.toml"
    sweep_file.write_text(
        'scene = "simple-shear"\nmodel = "dem"\n[parameters]\n' + "".join(f"{k} = {v}\n" for k, v in params.items())
    )
    (case,) = load_sweep(sweep_file).cases()
    run_sweep(load_sweep(sweep_file), tmp_path / "ref", progress=False)
    reference = read_result(tmp_path / "ref" / "cases" / case.case_id)
    last = (tmp_path / "ref" / "cases" / case.case_id / "checkpoint.npz").stat().st_size
    dem_run(SimpleShear(**params), out=tmp_path / "one", stop_after_chunks=1)
    first = (tmp_path / "one" / "checkpoint.npz").stat().st_size
    assert last > first + 1024, (first, last)  # else the limit cannot fall between them
    code = textwrap.dedent("""
        import sys
        from pydriver import cli
        from pydriver.study.backends import BACKENDS
        BACKENDS["dem"].checkpoint_wall_s = 0.0  # a checkpoint after every chunk
        sys.exit(cli.main(["sweep", *sys.argv[1:]]))
    """)
    out = tmp_path / "out"
    limited = _limited_sweep([str(sweep_file), "--out", str(out)], (first + last) // 2, code)
    assert limited.returncode == 1, limited.stdout + limited.stderr[-2000:]
    assert len(limited.stderr.strip().splitlines()) == 1 and "Traceback" not in limited.stderr, limited.stderr
    assert "(EFBIG)" in limited.stderr
    partial = out / "cases" / f"{case.case_id}.partial"
    _, meta = load_checkpoint(partial / "checkpoint.npz")  # whole and readable
    assert 0 < meta["chunk"] < 50 and not list(partial.glob("*.tmp*")) and _results(out) == {}
    again = _sweep_command(sweep_file, out)
    assert again.returncode == 0, again.stderr
    resumed = read_result(out / "cases" / case.case_id)
    assert resumed is not None and reference is not None
    assert resumed["outputs"]["resumed_from_chunk"] == meta["chunk"]
    assert {k: resumed["outputs"][k] for k in PHYSICS} == {k: reference["outputs"][k] for k in PHYSICS}


# ------------------------------------------------------------------ a real full disk (tmpfs)
def _mount_tmpfs(where: Path, size: str) -> None:
    if os.geteuid() != 0:
        pytest.skip("mounting a small tmpfs needs root")
    where.mkdir()
    mount = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(where)], capture_output=True, text=True
    )
    if mount.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here ({mount.stderr.strip() or mount.returncode}): no real full disk")


def _umount(where: Path) -> None:
    if subprocess.run(["umount", str(where)], capture_output=True).returncode != 0:
        subprocess.run(["umount", "-l", str(where)], capture_output=True)


def _fill(disk: Path, leave: int) -> Path:
    filler = disk / "filler"
    with open(filler, "wb") as handle:
        handle.write(b"\0" * (shutil.disk_usage(disk).free - leave))
    return filler


def _sweep_command(sweep_file: Path, out: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "pydriver", "sweep", str(sweep_file), "--out", str(out)],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=300,
    )


def test_real_full_disk_then_room_again(tmp_path: Path) -> None:
    sweep_file = tmp_path / "s.toml"
    sweep_file.write_text(THEORY_SWEEP)
    disk = tmp_path / "disk"
    _mount_tmpfs(disk, "2m")
    try:
        out = disk / "out"
        filler = _fill(disk, leave=24 * 1024)  # room for a few 4 KiB pages: sweep.json, some results, the table
        full = _sweep_command(sweep_file, out)
        assert full.returncode == 1, full.stdout + full.stderr
        assert len(full.stderr.strip().splitlines()) == 1 and "Traceback" not in full.stderr, full.stderr
        assert full.stderr.startswith(f"pydriver: error: cannot write {out}")
        assert "no space left on device" in full.stderr and "rerunning the same command resumes" in full.stderr
        kept = _results(out)
        assert len(kept) < 12
        for text in kept.values():  # whatever counts as complete is complete
            assert json.loads(text)["status"] == "done"
        if (out / "results.csv").exists():
            assert {r["case_id"] for r in _table(out / "results.csv")} <= set(kept)
        assert not list(out.rglob("*.tmp"))

        filler.unlink()
        again = _sweep_command(sweep_file, out)
        assert again.returncode == 0, again.stderr
        assert "12 cases" in again.stdout and "0 failed" in again.stdout
        assert {k: v for k, v in _results(out).items() if k in kept} == kept
        rows = _table(out / "results.csv")
        assert len(rows) == 12 and {r["status"] for r in rows} == {"done"}

        subprocess.run(["mount", "-o", "remount,ro", str(disk)], check=True)
        more = tmp_path / "more.toml"
        more.write_text(THEORY_SWEEP.replace("e = [0.8, 0.9]", "e = [0.8, 0.9, 0.95]"))
        read_only = _sweep_command(more, out)
        assert read_only.returncode == 1 and len(read_only.stderr.strip().splitlines()) == 1
        assert "read-only file system" in read_only.stderr and "Traceback" not in read_only.stderr
    finally:
        _umount(disk)


def test_dem_case_on_a_full_disk_resumes_from_its_last_whole_checkpoint(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Room for one checkpoint, not for its replacement: the failed write leaves the old one whole, no temporary."""
    from dem.output import load_checkpoint

    sweep = sweep_from_dict(
        {
            "scene": "simple-shear",
            "model": "dem",
            "parameters": {"phi": 0.4, "particles": 200, "kstar": 1e4, "strain": 2.0, "samples": 50},
        }
    )
    (case,) = sweep.cases()
    disk = tmp_path / "disk"
    _mount_tmpfs(disk, "2m")  # skipped (without root) before the reference sweep is spent
    try:
        run_sweep(sweep, tmp_path / "ref", progress=False)
        reference = read_result(tmp_path / "ref" / "cases" / case.case_id)
        size = (tmp_path / "ref" / "cases" / case.case_id / "checkpoint.npz").stat().st_size
        monkeypatch.setattr(backends.DemBackend, "checkpoint_wall_s", 0.0)  # a checkpoint after every chunk
        out = disk / "out"
        filler = _fill(disk, leave=size + size // 2)
        with pytest.raises(StorageFault, match="no space left on device"):
            run_sweep(sweep, out, progress=False)
        partial = out / "cases" / f"{case.case_id}.partial"
        _, meta = load_checkpoint(partial / "checkpoint.npz")
        assert 0 < meta["chunk"] < 50 and not list(partial.glob("*.tmp*")) and _results(out) == {}
        filler.unlink()
        run_sweep(sweep, out, progress=False)
        resumed = read_result(out / "cases" / case.case_id)
        assert resumed is not None and reference is not None
        assert resumed["outputs"]["resumed_from_chunk"] == meta["chunk"]
        assert {k: resumed["outputs"][k] for k in PHYSICS} == {k: reference["outputs"][k] for k in PHYSICS}
        assert (out / "cases" / case.case_id / "timeseries.csv").read_bytes() == (
            tmp_path / "ref" / "cases" / case.case_id / "timeseries.csv"
        ).read_bytes()
    finally:
        _umount(disk)


def _solver_built() -> bool:
    from pydriver.setup_env import APPBIN

    return (APPBIN / "granularFoam").exists()


@pytest.mark.openfoam
@pytest.mark.skipif(not _solver_built(), reason="granularFoam not built: run `python3 -m pydriver setup`")
def test_openfoam_case_on_a_full_disk(tmp_path: Path) -> None:
    """The solver's case on a disk with 64 KiB left: a StorageFault, nothing recorded; with room, done."""
    sweep = sweep_from_dict({"scene": "simple-shear", "model": "kt", "parameters": {"e": 0.9, "phi": 0.3}})
    disk = tmp_path / "disk"
    _mount_tmpfs(disk, "2m")
    try:
        filler = _fill(disk, leave=64 * 1024)
        with pytest.raises(StorageFault, match="no space left on device"):
            run_sweep(sweep, disk / "out", progress=False)
        assert _results(disk / "out") == {}
        filler.unlink()
        summary = run_sweep(sweep, disk / "out", progress=False)
        assert summary.cases_done == 1 and summary.cases_failed == 0
    finally:
        _umount(disk)


@pytest.mark.openfoam
@pytest.mark.skipif(not _solver_built(), reason="granularFoam not built: run `python3 -m pydriver setup`")
def test_openfoam_case_past_a_file_size_limit(tmp_path: Path) -> None:
    """No root needed: a limit at half the case's largest file fails a write of the mesher, the solver or its
    log part-way: one line (EFBIG), nothing recorded; without the limit the rerun completes the case."""
    sweep_file = tmp_path / "s.toml"
    sweep_file.write_text('scene = "simple-shear"\nmodel = "kt"\n[parameters]\ne = 0.9\nphi = 0.3\n')
    reference = _sweep_command(sweep_file, tmp_path / "ref")
    assert reference.returncode == 0, reference.stderr
    largest = max(f.stat().st_size for f in (tmp_path / "ref" / "cases").rglob("*") if f.is_file())
    out = tmp_path / "out"
    limited = _limited_sweep(["sweep", str(sweep_file), "--out", str(out)], largest // 2)
    assert limited.returncode == 1, limited.stdout + limited.stderr[-2000:]
    assert len(limited.stderr.strip().splitlines()) == 1 and "(EFBIG)" in limited.stderr, limited.stderr
    assert _results(out) == {} and not list(out.rglob("*.tmp*"))
    again = _sweep_command(sweep_file, out)
    assert again.returncode == 0 and "1 run" in again.stdout and "0 failed" in again.stdout, again.stdout + again.stderr
