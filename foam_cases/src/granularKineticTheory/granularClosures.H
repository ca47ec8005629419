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

    evaluate(phi, T) computes g0, dg0/dphi and the Garzo-Dufty set once
    (a closureState, of the cells, a patch's faces or any points);
    transport(state) and the dissipation model's fields read it. The
    formulas live in granularFormulas.H (shared with twoPhaseMKT), mirror
    pydriver/theory/closures.py term by term (same operation order) and are
    tested against it to 1e-12 relative (tests/foam/test_closures.py
    through the granularClosures utility).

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
#include "granularFormulas.H"
#include "closureState.H"
#include "radialModel.H"
#include "muStarModel.H"
#include "dissipationModel.H"

namespace Foam
{
namespace granular
{

//- The transport coefficients at a closureState's points
struct transportFields
{
    //- Particle pressure rho phi T p* (Pa) and dp/dphi at fixed T
    scalarField p, dpdphi;
    //- Shear and bulk viscosity (Pa s)
    scalarField eta, lambda;
    //- Conductivity kappa and kappa_phi = T kappa0 mu*/phi:
    //  q = -kappa grad T - kappa_phi grad phi
    scalarField kappa, kappaPhi;
};


class closures : public regIOobject
{
    //- The dictionary read (granularProperties); must outlive the closures
    const dictionary& dict_;
    material material_;
    autoPtr<radialModel> radial_;
    autoPtr<muStarModel> muStar_;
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
    const material& mat() const { return material_; }
    const radialModel& radial() const { return *radial_; }
    const muStarModel& muStar() const { return *muStar_; }
    const dissipationModel& dissipation() const { return *dissipation_; }
    //- The name of the dissipation model (KT, MKT, EKT or a user's)
    const word& modelName() const { return dissipation_->type(); }
    scalar d() const { return material_.d; }
    scalar rho() const { return material_.rho; }
    scalar e() const { return material_.e; }
    //- The MKT cutoff time (0 for models without one)
    scalar tc() const { return dissipation_->tc(); }
    scalar mass() const { return material_.mass(); }

    // Evaluation (fields)

    //- g0, dg0/dphi and the Garzo-Dufty set at phi and T (T > 0), once
    closureState evaluate(const scalarField& phi, const scalarField& T) const;

    //- The transport coefficients of an evaluation
    transportFields transport(const closureState& s) const;

    //- The transport fields from alpha and Theta (floored at VSMALL), in
    //  the cells and on the non-coupled patches; coupled patches evaluated
    void correct(
        const volScalarField& alpha,
        const volScalarField& Theta,
        volScalarField& p,
        volScalarField& dpdalpha,
        volScalarField& eta,
        volScalarField& lambda,
        volScalarField& kappa,
        volScalarField& kappaPhi
    ) const;

    // One point (the runaway scan): each evaluates the closures once

    //- evaluate() at one (phi, T)
    closureState evaluate(const scalar phi, const scalar T) const;

    scalar shearViscosity(scalar phi, scalar T) const;
    //- The dissipation of the selected model (W/m^3)
    scalar dissipation(scalar phi, scalar T, scalar divU = 0) const;
    //- Its derivative with respect to T at fixed phi, divU
    scalar dDissipationdT(scalar phi, scalar T, scalar divU = 0) const;
    //- d ln K / dT at fixed phi
    scalar dlnKdT(scalar phi, scalar T) const;

    //- Nothing to write: the closures are read, never written
    bool writeData(Ostream&) const override { return true; }
};

} // End namespace granular
} // End namespace Foam

#endif
