/*---------------------------------------------------------------------------*\
    Shared helpers of the Johnson-Jackson wall conditions (docs/model.md section 6.2);
    the closures are the mesh's registered granular::closures::New(db).

    chi_w = g0(alpha)                       form mfix  (MFIX, OpenFOAM; default)
    chi_w = 1/[1 - (alpha/alpha_c)^(1/3)]   form paper (paper eqs. 22-25)
    F = (pi sqrt(3)/(6 alpha_c)) Psi rho alpha chi_w sqrt(Theta)
        (wall traction on the medium = -F u_sl, u_sl = U - U_wall)
    D = (sqrt(3) pi/(4 alpha_c)) (1 - e_w^2) rho alpha chi_w Theta^1.5
    G = F |u_sl|^2
    heat flux into the medium at the wall = G - D;  alpha_c = phiMax = 0.636
    (granularFormulas.H). Each helper returns the field of a patch's faces.
\*---------------------------------------------------------------------------*/

#ifndef JohnsonJacksonGranularWall_H
#define JohnsonJacksonGranularWall_H

#include "granularClosures.H"
#include "granularFormulas.H"
#include "granularSelection.H"
#include "Enum.H"
#include "objectRegistry.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace granular
{

//- chi_w: g0 of the closures (mfix) or the paper's 1/[1 - (alpha/alpha_c)^(1/3)]
enum class wallChiForm
{
    mfix,
    paper
};
extern const Enum<wallChiForm> wallChiFormNames;

inline wallChiForm
readWallForm(const dictionary& dict)
{
    return readEnum(wallChiFormNames, dict, "form", wallChiForm::mfix);
}

inline scalar
checkUnitEntry(const dictionary& dict, const word& key, scalar value)
{
    if (!(value >= 0 && value <= 1))
    {
        FatalIOErrorInFunction(dict)
            << "entry '" << key << "' = " << value
            << " is out of range: allowed [0, 1]" << exit(FatalIOError);
    }
    return value;
}

inline tmp<scalarField>
wallChi(const closures& c, wallChiForm form, const scalarField& alpha)
{
    if (form == wallChiForm::mfix)
    {
        return c.radial().g0(alpha);
    }
    return 1.0 / (1.0 - cbrt(alpha / phiMax));
}

inline tmp<scalarField>
wallFriction(
    const closures& c,
    wallChiForm form,
    scalar psi,
    const scalarField& alpha,
    const scalarField& Theta
)
{
    using constant::mathematical::pi;
    return pi * std::sqrt(3.0) / (6.0 * phiMax) * psi * c.rho() * alpha
           * wallChi(c, form, alpha) * sqrt(max(Theta, 0.0));
}

//- D/Theta^1.5
inline tmp<scalarField>
wallDissipationCoeff(
    const closures& c, wallChiForm form, scalar ew, const scalarField& alpha
)
{
    using constant::mathematical::pi;
    return std::sqrt(3.0) * pi / (4.0 * phiMax) * (1.0 - ew * ew) * c.rho()
           * alpha * wallChi(c, form, alpha);
}

} // End namespace granular
} // End namespace Foam

#endif
