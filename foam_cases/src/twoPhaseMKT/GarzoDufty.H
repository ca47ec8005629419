// Garzo-Dufty (1999) dimensionless shear viscosity eta* and conductivity kappa* at (phi, chi = g0, e),
// as MFIX's GD_99 codes them. Must equal pydriver/theory/closures.py dimensionless() (eta_star,
// kappa_star); tests/foam/test_twophase_mkt.py checks the written nut and kappa against it.
#ifndef twoPhaseMKT_GarzoDufty_H
#define twoPhaseMKT_GarzoDufty_H

#include "scalar.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace GarzoDufty
{

// Sonine coefficient of the homogeneous cooling state
inline scalar cStar(const scalar e)
{
    return 32.0*(1.0 - e)*(1.0 - 2.0*sqr(e))
        /(81.0 - 17.0*e + 30.0*sqr(e)*(1.0 - e));
}

inline scalar zeta0(const scalar chi, const scalar e, const scalar cs)
{
    return (5.0/12.0)*chi*(1.0 - sqr(e))*(1.0 + 3.0*cs/32.0);
}

inline scalar etaStar(const scalar phi, const scalar chi, const scalar e)
{
    const scalar pi = constant::mathematical::pi;
    const scalar cs = cStar(e);
    const scalar nuEta = chi*(1.0 - sqr(1.0 - e)/4.0)*(1.0 - cs/64.0);
    const scalar gammaStar =
        (128.0/(5.0*pi))*sqr(phi)*chi*(1.0 + e)*(1.0 - cs/32.0);
    const scalar etaK =
        (1.0 - 0.4*(1.0 + e)*(1.0 - 3.0*e)*phi*chi)
       /(nuEta - 0.5*zeta0(chi, e, cs));
    return etaK*(1.0 + 0.8*phi*chi*(1.0 + e)) + 0.6*gammaStar;
}

inline scalar kappaStar(const scalar phi, const scalar chi, const scalar e)
{
    const scalar pi = constant::mathematical::pi;
    const scalar cs = cStar(e);
    const scalar pStar = 1.0 + 2.0*(1.0 + e)*phi*chi;
    const scalar nuK = (chi/3.0)*(1.0 + e)
        *(1.0 + (33.0/16.0)*(1.0 - e) + (19.0 - 3.0*e)*cs/1024.0);
    const scalar kappaK = (2.0/3.0)
       *(
            1.0 + 0.5*(1.0 + pStar)*cs
          + 0.6*phi*chi*sqr(1.0 + e)
           *(2.0*e - 1.0 + (0.5*(1.0 + e) - 5.0/(3.0*(1.0 + e)))*cs)
        )
       /(nuK - 2.0*zeta0(chi, e, cs));
    return kappaK*(1.0 + 1.2*phi*chi*(1.0 + e))
      + (256.0/25.0)*(sqr(phi)/pi)*chi*(1.0 + e)*(1.0 + 7.0*cs/32.0);
}

} // End namespace GarzoDufty
} // End namespace Foam

#endif
