/*---------------------------------------------------------------------------*\
    granularFormulas.H: the one home of every closure formula that more than
    one library uses (header only, no link dependency):
        granularKineticTheory (the closures of granularFoam),
        granularWallBCs       (the packing limit of the paper's chi_w),
        twoPhaseMKT           (MKT for stock twoPhaseEulerFoam).

    - the packing limit phiMax = 0.636 (Torquato's pole) and the switch 0.49;
    - g0 and dg0/dphi: Carnahan-Starling and Torquato (docs/model.md 1);
    - the Garzo-Dufty (1999) dimensionless set as MFIX codes it
      (docs/model.md 2): c*, p*, eta*, gamma*, kappa*, mu*, zeta*;
    - the collision frequency, the exponential K (docs/model.md eq. 12),
      Luding's psi(x) of the MKT correction K (docs/model.md 3.2) and t_DEM,
      the binary contact time of the linear spring-dashpot.

    Every expression mirrors pydriver/theory/closures.py in the same operation
    order; tests/foam/test_closures.py (granularKineticTheory, through the
    granularClosures utility) and tests/foam/test_twophase_mkt.py (twoPhaseMKT's
    written K, gammaCoeff, kappa, nut) check both libraries against it to
    1e-12 relative.

    The Garzo-Dufty and MKT functions are templates on the field type:
    scalar, a scalarField (cells or faces) or a volScalarField; an expression is
    evaluated in the same order for each, element by element. The g0 forms
    have a branch and are scalar: a field maps them (granularFields.H).
    A Field result is returned by value: a caller returning tmp<scalarField>
    wraps it in new scalarField(...) (a tmp of the temporary would dangle).
    None of these checks its arguments: the callers do (the closures refuse
    phi outside (0, phiMax), twoPhaseMKT keeps the pole out of reach).
\*---------------------------------------------------------------------------*/

#ifndef granularFormulas_H
#define granularFormulas_H

#include "scalar.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace granular
{

//- Random close packing: g0 (Torquato) diverges here; alpha_c of the
//  Johnson-Jackson walls
static const scalar phiMax = 0.636;
//- Above this g0 is finite but steep: said in the log
static const scalar phiNearPacking = 0.62;
//- Torquato's switch from Carnahan-Starling to the pole form
static const scalar phiSwitch = 0.49;

namespace formulas
{

// * * * * * * * * * * * * * * Section 1: g0  * * * * * * * * * * * * * * * //

//- Carnahan-Starling g0 = (2 - phi)/(2 (1 - phi)^3)
inline scalar
carnahanStarlingG0(const scalar p)
{
    return (2.0 - p) / (2.0 * std::pow(1.0 - p, 3));
}

//- Its derivative (5 - 2 phi)/(2 (1 - phi)^4)
inline scalar
carnahanStarlingG0prime(const scalar p)
{
    return (5.0 - 2.0 * p) / (2.0 * std::pow(1.0 - p, 4));
}

//- Torquato (1995): Carnahan-Starling below phiSwitch, the pole form
//  g0(phiSwitch) (phiMax - phiSwitch)/(phiMax - phi) above
inline scalar
torquatoG0(const scalar p)
{
    if (p < phiSwitch)
    {
        return carnahanStarlingG0(p);
    }
    return carnahanStarlingG0(phiSwitch) * (phiMax - phiSwitch) / (phiMax - p);
}

//- dg0/dphi of torquatoG0
inline scalar
torquatoG0prime(const scalar p)
{
    if (p < phiSwitch)
    {
        return carnahanStarlingG0prime(p);
    }
    return carnahanStarlingG0(phiSwitch) * (phiMax - phiSwitch)
           / std::pow(phiMax - p, 2);
}


// * * * * * * * * * * * *  Section 2: Garzo-Dufty  * * * * * * * * * * * * //

//- Sonine coefficient of the homogeneous cooling state
inline scalar
cStar(const scalar e)
{
    return 32.0 * (1.0 - e) * (1.0 - 2.0 * sqr(e))
           / (81.0 - 17.0 * e + 30.0 * sqr(e) * (1.0 - e));
}

//- p* = 1 + 2 (1 + e) phi chi
template<class Type>
Type
pStar(const Type& phi, const Type& chi, const scalar e)
{
    return Type(1.0 + 2.0 * (1.0 + e) * phi * chi);
}

//- The cooling rate zeta_0 (of the kinetic parts)
template<class Type>
Type
zeta0(const Type& chi, const scalar e, const scalar cs)
{
    return Type((5.0 / 12.0) * chi * (1.0 - sqr(e)) * (1.0 + 3.0 * cs / 32.0));
}

//- gamma*: the bulk viscosity
template<class Type>
Type
gammaStar(const Type& phi, const Type& chi, const scalar e, const scalar cs)
{
    using constant::mathematical::pi;
    return Type(
        (128.0 / (5.0 * pi)) * sqr(phi) * chi * (1.0 + e) * (1.0 - cs / 32.0)
    );
}

//- eta* from zeta_0 and gamma*
template<class Type>
Type
etaStar(
    const Type& phi,
    const Type& chi,
    const scalar e,
    const scalar cs,
    const Type& zeta0,
    const Type& gammaStar
)
{
    const Type nuEta(chi * (1.0 - sqr(1.0 - e) / 4.0) * (1.0 - cs / 64.0));
    const Type etaK(
        (1.0 - 0.4 * (1.0 + e) * (1.0 - 3.0 * e) * phi * chi)
        / (nuEta - 0.5 * zeta0)
    );
    return Type(etaK * (1.0 + 0.8 * phi * chi * (1.0 + e)) + 0.6 * gammaStar);
}

//- eta*: the shear viscosity
template<class Type>
Type
etaStar(const Type& phi, const Type& chi, const scalar e)
{
    const scalar cs = cStar(e);
    return etaStar(
        phi, chi, e, cs, zeta0(chi, e, cs), gammaStar(phi, chi, e, cs)
    );
}

//- nu_kappa of the kinetic conductivity
template<class Type>
Type
nuK(const Type& chi, const scalar e, const scalar cs)
{
    return Type(
        (chi / 3.0) * (1.0 + e)
        * (1.0 + (33.0 / 16.0) * (1.0 - e) + (19.0 - 3.0 * e) * cs / 1024.0)
    );
}

//- kappa_k, the kinetic conductivity
template<class Type>
Type
kappaK(
    const Type& phi,
    const Type& chi,
    const scalar e,
    const scalar cs,
    const Type& pStar,
    const Type& nuK,
    const Type& zeta0
)
{
    return Type(
        (2.0 / 3.0)
        * (1.0 + 0.5 * (1.0 + pStar) * cs
           + 0.6 * phi * chi * sqr(1.0 + e)
                 * (2.0 * e - 1.0
                    + (0.5 * (1.0 + e) - 5.0 / (3.0 * (1.0 + e))) * cs))
        / (nuK - 2.0 * zeta0)
    );
}

//- kappa* from kappa_k
template<class Type>
Type
kappaStar(
    const Type& phi,
    const Type& chi,
    const scalar e,
    const scalar cs,
    const Type& kappaK
)
{
    using constant::mathematical::pi;
    return Type(
        kappaK * (1.0 + 1.2 * phi * chi * (1.0 + e))
        + (256.0 / 25.0) * (sqr(phi) / pi) * chi * (1.0 + e)
              * (1.0 + 7.0 * cs / 32.0)
    );
}

//- kappa*: the conductivity
template<class Type>
Type
kappaStar(const Type& phi, const Type& chi, const scalar e)
{
    const scalar cs = cStar(e);
    const Type z0(zeta0(chi, e, cs));
    return kappaStar(
        phi, chi, e, cs,
        kappaK(phi, chi, e, cs, pStar(phi, chi, e), nuK(chi, e, cs), z0)
    );
}

//- mu*: the grad-phi heat flux coefficient; dln is the density derivative
//  of the cooling rate (d ln chi/d phi in GD99, d chi/d phi in MFIX)
template<class Type>
Type
muStar(
    const Type& phi,
    const Type& chi,
    const Type& dchi,
    const Type& dln,
    const scalar e,
    const scalar cs,
    const Type& pStar,
    const Type& zeta0,
    const Type& kappaK,
    const Type& nuK
)
{
    const Type muK(
        2.0
        * ((1.0 + phi * dln) * zeta0 * kappaK
           + (pStar / 3.0 + (2.0 / 3.0) * phi * (1.0 + e) * (chi + phi * dchi))
                 * cs
           - 0.8 * phi * chi * (1.0 + 0.5 * phi * dln) * (1.0 + e)
                 * (e * (1.0 - e) + 0.25 * (4.0 / 3.0 + e * (1.0 - e)) * cs))
        / (2.0 * nuK - 3.0 * zeta0)
    );
    return Type(muK * (1.0 + 1.2 * phi * chi * (1.0 + e)));
}

//- zeta*: the dissipation, Gamma_KT = rho zeta* T^1.5/d
template<class Type>
Type
zetaStar(const Type& phi, const Type& chi, const scalar e, const scalar cs)
{
    using constant::mathematical::pi;
    return Type(
        (12.0 / std::sqrt(pi)) * sqr(phi) * chi * (1.0 - sqr(e))
        * (1.0 + 3.0 * cs / 32.0)
    );
}

//- The whole dimensionless set at once
template<class Type>
struct GarzoDuftyCoefficients
{
    scalar cStar;
    Type pStar, etaStar, gammaStar, kappaStar, muStar, zetaStar;
};

template<class Type>
GarzoDuftyCoefficients<Type>
garzoDufty(
    const Type& phi,
    const Type& chi,
    const Type& dchi,
    const Type& dln,
    const scalar e
)
{
    const scalar cs = cStar(e);
    const Type pS(pStar(phi, chi, e));
    const Type z0(zeta0(chi, e, cs));
    const Type gS(gammaStar(phi, chi, e, cs));
    const Type nK(nuK(chi, e, cs));
    const Type kK(kappaK(phi, chi, e, cs, pS, nK, z0));
    return GarzoDuftyCoefficients<Type>{
        cs,
        pS,
        etaStar(phi, chi, e, cs, z0, gS),
        gS,
        kappaStar(phi, chi, e, cs, kK),
        muStar(phi, chi, dchi, dln, e, cs, pS, z0, kK, nK),
        zetaStar(phi, chi, e, cs)};
}


// * * * * * * * * * * * * * * * Section 3: MKT * * * * * * * * * * * * * * //

//- The collision frequency 12/d phi g0 sqrt(T/pi) (d may be a field)
template<class Type, class DiameterType>
Type
collisionRate(
    const DiameterType& d, const Type& phi, const Type& g0, const Type& T
)
{
    using constant::mathematical::pi;
    using std::sqrt;
    return Type(12.0 / d * phi * g0 * sqrt(T / pi));
}

//- K = exp(-2 tau_c), docs/model.md eq. 12 (KForm exponential)
template<class Type>
Type
exponentialK(const Type& tauC)
{
    using std::exp;
    return Type(exp(-2.0 * tauC));
}

//- t_DEM = sqrt((pi^2 + ln^2 e) m_eff/kn): the binary contact time of the
//  linear spring-dashpot (equal spheres: m_eff = m/2); MassType and
//  StiffnessType may be fields
template<class Result, class MassType, class StiffnessType>
Result
contactTime(const scalar e, const MassType& mEff, const StiffnessType& kn)
{
    using constant::mathematical::pi;
    using std::sqrt;
    return Result(sqrt((sqr(pi) + sqr(std::log(e))) * mEff / kn));
}

//- Luding's psi(x) = -1.268 x + 0.01682 x^2 - 0.000578 x^3 (K = exp(psi))
template<class Type>
Type
ludingPsi(const Type& x)
{
    using std::pow;
    return Type(-1.268 * x + 0.01682 * x * x - 0.000578 * pow(x, 3.0));
}

//- dpsi/dx
template<class Type>
Type
ludingPsiPrime(const Type& x)
{
    return Type(-1.268 + 2 * 0.01682 * x - 3 * 0.000578 * x * x);
}

} // End namespace formulas
} // End namespace granular
} // End namespace Foam

#endif
