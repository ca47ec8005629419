"""Runs a written granularFoam case: blockMesh, the solver (serial, or decomposePar + mpirun + reconstructPar),
foamToVTK and the y-profile sampling; keeps every log in the case; on failure raises FoamRunError with the
tail of the failing log. What happened in a granularFoam run (why it ended, steady or not, the steps taken back,
bounded or limited) is read from its status file (pydriver.foam.read.read_status), never from its log; the log
is read for people only: the failure's line and the rich progress display (pseudo-time and residual).
"""

from __future__ import annotations

import re
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from pydriver.foam import env as foam_env


class FoamRunError(RuntimeError):
    """An OpenFOAM program failed. str(): one line, the program and why (its FatalError, or the signal that
    killed it) with the log's path; .tail: the log's FATAL ERROR block or last lines, for the details;
    .status: granularFoam's status file (pydriver.foam.read.read_status) where it wrote one, else None, and
    .end_reason its endReason (runaway, diverged, noConvergence, wallBudget, fatal, ...) or None."""

    def __init__(self, program: str, log: Path, tail: str, summary: str | None = None, status: dict | None = None):
        self.program, self.log, self.tail, self.status = program, log, tail, status
        self.summary = summary if summary is not None else _summary(tail)
        super().__init__(f"{program} failed: {self.summary} (log: {log})")

    @property
    def end_reason(self) -> str | None:
        return self.status.get("endReason") if self.status else None


class StaleBuild(foam_env.FoamNotBuilt):
    """granularFoam ran but wrote no status file of this driver's format: the build predates it."""


# OpenFOAM's noise when PWD is inherited from another folder; never part of a message
_NOISE = ("PWD is not the cwd()", "From function Foam::fileName Foam::cwd_L()", "in file POSIX.C at line")


def _log_lines(log: Path) -> list[str]:
    try:
        lines = log.read_text(errors="replace").splitlines()
    except OSError:
        return []
    return [ln for ln in lines if not any(n in ln for n in _NOISE) and ln.strip() != "--> FOAM Warning :"]


def _summary(text: str, returncode: int | None = None) -> str:
    """One line: the FatalError's message (without its 'From function' trailer), else the killing signal
    and the last reported time step, else the last non-empty line."""
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if "FOAM FATAL" in line:
            words: list[str] = []
            for follow in lines[i + 1 : i + 30]:
                s = follow.strip()
                if s.startswith(("From function", "From ", "FOAM exiting", "FOAM aborting")):
                    break
                if s.startswith("file:"):
                    words.append(f"[{s}]")
                    break
                if s:
                    words.append(s)
            return " ".join(" ".join(words).split()) or "FatalError"
    steps = [ln for ln in lines if ln.startswith("Time = ")]
    where = f" after '{' '.join(steps[-1].split()[:3])}'" if steps else ""
    if returncode is not None and returncode < 0:
        import signal

        name = signal.Signals(-returncode).name
        what = {
            "SIGFPE": "floating-point exception",
            "SIGSEGV": "segmentation fault",
            "SIGKILL": "killed",
            "SIGXFSZ": "file size limit exceeded",
        }.get(name, "signal")
        return f"crashed with {name} ({what}){where}"
    if any("sigFpe" in ln or "Floating point exception" in ln for ln in lines):
        return f"crashed with a floating-point exception (sigFpe){where}"
    rest = [ln.strip() for ln in lines if ln.strip()]
    return rest[-1] if rest else "no output"


def _float(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        return float("nan")


@dataclass
class RunResult:
    case: Path
    steady: bool | None  # None: the case has no steady-state control (cooling), or a stock solver ran
    wall_s: float  # wall time of the solver alone
    total_s: float  # wall time of every program together
    message: str  # the solver's STEADY / NOT STEADY line, or ""
    log: Path
    status: dict | None = None  # granularFoam's status file (read.read_status); None for other solvers


def _tail(log: Path, n: int = 25) -> str:
    lines = _log_lines(log)
    if not lines:
        return "(no log)"
    # OpenFOAM's FATAL ERROR block is what a user needs: show it whole when present
    for i, line in enumerate(lines):
        if "FOAM FATAL" in line:
            return "\n".join(lines[i : i + 20])
    return "\n".join(lines[-n:])


def _run(
    cmd: list[str],
    case: Path,
    log_name: str,
    env: dict[str, str],
    progress=None,
    end_time: float | None = None,
    time_limit: float | None = None,
    kill_after: float | None = None,
) -> float:
    """Run one program into its log; `time_limit`: its wall-time budget (a program killed past it is reported as
    stopped at it), `kill_after`: when it is killed (default: at the budget; granularFoam stops by itself at
    its -wallBudget, so it is killed only later, if a step hangs)."""
    log = case / log_name
    env = {**env, "PWD": str(case)}  # OpenFOAM compares PWD with its cwd and warns at every path lookup
    start = time.perf_counter()
    with open(log, "w") as out:
        proc = subprocess.Popen(
            cmd, cwd=case, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, bufsize=1
        )
        assert proc.stdout is not None
        # every run has a wall-time budget: past it the program is stopped and the case reported as such
        timer = threading.Timer(kill_after or time_limit, proc.kill) if time_limit else None
        if timer is not None:
            timer.daemon = True
            timer.start()
        # granularFoam's step: "Time = t" first (as the stock solvers), "residual = r ..." once accepted
        time_re, residual_re = re.compile(r"^Time = (\S+)"), re.compile(r"^residual = (\S+)")
        now = 0.0
        try:
            for line in proc.stdout:
                out.write(line)
                if progress is not None and end_time:
                    m = time_re.match(line)
                    if m:
                        now = _float(m.group(1))
                    m = residual_re.match(line)
                    if m:
                        progress(now / end_time, _float(m.group(1)))
        except BaseException:  # the log cannot be written (a full disk) or the user interrupts: no orphan
            proc.kill()
            proc.wait()
            proc.stdout.close()
            raise
        rc = proc.wait()
        proc.stdout.close()
        if timer is not None:
            timer.cancel()
    wall = time.perf_counter() - start
    name = Path(cmd[0]).name if cmd[0] != "mpirun" else "mpirun " + Path(cmd[5]).name
    if rc != 0 and time_limit and wall >= time_limit:
        raise FoamRunError(name, log, _tail(log, 5), _budget_summary(time_limit))
    if rc != 0:
        raise FoamRunError(name, log, _tail(log), _summary("\n".join(_log_lines(log)), rc))
    return wall


def _budget_summary(time_limit: float | None) -> str:
    budget = f" of {time_limit:g} s" if time_limit is not None else ""
    return f"stopped at its wall-time budget{budget} (raise max_wall_s to allow a longer run)"


def _status_after(case: Path, program: str, log: Path, rc_ok: bool) -> dict | None:
    """granularFoam's status file after its run. None where a failed run wrote none (it stopped before it began:
    the FoamRunError of the log stands). A run that succeeded without one, or with another format, is a solver
    built before the file: StaleBuild, one line."""
    from pydriver.foam import read as foam_read

    try:
        status = foam_read.read_status(case)
    except ValueError as exc:
        raise StaleBuild(f"{program}: {exc}") from None
    if status is None and rc_ok:
        raise StaleBuild(
            f"{program} wrote no {foam_read.STATUS} in {case} (log: {log}): the solver was built "
            f"before its status file; rerun `python3 -m pydriver setup`"
        )
    return status


def run_case(
    case: str | Path,
    processes: int = 1,
    vtk: bool = True,
    sample: bool = False,
    end_time: float | None = None,
    show_progress: bool | None = None,
    time_limit: float | None = None,
    solver: str | None = None,
) -> RunResult:
    """Mesh (when the case has a blockMeshDict), solve and post-process `case`; `solver` defaults to granularFoam
    (a case folder's own controlDict `application`, e.g. Debian's twoPhaseEulerFoam, for `run --existing`)."""
    case = Path(case).resolve()
    missing = foam_env.missing_build()
    if missing:
        raise foam_env.FoamNotBuilt(
            f"the project's OpenFOAM build is missing ({missing}): run `python3 -m pydriver setup`"
        )
    env = foam_env.run_environment()
    t0 = time.perf_counter()
    if (case / "system" / "blockMeshDict").is_file() or (case / "constant" / "polyMesh" / "blockMeshDict").is_file():
        _run([foam_env.program("blockMesh")], case, "log.blockMesh", env)
    name = solver or foam_env.SOLVER
    solver = foam_env.program(name)
    ours = name == foam_env.SOLVER  # granularFoam: its status file says what happened
    extra: list[str] = []
    kill_after = None
    if ours:
        from pydriver.foam import read as foam_read

        (case / foam_read.STATUS).unlink(missing_ok=True)  # an earlier run's
        if time_limit:
            extra = ["-wallBudget", f"{time_limit:.17g}"]
            kill_after = time_limit + max(5.0, 0.05 * time_limit)
    if show_progress is None:
        show_progress = sys.stderr.isatty()
    bar = None
    progress = None
    if show_progress:
        from rich.progress import Progress

        bar = Progress(transient=True)
        bar.start()
        task = bar.add_task(f"{name} {case.name}", total=1.0)

        def progress(fraction: float, residual: float) -> None:
            bar.update(task, completed=min(fraction, 1.0), description=f"{name} residual {residual:.2e}")

    log = case / f"log.{name}"
    status = None
    program = name if processes <= 1 else f"mpirun {name}"
    try:
        if processes > 1:
            _run([foam_env.program("decomposePar"), "-force"], case, "log.decomposePar", env)
        try:
            if processes > 1:
                wall = _run(
                    [
                        "mpirun",
                        "-np",
                        str(processes),
                        "--allow-run-as-root",
                        "--oversubscribe",
                        solver,
                        "-parallel",
                        *extra,
                    ],
                    case,
                    log.name,
                    env,
                    progress,
                    end_time,
                    time_limit,
                    kill_after,
                )
            else:
                wall = _run([solver, *extra], case, log.name, env, progress, end_time, time_limit, kill_after)
        except FoamRunError as exc:
            if ours:
                exc.status = _status_after(case, program, log, rc_ok=False)
                if exc.status is None:
                    raise FoamRunError(
                        exc.program,
                        exc.log,
                        exc.tail,
                        f"{exc.summary}; it wrote no "
                        f"postProcessing/granularFoam/status.json (it stopped before its start, "
                        f"or was built before that file: then rerun `python3 -m pydriver setup`)",
                    ) from None
            raise
        if ours:
            status = _status_after(case, program, log, rc_ok=True)
            if status is not None and status["endReason"] == "wallBudget":  # rc_ok: never None (StaleBuild)
                raise FoamRunError(program, log, _tail(log, 5), _budget_summary(time_limit), status)
        if processes > 1:
            _run([foam_env.program("reconstructPar"), "-latestTime"], case, "log.reconstructPar", env)
    finally:
        if bar is not None:
            bar.stop()
    if vtk:
        _run([foam_env.program("foamToVTK"), "-latestTime"], case, "log.foamToVTK", env)
    if sample:
        _run(
            [foam_env.program("postProcess"), "-dict", "system/sample", "-fields", "(alpha U Theta)", "-latestTime"],
            case,
            "log.sample",
            env,
        )
    (case / f"{case.name}.foam").touch()
    steady = status["steady"] if status else None
    message = status["message"] if status else ""
    return RunResult(case, steady, wall, time.perf_counter() - t0, message, log, status)
