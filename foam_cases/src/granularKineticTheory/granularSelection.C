#include "granularSelection.H"
#include "error.H"

void
Foam::granular::unknownEntry(
    const dictionary& dict,
    const word& key,
    const word& value,
    const wordList& allowed
)
{
    FatalIOErrorInFunction(dict)
        << "entry '" << key << "' = " << value << " is not one of ";
    forAll(allowed, i)
    {
        FatalIOError << (i ? ", " : "") << allowed[i];
    }
    FatalIOError << " (in " << dict.name() << ")" << exit(FatalIOError);
    ::abort(); // not reached: exit() above ends the run
}


void
Foam::granular::checkRange(
    const dictionary& dict,
    const word& key,
    scalar value,
    scalar low,
    scalar high,
    bool lowOpen,
    bool highOpen
)
{
    const bool ok = std::isfinite(value)
                    && (lowOpen ? value > low : value >= low)
                    && (highOpen ? value < high : value <= high);

    if (!ok)
    {
        FatalIOErrorInFunction(dict)
            << "entry '" << key << "' = " << value << " is out of range: "
            << "allowed " << (lowOpen ? "(" : "[") << low << ", " << high
            << (highOpen ? ")" : "]") << " (in " << dict.name() << ")"
            << exit(FatalIOError);
    }
}


void
Foam::granular::warnUnused(
    const dictionary& dict,
    const wordList& keys,
    const word& usedBy,
    const word& selected
)
{
    for (const word& key : keys)
    {
        if (dict.found(key))
        {
            WarningInFunction << "entry '" << key << "' is used by model "
                              << usedBy << " only; ignored for model "
                              << selected << endl;
        }
    }
}
