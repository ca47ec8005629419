#include "MFIXMuStar.H"
#include "granularSelection.H"

makeGranularModel(muStarModel, muStarModels, MFIX)


    Foam::tmp<Foam::scalarField> Foam::granular::muStarModels::MFIX::
        densityDerivative(const scalarField&, const scalarField& dchi) const
{
    return tmp<scalarField>(new scalarField(dchi));
}
