#include "aitkenAcceleration.H"
#include "granularClosures.H"

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::aitkenAcceleration::aitkenAcceleration(const pseudoTimeState& state)
    : state_(state),
      ratios_(),
      lastNorm_(-1)
{
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void
Foam::aitkenAcceleration::reset()
{
    ratios_.clear();
    lastNorm_ = -1;
}


void
Foam::aitkenAcceleration::extrapolate(const pseudoTimeEntries& entries)
{
    volScalarField& alpha = state_.alpha();
    volScalarField& Theta = state_.Theta();
    volVectorField& U = state_.U();
    const label window = entries.accelerateWindow();
    const scalar nT
        = gSumSqr(Theta.primitiveField() - Theta.oldTime().primitiveField())
          / sqr(max(gMax(Theta.primitiveField()), VSMALL));
    const scalar nA
        = gSumSqr(alpha.primitiveField() - alpha.oldTime().primitiveField())
          / sqr(max(gMax(alpha.primitiveField()), VSMALL));
    const scalar nU
        = gSum(magSqr(U.primitiveField() - U.oldTime().primitiveField()))
          / sqr(max(gMax(mag(U.primitiveField())), VSMALL));
    const scalar norm = Foam::sqrt(nT + nA + nU);

    if (lastNorm_ > 0 && norm > 0)
    {
        ratios_.append(norm / lastNorm_);
    }
    lastNorm_ = norm;

    if (ratios_.size() < window)
    {
        return;
    }
    const label n = ratios_.size();
    scalar mean = 0;
    for (label i = n - window; i < n; ++i)
        mean += ratios_[i];
    mean /= window;
    scalar dev = 0;
    for (label i = n - window; i < n; ++i)
    {
        dev = max(dev, mag(ratios_[i] - mean));
    }
    if (entries.debugAccelerate())
    {
        Info << "accelerate: ratio mean " << mean << " max deviation " << dev
             << endl;
    }
    if (!(mean > 0.5 && mean < 1 && dev < entries.accelerateTolerance() * mean))
    {
        return;
    }

    scalar factor = min(mean / (1 - mean), 5000.0);
    // keep Theta and alpha within half their distance to the bounds
    forAll(Theta, celli)
    {
        const scalar dT = Theta[celli] - Theta.oldTime()[celli];
        if (dT < 0)
        {
            factor = min(factor, 0.5 * Theta[celli] / (-dT));
        }
        const scalar dA = alpha[celli] - alpha.oldTime()[celli];
        if (dA < 0)
        {
            factor = min(factor, 0.5 * alpha[celli] / (-dA));
        }
        else if (dA > 0)
        {
            factor = min(factor, 0.5 * (granular::phiMax - alpha[celli]) / dA);
        }
    }
    reduce(factor, minOp<scalar>());

    Info << "ACCELERATE: increment ratio " << mean << ", jump by " << factor
         << " increments" << endl;

    const scalarField dTheta(
        Theta.primitiveField() - Theta.oldTime().primitiveField()
    );
    const scalarField dAlpha(
        alpha.primitiveField() - alpha.oldTime().primitiveField()
    );
    const vectorField dU(U.primitiveField() - U.oldTime().primitiveField());
    Theta.primitiveFieldRef() += factor * dTheta;
    alpha.primitiveFieldRef() += factor * dAlpha;
    U.primitiveFieldRef() += factor * dU;
    Theta.correctBoundaryConditions();
    state_.correctAlpha();
    U.correctBoundaryConditions();
    state_.updateTransport();

    reset();
}
