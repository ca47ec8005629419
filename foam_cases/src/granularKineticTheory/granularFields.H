/*---------------------------------------------------------------------------*\
    granularFields.H: the two loops the closures need, written once (header
    only; granularKineticTheory and twoPhaseMKT use it):
        pointwise(x, f)         a scalar formula with a branch (g0) applied
                                element by element to a field
        volField(name, dims, alpha, f)
                                a volScalarField from a field function f
                                (const scalarField& -> tmp<scalarField>),
                                evaluated on the cells and on every patch
\*---------------------------------------------------------------------------*/

#ifndef granularFields_H
#define granularFields_H

#include "volFields.H"

namespace Foam
{
namespace granular
{

//- f(x[i]) for every element of x
template<class Function>
tmp<scalarField>
pointwise(const UList<scalar>& x, Function f)
{
    tmp<scalarField> tres(new scalarField(x.size()));
    scalarField& res = tres.ref();
    forAll(x, i)
    {
        res[i] = f(x[i]);
    }
    return tres;
}


//- f of the cell values and of every patch's values of alpha
template<class Function>
tmp<volScalarField>
volField(
    const word& name,
    const dimensionSet& dims,
    const volScalarField& alpha,
    Function f
)
{
    tmp<volScalarField> tres(
        volScalarField::New(name, alpha.mesh(), dimensionedScalar(dims, Zero))
    );
    volScalarField& res = tres.ref();
    res.primitiveFieldRef() = f(alpha.primitiveField());
    volScalarField::Boundary& bres = res.boundaryFieldRef();
    forAll(bres, patchi)
    {
        bres[patchi] = f(alpha.boundaryField()[patchi]);
    }
    return tres;
}

} // End namespace granular
} // End namespace Foam

#endif
