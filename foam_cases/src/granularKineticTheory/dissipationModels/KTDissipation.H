/*---------------------------------------------------------------------------*\
Class
    Foam::granular::dissipationModels::KT

Description
    Classical kinetic theory: Gamma = Gamma_KT = rho zeta* T^1.5/d
    (Garzo-Dufty; model KT): dissipationModel's Gamma_KT K with K = 1.

SourceFiles
    KTDissipation.C
\*---------------------------------------------------------------------------*/

#ifndef granularKTDissipation_H
#define granularKTDissipation_H

#include "dissipationModel.H"

namespace Foam
{
namespace granular
{
namespace dissipationModels
{

class KT : public dissipationModel
{
public:

    TypeName("KT");

    KT(const dictionary& dict, const material& mat);
};

} // End namespace dissipationModels
} // End namespace granular
} // End namespace Foam

#endif
