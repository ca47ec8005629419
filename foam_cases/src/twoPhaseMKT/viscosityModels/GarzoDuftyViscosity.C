// Garzo-Dufty (1999) shear viscosity as an extra entry `GarzoDufty` of stock twoPhaseEulerFoam's
// viscosityModel table. Stock convention: nu = eta/rho_s (alpha inside), so with
// eta0 = (5 m/(16 d^2)) sqrt(Theta/pi) = (5 sqrt(pi)/96) rho d sqrt(Theta): nu = (5 sqrt(pi)/96) d sqrt(Theta) eta*.
// eta*: granularKineticTheory/granularFormulas.H, the closures' own (pydriver/theory/closures.py eta_star).

#include "viscosityModel.H"
#include "addToRunTimeSelectionTable.H"
#include "granularFormulas.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace viscosityModels
{

class GarzoDufty : public viscosityModel
{
public:

    TypeName("GarzoDufty");

    GarzoDufty(const dictionary& dict)
        : viscosityModel(dict)
    {
    }

    virtual ~GarzoDufty() = default;

    tmp<volScalarField>
    nu(const volScalarField& alpha1,
       const volScalarField& Theta,
       const volScalarField& g0,
       const volScalarField&,
       const volScalarField& da,
       const dimensionedScalar& e) const
    {
        const scalar sqrtPi = sqrt(constant::mathematical::pi);
        return (5.0 * sqrtPi / 96.0) * da * sqrt(Theta)
               * granular::formulas::etaStar<volScalarField>(
                   alpha1, g0, e.value()
               );
    }
};

defineTypeNameAndDebug(GarzoDufty, 0);
addToRunTimeSelectionTable(viscosityModel, GarzoDufty, dictionary);

} // End namespace viscosityModels
} // End namespace kineticTheoryModels
} // End namespace Foam
