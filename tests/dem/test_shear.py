"""Dilute simple shear against the Boltzmann-limit values of docs/model.md section 9.

The exact (Grad/DSMC) and Navier-Stokes values differ by ~12 % at e = 0.9; a correct DEM lies between
them (close to Grad). At phi = 0.02 both are corrected by the same Enskog factor, from the KT formula
of docs/model.md section 5 (NS order), which tends to the section-9 NS values as phi -> 0.
"""

from __future__ import annotations

import math

import pytest

import dem
from dem.scenes import SimpleShear, g0_torquato


def tstar_kt(phi: float, e: float) -> float:
    """Garzo-Dufty NS-order T* of homogeneous shear (docs/model.md sections 2 and 5.1)."""
    chi = g0_torquato(phi)
    cs = 32 * (1 - e) * (1 - 2 * e * e) / (81 - 17 * e + 30 * e * e * (1 - e))
    zeta0 = (5 / 12) * chi * (1 - e * e) * (1 + 3 * cs / 32)
    nueta = chi * (1 - (1 - e) ** 2 / 4) * (1 - cs / 64)
    gam = (128 / (5 * math.pi)) * phi**2 * chi * (1 + e) * (1 - cs / 32)
    etak = (1 - (2 / 5) * (1 + e) * (1 - 3 * e) * phi * chi) / (nueta - zeta0 / 2)
    eta = etak * (1 + (4 / 5) * phi * chi * (1 + e)) + (3 / 5) * gam
    return (5 * math.pi / 1152) * eta / (phi**2 * chi * (1 - e * e) * (1 + 3 * cs / 32))


def dilute_values(e: float) -> tuple[float, float]:
    """phi^2 T* in the Boltzmann limit: (Navier-Stokes, Grad) with a* = gammadot/nu0 (docs/model.md section 9)."""
    zeta = (5 / 12) * (1 - e * e)
    beta = (1 + e) * (3 - e) / 4
    a2_ns = 1.5 * zeta * (beta - zeta / 2)
    a2_grad = 1.5 * zeta * beta**2 / (beta - zeta)  # steady Grad moment equations of uniform shear flow
    c = math.pi / (96 / 5) ** 2  # = 8.522e-3
    return c / a2_ns, c / a2_grad


@pytest.mark.parametrize("e, ns_ref", [(0.7, 3.069e-2), (0.8, 4.140e-2), (0.9, 7.492e-2), (0.95, 0.1428)])
def test_dilute_reference_values(e, ns_ref):
    ns, grad = dilute_values(e)
    assert ns == pytest.approx(ns_ref, rel=2e-3)
    assert grad < ns
    assert tstar_kt(1e-7, e) * 1e-14 == pytest.approx(ns, rel=0.01)  # section 5 -> section 9 as phi -> 0


def test_kt_reference_values():
    assert tstar_kt(0.30, 0.9) == pytest.approx(1.236, rel=1e-3)
    assert tstar_kt(0.49, 0.9) == pytest.approx(0.902, rel=1e-3)
    assert tstar_kt(0.49, 0.95) == pytest.approx(1.831, rel=1e-3)


@pytest.mark.parametrize("e", [0.9, 0.8])
def test_dilute_shear_between_grad_and_navier_stokes(e):
    phi = 0.02
    ns0, grad0 = dilute_values(e)
    enskog = phi**2 * tstar_kt(phi, e) / (1e-14 * tstar_kt(1e-7, e))  # finite-density factor
    ns, grad = ns0 * enskog, grad0 * enskog
    # start between the two; k* = 1e5 makes t_DEM ~1 % of the time between collisions (K ~ 0.98: T* +2 %)
    r = dem.run(
        SimpleShear(
            d=1.0,
            rho=1.0,
            phi=phi,
            e=e,
            particles=400,
            kstar=1e5,
            strain=40.0,
            T0=0.5 * (ns + grad) / phi**2,
            samples=160,
            skin=0.5,
            avg_from=0.25,
            seed=1,
        )
    )
    val, err = phi**2 * r.T_star, phi**2 * r.T_star_err
    # block errors underestimate a little here (T relaxes over ~5 strain units), hence the 3 % margins
    assert grad * 0.97 - 3 * err < val < ns * 1.03 + 3 * err, (val, err, grad, ns)
    # binary collisions: contacts last about t_DEM (a little less for glancing ones), little elastic energy
    assert 0.9 < r.tc_ratio < 1.05
    assert r.elastic_fraction < 0.01
