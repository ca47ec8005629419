/*---------------------------------------------------------------------------*\
Class
    Foam::granular::radialModels::Torquato

Description
    Torquato (1995): Carnahan-Starling below phi = 0.49, the pole form
    g0(0.49) (phi_max - 0.49)/(phi_max - phi) above, phi_max = 0.636
    (g0Form torquato; granularFormulas.H).

SourceFiles
    TorquatoRadial.C
\*---------------------------------------------------------------------------*/

#ifndef granularTorquatoRadial_H
#define granularTorquatoRadial_H

#include "radialModel.H"

namespace Foam
{
namespace granular
{
namespace radialModels
{

class Torquato : public radialModel
{
public:

    TypeName("torquato");

    explicit Torquato(const dictionary& dict)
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
