#include "muStarModel.H"
#include "granularSelection.H"

namespace Foam
{
namespace granular
{
defineTypeNameAndDebug(muStarModel, 0);
defineRunTimeSelectionTable(muStarModel, dictionary);
}
}


Foam::autoPtr<Foam::granular::muStarModel>
Foam::granular::muStarModel::New(const dictionary& dict)
{
    word name;
    auto cstr = selectFrom(
        *dictionaryConstructorTablePtr_, dict, "muForm", "gd99", name
    );
    return autoPtr<muStarModel>(cstr(dict));
}
