#include "pseudoTimeEntries.H"

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::pseudoTimeEntries::pseudoTimeEntries(
    const fvMesh& mesh, bool solveU, bool predictorDefault
)
    : mesh_(mesh),
      solveU_(solveU),
      predictorDefault_(predictorDefault)
{
    read();
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::dictionary
Foam::pseudoTimeEntries::controls() const
{
    return mesh_.solutionDict().subOrEmptyDict("granularFoam");
}


void
Foam::pseudoTimeEntries::read()
{
    const dictionary controls(this->controls());
    nOuterCorrectors_ = controls.getOrDefault<label>("nOuterCorrectors", 1);
    momentumPredictor_
        = controls.getOrDefault<bool>("momentumPredictor", predictorDefault_);
    const scalar steadyTolerance
        = controls.getOrDefault<scalar>("steadyTolerance", 0);
    ThetaMax_ = controls.getOrDefault<scalar>("ThetaMax", 1e6);
    pseudoTransient_ = controls.getOrDefault<bool>("pseudoTransient", false);
    accelerate_ = controls.getOrDefault<bool>("accelerate", false);
    accelerateWindow_ = controls.getOrDefault<label>("accelerateWindow", 20);
    accelerateTolerance_
        = controls.getOrDefault<scalar>("accelerateTolerance", 2e-3);
    debugAccelerate_ = controls.getOrDefault<bool>("debugAccelerate", false);
    runawaySteps_ = controls.getOrDefault<label>("runawaySteps", 20);
    if (nOuterCorrectors_ < 1)
    {
        FatalIOErrorInFunction(controls)
            << "entry 'nOuterCorrectors' = " << nOuterCorrectors_
            << " is out of range: allowed >= 1" << exit(FatalIOError);
    }
    if (steadyTolerance < 0)
    {
        FatalIOErrorInFunction(controls)
            << "entry 'steadyTolerance' = " << steadyTolerance
            << " is out of range: allowed >= 0" << exit(FatalIOError);
    }
    tolTheta_ = tolU_ = tolAlpha_ = steadyTolerance;

    // residualControl as the stock solvers spell it, on this solver's
    // residual (the relative change of a field per step)
    const dictionary* rcPtr = controls.findDict("residualControl");
    if (rcPtr)
    {
        const dictionary& rc = *rcPtr;
        for (const entry& e : rc)
        {
            const word& name = e.keyword();
            scalar* tol = name == "Theta"   ? &tolTheta_
                          : name == "U"     ? &tolU_
                          : name == "alpha" ? &tolAlpha_
                                            : nullptr;
            if (!tol)
            {
                FatalIOErrorInFunction(rc)
                    << "residualControl entry '" << name
                    << "' names no field granularFoam tests: allowed "
                    << "Theta, U, alpha" << exit(FatalIOError);
            }
            *tol = rc.get<scalar>(name);
            if (*tol < 0)
            {
                FatalIOErrorInFunction(rc)
                    << "residualControl entry '" << name << "' = " << *tol
                    << " is out of range: allowed >= 0" << exit(FatalIOError);
            }
        }
    }
    steadyTolerance_ = tolTheta_;
    if (solveU_)
    {
        steadyTolerance_ = max(steadyTolerance_, max(tolU_, tolAlpha_));
    }
}
