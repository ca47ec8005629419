/*---------------------------------------------------------------------------*\
Class
    Foam::RASModels::MKTkineticTheoryModel

Description
    Stock twoPhaseEulerFoam's kineticTheory particle-phase RAS model (OpenFOAM
    v1912, applications/solvers/multiphase/twoPhaseEulerFoam/
    phaseCompressibleTurbulenceModels/kineticTheoryModels/kineticTheoryModel),
    copied, with the Modified Kinetic Theory (Phys. Fluids 29, 043302, 2017):
    the collisional dissipation gammaCoeff is multiplied by

        K = exp(-24 (t_c/d) alpha g0 sqrt(Theta/pi))

    (the same g0, from radialModel, as the dissipation), the fraction of
    collisions that are not part of an enduring contact.

    What differs from the stock class (and nothing else):
      - typeName MKTkineticTheory, coefficients in MKTkineticTheoryCoeffs;
      - the entries tc (contact time, s, >= 0) or kn (spring stiffness of
        the DEM's linear spring-dashpot, N/m, > 0: t_c = t_DEM with
        m_eff = m/2, e from the same dictionary); exactly one of the two;
      - gammaCoeff *= K in correct(); tc = 0 gives the stock model exactly;
      - equilibrium on is refused when t_c can be > 0 (K depends on Theta);
      - writeDiagnostics (default off) writes K, gammaCoeff (the K-scaled
        dissipation coefficient, kg/(m^3 s)) and kappa at write times, with the alpha
        of this correct() and the Theta it started from.

    Same formulas as pydriver/theory/closures.py contact_correction (K) and
    lsd_contact_time (t_DEM); tests/foam/test_twophase_mkt.py checks both.

SourceFiles
    MKTkineticTheoryModel.C

\*---------------------------------------------------------------------------*/

#ifndef MKTkineticTheoryModel_H
#define MKTkineticTheoryModel_H

#include "RASModel.H"
#include "eddyViscosity.H"
#include "phaseCompressibleTurbulenceModel.H"
#include "EddyDiffusivity.H"
#include "phaseModel.H"
#include "dragModel.H"
#include "viscosityModel.H"
#include "conductivityModel.H"
#include "radialModel.H"
#include "granularPressureModel.H"
#include "frictionalStressModel.H"

namespace Foam
{
namespace RASModels
{

class MKTkineticTheoryModel
    : public eddyViscosity<
          RASModel<EddyDiffusivity<phaseCompressibleTurbulenceModel>>>
{
    // Private data (as the stock kineticTheoryModel, then the MKT entries)

    const phaseModel& phase_;

    autoPtr<kineticTheoryModels::viscosityModel> viscosityModel_;
    autoPtr<kineticTheoryModels::conductivityModel> conductivityModel_;
    autoPtr<kineticTheoryModels::radialModel> radialModel_;
    autoPtr<kineticTheoryModels::granularPressureModel> granularPressureModel_;
    autoPtr<kineticTheoryModels::frictionalStressModel> frictionalStressModel_;

    Switch equilibrium_;
    dimensionedScalar e_;
    dimensionedScalar alphaMax_;
    dimensionedScalar alphaMinFriction_;
    dimensionedScalar residualAlpha_;
    dimensionedScalar maxNut_;

    volScalarField Theta_;
    volScalarField lambda_;
    volScalarField gs0_;
    volScalarField kappa_;
    volScalarField nuFric_;

    // MKT

    //- Contact time t_c (s) when given directly (tc entry)
    dimensionedScalar tc_;

    //- Spring stiffness (N/m) when t_c = t_DEM (kn entry); 0: unused
    dimensionedScalar kn_;

    //- Write K and gammaCoeff at write times
    Switch writeDiagnostics_;

    //- Contact-duration correction of this time step
    volScalarField K_;

    //- Dissipation coefficient including K (Theta sink = gammaCoeff*Theta)
    volScalarField gammaCoeff_;


    // Private Member Functions

    void correctNut() {}

    //- Read and check tc/kn and writeDiagnostics (FatalIOError on bad input)
    void readMKT();

    //- t_c in every cell: tc_, or t_DEM from kn_, e_, rho and d
    tmp<volScalarField>
    contactTime(const volScalarField& rho, const volScalarField& da) const;

    MKTkineticTheoryModel(const MKTkineticTheoryModel&) = delete;
    void operator=(const MKTkineticTheoryModel&) = delete;


public:

    TypeName("MKTkineticTheory");

    MKTkineticTheoryModel(
        const volScalarField& alpha,
        const volScalarField& rho,
        const volVectorField& U,
        const surfaceScalarField& alphaRhoPhi,
        const surfaceScalarField& phi,
        const phaseModel& transport,
        const word& propertiesName = turbulenceModel::propertiesName,
        const word& type = typeName
    );

    virtual ~MKTkineticTheoryModel();


    // Member Functions (as the stock kineticTheoryModel)

    virtual bool read();

    virtual tmp<volScalarField> nuEff() const { return this->nut(); }

    virtual tmp<scalarField> nuEff(const label patchi) const
    {
        return this->nut(patchi);
    }

    virtual tmp<volScalarField> k() const;
    virtual tmp<volScalarField> epsilon() const;
    virtual tmp<volSymmTensorField> R() const;
    virtual tmp<volScalarField> pPrime() const;
    virtual tmp<surfaceScalarField> pPrimef() const;
    virtual tmp<volSymmTensorField> devRhoReff() const;
    virtual tmp<fvVectorMatrix> divDevRhoReff(volVectorField& U) const;
    virtual void correct();
};


} // End namespace RASModels
} // End namespace Foam

#endif

// ************************************************************************* //
