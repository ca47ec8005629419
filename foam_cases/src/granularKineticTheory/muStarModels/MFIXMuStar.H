/*---------------------------------------------------------------------------*\
Class
    Foam::granular::muStarModels::MFIX

Description
    The density derivative of the cooling rate in mu_k is d chi/d phi, as
    MFIX codes it (docs/model.md section 2.4) (muForm mfix).

SourceFiles
    MFIXMuStar.C
\*---------------------------------------------------------------------------*/

#ifndef granularMFIXMuStar_H
#define granularMFIXMuStar_H

#include "muStarModel.H"

namespace Foam
{
namespace granular
{
namespace muStarModels
{

class MFIX : public muStarModel
{
public:

    TypeName("mfix");

    explicit MFIX(const dictionary& dict)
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
