#include "contactCorrectionModel.H"
#include "granularSelection.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace granular
{
    defineTypeNameAndDebug(contactCorrectionModel, 0);
    defineRunTimeSelectionTable(contactCorrectionModel, dictionary);

namespace contactCorrectionModels
{
    defineTypeNameAndDebug(exponential, 0);
    addToRunTimeSelectionTable(contactCorrectionModel, exponential, dictionary);
    defineTypeNameAndDebug(luding, 0);
    addToRunTimeSelectionTable(contactCorrectionModel, luding, dictionary);
    defineTypeNameAndDebug(ludingPrinted, 0);
    addToRunTimeSelectionTable(contactCorrectionModel, ludingPrinted, dictionary);
}
}
}


namespace
{
    using Foam::scalar;
    const scalar pi = Foam::constant::mathematical::pi;
    const scalar sqrtPi = std::sqrt(pi);

    inline scalar psi(scalar x)
    {
        return -1.268*x + 0.01682*x*x - 0.000578*std::pow(x, 3);
    }

    inline scalar dpsi(scalar x)
    {
        return -1.268 + 2*0.01682*x - 3*0.000578*x*x;
    }
}


Foam::autoPtr<Foam::granular::contactCorrectionModel>
Foam::granular::contactCorrectionModel::New(const dictionary& dict)
{
    word name;
    auto cstr = selectFrom
    (
        *dictionaryConstructorTablePtr_, dict, "KForm", "exponential", name
    );
    return autoPtr<contactCorrectionModel>(cstr(dict));
}


Foam::scalar
Foam::granular::contactCorrectionModels::exponential::K(scalar tauC) const
{
    return std::exp(-2.0*tauC);
}


Foam::scalar Foam::granular::contactCorrectionModels::exponential::dlnKdlnTau
(
    scalar tauC
) const
{
    return -2.0*tauC;
}


Foam::scalar
Foam::granular::contactCorrectionModels::luding::K(scalar tauC) const
{
    return std::exp(psi(sqrtPi*tauC));
}


Foam::scalar
Foam::granular::contactCorrectionModels::luding::dlnKdlnTau(scalar tauC) const
{
    const scalar x = sqrtPi*tauC;
    return x*dpsi(x);
}


Foam::scalar
Foam::granular::contactCorrectionModels::ludingPrinted::K(scalar tauC) const
{
    return std::exp(psi(std::sqrt(pi*tauC)));
}


Foam::scalar Foam::granular::contactCorrectionModels::ludingPrinted::dlnKdlnTau
(
    scalar tauC
) const
{
    const scalar x = std::sqrt(pi*tauC);
    return 0.5*x*dpsi(x);
}
