// Torquato (1995) radial distribution at contact, as an extra entry `Torquato` of stock
// twoPhaseEulerFoam's radialModel table: Carnahan-Starling below alpha = 0.49, a pole at random close
// packing 0.636 above: the formulas of granularKineticTheory/granularFormulas.H, which the closures of
// granularFoam use (pydriver/theory/closures.py g0 and dg0_dphi, form "torquato").
// The packing limit is Torquato's 0.636, not the case's alphaMax (the closures use 0.636 too).

#include "radialModel.H"
#include "addToRunTimeSelectionTable.H"
#include "granularFormulas.H"
#include "granularFields.H"

namespace Foam
{
namespace kineticTheoryModels
{
namespace radialModels
{

class Torquato : public radialModel
{
    // Keeps the pole out of reach (alpha >= 0.636 has no g0); the closures refuse such alpha
    static scalar reachable(const scalar a)
    {
        return min(a, granular::phiMax - 1e-10);
    }

    static tmp<scalarField> g0(const scalarField& alpha)
    {
        return granular::pointwise(
            alpha, [](scalar a)
            { return granular::formulas::torquatoG0(reachable(a)); }
        );
    }

    static tmp<scalarField> g0prime(const scalarField& alpha)
    {
        return granular::pointwise(
            alpha, [](scalar a)
            { return granular::formulas::torquatoG0prime(reachable(a)); }
        );
    }

public:

    TypeName("Torquato");

    Torquato(const dictionary& dict)
        : radialModel(dict)
    {
    }

    virtual ~Torquato() = default;

    tmp<volScalarField>
    g0(const volScalarField& alpha,
       const dimensionedScalar&,
       const dimensionedScalar&) const
    {
        return granular::volField(
            "g0", dimless, alpha, [](const scalarField& a) { return g0(a); }
        );
    }

    tmp<volScalarField>
    g0prime(const volScalarField& alpha, const dimensionedScalar&, const dimensionedScalar&)
        const
    {
        return granular::volField(
            "g0prime", dimless, alpha,
            [](const scalarField& a) { return g0prime(a); }
        );
    }
};

defineTypeNameAndDebug(Torquato, 0);
addToRunTimeSelectionTable(radialModel, Torquato, dictionary);

} // End namespace radialModels
} // End namespace kineticTheoryModels
} // End namespace Foam
