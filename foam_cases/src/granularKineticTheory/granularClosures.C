/*---------------------------------------------------------------------------*\
    granularKineticTheory: see granularClosures.H. Every expression mirrors
    pydriver/theory/closures.py in the same operation order.
\*---------------------------------------------------------------------------*/

#include "granularClosures.H"
#include "granularSelection.H"
#include "IOdictionary.H"
#include "Time.H"
#include "mathematicalConstants.H"

using namespace Foam::constant::mathematical;

namespace Foam
{
namespace granular
{
    defineTypeNameAndDebug(closures, 0);
}
}

// * * * * * * * * * * * * * * * Local helpers * * * * * * * * * * * * * * //

namespace
{
    inline Foam::scalar sq(Foam::scalar x) { return x*x; }

    const Foam::scalar sqrtPi = std::sqrt(Foam::constant::mathematical::pi);
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::granular::closures::closures(const IOobject& io, const dictionary& dict)
:
    regIOobject(io),
    dict_(dict),
    d_(dimensionedScalar("d", dimLength, dict).value()),
    rho_(0),
    e_(0)
{
    // the entries in the order the users meet them: model first
    if (!dict.found("model"))
    {
        FatalIOErrorInFunction(dict)
            << "entry 'model' is missing (in " << dict.name() << ")"
            << exit(FatalIOError);
    }
    checkRange(dict, "d", d_, 0, GREAT, true, true);
    rho_ = dimensionedScalar("rho", dimDensity, dict).value();
    checkRange(dict, "rho", rho_, 0, GREAT, true, true);
    e_ = dimensionedScalar("e", dimless, dict).value();
    checkRange(dict, "e", e_, 0, 1, true, false);

    radial_ = radialModel::New(dict);
    muStar_ = muStarModel::New(dict);
    dissipation_ = dissipationModel::New(dict, *this);
}


const Foam::granular::closures&
Foam::granular::closures::New(const objectRegistry& db)
{
    if (db.foundObject<closures>(typeName))
    {
        return db.lookupObject<closures>(typeName);
    }

    const IOdictionary* dictPtr =
        db.findObject<IOdictionary>("granularProperties");
    if (!dictPtr)
    {
        IOobject dictIO
        (
            "granularProperties",
            db.time().constant(),
            db,
            IOobject::MUST_READ,
            IOobject::NO_WRITE
        );
        if (!dictIO.typeHeaderOk<IOdictionary>(true))
        {
            FatalErrorInFunction
                << "the granular closures (and the Johnson-Jackson granular"
                << " wall conditions) need constant/granularProperties"
                << exit(FatalError);
        }
        dictPtr = &regIOobject::store(new IOdictionary(dictIO));
    }

    return regIOobject::store
    (
        new closures
        (
            IOobject
            (
                typeName,
                db.time().constant(),
                db,
                IOobject::NO_READ,
                IOobject::NO_WRITE
            ),
            *dictPtr
        )
    );
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::scalar Foam::granular::closures::mass() const
{
    return rho_*pi*std::pow(d_, 3)/6.0;
}


Foam::scalar Foam::granular::closures::cStar(scalar e)
{
    return 32.0*(1.0 - e)*(1.0 - 2.0*sq(e))
       /(81.0 - 17.0*e + 30.0*sq(e)*(1.0 - e));
}


Foam::granular::coefficients
Foam::granular::closures::dimensionless(scalar phi) const
{
    return dimensionless(phi, e_);
}


Foam::granular::coefficients
Foam::granular::closures::dimensionless(scalar phi, scalar e) const
{
    coefficients c;
    const scalar chi = g0(phi);
    const scalar dchi = dg0(phi);
    const scalar cs = cStar(e);
    c.g0 = chi;
    c.dg0 = dchi;
    c.cStar = cs;

    const scalar pStar = 1.0 + 2.0*(1.0 + e)*phi*chi;
    const scalar zeta0 = (5.0/12.0)*chi*(1.0 - sq(e))*(1.0 + 3.0*cs/32.0);
    const scalar nuEta = chi*(1.0 - sq(1.0 - e)/4.0)*(1.0 - cs/64.0);
    const scalar gammaStar =
        (128.0/(5.0*pi))*sq(phi)*chi*(1.0 + e)*(1.0 - cs/32.0);
    const scalar etaK =
        (1.0 - 0.4*(1.0 + e)*(1.0 - 3.0*e)*phi*chi)/(nuEta - 0.5*zeta0);
    const scalar etaStar =
        etaK*(1.0 + 0.8*phi*chi*(1.0 + e)) + 0.6*gammaStar;
    const scalar nuK =
        (chi/3.0)*(1.0 + e)
       *(1.0 + (33.0/16.0)*(1.0 - e) + (19.0 - 3.0*e)*cs/1024.0);
    const scalar kappaK =
        (2.0/3.0)
       *(
            1.0 + 0.5*(1.0 + pStar)*cs
          + 0.6*phi*chi*sq(1.0 + e)
           *(2.0*e - 1.0 + (0.5*(1.0 + e) - 5.0/(3.0*(1.0 + e)))*cs)
        )/(nuK - 2.0*zeta0);
    const scalar kappaStar =
        kappaK*(1.0 + 1.2*phi*chi*(1.0 + e))
      + (256.0/25.0)*(sq(phi)/pi)*chi*(1.0 + e)*(1.0 + 7.0*cs/32.0);

    // The density derivative of the cooling rate: GD99 gives d ln chi/d phi,
    // MFIX codes d chi/d phi (docs/model.md section 2.4)
    const scalar dln = muStar_->densityDerivative(chi, dchi);
    const scalar muK =
        2.0*(
            (1.0 + phi*dln)*zeta0*kappaK
          + (pStar/3.0 + (2.0/3.0)*phi*(1.0 + e)*(chi + phi*dchi))*cs
          - 0.8*phi*chi*(1.0 + 0.5*phi*dln)*(1.0 + e)
           *(e*(1.0 - e) + 0.25*(4.0/3.0 + e*(1.0 - e))*cs)
        )/(2.0*nuK - 3.0*zeta0);
    const scalar muStar = muK*(1.0 + 1.2*phi*chi*(1.0 + e));
    const scalar zetaStar =
        (12.0/sqrtPi)*sq(phi)*chi*(1.0 - sq(e))*(1.0 + 3.0*cs/32.0);

    c.pStar = pStar;
    c.etaStar = etaStar;
    c.gammaStar = gammaStar;
    c.kappaStar = kappaStar;
    c.muStar = muStar;
    c.zetaStar = zetaStar;
    return c;
}


Foam::scalar Foam::granular::closures::eta0(scalar T) const
{
    return 5.0*mass()/(16.0*std::pow(d_, 2))*std::sqrt(T/pi);
}


// The single-value accessors are transport() itself: one formula each, the
// same numbers the solver uses (the granularClosures utility prints them)
Foam::scalar Foam::granular::closures::pressure(scalar phi, scalar T) const
{
    scalar p, dpdphi, eta, lambda, kappa, kappaPhi;
    transport(phi, T, p, dpdphi, eta, lambda, kappa, kappaPhi);
    return p;
}


Foam::scalar Foam::granular::closures::dPressuredPhi
(
    scalar phi, scalar T
) const
{
    scalar p, dpdphi, eta, lambda, kappa, kappaPhi;
    transport(phi, T, p, dpdphi, eta, lambda, kappa, kappaPhi);
    return dpdphi;
}


Foam::scalar Foam::granular::closures::shearViscosity
(
    scalar phi, scalar T
) const
{
    scalar p, dpdphi, eta, lambda, kappa, kappaPhi;
    transport(phi, T, p, dpdphi, eta, lambda, kappa, kappaPhi);
    return eta;
}


Foam::scalar Foam::granular::closures::bulkViscosity
(
    scalar phi, scalar T
) const
{
    scalar p, dpdphi, eta, lambda, kappa, kappaPhi;
    transport(phi, T, p, dpdphi, eta, lambda, kappa, kappaPhi);
    return lambda;
}


Foam::scalar Foam::granular::closures::conductivity
(
    scalar phi, scalar T
) const
{
    scalar p, dpdphi, eta, lambda, kappa, kappaPhi;
    transport(phi, T, p, dpdphi, eta, lambda, kappa, kappaPhi);
    return kappa;
}


Foam::scalar Foam::granular::closures::phiConductivity
(
    scalar phi, scalar T
) const
{
    scalar p, dpdphi, eta, lambda, kappa, kappaPhi;
    transport(phi, T, p, dpdphi, eta, lambda, kappa, kappaPhi);
    return kappaPhi;
}


Foam::scalar Foam::granular::closures::dissipationKT
(
    scalar phi, scalar T
) const
{
    return rho_*dimensionless(phi).zetaStar*std::pow(T, 1.5)/d_;
}


void Foam::granular::closures::transport
(
    scalar phi, scalar T,
    scalar& p, scalar& dpdphi, scalar& eta, scalar& lambda,
    scalar& kappa, scalar& kappaPhi
) const
{
    const coefficients c = dimensionless(phi);
    const scalar visc0 = eta0(T);
    const scalar kappa0 = 3.75*visc0;
    p = rho_*phi*T*c.pStar;
    // d(phi p*)/dphi at fixed T: the only copy of dp/dphi
    dpdphi =
        rho_*T*(1.0 + 2.0*(1.0 + e_)*(2.0*phi*c.g0 + sq(phi)*c.dg0));
    eta = visc0*c.etaStar;
    lambda = visc0*c.gammaStar;
    kappa = kappa0*c.kappaStar;
    kappaPhi = T*kappa0*c.muStar/phi;
}


void Foam::granular::closures::correct
(
    const volScalarField& alpha,
    const volScalarField& Theta,
    volScalarField& p,
    volScalarField& dpdalpha,
    volScalarField& eta,
    volScalarField& lambda,
    volScalarField& kappa,
    volScalarField& kappaPhi
) const
{
    forAll(alpha, celli)
    {
        transport
        (
            alpha[celli], max(Theta[celli], VSMALL),
            p[celli], dpdalpha[celli], eta[celli], lambda[celli],
            kappa[celli], kappaPhi[celli]
        );
    }
    forAll(alpha.boundaryField(), patchi)
    {
        const fvPatchScalarField& ab = alpha.boundaryField()[patchi];
        if (ab.coupled())
        {
            continue;
        }
        const fvPatchScalarField& Tb = Theta.boundaryField()[patchi];
        scalarField& pb = p.boundaryFieldRef()[patchi];
        scalarField& db = dpdalpha.boundaryFieldRef()[patchi];
        scalarField& eb = eta.boundaryFieldRef()[patchi];
        scalarField& lb = lambda.boundaryFieldRef()[patchi];
        scalarField& kb = kappa.boundaryFieldRef()[patchi];
        scalarField& kpb = kappaPhi.boundaryFieldRef()[patchi];
        forAll(ab, facei)
        {
            transport
            (
                ab[facei], max(Tb[facei], VSMALL),
                pb[facei], db[facei], eb[facei], lb[facei],
                kb[facei], kpb[facei]
            );
        }
    }
    p.correctBoundaryConditions();
    dpdalpha.correctBoundaryConditions();
    eta.correctBoundaryConditions();
    lambda.correctBoundaryConditions();
    kappa.correctBoundaryConditions();
    kappaPhi.correctBoundaryConditions();
}


Foam::scalar Foam::granular::closures::collisionRate
(
    scalar phi, scalar T
) const
{
    return 12.0/d_*phi*g0(phi)*std::sqrt(T/pi);
}


// ************************************************************************* //
