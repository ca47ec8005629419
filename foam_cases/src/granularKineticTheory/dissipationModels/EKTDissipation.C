#include "EKTDissipation.H"
#include "granularSelection.H"

makeGranularModel(dissipationModel, dissipationModels, EKT)

    const Foam::Enum<Foam::granular::dissipationModels::EKT::lengthForm> Foam::
        granular::dissipationModels::EKT::lengthFormNames({
            {lengthForm::sedfoam, "sedfoam"},
            {lengthForm::f3f2, "f3f2"},
        });


using Foam::constant::mathematical::pi;


Foam::granular::dissipationModels::EKT::EKT(
    const dictionary& dict, const material& mat
)
    : dissipationModel(dict, mat),
      form_(readEnum(lengthFormNames, dict, "ektForm", lengthForm::sedfoam))
{
    warnUnused(dict, {"KForm", "kn", "tc"}, "MKT", typeName);
}


Foam::tmp<Foam::scalarField>
Foam::granular::dissipationModels::EKT::length(const closureState& s) const
{
    const scalar e = s.mat.e;
    const scalarField& phi = s.phi;
    const scalarField& chi = s.g0;
    if (form_ == sedfoam)
    {
        return max(
            1.0, 0.5
                     * pow(
                         30.0 * (1.0 - e) * sqr(phi) * chi / (1.0 + pi / 12.0),
                         1.0 / 3.0
                     )
        );
    }
    const scalarField f3(
        (12.0 / std::sqrt(pi)) * (1.0 - sqr(e)) * sqr(phi) * chi
    );
    const scalarField f2((5.0 * std::sqrt(pi) / 96.0) * s.gd.etaStar);
    const scalarField lStar(0.25 * pow(phi * chi, 1.0 / 3.0));
    return max(1.0, pow(f3 / f2, 1.0 / 3.0) * pow(lStar, 2.0 / 3.0));
}


Foam::tmp<Foam::scalarField>
Foam::granular::dissipationModels::EKT::coefficient(const closureState& s) const
{
    return 3.0 * (1.0 - sqr(s.mat.e)) * sqr(s.phi) * s.mat.rho * s.g0;
}


Foam::tmp<Foam::scalarField>
Foam::granular::dissipationModels::EKT::Gamma(
    const closureState& s, const scalarField& divU
) const
{
    const scalarField L(length(s) * s.mat.d);
    return coefficient(s) * (4.0 / L * sqrt(s.T / pi) - divU) * s.T;
}


Foam::tmp<Foam::scalarField>
Foam::granular::dissipationModels::EKT::dGammadT(
    const closureState& s, const scalarField& divU
) const
{
    const scalarField L(length(s) * s.mat.d);
    return coefficient(s) * (1.5 * 4.0 / L * sqrt(s.T / pi) - divU);
}
