#include "pseudoTimeState.H"
#include "granularClosures.H"

// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void
Foam::pseudoTimeState::correctAlpha() const
{
    volScalarField& alpha = fields_.alpha;
    alpha.correctBoundaryConditions();
    bool outside = false;
    forAll(alpha.boundaryField(), patchi)
    {
        const fvPatchScalarField& ab = alpha.boundaryField()[patchi];
        if (!ab.coupled() && ab.size())
        {
            outside = outside || min(ab) <= 0 || max(ab) >= granular::phiMax;
        }
    }
    reduce(outside, orOp<bool>());
    if (outside)
    {
        alphaWall_();
    }
}
