/*---------------------------------------------------------------------------*\
Class
    Foam::granular::closureState

Description
    The closures evaluated once at fields of phi and T (the cells, a patch's
    faces, or any list of points): g0, dg0/dphi and the Garzo-Dufty
    dimensionless set (granularFormulas.H), with the material they belong to.
    closures::evaluate builds it; the transport coefficients
    (closures::transport) and every dissipationModel read it, so one
    evaluation computes the set once.

    material: d, rho, e (what the dissipation models are constructed from).

SourceFiles
    closureState.C
\*---------------------------------------------------------------------------*/

#ifndef granularClosureState_H
#define granularClosureState_H

#include "scalarField.H"
#include "granularFormulas.H"

namespace Foam
{
namespace granular
{

class radialModel;
class muStarModel;

//- The particles: diameter d (m), density rho (kg/m^3), restitution e
struct material
{
    scalar d;
    scalar rho;
    scalar e;

    //- rho pi d^3/6
    scalar mass() const;
};


class closureState
{
public:

    //- The material
    const material mat;

    //- Solid fraction and granular temperature (m^2/s^2) of each point
    const scalarField phi;
    const scalarField T;

    //- g0 and dg0/dphi
    const scalarField g0;
    const scalarField dg0;

    //- c*, p*, eta*, gamma*, kappa*, mu*, zeta*
    const formulas::GarzoDuftyCoefficients<scalarField> gd;

    //- Evaluate at phi and T (T > 0) with the given g0 and mu* forms
    closureState(
        const material& mat,
        const scalarField& phi,
        const scalarField& T,
        const radialModel& radial,
        const muStarModel& muStar
    );

    //- The number of points
    label size() const { return phi.size(); }

    //- eta_0 = 5 m/(16 d^2) sqrt(T/pi)
    tmp<scalarField> eta0() const;

    //- Gamma_KT = rho zeta* T^1.5/d (W/m^3): the dissipation with K = 1
    tmp<scalarField> GammaKT() const;

    //- The collision frequency 12/d phi g0 sqrt(T/pi)
    tmp<scalarField> collisionRate() const;
};

} // End namespace granular
} // End namespace Foam

#endif
