/*---------------------------------------------------------------------------*\
    Helpers of the run-time selection of the granular models: one error line
    naming the entry, the value, the allowed words and the file; the
    registration of a model (makeGranularModel).
\*---------------------------------------------------------------------------*/

#ifndef granularSelection_H
#define granularSelection_H

#include "dictionary.H"
#include "Enum.H"
#include "wordList.H"
#include "addToRunTimeSelectionTable.H"

//- In a model's .C: its type name and its entry in the dictionary selection
//  table of its base, e.g.
//      makeGranularModel(radialModel, radialModels, Torquato)
#define makeGranularModel(Base, Models, Model)                                 \
    namespace Foam                                                             \
    {                                                                          \
    namespace granular                                                         \
    {                                                                          \
    namespace Models                                                           \
    {                                                                          \
    defineTypeNameAndDebug(Model, 0);                                          \
    addToRunTimeSelectionTable(Base, Model, dictionary);                       \
    }                                                                          \
    }                                                                          \
    }

namespace Foam
{
namespace granular
{

//- FatalIOError: entry 'key' = value is not one of (allowed) (in file)
[[noreturn]] void unknownEntry(
    const dictionary& dict,
    const word& key,
    const word& value,
    const wordList& allowed
);

//- The constructor of a selection table for the word of entry 'key'
//  (or deflt when the entry is absent), or the error above
template<class Table>
typename Table::mapped_type
selectFrom(
    const Table& table,
    const dictionary& dict,
    const word& key,
    const word& deflt,
    word& name
)
{
    name = deflt.empty() ? dict.get<word>(key)
                         : dict.getOrDefault<word>(key, deflt);
    const auto iter = table.cfind(name);
    if (!iter.found())
    {
        unknownEntry(dict, key, name, table.sortedToc());
    }
    return iter.val();
}

//- An enumeration read by its word, with the error above
template<class EnumType>
EnumType
readEnum(
    const Enum<EnumType>& names,
    const dictionary& dict,
    const word& key,
    const EnumType deflt
)
{
    const word name(dict.getOrDefault<word>(key, names[deflt]));
    if (!names.found(name))
    {
        unknownEntry(dict, key, name, names.names());
    }
    return names[name];
}

//- FatalIOError unless value lies in the range, naming entry and file
void checkRange(
    const dictionary& dict,
    const word& key,
    scalar value,
    scalar low,
    scalar high,
    bool lowOpen,
    bool highOpen
);

//- Warning for entries the selected model does not use
void warnUnused(
    const dictionary& dict,
    const wordList& keys,
    const word& usedBy,
    const word& selected
);

} // End namespace granular
} // End namespace Foam

#endif
