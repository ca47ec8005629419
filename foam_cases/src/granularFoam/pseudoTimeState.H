/*---------------------------------------------------------------------------*\
Class
    Foam::pseudoTimeState

Description
    What granularFoam's pseudo-time control acts on: the fields it takes
    back or extrapolates (alpha, Theta, U and the fluxes phi, alphaPhi) and
    the two updates it calls after changing them (the transport coefficients
    from alpha and Theta; the wall gradient of alpha from the wall-normal
    momentum balance, alphaWall.H).

SourceFiles
    pseudoTimeState.C
\*---------------------------------------------------------------------------*/

#ifndef pseudoTimeState_H
#define pseudoTimeState_H

#include "fvCFD.H"
#include <functional>

namespace Foam
{

//- The fields the control takes back or extrapolates
struct pseudoTimeFields
{
    volScalarField& alpha;
    volScalarField& Theta;
    autoPtr<volVectorField>& U;
    autoPtr<surfaceScalarField>& phi;
    autoPtr<surfaceScalarField>& alphaPhi;
};


//- The stock solvers' first line of a step: "Time = t"
inline void
printTime(const Time& runTime)
{
    Info << "Time = " << runTime.timeName() << nl << endl;
}


class pseudoTimeState
{
    pseudoTimeFields fields_;
    //- The transport coefficients from alpha and Theta
    std::function<void()> updateTransport_;
    //- The wall gradient of alpha from the wall-normal momentum balance
    std::function<void()> alphaWall_;

public:

    pseudoTimeState(
        const pseudoTimeFields& fields,
        std::function<void()> updateTransport,
        std::function<void()> alphaWall
    )
        : fields_(fields),
          updateTransport_(updateTransport),
          alphaWall_(alphaWall)
    {
    }

    volScalarField& alpha() const { return fields_.alpha; }
    volScalarField& Theta() const { return fields_.Theta; }
    volVectorField& U() const { return fields_.U(); }
    surfaceScalarField& phi() const { return fields_.phi(); }
    surfaceScalarField& alphaPhi() const { return fields_.alphaPhi(); }

    void updateTransport() const { updateTransport_(); }
    void alphaWall() const { alphaWall_(); }

    //- alpha's boundary values after alpha changed under its wall gradient
    //  (restored or extrapolated): where a wall value left (0, phi_max) the
    //  gradient is set again from the new cell values (alphaWall), so that
    //  the closures never see alpha beyond random close packing
    void correctAlpha() const;
};

} // End namespace Foam

#endif
