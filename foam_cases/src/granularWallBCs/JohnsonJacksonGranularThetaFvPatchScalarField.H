/*---------------------------------------------------------------------------*\
Class
    Foam::JohnsonJacksonGranularThetaFvPatchScalarField

Description
    Johnson-Jackson energy condition of the granular temperature at a wall
    (docs/model.md section 6.2): the heat flux into the medium equals G - D,
        G = F |u_sl|^2,  D = (sqrt(3) pi/(4 alpha_c)) (1-e_w^2) rho alpha chi_w Theta^1.5
    fluxForm conductive (default, as MFIX): kappa dTheta/dn = G - D
    fluxForm total: kappa dTheta/dn + kappa_phi dalpha/dn = G - D, i.e.
        kappa_eff dTheta/dn = G - D with dalpha/dn = -(p_T/p_alpha) dTheta/dn
        at uniform pressure, kappa_eff = kappa - kappa_phi p_T/p_alpha
        (floored at kappa/10 as the solver's implicit part is; the faces
        where the floor acts are counted, kappaFloored())
    The grad-alpha heat flux through the wall face, alphaHeatFlux(), is
    kappa_phi dalpha/dn at uniform pressure for both forms; its density
    (W/m^2) is written as the entry alphaHeatFluxDensity (for checking).
    Written as a mixed (Robin) condition with D linearised in Theta:
        refValue = G/a, valueFraction = a/(a + k deltaCoeffs), a = D/Theta,
        k = kappa (conductive) or kappa_eff (total).
    u_sl is taken from the U condition (JohnsonJacksonGranularSlip) of the
    same patch.

Usage
    wall
    {
        type            JohnsonJacksonGranularTheta;
        specularity     0.1;        // Psi in [0, 1]
        restitution     0.9;        // e_wall in [0, 1]; default: e of granularProperties
        form            mfix;       // mfix | paper
        fluxForm        conductive; // conductive | total
        value           uniform 1e-4;
    }
\*---------------------------------------------------------------------------*/

#ifndef JohnsonJacksonGranularThetaFvPatchScalarField_H
#define JohnsonJacksonGranularThetaFvPatchScalarField_H

#include "mixedFvPatchFields.H"
#include "JohnsonJacksonGranularWall.H"

namespace Foam
{

class JohnsonJacksonGranularThetaFvPatchScalarField
    : public mixedFvPatchScalarField
{
public:

    //- What G - D balances: the conductive flux or the total heat flux
    enum class fluxFormType
    {
        conductive,
        total
    };
    static const Enum<fluxFormType> fluxFormNames;

private:

    scalar specularity_;
    scalar restitution_; // negative: e of granularProperties
    granular::wallChiForm form_;
    fluxFormType fluxForm_;
    //- Faces where kappa_eff was floored at the last update (total form)
    label kappaFloored_;

public:

    TypeName("JohnsonJacksonGranularTheta");

    JohnsonJacksonGranularThetaFvPatchScalarField(const fvPatch&, const DimensionedField<scalar, volMesh>&);

    JohnsonJacksonGranularThetaFvPatchScalarField(const fvPatch&, const DimensionedField<scalar, volMesh>&, const dictionary&);

    JohnsonJacksonGranularThetaFvPatchScalarField(const JohnsonJacksonGranularThetaFvPatchScalarField&, const fvPatch&, const DimensionedField<scalar, volMesh>&, const fvPatchFieldMapper&);

    JohnsonJacksonGranularThetaFvPatchScalarField(const JohnsonJacksonGranularThetaFvPatchScalarField&);

    JohnsonJacksonGranularThetaFvPatchScalarField(const JohnsonJacksonGranularThetaFvPatchScalarField&, const DimensionedField<scalar, volMesh>&);

    virtual tmp<fvPatchScalarField> clone() const
    {
        return tmp<fvPatchScalarField>(
            new JohnsonJacksonGranularThetaFvPatchScalarField(*this)
        );
    }

    virtual tmp<fvPatchScalarField>
    clone(const DimensionedField<scalar, volMesh>& iF) const
    {
        return tmp<fvPatchScalarField>(
            new JohnsonJacksonGranularThetaFvPatchScalarField(*this, iF)
        );
    }

    fluxFormType fluxForm() const { return fluxForm_; }
    granular::wallChiForm form() const { return form_; }

    //- The grad-alpha heat flux density at the faces (W/m^2, into the
    //  medium positive as kappa_phi snGrad(alpha)): kappa_phi dalpha/dn at
    //  uniform pressure, dalpha/dn = -(p_T/p_alpha) dTheta/dn, i.e.
    //  -kappa_phi (p/Theta)/(dp/dalpha) snGrad(Theta). Written with the
    //  field as alphaHeatFluxDensity (where p, dpdalpha, kappaPhi exist)
    tmp<scalarField> alphaHeatFluxDensity() const;

    //- The grad-alpha heat flux through the faces (W): the density |Sf|
    tmp<scalarField> alphaHeatFlux() const;

    //- Faces where kappa_eff fell below kappa/10 at the last update
    label kappaFloored() const { return kappaFloored_; }

    //- Wall restitution (e of granularProperties unless given)
    scalar restitution() const;

    //- G and D at the faces (W/m^2), at the current values
    void wallHeat(scalarField& G, scalarField& D) const;

    virtual void updateCoeffs();
    virtual void write(Ostream&) const;
};

namespace granular
{
//- The grad-alpha heat flux through a wall patch of Theta: the
//  Johnson-Jackson condition's alphaHeatFlux(), zero for any other
//  condition (no solid crosses a wall)
tmp<scalarField> wallAlphaHeatFlux(const fvPatchScalarField& Theta);

//- The faces of a wall patch of Theta where the Johnson-Jackson
//  condition floored kappa_eff (0 for any other condition)
label wallKappaFloored(const fvPatchScalarField& Theta);
}

} // End namespace Foam

#endif
