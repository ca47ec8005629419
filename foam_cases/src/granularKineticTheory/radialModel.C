#include "radialModel.H"
#include "granularSelection.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace granular
{
    defineTypeNameAndDebug(radialModel, 0);
    defineRunTimeSelectionTable(radialModel, dictionary);

namespace radialModels
{
    defineTypeNameAndDebug(torquato, 0);
    addToRunTimeSelectionTable(radialModel, torquato, dictionary);
    defineTypeNameAndDebug(carnahanStarling, 0);
    addToRunTimeSelectionTable(radialModel, carnahanStarling, dictionary);
}
}
}


namespace
{
    // Every expression as pydriver/theory/closures.py computes it
    inline Foam::scalar csG0(Foam::scalar p)
    {
        return (2.0 - p)/(2.0*std::pow(1.0 - p, 3));
    }

    inline Foam::scalar csG0prime(Foam::scalar p)
    {
        return (5.0 - 2.0*p)/(2.0*std::pow(1.0 - p, 4));
    }

    // (2-0.49)/(2(1-0.49)^3), as Python computes it
    const Foam::scalar g0AtSwitch = csG0(Foam::granular::phiSwitch);
}


Foam::autoPtr<Foam::granular::radialModel>
Foam::granular::radialModel::New(const dictionary& dict)
{
    word name;
    auto cstr = selectFrom
    (
        *dictionaryConstructorTablePtr_, dict, "g0Form", "torquato", name
    );
    return autoPtr<radialModel>(cstr(dict));
}


Foam::tmp<Foam::volScalarField>
Foam::granular::radialModel::g0(const volScalarField& alpha) const
{
    tmp<volScalarField> tg
    (
        new volScalarField
        (
            IOobject("g0", alpha.time().timeName(), alpha.mesh()),
            alpha.mesh(),
            dimensionedScalar(dimless, Zero),
            "calculated"
        )
    );
    volScalarField& g = tg.ref();
    forAll(g, celli)
    {
        g[celli] = g0(alpha[celli]);
    }
    forAll(g.boundaryField(), patchi)
    {
        scalarField& gb = g.boundaryFieldRef()[patchi];
        const scalarField& ab = alpha.boundaryField()[patchi];
        forAll(gb, facei)
        {
            gb[facei] = g0(ab[facei]);
        }
    }
    return tg;
}


Foam::tmp<Foam::volScalarField>
Foam::granular::radialModel::g0prime(const volScalarField& alpha) const
{
    tmp<volScalarField> tg
    (
        new volScalarField
        (
            IOobject("g0prime", alpha.time().timeName(), alpha.mesh()),
            alpha.mesh(),
            dimensionedScalar(dimless, Zero),
            "calculated"
        )
    );
    volScalarField& g = tg.ref();
    forAll(g, celli)
    {
        g[celli] = g0prime(alpha[celli]);
    }
    forAll(g.boundaryField(), patchi)
    {
        scalarField& gb = g.boundaryFieldRef()[patchi];
        const scalarField& ab = alpha.boundaryField()[patchi];
        forAll(gb, facei)
        {
            gb[facei] = g0prime(ab[facei]);
        }
    }
    return tg;
}


void Foam::granular::radialModel::badPhi(scalar phi)
{
    FatalErrorInFunction
        << "g0: phi = " << phi << " is out of range: allowed (0, " << phiMax
        << ") (the radial distribution diverges at random close packing)"
        << exit(FatalError);
    ::abort();  // not reached: exit() above ends the run
}


Foam::scalar Foam::granular::radialModels::torquato::g0(scalar p) const
{
    checkPhi(p);
    if (p < phiSwitch)
    {
        return csG0(p);
    }
    return g0AtSwitch*(phiMax - phiSwitch)/(phiMax - p);
}


Foam::scalar Foam::granular::radialModels::torquato::g0prime(scalar p) const
{
    checkPhi(p);
    if (p < phiSwitch)
    {
        return csG0prime(p);
    }
    return g0AtSwitch*(phiMax - phiSwitch)/std::pow(phiMax - p, 2);
}


Foam::scalar Foam::granular::radialModels::carnahanStarling::g0(scalar p) const
{
    checkPhi(p);
    return csG0(p);
}


Foam::scalar
Foam::granular::radialModels::carnahanStarling::g0prime(scalar p) const
{
    checkPhi(p);
    return csG0prime(p);
}
