#include "radialModel.H"
#include "granularFields.H"
#include "granularSelection.H"

namespace Foam
{
namespace granular
{
defineTypeNameAndDebug(radialModel, 0);
defineRunTimeSelectionTable(radialModel, dictionary);
}
}


Foam::autoPtr<Foam::granular::radialModel>
Foam::granular::radialModel::New(const dictionary& dict)
{
    word name;
    auto cstr = selectFrom(
        *dictionaryConstructorTablePtr_, dict, "g0Form", "torquato", name
    );
    return autoPtr<radialModel>(cstr(dict));
}


Foam::tmp<Foam::volScalarField>
Foam::granular::radialModel::g0(const volScalarField& alpha) const
{
    return volField(
        "g0", dimless, alpha, [this](const scalarField& a) { return g0(a); }
    );
}


Foam::tmp<Foam::volScalarField>
Foam::granular::radialModel::g0prime(const volScalarField& alpha) const
{
    return volField(
        "g0prime", dimless, alpha,
        [this](const scalarField& a) { return g0prime(a); }
    );
}


void
Foam::granular::radialModel::checkPhi(const UList<scalar>& phi)
{
    for (const scalar p : phi)
    {
        if (!(p > 0 && p < phiMax))
        {
            FatalErrorInFunction
                << "g0: phi = " << p << " is out of range: allowed (0, "
                << phiMax << ") (the radial distribution diverges at random"
                << " close packing)" << exit(FatalError);
        }
    }
}
