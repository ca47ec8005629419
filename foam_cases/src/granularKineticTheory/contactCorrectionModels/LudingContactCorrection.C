#include "LudingContactCorrection.H"
#include "granularFormulas.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace granular
{
namespace contactCorrectionModels
{
    defineTypeNameAndDebug(Luding, 0);
    addToRunTimeSelectionTable(contactCorrectionModel, Luding, dictionary);
}
}
}


Foam::tmp<Foam::scalarField>
Foam::granular::contactCorrectionModels::Luding::K
(
    const scalarField& tauC
) const
{
    using constant::mathematical::pi;
    return exp(formulas::ludingPsi<scalarField>(std::sqrt(pi)*tauC));
}


Foam::tmp<Foam::scalarField>
Foam::granular::contactCorrectionModels::Luding::dlnKdlnTau
(
    const scalarField& tauC
) const
{
    using constant::mathematical::pi;
    const scalarField x(std::sqrt(pi)*tauC);
    return x*formulas::ludingPsiPrime(x);
}
