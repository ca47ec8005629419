/*---------------------------------------------------------------------------*\
Application
    granularClosures

Description
    Prints every closure coefficient of the granularKineticTheory library at
    given points, for checking against pydriver/theory/closures.py.

    Reads the material and model options from <case>/constant/granularProperties
    (model, d, rho, e, g0Form, muForm, KForm, kn | tc; libs (...) of
    system/controlDict loads a user's models) and the points from the
    file given with -points: one point a line, "phi e T divU" (e overrides the
    dictionary's restitution; tc stays as the dictionary gives it).

    Output: one header line, then one line a point, columns separated by
    blanks, each value with 17 significant digits. pressure, dpdphi, eta,
    lambda, kappa and kappaPhi are closures::transport()'s, what the solver
    uses (closures::correct).
\*---------------------------------------------------------------------------*/

#include "argList.H"
#include "Time.H"
#include "IOdictionary.H"
#include "IFstream.H"
#include "primitiveEntry.H"
#include "granularClosures.H"
#include <cstdio>
#include <limits>
#include <fstream>
#include <sstream>

using namespace Foam;

int main(int argc, char *argv[])
{
    argList::noParallel();
    argList::addOption("points", "file", "file with lines 'phi e T divU'");
    #include "setRootCase.H"
    #include "createTime.H"

    IOdictionary props
    (
        IOobject
        (
            "granularProperties",
            runTime.constant(),
            runTime,
            IOobject::MUST_READ,
            IOobject::NO_WRITE
        )
    );
    const granular::closures& base = granular::closures::New(runTime);

    const fileName pointsFile(args.get<fileName>("points"));
    std::ifstream in(pointsFile.c_str());
    if (!in.good())
    {
        FatalErrorInFunction
            << "cannot read the points file " << pointsFile << exit(FatalError);
    }

    std::printf
    (
        "# model %s d %.17g rho %.17g tc %.17g\n"
        "phi e T divU g0 dg0 cStar pStar etaStar gammaStar kappaStar muStar"
        " zetaStar pressure dpdphi eta lambda kappa kappaPhi GammaKT"
        " collisionRate K dlnKdT ektLength GammaEKT Gamma dGammadT\n",
        base.modelName().c_str(), base.d(), base.rho(), base.tc()
    );

    std::string line;
    while (std::getline(in, line))
    {
        std::istringstream is(line);
        double phi, e, T, divU;
        if (!(is >> phi >> e >> T >> divU))
        {
            continue;
        }
        // the dictionary's models and material at this point's e; the
        // cutoff time stays the dictionary's (computed once from kn)
        dictionary pointDict(props);
        // (as tokens: a value set through a stream keeps 6 digits)
        pointDict.set(new primitiveEntry("e", token(scalar(e))));
        if (pointDict.found("kn"))
        {
            pointDict.remove("kn");
            pointDict.set(new primitiveEntry("tc", token(base.tc())));
        }
        const granular::closures c
        (
            IOobject
            (
                "pointClosures",
                runTime.constant(),
                runTime,
                IOobject::NO_READ,
                IOobject::NO_WRITE,
                false
            ),
            pointDict
        );
        const auto* cEkt =
            isA<granular::dissipationModels::EKT>(c.dissipation());
        const scalar nan = std::numeric_limits<scalar>::quiet_NaN();
        const granular::coefficients s = c.dimensionless(phi);
        // the transport coefficients as the solver gets them (closures::correct)
        scalar p, dpdphi, eta, lambda, kappa, kappaPhi;
        c.transport(phi, T, p, dpdphi, eta, lambda, kappa, kappaPhi);
        std::printf
        (
            "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g"
            " %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g"
            " %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
            phi, e, T, divU, s.g0, s.dg0, s.cStar, s.pStar, s.etaStar,
            s.gammaStar, s.kappaStar, s.muStar, s.zetaStar,
            p, dpdphi, eta, lambda, kappa, kappaPhi,
            c.dissipationKT(phi, T), c.collisionRate(phi, T), c.K(phi, T),
            c.dlnKdT(phi, T), cEkt ? cEkt->length(phi) : nan,
            cEkt ? cEkt->Gamma(phi, T, divU) : nan, c.dissipation(phi, T, divU),
            c.dDissipationdT(phi, T, divU)
        );
    }
    return 0;
}
