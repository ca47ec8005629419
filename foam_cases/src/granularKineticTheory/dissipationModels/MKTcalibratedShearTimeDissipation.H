/*---------------------------------------------------------------------------*\
Class
    Foam::granular::dissipationModels::MKTcalibratedShearTime

Description
    "MKT-calibrated shear-time" (docs/calibrated-closures.md, model
    MKTcalibratedShearTime): MKT's Gamma_KT K(tau_c) with the cutoff set by
    the flow, gammadot t_c = c1, and the dissipation multiplied by
    (1 + c2 (1 - e^2)):
        Gamma = (1 + c2 (1 - e^2)) Gamma_KT K(tau_c),
        tau_c = (c1/gammadot) 12/d phi g0 sqrt(T/pi),
    K from 'KForm' (default exponential, as the fit). c1 = 'gammadotTc' and
    c2 = 'inelasticityFactor' are fitted to the DEM
    (pydriver/theory/calibrated.py, FITTED), which the case writer copies
    into the dictionary:
        model               MKTcalibratedShearTime;
        gammadotTc          c1;     // c1 >= 0
        inelasticityFactor  c2;     // 1 + c2 (1 - e^2) > 0

    gammadot, the local shear rate: the entry 'shearRate' where the case has
    one (the homogeneous scenes, equations (Theta)); else, with U solved,
    sqrt(2 D:D) of the cells' velocity field U (D = symm(grad U)), which is
    gammadot in simple shear. Where gammadot = 0 the cutoff is infinite and
    K = 0 (c1 > 0).

SourceFiles
    MKTcalibratedShearTimeDissipation.C
\*---------------------------------------------------------------------------*/

#ifndef granularMKTcalibratedShearTimeDissipation_H
#define granularMKTcalibratedShearTimeDissipation_H

#include "dissipationModel.H"
#include "contactCorrectionModel.H"
#include "objectRegistry.H"

namespace Foam
{
namespace granular
{
namespace dissipationModels
{

class MKTcalibratedShearTime : public dissipationModel
{
    autoPtr<contactCorrectionModel> KForm_;
    //- c1 = gammadot t_c
    scalar gammadotTc_;
    //- c2: the dissipation's factor 1 + c2 (1 - e^2)
    scalar inelasticityFactor_;
    //- 1 + c2 (1 - e^2)
    scalar factor_;
    //- The entry shearRate (1/s), or -1 without one
    scalar shearRate_;
    //- Where U is looked up (the dictionary's registry), or nullptr
    const objectRegistry* db_;

    //- tau_c at the state's points
    tmp<scalarField> tauC(const closureState& s) const;

public:

    TypeName("MKTcalibratedShearTime");

    MKTcalibratedShearTime(const dictionary& dict, const material& mat);

    //- The local shear rate gammadot (1/s) at n points: the shearRate entry,
    //  or sqrt(2 D:D) of the cells' U (n the number of cells)
    tmp<scalarField> shearRate(const label n) const;

    void writeInfo(Ostream& os) const override;

    tmp<scalarField> K(const closureState& s) const override;
    tmp<scalarField> dlnKdT(const closureState& s) const override;
};

} // End namespace dissipationModels
} // End namespace granular
} // End namespace Foam

#endif
