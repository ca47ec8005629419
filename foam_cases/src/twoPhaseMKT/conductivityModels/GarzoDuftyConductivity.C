// Garzo-Dufty (1999) conductivity as an extra entry `GarzoDufty` of stock twoPhaseEulerFoam's
// conductivityModel table: kappa = (15/4) eta0 kappa*, eta0 = (5 sqrt(pi)/96) rho d sqrt(Theta).
// The stock Theta equation has no grad-alpha heat flux, so GD's mu* term has no place here.

#include "conductivityModel.H"
#include "addToRunTimeSelectionTable.H"
#include "GarzoDufty.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace conductivityModels
{

class GarzoDufty
:
    public conductivityModel
{
public:

    TypeName("GarzoDufty");

    GarzoDufty(const dictionary& dict)
    :
        conductivityModel(dict)
    {}

    virtual ~GarzoDufty() = default;

    tmp<volScalarField> kappa
    (
        const volScalarField& alpha1,
        const volScalarField& Theta,
        const volScalarField& g0,
        const volScalarField& rho1,
        const volScalarField& da,
        const dimensionedScalar& e
    ) const
    {
        const scalar sqrtPi = sqrt(constant::mathematical::pi);
        tmp<volScalarField> tkappaStar
        (
            volScalarField::New("kappaStar", alpha1.mesh(), dimless)
        );
        volScalarField& kappaStar = tkappaStar.ref();
        forAll(kappaStar, i)
        {
            kappaStar[i] =
                Foam::GarzoDufty::kappaStar(alpha1[i], g0[i], e.value());
        }
        volScalarField::Boundary& b = kappaStar.boundaryFieldRef();
        forAll(b, patchi)
        {
            forAll(b[patchi], facei)
            {
                b[patchi][facei] = Foam::GarzoDufty::kappaStar
                (
                    alpha1.boundaryField()[patchi][facei],
                    g0.boundaryField()[patchi][facei],
                    e.value()
                );
            }
        }
        return 3.75*(5.0*sqrtPi/96.0)*rho1*da*sqrt(Theta)*tkappaStar;
    }
};

defineTypeNameAndDebug(GarzoDufty, 0);
addToRunTimeSelectionTable(conductivityModel, GarzoDufty, dictionary);

} // End namespace conductivityModels
} // End namespace kineticTheoryModels
} // End namespace Foam
