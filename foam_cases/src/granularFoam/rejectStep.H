// Accept the step, or take it back and retry with a quarter of deltaT
// (adaptive mode, createStepControl.H): the pseudo-time path is changed, the
// steady state it leads to is not
{
    OStringStream failure;
    bool failed = false;
    if (adaptiveTimeStep)
    {
        const scalarField& T = Theta.primitiveField();
        const scalarField& T0 = Theta.oldTime().primitiveField();
        const bool finite =
            std::isfinite(gSum(T))
         && std::isfinite(gSum(alpha.primitiveField()))
         && std::isfinite(gSum(magSqr(UPtr().primitiveField())));
        if (!finite)
        {
            failed = true;
            failure << "non-finite alpha, U or Theta";
        }
        else if (alphaBounded > 0)
        {
            failed = true;
            failure << "alpha left (0, " << granular::phiMax << ") in "
                << alphaBounded << " cells";
        }
        else if (gMax(T) > ThetaMax)
        {
            failed = true;
            failure << "max Theta " << gMax(T) << " > ThetaMax " << ThetaMax;
        }
        else
        {
            scalar change = 1;
            forAll(T, celli)
            {
                const scalar a = max(T[celli], VSMALL);
                const scalar b = max(T0[celli], VSMALL);
                change = max(change, max(a/b, b/a));
            }
            reduce(change, maxOp<scalar>());
            if (change > maxThetaChange)
            {
                failed = true;
                failure << "Theta changed by a factor " << change
                    << " > maxThetaChange " << maxThetaChange << " in one step";
            }
        }
    }
    if (!failed)
    {
        break;
    }

    ++nRejected;
    const scalar dtFailed = runTime.deltaTValue();
    const scalar dtNew = 0.25*dtFailed;
    if (dtNew < minDeltaTFraction*deltaTMax)
    {
        FatalErrorInFunction
            << "NO CONVERGENCE at time " << runTime.timeName()
            << ": the step fails (" << failure.str().c_str()
            << ") even with the pseudo-time step cut to " << dtFailed
            << " s, below minDeltaTFraction*deltaT = "
            << minDeltaTFraction*deltaTMax
            << " s: no steady state was reached from this start"
            << exit(FatalError);
    }
    Info<< "REJECTED step at time " << runTime.timeName() << ": "
        << failure.str().c_str() << "; deltaT " << dtFailed << " -> " << dtNew
        << endl;

    volVectorField& Ustep = UPtr();
    Theta.primitiveFieldRef() = Theta.oldTime().primitiveField();
    alpha.primitiveFieldRef() = alpha.oldTime().primitiveField();
    Ustep.primitiveFieldRef() = Ustep.oldTime().primitiveField();
    phiPtr() = phiStart();
    alphaPhiPtr() = alphaPhiStart();
    runawayCount = runawayCountStart;
    alpha.correctBoundaryConditions();
    #include "updateTransport.H"
    Ustep.correctBoundaryConditions();
    Theta.correctBoundaryConditions();
    #include "alphaWall.H"
    #include "updateTransport.H"

    runTime.setDeltaT(dtNew, false);
    runTime.setTime(runTime.value() - dtFailed + dtNew, runTime.timeIndex());
    acceptedSinceCut = 0;
    ratios.clear();
    lastNorm = -1;
}
