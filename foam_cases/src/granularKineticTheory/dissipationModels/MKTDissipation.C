#include "MKTDissipation.H"
#include "dimensionedScalar.H"
#include "granularSelection.H"

makeGranularModel(dissipationModel, dissipationModels, MKT)


    Foam::granular::dissipationModels::MKT::MKT(
        const dictionary& dict, const material& mat
    )
    : dissipationModel(dict, mat),
      KForm_(contactCorrectionModel::New(dict)),
      tc_(0)
{
    warnUnused(dict, {"ektForm"}, "EKT", typeName);
    const bool hasKn = dict.found("kn");
    const bool hasTc = dict.found("tc");
    if (hasKn == hasTc)
    {
        FatalIOErrorInFunction(dict)
            << "model MKT needs exactly one of the entries 'kn' "
            << "(spring stiffness, N/m) or 'tc' (cutoff time, s)"
            << " (in " << dict.name() << ")" << exit(FatalIOError);
    }
    if (hasKn)
    {
        const scalar kn
            = dimensionedScalar("kn", dimMass / sqr(dimTime), dict).value();
        checkRange(dict, "kn", kn, 0, GREAT, true, true);
        tc_ = formulas::contactTime<scalar>(mat.e, 0.5 * mat.mass(), kn);
    }
    else
    {
        tc_ = dimensionedScalar("tc", dimTime, dict).value();
        checkRange(dict, "tc", tc_, 0, GREAT, false, true);
    }
}


void
Foam::granular::dissipationModels::MKT::writeInfo(Ostream& os) const
{
    os << ", tc = " << tc_ << " s";
}


Foam::tmp<Foam::scalarField>
Foam::granular::dissipationModels::MKT::K(const closureState& s) const
{
    if (tc_ == 0)
    {
        return dissipationModel::K(s);
    }
    return KForm_->K(tc_ * s.collisionRate());
}


Foam::tmp<Foam::scalarField>
Foam::granular::dissipationModels::MKT::dlnKdT(const closureState& s) const
{
    if (tc_ == 0)
    {
        return dissipationModel::dlnKdT(s);
    }
    // tau_c ~ sqrt(T)
    return KForm_->dlnKdlnTau(tc_ * s.collisionRate()) / (2.0 * s.T);
}
