#include "closureState.H"
#include "radialModel.H"
#include "muStarModel.H"

using Foam::constant::mathematical::pi;

Foam::scalar
Foam::granular::material::mass() const
{
    return rho * pi * std::pow(d, 3) / 6.0;
}


Foam::granular::closureState::closureState(
    const material& m,
    const scalarField& phi,
    const scalarField& T,
    const radialModel& radial,
    const muStarModel& muStar
)
    : mat(m),
      phi(phi),
      T(T),
      g0(radial.g0(phi)),
      dg0(radial.g0prime(phi)),
      // the density derivative of the cooling rate: GD99 gives d ln chi/d phi,
      // MFIX codes d chi/d phi (docs/model.md section 2.4)
      gd(formulas::garzoDufty<scalarField>(
          phi, g0, dg0, muStar.densityDerivative(g0, dg0)(), m.e
      ))
{
}


Foam::tmp<Foam::scalarField>
Foam::granular::closureState::eta0() const
{
    return 5.0 * mat.mass() / (16.0 * std::pow(mat.d, 2)) * sqrt(T / pi);
}


Foam::tmp<Foam::scalarField>
Foam::granular::closureState::GammaKT() const
{
    return mat.rho * gd.zetaStar * pow(T, 1.5) / mat.d;
}


Foam::tmp<Foam::scalarField>
Foam::granular::closureState::collisionRate() const
{
    return tmp<scalarField>(
        new scalarField(formulas::collisionRate<scalarField>(mat.d, phi, g0, T))
    );
}
