/*---------------------------------------------------------------------------*\
Class
    Foam::granular::contactCorrectionModels::Luding

Description
    Luding's K = exp(psi(x)) with x = sqrt(pi) tau_c (KForm luding).

SourceFiles
    LudingContactCorrection.C
\*---------------------------------------------------------------------------*/

#ifndef granularLudingContactCorrection_H
#define granularLudingContactCorrection_H

#include "contactCorrectionModel.H"

namespace Foam
{
namespace granular
{
namespace contactCorrectionModels
{

class Luding : public contactCorrectionModel
{
public:

    TypeName("luding");

    explicit Luding(const dictionary& dict)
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
