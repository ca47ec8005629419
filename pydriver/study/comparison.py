"""Continuum against DEM: profile errors, wall slip, simple-shear errors. Pure functions of stored results.

Conventions (the report states them): DEM profiles are slice means of the free particles (20 slices in
y); continuum profiles are interpolated linearly to the DEM's slice centres. The L2 error of a profile is
the root mean square of the difference over the slices, divided by the root mean square of the DEM
profile (relative). The slices touching the walls are excluded (index 0 and -1): there the DEM's
layering against the glued particles has no continuum counterpart. The DEM wall slip is the free
particles' mean velocity extrapolated linearly from the two slices nearest each wall to the wall plane
(the centres of the glued particles), minus the wall velocity, averaged over both walls.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np


def read_csv_columns(path: str | Path) -> dict[str, np.ndarray]:
    with open(path) as handle:
        rows = list(csv.DictReader(handle))
    if not rows:
        raise ValueError(f"{path}: no rows")
    return {k: np.array([float(r[k]) if r[k] not in ("", "nan") else math.nan for r in rows]) for k in rows[0]}


@dataclass(frozen=True)
class Profile:
    """y-profiles of plane shear: y (m), u (m/s), T (m^2/s^2), phi."""

    y: np.ndarray
    u: np.ndarray
    T: np.ndarray
    phi: np.ndarray

    @classmethod
    def from_continuum(cls, path: str | Path) -> Profile:
        c = read_csv_columns(path)
        return cls(c["y"], c["u"], c["T"], c["phi"])

    @classmethod
    def from_dem(cls, path: str | Path) -> Profile:
        c = read_csv_columns(path)
        return cls(c["y"], c["ux"], c["T"], c["phi"])

    def at(self, y: np.ndarray) -> Profile:
        return Profile(y, np.interp(y, self.y, self.u), np.interp(y, self.y, self.T), np.interp(y, self.y, self.phi))

    def core(self, H: float) -> dict[str, float]:
        mid = self.at(np.array([H / 2]))
        return {"T_core": float(mid.T[0]), "phi_core": float(mid.phi[0]), "u_core": float(mid.u[0])}


def relative_l2(model: np.ndarray, reference: np.ndarray) -> float:
    model, reference = np.asarray(model, float), np.asarray(reference, float)
    ok = np.isfinite(model) & np.isfinite(reference)
    if not np.any(ok):
        return math.nan
    scale = math.sqrt(float(np.mean(reference[ok] ** 2)))
    return math.sqrt(float(np.mean((model[ok] - reference[ok]) ** 2))) / scale if scale > 0 else math.nan


def profile_errors(model: Profile, dem: Profile, exclude_wall_slices: int = 1) -> dict[str, float]:
    """Relative L2 errors of T, u and phi of a continuum profile against DEM slice means."""
    inner = slice(exclude_wall_slices, len(dem.y) - exclude_wall_slices)
    y = dem.y[inner]
    on_dem = model.at(y)
    return {
        "L2_T": relative_l2(on_dem.T, dem.T[inner]),
        "L2_u": relative_l2(on_dem.u, dem.u[inner]),
        "L2_phi": relative_l2(on_dem.phi, dem.phi[inner]),
    }


def dem_wall_slip(dem: Profile, U: float, H: float) -> float:
    """The DEM profile's wall slip (pydriver.theory.walls.profile_wall_slip: walls at y = 0 and H moving at
    -U/2, +U/2)."""
    from pydriver.theory.walls import profile_wall_slip

    return profile_wall_slip(dem.y, dem.u, U, H)


def relative_error(model: float | None, reference: float | None) -> float:
    if model is None or reference is None or not math.isfinite(model) or not math.isfinite(reference) or reference == 0:
        return math.nan
    return abs(model - reference) / abs(reference)


def error_against_run_length(
    t: np.ndarray, x: np.ndarray, t_start: float, n_lengths: int = 6
) -> list[dict[str, float]]:
    """The DEM's statistical error of the mean of x over the first L seconds of its averaging window.

    One long run, averages over growing prefixes [t_start, t_start + L] (L from 1/16 of the window to all
    of it, geometrically), each with its block-averaged standard error (dem.probes.block_average, the
    DEM's own estimator). Relative errors; NaN where a prefix has too few samples for blocks."""
    from dem.probes import block_average

    t, x = np.asarray(t, float), np.asarray(x, float)
    inside = t >= t_start
    t, x = t[inside], x[inside]
    if t.size < 8:
        return []
    window = float(t[-1] - t_start)
    rows = []
    for length in window * np.geomspace(1.0 / 16.0, 1.0, n_lengths):
        part = x[t <= t_start + length + 1e-12]
        mean, err = block_average(part)
        rows.append(
            {
                "length_s": float(length),
                "samples": int(part.size),
                "rel_error": float(err / abs(mean)) if mean else math.nan,
            }
        )
    return rows


def run_length_for_error(rows: list[dict[str, float]], target: float) -> tuple[float, bool]:
    """Averaging length (s) at which the DEM's relative statistical error falls to `target`.

    Fits err = c / sqrt(L) (independent blocks) to the measured rows; returns (L, extrapolated), where
    extrapolated is True when L lies outside the measured lengths."""
    ok = [(r["length_s"], r["rel_error"]) for r in rows if math.isfinite(r["rel_error"]) and r["rel_error"] > 0]
    if not ok or not math.isfinite(target) or target <= 0:
        return math.nan, True
    c = float(np.exp(np.mean([math.log(e) + 0.5 * math.log(L) for L, e in ok])))
    length = (c / target) ** 2
    return length, not (ok[0][0] <= length <= ok[-1][0])
