"""Parameter sweeps: a TOML file names a scene, models and a grid (and optionally a list of points, cases
that are no grid); every case runs in its own folder.

Resumable by construction: a case is complete when its `result.json` exists (written atomically, by a
rename, as the very last act of the case), so a sweep killed at any point, SIGKILL included, restarts
with nothing lost, duplicated or corrupt: complete cases are skipped, incomplete folders are cleared
and rerun, except a DEM case's, which continues from its last checkpoint (bit-identically). A failing
case records its reason and the others go on. A full or read-only disk is not a case failure: the sweep
stops with a StorageFault (an OSError), recording nothing for the case it interrupted. The results table
(CSV) is written atomically from the result files when the sweep starts and ends, and in between gets one
appended row per finished case (a rewrite only when a new column appears): its cost grows with the count,
not with its square. One sweep at a time writes into an output folder (a lock, `.sweep.lock`); a grid of
more than MAX_CASES cases is refused, and one of more than WARN_CASES is warned about. Result files are
strict JSON: a number that is not finite (a contact time never measured) is null.
"""

from __future__ import annotations

import csv
import errno
import fcntl
import functools
import hashlib
import inspect
import io
import itertools
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
import tomllib
import traceback
import warnings
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from contextlib import ExitStack, contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydriver.atomic import write_csv_atomic, write_json_atomic
from pydriver.study.backends import BACKENDS, Backend, CaseBackend, case_identity, check_text
from pydriver.theory.validation import MissingParameter, ParameterError

SCENES: tuple[str, ...] = ("simple-shear", "plane-shear", "cooling")
CONTINUUM_MODELS: tuple[str, ...] = ("kt", "mkt", "ekt")
MODELS: tuple[str, ...] = (*CONTINUUM_MODELS, "dem")
RESULT_FILE = "result.json"
# errors of the disk, not of the case: rerunning on a disk with room gives the case's real answer
STORAGE_ERRNOS: frozenset[int] = frozenset({errno.ENOSPC, errno.EDQUOT, errno.EFBIG, errno.EROFS})
# a case that failed with less room than this left is taken to have failed for want of space (a solver's own
# message for a failed write is no OSError)
LOW_SPACE_BYTES = 1 << 20
# one folder and one result file per case: more than this is refused (split the grid over several sweep
# files), more than WARN_CASES warned about (a file system holds them, but hours of theory cases are likely)
MAX_CASES = 100_000
WARN_CASES = 10_000
LOCK_FILE = ".sweep.lock"
# characters that survive every file system and shell unquoted; others in a case's name become "-"
_UNPORTABLE = re.compile(r"[^A-Za-z0-9._+-]")


class StorageFault(OSError):
    """The output disk is full or read-only: the sweep stops, the interrupted case is not recorded.

    Its message is one line: the path, the errno's text, and that completed cases are kept and that
    rerunning the same command resumes."""


def _resumable(backend: Backend, case: Case, work: Path) -> bool:
    """Whether an interrupted attempt's folder holds something the backend continues from (a checkpoint)."""
    check = getattr(backend, "resumable", None)
    return bool(check is not None and work.is_dir() and check(case.scene, case.model, dict(case.params), work))


@dataclass(frozen=True)
class Case:
    scene: str
    model: str
    backend: str
    params: dict[str, Any]
    #: the backend's objects of this case (backends.Built), built and validated once when the sweep was
    #: loaded; None: the run builds them (a case made outside a sweep)
    built: Any = field(default=None, compare=False, repr=False)

    @property
    def case_id(self) -> str:
        """A readable, stable, portable folder name: the model and parameters (cut at 80 characters, those
        outside A-Z a-z 0-9 . _ + - replaced by "-"), plus a short hash of them all for uniqueness. The full
        parameters are in the case's result.json. A DEM simple shear giving T0 hashes a mark of its meaning
        too (the scene's m^2/s^2, since sweep files take the scene's keys; before, T0/(gammadot d)^2), so that
        a folder of the old meaning is not taken for this case."""
        text = "_".join(f"{k}{_fmt(v)}" for k, v in sorted(self.params.items()))
        keyed: list[Any] = [self.scene, self.model, self.backend, sorted(self.params.items())]
        if self.backend == "dem" and self.scene == "simple-shear" and "T0" in self.params:
            keyed.append("T0 m^2/s^2")
        digest = hashlib.sha1(json.dumps(keyed, default=str).encode()).hexdigest()[:8]
        return _UNPORTABLE.sub("-", f"{self.model}_{text}"[:80]) + f"_{digest}"


@dataclass(frozen=True)
class Sweep:
    scene: str
    models: tuple[str, ...]
    grid: dict[str, tuple[Any, ...]]
    backend: str = "auto"
    source: str = "<python>"
    points: tuple[dict[str, Any], ...] = ()  # each grid combination runs once per point, with its values added
    #: backends.Built of each case by case_id, made by the check step of sweep_from_dict
    built: dict[str, Any] = field(default_factory=dict, compare=False, repr=False)

    def count(self) -> int:
        """How many cases cases() gives, without making them (a huge grid is refused before it is built)."""
        return len(self.models) * math.prod(len(v) for v in self.grid.values()) * max(1, len(self.points))

    def cases(self) -> list[Case]:
        names = sorted(self.grid)
        combos = itertools.product(*(self.grid[n] for n in names))
        grid_points = [dict(zip(names, combo)) for combo in combos] or [{}]
        points = [{**g, **extra} for g in grid_points for extra in (self.points or ({},))]
        cases = [
            Case(self.scene, model, _backend_name(self.backend, model), point)
            for model in self.models
            for point in points
        ]
        if self.built:
            cases = [Case(c.scene, c.model, c.backend, c.params, self.built.get(c.case_id)) for c in cases]
        return cases


@dataclass
class SweepSummary:
    cases_total: int
    cases_done: int = 0
    cases_skipped: int = 0
    cases_failed: int = 0
    cases_reused: int = 0  # of cases_skipped: copied from another sweep folder (run_sweep's reuse_from)
    table: str = ""
    out: str = ""
    failures: list[dict[str, str]] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    def as_dict(self) -> dict[str, Any]:
        return {
            "cases_total": self.cases_total,
            "cases_done": self.cases_done,
            "cases_skipped": self.cases_skipped,
            "cases_failed": self.cases_failed,
            "table": self.table,
            "out": self.out,
            "failures": self.failures,
            "warnings": self.warnings,
        }


def _fmt(value: Any) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def _backend_name(backend: str, model: str) -> str:
    if backend != "auto":
        return backend
    return "dem" if model == "dem" else "openfoam"


# ------------------------------------------------------------------ reading a sweep file
def load_sweep(path: str | Path) -> Sweep:
    """Read and check a sweep file; every problem is a ParameterError naming the key."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ParameterError("sweep file", str(path), "an existing TOML file") from None
    except IsADirectoryError:
        raise ParameterError("sweep file", str(path), "a TOML file (this is a folder)") from None
    except UnicodeDecodeError as exc:
        raise ParameterError(
            "sweep file", str(path), f"a UTF-8 TOML text file (byte {exc.start} is not UTF-8: a binary file?)"
        ) from None
    except OSError as exc:  # unreadable: named here, not taken for a write failure
        raise ParameterError("sweep file", str(path), f"a readable TOML file ({exc.strerror or exc})") from None
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError("sweep file", str(path), f"valid TOML ({exc})") from None
    return sweep_from_dict(data, source=str(path))


def sweep_from_dict(data: dict[str, Any], source: str = "<python>") -> Sweep:
    if "case" in data:  # a template case folder instead of a scene: pydriver.study.backends.CaseBackend
        template, entries = CaseBackend.load(data, source)
        sweep = Sweep(template, ("case",), entries, "case", source)
        check_count(sweep)
        return sweep
    unknown = set(data) - {"scene", "model", "parameters", "points", "backend"}
    if unknown:
        raise ParameterError(
            sorted(unknown)[0],
            data[sorted(unknown)[0]],
            "top-level keys scene, model, parameters, points, backend (or case = a template case folder)",
        )
    scene = data.get("scene")
    if scene is None:
        raise MissingParameter("scene", "one of " + ", ".join(SCENES) + " (or case = a template case folder)")
    if scene not in SCENES:
        raise ParameterError("scene", scene, "one of " + ", ".join(SCENES))
    if data.get("model") is None:
        raise MissingParameter("model", "one or a list of " + ", ".join(MODELS))
    models = data.get("model")
    models = (models,) if isinstance(models, str) else tuple(models or ())
    if not models or any(m not in MODELS for m in models):
        bad = next((m for m in models if m not in MODELS), models)
        raise ParameterError("model", bad, "one or a list of " + ", ".join(MODELS))
    backend = data.get("backend", "auto")
    if backend not in BACKENDS and backend != "auto":
        raise ParameterError("backend", backend, "one of auto, " + ", ".join(BACKENDS))
    raw = data.get("parameters", {})
    if not isinstance(raw, dict):
        raise ParameterError("parameters", raw, "a table of KEY = value or KEY = [values]")
    grid: dict[str, tuple[Any, ...]] = {}
    for key, value in raw.items():
        values = tuple(value) if isinstance(value, list) else (value,)
        if not values or any(not isinstance(v, (int, float, str)) or isinstance(v, bool) for v in values):
            raise ParameterError(f"parameters.{key}", value, "a number, a string or a non-empty list of them")
        check_text(f"parameters.{key}", values)
        grid[key] = values
    points = _points(data.get("points", []), grid)
    sweep = Sweep(scene, models, grid, backend, source, points)
    check_count(sweep)
    named = {f"parameters.{k}": v[0] for k, v in grid.items()}
    named.update({f"points[{i}].{k}": v for i, point in enumerate(points) for k, v in point.items()})
    for model in models:  # refuse unknown keys before anything runs
        chosen = BACKENDS[_backend_name(backend, model)]
        allowed = chosen.keys(scene, model)
        for where, value in named.items():
            if where.rsplit(".", 1)[1] not in allowed:
                raise ParameterError(
                    where, value, f"a parameter of {scene}/{model} ({chosen.name}): " + ", ".join(sorted(allowed))
                )
    _check_sizes(sweep)
    built: dict[str, Any] = {}
    for case in sweep.cases():  # refuse out-of-range values too: the backend builds each case's objects once
        backend = BACKENDS[case.backend]
        build = getattr(backend, "build", None)
        if build is not None:
            built[case.case_id] = build(case.scene, case.model, dict(case.params))
        elif (check := getattr(backend, "validate", None)) is not None:
            check(case.scene, case.model, case.params)
    return Sweep(sweep.scene, sweep.models, sweep.grid, sweep.backend, sweep.source, sweep.points, built)


def _points(raw: Any, grid: dict[str, tuple[Any, ...]]) -> tuple[dict[str, Any], ...]:
    """The `points` list: tables of scalar values, each one case per grid combination, none of whose keys
    is also a grid key (which value would win is then unclear)."""
    if not isinstance(raw, list) or any(not isinstance(point, dict) or not point for point in raw):
        raise ParameterError("points", raw, "a list of non-empty tables of KEY = value ([[points]] in TOML)")
    for i, point in enumerate(raw):
        for key, value in point.items():
            if key in grid:
                raise ParameterError(f"points[{i}].{key}", value, f"a key not in [parameters] ({key} is there)")
            if not isinstance(value, (int, float, str)) or isinstance(value, bool):
                raise ParameterError(f"points[{i}].{key}", value, "a number or a string (one case per point)")
            check_text(f"points[{i}].{key}", (value,))
    return tuple(dict(point) for point in raw)


def check_count(sweep: Sweep) -> None:
    """Refuse a grid of more than MAX_CASES cases (before one is made), warn above WARN_CASES."""
    count = sweep.count()
    if count > MAX_CASES:
        raise ParameterError(
            "parameters",
            f"a grid of {count} cases",
            f"at most {MAX_CASES} cases per sweep (one folder each): split it over several sweep files",
        )
    if count > WARN_CASES:
        warnings.warn(
            f"{sweep.source}: {count} cases, one folder and one result file each (more than "
            f"{WARN_CASES}); at most {MAX_CASES} are allowed",
            stacklevel=2,
        )


def _check_sizes(sweep: Sweep) -> None:
    """Refuse a bad size distribution (one line naming its key) before any case runs."""
    from pydriver.theory.material import SizeDistribution, describe

    keys = ("psd", "psd_d50", "psd_spread", "psd_table")
    seen: set[tuple[Any, ...]] = set()
    for case in sweep.cases():
        spec = tuple(case.params.get(k, d) for k, d in zip(keys, ("none", 0.0, 0.0, "")))
        if spec[0] == "none" or spec in seen:
            continue
        if "d" in case.params:
            raise ParameterError(
                "parameters.d", case.params["d"], "left out with a psd: d is then the distribution's Sauter mean"
            )
        seen.add(spec)
        try:
            describe(SizeDistribution(str(spec[0]), float(spec[1]), float(spec[2]), str(spec[3])))
        except ParameterError as exc:
            raise ParameterError(f"parameters.{exc.name}", exc.value, exc.allowed) from None
        except (TypeError, ValueError):
            raise ParameterError("parameters.psd_d50", spec[1], "numbers for psd_d50 and psd_spread") from None


# ------------------------------------------------------------------ running
def _write_json_atomic(path: Path, payload: dict[str, Any]) -> None:
    write_json_atomic(path, payload, default=_json_default)


def _strict(value: Any) -> Any:
    """value with every non-finite float (numpy's too) as None: strict JSON has no NaN (JSON.parse fails)."""
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):  # a numpy scalar or array
        value = value.tolist()
    if isinstance(value, dict):
        return {k: _strict(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_strict(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _json_default(value: Any) -> Any:
    if hasattr(value, "item"):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def read_result(case_dir: Path) -> dict[str, Any] | None:
    """The stored result of a case, or None if the case never completed (or its file is unreadable). A result
    written before cases recorded their identity gets it computed from its parameters (backends.case_identity)."""
    try:
        record = json.loads((case_dir / RESULT_FILE).read_text())
    except (FileNotFoundError, json.JSONDecodeError):
        return None
    if isinstance(record, dict) and "identity" not in record and "params" in record:
        record["identity"] = case_identity(
            record.get("scene", ""), record.get("model", ""), record.get("backend", ""), record["params"]
        )
    return record


def _free_bytes(path: Path) -> int | None:
    try:
        return shutil.disk_usage(path).free
    except OSError:
        return None


def storage_fault(exc: BaseException, where: Path, judge_free_space: bool = False) -> StorageFault | None:
    """The sweep-stopping error if exc comes from a full or read-only disk, else None (the case's own failure).

    An OSError with a storage errno counts, also wrapped in another exception; with judge_free_space, so does
    any failure after which less than LOW_SPACE_BYTES are left where the case writes."""
    code: int | None = None
    path: object = None
    seen: BaseException | None = exc
    visited: set[int] = set()
    while seen is not None and id(seen) not in visited and code is None:  # exc, then what it was raised from
        visited.add(id(seen))
        if isinstance(seen, OSError) and seen.errno in STORAGE_ERRNOS:
            code, path = seen.errno, seen.filename
        seen = seen.__cause__ or seen.__context__
    if code is None and judge_free_space:
        free = _free_bytes(where)
        if free is not None and free < LOW_SPACE_BYTES:
            code = errno.ENOSPC
    if code is None:
        return None
    # the folder is named rather than a temporary file inside it; a file elsewhere is named itself
    named = Path(os.fsdecode(path)) if isinstance(path, (str, bytes, os.PathLike)) else None
    shown = str(named) if named and not named.resolve().is_relative_to(where.resolve()) else str(where)
    text = os.strerror(code)
    return StorageFault(
        code,
        f"{text[:1].lower()}{text[1:]} ({errno.errorcode[code]}); the cases completed so far "
        "are kept, and rerunning the same command resumes the rest",
        shown,
    )


@contextmanager
def _storage_faults(where: Path) -> Iterator[None]:
    """Turn a full or read-only disk under `where` into a StorageFault; other errors pass unchanged."""
    try:
        yield
    except StorageFault:
        raise
    except OSError as exc:
        fault = storage_fault(exc, where)
        if fault is None:
            raise
        raise fault from exc


@functools.cache
def checkout_commit() -> str | None:
    """The code's commit, as `git describe --always --dirty` names it, of the checkout pydriver runs from (None
    outside a git checkout): recorded in each case's result.json, so that a stored run says what code made it."""
    return describe_checkout(Path(__file__).resolve().parent)


def describe_checkout(where: Path) -> str | None:
    """`git describe --always --abbrev=7`, with `-dirty` where a tracked file differs from HEAD, taking no
    lock: `describe --dirty` rewrites the index under .git/index.lock, and a Ctrl-C that killed it there left
    the lock behind, so that the user's next git command failed. `status --no-optional-locks` writes nothing."""

    def git(*args: str) -> str:
        return subprocess.run(
            ["git", "--no-optional-locks", *args], cwd=where, capture_output=True, text=True, check=True, timeout=30
        ).stdout.strip()

    try:
        name = git("describe", "--always", "--abbrev=7")
        dirty = git("status", "--porcelain", "--untracked-files=no", "--ignore-submodules")
    except (OSError, subprocess.SubprocessError):
        return None
    return (name + "-dirty" if dirty else name) or None


def _numba_threads_started() -> bool:
    """Whether numba has started its thread pool in this process (a parallel kernel ran, or the thread
    count was read or set). With the GNU OpenMP layer such a process forks children that abort in their
    first parallel kernel ("fork() called from a process already using GNU OpenMP, this is unsafe")."""
    parallel = sys.modules.get("numba.np.ufunc.parallel")
    return bool(getattr(parallel, "_is_initialized", False))


def _quiet_exit(_signum: int, _frame: object) -> None:
    os._exit(130)  # the case unfinished and unrecorded (resumable); the sweep's own process says it, once


def _worker_start() -> None:
    """A worker dies quietly on Ctrl-C: a KeyboardInterrupt there would print a traceback per worker, or be
    recorded as the case's failure. A handler, not SIG_IGN: the solvers it starts still get Ctrl-C."""
    signal.signal(signal.SIGINT, _quiet_exit)


def _pool(workers: int, cases: list[Case]) -> ProcessPoolExecutor:
    """Forked workers (they see what this process set up), or, for DEM cases once this process has started
    numba's threads, workers from a fresh forkserver process."""
    import multiprocessing

    if _numba_threads_started() and any(c.backend == "dem" for c in cases):
        return ProcessPoolExecutor(
            max_workers=workers, mp_context=multiprocessing.get_context("forkserver"), initializer=_worker_start
        )
    return ProcessPoolExecutor(
        max_workers=workers, mp_context=multiprocessing.get_context("fork"), initializer=_worker_start
    )


def _stop_workers(pool: ProcessPoolExecutor) -> None:
    """After Ctrl-C in this process: drop the waiting cases and end the workers (a Ctrl-C typed at a terminal
    reached them too; a SIGINT sent to this process alone did not), so that exiting waits for none of them."""
    import multiprocessing

    pool.shutdown(wait=False, cancel_futures=True)
    for child in multiprocessing.active_children():
        if child.pid is None:  # not started
            continue
        try:
            os.kill(child.pid, signal.SIGINT)
        except (ProcessLookupError, TypeError):
            pass


def _wait_for_some(pending: set[Future]) -> tuple[set[Future], set[Future]]:
    """concurrent.futures.wait(pending, FIRST_COMPLETED), with a Ctrl-C raised only once it has returned.
    wait() takes every future's lock one by one, and a KeyboardInterrupt between two of them left some held:
    the pool's manager thread then blocked on one, and exiting waited for it for ever (1 Ctrl-C in 8 of a
    two-worker sweep of 1000 cases hung so). Off the main thread (no signal arrives there), or where SIGINT is
    ignored or not Python's, it is plain wait."""
    current = signal.getsignal(signal.SIGINT) if threading.current_thread() is threading.main_thread() else None
    if current is None or current == signal.SIG_IGN:  # no Python handler to stand in for, or Ctrl-C ignored
        done, not_done = wait(pending, return_when=FIRST_COMPLETED)
        return set(done), set(not_done)
    interrupted: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, _frame: interrupted.append(signum))
    try:
        while not interrupted:
            finished, still = wait(pending, timeout=0.2, return_when=FIRST_COMPLETED)
            if finished or interrupted:
                break
    finally:
        signal.signal(signal.SIGINT, previous)
    if interrupted:
        raise KeyboardInterrupt
    return set(finished), set(still)


def run_case_here(case: Case, case_dir: Path) -> dict[str, Any]:
    """run_case for a caller that may fork workers later (a sweep, the stability matrix): a DEM case runs
    in a forked child, so that numba never starts its threads in this process (see _numba_threads_started;
    the full reproduction's next sweep broke that way). Where they started already, forking would not
    help: the case runs here. The outcome, or a StorageFault, comes back as from run_case."""
    if case.backend != "dem" or _numba_threads_started():
        return run_case(case, case_dir)
    with _pool(1, [case]) as child:
        try:
            future = child.submit(run_case, case, case_dir)
            _wait_for_some({future})  # returns once it is done (a Ctrl-C raised only after the wait)
            return future.result()
        except KeyboardInterrupt:
            _stop_workers(child)
            raise


def run_case(case: Case, case_dir: Path) -> dict[str, Any]:
    """Run one case and store its result atomically; never raises for a case failure.

    The case runs in `<case_dir>.partial`, cleared first unless its backend continues from what an
    interrupted attempt left there (a DEM checkpoint). A full or read-only disk raises StorageFault and
    leaves the .partial folder, recording nothing: the case is not failed, it is unfinished."""
    backend = BACKENDS[case.backend]
    work = case_dir.with_name(case_dir.name + ".partial")
    with _storage_faults(work):
        if case_dir.exists():
            shutil.rmtree(case_dir)  # an unreadable result of an earlier attempt, or a failure being retried
        if not _resumable(backend, case, work):
            shutil.rmtree(work, ignore_errors=True)  # an attempt killed mid-way: start it afresh
        work.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    record: dict[str, Any] = {
        "scene": case.scene,
        "model": case.model,
        "backend": case.backend,
        "params": case.params,
        "case_id": case.case_id,
        "identity": None,
        "commit": checkout_commit(),
    }
    caught: list[warnings.WarningMessage] = []
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            built, build = case.built, getattr(backend, "build", None)
            if built is None and build is not None:  # a case made outside a sweep: built here, once
                built = build(case.scene, case.model, dict(case.params))
            if built is not None:
                record["identity"] = built.identity  # scene.identity(numerics) of the scene the backend built
            if built is not None and "built" in inspect.signature(backend.run).parameters:
                outputs = backend.run(  # type: ignore[call-arg]  # `built` only where run takes it (checked)
                    case.scene, case.model, dict(case.params), work, built=built
                )
            else:  # a backend (a test's, a user's subclass) whose run builds for itself
                outputs = backend.run(case.scene, case.model, dict(case.params), work)
        # paths inside the work folder are reported where they will be after the rename below
        outputs = _moved(outputs, work, case_dir)
        record.update(status="done", outputs=outputs, reason=None)
    except (ParameterError, ValueError, RuntimeError, ArithmeticError, OSError) as exc:
        fault = storage_fault(exc, work, judge_free_space=True)
        if fault is not None:
            raise fault from exc
        # a log named in the reason is read after the rename below: the final folder, not .partial
        record.update(
            status="failed", outputs={}, reason=f"{type(exc).__name__}: {exc}".replace(str(work), str(case_dir))
        )
    except Exception as exc:  # a bug in a backend: keep the trace in the record, go on with the others
        fault = storage_fault(exc, work, judge_free_space=True)
        if fault is not None:
            raise fault from exc
        record.update(
            status="failed",
            outputs={},
            reason=f"{type(exc).__name__}: {exc}".replace(str(work), str(case_dir)),
            trace=traceback.format_exc(limit=8).replace(str(work), str(case_dir)),
        )
    record["wall_s"] = time.perf_counter() - start
    # warnings (near packing, ...) belong to the case: stored with it, shown once by the sweep
    record["warnings"] = sorted({str(w.message) for w in caught if not issubclass(w.category, ResourceWarning)})
    record = _strict(record)  # stored and returned alike: a resumed sweep sees what a fresh one saw
    with _storage_faults(work):
        _write_json_atomic(work / RESULT_FILE, record)
        os.replace(work, case_dir)  # the folder appears complete, with its result, or not at all
    return record


_META = ["case_id", "scene", "model", "backend", "identity"]
_TAIL = ["wall_s", "status", "error"]  # error: why a failed case failed (outputs may have their own reason)


def _scalar_outputs(record: dict[str, Any]) -> set[str]:
    return {k for k, v in record.get("outputs", {}).items() if isinstance(v, (int, float, str, bool)) or v is None}


def _columns(param_keys: set[str], output_keys: set[str]) -> tuple[list[str], list[str]]:
    taken = set(_META) | param_keys | set(_TAIL)  # an output echoing an input is not repeated
    return sorted(param_keys), sorted(output_keys - taken)


def _row(r: dict[str, Any], param_keys: list[str], output_keys: list[str]) -> list[Any]:
    return [
        r["case_id"],
        r["scene"],
        r["model"],
        r["backend"],
        r.get("identity") or "",
        *(r["params"].get(k, "") for k in param_keys),
        *(_cell(r.get("outputs", {}).get(k)) for k in output_keys),
        f"{r['wall_s']:.4g}",
        r["status"],
        r.get("reason") or "",
    ]


def _write_records(table: Path, records: list[dict[str, Any]]) -> tuple[list[str], list[str]]:
    params: set[str] = set()
    outputs: set[str] = set()
    for r in records:
        params |= set(r["params"])
        outputs |= _scalar_outputs(r)
    columns = _columns(params, outputs)
    write_csv_atomic(table, [*_META, *columns[0], *columns[1], *_TAIL], [_row(r, *columns) for r in records])
    return columns


def write_table(out: Path, cases: list[Case]) -> Path:
    """One CSV row per case (parameters, outputs, wall time, status), from the stored result files."""
    records = [r for c in cases if (r := read_result(out / "cases" / c.case_id)) is not None]
    table = out / "results.csv"
    _write_records(table, records)
    return table


def _append_row(table: Path, row: list[Any]) -> None:
    """One CSV row appended in one write; a failed write (a full disk) is cut back off: no torn row stays."""
    text = io.StringIO()
    csv.writer(text).writerow(row)
    data = memoryview(text.getvalue().encode())
    fd = os.open(table, os.O_WRONLY | os.O_APPEND)
    try:
        size = os.fstat(fd).st_size
        try:
            while data:
                data = data[os.write(fd, data) :]
        except OSError as exc:
            os.ftruncate(fd, size)
            raise OSError(exc.errno, exc.strerror, str(table)) from exc
    finally:
        os.close(fd)


class _Table:
    """results.csv during a sweep: written whole at the start, then one appended row per finished case,
    rewritten only when a case brings a new column, so its cost grows with the count, not with its square."""

    def __init__(self, table: Path, records: list[dict[str, Any]]) -> None:
        self.path = table
        self.records = {r["case_id"]: r for r in records}
        self.params: set[str] = set()
        self.outputs: set[str] = set()
        for r in records:
            self.params |= set(r["params"])
            self.outputs |= _scalar_outputs(r)
        self.columns = _write_records(table, records)

    def add(self, record: dict[str, Any]) -> None:
        known = record["case_id"] in self.records
        self.records[record["case_id"]] = record
        self.params |= set(record["params"])
        self.outputs |= _scalar_outputs(record)
        if known or _columns(self.params, self.outputs) != self.columns:
            self.columns = _write_records(self.path, list(self.records.values()))
        else:
            _append_row(self.path, _row(record, *self.columns))


class SweepBusy(ValueError):
    """Another sweep holds the output folder's lock; one line, refused before anything runs."""


@contextmanager
def _locked(out: Path) -> Iterator[None]:
    """Hold out/.sweep.lock (flock) for the whole sweep: a second sweep into the same folder is refused in one
    line, rather than running the same cases and colliding on their folders. The kernel drops the lock when
    the holder dies, SIGKILL included: no stale lock to remove."""
    path = out / LOCK_FILE
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "?"
        os.close(fd)
        raise SweepBusy(
            f"{out} is in use by another sweep (process {holder}, lock {path}): wait for it to end, "
            "or give another --out"
        ) from None
    try:
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        yield
    finally:
        os.close(fd)


def _cell(value: Any) -> Any:
    if value is None:
        return ""
    if isinstance(value, float) and not math.isfinite(value):
        return ""
    return value


def max_workers() -> int:
    """The most local workers a sweep takes: twice the cores (at least 2). The cases are CPU-bound, so more
    only queue, and a forked pool starts every worker at once (--workers 100000 forked 100000 processes)."""
    return max(2, 2 * (os.cpu_count() or 1))


def run_sweep(
    sweep: Sweep,
    out: str | Path,
    workers: int = 1,
    retry_failed: bool = False,
    progress: bool = True,
    on_case: Callable[[dict[str, Any]], None] | None = None,
    scheduler: str | None = None,
    reuse_from: Sequence[str | Path] = (),
) -> SweepSummary:
    """Run every case not yet complete, `workers` at a time (or on the dask scheduler at `scheduler`, an
    address or a scheduler file); return the counts and the table path. A case that a sweep folder of
    `reuse_from` finished (the same case id: scene, model, backend and parameters) is copied from there and
    counts as found complete (reuse_finished)."""
    most = max_workers()
    if not 1 <= workers <= most:
        raise ParameterError(
            "workers", workers, f"an integer in [1, {most}] (twice this machine's cores; beyond: --scheduler)"
        )
    if scheduler is not None and workers != 1:
        raise ParameterError(
            "workers",
            workers,
            "1 (the default) with --scheduler: the cluster's workers decide how many cases run at once",
        )
    out = Path(out).resolve()
    with ExitStack() as held:
        with _storage_faults(out):
            (out / "cases").mkdir(parents=True, exist_ok=True)
            held.enter_context(_locked(out))
            _write_json_atomic(
                out / "sweep.json",
                {
                    "scene": sweep.scene,
                    "models": sweep.models,
                    "grid": sweep.grid,
                    "points": sweep.points,
                    "backend": sweep.backend,
                    "source": sweep.source,
                },
            )
            reused = reuse_finished(sweep, out, reuse_from) if reuse_from else 0
        summary = _run_locked(sweep, out, workers, retry_failed, progress, on_case, scheduler)
        summary.cases_reused = reused
        return summary


def reuse_finished(sweep: Sweep, out: Path, others: Sequence[str | Path]) -> int:
    """Copy into the sweep folder `out` each of its cases that is not complete there but finished ("done") in
    one of the other sweep folders (the first that has it, by case id); returns how many. Each copy is made
    beside its place and renamed into it, so a case folder is whole or absent."""
    copied = 0
    for case in sweep.cases():
        target = out / "cases" / case.case_id
        if read_result(target) is not None:
            continue
        for other in others:
            source = Path(other).resolve() / "cases" / case.case_id
            if source.parent.parent == out:
                continue
            found = read_result(source)
            if found is None or found.get("status") != "done":
                continue
            partial = target.with_name(target.name + ".copying")
            shutil.rmtree(partial, ignore_errors=True)
            shutil.copytree(source, partial)
            _relocate_copy(partial, source, target)
            shutil.rmtree(target, ignore_errors=True)  # an unfinished attempt's folder
            os.replace(partial, target)
            copied += 1
            break
    return copied


def _moved(outputs: dict[str, Any], old: Path, new: Path) -> dict[str, Any]:
    """A case's outputs with the paths into folder `old` pointing into `new` (the case folder moved there)."""
    return {k: (v.replace(str(old), str(new)) if isinstance(v, str) else v) for k, v in outputs.items()}


def _relocate_copy(copy: Path, source: Path, target: Path) -> None:
    """A copied case's result.json names its own folder, not the one it was copied from (its outputs' paths,
    as run_case reports them), and says where it ran (`reused_from`, kept from a copy of a copy, so that a
    store credits the run once); its mtime, the run's date in the stores, stays the run's."""
    result = copy / RESULT_FILE
    written = result.stat()
    record = json.loads(result.read_text())
    record["outputs"] = _moved(record.get("outputs", {}), source, target)
    record.setdefault("reused_from", str(source))
    _write_json_atomic(result, record)
    os.utime(result, ns=(written.st_atime_ns, written.st_mtime_ns))


def _run_locked(
    sweep: Sweep,
    out: Path,
    workers: int,
    retry_failed: bool,
    progress: bool,
    on_case: Callable[[dict[str, Any]], None] | None,
    scheduler: str | None,
) -> SweepSummary:
    """run_sweep's work, with the output folder made and locked."""
    cases = sweep.cases()
    summary = SweepSummary(cases_total=len(cases), out=str(out))
    todo: list[Case] = []
    kept: list[dict[str, Any]] = []
    for case in cases:
        done = read_result(out / "cases" / case.case_id)
        if done is not None and (done["status"] == "done" or not retry_failed):
            summary.cases_skipped += 1
            kept.append(done)
            if done["status"] == "failed":
                summary.failures.append({"case_id": case.case_id, "reason": done.get("reason", "")})
        else:
            todo.append(case)
    with _storage_faults(out):
        table = _Table(out / "results.csv", kept)  # the cases to rerun get their rows when they finish
    bar = _progress(len(todo), progress)

    def record(result: dict[str, Any]) -> None:
        for text in result.get("warnings", []):
            if text not in summary.warnings:
                summary.warnings.append(text)
        if result["status"] == "done":
            summary.cases_done += 1
        else:
            summary.cases_failed += 1
            summary.failures.append({"case_id": result["case_id"], "reason": result.get("reason", "")})
        with _storage_faults(out):
            table.add(result)
        bar(result)
        if on_case is not None:
            on_case(result)

    if scheduler is not None and todo:
        from pydriver.study import dask_runner

        def lost(case: Case, reason: str) -> None:  # unrecorded on disk: counted here, retried by a rerun
            summary.cases_failed += 1
            summary.failures.append({"case_id": case.case_id, "reason": reason})
            bar({"case_id": case.case_id, "status": "lost"})

        dask_runner.run_cases(todo, out, scheduler, record, lost, run_case, RESULT_FILE, StorageFault)
    elif workers == 1 or len(todo) <= 1:
        for case in todo:
            record(run_case_here(case, out / "cases" / case.case_id))
    else:
        fault: StorageFault | None = None
        with _pool(min(workers, len(todo)), todo) as pool:  # a forked pool starts all its workers at once
            pending: set[Future] = {pool.submit(run_case, c, out / "cases" / c.case_id) for c in todo}
            try:
                while pending:
                    finished, pending = _wait_for_some(pending)
                    for fut in finished:
                        if fut.cancelled():
                            continue
                        try:
                            record(fut.result())
                        except StorageFault as exc:  # start nothing new; the cases running finish and are kept
                            fault = fault or exc
                            for waiting in pending:
                                waiting.cancel()
            except KeyboardInterrupt:  # what finished is recorded; the running cases stay unfinished (resumable)
                _stop_workers(pool)
                raise
        if fault is not None:
            raise fault
    with _storage_faults(out):
        summary.table = str(write_table(out, cases))
    return summary


def _progress(total: int, enabled: bool) -> Callable[[dict[str, Any]], None]:
    if not enabled or total == 0 or not sys.stderr.isatty():
        return lambda _r: None
    from rich.progress import Progress

    prog = Progress(transient=False)
    prog.start()
    task = prog.add_task("sweep", total=total)
    failed = [0]

    def advance(result: dict[str, Any]) -> None:
        failed[0] += result["status"] != "done"
        prog.update(task, advance=1, description=f"failed {failed[0]} | {result['case_id'][:40]} {result['status']}")
        if prog.finished:
            prog.stop()

    return advance
