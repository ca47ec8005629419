// The transport coefficients from the closures at the current alpha, Theta,
// in the cells and on the non-coupled patches; coupled patches evaluated.
{
    forAll(alpha, celli)
    {
        closures.transport
        (
            alpha[celli], max(Theta[celli], VSMALL),
            p[celli], dpdalpha[celli], eta[celli], lambda[celli],
            kappa[celli], kappaPhi[celli]
        );
    }
    forAll(alpha.boundaryField(), patchi)
    {
        const fvPatchScalarField& ab = alpha.boundaryField()[patchi];
        if (ab.coupled())
        {
            continue;
        }
        const fvPatchScalarField& Tb = Theta.boundaryField()[patchi];
        scalarField& pb = p.boundaryFieldRef()[patchi];
        scalarField& db = dpdalpha.boundaryFieldRef()[patchi];
        scalarField& eb = eta.boundaryFieldRef()[patchi];
        scalarField& lb = lambda.boundaryFieldRef()[patchi];
        scalarField& kb = kappa.boundaryFieldRef()[patchi];
        scalarField& kpb = kappaPhi.boundaryFieldRef()[patchi];
        forAll(ab, facei)
        {
            closures.transport
            (
                ab[facei], max(Tb[facei], VSMALL),
                pb[facei], db[facei], eb[facei], lb[facei],
                kb[facei], kpb[facei]
            );
        }
    }
    p.correctBoundaryConditions();
    dpdalpha.correctBoundaryConditions();
    eta.correctBoundaryConditions();
    lambda.correctBoundaryConditions();
    kappa.correctBoundaryConditions();
    kappaPhi.correctBoundaryConditions();
}
