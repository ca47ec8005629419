/*---------------------------------------------------------------------------*\
Class
    Foam::pseudoTimeControl

Description
    The solution control of granularFoam (as simpleControl/pimpleControl are
    for the stock solvers): the entries of system/fvSolution granularFoam,
    re-read every step, and the pseudo-time step control.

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
#include <functional>

namespace Foam
{

class pseudoTimeControl
{
public:

    //- The fields the control takes back or extrapolates
    struct state
    {
        volScalarField& alpha;
        volScalarField& Theta;
        autoPtr<volVectorField>& U;
        autoPtr<surfaceScalarField>& phi;
        autoPtr<surfaceScalarField>& alphaPhi;
    };

private:

    Time& runTime_;
    const fvMesh& mesh_;
    state fields_;
    const bool solveU_;
    //- The transport coefficients from alpha and Theta
    std::function<void()> updateTransport_;
    //- The wall gradient of alpha from the wall-normal momentum balance
    std::function<void()> alphaWall_;

    // Entries, re-read every step
    label nOuterCorrectors_;
    //- The largest tolerance of a tested field (0: no steady test)
    scalar steadyTolerance_;
    //- The tolerance of Theta, U and alpha (steadyTolerance, or the
    //  field's residualControl entry; 0: the field is not tested)
    scalar tolTheta_;
    scalar tolU_;
    scalar tolAlpha_;
    scalar ThetaMax_;
    label runawaySteps_;
    bool pseudoTransient_;
    bool accelerate_;
    label accelerateWindow_;
    scalar accelerateTolerance_;
    bool debugAccelerate_;

    // The adaptive step, read once
    bool adaptiveTimeStep_;
    scalar deltaTMax_;
    scalar maxThetaChange_;
    label growSteps_;
    scalar minDeltaTFraction_;
    label stallSteps_;
    label stallCuts_;

    // State
    const scalar totalVolume_;
    const scalar solidVolume0_;
    bool steady_;
    bool settled_;           // ended in a limit cycle near the tolerance
    bool stopped_;           // stopped at the wall-time budget
    //- The log's STEADY / NOT STEADY / WALL BUDGET line of the run, or ""
    std::string message_;
    scalar lastResidual_;
    label nStallCuts_;
    scalar deltaTCeiling_;   // lowered for good when the iteration stalls
    scalar blockLogResidual_;  // sum of log(residual) over the current block
    label blockSteps_;
    label blockRises_;       // steps of the block whose residual rose
    scalar previousResidual_;
    scalar lastBlockMean_;
    label acceptedSinceCut_;
    label nRejected_;
    DynamicList<scalar> ratios_;  // Aitken: ratios of successive increments
    scalar lastNorm_;
    //- The fluxes at the start of the step (the fields are in oldTime())
    autoPtr<surfaceScalarField> phiStart_;
    autoPtr<surfaceScalarField> alphaPhiStart_;

    void read();
    //- Take the failed step back and set the smaller deltaT
    void reject(const std::string& failure);
    //- The stock solvers' first line of a step: "Time = t"
    void printTime() const;
    //- Say a closing line in the log and keep it as the run's message
    void say(const OStringStream& line);
    //- The Aitken jump along the slowest mode
    void extrapolate();
    //- Stall cuts and the growth of a cut step
    void adaptStep();
    void resetRatios();
    //- alpha's boundary values after alpha changed under its wall gradient
    //  (restored or extrapolated): where a wall value left (0, phi_max) the
    //  gradient is set again from the new cell values (alphaWall), so that
    //  the closures never see alpha beyond random close packing
    void correctAlpha();

public:

    pseudoTimeControl
    (
        Time& runTime,
        const fvMesh& mesh,
        const state& fields,
        bool solveU,
        std::function<void()> updateTransport,
        std::function<void()> alphaWall
    );

    // Entries
    label nOuterCorrectors() const { return nOuterCorrectors_; }
    scalar steadyTolerance() const { return steadyTolerance_; }
    scalar ThetaMax() const { return ThetaMax_; }
    label runawaySteps() const { return runawaySteps_; }
    bool pseudoTransient() const { return pseudoTransient_; }

    //- The residual of the last step (GREAT before the first)
    scalar residual() const { return lastResidual_; }
    bool steady() const { return steady_; }
    //- Pseudo-time steps taken back
    label rejectedSteps() const { return nRejected_; }
    //- Why the loop ended: steady, settled (a limit cycle), wallBudget or
    //  endTime (runStatus.H)
    word endReason() const;
    //- The log's STEADY / NOT STEADY / WALL BUDGET line, or ""
    const std::string& message() const { return message_; }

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
