#include "KTDissipation.H"
#include "granularSelection.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace granular
{
namespace dissipationModels
{
    defineTypeNameAndDebug(KT, 0);
    addToRunTimeSelectionTable(dissipationModel, KT, dictionary);
}
}
}


Foam::granular::dissipationModels::KT::KT
(
    const dictionary& dict,
    const material& mat
)
:
    dissipationModel(dict, mat)
{
    warnUnused(dict, {"KForm", "kn", "tc"}, "MKT", typeName);
    warnUnused(dict, {"ektForm"}, "EKT", typeName);
}

