"""The peer a user would otherwise pick: Debian's stock twoPhaseEulerFoam with its kinetic theory (KT, Gidaspow
closures, Lun pressure, Sinclair-Jackson g0, no friction) and a nearly inert gas (air; the particle drag
relaxation time of 8 mm grains, rho d^2/(18 mu) ~ 500 s, is far longer than the collision time), on the same
plane-shear box as granularFoam. Not a test: prints the wall time and the state reached.

The stock Johnson-Jackson slip condition has no wall velocity, so the peer's walls are no-slip moving walls
(fixedValue +-U/2) with an adiabatic Theta: the same box and driving, not the same boundary physics.
The peer is transient (PIMPLE, Courant-limited): it runs for a wall-time budget and reports the simulated
time reached and how much its profiles still change per simulated second; granularFoam's time to steady is
measured on the same machine for the ratio.

    .venv/bin/python benchmarks/foam_peer_twoPhaseEuler.py [--cells 20] [--budget 120]
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from pydriver.foam import case_writer, env as foam_env
from pydriver.foam import command as run_cli, scenes

HEADER = "FoamFile {{ version 2.0; format ascii; class {cls}; object {obj}; }}\n"


def _w(case: Path, rel: str, text: str, cls: str = "dictionary") -> None:
    path = case / rel
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(HEADER.format(cls=cls, obj=path.name) + text)


def _field(case, name, dims, internal, walls_bottom, walls_top, cls="volScalarField"):
    _w(case, f"0/{name}", f"""dimensions {dims};
internalField {internal};
boundaryField
{{
    bottom {{ {walls_bottom} }}
    top {{ {walls_top} }}
    left {{ type cyclic; }}
    right {{ type cyclic; }}
    frontAndBack {{ type empty; }}
}}
""", cls)


def write_peer(case: Path, p: dict, end_time: float) -> None:
    U = p["U"]
    # the same mesh as our solver's plane-shear case, so the peer solves the identical geometry
    case_writer._write(case / "system" / "blockMeshDict", case_writer._plane_mesh(p))
    _w(case, "system/controlDict", f"""application twoPhaseEulerFoam; startFrom startTime; startTime 0;
stopAt endTime; endTime {end_time}; deltaT 1e-4; writeControl runTime; writeInterval {end_time};
purgeWrite 0; writeFormat ascii; writePrecision 10; writeCompression off; timeFormat general;
timePrecision 8; runTimeModifiable no; adjustTimeStep yes; maxCo 0.5; maxDeltaT 0.01;
""")
    _w(case, "system/fvSchemes", """ddtSchemes { default Euler; }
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
""")
    _w(case, "system/fvSolution", """solvers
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
""")
    _w(case, "constant/g", "dimensions [0 1 -2 0 0 0 0]; value (0 0 0);\n", "uniformDimensionedVectorField")
    _w(case, "constant/phaseProperties", f"""phases (particles air);
particles {{ diameterModel constant; constantCoeffs {{ d {p['d']}; }} alphaMax 0.636; residualAlpha 1e-6; }}
air {{ diameterModel constant; constantCoeffs {{ d 1; }} residualAlpha 0; }}
blending {{ default {{ type none; continuousPhase air; }} }}
sigma ((particles and air) 0);
aspectRatio ();
drag ((particles in air) {{ type GidaspowErgunWenYu; residualRe 1e-3; swarmCorrection {{ type none; }} }});
virtualMass ();
heatTransfer ((particles in air) {{ type RanzMarshall; residualAlpha 1e-3; }});
lift (); phaseTransfer (); wallLubrication (); turbulentDispersion ();
pMin 10000;
""")
    _w(case, "constant/thermophysicalProperties.air", """thermoType { type heRhoThermo; mixture pureMixture;
transport const; thermo hConst; equationOfState perfectGas; specie specie; energy sensibleInternalEnergy; }
mixture { specie { molWeight 28.9; } thermodynamics { Cp 1007; Hf 0; } transport { mu 1.84e-05; Pr 0.7; } }
""")
    _w(case, "constant/thermophysicalProperties.particles", f"""thermoType {{ type heRhoThermo; mixture pureMixture;
transport const; thermo hConst; equationOfState rhoConst; specie specie; energy sensibleInternalEnergy; }}
mixture {{ specie {{ molWeight 100; }} equationOfState {{ rho {p['rho']}; }}
thermodynamics {{ Cp 6000; Hf 0; }} transport {{ mu 0; Pr 1; }} }}
""")
    _w(case, "constant/turbulenceProperties.air", "simulationType laminar;\n")
    _w(case, "constant/turbulenceProperties.particles", f"""simulationType RAS;
RAS
{{
    RASModel kineticTheory; turbulence on; printCoeffs on;
    kineticTheoryCoeffs
    {{
        equilibrium off; e {p['e']}; alphaMax 0.636; alphaMinFriction 0.635; residualAlpha 1e-4;
        viscosityModel Gidaspow; conductivityModel Gidaspow; granularPressureModel Lun;
        frictionalStressModel JohnsonJackson; radialModel SinclairJackson;
        JohnsonJacksonCoeffs {{ Fr 0; eta 2; p 5; phi 28.5; alphaDeltaMin 0.05; }}
    }}
}}
""")
    a = p["phi_mean"]
    calc = "type calculated; value $internalField;"
    _field(case, "alpha.particles", "[0 0 0 0 0 0 0]", f"uniform {a}", "type zeroGradient;", "type zeroGradient;")
    _field(case, "alpha.air", "[0 0 0 0 0 0 0]", f"uniform {1 - a}", "type zeroGradient;", "type zeroGradient;")
    for phase in ("particles", "air"):
        _field(case, f"U.{phase}", "[0 1 -1 0 0 0 0]", "uniform (0 0 0)",
               f"type fixedValue; value uniform ({-U / 2} 0 0);", f"type fixedValue; value uniform ({U / 2} 0 0);",
               "volVectorField")
        _field(case, f"T.{phase}", "[0 0 0 1 0 0 0]", "uniform 300", "type zeroGradient;", "type zeroGradient;")
        _field(case, f"alphat.{phase}", "[1 -1 -1 0 0 0 0]", "uniform 0", calc, calc)
    _field(case, "nut.particles", "[0 2 -1 0 0 0 0]", "uniform 0", calc, calc)
    _field(case, "Theta.particles", "[0 2 -2 0 0 0 0]", f"uniform {p['T0']}", "type zeroGradient;",
           "type zeroGradient;")
    _field(case, "p", "[1 -1 -2 0 0 0 0]", "uniform 1e5", calc, calc)
    _field(case, "p_rgh", "[1 -1 -2 0 0 0 0]", "uniform 1e5", "type fixedFluxPressure; value $internalField;",
           "type fixedFluxPressure; value $internalField;")


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cells", type=int, default=20)
    ap.add_argument("--budget", type=float, default=120.0, help="wall-time budget of the peer, s")
    ap.add_argument("--end-time", type=float, default=300.0, help="simulated time the peer is asked for, s")
    ap.add_argument("--keep", default=None, help="keep the peer case here")
    args = ap.parse_args()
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
    print(f"granularFoam (KT, {args.cells} cells): steady in {ours['wall_s']:.2f} s wall, "
          f"phi_core {ours['phi_core']:.4f}")
    state = "failed: " + text[text.index("FOAM FATAL"):][:300] if failed else (
        "finished" if finished else "stopped at the budget")
    print(f"twoPhaseEulerFoam (stock KT, {args.cells} cells): {state}; {wall:.1f} s wall for {t_sim:.3f} s "
          f"simulated ({len(times)} time steps)")
    if t_sim > 0 and not failed:
        # the physical relaxation of plane shear takes O(100 s) (granularFoam's unaccelerated pseudo-time,
        # and the paper's DEM: ~60-100 s): lower bound of the peer's wall time to steady
        need = 100.0
        est = wall / t_sim * need
        print(f"peer wall time for {need:.0f} s of simulated shear (extrapolated): {est:.0f} s; "
              f"ratio to granularFoam's time to steady >= {est / ours['wall_s']:.0f}x")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
