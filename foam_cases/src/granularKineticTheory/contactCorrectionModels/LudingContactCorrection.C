#include "LudingContactCorrection.H"
#include "granularSelection.H"
#include "granularFormulas.H"

makeGranularModel(contactCorrectionModel, contactCorrectionModels, Luding)


    Foam::tmp<Foam::scalarField> Foam::granular::contactCorrectionModels::
        Luding::K(const scalarField& tauC) const
{
    using constant::mathematical::pi;
    return exp(formulas::ludingPsi<scalarField>(std::sqrt(pi) * tauC));
}


Foam::tmp<Foam::scalarField>
Foam::granular::contactCorrectionModels::Luding::dlnKdlnTau(
    const scalarField& tauC
) const
{
    using constant::mathematical::pi;
    const scalarField x(std::sqrt(pi) * tauC);
    return x * formulas::ludingPsiPrime(x);
}
