"""Sweep cases on a running dask.distributed scheduler (`pydriver sweep FILE.toml --scheduler ADDRESS`).

The results folder stays the one source of truth, as for the local pool: a case is complete when its
`result.json` is written (atomically, by sweeps.run_case), and the client, the scheduler and every
worker must see that folder at the same absolute path (a shared file system). Dask only decides where a
case runs. What makes this safe:

- a worker lost mid-case (its process killed, its node gone) is noticed by the scheduler, which reruns
  the case on another worker; the rerun clears (or, for the DEM, resumes from its checkpoint) the
  `.partial` folder the lost attempt left, so the case is recorded once;
- each attempt holds an exclusive lock (`fcntl.flock` on `<out>/.locks/<case_id>`) while it runs, which
  the kernel drops when its process dies, SIGKILL included; a second attempt of the same case (a worker
  the scheduler gave up on but which still runs, or a client restarted while its old tasks finish)
  waits for the first and then returns the result that one wrote instead of running the case again;
- a killed client loses nothing: what the workers finished is on disk, and the rerun skips it.
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import os
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from pydriver.theory.validation import ParameterError

# sweeps imports this module (lazily, for --scheduler) and hands it run_case: no import back, no cycle
RunCase = Callable[[Any, Path], dict[str, Any]]

CONNECT_TIMEOUT_S = 20.0  # a scheduler that does not answer in this long is refused (one line)
LOCKS = ".locks"


def connect(scheduler: str, timeout_s: float = CONNECT_TIMEOUT_S) -> Any:
    """A distributed.Client for an address (tcp://host:8786) or a scheduler file (dask-scheduler
    --scheduler-file); a bad address or a missing scheduler is a ParameterError naming --scheduler."""
    try:
        from distributed import Client
    except ImportError:  # a venv from before the dependency: the setup installs it
        raise ParameterError(
            "--scheduler",
            scheduler,
            "a dask scheduler, with dask[distributed] installed (run `python3 -m pydriver setup`)",
        ) from None
    as_file = Path(scheduler)
    try:
        if as_file.is_file():
            return Client(scheduler_file=str(as_file), timeout=timeout_s, set_as_default=False)
        if "://" not in scheduler and ":" not in scheduler:
            raise ParameterError(
                "--scheduler", scheduler, "a scheduler address (tcp://HOST:PORT) or an existing scheduler file"
            )
        return Client(scheduler, timeout=timeout_s, set_as_default=False)
    except ParameterError:
        raise
    except (OSError, TimeoutError, ValueError) as exc:
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ParameterError(
            "--scheduler", scheduler, f"a running dask scheduler (none answered within {timeout_s:g} s: {reason})"
        ) from None


@contextmanager
def _case_lock(out: Path, case_id: str) -> Iterator[None]:
    """Hold an exclusive lock on the case while this attempt runs; the kernel frees it if the process dies."""
    folder = out / LOCKS
    folder.mkdir(exist_ok=True)
    fd = os.open(folder / case_id, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)  # blocks while another live attempt of this case runs
        yield
    finally:
        os.close(fd)  # closing releases the lock


def _result_text(result_file: Path) -> str | None:
    try:
        return result_file.read_text()
    except FileNotFoundError:
        return None


def run_case_once(run_case: RunCase, case: Any, case_dir: str, result_name: str, stale: str | None) -> dict[str, Any]:
    """The task a worker runs: the case, unless another attempt recorded it since the client looked.

    `stale` is the result file's text when the client submitted the case (a failed case being retried),
    None if there was none; any other text found under the lock was written by a concurrent attempt."""
    folder = Path(case_dir)
    with _case_lock(folder.parent.parent, case.case_id):
        found = _result_text(folder / result_name)
        if found is not None and found != stale:
            try:
                return json.loads(found)
            except json.JSONDecodeError:
                pass  # unreadable: run_case clears it and reruns, as the local pool would
        return run_case(case, folder)


def task_key(out: Path, case: Any) -> str:
    """A key per (results folder, case): a resubmitted case joins a task still known to the scheduler."""
    return f"pydriver-case-{case.case_id}-{hashlib.sha1(str(out).encode()).hexdigest()[:8]}"


def run_cases(
    cases: list[Any],
    out: Path,
    scheduler: str,
    record: Callable[[dict[str, Any]], None],
    lost: Callable[[Any, str], None],
    run_case: RunCase,
    result_name: str,
    fault_type: type[Exception],
) -> None:
    """Run `cases` on the scheduler's workers with run_case(case, folder) (sweeps.run_case), calling
    record(result) as each completes, in completion order.

    A case whose workers kept dying (dask's KilledWorker, after its allowed failures) is not recorded: it is
    passed to lost(case, reason) and a rerun tries it again. A StorageFault from a worker stops the sweep:
    (fault_type) the cases not started are cancelled, those running finish and are kept, and it is raised."""
    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    client = connect(scheduler)
    fault: Exception | None = None
    try:
        futures = {}
        for case in cases:
            case_dir = out / "cases" / case.case_id
            fut = client.submit(
                run_case_once,
                run_case,
                case,
                str(case_dir),
                result_name,
                _result_text(case_dir / result_name),
                key=task_key(out, case),
                pure=False,
                retries=0,
            )
            futures[fut] = case
        done = as_completed(list(futures), loop=client.loop)
        for fut in done:
            case = futures[fut]
            try:
                result = fut.result()
            except fault_type as exc:  # a full disk: start nothing new; what runs finishes and is kept
                fault = fault or exc
                for other in futures:
                    if not other.done():
                        other.cancel()
                continue
            except KilledWorker as exc:
                lost(
                    case,
                    f"KilledWorker: the workers running it died repeatedly ({exc}); not recorded, "
                    "a rerun tries it again",
                )
                continue
            except Exception as exc:  # a cancelled future or a dask-side error: unrecorded, rerun retries
                if fut.cancelled():
                    continue
                lost(case, f"{type(exc).__name__}: {exc}; not recorded, a rerun tries it again")
                continue
            record(result)
    finally:
        client.close()
    if fault is not None:
        raise fault
