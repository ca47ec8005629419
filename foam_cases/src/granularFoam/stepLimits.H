/*---------------------------------------------------------------------------*\
    The limits of granularFoam that change an answer (each counted per step,
    said in the log as "LIMITS at time ...", totalled at the end as
    "LIMITS ACTED ...", which pydriver reads as limited_steps):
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
\*---------------------------------------------------------------------------*/

#ifndef stepLimits_H
#define stepLimits_H

#include "label.H"
#include "Ostream.H"

namespace Foam
{

struct stepLimits
{
    label wallClamp = 0;
    label kappaFloor = 0;
    label kappaNegative = 0;
    label wallKappaFloor = 0;
    label ektDropped = 0;

    // Totals over the accepted steps
    label steps = 0;
    label wallClampSteps = 0;
    label kappaFloorSteps = 0;
    label kappaNegativeSteps = 0;
    label wallKappaFloorSteps = 0;
    label ektDroppedSteps = 0;

    bool any() const
    {
        return wallClamp || kappaFloor || wallKappaFloor || ektDropped;
    }

    //- Start of a step (or of its retry)
    void reset()
    {
        wallClamp = kappaFloor = kappaNegative = wallKappaFloor = ektDropped = 0;
    }

    //- The accepted step's line of the log, and the totals
    void report(Ostream& os, const word& timeName)
    {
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
        os  << "LIMITS at time " << timeName << ":";
        if (wallClamp)
        {
            os  << " alpha wall gradient clamped on " << wallClamp << " faces;";
        }
        if (kappaFloor)
        {
            os  << " kappa_eff raised to kappa/10 in " << kappaFloor
                << " cells (kappa_eff < 0 in " << kappaNegative << ");";
        }
        if (wallKappaFloor)
        {
            os  << " wall kappa_eff raised to kappa/10 on " << wallKappaFloor
                << " faces;";
        }
        if (ektDropped)
        {
            os  << " negative EKT dissipation dropped in " << ektDropped
                << " cells;";
        }
        os  << endl;
    }

    //- The closing line: what acted over the run
    void summary(Ostream& os) const
    {
        if (!steps)
        {
            return;
        }
        os  << "LIMITS ACTED in " << steps << " accepted steps: alpha wall"
            << " clamp in " << wallClampSteps << ", kappa_eff floor in "
            << kappaFloorSteps << " (kappa_eff < 0 in " << kappaNegativeSteps
            << "), wall kappa_eff floor in " << wallKappaFloorSteps
            << ", negative EKT dissipation dropped in " << ektDroppedSteps
            << "; the result depends on these limits" << endl;
    }
};

} // End namespace Foam

#endif
