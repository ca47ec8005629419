/*---------------------------------------------------------------------------*\
Class
    Foam::pseudoTimeEntries

Description
    The entries of system/fvSolution granularFoam that granularFoam re-reads
    every pseudo-time step (pseudoTimeControl.H lists them all), validated
    as they are read: a value out of range is a FatalIOError naming it.

SourceFiles
    pseudoTimeEntries.C
\*---------------------------------------------------------------------------*/

#ifndef pseudoTimeEntries_H
#define pseudoTimeEntries_H

#include "fvCFD.H"

namespace Foam
{

class pseudoTimeEntries
{
    const fvMesh& mesh_;
    const bool solveU_;
    //- momentumPredictor where the entry is not given
    const bool predictorDefault_;

    label nOuterCorrectors_;
    bool momentumPredictor_;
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

public:

    //- Read the entries (solveU: U and alpha are solved, and tested;
    //  predictorDefault: momentumPredictor where the entry is not given)
    pseudoTimeEntries(const fvMesh& mesh, bool solveU, bool predictorDefault);

    //- The sub-dictionary granularFoam of system/fvSolution (or empty)
    dictionary controls() const;

    //- Read the entries again
    void read();

    label nOuterCorrectors() const { return nOuterCorrectors_; }
    bool momentumPredictor() const { return momentumPredictor_; }
    scalar steadyTolerance() const { return steadyTolerance_; }
    scalar tolTheta() const { return tolTheta_; }
    scalar tolU() const { return tolU_; }
    scalar tolAlpha() const { return tolAlpha_; }
    scalar ThetaMax() const { return ThetaMax_; }
    label runawaySteps() const { return runawaySteps_; }
    bool pseudoTransient() const { return pseudoTransient_; }
    bool accelerate() const { return accelerate_; }
    label accelerateWindow() const { return accelerateWindow_; }
    scalar accelerateTolerance() const { return accelerateTolerance_; }
    bool debugAccelerate() const { return debugAccelerate_; }
};

} // End namespace Foam

#endif
