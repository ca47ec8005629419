#include "TorquatoRadial.H"
#include "granularSelection.H"
#include "granularFields.H"

makeGranularModel(radialModel, radialModels, Torquato)


    Foam::tmp<Foam::scalarField> Foam::granular::radialModels::Torquato::g0(
        const scalarField& phi
    ) const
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
