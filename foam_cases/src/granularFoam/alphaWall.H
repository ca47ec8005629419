// Solid fraction at walls: where alpha is fixedGradient, its gradient is
// set from zero normal pressure gradient (the wall-normal momentum balance
// at rest), dalpha/dn = -(p_T/p_alpha) dTheta/dn, so that the wall values
// used by the closures and the Johnson-Jackson conditions are second-order.
// No solid flux crosses a wall whatever alpha's condition (alphaEqn.H).
forAll(alpha.boundaryField(), patchi)
{
    if (!isA<fixedGradientFvPatchScalarField>(alpha.boundaryField()[patchi]))
    {
        continue;
    }
    fixedGradientFvPatchScalarField& ab =
        refCast<fixedGradientFvPatchScalarField>
        (
            alpha.boundaryFieldRef()[patchi]
        );
    const scalarField ac(ab.patchInternalField());
    const scalarField dTdn(Theta.boundaryField()[patchi].snGrad());
    const scalarField& Tb = Theta.boundaryField()[patchi];
    const scalarField& pb = p.boundaryField()[patchi];
    const scalarField& db = dpdalpha.boundaryField()[patchi];
    const scalarField& delta = ab.patch().deltaCoeffs();
    scalarField& grad = ab.gradient();
    forAll(grad, facei)
    {
        scalar g = -pb[facei]/max(Tb[facei], VSMALL)/db[facei]*dTdn[facei];
        // keep the wall value within (ac/2, (ac + phiMax)/2)
        const scalar hi = 0.5*(granular::phiMax - ac[facei])*delta[facei];
        const scalar lo = -0.5*ac[facei]*delta[facei];
        grad[facei] = min(max(g, lo), hi);
    }
    ab.evaluate();
}
