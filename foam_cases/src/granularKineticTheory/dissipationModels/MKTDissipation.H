/*---------------------------------------------------------------------------*\
Class
    Foam::granular::dissipationModels::MKT

Description
    Modified kinetic theory: Gamma = Gamma_KT K(tau_c), tau_c = t_c times the
    collision frequency, K from 'KForm' (contactCorrectionModel); the cutoff
    t_c from 'kn' (t_c = t_DEM(kn, e), m_eff = m/2) or 'tc' (s) (model MKT):
    dissipationModel's Gamma_KT K with this K.

SourceFiles
    MKTDissipation.C
\*---------------------------------------------------------------------------*/

#ifndef granularMKTDissipation_H
#define granularMKTDissipation_H

#include "dissipationModel.H"
#include "contactCorrectionModel.H"

namespace Foam
{
namespace granular
{
namespace dissipationModels
{

class MKT : public dissipationModel
{
    autoPtr<contactCorrectionModel> KForm_;
    scalar tc_;

public:

    TypeName("MKT");

    MKT(const dictionary& dict, const material& mat);

    const contactCorrectionModel& KForm() const { return *KForm_; }
    scalar tc() const override { return tc_; }
    void writeInfo(Ostream& os) const override;

    tmp<scalarField> K(const closureState& s) const override;
    tmp<scalarField> dlnKdT(const closureState& s) const override;
};

} // End namespace dissipationModels
} // End namespace granular
} // End namespace Foam

#endif
