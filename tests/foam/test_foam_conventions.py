"""granularFoam keeps OpenFOAM's conventions where a user's tools rely on them (issue 23).

Independent answers: the stock solvers' log layout (each step opens with its "Time = t" line, then the
linear solvers' lines: foamLog and PyFoam's log analysers file a residual under the last "Time =" line
before it), the solver's own log (series.dat carries the residual of the step it shows, the log's line
of that step), and OpenFOAM's stock `residualControl` spelling, which must stop the run where the
equivalent `steadyTolerance` does."""

from __future__ import annotations

import re

import numpy as np
import pytest

from pydriver.foam import case_writer, scenes
from pydriver.foam import command as run_cli
from pydriver.foam import read as foam_read
from pydriver.foam import run as foam_run

pytestmark = pytest.mark.openfoam


def _steps(log: str) -> list[list[str]]:
    """The log cut at its "Time =" lines: the lines of each step (each try of a step), the line itself first."""
    steps: list[list[str]] = []
    for line in log.splitlines():
        if line.startswith("Time = "):
            steps.append([line])
        elif steps:
            steps[-1].append(line)
    return steps


@pytest.fixture(scope="module")
def plane_case(tmp_path_factory):
    """A 10-cell MKT plane shear run to its steady state (adaptive pseudo-time step, Aitken jumps)."""
    case = tmp_path_factory.mktemp("plane") / "case"
    run_cli.run_scene("plane-shear", "mkt", {"cells": 10}, case, show_progress=False)
    return case


def _simple_case(tmp_path):
    return case_writer.write_case(scenes.resolve("simple-shear", "mkt", {}), tmp_path / "case")


def test_each_step_opens_with_its_time_line(plane_case):
    """The first solver line of the run follows a "Time =" line, and every step's lines (its linear solves and
    its residual line) come after its own "Time = t" (before, "Time = t" closed the step: foamLog put every
    residual on the step before)."""
    log = (plane_case / "log.granularFoam").read_text()
    first_solve = log.index("Solving for")
    assert 0 <= log.find("\nTime = ") < first_solve
    steps = _steps(log)
    assert len(steps) > 5
    for step in steps:
        assert re.fullmatch(r"Time = \S+", step[0].strip()), step[0]
        solves = [ln for ln in step if "Solving for" in ln]
        residual = [ln for ln in step if ln.startswith("residual = ")]
        rejected = [ln for ln in step if ln.startswith("REJECTED step")]
        assert solves, step[:3]
        # an accepted step has one residual line; a try taken back has none and names its own time
        assert len(residual) + len(rejected) == 1, step
        if rejected:
            assert rejected[0].split()[4].rstrip(":") == step[0].split()[2]


def test_series_carries_the_residual_of_its_step(plane_case, tmp_path):
    """series.dat's residual at time t is the log's residual of the step to t; the last row is the converged
    step (before, each row had the step before's: the first 1e300, the converged one never written)."""
    for case in (plane_case, _simple_case(tmp_path)):
        if case != plane_case:
            foam_run.run_case(case, show_progress=False)
        log = (case / "log.granularFoam").read_text()
        logged = [
            (float(s[0].split()[2]), float(ln.split()[2]))
            for s in _steps(log)
            for ln in s
            if ln.startswith("residual = ")
        ]
        series = foam_read.read_series(case)
        assert series.shape[0] == len(logged)
        np.testing.assert_allclose(series[:, 0], [t for t, _ in logged], rtol=1e-12)
        np.testing.assert_allclose(series[:, 6], [r for _, r in logged], rtol=1e-12)
        steady = re.search(r"^STEADY: residual (\S+) < steadyTolerance (\S+)", log, re.M)
        assert steady and series[-1, 6] == pytest.approx(float(steady.group(1)), rel=1e-12)
        assert series[-1, 6] < float(steady.group(2)) and series[0, 6] < 1e3


def _with_residual_control(case, block: str) -> None:
    path = case / "system" / "fvSolution"
    text = path.read_text()
    text, n = re.subn(r"steadyTolerance\s+\S+;[^\n]*", block, text)
    assert n == 1
    path.write_text(text)


def test_residual_control_stops_where_steady_tolerance_does(tmp_path):
    """`residualControl { Theta 1e-13; }` in fvSolution's granularFoam dictionary (the stock solvers' spelling)
    ends the run at the step where `steadyTolerance 1e-13` does, with the same fields."""
    ref = _simple_case(tmp_path / "ref")
    foam_run.run_case(ref, show_progress=False)
    case = _simple_case(tmp_path / "rc")
    _with_residual_control(case, "residualControl { Theta 1e-13; }")
    res = foam_run.run_case(case, show_progress=False)
    assert res.steady is True
    a, b = foam_read.read_series(ref), foam_read.read_series(case)
    assert a.shape == b.shape and np.array_equal(a, b)
    assert foam_read.latest_time(ref) == foam_read.latest_time(case)


def test_residual_control_refuses_a_field_it_does_not_test(tmp_path):
    case = _simple_case(tmp_path)
    _with_residual_control(case, "residualControl { p 1e-6; }")
    with pytest.raises(foam_run.FoamRunError) as err:
        foam_run.run_case(case, show_progress=False)
    assert "residualControl entry 'p'" in str(err.value) and "Theta, U, alpha" in str(err.value)
