#include "JohnsonJacksonGranularSlipFvPatchVectorField.H"
#include "JohnsonJacksonGranularWall.H"
#include "addToRunTimeSelectionTable.H"
#include "volFields.H"

const Foam::Enum<Foam::granular::wallChiForm> Foam::granular::wallChiFormNames({
    {wallChiForm::mfix, "mfix"},
    {wallChiForm::paper, "paper"},
});

namespace Foam
{
makePatchTypeField(
    fvPatchVectorField, JohnsonJacksonGranularSlipFvPatchVectorField
);
}


Foam::JohnsonJacksonGranularSlipFvPatchVectorField::
    JohnsonJacksonGranularSlipFvPatchVectorField(
        const fvPatch& p, const DimensionedField<vector, volMesh>& iF
    )
    : partialSlipFvPatchVectorField(p, iF),
      specularity_(0),
      wallVelocity_(Zero),
      form_(granular::wallChiForm::mfix)
{
}


Foam::JohnsonJacksonGranularSlipFvPatchVectorField::
    JohnsonJacksonGranularSlipFvPatchVectorField(
        const fvPatch& p,
        const DimensionedField<vector, volMesh>& iF,
        const dictionary& dict
    )
    : partialSlipFvPatchVectorField(p, iF),
      specularity_(granular::checkUnitEntry(
          dict, "specularity", dict.get<scalar>("specularity")
      )),
      wallVelocity_(dict.getOrDefault<vector>("wallVelocity", Zero)),
      form_(granular::readWallForm(dict))
{
    const vectorField nHat(patch().nf());
    refValue() = transform(I - sqr(nHat), vectorField(p.size(), wallVelocity_));
    valueFraction() = 0;
    if (dict.found("value"))
    {
        fvPatchVectorField::operator=(vectorField("value", dict, p.size()));
    }
    else
    {
        evaluate();
    }
}


Foam::JohnsonJacksonGranularSlipFvPatchVectorField::
    JohnsonJacksonGranularSlipFvPatchVectorField(
        const JohnsonJacksonGranularSlipFvPatchVectorField& ptf,
        const fvPatch& p,
        const DimensionedField<vector, volMesh>& iF,
        const fvPatchFieldMapper& mapper
    )
    : partialSlipFvPatchVectorField(ptf, p, iF, mapper),
      specularity_(ptf.specularity_),
      wallVelocity_(ptf.wallVelocity_),
      form_(ptf.form_)
{
}


Foam::JohnsonJacksonGranularSlipFvPatchVectorField::
    JohnsonJacksonGranularSlipFvPatchVectorField(
        const JohnsonJacksonGranularSlipFvPatchVectorField& ptf
    )
    : partialSlipFvPatchVectorField(ptf),
      specularity_(ptf.specularity_),
      wallVelocity_(ptf.wallVelocity_),
      form_(ptf.form_)
{
}


Foam::JohnsonJacksonGranularSlipFvPatchVectorField::
    JohnsonJacksonGranularSlipFvPatchVectorField(
        const JohnsonJacksonGranularSlipFvPatchVectorField& ptf,
        const DimensionedField<vector, volMesh>& iF
    )
    : partialSlipFvPatchVectorField(ptf, iF),
      specularity_(ptf.specularity_),
      wallVelocity_(ptf.wallVelocity_),
      form_(ptf.form_)
{
}


void
Foam::JohnsonJacksonGranularSlipFvPatchVectorField::updateCoeffs()
{
    if (updated())
    {
        return;
    }

    const granular::closures& c = granular::closures::New(db());
    const scalarField& alpha
        = patch().lookupPatchField<volScalarField, scalar>("alpha");
    const scalarField& Theta
        = patch().lookupPatchField<volScalarField, scalar>("Theta");
    const scalarField& eta
        = patch().lookupPatchField<volScalarField, scalar>("eta");
    const scalarField& delta = patch().deltaCoeffs();

    const vectorField nHat(patch().nf());
    refValue()
        = transform(I - sqr(nHat), vectorField(patch().size(), wallVelocity_));

    const scalarField cf(
        granular::wallFriction(c, form_, specularity_, alpha, Theta)
        / max(eta, VSMALL)
    );
    valueFraction() = cf / (cf + delta);

    partialSlipFvPatchVectorField::updateCoeffs();
}


void
Foam::JohnsonJacksonGranularSlipFvPatchVectorField::write(Ostream& os) const
{
    fvPatchVectorField::write(os);
    os.writeEntry("specularity", specularity_);
    os.writeEntry("wallVelocity", wallVelocity_);
    os.writeEntry("form", granular::wallChiFormNames[form_]);
    writeEntry("value", os);
}
