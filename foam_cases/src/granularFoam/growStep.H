// After growSteps accepted steps a cut pseudo-time step doubles again, up to
// the ceiling (controlDict's deltaT, lowered when the iteration stalls);
// createStepControl.H
if (adaptiveTimeStep && !steady)
{
    blockLogResidual += Foam::log(max(lastResidual, VSMALL));
    blockRises += (lastResidual > previousResidual);
    previousResidual = lastResidual;
    if (++blockSteps >= max(stallSteps/2, 1))
    {
        const scalar blockMean = blockLogResidual/blockSteps;
        if
        (
            blockMean > lastBlockMean + Foam::log(0.9)
         && blockRises > 0.3*blockSteps
         && blockMean < Foam::log(1000*steadyTolerance)
         && 0.25*runTime.deltaTValue() >= minDeltaTFraction*deltaTMax
        )
        {
            if (nStallCuts++ >= stallCuts)
            {
                // a limit cycle of relative amplitude ~lastResidual around a
                // state that no longer drifts: written and said, not steady
                settled = true;
                Info<< "NOT STEADY: the iteration settled at residual "
                    << lastResidual << " > steadyTolerance " << steadyTolerance
                    << " (a limit cycle of that relative amplitude; "
                    << stallCuts << " cuts of deltaT did not remove it) at time "
                    << runTime.timeName() << endl;
                runTime.writeNow();
            }
            else
            {
                deltaTCeiling = 0.25*runTime.deltaTValue();
                Info<< "STALLED: the residual fell by less than 10 % over "
                    << blockSteps << " steps and rose in " << blockRises
                    << " of them; deltaT " << runTime.deltaTValue()
                    << " -> " << deltaTCeiling << " for the rest of the run" << endl;
                runTime.setDeltaT(deltaTCeiling, false);
                acceptedSinceCut = 0;
                ratios.clear();
                lastNorm = -1;
            }
            lastBlockMean = GREAT;
        }
        else
        {
            lastBlockMean = blockMean;
        }
        blockLogResidual = 0;
        blockSteps = 0;
        blockRises = 0;
    }
    if (runTime.deltaTValue() < deltaTCeiling && ++acceptedSinceCut >= growSteps)
    {
        runTime.setDeltaT(min(2*runTime.deltaTValue(), deltaTCeiling), false);
        acceptedSinceCut = 0;
        ratios.clear();
        lastNorm = -1;
    }
}
