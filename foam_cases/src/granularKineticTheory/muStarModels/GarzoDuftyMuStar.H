/*---------------------------------------------------------------------------*\
Class
    Foam::granular::muStarModels::GarzoDufty

Description
    The density derivative of the cooling rate in mu_k is d ln chi/d phi,
    as Garzo and Dufty (1999) give it (muForm gd99).

SourceFiles
    GarzoDuftyMuStar.C
\*---------------------------------------------------------------------------*/

#ifndef granularGarzoDuftyMuStar_H
#define granularGarzoDuftyMuStar_H

#include "muStarModel.H"

namespace Foam
{
namespace granular
{
namespace muStarModels
{

class GarzoDufty : public muStarModel
{
public:

    TypeName("gd99");

    explicit GarzoDufty(const dictionary& dict)
        : muStarModel(dict)
    {
    }

    tmp<scalarField> densityDerivative(
        const scalarField& chi, const scalarField& dchi
    ) const override;
};

} // End namespace muStarModels
} // End namespace granular
} // End namespace Foam

#endif
