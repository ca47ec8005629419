#include "pseudoTimeEnd.H"

#include <iomanip>
#include <sstream>

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::pseudoTimeEnd::pseudoTimeEnd(Time& runTime)
    : runTime_(runTime),
      settled_(false),
      stopped_(false),
      message_()
{
}


// * * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * //

void
Foam::pseudoTimeEnd::say(const OStringStream& line)
{
    message_ = line.str();
    Info << message_.c_str() << endl;
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::word
Foam::pseudoTimeEnd::endReason(const bool steady) const
{
    return steady     ? "steady"
           : settled_ ? "settled"
           : stopped_ ? "wallBudget"
                      : "endTime";
}


void
Foam::pseudoTimeEnd::steady(const scalar residual, const scalar steadyTolerance)
{
    OStringStream line;
    line.precision(Sout.precision()); // numbers as Info writes them
    line << "STEADY: residual " << residual << " < steadyTolerance "
         << steadyTolerance << " at time " << runTime_.timeName();
    say(line);
}


void
Foam::pseudoTimeEnd::settle(
    const scalar residual, const scalar steadyTolerance, const label stallCuts
)
{
    // a limit cycle of relative amplitude ~residual around a state that no
    // longer drifts: written and said, not steady
    settled_ = true;
    OStringStream line;
    line.precision(Sout.precision()); // numbers as Info writes them
    line << "NOT STEADY: the iteration settled at residual " << residual
         << " > steadyTolerance " << steadyTolerance
         << " (a limit cycle of that relative amplitude; " << stallCuts
         << " cuts of deltaT did not remove it) at time "
         << runTime_.timeName();
    say(line);
    runTime_.writeNow();
}


void
Foam::pseudoTimeEnd::checkWallBudget(
    const scalar wallBudget,
    scalar elapsed,
    const bool steady,
    const scalar residual
)
{
    if (wallBudget <= 0 || steady || settled_
        || runTime_.value()
               >= runTime_.endTime().value() - 0.5 * runTime_.deltaTValue())
    {
        return;
    }
    reduce(elapsed, maxOp<scalar>());
    if (elapsed <= wallBudget)
    {
        return;
    }
    stopped_ = true;
    OStringStream line;
    line.precision(Sout.precision()); // numbers as Info writes them
    std::ostringstream seconds;
    seconds << std::fixed << std::setprecision(2) << elapsed;
    line << "WALL BUDGET: stopped at time " << runTime_.timeName() << " after "
         << seconds.str().c_str() << " s of wall time (-wallBudget "
         << wallBudget << " s), residual " << residual
         << "; the fields of this time"
         << " are written";
    say(line);
    runTime_.writeNow();
}


void
Foam::pseudoTimeEnd::report(
    const label nRejected,
    const scalar steadyTolerance,
    const bool steady,
    const scalar residual
)
{
    if (nRejected)
    {
        Info << "REJECTED STEPS: " << nRejected
             << " pseudo-time steps were taken back and retried smaller"
             << endl;
    }
    if (steadyTolerance > 0 && !steady && !settled_ && !stopped_)
    {
        OStringStream line;
        line.precision(Sout.precision()); // numbers as Info writes them
        line << "NOT STEADY: the end time " << runTime_.timeName()
             << " was reached with residual " << residual
             << " > steadyTolerance " << steadyTolerance;
        say(line);
    }
}
