#include "MKTcalibratedShearTimeDissipation.H"
#include "granularSelection.H"
#include "dimensionedScalar.H"
#include "IOdictionary.H"
#include "volFields.H"
#include "fvcGrad.H"

makeGranularModel(dissipationModel, dissipationModels, MKTcalibratedShearTime)


    Foam::granular::dissipationModels::MKTcalibratedShearTime::
        MKTcalibratedShearTime(const dictionary& dict, const material& mat)
    : dissipationModel(dict, mat),
      KForm_(contactCorrectionModel::New(dict)),
      gammadotTc_(dict.get<scalar>("gammadotTc")),
      inelasticityFactor_(dict.get<scalar>("inelasticityFactor")),
      factor_(1.0 + inelasticityFactor_ * (1.0 - sqr(mat.e))),
      shearRate_(-1),
      db_(nullptr)
{
    warnUnused(dict, {"kn", "tc"}, "MKT", typeName);
    warnUnused(dict, {"ektForm"}, "EKT", typeName);
    checkRange(dict, "gammadotTc", gammadotTc_, 0, GREAT, false, true);
    if (!(factor_ > 0 && factor_ < GREAT))
    {
        FatalIOErrorInFunction(dict)
            << "entry 'inelasticityFactor' = " << inelasticityFactor_
            << " gives the dissipation factor 1 + c2 (1 - e^2) = " << factor_
            << " at e = " << mat.e << ": allowed (0, inf) (in " << dict.name()
            << ")" << exit(FatalIOError);
    }
    if (dict.found("shearRate"))
    {
        shearRate_
            = dimensionedScalar("shearRate", dimless / dimTime, dict).value();
    }
    const auto* io = isA<IOdictionary>(dict);
    if (io)
    {
        db_ = &io->db();
    }
}


Foam::tmp<Foam::scalarField>
Foam::granular::dissipationModels::MKTcalibratedShearTime::shearRate(
    const label n
) const
{
    if (shearRate_ >= 0)
    {
        return tmp<scalarField>(new scalarField(n, shearRate_));
    }
    if (db_ && db_->foundObject<volVectorField>("U"))
    {
        const volVectorField& U = db_->lookupObject<volVectorField>("U");
        if (U.size() == n)
        {
            // sqrt(2 D:D): gammadot in simple shear
            return sqrt(2.0) * mag(symm(fvc::grad(U)))().primitiveField();
        }
    }
    FatalErrorInFunction
        << "model " << typeName << " needs the local shear rate at " << n
        << " points: the entry 'shearRate' (homogeneous scenes) or the cells'"
        << " velocity field U (equations (alpha U Theta))" << exit(FatalError);
    return tmp<scalarField>(nullptr);
}


Foam::tmp<Foam::scalarField>
Foam::granular::dissipationModels::MKTcalibratedShearTime::tauC(
    const closureState& s
) const
{
    // t_c = c1/gammadot; gammadot = 0: an infinite cutoff (K = 0 for c1 > 0)
    const scalarField tc(gammadotTc_ / max(shearRate(s.size()), VSMALL));
    return tc * s.collisionRate();
}


void
Foam::granular::dissipationModels::MKTcalibratedShearTime::writeInfo(Ostream& os
) const
{
    os << ", gammadot tc = " << gammadotTc_ << ", dissipation factor 1 + "
       << inelasticityFactor_ << " (1 - e^2) = " << factor_;
}


Foam::tmp<Foam::scalarField>
Foam::granular::dissipationModels::MKTcalibratedShearTime::K(
    const closureState& s
) const
{
    return factor_ * KForm_->K(tauC(s));
}


Foam::tmp<Foam::scalarField>
Foam::granular::dissipationModels::MKTcalibratedShearTime::dlnKdT(
    const closureState& s
) const
{
    // tau_c ~ sqrt(T) at fixed phi and gammadot; the factor is constant
    return KForm_->dlnKdlnTau(tauC(s)) / (2.0 * s.T);
}
