#include "muStarModel.H"
#include "granularSelection.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace granular
{
    defineTypeNameAndDebug(muStarModel, 0);
    defineRunTimeSelectionTable(muStarModel, dictionary);

namespace muStarModels
{
    defineTypeNameAndDebug(gd99, 0);
    addToRunTimeSelectionTable(muStarModel, gd99, dictionary);
    defineTypeNameAndDebug(mfix, 0);
    addToRunTimeSelectionTable(muStarModel, mfix, dictionary);
}
}
}


Foam::autoPtr<Foam::granular::muStarModel>
Foam::granular::muStarModel::New(const dictionary& dict)
{
    word name;
    auto cstr = selectFrom
    (
        *dictionaryConstructorTablePtr_, dict, "muForm", "gd99", name
    );
    return autoPtr<muStarModel>(cstr(dict));
}
