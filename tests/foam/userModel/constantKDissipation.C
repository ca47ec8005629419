/*---------------------------------------------------------------------------*\
    A user's dissipation model, built outside the solver and its libraries:
    the KT dissipation times a constant K,
        Gamma = K Gamma_KT(phi, T),   granularProperties: model constantK; K 0.5;
    loaded by   libs ("libgranularUserModels.so");   in system/controlDict.
    tests/foam/test_user_model.py runs it against the closed-form steady
    simple shear (T proportional to 1/K).
\*---------------------------------------------------------------------------*/

#include "dissipationModel.H"
#include "granularSelection.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
namespace granular
{
namespace dissipationModels
{

class constantK
:
    public dissipationModel
{
    const scalar K_;

public:

    TypeName("constantK");

    constantK(const dictionary& dict, const material& mat)
    :
        dissipationModel(dict, mat),
        K_(dict.get<scalar>("K"))
    {
        checkRange(dict, "K", K_, 0, GREAT, true, true);
    }

    tmp<scalarField> K(const closureState& s) const override
    {
        return tmp<scalarField>(new scalarField(s.size(), K_));
    }

    tmp<scalarField> Gamma
    (
        const closureState& s,
        const scalarField&
    ) const override
    {
        return K_*s.GammaKT();
    }

    tmp<scalarField> dGammadT
    (
        const closureState& s,
        const scalarField& divU
    ) const override
    {
        return 1.5*Gamma(s, divU)/s.T;
    }

    void writeInfo(Ostream& os) const override
    {
        os  << ", constant K = " << K_;
    }
};

defineTypeNameAndDebug(constantK, 0);
addToRunTimeSelectionTable(dissipationModel, constantK, dictionary);

} // End namespace dissipationModels
} // End namespace granular
} // End namespace Foam
