/*---------------------------------------------------------------------------*\
Class
    Foam::aitkenAcceleration

Description
    The Aitken jump of granularFoam's steady scenes (entries accelerate,
    accelerateWindow, accelerateTolerance, debugAccelerate): the segregated
    pseudo-time iteration of plane shear ends in one smooth, slowly decaying
    mode (solids drifting to the core while Theta follows), whose increments
    shrink by a nearly constant ratio r per step. When r has been constant
    to accelerateTolerance over accelerateWindow steps, the state jumps to
    the limit of that geometric sequence, X + r/(1-r) dX, with dX the last
    increment; the jump is limited so that Theta and alpha stay within half
    their distance to the bounds. dX of alpha sums to zero (conservative
    update), so the jump conserves the solid volume. The steady state is the
    one of the plain iteration: the jump only shortens the way there.

SourceFiles
    aitkenAcceleration.C
\*---------------------------------------------------------------------------*/

#ifndef aitkenAcceleration_H
#define aitkenAcceleration_H

#include "fvCFD.H"
#include "DynamicList.H"
#include "pseudoTimeState.H"
#include "pseudoTimeEntries.H"

namespace Foam
{

class aitkenAcceleration
{
    const pseudoTimeState& state_;
    DynamicList<scalar> ratios_; // ratios of successive increments
    scalar lastNorm_;

public:

    explicit aitkenAcceleration(const pseudoTimeState& state);

    //- Forget the increments: the step size changed or a step was taken
    //  back, so the sequence starts again
    void reset();

    //- After an accepted step: record its increment, and jump where the
    //  ratio has been constant over the window
    void extrapolate(const pseudoTimeEntries& entries);
};

} // End namespace Foam

#endif
