/*---------------------------------------------------------------------------*\
Class
    Foam::granular::contactCorrectionModel

Description
    The MKT correction K(tau_c) of the collisional dissipation, tau_c = t_c
    times the collision frequency (docs/model.md section 3.2), selected by the entry
    'KForm' (default exponential) of model MKT:
        exponential     K = exp(-2 tau_c)
        luding          Luding: K = exp(psi(x)), x = sqrt(pi) tau_c
        ludingPrinted   LudingPrinted: the same with x = sqrt(pi tau_c), as printed
    psi(x) = -1.268 x + 0.01682 x^2 - 0.000578 x^3 (granularFormulas.H).

SourceFiles
    contactCorrectionModel.C
    contactCorrectionModels/exponentialContactCorrection.C
    contactCorrectionModels/LudingContactCorrection.C
    contactCorrectionModels/LudingPrintedContactCorrection.C
\*---------------------------------------------------------------------------*/

#ifndef granularContactCorrectionModel_H
#define granularContactCorrectionModel_H

#include "dictionary.H"
#include "scalarField.H"
#include "runTimeSelectionTables.H"

namespace Foam
{
namespace granular
{

class contactCorrectionModel
{
public:

    TypeName("contactCorrectionModel");

    declareRunTimeSelectionTable(
        autoPtr,
        contactCorrectionModel,
        dictionary,
        (const dictionary& dict),
        (dict)
    );

    explicit contactCorrectionModel(const dictionary&) {}

    //- The form named by 'KForm' (default exponential)
    static autoPtr<contactCorrectionModel> New(const dictionary& dict);

    virtual ~contactCorrectionModel() = default;

    //- K at every tau_c
    virtual tmp<scalarField> K(const scalarField& tauC) const = 0;

    //- d ln K/d ln tau_c at every tau_c
    virtual tmp<scalarField> dlnKdlnTau(const scalarField& tauC) const = 0;
};

} // End namespace granular
} // End namespace Foam

#endif
