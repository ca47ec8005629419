"""Real materials: a particle size distribution from `fluids.particle_size_distribution`, and whether the
gas between the particles (air at a temperature and pressure, properties from `fluids`) can be ignored.

Size distribution. Given as lognormal or Gates-Gaudin-Schuhman (GGS) by its mass median d50 and a spread,
or as a measured table of cumulative mass fraction passing against d (sieve data). As fluids defines
them, the distributions are mass based (order 3): lognormal with s the standard deviation of ln d; GGS
with the cumulative mass fraction (d/d_max)^m, so d50 = d_max 0.5^(1/m). The continuum, which has one
diameter, takes the Sauter mean d32 = <d^3>/<d^2>: the diameter with the particles' surface per
volume. The DEM draws particles by number, so it samples the number
distribution, q0 ~ q3 / d^3, by inverting its cumulative (integrated from fluids' pdf) at seeded
uniform numbers. What one d cannot represent is reported, not hidden: the spread as the number
coefficient of variation and the span (d90 - d10)/d50, flagged beyond POLYDISPERSE_COV.

Gas. Two numbers at the granular temperature T (m^2/s^2): the Stokes number of a collision,
St = rho_p d v / (9 mu_g) with v = 4 sqrt(T/pi) the mean relative speed of two colliding particles
(the definition behind Legendre et al. 2006's fit e_wet/e_dry = exp(-35/St), used here to say how much
restitution the gas takes); and the ratio of the drag stress n F_D(v_f) d, on fluctuations of
v_f = sqrt(3T) relative to a gas that follows the mean flow (C_D from fluids' drag_sphere), to the
granular pressure p of the closures. The gas matters when either passes its threshold below.
"""

from __future__ import annotations

import csv
import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from pydriver.theory import closures
from pydriver.theory.validation import ParameterError

PSD_FORMS: tuple[str, ...] = ("none", "lognormal", "ggs", "table")
# smallest diameter a DEM sample may hold, over d50: the step goes as d_min^1.5, so 1e-3 d50 already
# needs 3e4 times the steps of d50 alone; a spread reaching below this gives diameters of zero in effect
MIN_DIAMETER_RATIO = 1e-3
# number coefficient of variation above which one d is not taken to describe the packing (the project's
# convention: the DEM's own uniform `polydispersity` reaches 0.29 at its largest, 0.5)
POLYDISPERSE_COV = 0.3
GRID = 4001  # points of the tabulated number cumulative (in ln d); interpolation error << sampling noise
# the gas matters when it takes more than this fraction of the restitution (Legendre: St below 682)
RESTITUTION_LOSS = 0.05
DRAG_RATIO = 0.05  # ... or when the drag stress exceeds this fraction of the granular pressure


# ------------------------------------------------------------------ size distribution
@dataclass(frozen=True)
class SizeDistribution:
    """A scene's particle sizes: the form and its keys, as given."""

    form: str = "none"
    d50: float = 0.0  # mass median diameter, m (lognormal, ggs)
    spread: float = 0.0  # lognormal: s = std of ln d; ggs: exponent m
    table: str = ""  # CSV with columns d (m) and passing (cumulative mass fraction), form = table

    def fluids(self) -> Any:
        """The fluids distribution (mass basis); every bad key is a ParameterError naming it."""
        import fluids.particle_size_distribution as fpsd

        if self.form not in PSD_FORMS or self.form == "none":
            raise ParameterError("psd", self.form, "one of " + ", ".join(PSD_FORMS[1:]) + " (or none)")
        if self.form == "table":
            ds, passing = read_table(self.table)
            return fpsd.ParticleSizeDistribution(ds=list(ds), fractions=list(passing), cdf=True, order=3).interpolated
        if not (math.isfinite(self.d50) and self.d50 > 0):
            raise ParameterError("psd_d50", self.d50, "(0, inf) m, the mass median diameter")
        if self.form == "lognormal":
            if not (math.isfinite(self.spread) and self.spread > 0):
                raise ParameterError("psd_spread", self.spread, "(0, inf): s, the standard deviation of ln d")
            return fpsd.PSDLognormal(d_characteristic=self.d50, s=self.spread)
        # GGS: the number density goes as d^(m-4) and the Sauter mean needs the integral of d^(m-2): at
        # m <= 3 the particles pile up at d -> 0 (infinitely many per unit mass)
        if not (math.isfinite(self.spread) and self.spread > 3.0):
            raise ParameterError(
                "psd_spread",
                self.spread,
                "(3, inf) for ggs: at m <= 3 the number of particles diverges at d -> 0, diameters of zero",
            )
        d_max = self.d50 / 0.5 ** (1.0 / self.spread)
        # fluids evaluates d**(n) at d = 0 for the moments: start a hair above it (no mass there for m > 3)
        return fpsd.PSDGatesGaudinSchuhman(  # type: ignore[no-untyped-call]  # fluids leaves it unannotated
            d_characteristic=d_max, m=self.spread, d_min=d_max * 1e-12
        )

    def support(self) -> tuple[float, float]:
        """An interval of ln d holding all but ~1e-19 of both the mass and the number distribution."""
        if self.form == "lognormal":
            s = self.spread
            return math.log(self.d50) - 3.0 * s * s - 9.0 * s, math.log(self.d50) + 9.0 * s
        if self.form == "ggs":
            d_max = self.d50 / 0.5 ** (1.0 / self.spread)
            # number cumulative (d/d_max)^(m-3): 1e-19 of it lies below d_max 1e-19^(1/(m-3))
            return math.log(d_max) + math.log(1e-19) / (self.spread - 3.0), math.log(d_max)
        ds, passing = read_table(self.table)
        return math.log(ds[0]), math.log(ds[-1])


def read_table(path: str) -> tuple[np.ndarray, np.ndarray]:
    """A measured distribution: rows of d (m) and passing (cumulative mass fraction), from 0 to 1."""
    if not path:
        raise ParameterError("psd_table", path, "a CSV file with columns d (m) and passing (0 to 1) for psd = table")
    try:
        with open(path, newline="") as handle:
            rows = list(csv.DictReader(handle))
    except OSError as exc:
        raise ParameterError("psd_table", path, f"a readable CSV file ({exc.strerror})") from None
    try:
        ds = np.array([float(r["d"]) for r in rows])
        passing = np.array([float(r["passing"]) for r in rows])
    except (KeyError, TypeError, ValueError):
        raise ParameterError("psd_table", path, "a CSV with a header d,passing and numbers below it") from None
    if ds.size < 2 or not np.all(np.isfinite(ds)) or ds[0] <= 0 or np.any(np.diff(ds) <= 0):
        raise ParameterError("psd_table", path, "at least two rows with d > 0 increasing")
    if (
        not np.all(np.isfinite(passing))
        or np.any(np.diff(passing) < 0)
        or passing[0] != 0.0
        or abs(passing[-1] - 1.0) > 1e-6
    ):
        raise ParameterError("psd_table", path, "passing non-decreasing from 0 (the smallest size) to 1")
    return ds, passing


@dataclass(frozen=True)
class SizeSummary:
    """What a run records about its sizes: the distribution's and, for the DEM, the sample's."""

    psd: str
    d50: float  # mass median, m
    d10: float  # mass basis, m
    d90: float
    span: float  # (d90 - d10) / d50
    d32: float  # Sauter mean of the distribution, m: the continuum's d
    number_cov: float  # std/mean of the number distribution
    single_d: bool  # number_cov <= POLYDISPERSE_COV: one d describes the packing
    note: str  # empty, or what one d leaves out
    sample_n: int = 0  # the DEM's particles drawn (0: no sample)
    sample_d32: float = math.nan
    sample_d_min: float = math.nan
    sample_d_max: float = math.nan

    def as_dict(self, prefix: str = "psd_") -> dict[str, Any]:
        return {(k if k == "psd" else prefix + k): v for k, v in asdict(self).items()}


def _number_cumulative(spec: SizeDistribution, dist: Any) -> tuple[np.ndarray, np.ndarray]:
    """ln d on a grid and the number cumulative there, integrated from fluids' mass pdf: q0 dd ~ q3 d^-3 dd."""
    lo, hi = spec.support()
    ln_d = np.linspace(lo, hi, GRID)
    d = np.exp(ln_d)
    q3 = np.array([float(dist.pdf(x)) for x in d])  # fluids' pdf takes scalars
    weight = q3 * d**-2.0  # q0(d) d, the density in ln d, unnormalised
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (weight[1:] + weight[:-1]) * np.diff(ln_d))])
    if not (np.isfinite(cum[-1]) and cum[-1] > 0):
        raise ParameterError("psd_spread", spec.spread, "a spread whose number distribution is finite")
    return ln_d, cum / cum[-1]


def _number_moments(ln_d: np.ndarray, cum: np.ndarray) -> tuple[float, float, float]:
    """Mean, standard deviation and Sauter mean <d^3>/<d^2> of the tabulated number distribution."""
    mid = np.exp(0.5 * (ln_d[1:] + ln_d[:-1]))
    w = np.diff(cum)
    m1, m2, m3 = (float(np.sum(w * mid**k)) for k in (1, 2, 3))
    return m1, math.sqrt(max(m2 - m1 * m1, 0.0)), m3 / m2


def describe(spec: SizeDistribution, sample: np.ndarray | None = None) -> SizeSummary:
    """The distribution's diameters and its spread; with a DEM sample, the sample's too."""
    dist = spec.fluids()
    mean, std, d32 = _number_moments(*_number_cumulative(spec, dist))
    d10, d50, d90 = (float(dist.dn(f)) for f in (0.1, 0.5, 0.9))
    cov = std / mean
    single = cov <= POLYDISPERSE_COV
    note = (
        ""
        if single
        else (
            f"polydisperse beyond one diameter: number CoV {cov:.2f} > {POLYDISPERSE_COV} "
            f"(span {(d90 - d10) / d50:.2f}); the continuum's d32 result leaves out size segregation and the "
            "temperatures of the sizes apart"
        )
    )
    extra: dict[str, Any] = {}
    if sample is not None:
        sample = np.asarray(sample, dtype=float)
        extra = {
            "sample_n": int(sample.size),
            "sample_d32": float(np.sum(sample**3) / np.sum(sample**2)),
            "sample_d_min": float(sample.min()),
            "sample_d_max": float(sample.max()),
        }
    return SizeSummary(spec.form, d50, d10, d90, (d90 - d10) / d50, d32, cov, single, note, **extra)


def sauter_mean(spec: SizeDistribution) -> float:
    """d32 = <d^3>/<d^2>, the continuum's one diameter, by quadrature of fluids' pdf: the same
    distribution the DEM samples (fluids' own mean_size(3, 2) is exact for lognormal and GGS, but for a
    measured table it interpolates the moment integrand through the table's points only)."""
    return _number_moments(*_number_cumulative(spec, spec.fluids()))[2]


def sample_diameters(spec: SizeDistribution, n: int, rng: np.random.Generator) -> np.ndarray:
    """n diameters drawn by number from the distribution with the scene's seeded generator.

    A spread that puts particles below MIN_DIAMETER_RATIO d50 is refused (psd_spread or psd_table named):
    the DEM's step, set by the lightest pair, would collapse."""
    dist = spec.fluids()
    ln_d, cum = _number_cumulative(spec, dist)
    keep = np.concatenate([[True], np.diff(cum) > 0])  # a strictly increasing cumulative to invert
    d: np.ndarray = np.exp(np.interp(rng.random(int(n)), cum[keep], ln_d[keep]))
    d50 = float(dist.dn(0.5))
    if d.size and not float(d.min()) > MIN_DIAMETER_RATIO * d50:
        key, value = ("psd_table", spec.table) if spec.form == "table" else ("psd_spread", spec.spread)
        raise ParameterError(
            key,
            value,
            f"a spread whose {n} particles stay above {MIN_DIAMETER_RATIO:g} d50 "
            f"(one drew d = {float(d.min()):.3g} m, d50 = {d50:.3g} m): diameters of zero "
            "for the DEM's time step",
        )
    return d


# ------------------------------------------------------------------ the interstitial gas
@dataclass(frozen=True)
class GasCheck:
    """Whether the dry-granular assumption holds: air at T_gas, p_gas around particles of d, rho at T."""

    # fmt: off
    gas: str
    T_air: float              # K
    p_air: float              # Pa
    rho_air: float            # kg/m^3 (fluids)
    mu_air: float             # Pa s (fluids)
    d: float                  # m
    rho_p: float              # kg/m^3
    T_granular: float         # granular temperature judged at, m^2/s^2
    stokes: float             # collision Stokes number rho_p d v / (9 mu), v = 4 sqrt(T/pi)
    restitution_kept: float   # e_wet / e_dry = exp(-35/St) (Legendre et al. 2006)
    reynolds: float           # rho_g v_f d / mu, v_f = sqrt(3T)
    drag_to_pressure: float   # n F_D(v_f) d / p
    gas_matters: bool
    message: str
    # fmt: on

    def as_dict(self, prefix: str = "gas_") -> dict[str, Any]:
        return {(k if k.startswith(prefix) or k == "gas" else prefix + k): v for k, v in asdict(self).items()}


def air(T_gas: float, p_gas: float) -> tuple[float, float]:
    """Density and viscosity of air at T_gas (K) and p_gas (Pa), from fluids (ideal gas; Sutherland)."""
    from fluids.atmosphere import ATMOSPHERE_1976

    if not (math.isfinite(T_gas) and T_gas > 0):
        raise ParameterError("gas_T", T_gas, "(0, inf) K")
    if not (math.isfinite(p_gas) and p_gas > 0):
        raise ParameterError("gas_p", p_gas, "(0, inf) Pa")
    return float(ATMOSPHERE_1976.density(T_gas, p_gas)), float(ATMOSPHERE_1976.viscosity(T_gas))


def gas_check(
    d: float, rho_p: float, phi: float, e: float, T: float, T_gas: float = 293.15, p_gas: float = 101325.0
) -> GasCheck:
    """The two numbers and the verdict for particles of diameter d and density rho_p at (phi, T)."""
    from fluids.drag import drag_sphere

    mat = closures.Granular(d=d, rho=rho_p, e=e)
    if not (math.isfinite(T) and T > 0):
        raise ParameterError("T", T, "(0, inf) m^2/s^2, the granular temperature")
    rho_g, mu_g = air(T_gas, p_gas)
    v_coll = 4.0 * math.sqrt(T / math.pi)
    stokes = rho_p * d * v_coll / (9.0 * mu_g)
    kept = math.exp(-35.0 / stokes)
    v_f = math.sqrt(3.0 * T)
    re = rho_g * v_f * d / mu_g
    force = 0.5 * rho_g * float(drag_sphere(max(re, 1e-12))) * math.pi * d * d / 4.0 * v_f**2
    drag_stress = 6.0 * phi / (math.pi * d**3) * force * d
    pressure = float(closures.transport(phi, T, mat).pressure)
    ratio = drag_stress / pressure
    matters = (1.0 - kept) > RESTITUTION_LOSS or ratio > DRAG_RATIO
    verdict = "the gas matters: the dry-granular model does not hold" if matters else "dry granular holds"
    message = (
        f"air at {T_gas:g} K, {p_gas:g} Pa around d = {d:.3g} m, rho = {rho_p:g} kg/m^3 particles: "
        f"collision Stokes number {stokes:.3g} (restitution kept {kept:.3f}), drag/granular pressure "
        f"{ratio:.3g}: {verdict}"
    )
    return GasCheck("air", T_gas, p_gas, rho_g, mu_g, d, rho_p, T, stokes, kept, re, ratio, matters, message)


GAS_WARNING = (
    "the interstitial air matters in some cases (gas_matters = True: collision Stokes number or "
    "drag/granular pressure past its threshold): the dry-granular model does not hold there"
)
AIR = (293.15, 101325.0)  # the default gas state around a run in physical units: air at 20 C and 1 atm


def parse_gas(params: dict[str, Any], default: str = "air") -> tuple[float, float] | None:
    """Take the gas keys (gas, gas_T, gas_p) out of params: the air's (T, p), or None with gas = none."""
    gas = params.pop("gas", default)
    state = (float(params.pop("gas_T", AIR[0])), float(params.pop("gas_p", AIR[1])))
    if gas not in ("air", "none"):
        raise ParameterError("gas", gas, "air or none")
    return state if gas == "air" else None


def gas_outputs(
    d: float, rho: float, phi: float | None, e: float, T: float | None, gas: tuple[float, float] | None
) -> dict[str, Any]:
    """The dry-granular check as output entries (gas_matters, gas_message, ...) at a run's phi and T; no
    verdict, with the reason, for gas = none or a run without a temperature."""
    if gas is None:
        return {
            "gas": "none",
            "gas_matters": None,
            "gas_message": "gas = none: no gas judged (as asked: vacuum, or a scene meant in reduced units)",
        }
    if T is None or phi is None or not (math.isfinite(T) and T > 0 and phi > 0):
        return {"gas_matters": None, "gas_message": "no temperature to judge the gas at"}
    try:
        return gas_check(d, rho, phi, e, T, *gas).as_dict()
    except ParameterError as exc:  # a state outside the closures' range (phi >= 0.636): not judged, said why
        return {"gas_matters": None, "gas_message": f"not judged: {exc}"}
