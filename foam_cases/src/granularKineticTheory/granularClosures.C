/*---------------------------------------------------------------------------*\
    granularKineticTheory: see granularClosures.H. Every expression mirrors
    pydriver/closures.py in the same operation order.
\*---------------------------------------------------------------------------*/

#include "granularClosures.H"
#include "mathematicalConstants.H"

using namespace Foam::constant::mathematical;

// * * * * * * * * * * * * * * * Local helpers * * * * * * * * * * * * * * //

namespace
{
    inline Foam::scalar sq(Foam::scalar x) { return x*x; }

    const Foam::scalar sqrtPi = std::sqrt(Foam::constant::mathematical::pi);

    // (2-0.49)/(2(1-0.49)^3), as Python computes it
    const Foam::scalar g0AtSwitch =
        (2.0 - Foam::granular::phiSwitch)
       /(2.0*std::pow(1.0 - Foam::granular::phiSwitch, 3));
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

void Foam::granular::closures::checkRange
(
    const dictionary& dict, const word& key, scalar value,
    scalar low, scalar high, bool lowOpen, bool highOpen
)
{
    const bool ok =
        std::isfinite(value)
     && (lowOpen ? value > low : value >= low)
     && (highOpen ? value < high : value <= high);

    if (!ok)
    {
        FatalIOErrorInFunction(dict)
            << "entry '" << key << "' = " << value << " is out of range: "
            << "allowed " << (lowOpen ? "(" : "[") << low << ", "
            << high << (highOpen ? ")" : "]")
            << " (in " << dict.name() << ")"
            << exit(FatalIOError);
    }
}


Foam::granular::closures::closures(const dictionary& dict)
:
    model_(KT),
    g0Form_(torquato),
    muForm_(gd99),
    KForm_(exponential),
    ektForm_(sedfoam),
    d_(0),
    rho_(0),
    e_(0),
    tc_(0)
{
    const word modelName(dict.get<word>("model"));
    if (modelName == "KT") model_ = KT;
    else if (modelName == "MKT") model_ = MKT;
    else if (modelName == "EKT") model_ = EKT;
    else
    {
        FatalIOErrorInFunction(dict)
            << "entry 'model' = " << modelName
            << " is not one of KT, MKT, EKT (in " << dict.name() << ")"
            << exit(FatalIOError);
    }

    d_ = dimensionedScalar("d", dimLength, dict).value();
    checkRange(dict, "d", d_, 0, GREAT, true, true);
    rho_ = dimensionedScalar("rho", dimDensity, dict).value();
    checkRange(dict, "rho", rho_, 0, GREAT, true, true);
    e_ = dimensionedScalar("e", dimless, dict).value();
    checkRange(dict, "e", e_, 0, 1, true, false);

    const word g0Name(dict.getOrDefault<word>("g0Form", "torquato"));
    if (g0Name == "torquato") g0Form_ = torquato;
    else if (g0Name == "carnahanStarling") g0Form_ = carnahanStarling;
    else
    {
        FatalIOErrorInFunction(dict)
            << "entry 'g0Form' = " << g0Name
            << " is not one of torquato, carnahanStarling"
            << " (in " << dict.name() << ")" << exit(FatalIOError);
    }

    const word muName(dict.getOrDefault<word>("muForm", "gd99"));
    if (muName == "gd99") muForm_ = gd99;
    else if (muName == "mfix") muForm_ = mfix;
    else
    {
        FatalIOErrorInFunction(dict)
            << "entry 'muForm' = " << muName << " is not one of gd99, mfix"
            << " (in " << dict.name() << ")" << exit(FatalIOError);
    }

    if (model_ == EKT)
    {
        const word ektName(dict.getOrDefault<word>("ektForm", "sedfoam"));
        if (ektName == "sedfoam") ektForm_ = sedfoam;
        else if (ektName == "f3f2") ektForm_ = f3f2;
        else
        {
            FatalIOErrorInFunction(dict)
                << "entry 'ektForm' = " << ektName
                << " is not one of sedfoam, f3f2"
                << " (in " << dict.name() << ")" << exit(FatalIOError);
        }
    }
    else if (dict.found("ektForm"))
    {
        WarningInFunction
            << "entry 'ektForm' is used by model EKT only; ignored" << endl;
    }

    if (model_ == MKT)
    {
        const word KName(dict.getOrDefault<word>("KForm", "exponential"));
        if (KName == "exponential") KForm_ = exponential;
        else if (KName == "luding") KForm_ = luding;
        else if (KName == "ludingPrinted") KForm_ = ludingPrinted;
        else
        {
            FatalIOErrorInFunction(dict)
                << "entry 'KForm' = " << KName
                << " is not one of exponential, luding, ludingPrinted"
                << " (in " << dict.name() << ")" << exit(FatalIOError);
        }

        const bool hasKn = dict.found("kn");
        const bool hasTc = dict.found("tc");
        if (hasKn == hasTc)
        {
            FatalIOErrorInFunction(dict)
                << "model MKT needs exactly one of the entries 'kn' "
                << "(spring stiffness, N/m) or 'tc' (cutoff time, s)"
                << " (in " << dict.name() << ")" << exit(FatalIOError);
        }
        if (hasKn)
        {
            const scalar kn =
                dimensionedScalar("kn", dimMass/sqr(dimTime), dict).value();
            checkRange(dict, "kn", kn, 0, GREAT, true, true);
            tc_ = contactTime(kn, e_, 0.5*mass());
        }
        else
        {
            tc_ = dimensionedScalar("tc", dimTime, dict).value();
            checkRange(dict, "tc", tc_, 0, GREAT, false, true);
        }
    }
    else
    {
        for (const word key : {"KForm", "kn", "tc"})
        {
            if (dict.found(key))
            {
                WarningInFunction
                    << "entry '" << key << "' is used by model MKT only;"
                    << " ignored for model " << modelName << endl;
            }
        }
    }
}


Foam::granular::closures::closures
(
    modelType model, scalar d, scalar rho, scalar e, scalar tc,
    g0Type g0Form, muType muForm, KType KForm, ektType ektForm
)
:
    model_(model),
    g0Form_(g0Form),
    muForm_(muForm),
    KForm_(KForm),
    ektForm_(ektForm),
    d_(d),
    rho_(rho),
    e_(e),
    tc_(model == MKT ? tc : 0)
{}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::word Foam::granular::closures::modelName() const
{
    return model_ == KT ? "KT" : (model_ == MKT ? "MKT" : "EKT");
}


Foam::scalar Foam::granular::closures::mass() const
{
    return rho_*pi*std::pow(d_, 3)/6.0;
}


Foam::scalar Foam::granular::closures::contactTime
(
    scalar kn, scalar e, scalar mEff
)
{
    return std::sqrt((sq(pi) + sq(std::log(e)))*mEff/kn);
}


Foam::scalar Foam::granular::closures::g0(scalar p, g0Type form)
{
    if (form == carnahanStarling || p < phiSwitch)
    {
        return (2.0 - p)/(2.0*std::pow(1.0 - p, 3));
    }
    return g0AtSwitch*(phiMax - phiSwitch)/(phiMax - p);
}


Foam::scalar Foam::granular::closures::dg0(scalar p, g0Type form)
{
    if (form == carnahanStarling || p < phiSwitch)
    {
        return (5.0 - 2.0*p)/(2.0*std::pow(1.0 - p, 4));
    }
    return g0AtSwitch*(phiMax - phiSwitch)/std::pow(phiMax - p, 2);
}


Foam::scalar Foam::granular::closures::g0(scalar phi) const
{
    return g0(phi, g0Form_);
}


Foam::scalar Foam::granular::closures::dg0(scalar phi) const
{
    return dg0(phi, g0Form_);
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
    // MFIX codes d chi/d phi (model.md section 2, the open point)
    const scalar dln = (muForm_ == gd99) ? dchi/chi : dchi;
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


Foam::scalar Foam::granular::closures::pressure(scalar phi, scalar T) const
{
    return rho_*phi*T*dimensionless(phi).pStar;
}


Foam::scalar Foam::granular::closures::dPressuredPhi
(
    scalar phi, scalar T
) const
{
    const scalar chi = g0(phi);
    return rho_*T*(1.0 + 2.0*(1.0 + e_)*(2.0*phi*chi + sq(phi)*dg0(phi)));
}


Foam::scalar Foam::granular::closures::shearViscosity
(
    scalar phi, scalar T
) const
{
    return eta0(T)*dimensionless(phi).etaStar;
}


Foam::scalar Foam::granular::closures::bulkViscosity
(
    scalar phi, scalar T
) const
{
    return eta0(T)*dimensionless(phi).gammaStar;
}


Foam::scalar Foam::granular::closures::conductivity
(
    scalar phi, scalar T
) const
{
    return 3.75*eta0(T)*dimensionless(phi).kappaStar;
}


Foam::scalar Foam::granular::closures::phiConductivity
(
    scalar phi, scalar T
) const
{
    return T*(3.75*eta0(T))*dimensionless(phi).muStar/phi;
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
    dpdphi =
        rho_*T*(1.0 + 2.0*(1.0 + e_)*(2.0*phi*c.g0 + sq(phi)*c.dg0));
    eta = visc0*c.etaStar;
    lambda = visc0*c.gammaStar;
    kappa = kappa0*c.kappaStar;
    kappaPhi = T*kappa0*c.muStar/phi;
}


Foam::scalar Foam::granular::closures::collisionRate
(
    scalar phi, scalar T
) const
{
    return 12.0/d_*phi*g0(phi)*std::sqrt(T/pi);
}


Foam::scalar Foam::granular::closures::KofTau(scalar tauC, KType form)
{
    if (form == exponential)
    {
        return std::exp(-2.0*tauC);
    }
    const scalar x =
        (form == luding) ? sqrtPi*tauC : std::sqrt(pi*tauC);
    return std::exp(-1.268*x + 0.01682*sq(x) - 0.000578*std::pow(x, 3));
}


Foam::scalar Foam::granular::closures::dlnKdlnTau(scalar tauC, KType form)
{
    if (form == exponential)
    {
        return -2.0*tauC;
    }
    const scalar x =
        (form == luding) ? sqrtPi*tauC : std::sqrt(pi*tauC);
    const scalar dpsi = -1.268 + 2*0.01682*x - 3*0.000578*sq(x);
    return (form == luding) ? x*dpsi : 0.5*x*dpsi;
}


Foam::scalar Foam::granular::closures::K(scalar phi, scalar T) const
{
    if (model_ != MKT || tc_ == 0)
    {
        return 1.0;
    }
    return KofTau(tc_*collisionRate(phi, T), KForm_);
}


Foam::scalar Foam::granular::closures::dlnKdT(scalar phi, scalar T) const
{
    if (model_ != MKT || tc_ == 0)
    {
        return 0.0;
    }
    // tau_c ~ sqrt(T)
    return dlnKdlnTau(tc_*collisionRate(phi, T), KForm_)/(2.0*T);
}


Foam::scalar Foam::granular::closures::ektLength(scalar phi) const
{
    const scalar chi = g0(phi);
    if (ektForm_ == sedfoam)
    {
        return max
        (
            1.0,
            0.5*std::pow(30.0*(1.0 - e_)*sq(phi)*chi/(1.0 + pi/12.0), 1.0/3.0)
        );
    }
    const scalar f3 = (12.0/sqrtPi)*(1.0 - sq(e_))*sq(phi)*chi;
    const scalar f2 = (5.0*sqrtPi/96.0)*dimensionless(phi).etaStar;
    const scalar lStar = 0.25*std::pow(phi*chi, 1.0/3.0);
    return max(1.0, std::pow(f3/f2, 1.0/3.0)*std::pow(lStar, 2.0/3.0));
}


Foam::scalar Foam::granular::closures::ektDissipation
(
    scalar phi, scalar T, scalar divU
) const
{
    const scalar length = ektLength(phi)*d_;
    const scalar chi = g0(phi);
    return 3.0*(1.0 - sq(e_))*sq(phi)*rho_*chi
       *(4.0/length*std::sqrt(T/pi) - divU)*T;
}


Foam::scalar Foam::granular::closures::dissipation
(
    scalar phi, scalar T, scalar divU
) const
{
    if (model_ == EKT)
    {
        return ektDissipation(phi, T, divU);
    }
    return dissipationKT(phi, T)*K(phi, T);
}


Foam::scalar Foam::granular::closures::dDissipationdT
(
    scalar phi, scalar T, scalar divU
) const
{
    if (model_ == EKT)
    {
        const scalar length = ektLength(phi)*d_;
        return 3.0*(1.0 - sq(e_))*sq(phi)*rho_*g0(phi)
           *(1.5*4.0/length*std::sqrt(T/pi) - divU);
    }
    return dissipation(phi, T, divU)*(1.5/T + dlnKdT(phi, T));
}


// ************************************************************************* //
