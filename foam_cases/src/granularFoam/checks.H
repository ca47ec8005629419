// Divergence and thermal runaway: a FatalError, never NaN
{
    const scalar sumT = gSum(Theta.primitiveField());
    const scalar maxT = gMax(Theta.primitiveField());
    if (!std::isfinite(sumT) || (solveU && !std::isfinite(gSum(alpha.primitiveField()))))
    {
        FatalErrorInFunction
            << "DIVERGED at time " << runTime.timeName()
            << ": non-finite values in Theta or alpha; reduce deltaT"
            << exit(FatalError);
    }
    if (runawayCount >= control.runawaySteps())
    {
        FatalErrorInFunction
            << "THERMAL RUNAWAY at time " << runTime.timeName()
            << ": MKT dissipation ~ Theta^1.5 K(Theta) can no longer balance"
            << " the heating ~ Theta^0.5 (max Theta = " << maxT
            << " m^2/s^2, for " << runawayCount << " steps): no steady state"
            << " exists at these parameters; stiffen the particles"
            << " (raise kn or lower tc)" << exit(FatalError);
    }
    if (maxT > control.ThetaMax())
    {
        FatalErrorInFunction
            << "DIVERGED at time " << runTime.timeName() << ": max Theta = "
            << maxT << " > ThetaMax = " << control.ThetaMax() << " m^2/s^2"
            << exit(FatalError);
    }
}
