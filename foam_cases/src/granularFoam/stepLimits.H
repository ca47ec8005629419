/*---------------------------------------------------------------------------*\
    The limits of granularFoam that change an answer (each counted per step,
    said in the log as "LIMITS at time ...", totalled at the end as
    "LIMITS ACTED ...", and counted in the status file, which pydriver
    reads as limited_steps):
      wallClamp     alpha's wall gradient clamped to keep the wall value in
                    (alpha_c/2, (alpha_c + phi_max)/2) (faces, alphaWall.H)
      kappaFloor    the implicit conductivity kappa_eff = kappa - kappa_phi
                    p_T/p_alpha raised to kappa/10 (cells; kappaNegative of
                    them had kappa_eff < 0: there the heat equation is
                    anti-diffusive and only the floor keeps it solvable)
      wallKappaFloor  the same floor in the Johnson-Jackson condition of the
                    total flux form (faces)
      ektDropped    a negative EKT dissipation (div U above 4/L sqrt(T/pi))
                    left out of the Picard linearisation (cells)
    and the bounds that acted in the step (bounded: cells; boundedSteps).
    The counts and the last line's text go to the status file (runStatus.H).
\*---------------------------------------------------------------------------*/

#ifndef stepLimits_H
#define stepLimits_H

#include "label.H"
#include "Ostream.H"
#include "OStringStream.H"
#include <string>

namespace Foam
{

struct stepLimits
{
    label wallClamp = 0;
    label kappaFloor = 0;
    label kappaNegative = 0;
    label wallKappaFloor = 0;
    label ektDropped = 0;
    //- Cells a bound (BOUNDING alpha, BOUNDING Theta) acted on in this try
    label bounded = 0;

    // Totals over the accepted steps
    label steps = 0;
    label wallClampSteps = 0;
    label kappaFloorSteps = 0;
    label kappaNegativeSteps = 0;
    label wallKappaFloorSteps = 0;
    label ektDroppedSteps = 0;
    //- Accepted steps in which a bound acted
    label boundedSteps = 0;
    //- The last LIMITS line's text after "LIMITS at time t:"
    std::string lastText;

    bool any() const
    {
        return wallClamp || kappaFloor || wallKappaFloor || ektDropped;
    }

    //- Start of a step (or of its retry)
    void reset()
    {
        wallClamp = kappaFloor = kappaNegative = wallKappaFloor = ektDropped
            = 0;
        bounded = 0;
    }

    //- The accepted step's line of the log, and the totals (the bounds
    //  that acted in it are counted too: boundedSteps)
    void report(Ostream& os, const word& timeName)
    {
        boundedSteps += (bounded > 0);
        if (!any())
        {
            return;
        }
        ++steps;
        wallClampSteps += (wallClamp > 0);
        kappaFloorSteps += (kappaFloor > 0);
        kappaNegativeSteps += (kappaNegative > 0);
        wallKappaFloorSteps += (wallKappaFloor > 0);
        ektDroppedSteps += (ektDropped > 0);
        OStringStream items;
        if (wallClamp)
        {
            items << " alpha wall gradient clamped on " << wallClamp
                  << " faces;";
        }
        if (kappaFloor)
        {
            items << " kappa_eff raised to kappa/10 in " << kappaFloor
                  << " cells (kappa_eff < 0 in " << kappaNegative << ");";
        }
        if (wallKappaFloor)
        {
            items << " wall kappa_eff raised to kappa/10 on " << wallKappaFloor
                  << " faces;";
        }
        if (ektDropped)
        {
            items << " negative EKT dissipation dropped in " << ektDropped
                  << " cells;";
        }
        const std::string text = items.str();
        os << "LIMITS at time " << timeName << ":" << text.c_str() << endl;
        // the status file's lastLimits: the items without the leading
        // blank and the last ';'
        lastText = text.substr(1, text.size() - 2);
    }

    //- The closing line: what acted over the run
    void summary(Ostream& os) const
    {
        if (!steps)
        {
            return;
        }
        os << "LIMITS ACTED in " << steps << " accepted steps: alpha wall"
           << " clamp in " << wallClampSteps << ", kappa_eff floor in "
           << kappaFloorSteps << " (kappa_eff < 0 in " << kappaNegativeSteps
           << "), wall kappa_eff floor in " << wallKappaFloorSteps
           << ", negative EKT dissipation dropped in " << ektDroppedSteps
           << "; the result depends on these limits" << endl;
    }
};

} // End namespace Foam

#endif
