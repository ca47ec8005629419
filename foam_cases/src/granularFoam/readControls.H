// The solution controls: system/fvSolution, sub-dictionary granularFoam
//     nOuterCorrectors  1;     outer (re-linearisation) passes per time step
//     steadyTolerance   1e-10; optional: stop when the relative change of
//                               every field per time step is below it
//     ThetaMax          1e6;   optional: divergence guard (m^2/s^2)
//     runawaySteps      20;    optional: steps a thermal runaway must persist
const dictionary& granularControls =
    mesh.solutionDict().subOrEmptyDict("granularFoam");
const label nOuterCorrectors =
    granularControls.getOrDefault<label>("nOuterCorrectors", 1);
const scalar steadyTolerance =
    granularControls.getOrDefault<scalar>("steadyTolerance", 0);
const scalar ThetaMax =
    granularControls.getOrDefault<scalar>("ThetaMax", 1e6);
// pseudoTransient: the particle pressure moves alpha with the inertial
// mobility deltaT/(rho alpha) instead of the viscous-limited rAU of the
// momentum matrix; the extra flux vanishes with grad p, so the steady state
// is unchanged while it is reached in far fewer steps (steady scenes only)
const bool pseudoTransient =
    granularControls.getOrDefault<bool>("pseudoTransient", false);
// accelerate: Aitken extrapolation of the slowest mode (accelerate.H)
const bool accelerate =
    granularControls.getOrDefault<bool>("accelerate", false);
const label accelerateWindow =
    granularControls.getOrDefault<label>("accelerateWindow", 20);
const scalar accelerateTolerance =
    granularControls.getOrDefault<scalar>("accelerateTolerance", 2e-3);
const bool debugAccelerate =
    granularControls.getOrDefault<bool>("debugAccelerate", false);
const label runawaySteps =
    granularControls.getOrDefault<label>("runawaySteps", 20);
if (nOuterCorrectors < 1)
{
    FatalIOErrorInFunction(granularControls)
        << "entry 'nOuterCorrectors' = " << nOuterCorrectors
        << " is out of range: allowed >= 1" << exit(FatalIOError);
}
if (steadyTolerance < 0)
{
    FatalIOErrorInFunction(granularControls)
        << "entry 'steadyTolerance' = " << steadyTolerance
        << " is out of range: allowed >= 0" << exit(FatalIOError);
}
