#include "CarnahanStarlingRadial.H"
#include "granularFields.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace granular
{
namespace radialModels
{
    defineTypeNameAndDebug(CarnahanStarling, 0);
    addToRunTimeSelectionTable(radialModel, CarnahanStarling, dictionary);
}
}
}


Foam::tmp<Foam::scalarField>
Foam::granular::radialModels::CarnahanStarling::g0(const scalarField& phi) const
{
    checkPhi(phi);
    return pointwise(phi, formulas::carnahanStarlingG0);
}


Foam::tmp<Foam::scalarField>
Foam::granular::radialModels::CarnahanStarling::g0prime
(
    const scalarField& phi
) const
{
    checkPhi(phi);
    return pointwise(phi, formulas::carnahanStarlingG0prime);
}
