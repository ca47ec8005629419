"""The calibrated closures (pydriver.theory.calibrated) reduce to KT and MKT in their limits."""

import math

import pytest

from pydriver.theory import calibrated
from pydriver.theory.homogeneous import simple_shear
from pydriver.theory.validation import ParameterError


@pytest.mark.parametrize("phi, e, kstar", [(0.4, 0.7, 2e4), (0.5, 0.9, 1e5), (0.57, 0.95, 1e6), (0.55, 0.99, 1e7)])
def test_tdem_limits_are_kt_and_mkt(phi, e, kstar):
    kt = simple_shear(phi, e, "kt").T_star
    assert calibrated.t_star("tdem", phi, e, kstar, (0.0,)) == pytest.approx(kt, rel=1e-14)
    mkt = simple_shear(phi, e, "mkt", kstar=kstar)
    got = calibrated.t_star("tdem", phi, e, kstar, (1.0,))
    if mkt.steady:
        assert got == pytest.approx(mkt.T_star, rel=1e-12)
    else:
        assert got is None


@pytest.mark.parametrize("phi, e", [(0.4, 0.7), (0.5, 0.9), (0.57, 0.95)])
def test_shear_limits_are_kt_and_mkt_at_fixed_tc(phi, e):
    kt = simple_shear(phi, e, "kt").T_star
    assert calibrated.t_star("shear", phi, e, 1e5, (0.0, 0.0)) == pytest.approx(kt, rel=1e-14)
    mkt = simple_shear(phi, e, "mkt", tau=0.002)
    assert calibrated.t_star("shear", phi, e, 1e5, (0.002, 0.0)) == pytest.approx(mkt.T_star, rel=1e-12)
    # the cooling factor alone divides KT's T* by (1 + c2 (1 - e^2))
    assert calibrated.t_star("shear", phi, e, 1e5, (0.0, 0.5)) == pytest.approx(kt / (1 + 0.5 * (1 - e * e)))


def test_shear_variant_does_not_depend_on_kstar():
    a = calibrated.t_star("shear", 0.55, 0.9, 2e4, (0.002, 0.1))
    assert a == calibrated.t_star("shear", 0.55, 0.9, 1e7, (0.002, 0.1))


def test_runaway_is_none_and_penalty_grows_past_it():
    assert calibrated.t_star("tdem", 0.6, 0.99, 2e4, (1.0,)) is None
    p1 = calibrated.t_star_penalised("tdem", 0.6, 0.99, 2e4, (1.0,))
    p2 = calibrated.t_star_penalised("tdem", 0.6, 0.99, 2e4, (2.0,))
    assert math.isfinite(p1) and p2 > p1 > simple_shear(0.6, 0.99, "kt").T_star


def test_refuses_bad_constants():
    with pytest.raises(ParameterError):
        calibrated.t_star("tdem", 0.5, 0.9, 1e5, (1.0, 2.0))
    with pytest.raises(ParameterError):
        calibrated.t_star("shear", 0.5, 0.9, 1e5, (-0.1, 0.0))
    with pytest.raises(ParameterError):
        calibrated.t_star("nope", 0.5, 0.9, 1e5, (1.0,))  # type: ignore[arg-type]
