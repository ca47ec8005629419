/*---------------------------------------------------------------------------*\
Class
    Foam::granular::radialModels::CarnahanStarling

Description
    Carnahan-Starling: g0 = (2 - phi)/(2 (1 - phi)^3)
    (g0Form carnahanStarling; granularFormulas.H).

SourceFiles
    CarnahanStarlingRadial.C
\*---------------------------------------------------------------------------*/

#ifndef granularCarnahanStarlingRadial_H
#define granularCarnahanStarlingRadial_H

#include "radialModel.H"

namespace Foam
{
namespace granular
{
namespace radialModels
{

class CarnahanStarling : public radialModel
{
public:

    TypeName("carnahanStarling");

    explicit CarnahanStarling(const dictionary& dict)
        : radialModel(dict)
    {
    }

    using radialModel::g0;
    using radialModel::g0prime;

    tmp<scalarField> g0(const scalarField& phi) const override;
    tmp<scalarField> g0prime(const scalarField& phi) const override;
};

} // End namespace radialModels
} // End namespace granular
} // End namespace Foam

#endif
