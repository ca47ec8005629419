"""Size distributions from fluids and the interstitial-gas check, against independent answers: analytic
moments of the lognormal and GGS distributions, fluids' own mean_size(3, 2), textbook air, and the
Stokes-drag limit of the drag ratio by hand with the kinetic-theory pressure."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.stats import norm

from pydriver.theory import material as M
from pydriver.theory.closures import g0
from pydriver.theory.validation import ParameterError


def _ratio_se(d: np.ndarray) -> tuple[float, float]:
    """Sample Sauter mean sum d^3 / sum d^2 and its standard error (delta method for a ratio estimator)."""
    a, b = d**3, d**2
    r = float(a.sum() / b.sum())
    return r, float(((a - r * b) / b.mean()).std() / math.sqrt(d.size))


@pytest.mark.parametrize("s", [0.1, 0.4])
def test_lognormal_sample_has_the_analytic_sauter_mean(s: float) -> None:
    spec = M.SizeDistribution("lognormal", d50=2e-3, spread=s)
    exact = 2e-3 * math.exp(-0.5 * s * s)  # mass median d50: d32 = exp(mu3 - s^2/2)
    assert M.sauter_mean(spec) == pytest.approx(exact, rel=2e-5)
    assert float(spec.fluids().mean_size(3, 2)) == pytest.approx(exact, rel=1e-12)  # fluids agrees
    d = M.sample_diameters(spec, 100_000, np.random.default_rng(7))
    r, se = _ratio_se(d)
    assert abs(r - exact) < 4 * se
    # the sample is drawn by number: its log-mean is ln d50 - 3 s^2 (number median of a mass lognormal)
    assert np.mean(np.log(d)) == pytest.approx(math.log(2e-3) - 3 * s * s, abs=4 * s / math.sqrt(d.size))


def test_ggs_sample_follows_the_number_cumulative() -> None:
    m, d50 = 6.0, 1e-3
    d_max = d50 / 0.5 ** (1 / m)
    spec = M.SizeDistribution("ggs", d50=d50, spread=m)
    assert M.sauter_mean(spec) == pytest.approx(d_max * (m - 1) / m, rel=2e-5)  # integral of the mass pdf
    d = M.sample_diameters(spec, 50_000, np.random.default_rng(3))
    assert d.max() <= d_max * (1 + 1e-9)
    for x in (0.5, 0.8, 0.95):  # number cumulative (d/d_max)^(m-3), binomial error
        p = x ** (m - 3)
        assert abs(np.mean(d < x * d_max) - p) < 4 * math.sqrt(p * (1 - p) / d.size)


def test_measured_table_reproduces_the_distribution_it_was_measured_from(tmp_path: Path) -> None:
    s, d50 = 0.3, 5e-4
    ds = d50 * np.exp(np.linspace(-4 * s, 4 * s, 121))
    passing = norm.cdf(np.log(ds / d50) / s)
    passing = (passing - passing[0]) / (passing[-1] - passing[0])  # the table starts at 0 and ends at 1
    table = tmp_path / "sieve.csv"
    table.write_text("d,passing\n" + "".join(f"{a:.17g},{b:.17g}\n" for a, b in zip(ds, passing)))
    spec = M.SizeDistribution("table", table=str(table))
    assert M.sauter_mean(spec) == pytest.approx(d50 * math.exp(-0.5 * s * s), rel=5e-3)
    assert M.describe(spec).d50 == pytest.approx(d50, rel=1e-3)


def test_sampling_is_seeded() -> None:
    spec = M.SizeDistribution("lognormal", d50=1e-3, spread=0.2)
    a, b = (M.sample_diameters(spec, 500, np.random.default_rng(11)) for _ in range(2))
    c = M.sample_diameters(spec, 500, np.random.default_rng(12))
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_polydispersity_beyond_one_d_is_reported() -> None:
    narrow = M.describe(M.SizeDistribution("lognormal", d50=1e-3, spread=0.1))
    broad = M.describe(M.SizeDistribution("lognormal", d50=1e-3, spread=0.6))
    assert narrow.number_cov == pytest.approx(math.sqrt(math.exp(0.01) - 1), rel=1e-3)  # lognormal CoV
    assert narrow.single_d and not narrow.note
    assert not broad.single_d and "polydisperse" in broad.note
    assert broad.span == pytest.approx(2 * math.sinh(norm.ppf(0.9) * 0.6), rel=1e-6)


@pytest.mark.parametrize(
    "spec, key",
    [
        (M.SizeDistribution("lognormal", d50=-1e-3, spread=0.2), "psd_d50"),
        (M.SizeDistribution("lognormal", d50=1e-3, spread=0.0), "psd_spread"),
        (M.SizeDistribution("ggs", d50=1e-3, spread=2.0), "psd_spread"),  # number diverges at d -> 0
        (M.SizeDistribution("weibull", d50=1e-3, spread=2.0), "psd"),
        (M.SizeDistribution("table", table="/no/such.csv"), "psd_table"),
    ],
)
def test_bad_distribution_is_one_line_naming_the_key(spec: M.SizeDistribution, key: str) -> None:
    with pytest.raises(ParameterError) as info:
        M.sample_diameters(spec, 100, np.random.default_rng(1))
    assert str(info.value).startswith(f"{key} = ") and "\n" not in str(info.value)


def test_spread_reaching_zero_diameters_is_refused() -> None:
    spec = M.SizeDistribution("lognormal", d50=1e-3, spread=1.5)  # number median d50 e^-6.75 ~ 1e-3 d50
    M.describe(spec)  # the distribution itself is fine for the continuum (d32 exists) ...
    with pytest.raises(ParameterError, match="psd_spread = 1.5 .*diameters of zero"):
        M.sample_diameters(spec, 2000, np.random.default_rng(1))  # ... the DEM cannot draw it


def test_air_is_textbook_air() -> None:
    rho, mu = M.air(293.15, 101325.0)
    assert rho == pytest.approx(1.204, rel=3e-3) and mu == pytest.approx(1.81e-5, rel=1e-2)
    rho2, _ = M.air(293.15, 2 * 101325.0)
    assert rho2 == pytest.approx(2 * rho, rel=1e-12)  # ideal gas


def test_stokes_number_and_drag_ratio_by_hand() -> None:
    d, rho_p, phi, e, T = 50e-6, 2500.0, 0.5, 0.9, (0.3 * 50e-6) ** 2
    check = M.gas_check(d, rho_p, phi, e, T)
    rho_g, mu = M.air(293.15, 101325.0)
    v = 4 * math.sqrt(T / math.pi)
    assert check.stokes == pytest.approx(rho_p * d * v / (9 * mu), rel=1e-12)
    assert check.reynolds < 1e-2  # Stokes drag: F = 3 pi mu d v_f
    stress = 6 * phi / (math.pi * d**3) * 3 * math.pi * mu * d * math.sqrt(3 * T) * d
    pressure = rho_p * phi * T * (1 + 2 * (1 + e) * phi * float(g0(phi)))  # KT (Garzo-Dufty) pressure
    assert check.drag_to_pressure == pytest.approx(stress / pressure, rel=2e-2)
    assert check.gas_matters and "gas matters" in check.message


def test_paper_glass_in_air_is_dry_and_fine_powder_is_not() -> None:
    from pydriver.theory.homogeneous import simple_shear

    T_star = simple_shear(0.5, 0.9, "kt").T_star
    glass = M.gas_check(0.008, 2500.0, 0.5, 0.9, T_star * (1.0 * 0.008) ** 2)  # the paper: 8 mm, U/H = 1/s
    powder = M.gas_check(50e-6, 2500.0, 0.5, 0.9, T_star * (1.0 * 50e-6) ** 2)
    assert not glass.gas_matters and glass.stokes > 682
    assert powder.gas_matters and powder.stokes < 10


@pytest.mark.parametrize("kw, key", [({"T_gas": -5.0}, "gas_T"), ({"p_gas": 0.0}, "gas_p")])
def test_bad_gas_state_names_the_key(kw: dict, key: str) -> None:
    with pytest.raises(ParameterError, match=f"^{key} = "):
        M.gas_check(0.008, 2500.0, 0.5, 0.9, 1e-5, **kw)
