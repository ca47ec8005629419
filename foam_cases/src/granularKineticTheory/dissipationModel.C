#include "dissipationModel.H"
#include "granularClosures.H"
#include "granularSelection.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace granular
{
    defineTypeNameAndDebug(dissipationModel, 0);
    defineRunTimeSelectionTable(dissipationModel, dictionary);

namespace dissipationModels
{
    defineTypeNameAndDebug(KT, 0);
    addToRunTimeSelectionTable(dissipationModel, KT, dictionary);
    defineTypeNameAndDebug(MKT, 0);
    addToRunTimeSelectionTable(dissipationModel, MKT, dictionary);
    defineTypeNameAndDebug(EKT, 0);
    addToRunTimeSelectionTable(dissipationModel, EKT, dictionary);
}
}
}

const Foam::Enum<Foam::granular::dissipationModels::EKT::lengthForm>
Foam::granular::dissipationModels::EKT::lengthFormNames
({
    { lengthForm::sedfoam, "sedfoam" },
    { lengthForm::f3f2, "f3f2" },
});


namespace
{
    using Foam::scalar;
    inline scalar sq(scalar x) { return x*x; }
    const scalar pi = Foam::constant::mathematical::pi;
    const scalar sqrtPi = std::sqrt(pi);
}


// * * * * * * * * * * * * * * * * * Base  * * * * * * * * * * * * * * * * * //

Foam::autoPtr<Foam::granular::dissipationModel>
Foam::granular::dissipationModel::New
(
    const dictionary& dict,
    const closures& owner
)
{
    word name;
    auto cstr = selectFrom
    (
        *dictionaryConstructorTablePtr_, dict, "model", word::null, name
    );
    return autoPtr<dissipationModel>(cstr(dict, owner));
}


Foam::tmp<Foam::volScalarField::Internal>
Foam::granular::dissipationModel::Gamma
(
    const volScalarField& alpha,
    const volScalarField& Theta,
    const volScalarField::Internal& divU
) const
{
    tmp<volScalarField::Internal> tG
    (
        new volScalarField::Internal
        (
            IOobject("Gamma", alpha.time().timeName(), alpha.mesh()),
            alpha.mesh(),
            dimensionedScalar(dimPower/dimVolume, Zero)
        )
    );
    scalarField& G = tG.ref().field();
    forAll(G, celli)
    {
        G[celli] = Gamma(alpha[celli], max(Theta[celli], VSMALL), divU[celli]);
    }
    return tG;
}


// * * * * * * * * * * * * * * * * * * KT  * * * * * * * * * * * * * * * * * //

Foam::granular::dissipationModels::KT::KT
(
    const dictionary& dict,
    const closures& owner
)
:
    dissipationModel(dict, owner)
{
    warnUnused(dict, {"KForm", "kn", "tc"}, "MKT", typeName);
    warnUnused(dict, {"ektForm"}, "EKT", typeName);
}


Foam::scalar Foam::granular::dissipationModels::KT::Gamma
(
    scalar phi, scalar T, scalar
) const
{
    return closures_.dissipationKT(phi, T);
}


Foam::scalar Foam::granular::dissipationModels::KT::dGammadT
(
    scalar phi, scalar T, scalar divU
) const
{
    return Gamma(phi, T, divU)*(1.5/T);
}


// * * * * * * * * * * * * * * * * * * MKT * * * * * * * * * * * * * * * * * //

Foam::scalar Foam::granular::dissipationModels::MKT::contactTime
(
    scalar kn, scalar e, scalar mEff
)
{
    return std::sqrt((sq(pi) + sq(std::log(e)))*mEff/kn);
}


Foam::granular::dissipationModels::MKT::MKT
(
    const dictionary& dict,
    const closures& owner
)
:
    dissipationModel(dict, owner),
    KForm_(contactCorrectionModel::New(dict)),
    tc_(0)
{
    warnUnused(dict, {"ektForm"}, "EKT", typeName);
    const bool hasKn = dict.found("kn");
    const bool hasTc = dict.found("tc");
    if (hasKn == hasTc)
    {
        FatalIOErrorInFunction(dict)
            << "model MKT needs exactly one of the entries 'kn' "
            << "(spring stiffness, N/m) or 'tc' (cutoff time, s)"
            << " (in " << dict.name() << ")" << exit(FatalIOError);
    }
    if (hasKn)
    {
        const scalar kn =
            dimensionedScalar("kn", dimMass/sqr(dimTime), dict).value();
        checkRange(dict, "kn", kn, 0, GREAT, true, true);
        tc_ = contactTime(kn, owner.e(), 0.5*owner.mass());
    }
    else
    {
        tc_ = dimensionedScalar("tc", dimTime, dict).value();
        checkRange(dict, "tc", tc_, 0, GREAT, false, true);
    }
}


Foam::scalar Foam::granular::dissipationModels::MKT::K
(
    scalar phi, scalar T
) const
{
    if (tc_ == 0)
    {
        return 1.0;
    }
    return KForm_->K(tc_*closures_.collisionRate(phi, T));
}


Foam::scalar Foam::granular::dissipationModels::MKT::dlnKdT
(
    scalar phi, scalar T
) const
{
    if (tc_ == 0)
    {
        return 0.0;
    }
    // tau_c ~ sqrt(T)
    return KForm_->dlnKdlnTau(tc_*closures_.collisionRate(phi, T))/(2.0*T);
}


void Foam::granular::dissipationModels::MKT::writeInfo(Ostream& os) const
{
    os  << ", tc = " << tc_ << " s";
}


Foam::scalar Foam::granular::dissipationModels::MKT::Gamma
(
    scalar phi, scalar T, scalar
) const
{
    return closures_.dissipationKT(phi, T)*K(phi, T);
}


Foam::scalar Foam::granular::dissipationModels::MKT::dGammadT
(
    scalar phi, scalar T, scalar divU
) const
{
    return Gamma(phi, T, divU)*(1.5/T + dlnKdT(phi, T));
}


// * * * * * * * * * * * * * * * * * * EKT * * * * * * * * * * * * * * * * * //

Foam::granular::dissipationModels::EKT::EKT
(
    const dictionary& dict,
    const closures& owner
)
:
    dissipationModel(dict, owner),
    form_(readEnum(lengthFormNames, dict, "ektForm", lengthForm::sedfoam))
{
    warnUnused(dict, {"KForm", "kn", "tc"}, "MKT", typeName);
}


Foam::scalar Foam::granular::dissipationModels::EKT::length(scalar phi) const
{
    const scalar e = closures_.e();
    const scalar chi = closures_.g0(phi);
    if (form_ == sedfoam)
    {
        return max
        (
            1.0,
            0.5*std::pow(30.0*(1.0 - e)*sq(phi)*chi/(1.0 + pi/12.0), 1.0/3.0)
        );
    }
    const scalar f3 = (12.0/sqrtPi)*(1.0 - sq(e))*sq(phi)*chi;
    const scalar f2 = (5.0*sqrtPi/96.0)*closures_.dimensionless(phi).etaStar;
    const scalar lStar = 0.25*std::pow(phi*chi, 1.0/3.0);
    return max(1.0, std::pow(f3/f2, 1.0/3.0)*std::pow(lStar, 2.0/3.0));
}


Foam::scalar Foam::granular::dissipationModels::EKT::Gamma
(
    scalar phi, scalar T, scalar divU
) const
{
    const scalar e = closures_.e();
    const scalar L = length(phi)*closures_.d();
    const scalar chi = closures_.g0(phi);
    return 3.0*(1.0 - sq(e))*sq(phi)*closures_.rho()*chi
       *(4.0/L*std::sqrt(T/pi) - divU)*T;
}


Foam::scalar Foam::granular::dissipationModels::EKT::dGammadT
(
    scalar phi, scalar T, scalar divU
) const
{
    const scalar e = closures_.e();
    const scalar L = length(phi)*closures_.d();
    return 3.0*(1.0 - sq(e))*sq(phi)*closures_.rho()*closures_.g0(phi)
       *(1.5*4.0/L*std::sqrt(T/pi) - divU);
}
