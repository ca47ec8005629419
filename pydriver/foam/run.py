"""Runs a written granularFoam case: blockMesh, the solver (serial, or decomposePar + mpirun + reconstructPar),
foamToVTK and the y-profile sampling; keeps every log in the case; on failure raises FoamRunError with the
tail of the failing log. Progress of long runs is shown with rich (the solver's pseudo-time and residual).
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
    killed it) with the log's path; .tail: the log's FATAL ERROR block or last lines, for the details."""

    def __init__(self, program: str, log: Path, tail: str, summary: str | None = None):
        self.program, self.log, self.tail = program, log, tail
        self.summary = summary if summary is not None else _summary(tail)
        super().__init__(f"{program} failed: {self.summary} (log: {log})")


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
            for follow in lines[i + 1:i + 30]:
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
        what = {"SIGFPE": "floating-point exception", "SIGSEGV": "segmentation fault",
                "SIGKILL": "killed", "SIGXFSZ": "file size limit exceeded"}.get(name, "signal")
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
    steady: bool | None        # None: the case has no steady-state control (cooling)
    wall_s: float              # wall time of the solver alone
    total_s: float             # wall time of every program together
    message: str               # the solver's STEADY / NOT STEADY line, or ""
    log: Path


def _tail(log: Path, n: int = 25) -> str:
    lines = _log_lines(log)
    if not lines:
        return "(no log)"
    # OpenFOAM's FATAL ERROR block is what a user needs: show it whole when present
    for i, line in enumerate(lines):
        if "FOAM FATAL" in line:
            return "\n".join(lines[i:i + 20])
    return "\n".join(lines[-n:])


def _run(cmd: list[str], case: Path, log_name: str, env: dict[str, str], progress=None,
         end_time: float | None = None, time_limit: float | None = None) -> float:
    log = case / log_name
    env = {**env, "PWD": str(case)}  # OpenFOAM compares PWD with its cwd and warns at every path lookup
    start = time.perf_counter()
    with open(log, "w") as out:
        proc = subprocess.Popen(cmd, cwd=case, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True, bufsize=1)
        assert proc.stdout is not None
        # every run has a wall-time budget: past it the program is stopped and the case reported as such
        timer = threading.Timer(time_limit, proc.kill) if time_limit else None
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
        raise FoamRunError(name, log, _tail(log, 5), f"stopped at its wall-time budget of {time_limit:g} s "
                                                     f"(raise max_wall_s to allow a longer run)")
    if rc != 0:
        raise FoamRunError(name, log, _tail(log), _summary("\n".join(_log_lines(log)), rc))
    return wall


def run_case(case: str | Path, processes: int = 1, vtk: bool = True, sample: bool = False,
             end_time: float | None = None, show_progress: bool | None = None,
             time_limit: float | None = None, solver: str | None = None) -> RunResult:
    """Mesh (when the case has a blockMeshDict), solve and post-process `case`; `solver` defaults to granularFoam
    (a case folder's own controlDict `application`, e.g. Debian's twoPhaseEulerFoam, for `run --existing`)."""
    case = Path(case).resolve()
    missing = foam_env.missing_build()
    if missing:
        raise foam_env.FoamNotBuilt(f"the project's OpenFOAM build is missing ({missing}): "
                                    f"run `python3 -m pydriver setup`")
    env = foam_env.run_environment()
    t0 = time.perf_counter()
    if (case / "system" / "blockMeshDict").is_file() or (case / "constant" / "polyMesh" / "blockMeshDict").is_file():
        _run([foam_env.program("blockMesh")], case, "log.blockMesh", env)
    name = solver or foam_env.SOLVER
    solver = foam_env.program(name)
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
    try:
        if processes > 1:
            _run([foam_env.program("decomposePar"), "-force"], case, "log.decomposePar", env)
            wall = _run(["mpirun", "-np", str(processes), "--allow-run-as-root", "--oversubscribe",
                         solver, "-parallel"], case, f"log.{name}", env, progress, end_time, time_limit)
            _run([foam_env.program("reconstructPar"), "-latestTime"], case, "log.reconstructPar", env)
        else:
            wall = _run([solver], case, f"log.{name}", env, progress, end_time, time_limit)
    finally:
        if bar is not None:
            bar.stop()
    if vtk:
        _run([foam_env.program("foamToVTK"), "-latestTime"], case, "log.foamToVTK", env)
    if sample:
        _run([foam_env.program("postProcess"), "-dict", "system/sample", "-fields", "(alpha U Theta)", "-latestTime"], case, "log.sample", env)
    (case / f"{case.name}.foam").touch()
    log = case / f"log.{name}"
    text = log.read_text(errors="replace")
    steady: bool | None = None
    message = ""
    for line in text.splitlines():
        if line.startswith("STEADY"):
            steady, message = True, line
        elif line.startswith("NOT STEADY"):
            steady, message = False, line
    return RunResult(case, steady, wall, time.perf_counter() - t0, message, log)
