Info << "Reading granularProperties\n" << endl;

// The closures of this mesh (registered: the wall conditions share them)
const granular::closures& closures = granular::closures::New(mesh);
const dictionary& granularProperties = closures.dict();

Info << "    model " << closures.modelName() << ", d = " << closures.d()
     << " m, rho = " << closures.rho() << " kg/m^3, e = " << closures.e();
closures.dissipation().writeInfo(Info);
Info << nl << endl;

// Which equations the case solves
const wordList equations(granularProperties.get<wordList>("equations"));
bool solveU = false;
bool solveAlpha = false;
bool solveTheta = false;
for (const word& eq : equations)
{
    if (eq == "U")
        solveU = true;
    else if (eq == "alpha")
        solveAlpha = true;
    else if (eq == "Theta")
        solveTheta = true;
    else
    {
        FatalIOErrorInFunction(granularProperties)
            << "entry 'equations' names '" << eq
            << "': allowed (Theta) or (alpha U Theta)" << exit(FatalIOError);
    }
}
if (!solveTheta || solveU != solveAlpha)
{
    FatalIOErrorInFunction(granularProperties)
        << "entry 'equations' = " << equations
        << ": allowed (Theta) or (alpha U Theta)" << exit(FatalIOError);
}

// Prescribed uniform shear rate of the homogeneous scenes
scalar shearRate = 0;
if (!solveU && granularProperties.found("shearRate"))
{
    shearRate
        = dimensionedScalar("shearRate", dimless / dimTime, granularProperties)
              .value();
    if (!(shearRate >= 0 && shearRate < GREAT))
    {
        FatalIOErrorInFunction(granularProperties)
            << "entry 'shearRate' = " << shearRate
            << " is out of range: allowed [0, inf)" << exit(FatalIOError);
    }
}
else if (solveU && granularProperties.found("shearRate"))
{
    FatalIOErrorInFunction(granularProperties)
        << "entry 'shearRate' is for the homogeneous scenes (equations"
        << " (Theta)); with U solved the shear comes from the walls"
        << exit(FatalIOError);
}

// Gravity only if the case sets it
const bool hasGravity = granularProperties.found("g");
const dimensionedVector
    g(hasGravity ? dimensionedVector("g", dimAcceleration, granularProperties)
                 : dimensionedVector("g", dimAcceleration, Zero));

const dimensionedScalar rho("rho", dimDensity, closures.rho());

Info << "Reading field alpha\n" << endl;
volScalarField alpha(
    IOobject(
        "alpha",
        runTime.timeName(),
        mesh,
        IOobject::MUST_READ,
        IOobject::AUTO_WRITE
    ),
    mesh
);

Info << "Reading field Theta\n" << endl;
volScalarField Theta(
    IOobject(
        "Theta",
        runTime.timeName(),
        mesh,
        IOobject::MUST_READ,
        IOobject::AUTO_WRITE
    ),
    mesh
);

// Check the initial fields
{
    const scalar aMin = gMin(alpha.primitiveField());
    const scalar aMax = gMax(alpha.primitiveField());
    if (!(aMin > 0 && aMax < granular::phiMax))
    {
        FatalErrorInFunction
            << "field alpha has values in [" << aMin << ", " << aMax
            << "]: the solid fraction must lie in (0, " << granular::phiMax
            << ") (g0 diverges at random close packing)" << exit(FatalError);
    }
    if (aMax > granular::phiNearPacking)
    {
        Info << "NOTE: alpha up to " << aMax
             << " is near random close packing (" << granular::phiMax
             << "): g0 is large" << endl;
    }
    const scalar tMin = gMin(Theta.primitiveField());
    if (!(tMin > 0))
    {
        FatalErrorInFunction << "field Theta has minimum " << tMin
                             << ": the granular temperature must be positive"
                             << exit(FatalError);
    }
}

// Transport coefficients (registered: the wall conditions look them up)
#define granularField(name, dims)                                              \
    volScalarField name(                                                       \
        IOobject(                                                              \
            #name, runTime.timeName(), mesh, IOobject::NO_READ,                \
            IOobject::NO_WRITE                                                 \
        ),                                                                     \
        mesh, dimensionedScalar(dims, Zero)                                    \
    )

granularField(eta, dimDynamicViscosity);
granularField(lambda, dimDynamicViscosity);
granularField(kappa, dimDynamicViscosity);
granularField(kappaPhi, dimMass* dimLength / pow3(dimTime));
granularField(dpdalpha, dimPressure);
#undef granularField

volScalarField
    p(IOobject(
          "p",
          runTime.timeName(),
          mesh,
          IOobject::NO_READ,
          solveU ? IOobject::AUTO_WRITE : IOobject::NO_WRITE
      ),
      mesh,
      dimensionedScalar(dimPressure, Zero));

// Velocity and fluxes: plane shear and general flows only
autoPtr<volVectorField> UPtr;
autoPtr<surfaceScalarField> phiPtr;
autoPtr<surfaceScalarField> alphaPhiPtr;
if (solveU)
{
    Info << "Reading field U\n" << endl;
    UPtr.reset(new volVectorField(
        IOobject(
            "U", runTime.timeName(), mesh, IOobject::MUST_READ,
            IOobject::AUTO_WRITE
        ),
        mesh
    ));
    phiPtr.reset(new surfaceScalarField(
        IOobject(
            "phi", runTime.timeName(), mesh, IOobject::READ_IF_PRESENT,
            IOobject::NO_WRITE
        ),
        fvc::flux(UPtr())
    ));
    alphaPhiPtr.reset(new surfaceScalarField(
        IOobject(
            "alphaPhi", runTime.timeName(), mesh, IOobject::NO_READ,
            IOobject::NO_WRITE
        ),
        fvc::interpolate(alpha) * phiPtr()
    ));
}

// The time series of the domain averages
autoPtr<OFstream> seriesPtr;
if (Pstream::master())
{
    const fileName dir(
        runTime.globalPath() / "postProcessing" / "granularFoam"
        / runTime.timeName()
    );
    mkDir(dir);
    seriesPtr.reset(new OFstream(dir / "series.dat"));
    seriesPtr().precision(17);
    seriesPtr() << "# time  mean(Theta)  min(Theta)  max(Theta)  mean(alpha)"
                << "  solidVolume  residual" << nl;
}

const scalar totalVolume = gSum(mesh.V());
