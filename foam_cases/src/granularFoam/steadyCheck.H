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

    if (steadyTolerance > 0 && residual < steadyTolerance)
    {
        steady = true;
        Info<< "STEADY: residual " << residual << " < steadyTolerance "
            << steadyTolerance << " at time " << runTime.timeName() << endl;
        if (!runTime.writeTime())
        {
            runTime.writeNow();
        }
    }
}
