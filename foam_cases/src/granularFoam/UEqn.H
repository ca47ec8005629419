// Momentum without the particle-pressure gradient and the body force, which
// enter the alpha equation as face fluxes (alphaEqn.H)
volVectorField& U = UPtr();
surfaceScalarField& phi = phiPtr();
surfaceScalarField& alphaPhi = alphaPhiPtr();

const volScalarField alphaRho("alphaRho", rho* alpha);
const surfaceScalarField alphaRhoPhi("alphaRhoPhi", rho* alphaPhi);

// The normal viscous stresses (4/3 eta + lambda) are stiffer than the
// shear one: over-implicit with the coefficient etaN = 4/3 eta + lambda and
// the excess taken back explicitly (exact at convergence)
const volScalarField etaN("etaN", 4.0 / 3.0 * eta + lambda);
fvVectorMatrix UEqn(
    alphaRho() * fvm::ddt(U) + fvm::div(alphaRhoPhi, U)
    - fvm::Sp(fvc::div(alphaRhoPhi), U) - fvm::laplacian(etaN, U)
    + fvc::laplacian(etaN - eta, U) - fvc::div(eta * dev2(T(fvc::grad(U))))
    - fvc::grad(lambda * fvc::div(phi))
);
// (gravity enters as a face flux with the pressure, alphaEqn.H)
UEqn.relax();

// The momentum predictor (control.momentumPredictor(), default on without
// gravity): U
// solved with the momentum matrix, the pressure and body force as the face
// fluxes of alphaEqn.H (no flux through walls). Without it U came only from
// H(U)/A, one Jacobi sweep of the viscous operator per step: the shear
// profile then took ~N^2 steps to cross N cells (80 cells: 7790 steps to
// steady plane shear, 133 with the predictor). The steady state is the
// same: U is still set by the flux correction below.
if (control.momentumPredictor())
{
    surfaceScalarField phiF("phiF", -fvc::snGrad(p) * mesh.magSf());
    if (hasGravity)
    {
        phiF += fvc::interpolate(alphaRho) * (g & mesh.Sf());
    }
    forAll(phiF.boundaryField(), patchi)
    {
        if (!phiF.boundaryField()[patchi].coupled())
        {
            phiF.boundaryFieldRef()[patchi] = 0;
        }
    }
    solve(UEqn == fvc::reconstruct(phiF));
}

const volScalarField rAU("rAU", 1.0 / UEqn.A());
const surfaceScalarField rAUf("rAUf", fvc::interpolate(rAU));
const volVectorField HbyA(constrainHbyA(rAU* UEqn.H(), U, p));
surfaceScalarField phiHbyA("phiHbyA", fvc::flux(HbyA));
