#include "exponentialContactCorrection.H"
#include "granularSelection.H"
#include "granularFormulas.H"

makeGranularModel(contactCorrectionModel, contactCorrectionModels, exponential)


    Foam::tmp<Foam::scalarField> Foam::granular::contactCorrectionModels::
        exponential::K(const scalarField& tauC) const
{
    return tmp<scalarField>(new scalarField(formulas::exponentialK(tauC)));
}


Foam::tmp<Foam::scalarField>
Foam::granular::contactCorrectionModels::exponential::dlnKdlnTau(
    const scalarField& tauC
) const
{
    return -2.0 * tauC;
}
