#include "dissipationModel.H"
#include "granularSelection.H"

namespace Foam
{
namespace granular
{
defineTypeNameAndDebug(dissipationModel, 0);
defineRunTimeSelectionTable(dissipationModel, dictionary);
}
}


Foam::autoPtr<Foam::granular::dissipationModel>
Foam::granular::dissipationModel::New(
    const dictionary& dict, const material& mat
)
{
    word name;
    auto cstr = selectFrom(
        *dictionaryConstructorTablePtr_, dict, "model", word::null, name
    );
    return autoPtr<dissipationModel>(cstr(dict, mat));
}


Foam::tmp<Foam::scalarField>
Foam::granular::dissipationModel::
    Gamma(const closureState& s, const scalarField&) const
{
    return s.GammaKT() * K(s);
}


Foam::tmp<Foam::scalarField>
Foam::granular::dissipationModel::dGammadT(
    const closureState& s, const scalarField& divU
) const
{
    return Gamma(s, divU) * (1.5 / s.T + dlnKdT(s));
}


Foam::tmp<Foam::scalarField>
Foam::granular::dissipationModel::K(const closureState& s) const
{
    return tmp<scalarField>(new scalarField(s.size(), 1.0));
}


Foam::tmp<Foam::scalarField>
Foam::granular::dissipationModel::dlnKdT(const closureState& s) const
{
    return tmp<scalarField>(new scalarField(s.size(), Zero));
}
