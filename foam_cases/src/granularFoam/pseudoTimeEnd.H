/*---------------------------------------------------------------------------*\
Class
    Foam::pseudoTimeEnd

Description
    How a pseudo-time run of granularFoam ends, and what it says then: the
    log's closing line (STEADY, NOT STEADY, WALL BUDGET), kept as the run's
    message for the status file (runStatus.H), and the end reason: steady,
    settled (a limit cycle near the tolerance, stepSizeControl.H),
    wallBudget (-wallBudget seconds of wall time passed) or endTime.

SourceFiles
    pseudoTimeEnd.C
\*---------------------------------------------------------------------------*/

#ifndef pseudoTimeEnd_H
#define pseudoTimeEnd_H

#include "fvCFD.H"
#include "OStringStream.H"
#include <string>

namespace Foam
{

class pseudoTimeEnd
{
    Time& runTime_;
    bool settled_; // ended in a limit cycle near the tolerance
    bool stopped_; // stopped at the wall-time budget
    //- The log's STEADY / NOT STEADY / WALL BUDGET line of the run, or ""
    std::string message_;

    //- Say a closing line in the log and keep it as the run's message
    void say(const OStringStream& line);

public:

    explicit pseudoTimeEnd(Time& runTime);

    bool settled() const { return settled_; }
    bool stopped() const { return stopped_; }
    const std::string& message() const { return message_; }

    //- Why the loop ended (steady: the steady test passed)
    word endReason(bool steady) const;

    //- The steady test passed: "STEADY: residual ..."
    void steady(scalar residual, scalar steadyTolerance);

    //- The iteration settled in a limit cycle of relative amplitude
    //  ~residual that stallCuts cuts of deltaT did not remove: said,
    //  written, the loop ends
    void settle(scalar residual, scalar steadyTolerance, label stallCuts);

    //- After the step: past wallBudget seconds of wall time (elapsed: this
    //  process's, the largest of all counts; 0: no budget) a run that would
    //  go on stops, its fields written, "WALL BUDGET: ..." said
    void checkWallBudget(
        scalar wallBudget, scalar elapsed, bool steady, scalar residual
    );

    //- The closing lines of the log (rejected steps, not steady)
    void report(
        label nRejected, scalar steadyTolerance, bool steady, scalar residual
    );
};

} // End namespace Foam

#endif
