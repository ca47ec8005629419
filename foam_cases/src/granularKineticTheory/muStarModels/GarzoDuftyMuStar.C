#include "GarzoDuftyMuStar.H"
#include "granularSelection.H"

makeGranularModel(muStarModel, muStarModels, GarzoDufty)


    Foam::tmp<Foam::scalarField> Foam::granular::muStarModels::GarzoDufty::
        densityDerivative(const scalarField& chi, const scalarField& dchi) const
{
    return dchi / chi;
}
