"""The C++ Johnson-Jackson wall conditions against pydriver.theory.walls, face by face.

A plane-shear case of two cells (one cell between each wall and mid-height) is run to its steady state; at each
wall face the written values then satisfy the discrete wall conditions, which are checked with the Python wall
functions and closures evaluated at the written face values (alpha_b from alpha's fixedGradient, Theta_b, U_b):

    momentum:  eta_b (U_b - U_c) delta = -F(alpha_b, Theta_b) (U_b - U_wall)         (traction -F u_sl)
    energy:    k_b (Theta_b - Theta_c) delta = G - D,  G = F |U_b - U_wall|^2, D = D(alpha_b, Theta_b)
               with k_b = kappa           for fluxForm conductive (the conductive flux kappa dT/dn alone),
                    k_b = kappa_eff       for fluxForm total (the whole flux kappa dT/dn + kappa_phi dphi/dn at
                    = kappa - kappa_phi (dp/dT)/(dp/dphi)   uniform pressure, as pydriver.theory.plane_shear_bvp)
    grad-alpha heat flux (both forms, the part of the wall flux the solver adds explicitly), as the condition
    writes it (alphaHeatFluxDensity): q_alpha = kappa_phi dphi/dn = -kappa_phi (p/T)/(dp/dphi) (Theta_b - Theta_c) delta

delta = 1/(distance from the cell centre to the face). Both wall forms (mfix: chi_w = g0, paper: eqs. 22-25),
a wall restitution different from e and a specularity other than the default, so that a swapped entry shows.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from pydriver.foam import command as run_cli
from pydriver.foam.read import latest_time, read_internal_field, read_patch_entry
from pydriver.theory import closures as cl
from pydriver.theory import walls

pytestmark = pytest.mark.openfoam

CELLS = 2
E_WALL = 0.8
SPECULARITY = 0.3
# the written state is steady to the solver's tolerance 1e-8 per step; the conditions hold to ~1e-9 there
RTOL = 1e-7


def _dp_dphi(phi: float, T: float, mat: cl.Granular) -> float:
    """dp/dphi at fixed T by a central difference of the Python pressure."""
    h = 1e-6 * phi
    assert not phi - h < cl.PHI_TORQUATO_SWITCH < phi + h
    return float(cl.transport(phi + h, T, mat).pressure - cl.transport(phi - h, T, mat).pressure) / (2.0 * h)


def _kappa_eff(tr: cl.Transport, phi: float, T: float, mat: cl.Granular) -> float:
    """kappa - kappa_phi (dp/dT)/(dp/dphi): dp/dT = p/T exactly."""
    return float(tr.conductivity - tr.phi_conductivity * (tr.pressure / T) / _dp_dphi(phi, T, mat))


# fluxForm total with kappa in place of kappa_eff (the bug of issue 13) misses the condition by 1.8e-4 of max(G, D)
@pytest.mark.parametrize("flux_form", ["conductive", "total"])
@pytest.mark.parametrize("wall_form", ["mfix", "paper"])
def test_wall_conditions_against_python(tmp_path, wall_form, flux_form):
    params = {
        "cells": CELLS,
        "wall_form": wall_form,
        "flux_form": flux_form,
        "e_wall": E_WALL,
        "specularity": SPECULARITY,
    }
    out = run_cli.run_scene("plane-shear", "kt", params, tmp_path / "case", show_progress=False)
    assert out["steady"], out["message"]
    case = Path(out["case"])
    t = latest_time(case)
    mat = cl.Granular(e=0.9)  # the scene's default material (d = 8 mm, rho = 2700, Torquato, gd99)
    H = 0.2
    delta = 2.0 * CELLS / H
    alpha_c = read_internal_field(case, t, "alpha")
    theta_c = read_internal_field(case, t, "Theta")
    u_c = read_internal_field(case, t, "U")[:, 0]
    for patch, cell in (("bottom", 0), ("top", CELLS - 1)):
        # what the files say the condition was given
        assert read_patch_entry(case, t, "Theta", patch, "restitution")[0] == pytest.approx(E_WALL, rel=1e-15)
        assert read_patch_entry(case, t, "Theta", patch, "specularity")[0] == pytest.approx(SPECULARITY, rel=1e-15)
        T_b = float(read_patch_entry(case, t, "Theta", patch, "value")[0])
        U_b = float(read_patch_entry(case, t, "U", patch, "value")[0])
        U_w = float(read_patch_entry(case, t, "U", patch, "wallVelocity")[0])
        phi_b = float(alpha_c[cell] + read_patch_entry(case, t, "alpha", patch, "gradient")[0] / delta)
        T_c, U_c = float(theta_c[cell]), float(u_c[cell])
        tr = cl.transport(phi_b, T_b, mat)
        # the written wall pressure is the closures' p at (alpha_b, Theta_b): alpha_b is read right
        assert float(read_patch_entry(case, t, "p", patch, "value")[0]) == pytest.approx(float(tr.pressure), rel=1e-12)
        slip = U_b - U_w
        F = float(walls.friction_coefficient(phi_b, T_b, mat, SPECULARITY, wall_form))
        G = float(walls.slip_generation(phi_b, T_b, slip, mat, SPECULARITY, wall_form))
        D = float(walls.wall_dissipation(phi_b, T_b, mat, E_WALL, wall_form))
        assert abs(slip) > 1e-3 and min(G, D) > 0.1 * max(G, D)  # both terms of the condition matter here
        traction = float(tr.shear_viscosity) * (U_b - U_c) * delta
        assert traction == pytest.approx(-F * slip, rel=RTOL), f"{patch}: eta dU/dn vs -F u_sl"
        k_b = float(tr.conductivity) if flux_form == "conductive" else _kappa_eff(tr, phi_b, T_b, mat)
        flux_in = k_b * (T_b - T_c) * delta
        assert abs(flux_in - (G - D)) < RTOL * max(G, D), (
            f"{patch}, fluxForm {flux_form}: k dTheta/dn = {flux_in:.10e} but G - D = {G - D:.10e} "
            f"(G {G:.6e}, D {D:.6e}, k = {'kappa' if flux_form == 'conductive' else 'kappa_eff'})"
        )
        # the grad-alpha heat flux through the face, against its closed form at (phi_b, T_b)
        q_alpha = float(read_patch_entry(case, t, "Theta", patch, "alphaHeatFluxDensity")[0])
        dT_dn = (T_b - T_c) * delta
        want = -float(tr.phi_conductivity) * (float(tr.pressure) / T_b) / _dp_dphi(phi_b, T_b, mat) * dT_dn
        assert abs(want) > 1e-3 * abs(flux_in) > 0  # not a vanishing term (1-2 % of the conductive flux here)
        assert q_alpha == pytest.approx(want, rel=RTOL, abs=0), f"{patch}, fluxForm {flux_form}: grad-alpha heat flux"
