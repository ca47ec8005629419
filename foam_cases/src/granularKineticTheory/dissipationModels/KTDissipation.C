#include "KTDissipation.H"
#include "granularSelection.H"

makeGranularModel(dissipationModel, dissipationModels, KT)


    Foam::granular::dissipationModels::KT::KT(
        const dictionary& dict, const material& mat
    )
    : dissipationModel(dict, mat)
{
    warnUnused(dict, {"KForm", "kn", "tc"}, "MKT", typeName);
    warnUnused(dict, {"ektForm"}, "EKT", typeName);
}
