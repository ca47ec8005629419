/*---------------------------------------------------------------------------*\
Class
    Foam::granular::radialModel

Description
    The radial distribution function at contact g0(phi) and its derivative
    (docs/model.md section 1), selected by the entry 'g0Form' of granularProperties
    (default torquato), as the stock kineticTheoryModels::radialModel:
        torquato          Carnahan-Starling below phi = 0.49, Torquato's pole
                          form g0(0.49)(phi_max - 0.49)/(phi_max - phi) above
        carnahanStarling  (2 - phi)/(2 (1 - phi)^3)
    A user library adds a form with addToRunTimeSelectionTable(radialModel,
    <class>, dictionary).
\*---------------------------------------------------------------------------*/

#ifndef granularRadialModel_H
#define granularRadialModel_H

#include "dictionary.H"
#include "volFields.H"
#include "runTimeSelectionTables.H"

namespace Foam
{
namespace granular
{

//- Random close packing: g0 (Torquato) diverges here
static const scalar phiMax = 0.636;
//- Above this g0 is finite but steep: said in the log
static const scalar phiNearPacking = 0.62;
//- Torquato's switch from Carnahan-Starling to the pole form
static const scalar phiSwitch = 0.49;

class radialModel
{
public:

    TypeName("radialModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        radialModel,
        dictionary,
        (const dictionary& dict),
        (dict)
    );

    explicit radialModel(const dictionary&) {}

    //- The form named by 'g0Form' (default torquato)
    static autoPtr<radialModel> New(const dictionary& dict);

    virtual ~radialModel() = default;

    //- g0 at phi
    virtual scalar g0(scalar phi) const = 0;

    //- dg0/dphi at phi
    virtual scalar g0prime(scalar phi) const = 0;

    //- FatalError unless 0 < phi < phiMax (g0 diverges at random close
    //  packing; beyond it every form returns garbage), naming the value
    static void checkPhi(scalar phi)
    {
        if (!(phi > 0 && phi < phiMax))
        {
            badPhi(phi);
        }
    }

    [[noreturn]] static void badPhi(scalar phi);

    //- g0 of a field, in the cells and on every patch
    tmp<volScalarField> g0(const volScalarField& alpha) const;

    //- dg0/dalpha of a field, in the cells and on every patch
    tmp<volScalarField> g0prime(const volScalarField& alpha) const;
};


namespace radialModels
{

class torquato
:
    public radialModel
{
public:

    TypeName("torquato");

    explicit torquato(const dictionary& dict) : radialModel(dict) {}

    scalar g0(scalar phi) const override;
    scalar g0prime(scalar phi) const override;
};


class carnahanStarling
:
    public radialModel
{
public:

    TypeName("carnahanStarling");

    explicit carnahanStarling(const dictionary& dict) : radialModel(dict) {}

    scalar g0(scalar phi) const override;
    scalar g0prime(scalar phi) const override;
};

} // End namespace radialModels

} // End namespace granular
} // End namespace Foam

#endif
