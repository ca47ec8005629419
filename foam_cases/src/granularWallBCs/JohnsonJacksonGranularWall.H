/*---------------------------------------------------------------------------*\
    Shared helpers of the Johnson-Jackson wall conditions (docs/model.md section 6.2);
    the closures are the mesh's registered granular::closures::New(db).

    chi_w = g0(alpha)                       form mfix  (MFIX, OpenFOAM; default)
    chi_w = 1/[1 - (alpha/alpha_c)^(1/3)]   form paper (paper eqs. 22-25)
    F = (pi sqrt(3)/(6 alpha_c)) Psi rho alpha chi_w sqrt(Theta)
        (wall traction on the medium = -F u_sl, u_sl = U - U_wall)
    D = (sqrt(3) pi/(4 alpha_c)) (1 - e_w^2) rho alpha chi_w Theta^1.5
    G = F |u_sl|^2
    heat flux into the medium at the wall = G - D;  alpha_c = 0.636
\*---------------------------------------------------------------------------*/

#ifndef JohnsonJacksonGranularWall_H
#define JohnsonJacksonGranularWall_H

#include "granularClosures.H"
#include "granularSelection.H"
#include "Enum.H"
#include "objectRegistry.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace granular
{

static const scalar alphaC = 0.636;

//- chi_w: g0 of the closures (mfix) or the paper's 1/[1 - (alpha/alpha_c)^(1/3)]
enum class wallChiForm { mfix, paper };
extern const Enum<wallChiForm> wallChiFormNames;

inline wallChiForm readWallForm(const dictionary& dict)
{
    return readEnum(wallChiFormNames, dict, "form", wallChiForm::mfix);
}

inline scalar checkUnitEntry(const dictionary& dict, const word& key, scalar value)
{
    if (!(value >= 0 && value <= 1))
    {
        FatalIOErrorInFunction(dict)
            << "entry '" << key << "' = " << value
            << " is out of range: allowed [0, 1]" << exit(FatalIOError);
    }
    return value;
}

inline scalar wallChi(const closures& c, wallChiForm form, scalar alpha)
{
    if (form == wallChiForm::mfix)
    {
        return c.g0(alpha);
    }
    return 1.0/(1.0 - std::cbrt(alpha/alphaC));
}

inline scalar wallFriction
(
    const closures& c, wallChiForm form, scalar psi, scalar alpha, scalar Theta
)
{
    using constant::mathematical::pi;
    return pi*std::sqrt(3.0)/(6.0*alphaC)*psi*c.rho()*alpha
       *wallChi(c, form, alpha)*std::sqrt(max(Theta, 0.0));
}

//- D/Theta^1.5
inline scalar wallDissipationCoeff
(
    const closures& c, wallChiForm form, scalar ew, scalar alpha
)
{
    using constant::mathematical::pi;
    return std::sqrt(3.0)*pi/(4.0*alphaC)*(1.0 - ew*ew)*c.rho()*alpha
       *wallChi(c, form, alpha);
}

} // End namespace granular
} // End namespace Foam

#endif
