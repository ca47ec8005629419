"""Cost per time step of MKTkineticTheory (libtwoPhaseMKT.so) against the stock kineticTheory, in Debian's
twoPhaseEulerFoam on Debian's own fluidisedBed tutorial (6000 cells, dt 2e-4 s, from its initial bed).

Per step = (ExecutionTime at the last step - at the first step) / (steps - 1), from the solver's log: CPU
seconds of the solver process (OpenFOAM's ExecutionTime), mesh reading and start-up left out. The variants run
alternately, best of --repeats each: the machine may be shared, and the best run is the one least disturbed.
Not a test.

    .venv/bin/python benchmarks/twophase_mkt_cost.py [--steps 50] [--repeats 3]
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

from pydriver import setup_env
from pydriver.foam import env as foam_env

TUTORIAL = setup_env.OPENFOAM_SRC / setup_env.FLUIDISED_BED
VARIANTS: dict[str, str | None] = {
    "stock kineticTheory": None,
    "MKTkineticTheory, tc 1e-5": "tc 1e-5;",
    "MKT + Torquato + GarzoDufty": (
        "tc 1e-5; radialModel Torquato; viscosityModel GarzoDufty; conductivityModel GarzoDufty;"
    ),
}


def prepare(root: Path, name: str, coeffs: str | None, steps: int) -> Path:
    case = root / re.sub(r"\W+", "_", name)
    shutil.copytree(TUTORIAL, case)
    ctrl = case / "system/controlDict"
    text = ctrl.read_text()
    dt = float(re.search(r"^deltaT\s+(\S+);", text, re.M).group(1))
    for key, value in (("endTime", f"{steps * dt:.10g}"), ("writeControl", "timeStep"), ("writeInterval", str(steps))):
        text = re.sub(rf"^{key}\s+.*;", f"{key} {value};", text, flags=re.M)
    text = text[: text.index("functions")]  # the tutorial's fieldAverage: the same for both, left out
    if coeffs is not None:
        text += 'libs ("libtwoPhaseMKT.so");\n'
        turb = case / "constant/turbulenceProperties.particles"
        t = turb.read_text().replace("RASModel kineticTheory;", "RASModel MKTkineticTheory;")
        t = t.replace(
            "    phasePressureCoeffs",
            f"    MKTkineticTheoryCoeffs {{ $kineticTheoryCoeffs; {coeffs} }}\n    phasePressureCoeffs",
        )
        turb.write_text(t)
    ctrl.write_text(text)
    subprocess.run(["blockMesh"], cwd=case, env=foam_env.run_environment(), capture_output=True, check=True)
    return case


def seconds_per_step(case: Path) -> float:
    for old in case.iterdir():
        if old.is_dir() and re.fullmatch(r"[0-9.e-]+", old.name) and old.name != "0":
            shutil.rmtree(old)
    proc = subprocess.run(
        ["twoPhaseEulerFoam"], cwd=case, env=foam_env.run_environment(), capture_output=True, text=True
    )
    if proc.returncode != 0:
        raise SystemExit(f"twoPhaseEulerFoam failed in {case}:\n{proc.stdout[-2000:]}{proc.stderr[-2000:]}")
    times = [float(x) for x in re.findall(r"^ExecutionTime = (\S+) s", proc.stdout, re.M)]
    return (times[-1] - times[0]) / (len(times) - 1)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=50)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    if args.steps < 3 or args.repeats < 1:
        raise SystemExit("--steps must be >= 3 and --repeats >= 1")
    missing = [str(p) for p in (TUTORIAL, foam_env.LIBBIN / "libtwoPhaseMKT.so") if not p.exists()]
    if missing:
        raise SystemExit(f"missing {', '.join(missing)}: run `python3 -m pydriver setup`")
    with tempfile.TemporaryDirectory(prefix="twophase_mkt_cost_") as tmp:
        cases = {name: prepare(Path(tmp), name, coeffs, args.steps) for name, coeffs in VARIANTS.items()}
        best = {name: float("inf") for name in cases}
        for _ in range(args.repeats):  # alternating, so a busy spell of the shared machine hits every variant
            for name, case in cases.items():
                best[name] = min(best[name], seconds_per_step(case))
    base = best["stock kineticTheory"]
    print(
        f"fluidisedBed tutorial, 6000 cells, {args.steps} steps, best of {args.repeats} alternating runs "
        f"(shared machine: the best run is the least disturbed)"
    )
    for name, sec in best.items():
        print(f"  {name:32s} {1e3 * sec:8.2f} ms CPU/step   ratio to stock {sec / base:6.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
