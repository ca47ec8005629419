/*---------------------------------------------------------------------------*\
Class
    Foam::stepSizeControl

Description
    The adaptive pseudo-time step of granularFoam (steady scenes with the
    full system: plane shear; time-accurate scenes and homogeneous shear keep
    the fixed step). Entries of system/fvSolution granularFoam, read once
    (pseudoTimeControl.H lists them):
        adaptiveTimeStep, maxThetaChange, growSteps, minDeltaTFraction,
        stallSteps, stallCuts
    A step that fails (alpha needed bounding, a non-finite field, Theta
    above ThetaMax or changed by more than maxThetaChange in one cell) is
    taken back (fields restored from oldTime, fluxes from the start of the
    step) and retried with deltaT/4; growSteps accepted steps later deltaT
    doubles again up to the ceiling. A residual near the tolerance that
    stalls (within 1000x the tolerance, less than 10 % below the block of
    stallSteps/2 steps before and rising in over 30 % of them) lowers the
    ceiling to deltaT/4; after stallCuts such cuts the run ends, written, as
    settled (pseudoTimeEnd.H).

SourceFiles
    stepSizeControl.C
\*---------------------------------------------------------------------------*/

#ifndef stepSizeControl_H
#define stepSizeControl_H

#include "fvCFD.H"
#include "pseudoTimeState.H"
#include "pseudoTimeEntries.H"
#include "pseudoTimeEnd.H"
#include <string>

namespace Foam
{

class stepSizeControl
{
    Time& runTime_;
    const pseudoTimeState& state_;

    // The entries, read once
    bool adaptive_;
    scalar deltaTMax_;
    scalar maxThetaChange_;
    label growSteps_;
    scalar minDeltaTFraction_;
    label stallSteps_;
    label stallCuts_;

    // State
    label nStallCuts_;
    scalar deltaTCeiling_;    // lowered for good when the iteration stalls
    scalar blockLogResidual_; // sum of log(residual) over the current block
    label blockSteps_;
    label blockRises_; // steps of the block whose residual rose
    scalar previousResidual_;
    scalar lastBlockMean_;
    label acceptedSinceCut_;
    label nRejected_;
    //- The fluxes at the start of the step (the fields are in oldTime())
    autoPtr<surfaceScalarField> phiStart_;
    autoPtr<surfaceScalarField> alphaPhiStart_;

    //- Take the failed step back and set the smaller deltaT
    void reject(const std::string& failure);

public:

    //- Read the entries (adaptive only with U solved and a steady test)
    stepSizeControl(
        Time& runTime,
        const pseudoTimeState& state,
        const pseudoTimeEntries& entries,
        bool solveU
    );

    bool adaptive() const { return adaptive_; }
    //- Pseudo-time steps taken back
    label rejectedSteps() const { return nRejected_; }

    //- The residual's scale: controlDict's deltaT over the step's
    scalar residualScale() const;

    //- At the start of a step: keep its fluxes for a retry
    void start();

    //- Whether the step just solved stands; false: it was taken back
    //  (fields and fluxes restored, deltaT cut) and is to be solved again
    bool accept(label alphaBounded, scalar ThetaMax);

    //- After an accepted, written step: the stall test (a stall after
    //  stallCuts cuts: end.settle) and the growth of a cut step; true where
    //  deltaT changed
    bool adapt(scalar residual, scalar steadyTolerance, pseudoTimeEnd& end);
};

} // End namespace Foam

#endif
