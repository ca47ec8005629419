/*---------------------------------------------------------------------------*\
Class
    Foam::granular::dissipationModel

Description
    The collisional dissipation Gamma (W/m^3) of the granular energy balance,
    selected by the entry 'model' of granularProperties (docs/model.md 3, 7):
        KT    Gamma_KT = rho zeta* T^1.5/d                       (Garzo-Dufty)
        MKT   Gamma_KT K(tau_c), K from 'KForm' (contactCorrectionModel) and
              the cutoff t_c: 'kn' (t_c = t_DEM(kn, e)) or 'tc' (seconds)
        EKT   Jenkins' extended theory, the length L from 'ektForm'
              (sedfoam | f3f2)
    A user library adds a model with
        addToRunTimeSelectionTable(dissipationModel, <class>, dictionary)
    and is loaded by libs ("lib<name>.so") in system/controlDict.
\*---------------------------------------------------------------------------*/

#ifndef granularDissipationModel_H
#define granularDissipationModel_H

#include "dictionary.H"
#include "volFields.H"
#include "runTimeSelectionTables.H"
#include "Enum.H"
#include "contactCorrectionModel.H"

namespace Foam
{
namespace granular
{

class closures;

class dissipationModel
{
protected:

    //- The closures that own this model (material, g0, coefficients)
    const closures& closures_;

public:

    TypeName("dissipationModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        dissipationModel,
        dictionary,
        (const dictionary& dict, const closures& owner),
        (dict, owner)
    );

    dissipationModel(const dictionary&, const closures& owner)
    :
        closures_(owner)
    {}

    //- The model named by 'model'
    static autoPtr<dissipationModel> New
    (
        const dictionary& dict,
        const closures& owner
    );

    virtual ~dissipationModel() = default;

    //- Gamma at (phi, T, div U)
    virtual scalar Gamma(scalar phi, scalar T, scalar divU) const = 0;

    //- dGamma/dT at fixed phi, div U
    virtual scalar dGammadT(scalar phi, scalar T, scalar divU) const = 0;

    //- The factor on Gamma_KT (1 unless the model corrects it)
    virtual scalar K(scalar, scalar) const { return 1; }

    //- d ln K/dT at fixed phi: with 1/T + dlnKdT <= 0 the homogeneous
    //  heating (~T^0.5) outgrows the dissipation for good
    virtual scalar dlnKdT(scalar, scalar) const { return 0; }

    //- The cutoff time t_c (s), 0 for models without one
    virtual scalar tc() const { return 0; }

    //- What the start of the log says about the model after e
    virtual void writeInfo(Ostream&) const {}

    //- Gamma in every cell
    tmp<volScalarField::Internal> Gamma
    (
        const volScalarField& alpha,
        const volScalarField& Theta,
        const volScalarField::Internal& divU
    ) const;
};


namespace dissipationModels
{

class KT
:
    public dissipationModel
{
public:

    TypeName("KT");
    KT(const dictionary& dict, const closures& owner);
    scalar Gamma(scalar phi, scalar T, scalar divU) const override;
    scalar dGammadT(scalar phi, scalar T, scalar divU) const override;
};


class MKT
:
    public dissipationModel
{
    autoPtr<contactCorrectionModel> KForm_;
    scalar tc_;

public:

    TypeName("MKT");
    MKT(const dictionary& dict, const closures& owner);

    //- Binary contact time of the linear spring-dashpot, equal spheres
    //  (m_eff = m/2): t_DEM = sqrt((pi^2 + ln^2 e) m_eff/kn)
    static scalar contactTime(scalar kn, scalar e, scalar mEff);

    const contactCorrectionModel& KForm() const { return *KForm_; }
    scalar K(scalar phi, scalar T) const override;
    scalar dlnKdT(scalar phi, scalar T) const override;
    scalar tc() const override { return tc_; }
    void writeInfo(Ostream& os) const override;
    scalar Gamma(scalar phi, scalar T, scalar divU) const override;
    scalar dGammadT(scalar phi, scalar T, scalar divU) const override;
};


class EKT
:
    public dissipationModel
{
public:

    enum lengthForm { sedfoam, f3f2 };
    static const Enum<lengthForm> lengthFormNames;

private:

    lengthForm form_;

public:

    TypeName("EKT");
    EKT(const dictionary& dict, const closures& owner);

    lengthForm form() const { return form_; }
    //- L/d
    scalar length(scalar phi) const;
    scalar Gamma(scalar phi, scalar T, scalar divU) const override;
    scalar dGammadT(scalar phi, scalar T, scalar divU) const override;
};

} // End namespace dissipationModels

} // End namespace granular
} // End namespace Foam

#endif
