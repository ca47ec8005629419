"""`pydriver theory simple-shear`: the closures' answer for steady homogeneous simple shear, printed."""

from __future__ import annotations

import json
import math

from pydriver.theory.closures import G0Form, KForm, MuForm
from pydriver.theory.homogeneous import Model, simple_shear

MKT_DEFAULT_KSTAR = 1e5  # the paper's simple-shear stiffness, used when MKT is asked without a contact time


def print_simple_shear(
    phi: float,
    e: float,
    model: Model,
    kstar: float | None,
    tc_gammadot: float | None,
    g0_form: G0Form,
    mu_form: MuForm,
    k_form: KForm,
    as_json: bool,
) -> bool:
    """Print T*, p*, tau*, mu and K (or why there is no steady state); True when a steady state exists."""
    if model == "mkt" and kstar is None and tc_gammadot is None:
        kstar = MKT_DEFAULT_KSTAR
    state = simple_shear(
        phi,
        e,
        model,
        tau=tc_gammadot if model == "mkt" else None,
        kstar=kstar if model == "mkt" else None,
        g0_form=g0_form,
        mu_form=mu_form,
        k_form=k_form,
    )
    if as_json:
        out = state.as_dict()
        out["kstar"] = kstar if model == "mkt" else None
        print(json.dumps({k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in out.items()}))
        return state.steady
    stiffness = f", k* = {kstar:g}" if kstar else (f", gammadot t_c = {state.tau:g}" if model == "mkt" else "")
    print(f"simple shear, {model.upper()}, phi = {state.phi:g}, e = {state.e:g}{stiffness}")
    if state.steady:
        print(f"  T*  = {state.T_star:.6g}   (T/(gammadot d)^2; KT: {state.T_star_kt:.6g})")
        print(f"  p*  = {state.p_star:.6g}   tau* = {state.tau_star:.6g}   mu = {state.mu:.6g}   K = {state.K:.6g}")
    else:
        print(f"  {state.reason}")
    return state.steady
