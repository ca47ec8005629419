// Garzo-Dufty (1999) conductivity as an extra entry `GarzoDufty` of stock twoPhaseEulerFoam's
// conductivityModel table: kappa = (15/4) eta0 kappa*, eta0 = (5 sqrt(pi)/96) rho d sqrt(Theta).
// kappa*: granularKineticTheory/granularFormulas.H, the closures' own (pydriver/theory/closures.py kappa_star).
// The stock Theta equation has no grad-alpha heat flux, so GD's mu* term has no place here.

#include "conductivityModel.H"
#include "addToRunTimeSelectionTable.H"
#include "granularFormulas.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace conductivityModels
{

class GarzoDufty : public conductivityModel
{
public:

    TypeName("GarzoDufty");

    GarzoDufty(const dictionary& dict)
        : conductivityModel(dict)
    {
    }

    virtual ~GarzoDufty() = default;

    tmp<volScalarField> kappa(
        const volScalarField& alpha1,
        const volScalarField& Theta,
        const volScalarField& g0,
        const volScalarField& rho1,
        const volScalarField& da,
        const dimensionedScalar& e
    ) const
    {
        const scalar sqrtPi = sqrt(constant::mathematical::pi);
        return 3.75 * (5.0 * sqrtPi / 96.0) * rho1 * da * sqrt(Theta)
               * granular::formulas::kappaStar<volScalarField>(
                   alpha1, g0, e.value()
               );
    }
};

defineTypeNameAndDebug(GarzoDufty, 0);
addToRunTimeSelectionTable(conductivityModel, GarzoDufty, dictionary);

} // End namespace conductivityModels
} // End namespace kineticTheoryModels
} // End namespace Foam
