/*---------------------------------------------------------------------------*\
    granularKineticTheory: the closures of dry granular kinetic theory
    (KT, MKT, EKT) of ../shared/reference/model.md sections 1-3 and 7, as a
    library a user can load elsewhere.

    The formulas mirror pydriver/closures.py term by term (same operation
    order), and are tested against it to 1e-12 relative
    (tests/foam/test_closures.py through the granularClosures utility).

    Units: SI; T is the granular temperature per unit mass (m^2/s^2);
    eta, kappa in Pa s (kg/m/s); Gamma in W/m^3.

    Dictionary (constant/granularProperties):
        model    KT | MKT | EKT;
        d        [0 1 0 0 0 0 0] 0.008;     // particle diameter
        rho      [1 -3 0 0 0 0 0] 2700;     // material density
        e        0.9;                       // restitution, (0, 1]
        g0Form   torquato | carnahanStarling;     (default torquato)
        muForm   gd99 | mfix;                     (default gd99)
        // EKT only:
        ektForm  sedfoam | f3f2;   (default sedfoam: L/d = max(1, (1/2)[30(1-e)phi^2 g0/(1+pi/12)]^(1/3)),
                                    f3f2: model.md sec. 7, max(1, (f3/f2)^(1/3) (Lstar/d)^(2/3)))
        // MKT only:
        KForm    exponential | luding | ludingPrinted;  (default exponential)
        kn       [1 0 -2 0 0 0 0] 1e5;  // spring stiffness: tc = t_DEM(kn, e)
        // or    tc [0 0 1 0 0 0 0] 1e-4;  // the cutoff time itself
\*---------------------------------------------------------------------------*/

#ifndef granularClosures_H
#define granularClosures_H

#include "dictionary.H"
#include "dimensionedScalar.H"
#include "volFields.H"

namespace Foam
{
namespace granular
{

//- Random close packing: g0 (Torquato) diverges here
static const scalar phiMax = 0.636;
//- Above this g0 is finite but steep: said in the log
static const scalar phiNearPacking = 0.62;
//- Torquato's switch from Carnahan-Starling to the pole form
static const scalar phiSwitch = 0.49;

//- Dimensionless Garzo-Dufty coefficients at one (phi, e)
struct coefficients
{
    scalar g0, dg0, cStar;
    scalar pStar, etaStar, gammaStar, kappaStar, muStar, zetaStar;
};

class closures
{
public:

    enum modelType { KT, MKT, EKT };
    enum g0Type { torquato, carnahanStarling };
    enum muType { gd99, mfix };
    enum KType { exponential, luding, ludingPrinted };
    enum ektType { sedfoam, f3f2 };

private:

    modelType model_;
    g0Type g0Form_;
    muType muForm_;
    KType KForm_;
    ektType ektForm_;
    scalar d_;
    scalar rho_;
    scalar e_;
    scalar tc_;

    static void checkRange
    (
        const dictionary& dict, const word& key, scalar value,
        scalar low, scalar high, bool lowOpen, bool highOpen
    );

public:

    //- Read and validate from a dictionary (FatalIOError naming the entry)
    explicit closures(const dictionary& dict);

    //- Construct from values (tc = 0: classical KT dissipation)
    closures
    (
        modelType model, scalar d, scalar rho, scalar e, scalar tc = 0,
        g0Type g0Form = torquato, muType muForm = gd99,
        KType KForm = exponential, ektType ektForm = sedfoam
    );

    // Access
    modelType model() const { return model_; }
    word modelName() const;
    g0Type g0Form() const { return g0Form_; }
    muType muForm() const { return muForm_; }
    KType KForm() const { return KForm_; }
    ektType ektForm() const { return ektForm_; }
    scalar d() const { return d_; }
    scalar rho() const { return rho_; }
    scalar e() const { return e_; }
    scalar tc() const { return tc_; }
    scalar mass() const;

    //- Binary contact time of the linear spring-dashpot, equal spheres
    //  (m_eff = m/2): t_DEM = sqrt((pi^2 + ln^2 e) m_eff/kn)
    static scalar contactTime(scalar kn, scalar e, scalar mEff);

    // Section 1
    scalar g0(scalar phi) const;
    scalar dg0(scalar phi) const;
    static scalar g0(scalar phi, g0Type form);
    static scalar dg0(scalar phi, g0Type form);

    // Section 2
    static scalar cStar(scalar e);
    coefficients dimensionless(scalar phi) const;
    coefficients dimensionless(scalar phi, scalar e) const;

    scalar eta0(scalar T) const;
    scalar pressure(scalar phi, scalar T) const;
    //- dp/dphi at fixed T
    scalar dPressuredPhi(scalar phi, scalar T) const;
    scalar shearViscosity(scalar phi, scalar T) const;
    scalar bulkViscosity(scalar phi, scalar T) const;
    scalar conductivity(scalar phi, scalar T) const;
    //- kappa_phi = T kappa0 mu*/phi: q = -kappa grad T - kappa_phi grad phi
    scalar phiConductivity(scalar phi, scalar T) const;
    //- Gamma with K = 1 (W/m^3)
    scalar dissipationKT(scalar phi, scalar T) const;

    //- All transport coefficients at once (one dimensionless evaluation)
    void transport
    (
        scalar phi, scalar T,
        scalar& p, scalar& dpdphi, scalar& eta, scalar& lambda,
        scalar& kappa, scalar& kappaPhi
    ) const;

    // Section 3
    scalar collisionRate(scalar phi, scalar T) const;
    static scalar KofTau(scalar tauC, KType form);
    //- d ln K / d ln tau_c
    static scalar dlnKdlnTau(scalar tauC, KType form);
    //- K(phi, T) with the cutoff tc (1 for KT and EKT)
    scalar K(scalar phi, scalar T) const;
    //- d ln K / dT at fixed phi
    scalar dlnKdT(scalar phi, scalar T) const;

    // Section 7
    //- L/d of EKT
    scalar ektLength(scalar phi) const;
    scalar ektDissipation(scalar phi, scalar T, scalar divU) const;

    //- The dissipation of the selected model (W/m^3)
    scalar dissipation(scalar phi, scalar T, scalar divU = 0) const;
    //- Its derivative with respect to T at fixed phi, divU
    scalar dDissipationdT(scalar phi, scalar T, scalar divU = 0) const;
};

} // End namespace granular
} // End namespace Foam

#endif
