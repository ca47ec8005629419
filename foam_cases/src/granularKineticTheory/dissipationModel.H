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
    A model is constructed from its dictionary and the material (d, rho, e)
    and evaluated on a closureState (the closures at phi and T, computed
    once): every function returns a field of the state's points. A model of
    the form Gamma_KT K overrides K and dlnKdT only (MKT); KT is the base
    with K = 1; EKT overrides Gamma and dGammadT.
    A user library adds a model with
        addToRunTimeSelectionTable(dissipationModel, <class>, dictionary)
    and is loaded by libs ("lib<name>.so") in system/controlDict.

SourceFiles
    dissipationModel.C
    dissipationModels/KTDissipation.C
    dissipationModels/MKTDissipation.C
    dissipationModels/EKTDissipation.C
\*---------------------------------------------------------------------------*/

#ifndef granularDissipationModel_H
#define granularDissipationModel_H

#include "dictionary.H"
#include "scalarField.H"
#include "runTimeSelectionTables.H"
#include "closureState.H"

namespace Foam
{
namespace granular
{

class dissipationModel
{
public:

    TypeName("dissipationModel");

    declareRunTimeSelectionTable(
        autoPtr,
        dissipationModel,
        dictionary,
        (const dictionary& dict, const material& mat),
        (dict, mat)
    );

    dissipationModel(const dictionary&, const material&) {}

    //- The model named by 'model'
    static autoPtr<dissipationModel>
    New(const dictionary& dict, const material& mat);

    virtual ~dissipationModel() = default;

    //- Gamma at the state's points, with div U there; the default is
    //  Gamma_KT K (KT: K = 1; MKT: K(tau_c))
    virtual tmp<scalarField>
    Gamma(const closureState& s, const scalarField& divU) const;

    //- dGamma/dT at fixed phi, div U; the default is that of Gamma_KT K,
    //  Gamma (1.5/T + d ln K/dT)
    virtual tmp<scalarField>
    dGammadT(const closureState& s, const scalarField& divU) const;

    //- The factor on Gamma_KT (1 unless the model corrects it)
    virtual tmp<scalarField> K(const closureState& s) const;

    //- d ln K/dT at fixed phi: with 1/T + dlnKdT <= 0 the homogeneous
    //  heating (~T^0.5) outgrows the dissipation for good
    virtual tmp<scalarField> dlnKdT(const closureState& s) const;

    //- The cutoff time t_c (s), 0 for models without one
    virtual scalar tc() const { return 0; }

    //- What the start of the log says about the model after e
    virtual void writeInfo(Ostream&) const {}
};

} // End namespace granular
} // End namespace Foam

#endif
