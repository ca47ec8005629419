#include "LudingPrintedContactCorrection.H"
#include "granularSelection.H"
#include "granularFormulas.H"

makeGranularModel(
    contactCorrectionModel, contactCorrectionModels, LudingPrinted
)


    Foam::tmp<Foam::scalarField> Foam::granular::contactCorrectionModels::
        LudingPrinted::K(const scalarField& tauC) const
{
    using constant::mathematical::pi;
    return exp(formulas::ludingPsi<scalarField>(sqrt(pi * tauC)));
}


Foam::tmp<Foam::scalarField>
Foam::granular::contactCorrectionModels::LudingPrinted::dlnKdlnTau(
    const scalarField& tauC
) const
{
    using constant::mathematical::pi;
    const scalarField x(sqrt(pi * tauC));
    return 0.5 * x * formulas::ludingPsiPrime(x);
}
