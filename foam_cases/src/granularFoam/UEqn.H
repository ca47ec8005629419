// Momentum without the particle-pressure gradient and the body force, which
// enter the alpha equation as face fluxes (alphaEqn.H)
volVectorField& U = UPtr();
surfaceScalarField& phi = phiPtr();
surfaceScalarField& alphaPhi = alphaPhiPtr();

const volScalarField alphaRho("alphaRho", rho*alpha);
const surfaceScalarField alphaRhoPhi("alphaRhoPhi", rho*alphaPhi);

// The normal viscous stresses (4/3 eta + lambda) are stiffer than the
// shear one: over-implicit with the coefficient etaN = 4/3 eta + lambda and
// the excess taken back explicitly (exact at convergence)
const volScalarField etaN("etaN", 4.0/3.0*eta + lambda);
fvVectorMatrix UEqn
(
    alphaRho()*fvm::ddt(U)
  + fvm::div(alphaRhoPhi, U)
  - fvm::Sp(fvc::div(alphaRhoPhi), U)
  - fvm::laplacian(etaN, U)
  + fvc::laplacian(etaN - eta, U)
  - fvc::div(eta*dev2(T(fvc::grad(U))))
  - fvc::grad(lambda*fvc::div(phi))
);
// (gravity enters as a face flux with the pressure, alphaEqn.H)
UEqn.relax();

const volScalarField rAU("rAU", 1.0/UEqn.A());
const surfaceScalarField rAUf("rAUf", fvc::interpolate(rAU));
const volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p));
surfaceScalarField phiHbyA("phiHbyA", fvc::flux(HbyA));
