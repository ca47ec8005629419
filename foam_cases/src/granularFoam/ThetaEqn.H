// The granular energy balance (docs/model.md section 4):
//   (3/2) rho alpha DTheta/Dt = div(kappa grad Theta + kappaPhi grad alpha)
//                               + production - p div U - Gamma K
// Net local source S = production - Gamma, linearised in Theta:
// Newton where dS/dTheta < 0, else explicit production and Picard dissipation.
{
    volScalarField::Internal production(
        IOobject("production", runTime.timeName(), mesh), mesh,
        dimensionedScalar(dimPower / dimVolume, Zero)
    );
    tmp<volScalarField> tdivU;
    if (solveU)
    {
        const volVectorField& U = UPtr();
        tdivU = fvc::div(phiPtr());
        const volTensorField gradU(fvc::grad(U));
        production = 2.0 * eta() * magSqr(dev(symm(gradU())))
                     + lambda() * sqr(tdivU()());
    }
    else if (shearRate > 0)
    {
        production.field() = eta.primitiveField() * sqr(shearRate);
    }

    volScalarField::Internal Su(
        IOobject("Su", runTime.timeName(), mesh), mesh,
        dimensionedScalar(dimPower / dimVolume, Zero)
    );
    volScalarField::Internal Sp(
        IOobject("Sp", runTime.timeName(), mesh), mesh,
        dimensionedScalar(dimPower / dimVolume / sqr(dimVelocity), Zero)
    );
    // The closures evaluated once for all cells (g0 and the Garzo-Dufty set),
    // the dissipation model's Gamma, dGamma/dTheta and d ln K/dTheta from it
    const granular::closureState cells(closures.evaluate(
        alpha.primitiveField(), max(Theta.primitiveField(), VSMALL)
    ));
    const scalarField divUc(
        solveU ? scalarField(tdivU().primitiveField())
               : scalarField(alpha.size(), Zero)
    );
    const granular::dissipationModel& dissipation = closures.dissipation();
    const scalarField Gamma(dissipation.Gamma(cells, divUc));
    const scalarField dGammadTheta(dissipation.dGammadT(cells, divUc));
    const scalarField dlnKdTheta(dissipation.dlnKdT(cells));
    label nRunaway = 0;
    label nDropped = 0;
    runawayCell = -1;
    forAll(Su, celli)
    {
        const scalar T0 = max(Theta[celli], VSMALL);
        const scalar H0 = production[celli];
        const scalar G0 = Gamma[celli];
        const scalar dG = dGammadTheta[celli];
        const scalar dS = 0.5 * H0 / T0 - dG;
        if (dS < 0)
        {
            Su[celli] = H0 - G0 - dS * T0;
            Sp[celli] = dS;
        }
        else
        {
            Su[celli] = H0;
            Sp[celli] = -max(G0, 0.0) / T0;
            // a negative (EKT, div U > 4/L sqrt(T/pi)) dissipation is left out
            nDropped += (G0 < 0);
        }
        // Past the maximum of Gamma/production the heating always wins: exact
        // for the homogeneous balance only; with transport (plane shear)
        // conduction and the walls can still carry the heat away (a cellwise
        // test stopped MKT at phi_mean = 0.6, which converges), so there a
        // runaway shows as Theta passing ThetaMax instead
        if (!solveU && H0 > G0 && 1.0 / T0 + dlnKdTheta[celli] <= 0)
        {
            ++nRunaway;
            runawayCell = (runawayCell < 0) ? celli : runawayCell;
        }
    }
    reduce(nRunaway, sumOp<label>());
    reduce(nDropped, sumOp<label>());
    limits.ektDropped = max(limits.ektDropped, nDropped);
    if (nRunaway)
    {
        ++runawayCount;
    }
    else
    {
        runawayCount = 0;
    }

    const volScalarField cTheta("cTheta", 1.5 * rho * alpha);

    tmp<fvScalarMatrix> tThetaEqn(cTheta() * fvm::ddt(Theta));
    fvScalarMatrix& ThetaEqn = tThetaEqn.ref();

    if (solveU)
    {
        const surfaceScalarField& alphaPhi = alphaPhiPtr();
        const surfaceScalarField cPhi("cPhi", 1.5 * rho * alphaPhi);

        // The grad-alpha heat flux; through a JJ wall only with the
        // conductive form, where dalpha/dn follows from dp/dn = 0
        surfaceScalarField qAlpha(
            "qAlpha",
            fvc::interpolate(kappaPhi) * fvc::snGrad(alpha) * mesh.magSf()
        );
        forAll(qAlpha.boundaryField(), patchi)
        {
            if (qAlpha.boundaryField()[patchi].coupled())
            {
                continue;
            }
            qAlpha.boundaryFieldRef()[patchi]
                = granular::wallAlphaHeatFlux(Theta.boundaryField()[patchi]);
        }

        // At uniform pressure grad alpha = -(p_T/p_alpha) grad Theta: the
        // effective conductivity kappa - kappaPhi p_T/p_alpha goes implicit
        // (bounded below by kappa/10), the rest of the flux explicit; the
        // sum is the flux kappa grad Theta + kappaPhi grad alpha exactly
        // kappa_eff once as a field: the floor's counts and kappaI from it
        const volScalarField kappaEff(
            "kappaEff",
            kappa
                - kappaPhi * p
                      / max(
                          Theta, dimensionedScalar(
                                     "ThetaSmall", sqr(dimVelocity), VSMALL
                                 )
                      )
                      / dpdalpha
        );
        const volScalarField kappaI("kappaI", max(kappaEff, 0.1 * kappa));
        {
            // the floor of kappaI, counted (stepLimits.H)
            label nFloor = 0, nNegative = 0;
            forAll(kappaEff, celli)
            {
                nFloor += (kappaEff[celli] < 0.1 * kappa[celli]);
                nNegative += (kappaEff[celli] < 0);
            }
            reduce(nFloor, sumOp<label>());
            reduce(nNegative, sumOp<label>());
            limits.kappaFloor = max(limits.kappaFloor, nFloor);
            limits.kappaNegative = max(limits.kappaNegative, nNegative);
        }
        const surfaceScalarField qExplicit(
            "qExplicit", qAlpha
                             + fvc::interpolate(kappa - kappaI)
                                   * fvc::snGrad(Theta) * mesh.magSf()
        );

        ThetaEqn += fvm::div(cPhi, Theta) - fvm::Sp(fvc::div(cPhi), Theta)
                    - fvm::laplacian(kappaI, Theta) - fvc::div(qExplicit)
                    + fvm::SuSp(
                        (p
                         / max(
                             Theta, dimensionedScalar(
                                        "ThetaSmall", sqr(dimVelocity), VSMALL
                                    )
                         ))()
                            * tdivU()(),
                        Theta
                    );
    }

    ThetaEqn -= Su + fvm::Sp(Sp, Theta);
    ThetaEqn.relax();
    ThetaEqn.solve();

    {
        // wall faces where the total-form condition floored kappa_eff
        label nWall = 0;
        forAll(Theta.boundaryField(), patchi)
        {
            nWall += granular::wallKappaFloored(Theta.boundaryField()[patchi]);
        }
        reduce(nWall, sumOp<label>());
        limits.wallKappaFloor = max(limits.wallKappaFloor, nWall);
    }

    // Bounds: said in the log, never silent
    {
        label nLow = 0;
        const scalar TLow = 1e-12 * max(gMax(Theta.primitiveField()), VSMALL);
        forAll(Theta, celli)
        {
            if (Theta[celli] < TLow)
            {
                Theta[celli] = TLow;
                ++nLow;
            }
        }
        reduce(nLow, sumOp<label>());
        limits.bounded += nLow;
        if (nLow)
        {
            Info << "BOUNDING Theta: " << nLow << " cells raised to " << TLow
                 << endl;
            Theta.correctBoundaryConditions();
        }
    }
}
