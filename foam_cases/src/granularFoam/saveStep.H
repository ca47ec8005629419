// The fluxes and counters at the start of the step (the fields themselves are
// in their oldTime()), to take a failed step back
const label runawayCountStart = runawayCount;
autoPtr<surfaceScalarField> phiStart;
autoPtr<surfaceScalarField> alphaPhiStart;
if (adaptiveTimeStep)
{
    phiStart.reset(new surfaceScalarField("phiStart", phiPtr()));
    alphaPhiStart.reset(new surfaceScalarField("alphaPhiStart", alphaPhiPtr()));
}
