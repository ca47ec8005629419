// Aitken extrapolation of the slowest mode (fvSolution granularFoam.accelerate)
//
// The segregated pseudo-time iteration of plane shear ends in one smooth,
// slowly decaying mode (solids drifting to the core while Theta follows):
// the increments shrink by a nearly constant ratio r per step. When r has
// been constant to 0.2 % over 'accelerateWindow' steps, the state jumps to
// the limit of that geometric sequence, X + r/(1-r) dX, with dX the last
// increment; the jump is limited so that Theta and alpha stay within half
// their distance to the bounds. dX of alpha sums to zero (conservative
// update), so the jump conserves the solid volume. The steady state is the
// one of the plain iteration: the jump only shortens the way there.
if (accelerate && solveU && !steady)
{
    volVectorField& U = UPtr();
    const scalar nT =
        gSumSqr(Theta.primitiveField() - Theta.oldTime().primitiveField())
       /sqr(max(gMax(Theta.primitiveField()), VSMALL));
    const scalar nA =
        gSumSqr(alpha.primitiveField() - alpha.oldTime().primitiveField())
       /sqr(max(gMax(alpha.primitiveField()), VSMALL));
    const scalar nU =
        gSum(magSqr(U.primitiveField() - U.oldTime().primitiveField()))
       /sqr(max(gMax(mag(U.primitiveField())), VSMALL));
    const scalar norm = Foam::sqrt(nT + nA + nU);

    if (lastNorm > 0 && norm > 0)
    {
        ratios.append(norm/lastNorm);
    }
    lastNorm = norm;

    if (ratios.size() >= accelerateWindow)
    {
        const label n = ratios.size();
        scalar mean = 0;
        for (label i = n - accelerateWindow; i < n; ++i) mean += ratios[i];
        mean /= accelerateWindow;
        scalar dev = 0;
        for (label i = n - accelerateWindow; i < n; ++i)
        {
            dev = max(dev, mag(ratios[i] - mean));
        }
        if (debugAccelerate)
        {
            Info<< "accelerate: ratio mean " << mean << " max deviation " << dev << endl;
        }
        if (mean > 0.5 && mean < 1 && dev < accelerateTolerance*mean)
        {
            scalar factor = min(mean/(1 - mean), 5000.0);
            // keep Theta and alpha within half their distance to the bounds
            forAll(Theta, celli)
            {
                const scalar dT = Theta[celli] - Theta.oldTime()[celli];
                if (dT < 0)
                {
                    factor = min(factor, 0.5*Theta[celli]/(-dT));
                }
                const scalar dA = alpha[celli] - alpha.oldTime()[celli];
                if (dA < 0)
                {
                    factor = min(factor, 0.5*alpha[celli]/(-dA));
                }
                else if (dA > 0)
                {
                    factor = min
                    (
                        factor,
                        0.5*(granular::phiMax - alpha[celli])/dA
                    );
                }
            }
            reduce(factor, minOp<scalar>());

            Info<< "ACCELERATE: increment ratio " << mean
                << ", jump by " << factor << " increments" << endl;

            const scalarField dTheta
            (
                Theta.primitiveField() - Theta.oldTime().primitiveField()
            );
            const scalarField dAlpha
            (
                alpha.primitiveField() - alpha.oldTime().primitiveField()
            );
            const vectorField dU
            (
                U.primitiveField() - U.oldTime().primitiveField()
            );
            Theta.primitiveFieldRef() += factor*dTheta;
            alpha.primitiveFieldRef() += factor*dAlpha;
            U.primitiveFieldRef() += factor*dU;
            Theta.correctBoundaryConditions();
            alpha.correctBoundaryConditions();
            U.correctBoundaryConditions();
            #include "updateTransport.H"

            ratios.clear();
            lastNorm = -1;
        }
    }
}
