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

import math
from collections.abc import Sequence
from dataclasses import dataclass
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


def _pct(x: float) -> str:
    return f"{100 * x:.1f} %"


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
        f"{_pct(off)}) and {ratio_at_05:.2f} times at 0.5; Enskog's rate, twice eq. 9, is "
        f"{ratio_at_062 / 2:.2f} times Kumaran's at 0.62. {verdict}; the paper does not state the scaling of "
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
        err = _num(judged_error(p.dem_rel_err, p.dem_steady, p.dem_drift_rel))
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


def _num(x: float | None) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{x:.3g}"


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
    """rows: e, phi, ratio, ratio_low, ratio_high (t_c/t_DEM matching the DEM, range from its error bar)."""
    if not rows:
        return "No DEM point completed: no validity map."
    holds, above, below, cold = [], [], [], []
    for r in sorted(rows, key=lambda r: (r["e"], r["phi"])):
        tag = f"(e = {r['e']:g}, phi = {r['phi']:g})"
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
        f"t_c = t_DEM lies within the DEM's error at {len(holds)} of {len(rows)} point(s)"
        + (f": {', '.join(holds)}" if holds else "")
    ]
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
