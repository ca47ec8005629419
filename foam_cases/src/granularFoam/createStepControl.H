// Adaptive pseudo-time step (steady scenes with the full system: plane shear)
//     adaptiveTimeStep  true;   a step that fails (alpha needed bounding, a
//                               non-finite field, Theta above ThetaMax or
//                               changed by more than maxThetaChange in one
//                               cell) is taken back and retried with deltaT/4
//     maxThetaChange    100;
//     growSteps         10;     accepted steps before deltaT doubles again
//                               (never above controlDict's deltaT)
//     minDeltaTFraction 1e-6;   FatalError once deltaT would fall below this
//                               fraction of controlDict's deltaT
//     stallSteps        400;    when the mean log residual of the last
//                               stallSteps/2 steps is within 1000x the
//                               tolerance, less than 10 % below that of the
//                               stallSteps/2 before, and it rose in over 30 %
//                               of them (a too-large step can leave the
//                               iteration circling at ~10x the tolerance; the
//                               slow decay of fine meshes, with its Aitken
//                               jumps, is not cut), deltaT is cut by 4 for the
//                               rest of the run
//     stallCuts         3;      a stall after this many stall cuts ends the
//                               run, written, as NOT STEADY: the iteration
//                               settled in a limit cycle of that amplitude
// Time-accurate scenes (cooling) and homogeneous shear keep the fixed step.
const bool adaptiveTimeStep =
    solveU && steadyTolerance > 0
 && granularControls.getOrDefault<bool>("adaptiveTimeStep", true);
const scalar deltaTMax = runTime.deltaTValue();
const scalar maxThetaChange =
    granularControls.getOrDefault<scalar>("maxThetaChange", 100);
const label growSteps =
    granularControls.getOrDefault<label>("growSteps", 10);
const scalar minDeltaTFraction =
    granularControls.getOrDefault<scalar>("minDeltaTFraction", 1e-6);
if (maxThetaChange <= 1)
{
    FatalIOErrorInFunction(granularControls)
        << "entry 'maxThetaChange' = " << maxThetaChange
        << " is out of range: allowed > 1" << exit(FatalIOError);
}
if (growSteps < 1)
{
    FatalIOErrorInFunction(granularControls)
        << "entry 'growSteps' = " << growSteps
        << " is out of range: allowed >= 1" << exit(FatalIOError);
}
if (minDeltaTFraction <= 0 || minDeltaTFraction >= 1)
{
    FatalIOErrorInFunction(granularControls)
        << "entry 'minDeltaTFraction' = " << minDeltaTFraction
        << " is out of range: allowed (0, 1)" << exit(FatalIOError);
}
const label stallSteps =
    granularControls.getOrDefault<label>("stallSteps", 400);
if (stallSteps < 1)
{
    FatalIOErrorInFunction(granularControls)
        << "entry 'stallSteps' = " << stallSteps
        << " is out of range: allowed >= 1" << exit(FatalIOError);
}
const label stallCuts =
    granularControls.getOrDefault<label>("stallCuts", 3);
label nStallCuts = 0;
bool settled = false;              // ended in a limit cycle near the tolerance
scalar deltaTCeiling = deltaTMax;  // lowered for good when the iteration stalls
scalar blockLogResidual = 0;      // sum of log(residual) over the current block
label blockSteps = 0;
label blockRises = 0;              // steps of the block whose residual rose
scalar previousResidual = GREAT;
scalar lastBlockMean = GREAT;
label alphaBounded = 0;       // cells alpha's bounds acted on in this step
label acceptedSinceCut = 0;
label nRejected = 0;
