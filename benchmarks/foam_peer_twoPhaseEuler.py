"""The peer a user would otherwise pick: Debian's stock twoPhaseEulerFoam with its kinetic theory (KT, Gidaspow
closures, Lun pressure, Sinclair-Jackson g0, no friction) and a nearly inert gas (air; the particle drag
relaxation time of 8 mm grains, rho d^2/(18 mu) ~ 500 s, is far longer than the collision time), on the same
plane-shear box as granularFoam. Not a test: prints the wall time and the state reached.

The stock Johnson-Jackson slip condition has no wall velocity, so the peer's walls are no-slip moving walls
(fixedValue +-U/2) with an adiabatic Theta: the same box and driving, not the same boundary physics.
The peer is transient (PIMPLE, Courant-limited): it runs for a wall-time budget and reports the simulated
time reached and how much its profiles still change per simulated second; granularFoam's time to steady is
measured on the same machine for the ratio.

    .venv/bin/python benchmarks/foam_peer_twoPhaseEuler.py plane-shear [--cells 20] [--budget 120]

Homogeneous cooling (phi 0.3, the cooling default before the one scene model) is a state both solvers reach:
one 8 mm cell, closed (the peer's faces are walls, granularFoam's empty), uniform alpha 0.3 at rest,
T0 = 1e-4, e = 0.9, the same 4000 time steps over 100 initial collision times, the same three outer passes per step
and the Theta equation solved to round-off by both; the air's viscosity is 1e-12 so that drag takes no energy
(Haff's law holds for both). Each T_end is checked against Haff's law with that solver's own dissipation
coefficient (the stock one lacks GD's (1 + 3c*/32)); best of --repeats alternating runs, wall and CPU time of
the solver process (start-up included; CPU time is the steadier figure on a shared machine).

    .venv/bin/python benchmarks/foam_peer_twoPhaseEuler.py cooling [--repeats 3]
"""

from __future__ import annotations

import argparse
import math
import resource
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

from pydriver.foam import case_writer, scenes
from pydriver.foam import command as run_cli
from pydriver.foam import env as foam_env
from pydriver.foam.read import read_internal_field
from pydriver.theory import closures

HEADER = "FoamFile {{ version 2.0; format ascii; class {cls}; object {obj}; }}\n"


# Shared by both scenes: the stock solver's schemes, phases and particle thermo
FV_SCHEMES = """ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes
{
    default none;
    "div\\(phi,alpha.*\\)" Gauss vanLeer;
    "div\\(phir,alpha.*\\)" Gauss vanLeer;
    "div\\(alphaRhoPhi.*,U.*\\)" Gauss limitedLinearV 1;
    "div\\(phi.*,U.*\\)" Gauss limitedLinearV 1;
    "div\\(alphaRhoPhi.*,(h|e).*\\)" Gauss limitedLinear 1;
    "div\\(alphaRhoPhi.*,K.*\\)" Gauss limitedLinear 1;
    "div\\(alphaPhi.*,p\\)" Gauss limitedLinear 1;
    div(alphaRhoPhi.particles,Theta.particles) Gauss limitedLinear 1;
    div((((alpha.air*thermo:rho.air)*nuEff.air)*dev2(T(grad(U.air))))) Gauss linear;
    div((((thermo:rho.particles*nut.particles)*dev2(T(grad(U.particles))))+(((thermo:rho.particles*lambda.particles)*div(phi.particles))*I))) Gauss linear;
}
laplacianSchemes { default Gauss linear corrected; bounded Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; bounded corrected; }
"""  # noqa: E501  (the particles' stress term is one key of OpenFOAM's: it cannot be broken)
PHASE_PROPERTIES = """phases (particles air);
particles {{ diameterModel constant; constantCoeffs {{ d {d}; }} alphaMax 0.636; residualAlpha 1e-6; }}
air {{ diameterModel constant; constantCoeffs {{ d 1; }} residualAlpha 0; }}
blending {{ default {{ type none; continuousPhase air; }} }}
sigma ((particles and air) 0);
aspectRatio ();
drag ((particles in air) {{ type GidaspowErgunWenYu; residualRe 1e-3; swarmCorrection {{ type none; }} }});
virtualMass ();
heatTransfer ((particles in air) {{ type RanzMarshall; residualAlpha 1e-3; }});
lift (); phaseTransfer (); wallLubrication (); turbulentDispersion ();
pMin 10000;
"""
PARTICLE_THERMO = """thermoType {{ type heRhoThermo; mixture pureMixture;
transport const; thermo hConst; equationOfState rhoConst; specie specie; energy sensibleInternalEnergy; }}
mixture {{ specie {{ molWeight 100; }} equationOfState {{ rho {rho}; }}
thermodynamics {{ Cp 6000; Hf 0; }} transport {{ mu 0; Pr 1; }} }}
"""


def _w(case: Path, rel: str, text: str, cls: str = "dictionary") -> None:
    path = case / rel
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(HEADER.format(cls=cls, obj=path.name) + text)


def _field(case, name, dims, internal, walls_bottom, walls_top, cls="volScalarField"):
    _w(
        case,
        f"0/{name}",
        f"""dimensions {dims};
internalField {internal};
boundaryField
{{
    bottom {{ {walls_bottom} }}
    top {{ {walls_top} }}
    left {{ type cyclic; }}
    right {{ type cyclic; }}
    frontAndBack {{ type empty; }}
}}
""",
        cls,
    )


def write_peer(case: Path, p: dict, end_time: float) -> None:
    U = p["U"]
    # the same mesh as our solver's plane-shear case, so the peer solves the identical geometry
    case_writer._write(case / "system" / "blockMeshDict", case_writer._plane_mesh(p))
    _w(
        case,
        "system/controlDict",
        f"""application twoPhaseEulerFoam; startFrom startTime; startTime 0;
stopAt endTime; endTime {end_time}; deltaT 1e-4; writeControl runTime; writeInterval {end_time};
purgeWrite 0; writeFormat ascii; writePrecision 10; writeCompression off; timeFormat general;
timePrecision 8; runTimeModifiable no; adjustTimeStep yes; maxCo 0.5; maxDeltaT 0.01;
""",
    )
    _w(case, "system/fvSchemes", FV_SCHEMES)
    _w(
        case,
        "system/fvSolution",
        """solvers
{
    "alpha.*" { nAlphaCorr 1; nAlphaSubCycles 2; smoothLimiter 0.1; implicitPhasePressure yes;
                solver smoothSolver; smoother symGaussSeidel; tolerance 1e-9; relTol 0; minIter 1; }
    p_rgh { solver GAMG; smoother DIC; tolerance 1e-8; relTol 0; }
    p_rghFinal { $p_rgh; relTol 0; }
    "U.*" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-7; relTol 0; minIter 1; }
    "(h|e).*" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-6; relTol 0; minIter 1; }
    "Theta.*" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-8; relTol 0; minIter 1; }
}
PIMPLE { nOuterCorrectors 3; nCorrectors 1; nNonOrthogonalCorrectors 0; pRefCell 0; pRefValue 1e5; }
relaxationFactors { equations { ".*" 1; } }
""",
    )
    _w(case, "constant/g", "dimensions [0 1 -2 0 0 0 0]; value (0 0 0);\n", "uniformDimensionedVectorField")
    _w(case, "constant/phaseProperties", PHASE_PROPERTIES.format(d=p["d"]))
    _w(
        case,
        "constant/thermophysicalProperties.air",
        """thermoType { type heRhoThermo; mixture pureMixture;
transport const; thermo hConst; equationOfState perfectGas; specie specie; energy sensibleInternalEnergy; }
mixture { specie { molWeight 28.9; } thermodynamics { Cp 1007; Hf 0; } transport { mu 1.84e-05; Pr 0.7; } }
""",
    )
    _w(case, "constant/thermophysicalProperties.particles", PARTICLE_THERMO.format(rho=p["rho"]))
    _w(case, "constant/turbulenceProperties.air", "simulationType laminar;\n")
    _w(
        case,
        "constant/turbulenceProperties.particles",
        f"""simulationType RAS;
RAS
{{
    RASModel kineticTheory; turbulence on; printCoeffs on;
    kineticTheoryCoeffs
    {{
        equilibrium off; e {p["e"]}; alphaMax 0.636; alphaMinFriction 0.635; residualAlpha 1e-4;
        viscosityModel Gidaspow; conductivityModel Gidaspow; granularPressureModel Lun;
        frictionalStressModel JohnsonJackson; radialModel SinclairJackson;
        JohnsonJacksonCoeffs {{ Fr 0; eta 2; p 5; phi 28.5; alphaDeltaMin 0.05; }}
    }}
}}
""",
    )
    a = p["phi_mean"]
    calc = "type calculated; value $internalField;"
    _field(case, "alpha.particles", "[0 0 0 0 0 0 0]", f"uniform {a}", "type zeroGradient;", "type zeroGradient;")
    _field(case, "alpha.air", "[0 0 0 0 0 0 0]", f"uniform {1 - a}", "type zeroGradient;", "type zeroGradient;")
    for phase in ("particles", "air"):
        _field(
            case,
            f"U.{phase}",
            "[0 1 -1 0 0 0 0]",
            "uniform (0 0 0)",
            f"type fixedValue; value uniform ({-U / 2} 0 0);",
            f"type fixedValue; value uniform ({U / 2} 0 0);",
            "volVectorField",
        )
        _field(case, f"T.{phase}", "[0 0 0 1 0 0 0]", "uniform 300", "type zeroGradient;", "type zeroGradient;")
        _field(case, f"alphat.{phase}", "[1 -1 -1 0 0 0 0]", "uniform 0", calc, calc)
    _field(case, "nut.particles", "[0 2 -1 0 0 0 0]", "uniform 0", calc, calc)
    _field(
        case, "Theta.particles", "[0 2 -2 0 0 0 0]", f"uniform {p['T0']}", "type zeroGradient;", "type zeroGradient;"
    )
    _field(case, "p", "[1 -1 -2 0 0 0 0]", "uniform 1e5", calc, calc)
    _field(
        case,
        "p_rgh",
        "[1 -1 -2 0 0 0 0]",
        "uniform 1e5",
        "type fixedFluxPressure; value $internalField;",
        "type fixedFluxPressure; value $internalField;",
    )


def write_peer_cooling(case: Path, p: dict) -> None:
    """The stock solver's homogeneous cooling: granularFoam's one cell, faces as walls, fluids at rest."""
    dt = p["end_time"] / int(p["steps"])
    _w(
        case,
        "system/blockMeshDict",
        f"""scale {p["d"]};
vertices ((0 0 0) (1 0 0) (1 1 0) (0 1 0) (0 0 1) (1 0 1) (1 1 1) (0 1 1));
blocks (hex (0 1 2 3 4 5 6 7) (1 1 1) simpleGrading (1 1 1));
boundary ( walls {{ type wall; faces ((0 3 2 1) (4 5 6 7) (0 1 5 4) (2 3 7 6) (0 4 7 3) (1 2 6 5)); }} );
""",
    )
    _w(
        case,
        "system/controlDict",
        f"""application twoPhaseEulerFoam; startFrom startTime; startTime 0;
stopAt endTime; endTime {p["end_time"]!r}; deltaT {dt!r}; writeControl timeStep; writeInterval {p["steps"]};
purgeWrite 0; writeFormat ascii; writePrecision 17; writeCompression off; timeFormat general;
timePrecision 12; runTimeModifiable no; adjustTimeStep no;
""",
    )
    _w(case, "system/fvSchemes", FV_SCHEMES)
    _w(
        case,
        "system/fvSolution",
        """solvers
{
    "alpha.*" { nAlphaCorr 1; nAlphaSubCycles 1; smoothLimiter 0.1; implicitPhasePressure yes;
                solver smoothSolver; smoother symGaussSeidel; tolerance 1e-9; relTol 0; minIter 1; }
    p_rgh { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-8; relTol 0; }
    p_rghFinal { $p_rgh; relTol 0; }
    "U.*" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-7; relTol 0; minIter 1; }
    "(h|e).*" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-6; relTol 0; minIter 1; }
    // one cell, no internal faces: one sweep is the exact solve, as granularFoam's diagonal Theta solver
    "Theta.*" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-14; relTol 0; minIter 1; maxIter 1; }
}
PIMPLE { nOuterCorrectors 3; nCorrectors 1; nNonOrthogonalCorrectors 0; pRefCell 0; pRefValue 1e5; }
relaxationFactors { equations { ".*" 1; } }
""",
    )
    _w(case, "constant/g", "dimensions [0 1 -2 0 0 0 0]; value (0 0 0);\n", "uniformDimensionedVectorField")
    _w(case, "constant/phaseProperties", PHASE_PROPERTIES.format(d=p["d"]))
    _w(
        case,
        "constant/thermophysicalProperties.air",
        """thermoType { type heRhoThermo; mixture pureMixture;
transport const; thermo hConst; equationOfState perfectGas; specie specie; energy sensibleInternalEnergy; }
mixture { specie { molWeight 28.9; } thermodynamics { Cp 1007; Hf 0; } transport { mu 1e-12; Pr 0.7; } }
""",
    )
    _w(case, "constant/thermophysicalProperties.particles", PARTICLE_THERMO.format(rho=p["rho"]))
    _w(case, "constant/turbulenceProperties.air", "simulationType laminar;\n")
    _w(
        case,
        "constant/turbulenceProperties.particles",
        f"""simulationType RAS;
RAS
{{
    RASModel kineticTheory; turbulence on; printCoeffs on;
    kineticTheoryCoeffs
    {{
        equilibrium off; e {p["e"]}; alphaMax 0.636; alphaMinFriction 0.635; residualAlpha 1e-4;
        viscosityModel Gidaspow; conductivityModel Gidaspow; granularPressureModel Lun;
        frictionalStressModel JohnsonJackson; radialModel CarnahanStarling;
        JohnsonJacksonCoeffs {{ Fr 0; eta 2; p 5; phi 28.5; alphaDeltaMin 0.05; }}
    }}
}}
""",
    )
    a = p["phi"]

    def field(name: str, dims: str, internal: str, wall: str, cls: str = "volScalarField") -> None:
        _w(
            case,
            f"0/{name}",
            f"dimensions {dims};\ninternalField {internal};\nboundaryField {{ walls {{ {wall} }} }}\n",
            cls,
        )

    calc = "type calculated; value $internalField;"
    field("alpha.particles", "[0 0 0 0 0 0 0]", f"uniform {a}", "type zeroGradient;")
    field("alpha.air", "[0 0 0 0 0 0 0]", f"uniform {1 - a}", "type zeroGradient;")
    for phase in ("particles", "air"):
        field(f"U.{phase}", "[0 1 -1 0 0 0 0]", "uniform (0 0 0)", "type noSlip;", "volVectorField")
        field(f"T.{phase}", "[0 0 0 1 0 0 0]", "uniform 300", "type zeroGradient;")
        field(f"alphat.{phase}", "[1 -1 -1 0 0 0 0]", "uniform 0", calc)
    field("nut.particles", "[0 2 -1 0 0 0 0]", "uniform 0", calc)
    field("Theta.particles", "[0 2 -2 0 0 0 0]", f"uniform {p['T0']!r}", "type zeroGradient;")
    field("p", "[1 -1 -2 0 0 0 0]", "uniform 1e5", calc)
    field("p_rgh", "[1 -1 -2 0 0 0 0]", "uniform 1e5", "type fixedFluxPressure; value $internalField;")


def _timed(program: str, case: Path, env: dict) -> tuple[float, float]:
    """(wall, CPU) seconds of one run of `program` in `case`; CPU = user + system of the child."""
    for old in case.iterdir():
        if old.is_dir() and old.name not in ("0", "constant", "system") and old.name[0].isdigit():
            shutil.rmtree(old)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run([program], cwd=case, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise SystemExit(f"{program} failed in {case}:\n{(proc.stdout + proc.stderr)[-2000:]}")
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def _haff(T0: float, rate: float, t: float) -> float:
    """T(t) of dT/dt = -rate T^1.5: T0 / (1 + rate sqrt(T0) t / 2)^2."""
    return T0 / (1.0 + 0.5 * rate * math.sqrt(T0) * t) ** 2


def cooling(repeats: int) -> int:
    p = scenes.resolve("cooling", "kt", {"phi": 0.3, "g0_form": "carnahan-starling"})  # pydriver run's old default phi
    env = foam_env.run_environment()
    mat = closures.Granular(d=p["d"], rho=p["rho"], e=p["e"], g0_form="carnahan-starling")
    # (3/2) rho phi dT/dt = -Gamma: ours with GD's Gamma, the stock one with 12 (1-e^2) phi^2 rho g0 T^1.5/(d sqrt(pi))
    rate_ours = float(closures.transport(p["phi"], 1.0, mat).dissipation_kt) / (1.5 * p["rho"] * p["phi"])
    rate_peer = (
        8.0
        * (1 - p["e"] ** 2)
        * p["phi"]
        * float(closures.g0(p["phi"], "carnahan-starling"))
        / (p["d"] * math.sqrt(math.pi))
    )
    with tempfile.TemporaryDirectory() as tmp:
        ours = case_writer.write_case(p, Path(tmp) / "ours")
        peer = Path(tmp) / "peer"
        write_peer_cooling(peer, p)
        for case in (ours, peer):
            subprocess.run(["blockMesh"], cwd=case, env=env, capture_output=True, check=True)
        runs: dict[str, list[tuple[float, float]]] = {"granularFoam": [], "twoPhaseEulerFoam": []}
        for _ in range(repeats):  # alternating: a busy spell of the shared machine hits both
            runs["granularFoam"].append(_timed(foam_env.program("granularFoam"), ours, env))
            runs["twoPhaseEulerFoam"].append(_timed("twoPhaseEulerFoam", peer, env))
        wall = {k: min(w for w, _ in v) for k, v in runs.items()}
        cpu = {k: min(c for _, c in v) for k, v in runs.items()}
        end = [d.name for d in ours.iterdir() if d.is_dir() and d.name[0].isdigit() and d.name != "0"]
        t_ours = float(read_internal_field(ours, max(end, key=float), "Theta")[0])
        end = [d.name for d in peer.iterdir() if d.is_dir() and d.name[0].isdigit() and d.name != "0"]
        t_peer = float(read_internal_field(peer, max(end, key=float), "Theta.particles")[0])
    haff_ours = _haff(p["T0"], rate_ours, p["end_time"])
    haff_peer = _haff(p["T0"], rate_peer, p["end_time"])
    print(
        f"homogeneous cooling, one cell, phi {p['phi']}, e {p['e']}, T0 {p['T0']}, {p['steps']} steps to "
        f"t = {p['end_time']:.4g} s (100 t_E0); best of {repeats} alternating runs (shared machine)"
    )
    for name, label, t_end, haff in (
        ("granularFoam", "granularFoam (KT, GD)", t_ours, haff_ours),
        ("twoPhaseEulerFoam", "twoPhaseEulerFoam (stock KT)", t_peer, haff_peer),
    ):
        print(
            f"  {label:29s} {wall[name]:7.2f} s wall {cpu[name]:7.2f} s CPU   T_end {t_end:.6e}  "
            f"Haff {haff:.6e}  rel. error {abs(t_end / haff - 1):.1e}"
        )
    print(
        f"  ratio twoPhaseEulerFoam / granularFoam: {wall['twoPhaseEulerFoam'] / wall['granularFoam']:.1f}x wall, "
        f"{cpu['twoPhaseEulerFoam'] / cpu['granularFoam']:.1f}x CPU"
    )
    return 0


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("scene", nargs="?", choices=("cooling", "plane-shear"), default="cooling")
    ap.add_argument("--repeats", type=int, default=3, help="cooling: alternating runs of each solver")
    ap.add_argument("--cells", type=int, default=20)
    ap.add_argument("--budget", type=float, default=120.0, help="wall-time budget of the peer, s")
    ap.add_argument("--end-time", type=float, default=300.0, help="simulated time the peer is asked for, s")
    ap.add_argument("--keep", default=None, help="keep the peer case here")
    args = ap.parse_args()
    if args.scene == "cooling":
        return cooling(args.repeats)
    p = scenes.resolve("plane-shear", "kt", {"cells": args.cells})
    env = foam_env.run_environment()
    with tempfile.TemporaryDirectory() as tmp:
        ours = run_cli.run_scene("plane-shear", "kt", {"cells": args.cells}, Path(tmp) / "ours", show_progress=False)
        case = Path(args.keep) if args.keep else Path(tmp) / "peer"
        shutil.rmtree(case, ignore_errors=True)
        write_peer(case, p, args.end_time)
        subprocess.run(["blockMesh"], cwd=case, env=env, capture_output=True, check=True)
        log = open(case / "log.twoPhaseEulerFoam", "w")
        t0 = time.perf_counter()
        proc = subprocess.Popen(["twoPhaseEulerFoam"], cwd=case, env=env, stdout=log, stderr=subprocess.STDOUT)
        try:
            proc.wait(timeout=args.budget)
            finished = True
        except subprocess.TimeoutExpired:
            proc.terminate()
            proc.wait()
            finished = False
        wall = time.perf_counter() - t0
        log.close()
        text = (case / "log.twoPhaseEulerFoam").read_text(errors="replace")
        times = [float(line.split("=")[1]) for line in text.splitlines() if line.startswith("Time = ")]
        t_sim = times[-1] if times else 0.0
        failed = "FOAM FATAL" in text
    print(
        f"granularFoam (KT, {args.cells} cells): steady in {ours['wall_s']:.2f} s wall, phi_core {ours['phi_core']:.4f}"
    )
    state = (
        "failed: " + text[text.index("FOAM FATAL") :][:300]
        if failed
        else ("finished" if finished else "stopped at the budget")
    )
    print(
        f"twoPhaseEulerFoam (stock KT, {args.cells} cells): {state}; {wall:.1f} s wall for {t_sim:.3f} s "
        f"simulated ({len(times)} time steps)"
    )
    if t_sim > 0 and not failed:
        # the physical relaxation of plane shear takes O(100 s) (granularFoam's unaccelerated pseudo-time,
        # and the paper's DEM: ~60-100 s): lower bound of the peer's wall time to steady
        need = 100.0
        est = wall / t_sim * need
        print(
            f"peer wall time for {need:.0f} s of simulated shear (extrapolated): {est:.0f} s; "
            f"ratio to granularFoam's time to steady >= {est / ours['wall_s']:.0f}x"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
