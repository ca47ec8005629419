#include "GarzoDuftyMuStar.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace granular
{
namespace muStarModels
{
    defineTypeNameAndDebug(GarzoDufty, 0);
    addToRunTimeSelectionTable(muStarModel, GarzoDufty, dictionary);
}
}
}


Foam::tmp<Foam::scalarField>
Foam::granular::muStarModels::GarzoDufty::densityDerivative
(
    const scalarField& chi,
    const scalarField& dchi
) const
{
    return dchi/chi;
}
