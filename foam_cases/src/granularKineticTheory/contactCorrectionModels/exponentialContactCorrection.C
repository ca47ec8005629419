#include "exponentialContactCorrection.H"
#include "granularFormulas.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace granular
{
namespace contactCorrectionModels
{
    defineTypeNameAndDebug(exponential, 0);
    addToRunTimeSelectionTable(contactCorrectionModel, exponential, dictionary);
}
}
}


Foam::tmp<Foam::scalarField>
Foam::granular::contactCorrectionModels::exponential::K
(
    const scalarField& tauC
) const
{
    return tmp<scalarField>(new scalarField(formulas::exponentialK(tauC)));
}


Foam::tmp<Foam::scalarField>
Foam::granular::contactCorrectionModels::exponential::dlnKdlnTau
(
    const scalarField& tauC
) const
{
    return -2.0*tauC;
}
