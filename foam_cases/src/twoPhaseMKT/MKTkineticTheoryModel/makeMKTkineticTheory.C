// Registers MKTkineticTheory in stock twoPhaseEulerFoam's RAS table of the particle phase
// (the table and its typedefs are those of phaseCompressibleTurbulenceModels.C in Debian's
// libphaseCompressibleTurbulenceModels.so; makeTurbulenceModelTypes only repeats typedefs).

#include "PhaseCompressibleTurbulenceModel.H"
#include "phaseModel.H"
#include "twoPhaseSystem.H"
#include "addToRunTimeSelectionTable.H"
#include "makeTurbulenceModel.H"

#include "ThermalDiffusivity.H"
#include "EddyDiffusivity.H"

#include "laminarModel.H"
#include "RASModel.H"
#include "LESModel.H"

makeTurbulenceModelTypes(
    volScalarField,
    volScalarField,
    compressibleTurbulenceModel,
    PhaseCompressibleTurbulenceModel,
    ThermalDiffusivity,
    phaseModel
);

#include "MKTkineticTheoryModel.H"
makeTurbulenceModel(
    phaseModelPhaseCompressibleTurbulenceModel, RAS, MKTkineticTheoryModel
);
