/*---------------------------------------------------------------------------*\
Class
    Foam::granular::contactCorrectionModels::LudingPrinted

Description
    Luding's K = exp(psi(x)) with x = sqrt(pi tau_c), as printed
    (KForm ludingPrinted).

SourceFiles
    LudingPrintedContactCorrection.C
\*---------------------------------------------------------------------------*/

#ifndef granularLudingPrintedContactCorrection_H
#define granularLudingPrintedContactCorrection_H

#include "contactCorrectionModel.H"

namespace Foam
{
namespace granular
{
namespace contactCorrectionModels
{

class LudingPrinted : public contactCorrectionModel
{
public:

    TypeName("ludingPrinted");

    explicit LudingPrinted(const dictionary& dict)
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
