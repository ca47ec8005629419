/*---------------------------------------------------------------------------*\
Class
    Foam::granular::closures

Description
    The closures of dry granular kinetic theory (KT, MKT, EKT) of
    docs/model.md sections 1-3 and 7: the material (d, rho, e)
    and three run-time-selected models,
        radialModel       g0Form   torquato | carnahanStarling
        muStarModel       muForm   gd99 | mfix
        dissipationModel  model    KT | MKT (KForm, kn | tc) | EKT (ektForm)
    A user library adds a model to any of their selection tables and is
    loaded by libs (...) in system/controlDict.

    One closures object per mesh, registered in the mesh's object registry:
    closures::New(mesh) reads constant/granularProperties the first time and
    returns the same object afterwards (the solver and the Johnson-Jackson
    wall conditions share it: one read, one set of warnings).

    The formulas mirror pydriver/theory/closures.py term by term (same
    operation order), tested against it to 1e-12 relative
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
                                    f3f2: docs/model.md section 7, max(1, (f3/f2)^(1/3) (Lstar/d)^(2/3)))
        // MKT only:
        KForm    exponential | luding | ludingPrinted;  (default exponential)
        kn       [1 0 -2 0 0 0 0] 1e5;  // spring stiffness: tc = t_DEM(kn, e)
        // or    tc [0 0 1 0 0 0 0] 1e-4;  // the cutoff time itself
\*---------------------------------------------------------------------------*/

#ifndef granularClosures_H
#define granularClosures_H

#include "regIOobject.H"
#include "dictionary.H"
#include "dimensionedScalar.H"
#include "volFields.H"
#include "radialModel.H"
#include "muStarModel.H"
#include "dissipationModel.H"

namespace Foam
{
namespace granular
{

//- Dimensionless Garzo-Dufty coefficients at one (phi, e)
struct coefficients
{
    scalar g0, dg0, cStar;
    scalar pStar, etaStar, gammaStar, kappaStar, muStar, zetaStar;
};

class closures
:
    public regIOobject
{
    //- The dictionary read (granularProperties); must outlive the closures
    const dictionary& dict_;
    scalar d_;
    scalar rho_;
    scalar e_;
    autoPtr<radialModel> radial_;
    autoPtr<muStarModel> muStar_;
    //- Constructed last: it may ask the closures for the material and g0
    autoPtr<dissipationModel> dissipation_;

public:

    TypeName("granularClosures");

    //- Read and validate from a dictionary (FatalIOError naming the entry);
    //  registered where io says so
    closures(const IOobject& io, const dictionary& dict);

    //- The closures of this mesh: read from constant/granularProperties
    //  and registered the first time, looked up afterwards
    static const closures& New(const objectRegistry& db);

    // Access
    const dictionary& dict() const { return dict_; }
    const radialModel& radial() const { return *radial_; }
    const muStarModel& muStar() const { return *muStar_; }
    const dissipationModel& dissipation() const { return *dissipation_; }
    //- The name of the dissipation model (KT, MKT, EKT or a user's)
    const word& modelName() const { return dissipation_->type(); }
    scalar d() const { return d_; }
    scalar rho() const { return rho_; }
    scalar e() const { return e_; }
    //- The MKT cutoff time (0 for models without one)
    scalar tc() const { return dissipation_->tc(); }
    scalar mass() const;

    // Section 1
    scalar g0(scalar phi) const { return radial_->g0(phi); }
    scalar dg0(scalar phi) const { return radial_->g0prime(phi); }

    // Section 2
    static scalar cStar(scalar e);
    coefficients dimensionless(scalar phi) const;
    coefficients dimensionless(scalar phi, scalar e) const;

    scalar eta0(scalar T) const;
    //- The six transport coefficients one at a time: each is transport()'s
    //  output (one formula, the one the solver uses through correct())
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

    //- The transport fields from alpha and Theta, in the cells and on the
    //  non-coupled patches; coupled patches evaluated
    void correct
    (
        const volScalarField& alpha,
        const volScalarField& Theta,
        volScalarField& p,
        volScalarField& dpdalpha,
        volScalarField& eta,
        volScalarField& lambda,
        volScalarField& kappa,
        volScalarField& kappaPhi
    ) const;

    // Section 3
    scalar collisionRate(scalar phi, scalar T) const;
    //- K(phi, T) of the dissipation model (1 for KT and EKT)
    scalar K(scalar phi, scalar T) const { return dissipation_->K(phi, T); }
    //- d ln K / dT at fixed phi
    scalar dlnKdT(scalar phi, scalar T) const
    {
        return dissipation_->dlnKdT(phi, T);
    }

    //- The dissipation of the selected model (W/m^3)
    scalar dissipation(scalar phi, scalar T, scalar divU = 0) const
    {
        return dissipation_->Gamma(phi, T, divU);
    }
    //- Its derivative with respect to T at fixed phi, divU
    scalar dDissipationdT(scalar phi, scalar T, scalar divU = 0) const
    {
        return dissipation_->dGammadT(phi, T, divU);
    }

    //- Nothing to write: the closures are read, never written
    bool writeData(Ostream&) const override { return true; }
};

} // End namespace granular
} // End namespace Foam

#endif
