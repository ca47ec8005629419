// Continuity with the particle pressure implicit: the solid volume flux is
//   alphaPhi = alpha_f [phiHbyA + rAU_f (rho alpha)_f g.Sf - rAU_f snGrad(p)|Sf|]
// with snGrad(p) linearised about the current alpha* through dp/dalpha:
//   snGrad(p) = snGrad(p*) + (dp/dalpha)_f snGrad(alpha - alpha*).
// No flux through non-coupled patches (walls).
{
    if (hasGravity && control.pseudoTransient())
    {
        // with the inertial mobility the weight of the whole bed drives the
        // start at deltaT/(rho alpha): the velocities and their viscous
        // heating grow without bound (measured: Theta 6.4e-5 -> 3e4 m^2/s^2
        // in a bed at rest), and with the former cell-centred gravity the
        // steady state was not hydrostatic (grad p 99 % short of rho alpha g)
        FatalErrorInFunction
            << "entry 'pseudoTransient' = true (system/fvSolution,"
            << " granularFoam) is not supported with gravity (entry 'g' of"
            << " constant/granularProperties): set pseudoTransient false"
            << exit(FatalError);
    }
    const surfaceScalarField alphaf("alphaf", fvc::interpolate(alpha));
    // the particle-pressure mobility (pseudoTransient: pseudoTimeControl.H)
    surfaceScalarField rAUp("rAUp", rAUf);
    if (control.pseudoTransient())
    {
        rAUp = max(rAUf, fvc::interpolate(runTime.deltaT() / alphaRho));
    }
    // The body force as a face flux with the pressure's mobility (as the
    // buoyant solvers do): at rest the faces balance snGrad(p) against
    // (rho alpha)_f g.n exactly, pseudoTransient or not (a cell-centred
    // force in HbyA is balanced with rAU_f, and its reconstruction next to
    // a wall, where no pressure flux acts, leaves a spurious velocity)
    surfaceScalarField phiG(
        "phiG", rAUp * fvc::interpolate(alphaRho) * (g & mesh.Sf())
    );
    surfaceScalarField phiP("phiP", rAUp * fvc::snGrad(p) * mesh.magSf());
    surfaceScalarField Dp("Dp", alphaf * rAUp * fvc::interpolate(dpdalpha));
    forAll(phiP.boundaryField(), patchi)
    {
        if (!phiP.boundaryField()[patchi].coupled())
        {
            phiP.boundaryFieldRef()[patchi] = 0;
            Dp.boundaryFieldRef()[patchi] = 0;
            phiHbyA.boundaryFieldRef()[patchi] = 0;
            phiG.boundaryFieldRef()[patchi] = 0;
        }
    }

    const surfaceScalarField alphaPhiStar(
        "alphaPhiStar", hasGravity ? alphaf * (phiHbyA + phiG - phiP)
                                   : alphaf * (phiHbyA - phiP)
    );

    // solved for the increment dAlpha = alpha - alpha* (round-off relative
    // to the increment, not to alpha: the flux correction Dp snGrad(dAlpha)
    // is no difference of nearly equal numbers times a large Dp)
    volScalarField dAlpha(
        IOobject("dAlpha", runTime.timeName(), mesh), mesh,
        dimensionedScalar(dimless, Zero), alpha.boundaryField().types()
    );
    const dimensionedScalar rDeltaT(1.0 / runTime.deltaT());
    fvScalarMatrix alphaEqn(
        fvm::Sp(rDeltaT, dAlpha) + rDeltaT * (alpha - alpha.oldTime())
        + fvc::div(alphaPhiStar) - fvm::laplacian(Dp, dAlpha)
    );
    alphaEqn.solve(mesh.solver("alpha"));

    alphaPhi = alphaPhiStar - Dp * fvc::snGrad(dAlpha) * mesh.magSf();
    forAll(alphaPhi.boundaryField(), patchi)
    {
        if (!alphaPhi.boundaryField()[patchi].coupled())
        {
            alphaPhi.boundaryFieldRef()[patchi] = 0;
        }
    }

    // The conservative update from the final fluxes (Euler): the total
    // solid volume changes only by round-off
    alpha.primitiveFieldRef()
        = alpha.oldTime().primitiveField()
          - runTime.deltaTValue() * fvc::div(alphaPhi)().primitiveField();
    alpha.correctBoundaryConditions();
    alphaWall();

    // Bounds: said in the log, never silent
    {
        label nLow = 0, nHigh = 0;
        const scalar aLow = 1e-6;
        const scalar aHigh = granular::phiMax - 1e-6;
        forAll(alpha, celli)
        {
            if (alpha[celli] < aLow)
            {
                alpha[celli] = aLow;
                ++nLow;
            }
            else if (alpha[celli] > aHigh)
            {
                alpha[celli] = aHigh;
                ++nHigh;
            }
        }
        reduce(nLow, sumOp<label>());
        reduce(nHigh, sumOp<label>());
        alphaBounded += nLow + nHigh;
        limits.bounded += nLow + nHigh;
        if (nLow || nHigh)
        {
            Info << "BOUNDING alpha: " << nLow << " cells raised to " << aLow
                 << ", " << nHigh << " cells lowered to " << aHigh
                 << " (random close packing " << granular::phiMax
                 << "); mass is no longer conserved exactly" << endl;
            alpha.correctBoundaryConditions();
            // the wall gradient was set from the unbounded cells: where it
            // now puts a wall value outside (0, phi_max), set it again
            bool outside = false;
            forAll(alpha.boundaryField(), patchi)
            {
                const fvPatchScalarField& ab = alpha.boundaryField()[patchi];
                if (!ab.coupled() && ab.size())
                {
                    outside = outside || min(ab) <= 0
                              || max(ab) >= granular::phiMax;
                }
            }
            if (returnReduce(outside, orOp<bool>()))
            {
                alphaWall();
            }
        }
    }

    // Volumetric flux and velocity consistent with the solid flux
    phi = alphaPhi / alphaf;
    U = HbyA + rAU * fvc::reconstruct((phi - phiHbyA) / rAUf);
    U.correctBoundaryConditions();
}
