// Residual control: the largest relative change per time step of Theta,
// alpha and U (per controlDict's deltaT in the adaptive mode)
{
    const scalar dT =
        gMax(mag(Theta.primitiveField() - Theta.oldTime().primitiveField()))
       /max(gMax(mag(Theta.primitiveField())), VSMALL);
    scalar residual = dT;
    if (solveU)
    {
        const volVectorField& U = UPtr();
        const scalar dU =
            gMax(mag(U.primitiveField() - U.oldTime().primitiveField()))
           /max(gMax(mag(U.primitiveField())), VSMALL);
        const scalar dA =
            gMax(mag(alpha.primitiveField() - alpha.oldTime().primitiveField()))
           /max(gMax(alpha.primitiveField()), VSMALL);
        residual = max(residual, max(dU, dA));
        Info<< "  residuals: Theta " << dT << " U " << dU << " alpha " << dA
            << endl;
    }
    // A cut pseudo-time step must not pass for convergence: the change per
    // step is scaled to the step of controlDict (linear in deltaT near the
    // steady state), so a state still drifting is never called steady
    if (adaptiveTimeStep)
    {
        residual *= deltaTMax/runTime.deltaTValue();
    }
    lastResidual = residual;

    Info<< "Time = " << runTime.timeName() << "  residual = " << residual
        << "  mean(Theta) = " << gSum(Theta.primitiveField()*mesh.V())/totalVolume;
    if (solveU)
    {
        Info<< "  solid volume change = "
            << (gSum(alpha.primitiveField()*mesh.V()) - solidVolume0)/solidVolume0;
    }
    Info<< endl;

    // A slow mode whose change shrinks by r per step is still about
    // residual/(1 - r) from its limit: on fine meshes r -> 1, and the bare
    // per-step change stopped a 640-cell run ten times further from the
    // steady state than a 160-cell one. r is measured on the residual
    // itself over the last 10 steps; that distance must pass the tolerance.
    residualHistory.append(residual);
    scalar distance = residual;
    if (solveU && residualHistory.size() > 10)
    {
        const scalar before = residualHistory[residualHistory.size() - 11];
        const scalar r =
            before > 0 ? Foam::pow(residual/before, 0.1) : scalar(0);
        distance = residual/(1 - min(max(r, 0.0), 0.9999));
    }

    if (steadyTolerance > 0 && residual < steadyTolerance && distance < steadyTolerance)
    {
        steady = true;
        Info<< "STEADY: residual " << residual << " < steadyTolerance "
            << steadyTolerance << " (distance to the limit of the slowest mode "
            << distance << ")" << " at time " << runTime.timeName() << endl;
        if (!runTime.writeTime())
        {
            runTime.writeNow();
        }
    }
}
