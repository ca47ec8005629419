// Solid fraction at walls: where alpha is fixedGradient, its gradient is
// set from the wall-normal momentum balance at rest, dp/dn = rho alpha g.n,
// dalpha/dn = (rho alpha g.n - p_T dTheta/dn)/p_alpha, so that the wall
// values used by the closures and the Johnson-Jackson conditions are
// second-order.
// No solid flux crosses a wall whatever alpha's condition (alphaEqn.H).
// The faces where the clamp acts are counted (stepLimits.H).
label wallClamped = 0;
forAll(alpha.boundaryField(), patchi)
{
    if (!isA<fixedGradientFvPatchScalarField>(alpha.boundaryField()[patchi]))
    {
        continue;
    }
    fixedGradientFvPatchScalarField& ab
        = refCast<fixedGradientFvPatchScalarField>(alpha.boundaryFieldRef(
        )[patchi]);
    const scalarField ac(ab.patchInternalField());
    const scalarField dTdn(Theta.boundaryField()[patchi].snGrad());
    const scalarField& Tb = Theta.boundaryField()[patchi];
    const scalarField& pb = p.boundaryField()[patchi];
    const scalarField& db = dpdalpha.boundaryField()[patchi];
    const scalarField& delta = ab.patch().deltaCoeffs();
    // the weight per volume along the outward normal (zero without gravity)
    const scalarField rhoGn(rho.value() * (g.value() & ab.patch().nf()));
    scalarField& grad = ab.gradient();
    label nClamped = 0;
    forAll(grad, facei)
    {
        scalar gradN
            = -pb[facei] / max(Tb[facei], VSMALL) / db[facei] * dTdn[facei];
        if (hasGravity)
        {
            gradN += rhoGn[facei] * ab[facei] / db[facei];
        }
        // keep the wall value within (ac/2, (ac + phiMax)/2)
        const scalar hi = 0.5 * (granular::phiMax - ac[facei]) * delta[facei];
        const scalar lo = -0.5 * ac[facei] * delta[facei];
        grad[facei] = min(max(gradN, lo), hi);
        nClamped += (grad[facei] != gradN);
    }
    ab.evaluate();
    wallClamped += nClamped;
}
reduce(wallClamped, sumOp<label>());
limits.wallClamp = max(limits.wallClamp, wallClamped);
