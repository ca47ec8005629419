/*---------------------------------------------------------------------------*\
    granularKineticTheory: see granularClosures.H. Every expression mirrors
    pydriver/theory/closures.py in the same operation order.
\*---------------------------------------------------------------------------*/

#include "granularClosures.H"
#include "granularSelection.H"
#include "IOdictionary.H"
#include "Time.H"

namespace Foam
{
namespace granular
{
defineTypeNameAndDebug(closures, 0);
}
}

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::granular::closures::closures(const IOobject& io, const dictionary& dict)
    : regIOobject(io),
      dict_(dict),
      material_{dimensionedScalar("d", dimLength, dict).value(), 0, 0}
{
    // the entries in the order the users meet them: model first
    if (!dict.found("model"))
    {
        FatalIOErrorInFunction(dict)
            << "entry 'model' is missing (in " << dict.name() << ")"
            << exit(FatalIOError);
    }
    checkRange(dict, "d", material_.d, 0, GREAT, true, true);
    material_.rho = dimensionedScalar("rho", dimDensity, dict).value();
    checkRange(dict, "rho", material_.rho, 0, GREAT, true, true);
    material_.e = dimensionedScalar("e", dimless, dict).value();
    checkRange(dict, "e", material_.e, 0, 1, true, false);

    radial_ = radialModel::New(dict);
    muStar_ = muStarModel::New(dict);
    dissipation_ = dissipationModel::New(dict, material_);
}


const Foam::granular::closures&
Foam::granular::closures::New(const objectRegistry& db)
{
    if (db.foundObject<closures>(typeName))
    {
        return db.lookupObject<closures>(typeName);
    }

    const IOdictionary* dictPtr
        = db.findObject<IOdictionary>("granularProperties");
    if (!dictPtr)
    {
        IOobject dictIO(
            "granularProperties", db.time().constant(), db, IOobject::MUST_READ,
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

    return regIOobject::store(new closures(
        IOobject(
            typeName, db.time().constant(), db, IOobject::NO_READ,
            IOobject::NO_WRITE
        ),
        *dictPtr
    ));
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::granular::closureState
Foam::granular::closures::evaluate(const scalarField& phi, const scalarField& T)
    const
{
    return closureState(material_, phi, T, *radial_, *muStar_);
}


Foam::granular::transportFields
Foam::granular::closures::transport(const closureState& s) const
{
    const scalar rho = material_.rho;
    const scalar e = material_.e;
    const scalarField& phi = s.phi;
    const scalarField& T = s.T;
    const scalarField visc0(s.eta0());
    const scalarField kappa0(3.75 * visc0);
    return transportFields{
        rho * phi * T * s.gd.pStar,
        // d(phi p*)/dphi at fixed T: the only copy of dp/dphi
        rho * T
            * (1.0 + 2.0 * (1.0 + e) * (2.0 * phi * s.g0 + sqr(phi) * s.dg0)),
        visc0 * s.gd.etaStar, visc0 * s.gd.gammaStar, kappa0 * s.gd.kappaStar,
        T * kappa0 * s.gd.muStar / phi};
}


void
Foam::granular::closures::correct(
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
    // the cells (patchi = -1), then every non-coupled patch
    for (label patchi = -1; patchi < alpha.boundaryField().size(); ++patchi)
    {
        if (patchi >= 0 && alpha.boundaryField()[patchi].coupled())
        {
            continue;
        }
        const auto values
            = [patchi](const volScalarField& f) -> const scalarField&
        {
            return patchi < 0 ? f.primitiveField()
                              : static_cast<const scalarField&>(f.boundaryField(
                              )[patchi]);
        };
        const auto ref = [patchi](volScalarField& f) -> scalarField&
        {
            return patchi < 0
                       ? f.primitiveFieldRef()
                       : static_cast<scalarField&>(f.boundaryFieldRef()[patchi]
                       );
        };
        const transportFields t(
            transport(evaluate(values(alpha), max(values(Theta), VSMALL)))
        );
        ref(p) = t.p;
        ref(dpdalpha) = t.dpdphi;
        ref(eta) = t.eta;
        ref(lambda) = t.lambda;
        ref(kappa) = t.kappa;
        ref(kappaPhi) = t.kappaPhi;
    }
    p.correctBoundaryConditions();
    dpdalpha.correctBoundaryConditions();
    eta.correctBoundaryConditions();
    lambda.correctBoundaryConditions();
    kappa.correctBoundaryConditions();
    kappaPhi.correctBoundaryConditions();
}


Foam::granular::closureState
Foam::granular::closures::evaluate(const scalar phi, const scalar T) const
{
    return evaluate(scalarField(1, phi), scalarField(1, T));
}


Foam::scalar
Foam::granular::closures::shearViscosity(scalar phi, scalar T) const
{
    return transport(evaluate(phi, T)).eta[0];
}


Foam::scalar
Foam::granular::closures::dissipation(scalar phi, scalar T, scalar divU) const
{
    return dissipation_->Gamma(evaluate(phi, T), scalarField(1, divU))()[0];
}


Foam::scalar
Foam::granular::closures::dDissipationdT(scalar phi, scalar T, scalar divU)
    const
{
    return dissipation_->dGammadT(evaluate(phi, T), scalarField(1, divU))()[0];
}


Foam::scalar
Foam::granular::closures::dlnKdT(scalar phi, scalar T) const
{
    return dissipation_->dlnKdT(evaluate(phi, T))()[0];
}


// ************************************************************************* //
