#include "calibratedTDEMContactCorrection.H"
#include "granularSelection.H"
#include "granularFormulas.H"

makeGranularModel(
    contactCorrectionModel, contactCorrectionModels, calibratedTDEM
)


    Foam::granular::contactCorrectionModels::calibratedTDEM::calibratedTDEM(
        const dictionary& dict
    )
    : contactCorrectionModel(dict),
      tcFactor_(dict.get<scalar>("tcFactor"))
{
    checkRange(dict, "tcFactor", tcFactor_, 0, GREAT, false, true);
}


Foam::tmp<Foam::scalarField>
Foam::granular::contactCorrectionModels::calibratedTDEM::K(
    const scalarField& tauC
) const
{
    return tmp<scalarField>(
        new scalarField(formulas::exponentialK<scalarField>(tcFactor_ * tauC))
    );
}


Foam::tmp<Foam::scalarField>
Foam::granular::contactCorrectionModels::calibratedTDEM::dlnKdlnTau(
    const scalarField& tauC
) const
{
    return -2.0 * tcFactor_ * tauC;
}
