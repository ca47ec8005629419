/*---------------------------------------------------------------------------*\
Class
    Foam::granular::dissipationModels::EKT

Description
    Jenkins' extended kinetic theory (docs/model.md 7, model EKT):
        Gamma = 3 (1 - e^2) phi^2 rho g0 (4/L sqrt(T/pi) - div U) T,
    the correlation length L from 'ektForm':
        sedfoam  L/d = max(1, (1/2)[30 (1 - e) phi^2 g0/(1 + pi/12)]^(1/3))
        f3f2     L/d = max(1, (f3/f2)^(1/3) (Lstar/d)^(2/3))

SourceFiles
    EKTDissipation.C
\*---------------------------------------------------------------------------*/

#ifndef granularEKTDissipation_H
#define granularEKTDissipation_H

#include "dissipationModel.H"
#include "Enum.H"

namespace Foam
{
namespace granular
{
namespace dissipationModels
{

class EKT : public dissipationModel
{
public:

    enum lengthForm
    {
        sedfoam,
        f3f2
    };
    static const Enum<lengthForm> lengthFormNames;

private:

    lengthForm form_;

    //- 3 (1 - e^2) phi^2 rho g0
    tmp<scalarField> coefficient(const closureState& s) const;

public:

    TypeName("EKT");

    EKT(const dictionary& dict, const material& mat);

    lengthForm form() const { return form_; }

    //- L/d at the state's points
    tmp<scalarField> length(const closureState& s) const;

    tmp<scalarField>
    Gamma(const closureState& s, const scalarField& divU) const override;

    tmp<scalarField>
    dGammadT(const closureState& s, const scalarField& divU) const override;
};

} // End namespace dissipationModels
} // End namespace granular
} // End namespace Foam

#endif
