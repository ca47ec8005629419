#include "stepSizeControl.H"
#include "granularClosures.H"
#include "runStatus.H"

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::stepSizeControl::stepSizeControl(
    Time& runTime,
    const pseudoTimeState& state,
    const pseudoTimeEntries& entries,
    bool solveU
)
    : runTime_(runTime),
      state_(state),
      nStallCuts_(0),
      deltaTCeiling_(runTime.deltaTValue()),
      blockLogResidual_(0),
      blockSteps_(0),
      blockRises_(0),
      previousResidual_(GREAT),
      lastBlockMean_(GREAT),
      acceptedSinceCut_(0),
      nRejected_(0)
{
    const dictionary controls(entries.controls());
    adaptive_ = solveU && entries.steadyTolerance() > 0
                && controls.getOrDefault<bool>("adaptiveTimeStep", true);
    deltaTMax_ = runTime_.deltaTValue();
    maxThetaChange_ = controls.getOrDefault<scalar>("maxThetaChange", 100);
    growSteps_ = controls.getOrDefault<label>("growSteps", 10);
    minDeltaTFraction_
        = controls.getOrDefault<scalar>("minDeltaTFraction", 1e-6);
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

void
Foam::stepSizeControl::reject(const std::string& failure)
{
    const scalar dtFailed = runTime_.deltaTValue();
    const scalar dtNew = 0.25 * dtFailed;
    if (dtNew < minDeltaTFraction_ * deltaTMax_)
    {
        runStatus::failing("noConvergence");
        FatalErrorInFunction
            << "NO CONVERGENCE at time " << runTime_.timeName()
            << ": the step fails (" << failure.c_str()
            << ") even with the pseudo-time step cut to " << dtFailed
            << " s, below minDeltaTFraction*deltaT = "
            << minDeltaTFraction_ * deltaTMax_
            << " s: no steady state was reached from this start"
            << exit(FatalError);
    }
    ++nRejected_;
    Info << "REJECTED step at time " << runTime_.timeName() << ": "
         << failure.c_str() << "; deltaT " << dtFailed << " -> " << dtNew
         << endl;

    volScalarField& alpha = state_.alpha();
    volScalarField& Theta = state_.Theta();
    volVectorField& U = state_.U();
    Theta.primitiveFieldRef() = Theta.oldTime().primitiveField();
    alpha.primitiveFieldRef() = alpha.oldTime().primitiveField();
    U.primitiveFieldRef() = U.oldTime().primitiveField();
    state_.phi() = phiStart_();
    state_.alphaPhi() = alphaPhiStart_();
    state_.correctAlpha();
    state_.updateTransport();
    U.correctBoundaryConditions();
    Theta.correctBoundaryConditions();
    state_.alphaWall();
    state_.updateTransport();

    runTime_.setDeltaT(dtNew, false);
    runTime_.setTime(runTime_.value() - dtFailed + dtNew, runTime_.timeIndex());
    acceptedSinceCut_ = 0;
    printTime(runTime_);
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::scalar
Foam::stepSizeControl::residualScale() const
{
    return adaptive_ ? deltaTMax_ / runTime_.deltaTValue() : 1;
}


void
Foam::stepSizeControl::start()
{
    if (adaptive_)
    {
        phiStart_.reset(new surfaceScalarField("phiStart", state_.phi()));
        alphaPhiStart_.reset(
            new surfaceScalarField("alphaPhiStart", state_.alphaPhi())
        );
    }
}


bool
Foam::stepSizeControl::accept(const label alphaBounded, const scalar ThetaMax)
{
    if (!adaptive_)
    {
        return true;
    }
    const volScalarField& alpha = state_.alpha();
    const volScalarField& Theta = state_.Theta();
    OStringStream failure;
    const scalarField& T = Theta.primitiveField();
    const scalarField& T0 = Theta.oldTime().primitiveField();
    const bool finite
        = std::isfinite(gSum(T)) && std::isfinite(gSum(alpha.primitiveField()))
          && std::isfinite(gSum(magSqr(state_.U().primitiveField())));
    if (!finite)
    {
        failure << "non-finite alpha, U or Theta";
    }
    else if (alphaBounded > 0)
    {
        failure << "alpha left (0, " << granular::phiMax << ") in "
                << alphaBounded << " cells";
    }
    else if (gMax(T) > ThetaMax)
    {
        failure << "max Theta " << gMax(T) << " > ThetaMax " << ThetaMax;
    }
    else
    {
        scalar change = 1;
        forAll(T, celli)
        {
            const scalar a = max(T[celli], VSMALL);
            const scalar b = max(T0[celli], VSMALL);
            change = max(change, max(a / b, b / a));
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


bool
Foam::stepSizeControl::adapt(
    const scalar residual, const scalar steadyTolerance, pseudoTimeEnd& end
)
{
    bool changed = false;
    blockLogResidual_ += Foam::log(max(residual, VSMALL));
    blockRises_ += (residual > previousResidual_);
    previousResidual_ = residual;
    if (++blockSteps_ >= max(stallSteps_ / 2, 1))
    {
        const scalar blockMean = blockLogResidual_ / blockSteps_;
        if (blockMean > lastBlockMean_ + Foam::log(0.9)
            && blockRises_ > 0.3 * blockSteps_
            && blockMean < Foam::log(1000 * steadyTolerance)
            && 0.25 * runTime_.deltaTValue() >= minDeltaTFraction_ * deltaTMax_)
        {
            if (nStallCuts_++ >= stallCuts_)
            {
                end.settle(residual, steadyTolerance, stallCuts_);
            }
            else
            {
                deltaTCeiling_ = 0.25 * runTime_.deltaTValue();
                Info << "STALLED: the residual fell by less than 10 % over "
                     << blockSteps_ << " steps and rose in " << blockRises_
                     << " of them; deltaT " << runTime_.deltaTValue() << " -> "
                     << deltaTCeiling_ << " for the rest of the run" << endl;
                runTime_.setDeltaT(deltaTCeiling_, false);
                acceptedSinceCut_ = 0;
                changed = true;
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
    if (runTime_.deltaTValue() < deltaTCeiling_
        && ++acceptedSinceCut_ >= growSteps_)
    {
        runTime_.setDeltaT(
            min(2 * runTime_.deltaTValue(), deltaTCeiling_), false
        );
        acceptedSinceCut_ = 0;
        changed = true;
    }
    return changed;
}
