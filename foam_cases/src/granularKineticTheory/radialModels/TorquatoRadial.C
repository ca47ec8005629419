#include "TorquatoRadial.H"
#include "granularFields.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace granular
{
namespace radialModels
{
    defineTypeNameAndDebug(Torquato, 0);
    addToRunTimeSelectionTable(radialModel, Torquato, dictionary);
}
}
}


Foam::tmp<Foam::scalarField>
Foam::granular::radialModels::Torquato::g0(const scalarField& phi) const
{
    checkPhi(phi);
    return pointwise(phi, formulas::torquatoG0);
}


Foam::tmp<Foam::scalarField>
Foam::granular::radialModels::Torquato::g0prime(const scalarField& phi) const
{
    checkPhi(phi);
    return pointwise(phi, formulas::torquatoG0prime);
}
