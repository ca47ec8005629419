#include "steadyTest.H"

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::steadyTest::steadyTest(
    const fvMesh& mesh, const pseudoTimeState& state, bool solveU
)
    : mesh_(mesh),
      state_(state),
      solveU_(solveU),
      totalVolume_(gSum(mesh.V())),
      solidVolume0_(gSum(state.alpha().primitiveField() * mesh.V())),
      steady_(false),
      lastResidual_(GREAT)
{
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

bool
Foam::steadyTest::check(const pseudoTimeEntries& entries, const scalar scale)
{
    // The largest relative change per time step of Theta, alpha and U (per
    // controlDict's deltaT in the adaptive mode)
    const volScalarField& alpha = state_.alpha();
    const volScalarField& Theta = state_.Theta();
    const scalar tolTheta = entries.tolTheta();
    const scalar dT
        = gMax(mag(Theta.primitiveField() - Theta.oldTime().primitiveField()))
          / max(gMax(mag(Theta.primitiveField())), VSMALL);
    scalar residual = dT;
    // every tested field below its tolerance (a tolerance 0: not tested)
    bool below = tolTheta <= 0 || scale * dT < tolTheta;
    if (solveU_)
    {
        const volVectorField& U = state_.U();
        const scalar tolU = entries.tolU();
        const scalar tolAlpha = entries.tolAlpha();
        const scalar dU
            = gMax(mag(U.primitiveField() - U.oldTime().primitiveField()))
              / max(gMax(mag(U.primitiveField())), VSMALL);
        const scalar dA
            = gMax(
                  mag(alpha.primitiveField() - alpha.oldTime().primitiveField())
              )
              / max(gMax(alpha.primitiveField()), VSMALL);
        residual = max(residual, max(dU, dA));
        below = below && (tolU <= 0 || scale * dU < tolU)
                && (tolAlpha <= 0 || scale * dA < tolAlpha);
        Info << "  residuals: Theta " << dT << " U " << dU << " alpha " << dA
             << endl;
    }
    residual *= scale;
    lastResidual_ = residual;

    Info << "residual = " << residual << "  mean(Theta) = "
         << gSum(Theta.primitiveField() * mesh_.V()) / totalVolume_;
    if (solveU_)
    {
        Info << "  solid volume change = "
             << (gSum(alpha.primitiveField() * mesh_.V()) - solidVolume0_)
                    / solidVolume0_;
    }
    Info << nl << endl;

    if (entries.steadyTolerance() > 0 && below)
    {
        steady_ = true;
        return true;
    }
    return false;
}
