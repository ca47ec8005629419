"""Every sentence of the report that judges a claim, computed from numbers passed in.

Each function takes the numbers a verdict rests on and returns the sentence; nothing here is fixed text
about the outcome, so a change of the numbers changes the words (tests/report/test_readings.py feeds
numbers on both sides of every verdict).

Which of two models is closer to the DEM (`closer`): model A is closer than model B exactly when the true
DEM value lies on A's side of their midpoint m = (A + B)/2. The sentence says so only where the measured
DEM value D is more than `SEPARATION_SIGMAS` = 2 of its own sigma from m, sigma_m^2 = sigma_D^2 +
(sigma_A^2 + sigma_B^2)/4 (sigma_D the DEM's judged error, sigma_A and sigma_B the models' own errors: 0
for the algebraic theory, the mesh error for granularFoam's plane shear); otherwise "not told apart". This
is the test of the difference of the two errors, |A - D| - |B - D|, against 2 of its own sigma: where the
models straddle the DEM that difference is 2 (D - m) and its sigma 2 sigma_m, where both lie on one side
it is +-(A - B) and says nothing about D, while the side of m does. (Until 2026-12-24 the report compared
the difference of the errors with 2 sigma_DEM: a 1-sigma test where the models straddle the DEM.) A model
without a steady state (thermal runaway) where the DEM has one is the further of the two; both running
away, or no DEM error bar: "undecided".
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Literal, TypeGuard

# fmt: off
SEPARATION_SIGMAS = 2.0       # a ranking needs the DEM beyond 2 sigma_m of the models' midpoint (closer)
PAPER_FIG1_AGREEMENT = 0.07   # "very similar results up to phi = 0.62, where their difference is 7%"
PAPER_ELASTIC_FRACTION = 0.45  # "larger than 45% at a solid fraction of 0.57"
PAPER_INERTIAL_RATIO = 1.5    # t'_DEM/t_DEM "increases from 1 to 1.5 while flow remains in the inertial regime"
PAPER_DEPARTURE_RATIO = 2.0   # "a significant departure ... when t'_DEM/t_DEM = 2 at a solid fraction of 0.57"
PAPER_MKT_LIMIT_PHI = 0.57    # "close to the DEM results at solid fractions as high as 0.57"
PHI_CORE_TOLERANCE = 0.01     # a core solid fraction "agrees" with the paper's figure within this
DILUTE_PHI = 0.1              # below this the dilute (no Enskog factor) uniform-shear limit applies
# fmt: on

Ranking = Literal["a", "b", "indistinguishable", "undecided"]
Support = Literal["confirmed", "refuted", "partly", "undecided"]


@dataclass(frozen=True)
class Claim:
    """One row of the results page's claim table: the paper's claim, the verdict computed from the stored
    runs, the numbers that decide it, and the verdict's direction (for the summary paragraph)."""

    claim: str  # the paper's claim, as the table states it
    verdict: str  # the verdict words, computed
    evidence: str  # the sentence with the numbers that decide it
    support: Support  # which way the verdict goes
    key: str = ""  # which claim this is (what_this_says finds its sentence's claim by it); "" for others
    numbers: Mapping[str, float] = field(default_factory=dict)  # the figures what_this_says quotes


def _pct(x: float, digits: int = 1) -> str:
    return f"{100 * x:.{digits}f} %"


def _spct(x: float, digits: int = 1) -> str:
    return f"{100 * x:+.{digits}f} %"


def _finite(x: float | None) -> TypeGuard[float]:
    return x is not None and math.isfinite(x)


def closer(
    dem: float | None,
    dem_sigma: float | None,
    a: float | None,
    b: float | None,
    a_sigma: float | None = 0.0,
    b_sigma: float | None = 0.0,
) -> Ranking:
    """Which of two models' values a and b is closer to the DEM's value dem: "a", "b", "indistinguishable"
    or "undecided" (the module docstring gives the rule and why).

    dem_sigma: the DEM's error (judged_error), a_sigma and b_sigma the models' own (None: 0), all in the
    units of the values (absolute, or all relative to the DEM value with dem = 0). a or b None or not
    finite: that model has no steady state (thermal runaway), so the other is closer, where the DEM has a
    value and an error bar. "undecided" when the DEM has no value or no error bar, when both models run
    away, or when a model's own error is not finite."""
    if not _finite(dem) or not _finite(dem_sigma) or dem_sigma < 0:
        return "undecided"
    if not _finite(a) or not _finite(b):  # a runaway: the other is closer; both: undecided
        return "a" if _finite(a) else "b" if _finite(b) else "undecided"
    sa = 0.0 if a_sigma is None else a_sigma
    sb = 0.0 if b_sigma is None else b_sigma
    if not math.isfinite(sa) or not math.isfinite(sb):
        return "undecided"
    mid = 0.5 * (a + b)
    sigma_mid = math.sqrt(dem_sigma**2 + 0.25 * (sa**2 + sb**2))
    off = dem - mid
    if a == b or abs(off) <= SEPARATION_SIGMAS * sigma_mid:
        return "indistinguishable"
    return "a" if (off > 0) == (a > mid) else "b"


def judged_error(stat_err: float | None, steady: bool, drift: float | None) -> float | None:
    """The DEM error a verdict is judged against: a run that passed its steady test, its block error; one
    that did not, the larger of that and its drift across the averaging window (the fitted change, which
    a block error of a drifting series does not contain); None where such a run has no drift measured."""
    if steady:
        return stat_err
    if drift is None or not math.isfinite(drift):
        return None
    return max(abs(drift), stat_err if stat_err is not None and math.isfinite(stat_err) else 0.0)


# ------------------------------------------------------------------ Fig. 1 and Fig. 2 (theory only)
def collision_frequency_reading(ratio_at_062: float, ratio_at_05: float) -> str:
    """Eq. 9 against Kumaran's expression: the paper claims 7 % at phi = 0.62."""
    off = abs(ratio_at_062 - 1.0)
    verdict = "We reproduce that agreement" if off <= PAPER_FIG1_AGREEMENT else "We do not reproduce that agreement"
    return (
        f"The paper says eq. 9 and Kumaran's expression agree to {_pct(PAPER_FIG1_AGREEMENT)} up to phi = 0.62. "
        f"With Torquato's g0, Kumaran's value is {ratio_at_062:.2f} times eq. 9 at phi = 0.62 (a difference of "
        f"{_pct(off)}) and {ratio_at_05:.2f} times at 0.5; at 0.62 it is {ratio_at_062 / 2:.2f} times Enskog's "
        f"rate (twice eq. 9). {verdict}; the paper does not state the scaling of "
        f"its nu*."
    )


def k_forms_reading(max_gap_sqrt_pi: float, max_gap_printed: float, tolerance: float = 0.02) -> str:
    """Fig. 2: eq. 12 against the Luding fit in the two readings of eq. 15 (largest |K_12 - K_13| over tau_c)."""

    def says(gap: float) -> str:
        return f"agree (largest difference {gap:.3f})" if gap <= tolerance else f"differ by up to {gap:.3f} in K"

    return (
        f"Read with x = sqrt(pi) tau_c, eq. 12 and the Luding fit {says(max_gap_sqrt_pi)}; "
        f"read as eq. 15 is printed, x = sqrt(pi tau_c), they {says(max_gap_printed)} (tolerance {tolerance:g})."
    )


# ------------------------------------------------------------------ simple shear (Fig. 4) and regime (Fig. 3)
@dataclass(frozen=True)
class ShearPoint:
    """One DEM point with the models' signed relative deviations of T* from it, (model - DEM)/DEM; None
    where the model has no steady state (thermal runaway). A model whose run failed for another reason is
    named in `failed`: a verdict that needs it is "undecided"."""

    e: float
    phi: float
    kt: float | None
    mkt: float | None
    ekt: float | None
    dem_rel_err: float | None  # the DEM's statistical error of T*, relative
    dem_steady: bool = True  # the DEM run passed its steady test (else its error bar means little)
    dem_drift_rel: float | None = None  # its fitted change across the averaging window, relative
    failed: tuple[str, ...] = ()  # models ("kt", "mkt", "ekt") whose run failed other than by running away


def shear_verdicts(points: Sequence[ShearPoint]) -> str:
    """Per point: MKT closer, KT closer, or not told apart at this run length; then the count."""
    if not points:
        return "No DEM point completed: no comparison."
    counts = {"a": 0, "b": 0, "indistinguishable": 0, "undecided": 0}
    lines = [
        "| DEM point | KT error | MKT error | EKT error | DEM stat. error | verdict |",
        "|---|---|---|---|---|---|",
    ]
    for p in sorted(points, key=lambda p: (p.e, p.phi)):
        r = _shear_rank(p)
        counts[r] += 1
        runaway = [m.upper() for m in ("mkt", "kt") if m not in p.failed and not _finite(getattr(p, m))]
        if r == "undecided":
            verdict = (
                f"{' and '.join(m.upper() for m in p.failed if m in ('kt', 'mkt'))} run failed"
                if {"kt", "mkt"} & set(p.failed)
                else "both have no steady state"
                if len(runaway) == 2
                else "DEM not shown steady"
                if not p.dem_steady
                else "no DEM error bar"
            )
        else:
            verdict = {"a": "MKT closer", "b": "KT closer", "indistinguishable": "not told apart"}[r]
            if runaway:
                verdict += f" ({runaway[0]} has no steady state)"
        err = fmt(judged_error(p.dem_rel_err, p.dem_steady, p.dem_drift_rel))
        if not p.dem_steady and r != "undecided":
            verdict += " (DEM not shown steady: judged against its drift)"
        lines.append(
            f"| e={p.e:g} phi={p.phi:g} | {_signed(p.kt)} | {_signed(p.mkt)} | {_signed(p.ekt)} | {err} | {verdict} |"
        )
    below = [p for p in points if p.phi <= PAPER_MKT_LIMIT_PHI + 1e-9]
    closer_below = sum(_shear_rank(p) == "a" for p in below)
    text = (
        f'Signed relative deviation of T* from the DEM, (model - DEM)/DEM ("-": no steady state); a model is '
        f"called closer only where the DEM lies more than {SEPARATION_SIGMAS:g} sigma from the two models' "
        f"midpoint, on that model's side (sigma: the DEM's error, its block error, or for a run not shown "
        f"steady its drift across the averaging window where that is larger), and a model without a steady "
        f"state is the further one. MKT is closer at {counts['a']} "
        f"point(s), KT at {counts['b']}, the two are not told apart at {counts['indistinguishable']}, and "
        f"{counts['undecided']} cannot be judged. The paper claims MKT is close to the DEM up to phi = "
        f"{PAPER_MKT_LIMIT_PHI}: at phi <= {PAPER_MKT_LIMIT_PHI} MKT is closer than KT at {closer_below} of "
        f"{len(below)} point(s), so the claim is "
        f"{_claim(closer_below, len(below))} by these runs."
    )
    return "\n".join(lines) + "\n\n" + text


def _shear_rank(p: ShearPoint) -> Ranking:
    """closer() of MKT against KT at one point (relative deviations: the DEM at 0), against its judged_error."""
    if {"kt", "mkt"} & set(p.failed):
        return "undecided"
    return closer(0.0, judged_error(p.dem_rel_err, p.dem_steady, p.dem_drift_rel), p.mkt, p.kt)


def _signed(x: float | None) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{x:+.3g}"


def _claim(support: int, total: int) -> str:
    if total == 0:
        return "undecided (no point)"
    if support == total:
        return "supported"
    if support == 0:
        return "not supported"
    return f"partly supported ({support}/{total})"


def fmt(x: object, spec: str = ".3g") -> str:
    """A value as the pages print it: a number in spec, '-' for none or a non-finite number, text as it is."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return format(x, spec) if isinstance(x, (int, float)) else str(x)


def _crossing(phis: Sequence[float], values: Sequence[float], level: float) -> float | None:
    """First phi where values reaches level (linear interpolation between points); None if never."""
    pts = sorted(zip(phis, values))
    for (p0, v0), (p1, v1) in zip(pts, pts[1:]):
        if math.isfinite(v0) and math.isfinite(v1) and v0 < level <= v1:
            return p0 + (level - v0) * (p1 - p0) / (v1 - v0)
    if pts and math.isfinite(pts[0][1]) and pts[0][1] >= level:
        return pts[0][0]
    return None


def regime_reading(points: dict[float, list[tuple[float, float, float | None]]]) -> str:
    """Fig. 3: per e, (phi, t'_DEM/t_DEM, elastic fraction); where the ratio passes 1.5 and 2, and the elastic
    fraction at the point nearest phi = 0.57, against the paper's statements."""
    if not points:
        return "No DEM point completed: no regime reading."
    parts = []
    for e, pts in sorted(points.items()):
        phis = [p[0] for p in pts]
        ratios = [p[1] for p in pts]
        at15 = _crossing(phis, ratios, PAPER_INERTIAL_RATIO)
        at2 = _crossing(phis, ratios, PAPER_DEPARTURE_RATIO)
        near = min(pts, key=lambda p: abs(p[0] - PAPER_MKT_LIMIT_PHI))
        frac = near[2]
        s = (
            f"e = {e:g}: the ratio is {min(ratios):.2f} to {max(ratios):.2f} over phi = {min(phis):g} to "
            f"{max(phis):g}; "
            + (
                f"it passes {PAPER_INERTIAL_RATIO:g} at phi ~ {at15:.3f}"
                if at15 is not None
                else f"it stays below {PAPER_INERTIAL_RATIO:g}"
            )
            + (
                f" and {PAPER_DEPARTURE_RATIO:g} at phi ~ {at2:.3f}"
                if at2 is not None
                else f" and never reaches {PAPER_DEPARTURE_RATIO:g}"
            )
        )
        if frac is not None and math.isfinite(frac):
            more = frac > PAPER_ELASTIC_FRACTION
            s += (
                f"; at phi = {near[0]:g} the elastic share of the energy is {_pct(frac)}, "
                f"{'above' if more else 'not above'} the paper's 45 % at 0.57"
            )
        parts.append(s + ".")
    return (
        "The paper reads t'_DEM/t_DEM from 1 to 1.5 as the inertial regime and 2 (at phi = 0.57, another "
        "study) as the departure from it. " + " ".join(parts)
    )


# ------------------------------------------------------------------ plane shear (Figs. 7-10)
@dataclass(frozen=True)
class Core:
    """The core (y = H/2) of one plane-shear profile."""

    T: float
    phi: float
    T_err: float | None = None  # the DEM's: statistical error of its core T; a continuum's: its mesh error
    steady: bool = True  # the DEM box passed its steady test (else its error bar means little)
    T_drift: float | None = None  # the DEM's core-T change across its averaging window (m^2/s^2)


def core_phi_reading(e: float, paper_phi: float, dem: Core | None) -> str:
    if dem is None:
        return f"e = {e:g}: no DEM run completed."
    agrees = abs(dem.phi - paper_phi) <= PHI_CORE_TOLERANCE
    return (
        f"e = {e:g}: the paper's DEM core reaches phi ~ {paper_phi}; ours {dem.phi:.3f}, "
        f"{'within' if agrees else 'outside'} {PHI_CORE_TOLERANCE:g} of it."
    )


def core_temperature_reading(e: float, dem: Core | None, models: dict[str, Core]) -> str:
    """The paper: KT underpredicts the DEM core temperature, MKT matches (Figs. 7 and 10)."""
    if dem is None or "kt" not in models or "mkt" not in models:
        return f"e = {e:g}: not every run needed for the core-temperature claim completed."
    kt, mkt = models["kt"], models["mkt"]
    has_err = dem.T_err is not None and math.isfinite(dem.T_err)
    sigma = judged_error(dem.T_err if has_err else None, dem.steady, dem.T_drift)
    if sigma is None and (dem.steady or not has_err):
        low = "underpredicts" if kt.T < dem.T else "does not underpredict"
        nearer = abs(mkt.T - dem.T) < abs(kt.T - dem.T)
        judged = (
            f"KT {low} it and MKT is {'closer to' if nearer else 'not closer to'} it than KT, indicative only: "
            f"the DEM profile carries no error bar"
        )
    elif sigma is None:
        judged = "no verdict, since the DEM box is not shown steady by its test and its drift is not measured"
    else:
        kt_err = kt.T_err if kt.T_err is not None and math.isfinite(kt.T_err) else 0.0
        sigma_kt = math.hypot(sigma, kt_err)
        if dem.T - kt.T > SEPARATION_SIGMAS * sigma_kt:
            low = "underpredicts"
        elif kt.T - dem.T > SEPARATION_SIGMAS * sigma_kt:
            low = "overpredicts"
        else:
            low = "is not told apart from"
        r = closer(dem.T, sigma, mkt.T, kt.T, mkt.T_err, kt.T_err)
        said = {
            "a": "closer to it than KT",
            "b": "further from it than KT",
            "indistinguishable": "not told apart from KT",
            "undecided": "not judged",
        }[r]
        judged = f"KT {low} it and MKT is {said} (DEM error {sigma:.2g}"
        judged += (
            ")"
            if dem.steady
            else ": the box is not shown steady by its test, so its drift across the averaging window)"
        )
    best = min(models.items(), key=lambda kv: abs(kv[1].T - dem.T))[0].upper()
    return (
        f"e = {e:g}: DEM core T {dem.T:.3g} m^2/s^2; KT {kt.T:.3g}, MKT {mkt.T:.3g}"
        + "".join(f", {m.upper()} {c.T:.3g}" for m, c in models.items() if m not in ("kt", "mkt"))
        + f": {judged}. Nearest in the core: {best}. The paper claims KT underpredicts and MKT matches."
    )


# ------------------------------------------------------------------ error against run time
def tradeoff_reading(rows: Sequence[dict]) -> str:
    """Rows: model, error, wall_s, dem_wall_s_same_error (None when even the longest DEM run is not that
    accurate). Says where a model is worth its cost and where only the DEM will do."""
    if not rows:
        return "No run completed: no trade-off."
    worth, dem_only = [], []
    for r in rows:
        dem_s = r.get("dem_wall_s_same_error")
        if not r.get("dem_lengths", True):  # the DEM run kept no averaging start (t_avg0): nothing to compare
            worth.append(
                f"{r['model'].upper()} ({r['case']}: error {r['error']:.2g} in {r['wall_s']:.3g} s; the DEM's "
                f"error against run length was not recorded)"
            )
        elif dem_s is not None and math.isfinite(dem_s) and dem_s <= r["wall_s"]:
            dem_only.append(
                f"{r['model'].upper()} ({r['case']}: its error {r['error']:.2g} costs the DEM "
                f"{dem_s:.3g} s, the model {r['wall_s']:.3g} s)"
            )
        else:
            cost = (
                "more than the longest DEM run"
                if dem_s is None or not math.isfinite(dem_s)
                else f"{dem_s:.3g} s of DEM"
            )
            worth.append(
                f"{r['model'].upper()} ({r['case']}: error {r['error']:.2g} in {r['wall_s']:.3g} s against {cost})"
            )
    text = ""
    if worth:
        text += "Worth using for a first answer at its accuracy: " + "; ".join(worth) + ". "
    if dem_only:
        text += "Not worth it, the DEM is as accurate for less: " + "; ".join(dem_only) + ". "
    return text + (
        "A model's error here is its distance from the converged DEM: below that level only the DEM "
        "(or a better model) answers."
    )


# ------------------------------------------------------------------ the validity map and the stiffness scan
def validity_reading(rows: Sequence[dict]) -> str:
    """rows: e, phi, ratio, ratio_low, ratio_high (t_c/t_DEM matching the DEM, range from its error bar), and
    optionally undecided (True: the point has no error bar, so no range)."""
    if not rows:
        return "No DEM point completed: no validity map."
    holds, above, below, cold, undecided = [], [], [], [], []
    for r in sorted(rows, key=lambda r: (r["e"], r["phi"])):
        tag = f"(e = {r['e']:g}, phi = {r['phi']:g})"
        if r.get("undecided"):  # no judged error (not shown steady, no drift stored): no range
            undecided.append(tag)
            continue
        if not math.isfinite(r["ratio"]):
            cold.append(tag)
            continue
        low = r["ratio_low"] if math.isfinite(r["ratio_low"]) else 0.0
        high = r["ratio_high"] if math.isfinite(r["ratio_high"]) else math.inf
        if low <= 1.0 <= high:
            holds.append(tag)
        elif low > 1.0:
            above.append(f"{tag} {r['ratio']:.2g}")
        else:
            below.append(f"{tag} {r['ratio']:.2g}")
    parts = [
        f"t_c = t_DEM lies within the DEM's error at {len(holds)} of {len(rows) - len(undecided)} point(s)"
        + (f": {', '.join(holds)}" if holds else "")
    ]
    if undecided:
        parts.append(
            f"undecided (a run not shown steady, with no drift stored: no error bar) at {', '.join(undecided)}"
        )
    if above:
        parts.append(f"a longer t_c is needed at {', '.join(above)}")
    if below:
        parts.append(f"a shorter t_c is needed at {', '.join(below)}")
    if cold:
        parts.append(f"the DEM is colder than KT, so no t_c >= 0 fits, at {', '.join(cold)}")
    return "; ".join(parts) + "."


def size_effect_reading(rows: Sequence[tuple[int, float, float]]) -> str:
    """rows: (N, T*, error). The largest N is the reference; a difference beyond 2 combined errors is real."""
    if len(rows) < 2:
        return "Fewer than two system sizes completed: no size effect measured."
    rows = sorted(rows)
    n_ref, t_ref, e_ref = rows[-1]
    parts = []
    for n, t, err in rows[:-1]:
        combined = math.hypot(err, e_ref)
        diff = (t - t_ref) / t_ref
        real = math.isfinite(combined) and abs(t - t_ref) > SEPARATION_SIGMAS * combined
        parts.append(
            f"N = {n}: T* {t:.4g} +- {err:.2g}, {diff:+.1%} from N = {n_ref}"
            + (
                " (beyond twice the combined error: a size effect)"
                if real
                else " (within twice the combined error: no size effect resolved)"
            )
        )
    return "System size: " + "; ".join(parts) + "."


def dilute_reading(points: dict[float, tuple[float, float, float]], grad_over_ns: dict[float, float]) -> str:
    """points: e -> (lowest phi, T*_DEM/T*_KT there, its error). The paper says KT matches the DEM at low phi;
    the dilute Grad solution says uniform shear sits below Navier-Stokes (KT's dilute end) by grad_over_ns."""
    if not points:
        return "No DEM point completed: no dilute reading."
    parts = []
    for e, (phi, ratio, err) in sorted(points.items()):
        grad = grad_over_ns[e]
        matches_kt = abs(ratio - 1.0) <= SEPARATION_SIGMAS * err
        matches_grad = abs(ratio - grad) <= SEPARATION_SIGMAS * err
        parts.append(
            f"e = {e:g}, phi = {phi:g}: DEM/KT = {ratio:.3f} +- {err:.2g} "
            f"({'consistent with' if matches_kt else 'not consistent with'} KT; the dilute Grad limit "
            f"{grad:.3f} is {'within' if matches_grad else 'outside'} twice the error"
            + (f"; phi = {phi:g} is not dilute, so the limit is only indicative there)" if phi > DILUTE_PHI else ")")
        )
    return (
        "The paper says KT matches the DEM at low solid fraction. " + "; ".join(parts) + ". Where the DEM "
        "lies below KT by about the Grad correction, the gap is the non-Newtonian nature of uniform shear "
        "(a Burnett-and-beyond effect that no Navier-Stokes-order theory has), not a failure of the DEM."
    )


def stiffness_scan_reading(
    points: Sequence[tuple[float, float, float]], mkt: dict[float, float | None], kt: float
) -> str:
    """points: (k*, DEM T*, error) at one (phi, e); mkt: MKT's T* (t_c = t_DEM) at those k* (None: runaway);
    kt: KT's T* (no k*). MKT rests on T* rising as the particles soften: does the DEM's?"""
    if len(points) < 2:
        return "Fewer than two stiffnesses ran: no stiffness scan reading."
    pts = sorted(points)
    (k_soft, t_soft, e_soft), (k_stiff, t_stiff, e_stiff) = pts[0], pts[-1]
    change = t_soft / t_stiff - 1.0
    err = (t_soft / t_stiff) * math.hypot(e_soft / t_soft, e_stiff / t_stiff)
    m_soft, m_stiff = mkt.get(k_soft), mkt.get(k_stiff)
    m_change = (m_soft / m_stiff - 1.0) if m_soft and m_stiff else None
    if abs(change) <= SEPARATION_SIGMAS * err:
        dem = f"does not change beyond twice its error ({_pct(change)} +- {_pct(err)})"
    else:
        dem = f"{'rises' if change > 0 else 'falls'} by {_pct(abs(change))} +- {_pct(err)} as the particles soften"
    if m_change is None:
        model = "MKT has no steady state at the softest k*"
        same = "cannot be compared"
    else:
        model = f"MKT with t_c = t_DEM rises by {_pct(m_change)}"
        same = (
            "matches the DEM's change within twice its error"
            if abs(m_change - change) <= SEPARATION_SIGMAS * err
            else "is outside twice the error of the DEM's change"
        )
    return f"From k* = {k_stiff:g} down to {k_soft:g}, the DEM's T* {dem}; {model}, which {same}; KT stays at {kt:.4g}."


def stiffness_response_reading(rows: Sequence[dict]) -> str:
    """rows: phi, kstar_a, kstar_b, dem_ratio (+- dem_ratio_err), mkt_ratio: T*(k*_b)/T*(k*_a) at e = 0.9.
    KT has no stiffness; MKT heats as particles soften. Does the DEM's T* respond to k* as MKT's does?"""
    if not rows:
        return "The second stiffness was not run: no stiffness response."
    agree: list[str] = []
    differ: list[str] = []
    for r in rows:
        tag = f"phi = {r['phi']:g}: DEM {r['dem_ratio']:.3f} +- {r['dem_ratio_err']:.2g}, MKT {r['mkt_ratio']:.3f}"
        ok = (
            math.isfinite(r["mkt_ratio"])
            and abs(r["dem_ratio"] - r["mkt_ratio"]) <= SEPARATION_SIGMAS * r["dem_ratio_err"]
        )
        (agree if ok else differ).append(tag)
    head = f"T* at k* = {rows[0]['kstar_b']:g} over T* at k* = {rows[0]['kstar_a']:g} (e = 0.9; KT: exactly 1). "
    text = head + (
        f"MKT's response matches the DEM's within twice its error at {len(agree)} of {len(rows)} solid fraction(s)"
    )
    if agree:
        text += f" ({'; '.join(agree)})"
    if differ:
        text += f"; it does not at {'; '.join(differ)}"
    return text + "."


# ------------------------------------------------------------------ the results page's claims, from the store
# The results page (docs/results.md) renders its claim table from the stored DEM simple-shear runs
# (docs/data/dem-simple-shear.csv, kstar_map.read_store's rows): each claim_* function below takes those rows,
# computes KT, MKT (t_c = t_DEM) and EKT with pydriver.theory, and returns a Claim whose verdict words follow
# from the numbers by the rule its docstring states.

# fmt: off
STORE_PARTICLES = 2000        # the paper's N: the page reads the runs at this size (as the k* map does)
STORE_MIN_STRAIN = 100.0      # and at least this strain after the start
KT_DILUTE_PHI = 0.4           # "KT matches the DEM below phi = 0.4": judged at phi <= this
KT_DENSE_PHI = 0.5            # "KT departs from the DEM above phi = 0.5": judged at phi > this
SOFTNESS_POINT = (0.5, 0.9)   # (phi, e) of the stiffness scan
REFERENCE_KSTAR = 1e5         # the paper's stiffness: the stiffness response is T*(k*)/T*(this)
CONTACT_START_TOLERANCE = 0.05  # "t'/t_DEM rises from 1": within this of 1 at the most dilute point
PHI_MATCH = 1e-9              # two stored solid fractions are the same point within this
# fmt: on

_SUPPORT_WORDS: dict[str, str] = {
    "confirmed": "confirmed",
    "refuted": "refuted",
    "partly": "partly confirmed",
    "undecided": "undecided",
}


def share_support(n_for: int, n_decided: int) -> Support:
    """The verdict of a claim judged point by point: "confirmed" where it holds at every decided point,
    "refuted" where it holds at fewer than a third of them, "partly" in between, "undecided" with none."""
    if n_decided == 0:
        return "undecided"
    if n_for == n_decided:
        return "confirmed"
    if 3 * n_for < n_decided:
        return "refuted"
    return "partly"


def _kfmt(k: float) -> str:
    exp = int(math.floor(math.log10(k)))
    mant = k / 10**exp
    return f"1e{exp}" if abs(mant - 1) < 1e-9 else f"{mant:g}e{exp}"


def _same(a: float, b: float) -> bool:
    return abs(a - b) <= PHI_MATCH * max(1.0, abs(a), abs(b))


def at_paper_size(row: dict) -> bool:
    """Whether a stored run has the paper's size (N = 2000, strain >= 100) and a T*: the runs every reading,
    the k* map and the calibrated fit use."""
    return (
        row.get("particles") == STORE_PARTICLES
        and (row.get("strain") or 0.0) >= STORE_MIN_STRAIN
        and row.get("T_star") is not None
    )


def _longer_or_later(row: dict, than: dict | None) -> bool:
    """Where a point ran more than once: the longest run, then the latest."""
    return than is None or (row["strain"], row.get("date") or "") > (than["strain"], than.get("date") or "")


def best_runs(rows: Sequence[dict]) -> dict[tuple[float, float, float], dict]:
    """One stored run per (k*, e, phi) at the paper's size (at_paper_size): the longest, then the latest."""
    best: dict[tuple[float, float, float], dict] = {}
    for r in rows:
        if not at_paper_size(r):
            continue
        key = (float(r["kstar"]), float(r["e"]), float(r["phi"]))
        if _longer_or_later(r, best.get(key)):
            best[key] = r
    return dict(sorted(best.items()))


def stored_points(rows: Sequence[dict], kstar: float) -> dict[tuple[float, float], dict]:
    """One stored run per (e, phi) at this k*, at the paper's size (best_runs: the k* map's choice)."""
    best: dict[tuple[float, float], dict] = {}
    for (k, e, phi), r in best_runs(rows).items():
        if _same(k, kstar) and _longer_or_later(r, best.get((e, phi))):
            best[(e, phi)] = r
    return dict(sorted(best.items()))


def dem_sigma(row: dict) -> float | None:
    """A stored run's judged error of T* (absolute): its block error if it passed its steady test, else the
    larger of that and its drift trend_rel x T*; None where such a run has no drift stored (or the test's
    outcome is not stored: such a run is not shown steady)."""
    t = float(row["T_star"])
    err = row.get("T_star_err")
    drift = row.get("trend_rel")
    rel = judged_error(None if err is None else err / t, row.get("steady") is True, drift)
    return None if rel is None else rel * t


@functools.lru_cache(maxsize=4096)
def model_T(model: str, phi: float, e: float, kstar: float | None = None) -> float | None:
    """The steady T* of homogeneous simple shear by pydriver.theory (MKT: t_c = t_DEM at this k*); None
    where the model has no steady state (thermal runaway)."""
    from pydriver.theory.homogeneous import simple_shear

    state = simple_shear(phi, e, model, kstar=kstar if model == "mkt" else None)  # type: ignore[arg-type]
    if not state.steady or state.T_star is None or not math.isfinite(state.T_star):
        return None
    return float(state.T_star)


def _dev(model: float | None, dem: float) -> float | None:
    return None if model is None else (model - dem) / dem


def _per_e(status: dict[float, str]) -> tuple[str, Support]:
    """Words and support of a claim judged per e: status e -> "holds", "fails" or "open" (not decided)."""
    holds = [e for e, s in sorted(status.items()) if s == "holds"]
    fails = [e for e, s in sorted(status.items()) if s == "fails"]
    open_ = [e for e, s in sorted(status.items()) if s == "open"]

    def es(v: list[float]) -> str:
        return ", ".join(f"{e:g}" for e in v)

    if not holds and not fails:
        return "undecided" + (f" (no decided point at e = {es(open_)})" if open_ else " (no point)"), "undecided"
    if holds and not fails:
        words, support = ("confirmed at every e" if not open_ else f"confirmed at e = {es(holds)}"), "confirmed"
    elif fails and not holds:
        words, support = ("refuted at every e" if not open_ else f"refuted at e = {es(fails)}"), "refuted"
    else:
        words, support = f"holds at e = {es(holds)}; refuted at e = {es(fails)}", "partly"
    if open_:
        words += f"; undecided at e = {es(open_)}"
    return words, support  # type: ignore[return-value]


# ------------------------------------------------------------------ Fig. 1 and Fig. 2 as claims
def collision_frequency_ratios(phis: Sequence[float] | None = None) -> list[tuple[float, float]]:
    """(phi, Kumaran's nu* / eq. 9's nu*) over phi = 0.3 ... 0.62 (plots.collision_frequency's range), with
    Torquato's g0: eq. 9 is 12 phi g0 / sqrt(pi) (closures.collision_rate at d = T = 1), Kumaran's
    11.039 / (0.64 - phi)."""
    from pydriver.theory.closures import collision_rate

    grid = [0.3 + i * 0.002 for i in range(161)] if phis is None else list(phis)
    return [(phi, 11.039 / (0.64 - phi) / float(collision_rate(phi, 1.0, 1.0))) for phi in grid]


def claim_collision_frequency(ratios: Sequence[tuple[float, float]] | None = None) -> Claim:
    """Fig. 1: eq. 9 and Kumaran's collision rate agree to 7 % up to phi = 0.62. ratios: (phi, Kumaran / eq. 9)
    (default collision_frequency_ratios()). Confirmed where |ratio - 1| <= 7 % at every phi of the range,
    partly where at some, refuted where at none."""
    pts = sorted(collision_frequency_ratios() if ratios is None else ratios)
    claim = "Eq. 9 and Kumaran's collision rate agree to 7 % up to phi = 0.62 (Fig. 1)"
    if not pts:
        return Claim(claim, "undecided", "No ratio computed.", "undecided", key="collision_frequency")
    inside = [p for p, r in pts if abs(r - 1.0) <= PAPER_FIG1_AGREEMENT]
    support: Support = "confirmed" if len(inside) == len(pts) else "partly" if inside else "refuted"
    top = pts[-1]
    at05 = min(pts, key=lambda pr: abs(pr[0] - 0.5))
    worst = max(pts, key=lambda pr: abs(pr[1] - 1.0))
    verdict = {
        "confirmed": f"confirmed (within {_pct(PAPER_FIG1_AGREEMENT)} at every phi from {pts[0][0]:g} to {top[0]:g})",
        "refuted": f"refuted (outside {_pct(PAPER_FIG1_AGREEMENT)} at every phi from {pts[0][0]:g} to {top[0]:g})",
        "partly": f"partly (within {_pct(PAPER_FIG1_AGREEMENT)} at {len(inside)} of {len(pts)} phi, from "
        f"{min(inside, default=0.0):g} to {max(inside, default=0.0):g})",
    }[support]
    evidence = (
        f"Kumaran / eq. 9 = {top[1]:.2f} at phi = {top[0]:g} and {at05[1]:.2f} at {at05[0]:g}, with Torquato's g0 "
        f"(the largest difference {_pct(abs(worst[1] - 1.0))}, at phi = {worst[0]:.3g}). At {top[0]:g} Kumaran's "
        f"rate is {top[1] / 2:.2f}x Enskog's (twice eq. 9). The paper's scaling of nu* is not stated."
    )
    numbers = {"ratio_top": top[1], "phi_top": top[0], "ratio_at_05": at05[1], "n_within": float(len(inside))}
    return Claim(claim, verdict, evidence, support, key="collision_frequency", numbers=numbers)


def k_forms_gaps() -> tuple[float, float]:
    """The largest |K_eq12 - K_Luding| over tau_c in [0, 1] (201 points, as plots.k_forms), read with
    x = sqrt(pi) tau_c and as eq. 15 is printed, x = sqrt(pi tau_c)."""
    from pydriver.theory.closures import k_of_tau

    taus = [i / 200 for i in range(201)]
    exp = [float(k_of_tau(t, "exponential")) for t in taus]
    gaps = [max(abs(float(k_of_tau(t, form)) - k) for t, k in zip(taus, exp)) for form in ("luding", "luding-printed")]
    return gaps[0], gaps[1]


def claim_k_forms(gaps: tuple[float, float] | None = None, tolerance: float = 0.02) -> Claim:
    """Fig. 2: eq. 12, K = exp(-2 tau_c), fits Luding's K. gaps: (sqrt(pi) tau_c reading, printed reading),
    default k_forms_gaps(). Confirmed where both readings agree within the tolerance, partly where one does,
    refuted where neither does."""
    g_sqrt, g_printed = k_forms_gaps() if gaps is None else gaps
    agree = [g <= tolerance for g in (g_sqrt, g_printed)]
    support: Support = "confirmed" if all(agree) else "partly" if any(agree) else "refuted"
    which = "x = sqrt(pi) tau_c" if agree[0] else "x = sqrt(pi tau_c)"
    verdict = {
        "confirmed": f"confirmed in both readings of eq. 15 (tolerance {tolerance:g} in K)",
        "partly": f"confirmed only when eq. 15 is read with {which} (tolerance {tolerance:g} in K)",
        "refuted": f"refuted in both readings of eq. 15 at the tolerance {tolerance:g} in K",
    }[support]
    evidence = k_forms_reading(g_sqrt, g_printed, tolerance) + " Largest gaps over tau_c in [0, 1]."
    return Claim(
        "Eq. 12, K = exp(-2 tau_c), fits Luding's K (Fig. 2)",
        verdict,
        evidence,
        support,
        key="k_forms",
        numbers={"gap_sqrt_pi": g_sqrt, "gap_printed": g_printed},
    )


# ------------------------------------------------------------------ simple shear against KT and MKT
@dataclass(frozen=True)
class StoredPoint:
    """One stored DEM point with the three models' steady T* (None: no steady state)."""

    kstar: float
    e: float
    phi: float
    T: float
    sigma: float | None  # dem_sigma: the judged error, absolute; None: not decided
    steady: bool
    kt: float | None
    mkt: float | None
    ekt: float | None
    row: dict

    @property
    def kt_dev(self) -> float | None:
        return _dev(self.kt, self.T)

    @property
    def mkt_dev(self) -> float | None:
        return _dev(self.mkt, self.T)

    def within(self, model: float | None) -> bool | None:
        """model within 2 sigma of the DEM (None: no judged error; a runaway never is)."""
        if self.sigma is None:
            return None
        return model is not None and abs(model - self.T) <= SEPARATION_SIGMAS * self.sigma


def judged_points(rows: Sequence[dict], kstar: float = REFERENCE_KSTAR) -> list[StoredPoint]:
    """The stored points at this k* (stored_points), each with its judged error and KT, MKT, EKT."""
    out = []
    for (e, phi), r in stored_points(rows, kstar).items():
        out.append(
            StoredPoint(
                kstar,
                e,
                phi,
                float(r["T_star"]),
                dem_sigma(r),
                r.get("steady") is True,
                model_T("kt", phi, e),
                model_T("mkt", phi, e, kstar),
                model_T("ekt", phi, e),
                r,
            )
        )
    return out


def _tag(p: StoredPoint) -> str:
    return f"({p.e:g}, {p.phi:g})"


def claim_kt_dilute(rows: Sequence[dict], kstar: float = REFERENCE_KSTAR) -> Claim:
    """KT matches the DEM below phi = 0.4: at each e, every stored point with phi <= 0.4 that has a judged
    error (dem_sigma; the others are undecided), KT within 2 sigma of the DEM. An e holds where KT is within
    at every decided point, fails where it is outside at one, is undecided without a decided point; the
    claim is confirmed where every e holds, refuted where none does, partly otherwise (_per_e). The verdict
    quotes the largest |KT/DEM - 1| per e over the decided points (numbers "max_abs_dev@<e>"); the evidence
    adds the undecided points and, as context, the Grad-order dilute limit T_Grad/T_NS of uniform shear
    against DEM/KT at the lowest phi (KT's dilute end is the Navier-Stokes value)."""
    from pydriver.theory.dilute_usf import grad_over_navier_stokes

    claim = f"KT matches the DEM below phi = {KT_DILUTE_PHI:g}"
    pts = [p for p in judged_points(rows, kstar) if p.phi <= KT_DILUTE_PHI + PHI_MATCH and p.kt is not None]
    if not pts:
        return Claim(claim, "undecided (no stored point)", "No DEM point at phi <= 0.4.", "undecided", "kt_dilute")
    status: dict[float, str] = {}
    parts: list[str] = []
    largest: list[str] = []
    grad_parts: list[str] = []
    numbers: dict[str, float] = {}
    decided_all = [p for p in pts if p.sigma is not None]
    for e in sorted({p.e for p in pts}):
        col = [p for p in pts if p.e == e]
        decided = [p for p in col if p.sigma is not None]
        outside = [p for p in decided if not p.within(p.kt)]
        status[e] = "open" if not decided else "fails" if outside else "holds"
        if decided:
            worst = max(decided, key=lambda p: abs(p.kt_dev or 0.0))
            dev = worst.kt_dev or 0.0
            assert worst.sigma is not None
            numbers[f"max_abs_dev@{e:g}"] = abs(dev)
            largest.append(f"{_pct(abs(dev))} at e = {e:g}")
            parts.append(
                f"e = {e:g}: KT outside 2 sigma at {len(outside)} of {len(decided)} decided point(s), the largest "
                f"{_spct(dev)} at phi = {worst.phi:g} ({abs(dev) * worst.T / worst.sigma:.1f} sigma)"
            )
        open_ = [p for p in col if p.sigma is None]
        if open_:
            parts.append(
                f"e = {e:g}, undecided (not shown steady, no drift stored): "
                + ", ".join(f"phi = {p.phi:g} ({_spct(p.kt_dev or 0.0)})" for p in open_)
            )
        low = min(col, key=lambda p: p.phi)
        if low.kt:
            grad_parts.append(
                f"{float(grad_over_navier_stokes(e)):.2f} against {low.T / low.kt:.2f} (e = {e:g}, phi = {low.phi:g})"
            )
    words, support = _per_e(status)
    if largest:
        words += " (the largest |KT/DEM - 1| over the decided points: " + ", ".join(largest) + ")"
    worst_all = max(decided_all or pts, key=lambda p: abs(p.kt_dev or 0.0))
    numbers.update(
        worst_dev=worst_all.kt_dev or 0.0,
        worst_e=worst_all.e,
        worst_phi=worst_all.phi,
        n_hot=float(sum((p.kt_dev or 0.0) > 0 for p in pts)),
        n_points=float(len(pts)),
        n_e_holds=float(sum(v == "holds" for v in status.values())),
        n_e_decided=float(sum(v != "open" for v in status.values())),
    )
    evidence = (
        f"(KT - DEM)/DEM at phi <= {KT_DILUTE_PHI:g} against 2 sigma of the DEM (judged): "
        + "; ".join(parts)
        + f". KT is above the DEM at {int(numbers['n_hot'])} of {len(pts)} point(s). The dilute Grad-order limit "
        "of uniform shear, T_Grad/T_NS, against DEM/KT at the lowest phi: "
        + ", ".join(grad_parts)
        + " (KT's dilute end is the Navier-Stokes value)."
    )
    return Claim(claim, words, evidence, support, "kt_dilute", numbers)


def claim_kt_dense(rows: Sequence[dict], kstar: float = REFERENCE_KSTAR) -> Claim:
    """KT departs from the DEM above phi = 0.5, most at high e. Two parts: (a) per e, KT outside 2 sigma of
    the DEM at every decided point with phi > 0.5 (an e "holds", "fails" or is undecided, as in _per_e);
    (b) at each phi > 0.5 stored at every e, |KT/DEM - 1| is largest at the highest e. Confirmed where (a)
    holds at every e and (b) at every such phi; refuted where (a) holds at no e; partly otherwise."""
    claim = f"KT departs from the DEM above phi = {KT_DENSE_PHI:g}, most at high e"
    pts = [p for p in judged_points(rows, kstar) if p.phi > KT_DENSE_PHI + PHI_MATCH and p.kt is not None]
    if not pts:
        return Claim(
            claim, "undecided (no stored point)", "No DEM point above that solid fraction.", "undecided", "kt_dense"
        )
    es = sorted({p.e for p in pts})
    status: dict[float, str] = {}
    for e in es:
        decided = [p for p in pts if p.e == e and p.sigma is not None]
        status[e] = "open" if not decided else "holds" if all(not p.within(p.kt) for p in decided) else "fails"
    words_a, support_a = _per_e(status)
    by_phi: dict[float, dict[float, StoredPoint]] = {}
    for p in pts:
        by_phi.setdefault(p.phi, {})[p.e] = p
    most, parts = [], []
    for phi, at in sorted(by_phi.items()):
        devs = ", ".join(f"{_pct(abs(at[e].kt_dev or 0.0), 0)} (e = {e:g})" for e in sorted(at))
        parts.append(f"phi = {phi:g}: {devs}")
        if len(at) == len(es):
            top = max(at.values(), key=lambda p: abs(p.kt_dev or 0.0))
            most.append((phi, top.e))
    at_high = [phi for phi, e in most if e == es[-1]]
    if support_a == "refuted":
        support: Support = "refuted"
    elif support_a == "confirmed" and most and len(at_high) == len(most):
        support = "confirmed"
    elif support_a == "undecided":
        support = "undecided"
    else:
        support = "partly"
    not_high = [(phi, e) for phi, e in most if e != es[-1]]
    if not most:
        b_words = "not compared across e (no phi above 0.5 stored at every e)"
    else:
        b_words = (
            f"largest at the highest e ({es[-1]:g}) at phi = {', '.join(f'{phi:g}' for phi in at_high)}"
            if at_high
            else f"largest at the highest e ({es[-1]:g}) at no phi"
        ) + "".join(f"; at e = {e:g} at phi = {phi:g}" for phi, e in not_high)
    fails_e = [e for e in es if status[e] == "fails"]
    holds_e = [e for e in es if status[e] == "holds"]
    where = (
        "at every e"
        if len(holds_e) == len(es)
        else "at no e"
        if not holds_e
        else f"at e = {', '.join(f'{e:g}' for e in holds_e)}"
    ) + (f" (not at e = {', '.join(f'{e:g}' for e in fails_e)})" if fails_e and holds_e else "")
    verdict = (
        f"{_SUPPORT_WORDS[support]}: KT departs beyond 2 sigma at every point above phi = {KT_DENSE_PHI:g} "
        f"{where}; the departure is {b_words}"
    )
    cold = sum((p.kt_dev or 0.0) < 0 for p in pts)
    bars = [2 * p.sigma / p.T for p in pts if p.sigma is not None]
    evidence = (
        f"|KT/DEM - 1| above phi = {KT_DENSE_PHI:g}: "
        + "; ".join(parts)
        + f". KT is below the DEM (too cold) at {cold} of {len(pts)} point(s)"
        + (f"; 2 sigma of the DEM is {_pct(min(bars))} to {_pct(max(bars))} there." if bars else ".")
    )
    numbers = {
        "n_cold": float(cold),
        "n_points": float(len(pts)),
        "n_phi_most_at_high_e": float(len(at_high)),
        "n_phi_compared": float(len(most)),
        "highest_e": es[-1],
        "n_e_depart": float(sum(v == "holds" for v in status.values())),
        "n_e_decided": float(sum(v != "open" for v in status.values())),
    }
    return Claim(claim, verdict, evidence, support, "kt_dense", numbers)


def claim_mkt_dense(rows: Sequence[dict], kstar: float = REFERENCE_KSTAR) -> Claim:
    """MKT with t_c = t_DEM matches the DEM up to phi = 0.57: at every stored point with phi <= 0.57, MKT
    against KT by closer() with the DEM's judged error: "MKT closer", "KT closer", "not told apart",
    "undecided" (no judged error), and "MKT runs away" (no steady state where the DEM has one: counts
    against MKT). Decided: every point but the undecided. The verdict is share_support(MKT closer, decided):
    confirmed where MKT is closer at every decided point, refuted where at fewer than a third, partly
    otherwise. How far MKT overshoots, and where it runs away above 0.57 too, is stated beside it."""
    claim = f"MKT with t_c = t_DEM matches the DEM up to phi = {PAPER_MKT_LIMIT_PHI:g}"
    everything = judged_points(rows, kstar)
    pts = [p for p in everything if p.phi <= PAPER_MKT_LIMIT_PHI + PHI_MATCH]
    groups: dict[str, list[StoredPoint]] = {k: [] for k in ("mkt", "kt", "tie", "undecided", "runaway")}
    for p in pts:
        r = closer(p.T, p.sigma, p.mkt, p.kt)
        kind = (
            "undecided"
            if r == "undecided"
            else "runaway"
            if p.mkt is None
            else {"a": "mkt", "b": "kt", "indistinguishable": "tie"}[r]
        )
        groups[kind].append(p)
    decided = len(pts) - len(groups["undecided"])
    support = share_support(len(groups["mkt"]), decided)
    verdict = (
        f"{_SUPPORT_WORDS[support]} at k* = {_kfmt(kstar)} (MKT closer at {len(groups['mkt'])} of {decided} decided "
        f"point(s))"
    )

    def listed(v: list[StoredPoint]) -> str:
        return f": {', '.join(_tag(p) for p in v)}" if v else ""

    finite = [p for p in pts if p.mkt is not None]
    over = max(finite, key=lambda p: p.mkt_dev or 0.0) if finite else None
    runaway_all = [p for p in everything if p.mkt is None and p.kt is not None]
    # EKT, the paper's alternative, closest of the three: closer than KT and than MKT (the k* map's "EKT closest")
    ekt_best = [
        p
        for p in pts
        if p.ekt is not None and closer(p.T, p.sigma, p.ekt, p.kt) == "a" and closer(p.T, p.sigma, p.ekt, p.mkt) == "a"
    ]
    evidence = (
        f"By the 2-sigma rule (closer, DEM sigma judged), at the {len(pts)} point(s) with phi <= "
        f"{PAPER_MKT_LIMIT_PHI:g}: MKT is closer than KT at {len(groups['mkt'])}{listed(groups['mkt'])}; KT at "
        f"{len(groups['kt'])}; not told apart at {len(groups['tie'])}{listed(groups['tie'])}; MKT runs away at "
        f"{len(groups['runaway'])}{listed(groups['runaway'])}; undecided (a run not shown steady, no drift "
        f"stored) at {len(groups['undecided'])}{listed(groups['undecided'])}. MKT is within 2 sigma of the DEM at "
        f"{sum(p.within(p.mkt) is True for p in pts)}."
        + (f" Its largest excess: {_spct(over.mkt_dev, 0)} at {_tag(over)}." if over and over.mkt_dev else "")
        + (
            f" Over every phi, MKT has no steady state at {len(runaway_all)} point(s){listed(runaway_all)}."
            if runaway_all
            else ""
        )
        + f" EKT is closer than both at {len(ekt_best)}"
        + (
            ": " + ", ".join(f"{_tag(p)} ({_spct(_dev(p.ekt, p.T) or 0.0)})" for p in ekt_best) + "."
            if ekt_best
            else "."
        )
    )
    numbers = {
        "n_mkt": float(len(groups["mkt"])),
        "n_kt": float(len(groups["kt"])),
        "n_tie": float(len(groups["tie"])),
        "n_undecided": float(len(groups["undecided"])),
        "n_runaway": float(len(groups["runaway"])),
        "n_decided": float(decided),
        "n_runaway_all": float(len(runaway_all)),
        "n_runaway_dem_steady": float(sum(p.steady for p in runaway_all)),
        "kstar": kstar,
        "n_ekt_closest": float(len(ekt_best)),
    }
    if over is not None and over.mkt_dev is not None:
        numbers.update(max_excess=over.mkt_dev, max_excess_e=over.e, max_excess_phi=over.phi)
    return Claim(claim, verdict, evidence, support, "mkt_dense", numbers)


# ------------------------------------------------------------------ stiffness
def _ratio_err(a: float, sa: float | None, b: float, sb: float | None) -> float | None:
    """The error of a / b from the two judged errors (independent runs); None where either has none."""
    if sa is None or sb is None:
        return None
    return (a / b) * math.hypot(sa / a, sb / b)


def claim_softness(rows: Sequence[dict], phi: float = SOFTNESS_POINT[0], e: float = SOFTNESS_POINT[1]) -> Claim:
    """MKT's softness correction: T* rises as particles soften, at (phi, e) over every stored k*. The DEM's
    rise is T*(softest)/T*(stiffest) - 1 between the softest and the stiffest k* that have a judged error,
    with the error of that ratio; MKT's (t_c = t_DEM) over the same two k*. Refuted where the DEM does not
    rise beyond 2 sigma (or falls); partly where it rises but MKT's rise is outside 2 sigma of the DEM's
    (the direction holds, the size does not); confirmed where MKT's rise is within 2 sigma of the DEM's;
    undecided with fewer than two k* with a judged error, or MKT without a steady state at one of them."""
    claim = "MKT's softness correction: T* rises as particles soften"
    at: list[tuple[float, dict]] = []
    for k in sorted({float(r["kstar"]) for r in rows if r.get("kstar") is not None}):
        got = stored_points(rows, k).get((e, phi)) or next(
            (r for (ee, pp), r in stored_points(rows, k).items() if _same(ee, e) and _same(pp, phi)), None
        )
        if got is not None:
            at.append((k, got))
    listed = []
    for k, r in at:
        s = dem_sigma(r)
        m = model_T("mkt", phi, e, k)
        listed.append(
            f"{float(r['T_star']):.4g} +- "
            + (f"{s:.2g}" if s is not None else f"{r.get('T_star_err') or math.nan:.2g} (block error; not judged)")
            + f" (k* = {_kfmt(k)}; MKT {'runaway' if m is None else format(m, '.3g')})"
        )
    judged = [(k, r) for k, r in at if dem_sigma(r) is not None]
    kt = model_T("kt", phi, e)
    head = f"At phi = {phi:g}, e = {e:g}, DEM T* against k*: " + ", ".join(listed) + "."
    tail = f" KT gives {kt:.3g} at every k*." if kt is not None else ""
    if len(judged) < 2:
        return Claim(claim, "undecided (fewer than two k* with a judged error)", head + tail, "undecided", "softness")
    (k_soft, r_soft), (k_stiff, r_stiff) = judged[0], judged[-1]
    t_soft, t_stiff = float(r_soft["T_star"]), float(r_stiff["T_star"])
    rise = t_soft / t_stiff - 1.0
    err = _ratio_err(t_soft, dem_sigma(r_soft), t_stiff, dem_sigma(r_stiff))
    assert err is not None
    m_soft, m_stiff = model_T("mkt", phi, e, k_soft), model_T("mkt", phi, e, k_stiff)
    m_rise = None if m_soft is None or m_stiff is None else m_soft / m_stiff - 1.0
    rises = rise > SEPARATION_SIGMAS * err
    size = f"{_kfmt(k_stiff)} down to {_kfmt(k_soft)}"
    dem_words = (
        f"the DEM's T* rises by {_pct(rise)} +- {_pct(err)} from k* = {size}"
        if rises
        else f"the DEM's T* changes by {_spct(rise)} +- {_pct(err)} from k* = {size}, "
        + ("a fall" if rise < -SEPARATION_SIGMAS * err else "within 2 sigma of no change")
    )
    if m_rise is None:
        support: Support = "undecided"
        verdict = f"undecided: MKT has no steady state at k* = {_kfmt(k_soft if m_soft is None else k_stiff)}"
    elif not rises:
        support, verdict = "refuted", f"refuted at phi = {phi:g}, e = {e:g}: {dem_words}"
    elif abs(m_rise - rise) <= SEPARATION_SIGMAS * err:
        support, verdict = (
            "confirmed",
            f"confirmed at phi = {phi:g}, e = {e:g}: MKT's rise is within 2 sigma of the DEM's",
        )
    else:
        support = "partly"
        verdict = (
            f"partly: the DEM's T* rises, by {'less' if m_rise > rise else 'more'} than MKT's (refuted in size at "
            f"phi = {phi:g}, e = {e:g})"
        )
    evidence = (
        head
        + f" {dem_words[0].upper()}{dem_words[1:]}"
        + (
            f"; MKT with t_c = t_DEM {'rises' if m_rise >= 0 else 'falls'} by {_pct(abs(m_rise))}."
            if m_rise is not None
            else "."
        )
        + tail
    )
    numbers = {"dem_rise": rise, "dem_rise_err": err, "kstar_soft": k_soft, "kstar_stiff": k_stiff, "phi": phi, "e": e}
    if m_rise is not None:
        numbers["mkt_rise"] = m_rise
    return Claim(claim, verdict, evidence, support, "softness", numbers)


def claim_stiffness_response(
    rows: Sequence[dict], kstars: Sequence[float] = (2e4, 1e6), reference: float = REFERENCE_KSTAR
) -> Claim:
    """MKT's response to stiffness over phi: at every (e, phi) stored at the reference k* and at another k*
    of kstars, T*(k*)/T*(reference) for the DEM (its error from the two judged errors) and for MKT; MKT's
    response matches where it is within 2 sigma of the DEM's (an MKT without a steady state at either k*
    does not). Decided: the pairs whose DEM ratio has an error. share_support(matching, decided): confirmed
    at every decided pair, refuted at fewer than a third, partly otherwise. KT's response is exactly 1;
    how often the DEM's differs from 1 beyond 2 sigma is stated beside it."""
    claim = "MKT's response to stiffness: T*(k*)/T*(1e5) over phi, DEM against MKT"
    ref = stored_points(rows, reference)
    match: list[str] = []
    differ: list[str] = []
    undecided: list[str] = []
    dem_moves = 0
    lines = []
    for k in kstars:
        other = stored_points(rows, k)
        for e in sorted({ee for ee, _ in other}):
            parts = []
            for (ee, phi), r in other.items():
                if ee != e or (e, phi) not in ref:
                    continue
                r0 = ref[(e, phi)]
                t, t0 = float(r["T_star"]), float(r0["T_star"])
                ratio = t / t0
                err = _ratio_err(t, dem_sigma(r), t0, dem_sigma(r0))
                m, m0 = model_T("mkt", phi, e, k), model_T("mkt", phi, e, reference)
                m_ratio = None if m is None or m0 is None else m / m0
                tag = f"(k* = {_kfmt(k)}, e = {e:g}, phi = {phi:g})"
                if err is None:
                    undecided.append(tag)
                else:
                    dem_moves += abs(ratio - 1.0) > SEPARATION_SIGMAS * err
                    ok = m_ratio is not None and abs(m_ratio - ratio) <= SEPARATION_SIGMAS * err
                    (match if ok else differ).append(tag)
                parts.append(
                    f"{phi:g}: {ratio:.3f}"
                    + (f" +- {err:.2g}" if err is not None else " (undecided)")
                    + f" / {'runaway' if m_ratio is None else format(m_ratio, '.3f')}"
                )
            if parts:
                lines.append(f"k* = {_kfmt(k)}, e = {e:g}: " + ", ".join(parts))
    decided = len(match) + len(differ)
    support = share_support(len(match), decided)
    verdict = (
        f"{_SUPPORT_WORDS[support]}: MKT's response is within 2 sigma of the DEM's at {len(match)} of {decided} "
        f"decided (k*, e, phi)"
    )
    evidence = (
        f"T*(k*)/T*({_kfmt(reference)}), DEM +- error / MKT, by phi: "
        + "; ".join(lines)
        + f". Within 2 sigma at {len(match)}"
        + (f": {', '.join(match)}" if match else "")
        + f"; undecided at {len(undecided)}. The DEM's ratio differs from 1 (KT's) beyond 2 sigma at {dem_moves} "
        f"of {decided}."
    )
    numbers = {"n_match": float(len(match)), "n_decided": float(decided), "n_dem_moves": float(dem_moves)}
    return Claim(claim, verdict, evidence, support, "stiffness_response", numbers)


# ------------------------------------------------------------------ the regime (Fig. 3)
def _at_phi(rows: Sequence[dict], kstar: float, phi: float) -> dict[float, dict]:
    return {e: r for (e, p), r in stored_points(rows, kstar).items() if _same(p, phi)}


def claim_elastic_share(
    rows: Sequence[dict], kstar: float = REFERENCE_KSTAR, phi: float = PAPER_MKT_LIMIT_PHI
) -> Claim:
    """More than 45 % of the energy is elastic at phi = 0.57: per e, the stored elastic share E_el/(E_el +
    E_kin) at that phi above 45 % or not (no error is stored; an e without it is undecided); _per_e."""
    claim = f"More than {_pct(PAPER_ELASTIC_FRACTION, 0)} of the energy is elastic at phi = {phi:g}"
    at = _at_phi(rows, kstar, phi)
    status = {
        e: "open"
        if r.get("elastic_fraction") is None
        else "holds"
        if r["elastic_fraction"] > PAPER_ELASTIC_FRACTION
        else "fails"
        for e, r in at.items()
    }
    words, support = _per_e(status)
    shares = {e: r["elastic_fraction"] for e, r in at.items() if r.get("elastic_fraction") is not None}
    evidence = (
        f"The elastic share E_el / (E_el + E_kin) at phi = {phi:g}, k* = {_kfmt(kstar)}: "
        + (", ".join(f"{_pct(s)} (e = {e:g})" for e, s in sorted(shares.items())) if shares else "none stored")
        + "."
    )
    numbers = {"max_share": max(shares.values())} if shares else {}
    return Claim(claim, f"{words} at k* = {_kfmt(kstar)}", evidence, support, "elastic_share", numbers)


def claim_contact_time(rows: Sequence[dict], kstar: float = REFERENCE_KSTAR) -> Claim:
    """t'/t_DEM rises from 1 to 1.5 in the inertial regime; 2 marks departure at 0.57 (Fig. 3). Per e: (a) the
    rise, t'/t_DEM within CONTACT_START_TOLERANCE of 1 at the most dilute stored point and larger at the
    densest; (b) the departure, t'/t_DEM >= 2 at phi = 0.57. Confirmed where both hold at every e; refuted
    where neither holds at any e; partly otherwise; undecided without a stored ratio. Where the ratio crosses
    1.5 and 2 (linear interpolation in phi) is stated per e."""
    claim = (
        f"t'/t_DEM rises from 1 to {PAPER_INERTIAL_RATIO:g} in the inertial regime; {PAPER_DEPARTURE_RATIO:g} marks "
        f"departure at {PAPER_MKT_LIMIT_PHI:g} (Fig. 3)"
    )
    by_e: dict[float, list[tuple[float, float]]] = {}
    for (e, phi), r in stored_points(rows, kstar).items():
        if r.get("tc_ratio") is not None:
            by_e.setdefault(e, []).append((phi, float(r["tc_ratio"])))
    if not by_e:
        return Claim(claim, "undecided (no t'/t_DEM stored)", "No stored t'/t_DEM.", "undecided", "contact_time")
    rise_ok, depart_ok, parts, at057 = [], [], [], []
    for e, pts in sorted(by_e.items()):
        pts.sort()
        rises = abs(pts[0][1] - 1.0) <= CONTACT_START_TOLERANCE and pts[-1][1] > pts[0][1]
        near = [v for p, v in pts if _same(p, PAPER_MKT_LIMIT_PHI)]
        departs = bool(near) and near[0] >= PAPER_DEPARTURE_RATIO
        rise_ok.append(rises)
        depart_ok.append(departs)
        if near:
            at057.append(f"{near[0]:.2f} (e = {e:g})")
        c15 = _crossing([p for p, _ in pts], [v for _, v in pts], PAPER_INERTIAL_RATIO)
        c2 = _crossing([p for p, _ in pts], [v for _, v in pts], PAPER_DEPARTURE_RATIO)
        parts.append(
            f"e = {e:g}: {pts[0][1]:.3f} at phi = {pts[0][0]:g} to {pts[-1][1]:.3f} at {pts[-1][0]:g}, "
            + (f"1.5 at phi ~ {c15:.3f}" if c15 is not None else "below 1.5 throughout")
            + (f", 2 at phi ~ {c2:.3f}" if c2 is not None else ", never 2")
        )
    both = [a and b for a, b in zip(rise_ok, depart_ok)]
    if all(both):
        support: Support = "confirmed"
    elif not any(rise_ok) and not any(depart_ok):
        support = "refuted"
    else:
        support = "partly"
    verdict = (
        (
            "the rise from 1 holds at every e"
            if all(rise_ok)
            else f"the rise from 1 holds at {sum(rise_ok)} of {len(rise_ok)} e"
        )
        + "; "
        + (
            f"t'/t_DEM reaches {PAPER_DEPARTURE_RATIO:g} by phi = {PAPER_MKT_LIMIT_PHI:g} at every e"
            if all(depart_ok)
            else f"no departure by {PAPER_MKT_LIMIT_PHI:g}"
            if not any(depart_ok)
            else f"t'/t_DEM reaches {PAPER_DEPARTURE_RATIO:g} by {PAPER_MKT_LIMIT_PHI:g} at {sum(depart_ok)} of "
            f"{len(depart_ok)} e"
        )
    )
    verdict = f"{_SUPPORT_WORDS[support]}: {verdict}"
    evidence = (
        f"t'/t_DEM at phi = {PAPER_MKT_LIMIT_PHI:g}: "
        + (", ".join(at057) if at057 else "not stored")
        + ". "
        + "; ".join(parts)
        + "."
    )
    numbers = {"n_rise": float(sum(rise_ok)), "n_depart": float(sum(depart_ok)), "n_e": float(len(by_e))}
    return Claim(claim, verdict, evidence, support, "contact_time", numbers)


# ------------------------------------------------------------------ the validity map, judged errors
def validity_rows(rows: Sequence[dict], kstar: float = REFERENCE_KSTAR) -> list[dict]:
    """The validity map's rows (validity_reading's: e, phi, ratio, ratio_low, ratio_high) from the stored
    runs at this k*, the range from T*_DEM -+ its judged error (dem_sigma: for a run not shown steady its
    drift, where larger than its block error); "undecided": True where a run has no judged error."""
    from pydriver.theory.validity import contact_time_for

    out = []
    for (e, phi), r in stored_points(rows, kstar).items():
        t = float(r["T_star"])
        s = dem_sigma(r)
        fit = contact_time_for(t, phi, e, kstar=kstar)
        low = contact_time_for(t - s, phi, e, kstar=kstar).ratio if s is not None else math.nan
        high = contact_time_for(t + s, phi, e, kstar=kstar).ratio if s is not None else math.nan
        out.append(
            {
                "e": e,
                "phi": phi,
                "T_star": t,
                "sigma": s,
                "ratio": fit.ratio,
                "ratio_low": low,
                "ratio_high": high,
                "undecided": s is None,
            }
        )
    return out


def validity_range_reading(rows: Sequence[dict], kstar: float = REFERENCE_KSTAR) -> str:
    """The validity map's reading from the stored runs with the judged error (validity_rows): where
    t_c = t_DEM lies inside the range that T*_DEM -+ sigma gives, where a longer or shorter t_c is needed,
    and where the DEM is colder than KT."""
    return validity_reading(validity_rows(rows, kstar))


# ------------------------------------------------------------------ the summary paragraph
_SUPPORTS = {
    "confirmed": "supports",
    "partly": "partly supports",
    "refuted": "does not support",
    "undecided": "does not yet decide",
}


def what_this_says(
    claims: Sequence[Claim],
    thresholds: Mapping[float, float | None] | None = None,
    verdict_counts: Mapping[str, int] | None = None,
) -> str:
    """The results page's "What this says" paragraph, one sentence per claim found (by Claim.key), each
    from that claim's support and numbers; thresholds (e -> the k* map's threshold k*, None: none found in
    the range or not decided) and verdict_counts (the map's verdict -> number of points) add the k* map's
    sentence. A claim of another key (the plane shear's) adds its own claim and verdict words."""
    by = {c.key: c for c in claims if c.key}
    out: list[str] = []
    if "mkt_dense" in by:
        c, n = by["mkt_dense"], by["mkt_dense"].numbers
        out.append(
            f"At the paper's own stiffness (k* = {_kfmt(n.get('kstar', REFERENCE_KSTAR))}) the simple-shear DEM "
            f"{_SUPPORTS[c.support]} MKT with t_c = t_DEM up to phi = {PAPER_MKT_LIMIT_PHI:g}: MKT is closer than "
            f"KT at {int(n.get('n_mkt', 0))} of {int(n.get('n_decided', 0))} decided point(s)."
        )
    if "kt_dilute" in by:
        n = by["kt_dilute"].numbers
        hot, total = int(n.get("n_hot", 0)), int(n.get("n_points", 0))
        holds, decided_e = int(n.get("n_e_holds", 0)), int(n.get("n_e_decided", 0))
        side = (
            "above the DEM (too hot, not too cold)"
            if 2 * hot > total
            else "below the DEM (too cold)"
            if 2 * hot < total
            else "above the DEM as often as below"
        )
        out.append(
            f"In the dilute to moderate range (phi <= {KT_DILUTE_PHI:g}) KT "
            + (
                "is within 2 sigma of the DEM at every point, at every e"
                if holds == decided_e and decided_e
                else "is outside 2 sigma of the DEM at some point at every e"
                if holds == 0
                else f"is within 2 sigma of the DEM at every point at {holds} of {decided_e} e only"
            )
            + f"; it is {side} at {hot} of {total} point(s), by up to {_pct(abs(n.get('worst_dev', 0.0)))} at "
            f"e = {n.get('worst_e', math.nan):g}, phi = {n.get('worst_phi', math.nan):g}."
        )
    if "kt_dense" in by:
        c, n = by["kt_dense"], by["kt_dense"].numbers
        cold, total = int(n.get("n_cold", 0)), int(n.get("n_points", 0))
        high = int(n.get("n_phi_most_at_high_e", 0)), int(n.get("n_phi_compared", 0))
        departs, decided_e = int(n.get("n_e_depart", 0)), int(n.get("n_e_decided", 0))
        out.append(
            f"Above phi = {KT_DENSE_PHI:g} KT departs from the DEM beyond 2 sigma at every point "
            + (
                "at every e"
                if departs == decided_e
                else "at no e"
                if departs == 0
                else f"at {departs} of {decided_e} e"
            )
            + f"; it is too cold at {cold} of {total} point(s), and the departure is largest at the highest e at "
            f"{high[0]} of {high[1]} solid fraction(s)."
        )
    if "mkt_dense" in by:
        n = by["mkt_dense"].numbers
        if "max_excess" in n:
            ex = n["max_excess"]
            out.append(
                f"MKT's largest {'excess over' if ex > 0 else 'shortfall below'} the DEM at phi <= "
                f"{PAPER_MKT_LIMIT_PHI:g} is {_pct(abs(ex), 0)} (e = {n['max_excess_e']:g}, phi = "
                f"{n['max_excess_phi']:g})"
                + (
                    f", and it has no steady state at {int(n.get('n_runaway_all', 0))} point(s), "
                    f"{int(n.get('n_runaway_dem_steady', 0))} of them steady in the DEM."
                    if n.get("n_runaway_all")
                    else ", and it has a steady state at every point."
                )
            )
    if "mkt_dense" in by:
        n = by["mkt_dense"].numbers
        k = int(n.get("n_ekt_closest", 0))
        out.append(
            f"EKT, the paper's alternative, is the closest of the three models at {k} of "
            f"{int(n.get('n_decided', 0))} decided point(s) with phi <= {PAPER_MKT_LIMIT_PHI:g}."
            if k
            else f"EKT, the paper's alternative, is the closest of the three at no point with phi <= "
            f"{PAPER_MKT_LIMIT_PHI:g}."
        )
    if "softness" in by:
        c, n = by["softness"], by["softness"].numbers
        if "dem_rise" in n:
            out.append(
                f"The DEM's T* at phi = {n['phi']:g}, e = {n['e']:g} changes by {_spct(n['dem_rise'])} +- "
                f"{_pct(n['dem_rise_err'])} between k* = {_kfmt(n['kstar_stiff'])} and {_kfmt(n['kstar_soft'])}"
                + (f", against {_spct(n['mkt_rise'], 0)} for MKT" if "mkt_rise" in n else "")
                + {
                    "confirmed": ": the temperature set by the contact time that MKT rests on is what the DEM shows.",
                    "partly": ": the DEM heats as the particles soften, but not by MKT's amount.",
                    "refuted": ": the temperature set by the contact time that MKT rests on is not what the DEM "
                    "shows at these stiffnesses.",
                    "undecided": ".",
                }[c.support]
            )
    if "stiffness_response" in by:
        n = by["stiffness_response"].numbers
        out.append(
            f"Over phi and e, MKT's response to k* is within 2 sigma of the DEM's at {int(n.get('n_match', 0))} of "
            f"{int(n.get('n_decided', 0))} decided pair(s)."
        )
    if thresholds:
        found = {e: k for e, k in sorted(thresholds.items()) if k is not None}
        none = [e for e, k in sorted(thresholds.items()) if k is None]
        if found:
            s = "Over stiffness (the k* map) MKT is within 2 sigma of the DEM at every phi <= 0.57 from " + ", ".join(
                f"k* = {_kfmt(k)} at e = {e:g}" for e, k in found.items()
            )
            s += (
                f"; no threshold is found (none in the range, or not decided yet) at e = "
                f"{', '.join(f'{e:g}' for e in none)}"
                if none
                else ""
            )
        else:
            s = (
                "Over stiffness (the k* map) no threshold k* is found at any e (none in the range, or not decided "
                "yet): MKT is not within 2 sigma of the DEM at every phi <= 0.57 from any k* on"
            )
        out.append(s + ".")
    if verdict_counts:
        total = sum(verdict_counts.values())
        out.append(
            f"Of the map's {total} point(s): " + ", ".join(f"{v} {n}" for v, n in verdict_counts.items() if n) + "."
        )
    for key in ("elastic_share", "contact_time", "collision_frequency", "k_forms"):
        if key in by:
            c = by[key]
            out.append(f"{c.claim}: {c.verdict}.")
    for c in claims:
        if c.key not in _OWN_KEYS:
            out.append(f"{c.claim}: {c.verdict}.")
    return " ".join(out)


_OWN_KEYS = frozenset(
    {
        "collision_frequency",
        "k_forms",
        "kt_dilute",
        "kt_dense",
        "mkt_dense",
        "softness",
        "stiffness_response",
        "elastic_share",
        "contact_time",
    }
)
