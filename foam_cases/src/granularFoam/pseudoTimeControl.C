#include "pseudoTimeControl.H"

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::pseudoTimeControl::pseudoTimeControl(
    Time& runTime,
    const fvMesh& mesh,
    const state& fields,
    bool solveU,
    bool hasGravity,
    std::function<void()> updateTransport,
    std::function<void()> alphaWall
)
    : runTime_(runTime),
      solveU_(solveU),
      state_(fields, updateTransport, alphaWall),
      entries_(mesh, solveU, !hasGravity),
      steady_(mesh, state_, solveU),
      step_(runTime, state_, entries_, solveU),
      aitken_(state_),
      end_(runTime)
{
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

bool
Foam::pseudoTimeControl::loop()
{
    if (steady_.steady() || end_.settled() || end_.stopped() || !runTime_.run())
    {
        return false;
    }
    entries_.read();
    runTime_++;
    printTime(runTime_);
    step_.start();
    return true;
}


bool
Foam::pseudoTimeControl::accept(const label alphaBounded)
{
    if (step_.accept(alphaBounded, entries_.ThetaMax()))
    {
        return true;
    }
    aitken_.reset(); // taken back: the sequence of increments starts again
    return false;
}


void
Foam::pseudoTimeControl::checkSteady()
{
    if (steady_.check(entries_, step_.residualScale()))
    {
        end_.steady(steady_.residual(), entries_.steadyTolerance());
    }
}


void
Foam::pseudoTimeControl::converge()
{
    if (steady_.steady() && !runTime_.writeTime())
    {
        runTime_.writeNow();
    }
    if (entries_.accelerate() && solveU_ && !steady_.steady())
    {
        aitken_.extrapolate(entries_);
    }
    if (step_.adaptive() && !steady_.steady()
        && step_.adapt(steady_.residual(), entries_.steadyTolerance(), end_))
    {
        aitken_.reset(); // deltaT changed
    }
}


void
Foam::pseudoTimeControl::checkWallBudget(
    const scalar wallBudget, const scalar elapsed
)
{
    end_.checkWallBudget(
        wallBudget, elapsed, steady_.steady(), steady_.residual()
    );
}


void
Foam::pseudoTimeControl::report()
{
    end_.report(
        step_.rejectedSteps(), entries_.steadyTolerance(), steady_.steady(),
        steady_.residual()
    );
}
