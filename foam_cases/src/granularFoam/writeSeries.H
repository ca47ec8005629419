{
    const scalarField& V = mesh.V();
    const scalar solidVolume = gSum(alpha.primitiveField() * V);
    const scalar meanT = gSum(Theta.primitiveField() * V) / totalVolume;
    const scalar minT = gMin(Theta.primitiveField());
    const scalar maxT = gMax(Theta.primitiveField());
    if (Pstream::master())
    {
        seriesPtr() << runTime.value() << ' ' << meanT << ' ' << minT << ' '
                    << maxT << ' ' << solidVolume / totalVolume << ' '
                    << solidVolume << ' ' << control.residual() << nl;
    }
}
