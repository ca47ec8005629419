/*---------------------------------------------------------------------------*\
Class
    Foam::granular::contactCorrectionModel

Description
    The MKT correction K(tau_c) of the collisional dissipation, tau_c = t_c
    times the collision frequency (docs/model.md section 3.2), selected by the entry
    'KForm' (default exponential) of model MKT:
        exponential     K = exp(-2 tau_c)
        luding          K = exp(psi(x)), x = sqrt(pi) tau_c
        ludingPrinted   the same with x = sqrt(pi tau_c), as printed
    psi(x) = -1.268 x + 0.01682 x^2 - 0.000578 x^3.
\*---------------------------------------------------------------------------*/

#ifndef granularContactCorrectionModel_H
#define granularContactCorrectionModel_H

#include "dictionary.H"
#include "runTimeSelectionTables.H"

namespace Foam
{
namespace granular
{

class contactCorrectionModel
{
public:

    TypeName("contactCorrectionModel");

    declareRunTimeSelectionTable
    (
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

    //- K at tau_c
    virtual scalar K(scalar tauC) const = 0;

    //- d ln K/d ln tau_c
    virtual scalar dlnKdlnTau(scalar tauC) const = 0;
};


namespace contactCorrectionModels
{

class exponential
:
    public contactCorrectionModel
{
public:

    TypeName("exponential");
    explicit exponential(const dictionary& dict)
    :
        contactCorrectionModel(dict)
    {}
    scalar K(scalar tauC) const override;
    scalar dlnKdlnTau(scalar tauC) const override;
};


class luding
:
    public contactCorrectionModel
{
public:

    TypeName("luding");
    explicit luding(const dictionary& dict) : contactCorrectionModel(dict) {}
    scalar K(scalar tauC) const override;
    scalar dlnKdlnTau(scalar tauC) const override;
};


class ludingPrinted
:
    public contactCorrectionModel
{
public:

    TypeName("ludingPrinted");
    explicit ludingPrinted(const dictionary& dict)
    :
        contactCorrectionModel(dict)
    {}
    scalar K(scalar tauC) const override;
    scalar dlnKdlnTau(scalar tauC) const override;
};

} // End namespace contactCorrectionModels

} // End namespace granular
} // End namespace Foam

#endif
