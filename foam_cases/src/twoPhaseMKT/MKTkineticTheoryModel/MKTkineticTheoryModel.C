/*---------------------------------------------------------------------------*\
    Copy of OpenFOAM v1912's kineticTheoryModel.C (twoPhaseEulerFoam,
    Copyright (C) 2011-2016 OpenFOAM Foundation, GPL v3), renamed
    MKTkineticTheoryModel. Differences (marked "MKT" below): the tc/kn and
    writeDiagnostics entries (readMKT, contactTime), and K multiplying
    gammaCoeff in correct(). Everything else is the stock code unchanged.
\*---------------------------------------------------------------------------*/

#include "MKTkineticTheoryModel.H"
#include "granularFormulas.H"
#include "mathematicalConstants.H"
#include "twoPhaseSystem.H"
#include "fvOptions.H"

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::RASModels::MKTkineticTheoryModel::MKTkineticTheoryModel(
    const volScalarField& alpha,
    const volScalarField& rho,
    const volVectorField& U,
    const surfaceScalarField& alphaRhoPhi,
    const surfaceScalarField& phi,
    const transportModel& phase,
    const word& propertiesName,
    const word& type
)
    : eddyViscosity<
        RASModel<EddyDiffusivity<phaseCompressibleTurbulenceModel>>>(
        type, alpha, rho, U, alphaRhoPhi, phi, phase, propertiesName
    ),

      phase_(phase),

      viscosityModel_(kineticTheoryModels::viscosityModel::New(coeffDict_)),
      conductivityModel_(kineticTheoryModels::conductivityModel::New(coeffDict_)
      ),
      radialModel_(kineticTheoryModels::radialModel::New(coeffDict_)),
      granularPressureModel_(
          kineticTheoryModels::granularPressureModel::New(coeffDict_)
      ),
      frictionalStressModel_(
          kineticTheoryModels::frictionalStressModel::New(coeffDict_)
      ),

      equilibrium_(coeffDict_.lookup("equilibrium")),
      e_("e", dimless, coeffDict_),
      alphaMax_("alphaMax", dimless, coeffDict_),
      alphaMinFriction_("alphaMinFriction", dimless, coeffDict_),
      residualAlpha_("residualAlpha", dimless, coeffDict_),
      maxNut_("maxNut", dimViscosity, 1000, coeffDict_),

      Theta_(
          IOobject(
              IOobject::groupName("Theta", phase.name()),
              U.time().timeName(),
              U.mesh(),
              IOobject::MUST_READ,
              IOobject::AUTO_WRITE
          ),
          U.mesh()
      ),

      lambda_(
          IOobject(
              IOobject::groupName("lambda", phase.name()),
              U.time().timeName(),
              U.mesh(),
              IOobject::NO_READ,
              IOobject::NO_WRITE
          ),
          U.mesh(),
          dimensionedScalar(dimViscosity, Zero)
      ),

      gs0_(
          IOobject(
              IOobject::groupName("gs0", phase.name()),
              U.time().timeName(),
              U.mesh(),
              IOobject::NO_READ,
              IOobject::NO_WRITE
          ),
          U.mesh(),
          dimensionedScalar(dimless, Zero)
      ),

      kappa_(
          IOobject(
              IOobject::groupName("kappa", phase.name()),
              U.time().timeName(),
              U.mesh(),
              IOobject::NO_READ,
              IOobject::NO_WRITE
          ),
          U.mesh(),
          dimensionedScalar(dimensionSet(1, -1, -1, 0, 0), Zero)
      ),

      nuFric_(
          IOobject(
              IOobject::groupName("nuFric", phase.name()),
              U.time().timeName(),
              U.mesh(),
              IOobject::NO_READ,
              IOobject::AUTO_WRITE
          ),
          U.mesh(),
          dimensionedScalar(dimViscosity, Zero)
      ),

      // MKT: the members the stock class does not have
      tc_("tc", dimTime, Zero),
      kn_("kn", dimMass / sqr(dimTime), Zero),
      writeDiagnostics_(false),

      K_(IOobject(
             IOobject::groupName("K", phase.name()),
             U.time().timeName(),
             U.mesh(),
             IOobject::NO_READ,
             IOobject::NO_WRITE
         ),
         U.mesh(),
         dimensionedScalar("one", dimless, 1.0)),

      gammaCoeff_(
          IOobject(
              IOobject::groupName("gammaCoeff", phase.name()),
              U.time().timeName(),
              U.mesh(),
              IOobject::NO_READ,
              IOobject::NO_WRITE
          ),
          U.mesh(),
          dimensionedScalar(dimDensity / dimTime, Zero)
      )
{
    readMKT();

    if (type == typeName)
    {
        printCoeffs(type);
    }
}


// * * * * * * * * * * * * * * MKT: private functions * * * * * * * * * * * //

void
Foam::RASModels::MKTkineticTheoryModel::readMKT()
{
    const dictionary& dict = coeffDict_;
    const bool hasTc = dict.found("tc");
    const bool hasKn = dict.found("kn");

    if (hasTc == hasKn)
    {
        FatalIOErrorInFunction(dict)
            << "give exactly one of tc (contact time, s, >= 0) or kn "
            << "(spring stiffness, N/m, > 0: t_c = t_DEM) in " << dict.name()
            << exit(FatalIOError);
    }

    if (hasTc)
    {
        tc_.value() = dict.get<scalar>("tc");
        kn_.value() = 0;
        if (tc_.value() < 0)
        {
            FatalIOErrorInFunction(dict)
                << "entry tc = " << tc_.value() << " in " << dict.name()
                << ": the contact time must be >= 0 (s)" << exit(FatalIOError);
        }
    }
    else
    {
        kn_.value() = dict.get<scalar>("kn");
        tc_.value() = 0;
        if (kn_.value() <= 0)
        {
            FatalIOErrorInFunction(dict)
                << "entry kn = " << kn_.value() << " in " << dict.name()
                << ": the spring stiffness must be > 0 (N/m)"
                << exit(FatalIOError);
        }
    }

    // K depends on Theta: the stock algebraic equilibrium branch has no K
    if (equilibrium_ && (kn_.value() > 0 || tc_.value() > 0))
    {
        FatalIOErrorInFunction(dict)
            << "entry equilibrium on in " << dict.name()
            << " with t_c > 0: MKTkineticTheory solves the Theta equation "
            << "only (set equilibrium off, or tc 0)" << exit(FatalIOError);
    }

    writeDiagnostics_ = dict.getOrDefault<Switch>("writeDiagnostics", false);
    const IOobject::writeOption w
        = writeDiagnostics_ ? IOobject::AUTO_WRITE : IOobject::NO_WRITE;
    K_.writeOpt() = w;
    gammaCoeff_.writeOpt() = w;
    kappa_.writeOpt() = w;
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::MKTkineticTheoryModel::contactTime(
    const volScalarField& rho, const volScalarField& da
) const
{
    if (kn_.value() <= 0)
    {
        return volScalarField::New("tc", rho.mesh(), tc_);
    }

    // t_DEM = sqrt((pi^2 + ln^2 e) m_eff/k_n), m_eff = m/2, m = rho pi d^3/6:
    // the closures' formula (granularFormulas.H), as
    // pydriver/theory/closures.py lsd_contact_time
    const scalar pi = constant::mathematical::pi;
    return granular::formulas::contactTime<tmp<volScalarField>>(
        e_.value(), 0.5 * (rho * pi * pow3(da) / 6.0), kn_
    );
}


// * * * * * * * * * * * * * * * * Destructor  * * * * * * * * * * * * * * * //

Foam::RASModels::MKTkineticTheoryModel::~MKTkineticTheoryModel() {}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

bool
Foam::RASModels::MKTkineticTheoryModel::read()
{
    if (eddyViscosity<RASModel<
            EddyDiffusivity<phaseCompressibleTurbulenceModel>>>::read())
    {
        coeffDict().readEntry("equilibrium", equilibrium_);
        e_.readIfPresent(coeffDict());
        alphaMax_.readIfPresent(coeffDict());
        alphaMinFriction_.readIfPresent(coeffDict());

        viscosityModel_->read();
        conductivityModel_->read();
        radialModel_->read();
        granularPressureModel_->read();
        frictionalStressModel_->read();

        readMKT();

        return true;
    }

    return false;
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::MKTkineticTheoryModel::k() const
{
    NotImplemented;
    return nut_;
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::MKTkineticTheoryModel::epsilon() const
{
    NotImplemented;
    return nut_;
}


Foam::tmp<Foam::volSymmTensorField>
Foam::RASModels::MKTkineticTheoryModel::R() const
{
    return tmp<volSymmTensorField>(new volSymmTensorField(
        IOobject(
            IOobject::groupName("R", U_.group()), runTime_.timeName(), mesh_,
            IOobject::NO_READ, IOobject::NO_WRITE
        ),
        -(nut_)*dev(twoSymm(fvc::grad(U_)))
            - (lambda_ * fvc::div(phi_)) * symmTensor::I
    ));
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::MKTkineticTheoryModel::pPrime() const
{
    const volScalarField& rho = phase_.rho();

    tmp<volScalarField> tpPrime(
        Theta_
            * granularPressureModel_->granularPressureCoeffPrime(
                alpha_, radialModel_->g0(alpha_, alphaMinFriction_, alphaMax_),
                radialModel_->g0prime(alpha_, alphaMinFriction_, alphaMax_),
                rho, e_
            )
        + frictionalStressModel_->frictionalPressurePrime(
            phase_, alphaMinFriction_, alphaMax_
        )
    );

    volScalarField::Boundary& bpPrime = tpPrime.ref().boundaryFieldRef();

    forAll(bpPrime, patchi)
    {
        if (!bpPrime[patchi].coupled())
        {
            bpPrime[patchi] == 0;
        }
    }

    return tpPrime;
}


Foam::tmp<Foam::surfaceScalarField>
Foam::RASModels::MKTkineticTheoryModel::pPrimef() const
{
    return fvc::interpolate(pPrime());
}


Foam::tmp<Foam::volSymmTensorField>
Foam::RASModels::MKTkineticTheoryModel::devRhoReff() const
{
    return tmp<volSymmTensorField>(new volSymmTensorField(
        IOobject(
            IOobject::groupName("devRhoReff", U_.group()), runTime_.timeName(),
            mesh_, IOobject::NO_READ, IOobject::NO_WRITE
        ),
        -(rho_ * nut_) * dev(twoSymm(fvc::grad(U_)))
            - ((rho_ * lambda_) * fvc::div(phi_)) * symmTensor::I
    ));
}


Foam::tmp<Foam::fvVectorMatrix>
Foam::RASModels::MKTkineticTheoryModel::divDevRhoReff(volVectorField& U) const
{
    return (
        -fvm::laplacian(rho_ * nut_, U)
        - fvc::div(
            (rho_ * nut_) * dev2(T(fvc::grad(U)))
            + ((rho_ * lambda_) * fvc::div(phi_))
                  * dimensioned<symmTensor>("I", dimless, symmTensor::I)
        )
    );
}


void
Foam::RASModels::MKTkineticTheoryModel::correct()
{
    // Local references
    const twoPhaseSystem& fluid = refCast<const twoPhaseSystem>(phase_.fluid());
    volScalarField alpha(max(alpha_, scalar(0)));
    const volScalarField& rho = phase_.rho();
    const surfaceScalarField& alphaRhoPhi = alphaRhoPhi_;
    const volVectorField& U = U_;
    const volVectorField& Uc_ = fluid.otherPhase(phase_).U();

    const scalar sqrtPi = sqrt(constant::mathematical::pi);
    dimensionedScalar ThetaSmall("ThetaSmall", Theta_.dimensions(), 1.0e-6);
    dimensionedScalar ThetaSmallSqrt(sqrt(ThetaSmall));

    tmp<volScalarField> tda(phase_.d());
    const volScalarField& da = tda();

    tmp<volTensorField> tgradU(fvc::grad(U_));
    const volTensorField& gradU(tgradU());
    volSymmTensorField D(symm(gradU));

    // Calculating the radial distribution function
    gs0_ = radialModel_->g0(alpha, alphaMinFriction_, alphaMax_);

    if (!equilibrium_)
    {
        // Particle viscosity (Table 3.2, p.47)
        nut_ = viscosityModel_->nu(alpha, Theta_, gs0_, rho, da, e_);

        volScalarField ThetaSqrt("sqrtTheta", sqrt(Theta_));

        // Bulk viscosity  p. 45 (Lun et al. 1984).
        lambda_ = (4.0 / 3.0) * sqr(alpha) * da * gs0_ * (1.0 + e_) * ThetaSqrt
                  / sqrtPi;

        // Stress tensor, Definitions, Table 3.1, p. 43
        volSymmTensorField tau(
            rho * (2.0 * nut_ * D + (lambda_ - (2.0 / 3.0) * nut_) * tr(D) * I)
        );

        // MKT: K = exp(-2 t_c 12/d alpha g0 sqrt(Theta/pi)), with the g0 of
        // the dissipation: the closures' formulas (granularFormulas.H), as
        // pydriver/theory/closures.py contact_correction (K = 1 exactly
        // when t_c = 0)
        K_ = granular::formulas::exponentialK<volScalarField>(
            contactTime(rho, da)
            * granular::formulas::collisionRate<volScalarField>(
                da, alpha, gs0_, Theta_
            )
        );

        // Dissipation (Eq. 3.24, p.50), times K (MKT)
        volScalarField gammaCoeff(
            "gammaCoeff",
            (12.0 * (1.0 - sqr(e_)) * max(sqr(alpha), residualAlpha_) * rho
             * gs0_ * (1.0 / da) * ThetaSqrt / sqrtPi)
                * K_
        );
        gammaCoeff_ = gammaCoeff;

        // Drag
        volScalarField beta(
            fluid.lookupSubModel<dragModel>(phase_, fluid.otherPhase(phase_))
                .K()
        );

        // Eq. 3.25, p. 50 Js = J1 - J2
        volScalarField J1("J1", 3.0 * beta);
        volScalarField J2(
            "J2", 0.25 * sqr(beta) * da * magSqr(U - Uc_)
                      / (max(alpha, residualAlpha_) * rho * sqrtPi
                         * (ThetaSqrt + ThetaSmallSqrt))
        );

        // particle pressure - coefficient in front of Theta (Eq. 3.22, p. 45)
        volScalarField PsCoeff(
            granularPressureModel_->granularPressureCoeff(alpha, gs0_, rho, e_)
        );

        // 'thermal' conductivity (Table 3.3, p. 49)
        kappa_ = conductivityModel_->kappa(alpha, Theta_, gs0_, rho, da, e_);

        fv::options& fvOptions(fv::options::New(mesh_));

        // Construct the granular temperature equation (Eq. 3.20, p. 44)
        // NB. note that there are two typos in Eq. 3.20:
        //     Ps should be without grad
        //     the laplacian has the wrong sign
        fvScalarMatrix ThetaEqn(
            1.5
                    * (fvm::ddt(alpha, rho, Theta_)
                       + fvm::div(alphaRhoPhi, Theta_)
                       - fvc::Sp(
                           fvc::ddt(alpha, rho) + fvc::div(alphaRhoPhi), Theta_
                       ))
                - fvm::laplacian(kappa_, Theta_, "laplacian(kappa,Theta)")
            == -fvm::SuSp((PsCoeff * I) && gradU, Theta_) + (tau && gradU)
                   + fvm::Sp(-gammaCoeff, Theta_) + fvm::Sp(-J1, Theta_)
                   + fvm::Sp(J2 / (Theta_ + ThetaSmall), Theta_)
                   + fvOptions(alpha, rho, Theta_)
        );

        ThetaEqn.relax();
        fvOptions.constrain(ThetaEqn);
        ThetaEqn.solve();
        fvOptions.correct(Theta_);
    }
    else
    {
        // Equilibrium => dissipation == production
        // Eq. 4.14, p.82
        volScalarField K1("K1", 2.0 * (1.0 + e_) * rho * gs0_);
        volScalarField K3(
            "K3",
            0.5 * da * rho
                * ((sqrtPi / (3.0 * (3.0 - e_)))
                       * (1.0
                          + 0.4 * (1.0 + e_) * (3.0 * e_ - 1.0) * alpha * gs0_)
                   + 1.6 * alpha * gs0_ * (1.0 + e_) / sqrtPi)
        );

        volScalarField K2(
            "K2", 4.0 * da * rho * (1.0 + e_) * alpha * gs0_ / (3.0 * sqrtPi)
                      - 2.0 * K3 / 3.0
        );

        volScalarField K4(
            "K4", 12.0 * (1.0 - sqr(e_)) * rho * gs0_ / (da * sqrtPi)
        );

        volScalarField trD(
            "trD", alpha / (alpha + residualAlpha_) * fvc::div(phi_)
        );
        volScalarField tr2D("tr2D", sqr(trD));
        volScalarField trD2("trD2", tr(D & D));

        volScalarField t1("t1", K1 * alpha + rho);
        volScalarField l1("l1", -t1 * trD);
        volScalarField l2("l2", sqr(t1) * tr2D);
        volScalarField l3(
            "l3", 4.0 * K4 * alpha * (2.0 * K3 * trD2 + K2 * tr2D)
        );

        Theta_ = sqr(
            (l1 + sqrt(l2 + l3)) / (2.0 * max(alpha, residualAlpha_) * K4)
        );

        kappa_ = conductivityModel_->kappa(alpha, Theta_, gs0_, rho, da, e_);
    }

    Theta_.max(0);
    Theta_.min(100);

    {
        // particle viscosity (Table 3.2, p.47)
        nut_ = viscosityModel_->nu(alpha, Theta_, gs0_, rho, da, e_);

        volScalarField ThetaSqrt("sqrtTheta", sqrt(Theta_));

        // Bulk viscosity  p. 45 (Lun et al. 1984).
        lambda_ = (4.0 / 3.0) * sqr(alpha) * da * gs0_ * (1.0 + e_) * ThetaSqrt
                  / sqrtPi;

        // Frictional pressure
        volScalarField pf(frictionalStressModel_->frictionalPressure(
            phase_, alphaMinFriction_, alphaMax_
        ));

        nuFric_ = frictionalStressModel_->nu(
            phase_, alphaMinFriction_, alphaMax_, pf / rho, D
        );

        // Limit viscosity and add frictional viscosity
        nut_.min(maxNut_);
        nuFric_ = min(nuFric_, maxNut_ - nut_);
        nut_ += nuFric_;
    }

    if (debug)
    {
        Info << typeName << ':' << nl
             << "    max(Theta) = " << max(Theta_).value() << nl
             << "    max(nut) = " << max(nut_).value() << endl;
    }
}


// ************************************************************************* //
