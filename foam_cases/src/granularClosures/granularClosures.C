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
    blanks, each value with 17 significant digits. Each point is one
    closures::evaluate (g0 and the Garzo-Dufty set computed once); pressure,
    dpdphi, eta, lambda, kappa and kappaPhi are closures::transport()'s, what
    the solver uses (closures::correct), and the dissipation columns the
    selected dissipationModel's fields.
\*---------------------------------------------------------------------------*/

#include "argList.H"
#include "Time.H"
#include "IOdictionary.H"
#include "IFstream.H"
#include "primitiveEntry.H"
#include "granularClosures.H"
#include "EKTDissipation.H"
#include <cstdio>
#include <limits>
#include <fstream>
#include <sstream>

using namespace Foam;

int
main(int argc, char* argv[])
{
    argList::noParallel();
    argList::addOption("points", "file", "file with lines 'phi e T divU'");
#include "setRootCase.H"
#include "createTime.H"

    IOdictionary props(IOobject(
        "granularProperties", runTime.constant(), runTime, IOobject::MUST_READ,
        IOobject::NO_WRITE
    ));
    const granular::closures& base = granular::closures::New(runTime);

    const fileName pointsFile(args.get<fileName>("points"));
    std::ifstream in(pointsFile.c_str());
    if (!in.good())
    {
        FatalErrorInFunction << "cannot read the points file " << pointsFile
                             << exit(FatalError);
    }

    std::printf(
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
        const granular::closures c(
            IOobject(
                "pointClosures", runTime.constant(), runTime, IOobject::NO_READ,
                IOobject::NO_WRITE, false
            ),
            pointDict
        );
        const auto* cEkt
            = isA<granular::dissipationModels::EKT>(c.dissipation());
        const scalar nan = std::numeric_limits<scalar>::quiet_NaN();
        // the closures evaluated once at this point, as the solver gets
        // them (closures::correct evaluates the cells the same way)
        const granular::closureState s(c.evaluate(phi, T));
        const scalarField du(1, divU);
        const granular::transportFields t(c.transport(s));
        const granular::dissipationModel& diss = c.dissipation();
        std::printf(
            "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g"
            " %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g"
            " %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
            phi, e, T, divU, s.g0[0], s.dg0[0], s.gd.cStar, s.gd.pStar[0],
            s.gd.etaStar[0], s.gd.gammaStar[0], s.gd.kappaStar[0],
            s.gd.muStar[0], s.gd.zetaStar[0], t.p[0], t.dpdphi[0], t.eta[0],
            t.lambda[0], t.kappa[0], t.kappaPhi[0], s.GammaKT()()[0],
            s.collisionRate()()[0], diss.K(s)()[0], diss.dlnKdT(s)()[0],
            cEkt ? cEkt->length(s)()[0] : nan,
            cEkt ? cEkt->Gamma(s, du)()[0] : nan, diss.Gamma(s, du)()[0],
            diss.dGammadT(s, du)()[0]
        );
    }
    return 0;
}
