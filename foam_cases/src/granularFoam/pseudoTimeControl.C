#include "pseudoTimeControl.H"
#include "granularClosures.H"
#include "runStatus.H"

#include <iomanip>
#include <sstream>

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::pseudoTimeControl::pseudoTimeControl
(
    Time& runTime,
    const fvMesh& mesh,
    const state& fields,
    bool solveU,
    std::function<void()> updateTransport,
    std::function<void()> alphaWall
)
:
    runTime_(runTime),
    mesh_(mesh),
    fields_(fields),
    solveU_(solveU),
    updateTransport_(updateTransport),
    alphaWall_(alphaWall),
    totalVolume_(gSum(mesh.V())),
    solidVolume0_(gSum(fields.alpha.primitiveField()*mesh.V())),
    steady_(false),
    settled_(false),
    stopped_(false),
    message_(),
    lastResidual_(GREAT),
    nStallCuts_(0),
    deltaTCeiling_(runTime.deltaTValue()),
    blockLogResidual_(0),
    blockSteps_(0),
    blockRises_(0),
    previousResidual_(GREAT),
    lastBlockMean_(GREAT),
    acceptedSinceCut_(0),
    nRejected_(0),
    lastNorm_(-1)
{
    read();

    const dictionary controls
    (
        mesh_.solutionDict().subOrEmptyDict("granularFoam")
    );
    adaptiveTimeStep_ =
        solveU_ && steadyTolerance_ > 0
     && controls.getOrDefault<bool>("adaptiveTimeStep", true);
    deltaTMax_ = runTime_.deltaTValue();
    maxThetaChange_ = controls.getOrDefault<scalar>("maxThetaChange", 100);
    growSteps_ = controls.getOrDefault<label>("growSteps", 10);
    minDeltaTFraction_ =
        controls.getOrDefault<scalar>("minDeltaTFraction", 1e-6);
    if (maxThetaChange_ <= 1)
    {
        FatalIOErrorInFunction(controls)
            << "entry 'maxThetaChange' = " << maxThetaChange_
            << " is out of range: allowed > 1" << exit(FatalIOError);
    }
    if (growSteps_ < 1)
    {
        FatalIOErrorInFunction(controls)
            << "entry 'growSteps' = " << growSteps_
            << " is out of range: allowed >= 1" << exit(FatalIOError);
    }
    if (minDeltaTFraction_ <= 0 || minDeltaTFraction_ >= 1)
    {
        FatalIOErrorInFunction(controls)
            << "entry 'minDeltaTFraction' = " << minDeltaTFraction_
            << " is out of range: allowed (0, 1)" << exit(FatalIOError);
    }
    stallSteps_ = controls.getOrDefault<label>("stallSteps", 400);
    if (stallSteps_ < 1)
    {
        FatalIOErrorInFunction(controls)
            << "entry 'stallSteps' = " << stallSteps_
            << " is out of range: allowed >= 1" << exit(FatalIOError);
    }
    stallCuts_ = controls.getOrDefault<label>("stallCuts", 3);
}


// * * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * //

void Foam::pseudoTimeControl::read()
{
    const dictionary controls
    (
        mesh_.solutionDict().subOrEmptyDict("granularFoam")
    );
    nOuterCorrectors_ = controls.getOrDefault<label>("nOuterCorrectors", 1);
    const scalar steadyTolerance =
        controls.getOrDefault<scalar>("steadyTolerance", 0);
    ThetaMax_ = controls.getOrDefault<scalar>("ThetaMax", 1e6);
    pseudoTransient_ = controls.getOrDefault<bool>("pseudoTransient", false);
    accelerate_ = controls.getOrDefault<bool>("accelerate", false);
    accelerateWindow_ = controls.getOrDefault<label>("accelerateWindow", 20);
    accelerateTolerance_ =
        controls.getOrDefault<scalar>("accelerateTolerance", 2e-3);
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
            scalar* tol =
                name == "Theta" ? &tolTheta_
              : name == "U" ? &tolU_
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


void Foam::pseudoTimeControl::printTime() const
{
    Info<< "Time = " << runTime_.timeName() << nl << endl;
}


void Foam::pseudoTimeControl::say(const OStringStream& line)
{
    message_ = line.str();
    Info<< message_.c_str() << endl;
}


void Foam::pseudoTimeControl::resetRatios()
{
    ratios_.clear();
    lastNorm_ = -1;
}


void Foam::pseudoTimeControl::correctAlpha()
{
    volScalarField& alpha = fields_.alpha;
    alpha.correctBoundaryConditions();
    bool outside = false;
    forAll(alpha.boundaryField(), patchi)
    {
        const fvPatchScalarField& ab = alpha.boundaryField()[patchi];
        if (!ab.coupled() && ab.size())
        {
            outside = outside || min(ab) <= 0 || max(ab) >= granular::phiMax;
        }
    }
    reduce(outside, orOp<bool>());
    if (outside)
    {
        alphaWall_();
    }
}


void Foam::pseudoTimeControl::reject(const std::string& failure)
{
    const scalar dtFailed = runTime_.deltaTValue();
    const scalar dtNew = 0.25*dtFailed;
    if (dtNew < minDeltaTFraction_*deltaTMax_)
    {
        runStatus::failing("noConvergence");
        FatalErrorInFunction
            << "NO CONVERGENCE at time " << runTime_.timeName()
            << ": the step fails (" << failure.c_str()
            << ") even with the pseudo-time step cut to " << dtFailed
            << " s, below minDeltaTFraction*deltaT = "
            << minDeltaTFraction_*deltaTMax_
            << " s: no steady state was reached from this start"
            << exit(FatalError);
    }
    ++nRejected_;
    Info<< "REJECTED step at time " << runTime_.timeName() << ": "
        << failure.c_str() << "; deltaT " << dtFailed << " -> " << dtNew
        << endl;

    volScalarField& alpha = fields_.alpha;
    volScalarField& Theta = fields_.Theta;
    volVectorField& U = fields_.U();
    Theta.primitiveFieldRef() = Theta.oldTime().primitiveField();
    alpha.primitiveFieldRef() = alpha.oldTime().primitiveField();
    U.primitiveFieldRef() = U.oldTime().primitiveField();
    fields_.phi() = phiStart_();
    fields_.alphaPhi() = alphaPhiStart_();
    correctAlpha();
    updateTransport_();
    U.correctBoundaryConditions();
    Theta.correctBoundaryConditions();
    alphaWall_();
    updateTransport_();

    runTime_.setDeltaT(dtNew, false);
    runTime_.setTime
    (
        runTime_.value() - dtFailed + dtNew, runTime_.timeIndex()
    );
    acceptedSinceCut_ = 0;
    resetRatios();
    printTime();
}


void Foam::pseudoTimeControl::checkSteady()
{
    // The largest relative change per time step of Theta, alpha and U (per
    // controlDict's deltaT in the adaptive mode)
    const volScalarField& alpha = fields_.alpha;
    const volScalarField& Theta = fields_.Theta;
    // A cut pseudo-time step must not pass for convergence: the change per
    // step is scaled to the step of controlDict (linear in deltaT near the
    // steady state), so a state still drifting is never called steady
    const scalar scale =
        adaptiveTimeStep_ ? deltaTMax_/runTime_.deltaTValue() : 1;
    const scalar dT =
        gMax(mag(Theta.primitiveField() - Theta.oldTime().primitiveField()))
       /max(gMax(mag(Theta.primitiveField())), VSMALL);
    scalar residual = dT;
    // every tested field below its tolerance (a tolerance 0: not tested)
    bool below = tolTheta_ <= 0 || scale*dT < tolTheta_;
    if (solveU_)
    {
        const volVectorField& U = fields_.U();
        const scalar dU =
            gMax(mag(U.primitiveField() - U.oldTime().primitiveField()))
           /max(gMax(mag(U.primitiveField())), VSMALL);
        const scalar dA =
            gMax(mag(alpha.primitiveField() - alpha.oldTime().primitiveField()))
           /max(gMax(alpha.primitiveField()), VSMALL);
        residual = max(residual, max(dU, dA));
        below =
            below
         && (tolU_ <= 0 || scale*dU < tolU_)
         && (tolAlpha_ <= 0 || scale*dA < tolAlpha_);
        Info<< "  residuals: Theta " << dT << " U " << dU << " alpha " << dA
            << endl;
    }
    residual *= scale;
    lastResidual_ = residual;

    Info<< "residual = " << residual << "  mean(Theta) = "
        << gSum(Theta.primitiveField()*mesh_.V())/totalVolume_;
    if (solveU_)
    {
        Info<< "  solid volume change = "
            << (gSum(alpha.primitiveField()*mesh_.V()) - solidVolume0_)
              /solidVolume0_;
    }
    Info<< nl << endl;

    if (steadyTolerance_ > 0 && below)
    {
        steady_ = true;
        OStringStream line;
        line.precision(Sout.precision());  // numbers as Info writes them
        line<< "STEADY: residual " << residual << " < steadyTolerance "
            << steadyTolerance_ << " at time " << runTime_.timeName();
        say(line);
    }
}


void Foam::pseudoTimeControl::extrapolate()
{
    // The segregated pseudo-time iteration of plane shear ends in one smooth,
    // slowly decaying mode (solids drifting to the core while Theta follows):
    // the increments shrink by a nearly constant ratio r per step. When r
    // has been constant to accelerateTolerance over accelerateWindow steps,
    // the state jumps to the limit of that geometric sequence,
    // X + r/(1-r) dX, with dX the last increment; the jump is limited so
    // that Theta and alpha stay within half their distance to the bounds.
    // dX of alpha sums to zero (conservative update), so the jump conserves
    // the solid volume. The steady state is the one of the plain iteration:
    // the jump only shortens the way there.
    volScalarField& alpha = fields_.alpha;
    volScalarField& Theta = fields_.Theta;
    volVectorField& U = fields_.U();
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

    if (lastNorm_ > 0 && norm > 0)
    {
        ratios_.append(norm/lastNorm_);
    }
    lastNorm_ = norm;

    if (ratios_.size() < accelerateWindow_)
    {
        return;
    }
    const label n = ratios_.size();
    scalar mean = 0;
    for (label i = n - accelerateWindow_; i < n; ++i) mean += ratios_[i];
    mean /= accelerateWindow_;
    scalar dev = 0;
    for (label i = n - accelerateWindow_; i < n; ++i)
    {
        dev = max(dev, mag(ratios_[i] - mean));
    }
    if (debugAccelerate_)
    {
        Info<< "accelerate: ratio mean " << mean << " max deviation " << dev
            << endl;
    }
    if (!(mean > 0.5 && mean < 1 && dev < accelerateTolerance_*mean))
    {
        return;
    }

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
            factor = min(factor, 0.5*(granular::phiMax - alpha[celli])/dA);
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
    const vectorField dU(U.primitiveField() - U.oldTime().primitiveField());
    Theta.primitiveFieldRef() += factor*dTheta;
    alpha.primitiveFieldRef() += factor*dAlpha;
    U.primitiveFieldRef() += factor*dU;
    Theta.correctBoundaryConditions();
    correctAlpha();
    U.correctBoundaryConditions();
    updateTransport_();

    resetRatios();
}


void Foam::pseudoTimeControl::adaptStep()
{
    blockLogResidual_ += Foam::log(max(lastResidual_, VSMALL));
    blockRises_ += (lastResidual_ > previousResidual_);
    previousResidual_ = lastResidual_;
    if (++blockSteps_ >= max(stallSteps_/2, 1))
    {
        const scalar blockMean = blockLogResidual_/blockSteps_;
        if
        (
            blockMean > lastBlockMean_ + Foam::log(0.9)
         && blockRises_ > 0.3*blockSteps_
         && blockMean < Foam::log(1000*steadyTolerance_)
         && 0.25*runTime_.deltaTValue() >= minDeltaTFraction_*deltaTMax_
        )
        {
            if (nStallCuts_++ >= stallCuts_)
            {
                // a limit cycle of relative amplitude ~lastResidual around a
                // state that no longer drifts: written and said, not steady
                settled_ = true;
                OStringStream line;
                line.precision(Sout.precision());  // numbers as Info writes them
                line<< "NOT STEADY: the iteration settled at residual "
                    << lastResidual_ << " > steadyTolerance "
                    << steadyTolerance_
                    << " (a limit cycle of that relative amplitude; "
                    << stallCuts_
                    << " cuts of deltaT did not remove it) at time "
                    << runTime_.timeName();
                say(line);
                runTime_.writeNow();
            }
            else
            {
                deltaTCeiling_ = 0.25*runTime_.deltaTValue();
                Info<< "STALLED: the residual fell by less than 10 % over "
                    << blockSteps_ << " steps and rose in " << blockRises_
                    << " of them; deltaT " << runTime_.deltaTValue()
                    << " -> " << deltaTCeiling_ << " for the rest of the run"
                    << endl;
                runTime_.setDeltaT(deltaTCeiling_, false);
                acceptedSinceCut_ = 0;
                resetRatios();
            }
            lastBlockMean_ = GREAT;
        }
        else
        {
            lastBlockMean_ = blockMean;
        }
        blockLogResidual_ = 0;
        blockSteps_ = 0;
        blockRises_ = 0;
    }
    if
    (
        runTime_.deltaTValue() < deltaTCeiling_
     && ++acceptedSinceCut_ >= growSteps_
    )
    {
        runTime_.setDeltaT
        (
            min(2*runTime_.deltaTValue(), deltaTCeiling_), false
        );
        acceptedSinceCut_ = 0;
        resetRatios();
    }
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

bool Foam::pseudoTimeControl::loop()
{
    if (steady_ || settled_ || stopped_ || !runTime_.run())
    {
        return false;
    }
    read();
    runTime_++;
    printTime();
    if (adaptiveTimeStep_)
    {
        phiStart_.reset
        (
            new surfaceScalarField("phiStart", fields_.phi())
        );
        alphaPhiStart_.reset
        (
            new surfaceScalarField("alphaPhiStart", fields_.alphaPhi())
        );
    }
    return true;
}


bool Foam::pseudoTimeControl::accept(const label alphaBounded)
{
    if (!adaptiveTimeStep_)
    {
        return true;
    }
    const volScalarField& alpha = fields_.alpha;
    const volScalarField& Theta = fields_.Theta;
    OStringStream failure;
    const scalarField& T = Theta.primitiveField();
    const scalarField& T0 = Theta.oldTime().primitiveField();
    const bool finite =
        std::isfinite(gSum(T))
     && std::isfinite(gSum(alpha.primitiveField()))
     && std::isfinite(gSum(magSqr(fields_.U().primitiveField())));
    if (!finite)
    {
        failure << "non-finite alpha, U or Theta";
    }
    else if (alphaBounded > 0)
    {
        failure << "alpha left (0, " << granular::phiMax << ") in "
            << alphaBounded << " cells";
    }
    else if (gMax(T) > ThetaMax_)
    {
        failure << "max Theta " << gMax(T) << " > ThetaMax " << ThetaMax_;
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
        if (change <= maxThetaChange_)
        {
            return true;
        }
        failure << "Theta changed by a factor " << change
            << " > maxThetaChange " << maxThetaChange_ << " in one step";
    }
    reject(failure.str());
    return false;
}


void Foam::pseudoTimeControl::converge()
{
    if (steady_ && !runTime_.writeTime())
    {
        runTime_.writeNow();
    }
    if (accelerate_ && solveU_ && !steady_)
    {
        extrapolate();
    }
    if (adaptiveTimeStep_ && !steady_)
    {
        adaptStep();
    }
}


Foam::word Foam::pseudoTimeControl::endReason() const
{
    return
        steady_ ? "steady"
      : settled_ ? "settled"
      : stopped_ ? "wallBudget"
      : "endTime";
}


void Foam::pseudoTimeControl::checkWallBudget
(
    const scalar wallBudget,
    scalar elapsed
)
{
    if
    (
        wallBudget <= 0 || steady_ || settled_
     || runTime_.value() >= runTime_.endTime().value() - 0.5*runTime_.deltaTValue()
    )
    {
        return;
    }
    reduce(elapsed, maxOp<scalar>());
    if (elapsed <= wallBudget)
    {
        return;
    }
    stopped_ = true;
    OStringStream line;
    line.precision(Sout.precision());  // numbers as Info writes them
    std::ostringstream seconds;
    seconds << std::fixed << std::setprecision(2) << elapsed;
    line<< "WALL BUDGET: stopped at time " << runTime_.timeName() << " after "
        << seconds.str().c_str() << " s of wall time (-wallBudget " << wallBudget
        << " s), residual " << lastResidual_ << "; the fields of this time"
        << " are written";
    say(line);
    runTime_.writeNow();
}


void Foam::pseudoTimeControl::report()
{
    if (nRejected_)
    {
        Info<< "REJECTED STEPS: " << nRejected_
            << " pseudo-time steps were taken back and retried smaller"
            << endl;
    }
    if (steadyTolerance_ > 0 && !steady_ && !settled_ && !stopped_)
    {
        OStringStream line;
        line.precision(Sout.precision());  // numbers as Info writes them
        line<< "NOT STEADY: the end time " << runTime_.timeName()
            << " was reached with residual " << lastResidual_
            << " > steadyTolerance " << steadyTolerance_;
        say(line);
    }
}
