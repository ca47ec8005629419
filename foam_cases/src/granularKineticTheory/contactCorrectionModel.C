#include "contactCorrectionModel.H"
#include "granularSelection.H"

namespace Foam
{
namespace granular
{
defineTypeNameAndDebug(contactCorrectionModel, 0);
defineRunTimeSelectionTable(contactCorrectionModel, dictionary);
}
}


Foam::autoPtr<Foam::granular::contactCorrectionModel>
Foam::granular::contactCorrectionModel::New(const dictionary& dict)
{
    word name;
    auto cstr = selectFrom(
        *dictionaryConstructorTablePtr_, dict, "KForm", "exponential", name
    );
    return autoPtr<contactCorrectionModel>(cstr(dict));
}
