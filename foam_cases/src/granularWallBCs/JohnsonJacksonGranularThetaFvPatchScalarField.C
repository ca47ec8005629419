#include "JohnsonJacksonGranularThetaFvPatchScalarField.H"
#include "JohnsonJacksonGranularSlipFvPatchVectorField.H"
#include "JohnsonJacksonGranularWall.H"
#include "addToRunTimeSelectionTable.H"
#include "volFields.H"

const Foam::Enum<
    Foam::JohnsonJacksonGranularThetaFvPatchScalarField::fluxFormType>
    Foam::JohnsonJacksonGranularThetaFvPatchScalarField::fluxFormNames({
        {fluxFormType::conductive, "conductive"},
        {fluxFormType::total, "total"},
    });

namespace Foam
{
makePatchTypeField(
    fvPatchScalarField, JohnsonJacksonGranularThetaFvPatchScalarField
);
}


Foam::JohnsonJacksonGranularThetaFvPatchScalarField::
    JohnsonJacksonGranularThetaFvPatchScalarField(
        const fvPatch& p, const DimensionedField<scalar, volMesh>& iF
    )
    : mixedFvPatchScalarField(p, iF),
      specularity_(0),
      restitution_(-1),
      form_(granular::wallChiForm::mfix),
      fluxForm_(fluxFormType::conductive),
      kappaFloored_(0)
{
}


Foam::JohnsonJacksonGranularThetaFvPatchScalarField::
    JohnsonJacksonGranularThetaFvPatchScalarField(
        const fvPatch& p,
        const DimensionedField<scalar, volMesh>& iF,
        const dictionary& dict
    )
    : mixedFvPatchScalarField(p, iF),
      specularity_(granular::checkUnitEntry(
          dict, "specularity", dict.get<scalar>("specularity")
      )),
      restitution_(-1),
      form_(granular::readWallForm(dict)),
      fluxForm_(granular::readEnum(
          fluxFormNames, dict, "fluxForm", fluxFormType::conductive
      )),
      kappaFloored_(0)
{
    if (dict.found("restitution"))
    {
        restitution_ = granular::checkUnitEntry(
            dict, "restitution", dict.get<scalar>("restitution")
        );
    }
    fvPatchScalarField::operator=(scalarField("value", dict, p.size()));
    refValue() = *this;
    refGrad() = 0;
    valueFraction() = 0;
}


Foam::JohnsonJacksonGranularThetaFvPatchScalarField::
    JohnsonJacksonGranularThetaFvPatchScalarField(
        const JohnsonJacksonGranularThetaFvPatchScalarField& ptf,
        const fvPatch& p,
        const DimensionedField<scalar, volMesh>& iF,
        const fvPatchFieldMapper& mapper
    )
    : mixedFvPatchScalarField(ptf, p, iF, mapper),
      specularity_(ptf.specularity_),
      restitution_(ptf.restitution_),
      form_(ptf.form_),
      fluxForm_(ptf.fluxForm_),
      kappaFloored_(0)
{
}


Foam::JohnsonJacksonGranularThetaFvPatchScalarField::
    JohnsonJacksonGranularThetaFvPatchScalarField(
        const JohnsonJacksonGranularThetaFvPatchScalarField& ptf
    )
    : mixedFvPatchScalarField(ptf),
      specularity_(ptf.specularity_),
      restitution_(ptf.restitution_),
      form_(ptf.form_),
      fluxForm_(ptf.fluxForm_),
      kappaFloored_(0)
{
}


Foam::JohnsonJacksonGranularThetaFvPatchScalarField::
    JohnsonJacksonGranularThetaFvPatchScalarField(
        const JohnsonJacksonGranularThetaFvPatchScalarField& ptf,
        const DimensionedField<scalar, volMesh>& iF
    )
    : mixedFvPatchScalarField(ptf, iF),
      specularity_(ptf.specularity_),
      restitution_(ptf.restitution_),
      form_(ptf.form_),
      fluxForm_(ptf.fluxForm_),
      kappaFloored_(0)
{
}


Foam::scalar
Foam::JohnsonJacksonGranularThetaFvPatchScalarField::restitution() const
{
    if (restitution_ >= 0)
    {
        return restitution_;
    }
    return granular::closures::New(db()).e();
}


void
Foam::JohnsonJacksonGranularThetaFvPatchScalarField::wallHeat(
    scalarField& G, scalarField& D
) const
{
    const granular::closures& c = granular::closures::New(db());
    const scalar ew = restitution();
    const scalarField& alpha
        = patch().lookupPatchField<volScalarField, scalar>("alpha");
    const fvPatchVectorField& U
        = patch().lookupPatchField<volVectorField, vector>("U");

    const vectorField nHat(patch().nf());
    vectorField Uw(patch().size(), Zero);
    const JohnsonJacksonGranularSlipFvPatchVectorField* slip
        = dynamic_cast<const JohnsonJacksonGranularSlipFvPatchVectorField*>(&U);
    if (slip)
    {
        Uw = transform(
            I - sqr(nHat), vectorField(patch().size(), slip->wallVelocity())
        );
    }
    else if (U.fixesValue())
    {
        Uw = U;
    }
    const scalarField magSqrUsl(magSqr(transform(I - sqr(nHat), U) - Uw));
    const scalarField& Theta = *this;

    const scalarField Tb(max(Theta, VSMALL));
    G = granular::wallFriction(c, form_, specularity_, alpha, Tb) * magSqrUsl;
    D = granular::wallDissipationCoeff(c, form_, ew, alpha) * pow(Tb, 1.5);
}


void
Foam::JohnsonJacksonGranularThetaFvPatchScalarField::updateCoeffs()
{
    if (updated())
    {
        return;
    }

    const scalarField& kappa
        = patch().lookupPatchField<volScalarField, scalar>("kappa");
    const scalarField& delta = patch().deltaCoeffs();

    scalarField G, D;
    wallHeat(G, D);
    const scalarField& Theta = *this;

    // The conductivity G - D is divided by: kappa, or kappa_eff for total
    scalarField k(kappa);
    kappaFloored_ = 0;
    if (fluxForm_ == fluxFormType::total)
    {
        const scalarField& pb
            = patch().lookupPatchField<volScalarField, scalar>("p");
        const scalarField& db
            = patch().lookupPatchField<volScalarField, scalar>("dpdalpha");
        const scalarField& kpb
            = patch().lookupPatchField<volScalarField, scalar>("kappaPhi");
        forAll(k, facei)
        {
            const scalar kEff = kappa[facei]
                                - kpb[facei] * pb[facei]
                                      / max(Theta[facei], VSMALL) / db[facei];
            if (kEff < 0.1 * kappa[facei])
            {
                ++kappaFloored_;
            }
            k[facei] = max(kEff, 0.1 * kappa[facei]);
        }
    }

    forAll(G, facei)
    {
        const scalar a = D[facei] / max(Theta[facei], VSMALL);
        const scalar kd = max(k[facei], VSMALL) * delta[facei];
        if (a > SMALL * kd)
        {
            refValue()[facei] = G[facei] / a;
            refGrad()[facei] = 0;
            valueFraction()[facei] = a / (a + kd);
        }
        else
        {
            refValue()[facei] = 0;
            refGrad()[facei] = G[facei] / max(k[facei], VSMALL);
            valueFraction()[facei] = 0;
        }
    }

    mixedFvPatchScalarField::updateCoeffs();
}


void
Foam::JohnsonJacksonGranularThetaFvPatchScalarField::write(Ostream& os) const
{
    fvPatchScalarField::write(os);
    os.writeEntry("specularity", specularity_);
    if (restitution_ >= 0)
    {
        os.writeEntry("restitution", restitution_);
    }
    os.writeEntry("form", granular::wallChiFormNames[form_]);
    os.writeEntry("fluxForm", fluxFormNames[fluxForm_]);
    const objectRegistry& obr = db();
    if (obr.foundObject<volScalarField>("p")
        && obr.foundObject<volScalarField>("dpdalpha")
        && obr.foundObject<volScalarField>("kappaPhi"))
    {
        alphaHeatFluxDensity()().writeEntry("alphaHeatFluxDensity", os);
    }
    writeEntry("value", os);
}


Foam::tmp<Foam::scalarField>
Foam::JohnsonJacksonGranularThetaFvPatchScalarField::alphaHeatFluxDensity(
) const
{
    tmp<scalarField> tq(new scalarField(patch().size(), Zero));
    scalarField& q = tq.ref();
    const scalarField& Tb = *this;
    const scalarField dTdn(snGrad());
    const scalarField& pb
        = patch().lookupPatchField<volScalarField, scalar>("p");
    const scalarField& db
        = patch().lookupPatchField<volScalarField, scalar>("dpdalpha");
    const scalarField& kpb
        = patch().lookupPatchField<volScalarField, scalar>("kappaPhi");
    forAll(q, facei)
    {
        const scalar dpdT = pb[facei] / max(Tb[facei], VSMALL);
        q[facei] = -kpb[facei] * dpdT / db[facei] * dTdn[facei];
    }
    return tq;
}


Foam::tmp<Foam::scalarField>
Foam::JohnsonJacksonGranularThetaFvPatchScalarField::alphaHeatFlux() const
{
    return alphaHeatFluxDensity() * patch().magSf();
}


Foam::tmp<Foam::scalarField>
Foam::granular::wallAlphaHeatFlux(const fvPatchScalarField& Theta)
{
    const auto* jj = isA<JohnsonJacksonGranularThetaFvPatchScalarField>(Theta);
    if (jj)
    {
        return jj->alphaHeatFlux();
    }
    return tmp<scalarField>(new scalarField(Theta.size(), Zero));
}


Foam::label
Foam::granular::wallKappaFloored(const fvPatchScalarField& Theta)
{
    const auto* jj = isA<JohnsonJacksonGranularThetaFvPatchScalarField>(Theta);
    return jj ? jj->kappaFloored() : 0;
}
