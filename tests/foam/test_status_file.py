"""granularFoam's status file (postProcessing/granularFoam/status.json, docs/solver.md "The status file") says
what its log says, for a converged plane shear, a run stopped at its wall-time budget, the MKT thermal runaway
of simple shear at a small k*, a run that rests on a limit, and a FatalError on a bad entry; the driver takes
its facts from the file (a case without one is refused in one line), and the wall slip is the x component of
the bottom patch's U, uniform or not.

The log is read here the way a person reads it (each step opens with "Time = t"; an accepted step has one
"residual = " line, a step taken back one "REJECTED step" line; BOUNDING lines belong to the try they are in,
LIMITS lines to accepted steps), independently of the solver's counters.
"""

from __future__ import annotations

import json
import re
import subprocess

import pytest

from pydriver.foam import case_writer, scenes
from pydriver.foam import command as run_cli
from pydriver.foam import env as foam_env
from pydriver.foam import read as foam_read
from pydriver.foam import run as foam_run

pytestmark = pytest.mark.openfoam

FATAL_REASONS = {"THERMAL RUNAWAY": "runaway", "DIVERGED": "diverged", "NO CONVERGENCE": "noConvergence"}


def _log_facts(log) -> dict:
    """What the log says: the status file's facts, read from the lines a person reads."""
    lines = log.read_text(errors="replace").splitlines()
    bounded = rejected = accepted = 0
    limits = []
    pending = False  # a bound acted in the try being solved
    message, end_reason, steady = "", "endTime", None
    residual = None
    time_name = None
    for i, line in enumerate(lines):
        if line.startswith("Time = "):
            bounded += pending
            pending = False
            time_name = line.split("=", 1)[1].strip()
        elif line.startswith("BOUNDING"):
            pending = True
        elif line.startswith("REJECTED step"):
            rejected += 1
            pending = False
        elif line.startswith("residual = "):
            accepted += 1
            residual = float(line.split()[2])
        elif line.startswith("LIMITS at time"):
            limits.append(line.split(":", 1)[1].strip().rstrip(";"))
        elif line.startswith("STEADY"):
            message, end_reason, steady = line, "steady", True
        elif line.startswith("NOT STEADY"):
            message, steady = line, False
            end_reason = "settled" if "settled at residual" in line else "endTime"
        elif line.startswith("WALL BUDGET"):
            message, end_reason, steady = line, "wallBudget", False
        elif "FOAM FATAL" in line:
            message = lines[i + 1].strip()
            end_reason = next((r for k, r in FATAL_REASONS.items() if message.startswith(k)), "fatal")
    bounded += pending
    summary = next((ln for ln in lines if ln.startswith("LIMITS ACTED")), None)
    per_limit = None
    if summary:
        n = [int(x) for x in re.findall(r"\b(\d+)\b", summary)]
        per_limit = {
            "wallClamp": n[1],
            "kappaFloor": n[2],
            "kappaNegative": n[3],
            "wallKappaFloor": n[4],
            "ektDropped": n[5],
        }
        assert n[0] == len(limits)
    total_rejected = next((int(ln.split()[2]) for ln in lines if ln.startswith("REJECTED STEPS:")), 0)
    assert total_rejected in (0, rejected)
    return {
        "endReason": end_reason,
        "message": message,
        "steady": steady,
        "timeName": time_name,
        "residual": residual,
        "acceptedSteps": accepted,
        "rejectedSteps": rejected,
        "boundedSteps": bounded,
        "limitedSteps": len(limits),
        "lastLimits": limits[-1] if limits else None,
        "limits": per_limit,
    }


def _status(case) -> dict:
    path = case / "postProcessing" / "granularFoam" / "status.json"
    assert path.is_file(), f"granularFoam wrote no {path}"
    status = json.loads(path.read_text())
    assert status["solver"] == "granularFoam" and status["format"] == 1
    return status


def _same_as_log(case, tolerance_given: bool = True) -> dict:
    status = _status(case)
    log = _log_facts(case / "log.granularFoam")
    for key in ("endReason", "message", "acceptedSteps", "rejectedSteps", "boundedSteps", "limitedSteps", "lastLimits"):
        assert status[key] == log[key], (key, status[key], log[key])
    if log["steady"] is not None or log["endReason"] not in ("endTime", "fatal"):
        assert status["steady"] is (log["steady"] if log["steady"] is not None else False)
    if log["residual"] is not None:  # the log writes Info's precision, the controlDict's 17 digits
        assert status["residual"] == pytest.approx(log["residual"], rel=1e-12)
    if log["limits"] is not None:
        assert status["limits"] == log["limits"]
    if log["timeName"] is not None:  # the time of the last step begun
        assert status["timeName"] == log["timeName"]
        assert float(status["time"]) == pytest.approx(float(log["timeName"]), rel=1e-12)
    return status


def test_converged_plane_shear(tmp_path):
    out = run_cli.run_scene("plane-shear", "kt", {"cells": 20}, tmp_path / "run", show_progress=False)
    status = _same_as_log(tmp_path / "run")
    assert status["endReason"] == "steady" and status["steady"] is True and out["steady"] is True
    assert status["residual"] < status["steadyTolerance"] == pytest.approx(1e-8)
    assert out["message"] == status["message"] and out["end_reason"] == "steady"
    assert (out["bounded_steps"], out["rejected_steps"], out["limited_steps"], out["last_limits"]) == (
        status["boundedSteps"],
        status["rejectedSteps"],
        status["limitedSteps"],
        status["lastLimits"],
    )
    # the series' last row is the converged step
    assert foam_read.read_series(tmp_path / "run")[-1, 6] == status["residual"]


def test_wall_budget_stop(tmp_path):
    """A fine mesh from the uniform start, in steps of 0.01 shear times (the smallest allowed: far from steady
    in 2 s since the momentum predictor reaches the steady state in ~140 steps of 20), with a 2 s budget: the
    solver stops itself after the first step past it, writes that time, and says so; the driver reports the
    budget as before (the process was killed then)."""
    case = tmp_path / "run"
    with pytest.raises(foam_run.FoamRunError, match=r"stopped at its wall-time budget of 2 s") as info:
        run_cli.run_scene(
            "plane-shear",
            "kt",
            {"cells": 160, "coarse_start": "off", "deltaT": 0.01, "max_wall_s": 2},
            case,
            show_progress=False,
        )
    status = _same_as_log(case)
    assert info.value.end_reason == "wallBudget" and status["steady"] is False
    seconds = float(re.search(r"after ([0-9.]+) s of wall time", status["message"]).group(1))
    assert 2.0 <= seconds < 4.0  # written to 2 decimals
    assert (case / status["timeName"] / "U").is_file()  # the fields of the stop are written


def test_runaway_of_mkt_simple_shear_at_small_kstar(tmp_path):
    """k* = 1e3 at phi = 0.5: the theory has no steady state; the solver's FatalError is in the file, and the
    driver's reason is its message."""
    out = run_cli.run_scene(
        "simple-shear", "mkt", {"phi": 0.5, "e": 0.9, "kstar": 1e3}, tmp_path / "run", show_progress=False
    )
    status = _same_as_log(tmp_path / "run")
    assert status["endReason"] == "runaway" and status["steady"] is False
    assert status["message"].startswith("THERMAL RUNAWAY at time")
    assert out["steady"] is False
    assert out["reason"] == "thermal runaway " + status["message"][len("THERMAL RUNAWAY ") :]


def test_limit_acted(tmp_path):
    """The two-cell plane shear that rests on alpha's wall-gradient clamp (test_silent_corners.py)."""
    p = scenes.resolve("plane-shear", "kt", {"cells": 2, "wall_form": "paper", "e_wall": 0.8, "specularity": 0.3})
    case = case_writer.write_case(p, tmp_path / "case")
    with pytest.warns(UserWarning, match="limits of the solver changed the answer"):
        out = run_cli.run_existing(case, show_progress=False)
    status = _same_as_log(case)
    assert status["limitedSteps"] >= 1 and status["limits"]["wallClamp"] == status["limitedSteps"]
    assert status["lastLimits"] == "alpha wall gradient clamped on 2 faces"
    assert (out["limited_steps"], out["last_limits"]) == (status["limitedSteps"], status["lastLimits"])
    assert out["steady"] is True and out["message"] == status["message"]


def test_fatal_error_on_a_bad_entry(tmp_path):
    """A FatalIOError before the first step: the file says "fatal" with the error's message, as the log does."""
    p = scenes.resolve("simple-shear", "kt", {})
    case = case_writer.write_case(p, tmp_path / "case")
    props = case / "constant" / "granularProperties"
    props.write_text(re.sub(r"^(e\s+)[^;]+;", r"\g<1>1.5;", props.read_text(), flags=re.M))
    env = {**foam_env.run_environment(), "PWD": str(case)}
    subprocess.run([foam_env.program("blockMesh")], cwd=case, env=env, capture_output=True, check=True)
    with open(case / "log.granularFoam", "w") as log:
        rc = subprocess.run(
            [foam_env.program("granularFoam")], cwd=case, env=env, stdout=log, stderr=subprocess.STDOUT
        ).returncode
    assert rc != 0
    status = _same_as_log(case)
    assert status["endReason"] == "fatal" and status["steady"] is None and status["acceptedSteps"] == 0
    assert "entry 'e' = 1.5 is out of range" in status["message"]


def test_a_case_without_the_file_is_refused_in_one_line(tmp_path):
    """What a solver built before the file leaves: no status.json after a run that succeeded."""
    with pytest.raises(foam_run.StaleBuild) as info:
        foam_run._status_after(tmp_path, "granularFoam", tmp_path / "log.granularFoam", rc_ok=True)
    assert "\n" not in str(info.value) and "rerun `python3 -m pydriver setup`" in str(info.value)
    (tmp_path / foam_read.STATUS).parent.mkdir(parents=True)
    (tmp_path / foam_read.STATUS).write_text('{"solver": "granularFoam", "format": 0}')
    with pytest.raises(foam_run.StaleBuild, match="rerun"):
        foam_run._status_after(tmp_path, "granularFoam", tmp_path / "log.granularFoam", rc_ok=True)


def _u_file(case, bottom_value: str) -> None:
    (case / "7").mkdir(parents=True)
    (case / "7" / "U").write_text(f"""FoamFile
{{
    version     2.0;
    format      ascii;
    class       volVectorField;
    object      U;
}}
dimensions      [0 1 -1 0 0 0 0];
internalField   nonuniform List<vector> 2((-0.05 0.2 0) (0.05 0.3 0));
boundaryField
{{
    top
    {{
        type            JohnsonJacksonGranularSlip;
        value           uniform (0.09 0.5 0);
    }}
    bottom
    {{
        type            JohnsonJacksonGranularSlip;
        specularity     0.1;
        wallVelocity    (-0.1 0 0);
        value           {bottom_value};
    }}
}}
""")


@pytest.mark.parametrize(
    "value, slip",
    [
        ("uniform (-0.07 0.4 0)", 0.03),
        ("nonuniform List<vector> 1((-0.07 0.4 0))", 0.03),
        ("nonuniform List<vector> 2((-0.07 0.4 0) (-0.09 0.6 0))", 0.02),  # the face mean of x
        ("nonuniform List<vector> \n2\n(\n(-0.07 0.4 0)\n(-0.09 0.6 0)\n)\n", 0.02),
    ],
)
def test_wall_slip_takes_the_x_component(tmp_path, value, slip):
    _u_file(tmp_path, value)
    assert run_cli._wall_slip(tmp_path, {"U": 0.2}) == pytest.approx(slip, rel=1e-12)
