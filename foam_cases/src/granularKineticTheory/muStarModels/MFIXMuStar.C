#include "MFIXMuStar.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace granular
{
namespace muStarModels
{
    defineTypeNameAndDebug(MFIX, 0);
    addToRunTimeSelectionTable(muStarModel, MFIX, dictionary);
}
}
}


Foam::tmp<Foam::scalarField>
Foam::granular::muStarModels::MFIX::densityDerivative
(
    const scalarField&,
    const scalarField& dchi
) const
{
    return tmp<scalarField>(new scalarField(dchi));
}
