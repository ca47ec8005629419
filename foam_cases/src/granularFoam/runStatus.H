/*---------------------------------------------------------------------------*\
Class
    Foam::runStatus

Description
    What happened in a granularFoam run, for programs to read:
    postProcessing/granularFoam/status.json (docs/solver.md, "The status
    file"). Written by the master process, atomically (a temporary file
    renamed over the old one), at the start, at every write time, at the
    end, and when the run stops on a FatalError (from an exit handler: the
    error's own message, and the reason the solver gave before raising it,
    else "fatal"). The log keeps its lines for people; the driver reads
    this file instead of the log.

    The facts are the ones the log says:
        endReason       running | steady | endTime | settled | wallBudget
                        | runaway | diverged | noConvergence | fatal
        message         the STEADY / NOT STEADY / WALL BUDGET line, or the
                        FatalError's message; "" when there is none
        steady          true (STEADY), false (NOT STEADY, or stopped where
                        a steady test was asked for), null (no steady test)
        time, residual, steadyTolerance, acceptedSteps, rejectedSteps,
        boundedSteps (accepted steps in which a BOUNDING line was said),
        limitedSteps (accepted steps with a LIMITS line), limits (the
        steps in which each limit acted), lastLimits (the text of the last
        LIMITS line after its "LIMITS at time t:", or null)

SourceFiles
    runStatus.C
\*---------------------------------------------------------------------------*/

#ifndef runStatus_H
#define runStatus_H

#include "Time.H"
#include "stepLimits.H"

namespace Foam
{

class pseudoTimeControl;

class runStatus
{
    const Time& runTime_;
    fileName file_;
    const pseudoTimeControl* control_;
    const stepLimits* limits_;
    label acceptedSteps_;
    word endReason_;
    std::string message_;
    //- The reason the solver gives for the FatalError it raises next
    word failure_;
    bool ended_;

    static runStatus* current_;
    static void atExit();

public:

    //- The status of the run of runTime, written at once as "running"
    explicit runStatus(const Time& runTime);

    ~runStatus();

    //- The objects whose counts the file gives
    void track(const pseudoTimeControl& control, const stepLimits& limits);

    //- One more accepted pseudo-time step
    void accepted() { ++acceptedSteps_; }

    //- The reason of the FatalError raised next (runaway, diverged,
    //  noConvergence); the exit handler writes it with the error's message
    static void failing(const word& reason);

    //- The run ended normally, for this reason, with this line of the log
    void end(const word& reason, const std::string& message);

    //- Write the file (master only; a no-op elsewhere)
    void write() const;
};

} // End namespace Foam

#endif
