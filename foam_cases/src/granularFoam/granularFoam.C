/*---------------------------------------------------------------------------*\
Application
    granularFoam

Description
    Dry granular flow by kinetic theory: classical KT (Garzo-Dufty 1999 as
    MFIX codes it), MKT (the contact-duration correction K of the
    dissipation) and EKT (Jenkins 2007), model.md sections 1-4 and 7.

    Fields: alpha (solid volume fraction), U (solid velocity, m/s), Theta
    (granular temperature per unit mass, m^2/s^2). No interstitial fluid.

    constant/granularProperties selects the model and the equations:
        equations (Theta);           homogeneous: the Theta balance in each
                                     cell, no transport; a uniform shear
                                     'shearRate' heats it (simple shear) or
                                     nothing does (homogeneous cooling)
        equations (alpha U Theta);   the full system (plane shear, any mesh)

    Balance equations (model.md sec. 4):
        d(alpha)/dt + div(alpha U) = 0
        rho alpha DU/Dt = -grad p + div(2 eta S + lambda div(U) I) [+ rho alpha g]
        (3/2) rho alpha DTheta/Dt = div(kappa grad Theta + kappa_phi grad alpha)
                                   - sigma:grad U - Gamma K
    The particle pressure enters the alpha equation implicitly (a diffusion
    term with the face mobility alpha rAU dp/dalpha); alpha is then updated
    conservatively from the final face fluxes (Euler ddt), so the total
    solid volume is conserved to round-off. The dissipation is linearised
    in Theta (Newton where the net source decreases with Theta, else
    Picard) and is implicit. Steady state by residual control
    (system/fvSolution granularFoam.steadyTolerance).
\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "granularClosures.H"
#include "JohnsonJacksonGranularThetaFvPatchScalarField.H"
#include "OFstream.H"
#include "fixedGradientFvPatchFields.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "Dry granular flow by kinetic theory (KT, MKT, EKT)"
    );

    #include "postProcess.H"
    #include "setRootCaseLists.H"
    #include "createTime.H"
    #include "createMesh.H"
    #include "readControls.H"
    #include "createFields.H"

    Info<< "\nStarting time loop\n" << endl;

    label runawayCount = 0;
    bool steady = false;
    DynamicList<scalar> ratios;
    scalar lastNorm = -1;
    #include "createStepControl.H"

    while (runTime.run())
    {
        #include "readControls.H"
        runTime++;
        #include "saveStep.H"

        // One pseudo-time step; in the adaptive (steady plane-shear) mode a
        // step that fails is taken back and retried with a quarter of deltaT
        while (true)
        {
            alphaBounded = 0;
            for (label outer = 0; outer < nOuterCorrectors; ++outer)
            {
                if (solveU)
                {
                    #include "UEqn.H"
                    #include "alphaEqn.H"
                }
                #include "updateTransport.H"
                #include "ThetaEqn.H"
                if (solveU)
                {
                    #include "alphaWall.H"
                }
                #include "updateTransport.H"
            }
            #include "rejectStep.H"
        }

        #include "checks.H"
        #include "writeSeries.H"

        runTime.write();

        #include "steadyCheck.H"
        #include "accelerate.H"
        #include "growStep.H"

        if (steady || settled)
        {
            break;
        }
    }

    if (nRejected)
    {
        Info<< "REJECTED STEPS: " << nRejected
            << " pseudo-time steps were taken back and retried smaller" << endl;
    }
    if (steadyTolerance > 0 && !steady && !settled)
    {
        Info<< "NOT STEADY: the end time " << runTime.timeName()
            << " was reached with residual " << lastResidual
            << " > steadyTolerance " << steadyTolerance << endl;
    }

    runTime.printExecutionTime(Info);
    Info<< "End\n" << endl;

    return 0;
}
