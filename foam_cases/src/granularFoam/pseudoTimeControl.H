/*---------------------------------------------------------------------------*\
Class
    Foam::pseudoTimeControl

Description
    The solution control of granularFoam (as simpleControl/pimpleControl are
    for the stock solvers): the entries of system/fvSolution granularFoam,
    re-read every step, and the pseudo-time step control. One job per class,
    each in files of its own; this class sequences them:
        pseudoTimeState     the fields it takes back or extrapolates, and
                            the updates it calls after changing them
        pseudoTimeEntries   the entries re-read every step (validated)
        stepSizeControl     the adaptive step: a failed step taken back and
                            retried smaller, stall cuts, growth
        steadyTest          the residual of a step and the steady test
        aitkenAcceleration  the Aitken jumps along the slowest mode
        pseudoTimeEnd       how the run ends and what it says then (STEADY,
                            NOT STEADY, WALL BUDGET; the end reason)

        while (control.loop())              // the next step
        {
            do
            {
                ... the equations ...
            } while (!control.accept(alphaBounded));  // or taken back
            control.checkSteady();          // residuals, the steady test
            ... write ...
            control.converge();             // jump, grow
        }
        control.report();

    Entries (all optional):
        nOuterCorrectors   1;     outer (re-linearisation) passes per step
        momentumPredictor  true;  solve U with the momentum matrix before the
                                  alpha equation (as the stock solvers'
                                  momentumPredictor); false: U only from
                                  H(U)/A, one Jacobi sweep per step (~N^2
                                  steps to a steady shear profile on N
                                  cells). Default false with gravity (the
                                  bed at rest of tests/foam/
                                  test_silent_corners.py ends in NO
                                  CONVERGENCE with it: the weight drives the
                                  predicted U, unrelaxed)
        steadyTolerance    0;     stop when the relative change of every
                                  field per time step is below it
        residualControl           as the stock solvers' SIMPLE/PIMPLE
        {                         residualControl, beside or instead of
            Theta   1e-9;         steadyTolerance: a tolerance per field
            U       1e-9;         (Theta, U, alpha) on the same relative
            alpha   1e-9;         change per step; a field it does not name
        }                         keeps steadyTolerance (0: not tested)
        ThetaMax           1e6;   divergence guard (m^2/s^2)
        runawaySteps       20;    steps a thermal runaway must persist
        pseudoTransient    false; the particle pressure moves alpha with the
                                  inertial mobility deltaT/(rho alpha) instead
                                  of the viscous-limited rAU of the momentum
                                  matrix; the extra flux vanishes with grad p,
                                  so the steady state is unchanged while it is
                                  reached in far fewer steps (steady scenes;
                                  refused with gravity, alphaEqn.H)
        accelerate         false; Aitken extrapolation of the slowest mode
        accelerateWindow   20;
        accelerateTolerance 2e-3;
        debugAccelerate    false;

    Adaptive pseudo-time step (steady scenes with the full system: plane
    shear; time-accurate scenes and homogeneous shear keep the fixed step):
        adaptiveTimeStep  true;   a step that fails (alpha needed bounding, a
                                  non-finite field, Theta above ThetaMax or
                                  changed by more than maxThetaChange in one
                                  cell) is taken back and retried with deltaT/4
        maxThetaChange    100;
        growSteps         10;     accepted steps before deltaT doubles again
                                  (never above controlDict's deltaT)
        minDeltaTFraction 1e-6;   FatalError once deltaT would fall below this
                                  fraction of controlDict's deltaT
        stallSteps        400;    when the mean log residual of the last
                                  stallSteps/2 steps is within 1000x the
                                  tolerance, less than 10 % below that of the
                                  stallSteps/2 before, and it rose in over 30 %
                                  of them (a too-large step can leave the
                                  iteration circling at ~10x the tolerance;
                                  the slow decay of fine meshes, with its
                                  Aitken jumps, is not cut), deltaT is cut by 4
                                  for the rest of the run
        stallCuts         3;      a stall after this many stall cuts ends the
                                  run, written, as NOT STEADY: the iteration
                                  settled in a limit cycle of that amplitude

SourceFiles
    pseudoTimeControl.C

\*---------------------------------------------------------------------------*/

#ifndef pseudoTimeControl_H
#define pseudoTimeControl_H

#include "fvCFD.H"
#include "pseudoTimeState.H"
#include "pseudoTimeEntries.H"
#include "stepSizeControl.H"
#include "steadyTest.H"
#include "aitkenAcceleration.H"
#include "pseudoTimeEnd.H"
#include <functional>
#include <string>

namespace Foam
{

class pseudoTimeControl
{
public:

    //- The fields the control takes back or extrapolates
    typedef pseudoTimeFields state;

private:

    Time& runTime_;
    const bool solveU_;
    pseudoTimeState state_;
    pseudoTimeEntries entries_;
    steadyTest steady_;
    stepSizeControl step_;
    aitkenAcceleration aitken_;
    pseudoTimeEnd end_;

public:

    pseudoTimeControl(
        Time& runTime,
        const fvMesh& mesh,
        const state& fields,
        bool solveU,
        bool hasGravity,
        std::function<void()> updateTransport,
        std::function<void()> alphaWall
    );

    // Entries
    label nOuterCorrectors() const { return entries_.nOuterCorrectors(); }
    bool momentumPredictor() const { return entries_.momentumPredictor(); }
    scalar steadyTolerance() const { return entries_.steadyTolerance(); }
    scalar ThetaMax() const { return entries_.ThetaMax(); }
    label runawaySteps() const { return entries_.runawaySteps(); }
    bool pseudoTransient() const { return entries_.pseudoTransient(); }

    //- The residual of the last step (GREAT before the first)
    scalar residual() const { return steady_.residual(); }
    bool steady() const { return steady_.steady(); }
    //- Pseudo-time steps taken back
    label rejectedSteps() const { return step_.rejectedSteps(); }
    //- Why the loop ended: steady, settled (a limit cycle), wallBudget or
    //  endTime (runStatus.H)
    word endReason() const { return end_.endReason(steady_.steady()); }
    //- The log's STEADY / NOT STEADY / WALL BUDGET line, or ""
    const std::string& message() const { return end_.message(); }

    //- After the step: past wallBudget seconds of wall time (elapsed: this
    //  process's, the largest of all counts; 0: no budget) a run that would
    //  go on stops, its fields written, "WALL BUDGET: ..." said; the loop
    //  then ends
    void checkWallBudget(scalar wallBudget, scalar elapsed);

    //- Re-read the entries and start the next step; false once steady,
    //  settled in a limit cycle, or at the end time
    bool loop();

    //- Whether the step just solved stands; false: it was taken back
    //  (fields and fluxes restored, deltaT cut) and is to be solved again
    bool accept(label alphaBounded);

    //- After the step is accepted, before it is written: the residual of
    //  each solved field (relative change per step) and the steady test
    //  (steadyTolerance, residualControl), so that the series and the log
    //  carry the residual of the step they show
    void checkSteady();

    //- After the step is written: the steady state written, the Aitken
    //  jump, the stall test and the growth of a cut step
    void converge();

    //- The closing lines of the log (rejected steps, not steady)
    void report();
};

} // End namespace Foam

#endif
