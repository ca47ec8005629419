/*---------------------------------------------------------------------------*\
Class
    Foam::steadyTest

Description
    The residual of an accepted pseudo-time step and granularFoam's steady
    test: the largest relative change per step of Theta (and of U and alpha
    where they are solved), scaled to controlDict's deltaT where the step
    adapts (a cut step must not pass for convergence: the change per step is
    linear in deltaT near the steady state, so a state still drifting is
    never called steady); steady once every tested field is below its
    tolerance (steadyTolerance or its residualControl entry). The log's
    "residuals: ..." and "residual = ..." lines are written here.

SourceFiles
    steadyTest.C
\*---------------------------------------------------------------------------*/

#ifndef steadyTest_H
#define steadyTest_H

#include "fvCFD.H"
#include "pseudoTimeState.H"
#include "pseudoTimeEntries.H"

namespace Foam
{

class steadyTest
{
    const fvMesh& mesh_;
    const pseudoTimeState& state_;
    const bool solveU_;
    const scalar totalVolume_;
    const scalar solidVolume0_;
    bool steady_;
    scalar lastResidual_;

public:

    steadyTest(const fvMesh& mesh, const pseudoTimeState& state, bool solveU);

    //- The residual of the last step (GREAT before the first)
    scalar residual() const { return lastResidual_; }
    bool steady() const { return steady_; }

    //- The residual of the step just accepted and the steady test (scale:
    //  controlDict's deltaT over the step's); true: steady now
    bool check(const pseudoTimeEntries& entries, scalar scale);
};

} // End namespace Foam

#endif
