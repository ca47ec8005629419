/*---------------------------------------------------------------------------*\
Class
    Foam::granular::contactCorrectionModels::exponential

Description
    K = exp(-2 tau_c), docs/model.md eq. 12 (KForm exponential).

SourceFiles
    exponentialContactCorrection.C
\*---------------------------------------------------------------------------*/

#ifndef granularexponentialContactCorrection_H
#define granularexponentialContactCorrection_H

#include "contactCorrectionModel.H"

namespace Foam
{
namespace granular
{
namespace contactCorrectionModels
{

class exponential : public contactCorrectionModel
{
public:

    TypeName("exponential");

    explicit exponential(const dictionary& dict)
        : contactCorrectionModel(dict)
    {
    }

    tmp<scalarField> K(const scalarField& tauC) const override;
    tmp<scalarField> dlnKdlnTau(const scalarField& tauC) const override;
};

} // End namespace contactCorrectionModels
} // End namespace granular
} // End namespace Foam

#endif
