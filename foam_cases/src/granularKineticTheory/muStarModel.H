/*---------------------------------------------------------------------------*\
Class
    Foam::granular::muStarModel

Description
    The form of mu_k* (the grad-phi heat flux coefficient, docs/model.md section 2.4),
    selected by the entry 'muForm' (default gd99). The forms differ in the
    density derivative of the cooling rate that enters mu_k:
        gd99   GarzoDufty: d ln chi/d phi  (Garzo-Dufty 1999)
        mfix   MFIX:       d chi/d phi     (as MFIX codes it; docs/model.md section 2.4)

SourceFiles
    muStarModel.C
    muStarModels/GarzoDuftyMuStar.C
    muStarModels/MFIXMuStar.C
\*---------------------------------------------------------------------------*/

#ifndef granularMuStarModel_H
#define granularMuStarModel_H

#include "dictionary.H"
#include "scalarField.H"
#include "runTimeSelectionTables.H"

namespace Foam
{
namespace granular
{

class muStarModel
{
public:

    TypeName("muStarModel");

    declareRunTimeSelectionTable(
        autoPtr, muStarModel, dictionary, (const dictionary& dict), (dict)
    );

    explicit muStarModel(const dictionary&) {}

    //- The form named by 'muForm' (default gd99)
    static autoPtr<muStarModel> New(const dictionary& dict);

    virtual ~muStarModel() = default;

    //- The density derivative in mu_k from chi = g0 and dchi = dg0/dphi
    virtual tmp<scalarField> densityDerivative(
        const scalarField& chi, const scalarField& dchi
    ) const = 0;
};

} // End namespace granular
} // End namespace Foam

#endif
