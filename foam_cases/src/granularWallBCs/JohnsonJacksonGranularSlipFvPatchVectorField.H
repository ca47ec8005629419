/*---------------------------------------------------------------------------*\
Class
    Foam::JohnsonJacksonGranularSlipFvPatchVectorField

Description
    Johnson-Jackson partial slip of the granular phase on a moving wall
    (docs/model.md section 6.2): eta dU_t/dn = -F (U - U_wall)_t, no normal velocity.
    A partialSlip condition whose refValue is the wall velocity and whose
    valueFraction is c/(c + deltaCoeffs), c = F/eta.

    Needs the fields alpha, Theta, eta and constant/granularProperties
    (granularFoam provides them).

Usage
    wall
    {
        type            JohnsonJacksonGranularSlip;
        specularity     0.1;            // Psi in [0, 1]
        wallVelocity    (0.1 0 0);      // m/s
        form            mfix;           // mfix (g0, default) | paper
        value           uniform (0 0 0);
    }
\*---------------------------------------------------------------------------*/

#ifndef JohnsonJacksonGranularSlipFvPatchVectorField_H
#define JohnsonJacksonGranularSlipFvPatchVectorField_H

#include "partialSlipFvPatchFields.H"
#include "JohnsonJacksonGranularWall.H"

namespace Foam
{

class JohnsonJacksonGranularSlipFvPatchVectorField
    : public partialSlipFvPatchVectorField
{
    scalar specularity_;
    vector wallVelocity_;
    granular::wallChiForm form_;

public:

    TypeName("JohnsonJacksonGranularSlip");

    JohnsonJacksonGranularSlipFvPatchVectorField(const fvPatch&, const DimensionedField<vector, volMesh>&);

    JohnsonJacksonGranularSlipFvPatchVectorField(const fvPatch&, const DimensionedField<vector, volMesh>&, const dictionary&);

    JohnsonJacksonGranularSlipFvPatchVectorField(const JohnsonJacksonGranularSlipFvPatchVectorField&, const fvPatch&, const DimensionedField<vector, volMesh>&, const fvPatchFieldMapper&);

    JohnsonJacksonGranularSlipFvPatchVectorField(const JohnsonJacksonGranularSlipFvPatchVectorField&);

    JohnsonJacksonGranularSlipFvPatchVectorField(const JohnsonJacksonGranularSlipFvPatchVectorField&, const DimensionedField<vector, volMesh>&);

    virtual tmp<fvPatchVectorField> clone() const
    {
        return tmp<fvPatchVectorField>(
            new JohnsonJacksonGranularSlipFvPatchVectorField(*this)
        );
    }

    virtual tmp<fvPatchVectorField>
    clone(const DimensionedField<vector, volMesh>& iF) const
    {
        return tmp<fvPatchVectorField>(
            new JohnsonJacksonGranularSlipFvPatchVectorField(*this, iF)
        );
    }

    const vector& wallVelocity() const { return wallVelocity_; }
    scalar specularity() const { return specularity_; }
    granular::wallChiForm form() const { return form_; }

    virtual void updateCoeffs();
    virtual void write(Ostream&) const;
};

} // End namespace Foam

#endif
