/*---------------------------------------------------------------------------*\
Class
    Foam::granular::contactCorrectionModels::calibratedTDEM

Description
    "MKT-calibrated t_DEM" (docs/calibrated-closures.md): K = exp(-2 c1 tau_c),
    the exponential K with the cutoff t_c scaled by c1 = 'tcFactor' (KForm
    calibratedTDEM of model MKT; tau_c the MKT cutoff, t_DEM(kn, e) or 'tc',
    times the collision frequency). c1 = 1 is MKT's exponential, c1 = 0 KT.
    c1 is fitted to the DEM (pydriver/theory/calibrated.py, FITTED), which
    the case writer copies into the dictionary:
        model     MKT;
        KForm     calibratedTDEM;
        tcFactor  c1;               // t_c = c1 t_DEM, c1 >= 0
        kn        [1 0 -2 0 0 0 0] 138.24;

SourceFiles
    calibratedTDEMContactCorrection.C
\*---------------------------------------------------------------------------*/

#ifndef granularcalibratedTDEMContactCorrection_H
#define granularcalibratedTDEMContactCorrection_H

#include "contactCorrectionModel.H"

namespace Foam
{
namespace granular
{
namespace contactCorrectionModels
{

class calibratedTDEM : public contactCorrectionModel
{
    //- t_c over the MKT cutoff (c1)
    scalar tcFactor_;

public:

    TypeName("calibratedTDEM");

    explicit calibratedTDEM(const dictionary& dict);

    scalar tcFactor() const { return tcFactor_; }

    tmp<scalarField> K(const scalarField& tauC) const override;
    tmp<scalarField> dlnKdlnTau(const scalarField& tauC) const override;
};

} // End namespace contactCorrectionModels
} // End namespace granular
} // End namespace Foam

#endif
