#include "CarnahanStarlingRadial.H"
#include "granularSelection.H"
#include "granularFields.H"

makeGranularModel(radialModel, radialModels, CarnahanStarling)


    Foam::tmp<Foam::scalarField> Foam::granular::radialModels::
        CarnahanStarling::g0(const scalarField& phi) const
{
    checkPhi(phi);
    return pointwise(phi, formulas::carnahanStarlingG0);
}


Foam::tmp<Foam::scalarField>
Foam::granular::radialModels::CarnahanStarling::g0prime(const scalarField& phi
) const
{
    checkPhi(phi);
    return pointwise(phi, formulas::carnahanStarlingG0prime);
}
