// Torquato (1995) radial distribution at contact, as an extra entry `Torquato` of stock
// twoPhaseEulerFoam's radialModel table: Carnahan-Starling below alpha = 0.49, a pole at random close
// packing 0.636 above. Must equal pydriver/theory/closures.py g0 and dg0_dphi (form "torquato").
// The packing limit is Torquato's 0.636, not the case's alphaMax (the closures use 0.636 too).

#include "radialModel.H"
#include "addToRunTimeSelectionTable.H"
#include "cellwise.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace radialModels
{

class Torquato
:
    public radialModel
{
    static constexpr scalar switch_ = 0.49;
    static constexpr scalar packing_ = 0.636;

    // Keeps the pole out of reach (alpha >= 0.636 has no g0); the closures refuse such alpha
    static scalar gap(const scalar a)
    {
        return max(packing_ - a, 1e-10);
    }

    static scalar carnahan(const scalar a)
    {
        return (2.0 - a)/(2.0*pow3(1.0 - a));
    }

public:

    TypeName("Torquato");

    Torquato(const dictionary& dict)
    :
        radialModel(dict)
    {}

    virtual ~Torquato() = default;

    static scalar g0(const scalar a)
    {
        return a < switch_
            ? carnahan(a)
            : carnahan(switch_)*(packing_ - switch_)/gap(a);
    }

    static scalar g0prime(const scalar a)
    {
        return a < switch_
            ? (5.0 - 2.0*a)/(2.0*pow4(1.0 - a))
            : carnahan(switch_)*(packing_ - switch_)/sqr(gap(a));
    }

    tmp<volScalarField> g0
    (
        const volScalarField& alpha,
        const dimensionedScalar&,
        const dimensionedScalar&
    ) const
    {
        return cellwise("g0", dimless, alpha, [](scalar a) { return g0(a); });
    }

    tmp<volScalarField> g0prime
    (
        const volScalarField& alpha,
        const dimensionedScalar&,
        const dimensionedScalar&
    ) const
    {
        return cellwise
        (
            "g0prime", dimless, alpha, [](scalar a) { return g0prime(a); }
        );
    }
};

defineTypeNameAndDebug(Torquato, 0);
addToRunTimeSelectionTable(radialModel, Torquato, dictionary);

} // End namespace radialModels
} // End namespace kineticTheoryModels
} // End namespace Foam
