// A volScalarField f(alpha) evaluated cell by cell and face by face (for closures with branches).
#ifndef twoPhaseMKT_cellwise_H
#define twoPhaseMKT_cellwise_H

#include "volFields.H"

namespace Foam
{

template<class Function>
tmp<volScalarField> cellwise
(
    const word& name,
    const dimensionSet& dims,
    const volScalarField& alpha,
    Function f
)
{
    tmp<volScalarField> tres(volScalarField::New(name, alpha.mesh(), dims));
    volScalarField& res = tres.ref();
    forAll(alpha, celli)
    {
        res[celli] = f(alpha[celli]);
    }
    volScalarField::Boundary& bres = res.boundaryFieldRef();
    forAll(bres, patchi)
    {
        const fvPatchScalarField& pa = alpha.boundaryField()[patchi];
        forAll(pa, facei)
        {
            bres[patchi][facei] = f(pa[facei]);
        }
    }
    return tres;
}

} // End namespace Foam

#endif
