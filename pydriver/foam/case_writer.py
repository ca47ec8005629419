"""Writes a scene's OpenFOAM case directory for granularFoam from resolved parameters (pydriver.foam.scenes).

The dictionaries are written from plain-text templates here (not PyFoam's ParsedParameterFile: every file
is small and generated whole, so templates are simpler and keep the output byte-stable; PyFoam stays
usable on the written cases). A case holds only what its scene uses: the homogeneous scenes have no U, no
walls and no spatial schemes beyond the (empty) ones OpenFOAM requires; only MKT cases have kn/tc/KForm.
Format of every dictionary: docs/solver.md.
"""

from __future__ import annotations

import os
from pathlib import Path

from pydriver.theory import calibrated

FOAM_HEADER = """/*--------------------------------*- C++ -*----------------------------------*\\
  granularFoam case, written by pydriver.foam.case_writer (scene {scene}, model {model})
\\*---------------------------------------------------------------------------*/
FoamFile
{{
    version     2.0;
    format      ascii;
    class       {cls};
    {location}object      {obj};
}}
// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

"""

G0_WORDS = {"torquato": "torquato", "carnahan-starling": "carnahanStarling"}
K_WORDS = {"exponential": "exponential", "luding": "luding", "luding-printed": "ludingPrinted"}
EKT_WORDS = {"sedfoam": "sedfoam", "f3-f2": "f3f2"}
#: granularFoam's `model` word of each pydriver model (the calibrated t_DEM variant is MKT with KForm
#: calibratedTDEM: docs/solver.md)
MODEL_WORDS = {"kt": "KT", "mkt": "MKT", "ekt": "EKT", "mkt-cal-tdem": "MKT", "mkt-cal-shear": "MKTcalibratedShearTime"}


def _num(x: float) -> str:
    return repr(float(x))


def _write(path: Path, text: str, executable: bool = False) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    if executable:
        path.chmod(0o755)


def _header(p: dict, cls: str, obj: str, location: str | None = None) -> str:
    loc = f'location    "{location}";\n    ' if location else ""
    return FOAM_HEADER.format(scene=p["scene"], model=p["model"], cls=cls, obj=obj, location=loc)


def granular_properties(p: dict) -> str:
    equations = "(alpha U Theta)" if p["scene"] == "plane-shear" else "(Theta)"
    lines = [
        f"model       {MODEL_WORDS[p['model']]};",
        f"d           [0 1 0 0 0 0 0] {_num(p['d'])};",
        f"rho         [1 -3 0 0 0 0 0] {_num(p['rho'])};",
        f"e           {_num(p['e'])};",
        f"g0Form      {G0_WORDS[p['g0_form']]};",
        f"muForm      {p['mu_form']};",
    ]
    if p["model"] in calibrated.VARIANT_OF:  # the fitted constants (calibrated.FITTED unless the caller's)
        variant = calibrated.VARIANT_OF[p["model"]]
        entries = calibrated.foam_entries(variant, tuple(p["calibrated"]))
        lines.append(f"KForm       {'calibratedTDEM' if variant == 'tdem' else 'exponential'};")
        lines += [f"{k:<11} {_num(v)};" for k, v in entries.items()]
    if p["model"] in ("mkt", "mkt-cal-tdem"):
        if p["model"] == "mkt":
            lines.append(f"KForm       {K_WORDS[p['k_form']]};")
        if "tc" in p:
            lines.append(f"tc          [0 0 1 0 0 0 0] {_num(p['tc'])};")
        else:
            lines.append(f"kn          [1 0 -2 0 0 0 0] {_num(p['kn'])};")
    if p["model"] == "ekt":
        lines.append(f"ektForm     {EKT_WORDS[p['ekt_form']]};")
    lines.append("")
    lines.append(f"equations   {equations};")
    if p["scene"] == "simple-shear":
        lines.append(f"shearRate   [0 0 -1 0 0 0 0] {_num(p['gammadot'])};")
    return _header(p, "dictionary", "granularProperties", "constant") + "\n".join(lines) + "\n"


def _one_cell_mesh(p: dict) -> str:
    return (
        _header(p, "dictionary", "blockMeshDict", "system")
        + f"""scale   {_num(p["d"])};

vertices ((0 0 0) (1 0 0) (1 1 0) (0 1 0) (0 0 1) (1 0 1) (1 1 1) (0 1 1));

blocks (hex (0 1 2 3 4 5 6 7) (1 1 1) simpleGrading (1 1 1));

// homogeneous: no gradients in any direction
boundary
(
    sides
    {{
        type empty;
        faces ((0 3 2 1) (4 5 6 7) (0 1 5 4) (2 3 7 6) (0 4 7 3) (1 2 6 5));
    }}
);
"""
    )


def _plane_mesh(p: dict) -> str:
    L, H, W = p["L"], p["H"], p["W"]
    return (
        _header(p, "dictionary", "blockMeshDict", "system")
        + f"""scale   1;

// x: flow (periodic), y: gradient (walls at y = 0 and H), z: spanwise (no gradients)
vertices
(
    (0 0 0) ({_num(L)} 0 0) ({_num(L)} {_num(H)} 0) (0 {_num(H)} 0)
    (0 0 {_num(W)}) ({_num(L)} 0 {_num(W)}) ({_num(L)} {_num(H)} {_num(W)}) (0 {_num(H)} {_num(W)})
);

blocks (hex (0 1 2 3 4 5 6 7) (1 {int(p["cells"])} 1) simpleGrading (1 1 1));

boundary
(
    bottom {{ type wall; faces ((0 1 5 4)); }}
    top    {{ type wall; faces ((3 7 6 2)); }}
    left   {{ type cyclic; neighbourPatch right; faces ((0 4 7 3)); }}
    right  {{ type cyclic; neighbourPatch left;  faces ((1 2 6 5)); }}
    frontAndBack {{ type empty; faces ((0 3 2 1) (4 5 6 7)); }}
);
"""
    )


def _control(p: dict, delta_t: float, end_time: float, write_interval: float | None = None) -> str:
    libs = 'libs    ("libgranularWallBCs.so");\n\n' if p["scene"] == "plane-shear" else ""
    wi = end_time if write_interval is None else write_interval
    return (
        _header(p, "dictionary", "controlDict", "system")
        + libs
        + f"""application     granularFoam;
startFrom       startTime;
startTime       0;
stopAt          endTime;
endTime         {_num(end_time)};
deltaT          {_num(delta_t)};
writeControl    runTime;
writeInterval   {_num(wi)};
purgeWrite      0;
writeFormat     ascii;
writePrecision  17;
writeCompression off;
timeFormat      general;
timePrecision   12;
runTimeModifiable false;
"""
    )


def _schemes(p: dict) -> str:
    head = _header(p, "dictionary", "fvSchemes", "system")
    if p["scene"] == "simple-shear":
        return (
            head
            + """// pseudo-time to the steady state of the local Theta balance
ddtSchemes      { default Euler; }
// OpenFOAM requires these sections; the homogeneous Theta balance has no spatial terms
gradSchemes     {}
divSchemes      {}
laplacianSchemes {}
interpolationSchemes {}
snGradSchemes   {}
"""
        )
    if p["scene"] == "cooling":
        return (
            head
            + """// time-accurate second-order cooling
ddtSchemes      { default backward; }
// OpenFOAM requires these sections; the homogeneous Theta balance has no spatial terms
gradSchemes     {}
divSchemes      {}
laplacianSchemes {}
interpolationSchemes {}
snGradSchemes   {}
"""
        )
    return (
        head
        + """// Euler pseudo-time (alpha is updated conservatively with Euler: keep it)
ddtSchemes      { default Euler; }
gradSchemes     { default Gauss linear; }
divSchemes
{
    default         none;
    div(alphaRhoPhi,U) Gauss linear;
    div(cPhi,Theta) Gauss linear;
    div(alphaRhoPhi) Gauss linear;
    div(cPhi)       Gauss linear;
    div(phi)        Gauss linear;
    div((eta*dev2(T(grad(U))))) Gauss linear;
    div(alphaPhiStar) Gauss linear;
    div(alphaPhi)   Gauss linear;
    div(qAlpha)     Gauss linear;
    div(qExplicit)  Gauss linear;
}
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes   { default corrected; }
"""
    )


def _solution(p: dict) -> str:
    head = _header(p, "dictionary", "fvSolution", "system")
    # the divergence guard scales with the scene's temperature: a fixed m^2/s^2 cap misfires at high shear rates
    theta_max = 1e3 * p["T0"] if p["scene"] == "cooling" else 1e12 * (p["gammadot"] * p["d"]) ** 2
    if p["scene"] == "simple-shear":
        return (
            head
            + f"""solvers
{{
    Theta {{ solver diagonal; }}
}}

granularFoam
{{
    nOuterCorrectors 1;
    steadyTolerance  1e-13;     // relative change of Theta per pseudo-time step
    runawaySteps     5;
    ThetaMax         {_num(theta_max)};   // divergence guard: 1e12 (gammadot d)^2
}}
"""
        )
    if p["scene"] == "cooling":
        return (
            head
            + f"""solvers
{{
    Theta {{ solver diagonal; }}
}}

granularFoam
{{
    nOuterCorrectors 3;         // re-linearise the dissipation within each step
    ThetaMax         {_num(theta_max)};   // divergence guard: 1e3 T0 (cooling never heats)
}}
"""
        )
    return (
        head
        + f"""solvers
{{
    alpha {{ solver PCG; preconditioner DIC; tolerance 1e-14; relTol 0; }}
    U     {{ solver PBiCGStab; preconditioner DILU; tolerance 1e-14; relTol 0; }}
    Theta {{ solver PBiCGStab; preconditioner DILU; tolerance 1e-14; relTol 0; }}
}}

granularFoam
{{
    nOuterCorrectors 1;
    steadyTolerance  {_num(p["tolerance"])};    // relative change of alpha, U, Theta per pseudo-time step
    ThetaMax         {_num(theta_max)};   // divergence guard: 1e12 (U d/H)^2
    pseudoTransient  true;      // inertial particle-pressure mobility (same steady state, see docs/solver.md)
    accelerate       true;      // Aitken jumps along the slowest mode (same steady state)
    accelerateWindow 10;
    accelerateTolerance 5e-3;
}}
"""
    )


def _field(p: dict, cls: str, name: str, dims: str, internal: str, patches: dict[str, str]) -> str:
    body = "\n".join(f"    {k}\n    {{\n{v}    }}" for k, v in patches.items())
    return (
        _header(p, cls, name, "0")
        + f"""dimensions      {dims};

internalField   {internal};

boundaryField
{{
{body}
}}
"""
    )


def _nonuniform(values, vector: bool = False) -> str:
    if vector:
        items = "\n".join(f"({_num(a)} {_num(b)} {_num(c)})" for a, b, c in values)
        return f"nonuniform List<vector>\n{len(values)}\n(\n{items}\n)"
    items = "\n".join(_num(v) for v in values)
    return f"nonuniform List<scalar>\n{len(values)}\n(\n{items}\n)"


# The start of every Allrun: the project's build found from anywhere (a copied case too), and `run`, which
# runs one program into its log and, when it fails, ends the script with the reason in one line
ALLRUN_FIND_BUILD = r"""cd "$(dirname "$0")" || exit 1
fail() { echo "Allrun: $*" >&2; exit 1; }
# The project's build (build/bin, build/lib): $GRANULAR_ROOT, else the checkout two folders above this case,
# else the checkout `python3 -m pydriver setup` recorded in ~/.config/granular-mkt/root
record="${XDG_CONFIG_HOME:-$HOME/.config}/granular-mkt/root"
if [ -n "$GRANULAR_ROOT" ]; then
    [ -e "$GRANULAR_ROOT/build/@NEED@" ] || fail "no build/@NEED@ in GRANULAR_ROOT=$GRANULAR_ROOT: run 'python3 -m pydriver setup' there"
else
    for root in "$(cd ../.. && pwd)" "$(cat "$record" 2>/dev/null)"; do
        if [ -n "$root" ] && [ -e "$root/build/@NEED@" ]; then GRANULAR_ROOT=$root; break; fi
    done
    [ -n "$GRANULAR_ROOT" ] || fail "the project's build/@NEED@ is neither two folders above this case nor in the checkout recorded in $record: run 'python3 -m pydriver setup' in the project's checkout (it records where it is), or set GRANULAR_ROOT to that checkout"
fi
command -v blockMesh > /dev/null || fail "Debian's OpenFOAM (blockMesh) is not installed: run 'python3 -m pydriver setup'"
# Debian's OpenFOAM: no bashrc to source
export WM_PROJECT_DIR=${WM_PROJECT_DIR:-/usr/share/openfoam}
export LD_LIBRARY_PATH="$GRANULAR_ROOT/build/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export PATH="$GRANULAR_ROOT/build/bin:$PATH"

run() {  # run LOG PROGRAM [ARGS...]: the output into LOG; a failure ends Allrun with its reason in one line
    local log=$1 rc why
    shift
    "$@" > "$log" 2>&1 && return 0
    rc=$?
    why=$(awk '/FOAM FATAL/ {f = 1; next} f && NF && !/^ *(From |in file )/ {print; exit}' "$log")
    [ -n "$why" ] || why=$(grep -v '^[[:space:]]*$' "$log" | tail -n 1)
    fail "$1 failed (exit $rc): ${why:-no output} (log: $log)"
}
"""  # noqa: E501  (shell lines of the Allrun: written verbatim)


def _allrun(p: dict) -> str:
    n = int(p.get("processes", 1))
    plane = p["scene"] == "plane-shear"
    lines = ["#!/bin/bash", "# Run this case with OpenFOAM's own programs (Debian ships no RunFunctions)."]
    if plane:
        lines += [
            "# ./Allrun -parallel: on system/decomposeParDict's numberOfSubdomains processes (decomposePar,",
            "# mpirun, reconstructPar); ./Allrun -serial: one process"
            + (f" (by default: {n} processes)" if n > 1 else " (the default)"),
        ]
    lines.append(ALLRUN_FIND_BUILD.replace("@NEED@", "bin/granularFoam").rstrip("\n"))
    if plane:
        lines += [
            "parallel=" + ("yes" if n > 1 else "no"),
            'case "$1" in',
            "    -parallel) parallel=yes ;;",
            "    -serial) parallel=no ;;",
            '    "") ;;',
            "    *) fail \"unknown option '$1': allowed -parallel, -serial\" ;;",
            "esac",
            "",
        ]
    lines.append("run log.blockMesh blockMesh")
    solve = "run log.granularFoam granularFoam"
    if plane:
        lines += [
            'if [ "$parallel" = yes ]; then',
            '    [ -f system/decomposeParDict ] || fail "-parallel needs system/decomposeParDict"',
            "    n=$(foamDictionary -entry numberOfSubdomains -value system/decomposeParDict)",
            "    run log.decomposePar decomposePar -force",
            '    run log.granularFoam mpirun -np "$n" --allow-run-as-root --oversubscribe -x WM_PROJECT_DIR '
            "-x LD_LIBRARY_PATH granularFoam -parallel",
            "    run log.reconstructPar reconstructPar -latestTime",
            "else",
            f"    {solve}",
            "fi",
        ]
    else:
        lines.append(solve)
    lines.append("run log.foamToVTK foamToVTK -latestTime")
    if plane:
        lines.append("run log.sample postProcess -dict system/sample -fields '(alpha U Theta)' -latestTime")
    lines.append('touch "$(basename "$PWD").foam"')
    lines.append('grep -E "^(STEADY|NOT STEADY)" log.granularFoam || true')
    return "\n".join(lines) + "\n"


ALLCLEAN = """#!/bin/bash
# Remove everything Allrun made (Debian ships no CleanFunctions)
cd "$(dirname "$0")" || exit 1
rm -rf constant/polyMesh processor* VTK postProcessing log.* *.foam
for d in [0-9]* ; do [ "$d" != "0" ] && [ -d "$d" ] && rm -rf "$d"; done
exit 0
"""


def _sample(p: dict) -> str:
    L, H, W = p["L"], p["H"], p["W"]
    return (
        _header(p, "dictionary", "sample", "system")
        + f"""// y-profiles at the cell centres, to CSV: postProcess -dict system/sample -latestTime
// (writes postProcessing/sample/<time>/yProfile_*.csv)
functions
{{
    sample
    {{
        type            sets;
        libs            ("libsampling.so");
        interpolationScheme cell;
        setFormat       csv;
        fields          (alpha U Theta);
        sets
        (
            yProfile
            {{
                type    midPoint;
                axis    y;
                start   ({_num(L / 2)} 0 {_num(W / 2)});
                end     ({_num(L / 2)} {_num(H)} {_num(W / 2)});
            }}
        );
    }}
}}
"""
    )


def _decompose(p: dict) -> str:
    n = int(p["processes"])
    return (
        _header(p, "dictionary", "decomposeParDict", "system")
        + f"""numberOfSubdomains {n};
method          simple;
coeffs          {{ n (1 {n} 1); }}
"""
    )


def write_case(p: dict, case: str | os.PathLike, initial: dict | None = None) -> Path:
    """Write the case directory of resolved parameters `p` (pydriver.foam.scenes.resolve) into `case`.

    `initial` may give plane-shear initial profiles (arrays over the cells, bottom to top): "alpha",
    "Theta", "Ux"; by default alpha and Theta are uniform and U the linear Couette profile.
    """
    case = Path(case)
    case.mkdir(parents=True, exist_ok=True)
    scene = p["scene"]
    _write(case / "constant" / "granularProperties", granular_properties(p))
    _write(case / "system" / "fvSchemes", _schemes(p))
    _write(case / "system" / "fvSolution", _solution(p))
    empty = {"sides": "        type            empty;\n"}
    if scene == "simple-shear":
        _write(case / "system" / "blockMeshDict", _one_cell_mesh(p))
        # pseudo-time steps much longer than the relaxation time: a Newton/Picard iteration to steady state
        dt = 1e4 / p["gammadot"]
        _write(case / "system" / "controlDict", _control(p, dt, p["end_time"]))
        _write(
            case / "0" / "alpha",
            _field(p, "volScalarField", "alpha", "[0 0 0 0 0 0 0]", f"uniform {_num(p['phi'])}", empty),
        )
        _write(
            case / "0" / "Theta",
            _field(p, "volScalarField", "Theta", "[0 2 -2 0 0 0 0]", f"uniform {_num(p['T0'])}", empty),
        )
    elif scene == "cooling":
        _write(case / "system" / "blockMeshDict", _one_cell_mesh(p))
        dt = p["end_time"] / int(p["steps"])
        _write(case / "system" / "controlDict", _control(p, dt, p["end_time"]))
        _write(
            case / "0" / "alpha",
            _field(p, "volScalarField", "alpha", "[0 0 0 0 0 0 0]", f"uniform {_num(p['phi'])}", empty),
        )
        _write(
            case / "0" / "Theta",
            _field(p, "volScalarField", "Theta", "[0 2 -2 0 0 0 0]", f"uniform {_num(p['T0'])}", empty),
        )
    else:
        _write(case / "system" / "blockMeshDict", _plane_mesh(p))
        _write(case / "system" / "controlDict", _control(p, p["deltaT"], p["end_time"]))
        _write(case / "system" / "sample", _sample(p))
        if int(p["processes"]) > 1:
            _write(case / "system" / "decomposeParDict", _decompose(p))
        n = int(p["cells"])
        H, U = p["H"], p["U"]
        yc = [(i + 0.5) * H / n for i in range(n)]
        init = initial or {}
        alpha0 = init.get("alpha")
        theta0 = init.get("Theta")
        ux0 = init.get("Ux")
        alpha_int = _nonuniform(alpha0) if alpha0 is not None else f"uniform {_num(p['phi_mean'])}"
        theta_int = _nonuniform(theta0) if theta0 is not None else f"uniform {_num(p['T0'])}"
        if ux0 is None:
            ux0 = [U * (y / H - 0.5) for y in yc]
        u_int = _nonuniform([(u, 0.0, 0.0) for u in ux0], vector=True)
        cyc = "        type            cyclic;\n"
        emp = "        type            empty;\n"
        # zero normal pressure gradient at the walls: granularFoam sets this gradient each step
        zg = "        type            fixedGradient;\n        gradient        uniform 0;\n"

        def slip(sign: float) -> str:
            return (
                f"        type            JohnsonJacksonGranularSlip;\n"
                f"        specularity     {_num(p['specularity'])};\n"
                f"        wallVelocity    ({_num(sign * U / 2)} 0 0);\n"
                f"        form            {p['wall_form']};\n"
                f"        value           uniform ({_num(sign * U / 2)} 0 0);\n"
            )

        theta_wall = (
            f"        type            JohnsonJacksonGranularTheta;\n"
            f"        specularity     {_num(p['specularity'])};\n"
            f"        restitution     {_num(p['e_wall'])};\n"
            f"        form            {p['wall_form']};\n"
            f"        fluxForm        {p['flux_form']};\n"
            f"        value           uniform {_num(p['T0'])};\n"
        )
        base = {"left": cyc, "right": cyc, "frontAndBack": emp}
        _write(
            case / "0" / "alpha",
            _field(p, "volScalarField", "alpha", "[0 0 0 0 0 0 0]", alpha_int, {"bottom": zg, "top": zg, **base}),
        )
        _write(
            case / "0" / "Theta",
            _field(
                p,
                "volScalarField",
                "Theta",
                "[0 2 -2 0 0 0 0]",
                theta_int,
                {"bottom": theta_wall, "top": theta_wall, **base},
            ),
        )
        _write(
            case / "0" / "U",
            _field(
                p, "volVectorField", "U", "[0 1 -1 0 0 0 0]", u_int, {"bottom": slip(-1.0), "top": slip(1.0), **base}
            ),
        )
    _write(case / "Allrun", _allrun(p), executable=True)
    _write(case / "Allclean", ALLCLEAN, executable=True)
    return case
