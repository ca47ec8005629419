/*---------------------------------------------------------------------------*\
Application
    granularFoam

Description
    Dry granular flow by kinetic theory: classical KT (Garzo-Dufty 1999 as
    MFIX codes it), MKT (the contact-duration correction K of the
    dissipation) and EKT (Jenkins 2007), docs/model.md sections 1-4 and 7.

    Fields: alpha (solid volume fraction), U (solid velocity, m/s), Theta
    (granular temperature per unit mass, m^2/s^2). No interstitial fluid.

    constant/granularProperties selects the model and the equations:
        equations (Theta);           homogeneous: the Theta balance in each
                                     cell, no transport; a uniform shear
                                     'shearRate' heats it (simple shear) or
                                     nothing does (homogeneous cooling)
        equations (alpha U Theta);   the full system (plane shear, any mesh)

    Balance equations (docs/model.md section 4):
        d(alpha)/dt + div(alpha U) = 0
        rho alpha DU/Dt = -grad p + div(2 eta S + lambda div(U) I) [+ rho alpha g]
        (3/2) rho alpha DTheta/Dt = div(kappa grad Theta + kappa_phi grad alpha)
                                   - sigma:grad U - Gamma K
    U is first solved with the momentum matrix (momentumPredictor, default
    on without gravity), then corrected with the face fluxes of the alpha
    equation. The particle pressure enters the alpha equation implicitly
    (a diffusion term with the face mobility alpha rAU dp/dalpha); alpha is
    then updated conservatively from the final face fluxes (Euler ddt), so
    the total solid volume is conserved to round-off. The dissipation is
    linearised in Theta (Newton where the net source decreases with Theta,
    else Picard) and is implicit. The pseudo-time stepping, its adaptive
    step and the steady test are one control (pseudoTimeControl.H, one
    class per job, system/fvSolution granularFoam); the models are run-time
    selected (granularClosures.H).

    What happened (end reason, steady, residual, steps taken back, bounded
    or limited) is written for programs to postProcessing/granularFoam/
    status.json (runStatus.H); -wallBudget <s> stops after the first step
    past that much wall time, its fields written.
\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "granularClosures.H"
#include "JohnsonJacksonGranularThetaFvPatchScalarField.H"
#include "OFstream.H"
#include "fixedGradientFvPatchFields.H"
#include "pseudoTimeControl.H"
#include "stepLimits.H"
#include "runStatus.H"

#include <chrono>

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

int
main(int argc, char* argv[])
{
    argList::addNote("Dry granular flow by kinetic theory (KT, MKT, EKT)");
    argList::addOption(
        "wallBudget", "seconds",
        "stop (fields written, status endReason wallBudget) after the first"
        " step past this much wall time"
    );

    const auto wallStart = std::chrono::steady_clock::now();

#include "postProcess.H"
#include "setRootCaseLists.H"
#include "createTime.H"

    // postProcessing/granularFoam/status.json: what happened, for programs
    runStatus status(runTime);
    const scalar wallBudget = args.getOrDefault<scalar>("wallBudget", 0);
#include "createMesh.H"
#include "createFields.H"

    stepLimits limits; // the limits that acted in this step

    // The transport coefficients from the closures at the current alpha, Theta
    const auto updateTransport = [&]() {
        closures.correct(
            alpha, Theta, p, dpdalpha, eta, lambda, kappa, kappaPhi
        );
    };
    // The wall gradient of alpha where it is fixedGradient (alphaWall.H)
    const auto alphaWall = [&]() {
#include "alphaWall.H"
    };
    updateTransport();

    pseudoTimeControl control(
        runTime, mesh, {alpha, Theta, UPtr, phiPtr, alphaPhiPtr}, solveU,
        hasGravity, updateTransport, alphaWall
    );
    status.track(control, limits);

    Info << "\nStarting time loop\n" << endl;

    label runawayCount = 0; // steps in a row with a cellwise runaway
    label runawayCell = -1; // a cell of the last runaway step (local)
    label alphaBounded = 0; // cells alpha's bounds acted on in this step

    while (control.loop())
    {
        // One pseudo-time step; a step the control does not accept is taken
        // back and solved again with a smaller deltaT
        do
        {
            alphaBounded = 0;
            limits.reset();
            for (label outer = 0; outer < control.nOuterCorrectors(); ++outer)
            {
                if (solveU)
                {
#include "UEqn.H"
#include "alphaEqn.H"
                }
                updateTransport();
#include "ThetaEqn.H"
                if (solveU)
                {
                    alphaWall();
                }
                updateTransport();
            }
        } while (!control.accept(alphaBounded));
        limits.report(Info, runTime.timeName());

#include "checks.H"
        control.checkSteady();
        status.accepted(); // as many as the log's "residual = " lines
#include "writeSeries.H"

        runTime.write();

        control.converge();
        control.checkWallBudget(
            wallBudget, std::chrono::duration<double>(
                            std::chrono::steady_clock::now() - wallStart
                        )
                            .count()
        );
        if (runTime.writeTime())
        {
            status.write();
        }
    }

    control.report();
    limits.summary(Info);
    status.end(control.endReason(), control.message());

    runTime.printExecutionTime(Info);
    Info << "End\n" << endl;

    return 0;
}
