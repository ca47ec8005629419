/*---------------------------------------------------------------------------*\
Class
    Foam::granular::radialModel

Description
    The radial distribution function at contact g0(phi) and its derivative
    (docs/model.md section 1), selected by the entry 'g0Form' of granularProperties
    (default torquato), as the stock kineticTheoryModels::radialModel:
        torquato          Torquato: Carnahan-Starling below phi = 0.49, the
                          pole form g0(0.49)(phi_max - 0.49)/(phi_max - phi) above
        carnahanStarling  CarnahanStarling: (2 - phi)/(2 (1 - phi)^3)
    (the formulas: granularFormulas.H). A model returns fields: of the cells,
    of a patch's faces, or of any list of points; the volScalarField forms
    evaluate the cells and every patch. A user library adds a form with
    addToRunTimeSelectionTable(radialModel, <class>, dictionary).

SourceFiles
    radialModel.C
    radialModels/TorquatoRadial.C
    radialModels/CarnahanStarlingRadial.C
\*---------------------------------------------------------------------------*/

#ifndef granularRadialModel_H
#define granularRadialModel_H

#include "dictionary.H"
#include "volFields.H"
#include "runTimeSelectionTables.H"
#include "granularFormulas.H"

namespace Foam
{
namespace granular
{

class radialModel
{
public:

    TypeName("radialModel");

    declareRunTimeSelectionTable(
        autoPtr, radialModel, dictionary, (const dictionary& dict), (dict)
    );

    explicit radialModel(const dictionary&) {}

    //- The form named by 'g0Form' (default torquato)
    static autoPtr<radialModel> New(const dictionary& dict);

    virtual ~radialModel() = default;

    //- g0 at every phi (FatalError outside (0, phiMax))
    virtual tmp<scalarField> g0(const scalarField& phi) const = 0;

    //- dg0/dphi at every phi (FatalError outside (0, phiMax))
    virtual tmp<scalarField> g0prime(const scalarField& phi) const = 0;

    //- g0 of alpha, in the cells and on every patch
    tmp<volScalarField> g0(const volScalarField& alpha) const;

    //- dg0/dalpha of alpha, in the cells and on every patch
    tmp<volScalarField> g0prime(const volScalarField& alpha) const;

    //- FatalError unless 0 < phi < phiMax everywhere (g0 diverges at random
    //  close packing; beyond it every form returns garbage), naming the
    //  first value outside
    static void checkPhi(const UList<scalar>& phi);
};

} // End namespace granular
} // End namespace Foam

#endif
