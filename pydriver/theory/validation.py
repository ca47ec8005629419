"""One way to refuse bad input: an error that names the parameter, its value and the allowed range."""

from __future__ import annotations

import math
import warnings

import numpy as np

PHI_MAX = 0.636  # random close packing: g0 (Torquato) diverges here
PHI_NEAR_PACKING = 0.62  # above this g0 is finite but steep; results are flagged


class ParameterError(ValueError):
    """A parameter outside its allowed range; str() is the one line shown to a user."""

    def __init__(self, name: str, value: object, allowed: str):
        self.name, self.value, self.allowed = name, value, allowed
        super().__init__(f"{name} = {value!r} is out of range: allowed {allowed}")


class MissingParameter(ParameterError):
    """A required parameter not given at all; str(): `name is missing: allowed ...`."""

    def __init__(self, name: str, allowed: str):
        self.name, self.value, self.allowed = name, None, allowed
        ValueError.__init__(self, f"{name} is missing: allowed {allowed}")


class NearPackingWarning(UserWarning):
    """Solid fraction above PHI_NEAR_PACKING: g0 is large and the theory is at its edge."""


def _describe(value: object) -> object:
    arr = np.asarray(value)
    return float(arr) if arr.ndim == 0 else f"array with values in [{np.nanmin(arr):g}, {np.nanmax(arr):g}]"


def check_range(
    name: str, value: float | np.ndarray, low: float, high: float, low_open: bool = True, high_open: bool = True
) -> np.ndarray:
    """Return value as an array; raise ParameterError naming `name` if any element is outside the interval."""
    arr = np.asarray(value, dtype=float)
    ok = np.isfinite(arr)
    ok &= (arr > low) if low_open else (arr >= low)
    ok &= (arr < high) if high_open else (arr <= high)
    if not np.all(ok):
        lo = "(" if low_open else "["
        hi = ")" if high_open else "]"
        hi_text = "inf" if math.isinf(high) else f"{high:g}"
        raise ParameterError(name, _describe(value), f"{lo}{low:g}, {hi_text}{hi}")
    return arr


def check_phi(phi: float | np.ndarray, name: str = "phi") -> np.ndarray:
    """Solid fraction in (0, 0.636); warn (once per call) when above 0.62, near packing."""
    arr = check_range(name, phi, 0.0, PHI_MAX)
    if np.any(arr > PHI_NEAR_PACKING):
        warnings.warn(
            f"{name} = {_describe(phi)} is near random close packing ({PHI_MAX}); g0 is "
            f"{'large' if arr.max() < 0.63 else 'very large'} and the kinetic theory is at its edge",
            NearPackingWarning,
            stacklevel=3,
        )
    return arr


def check_restitution(e: float | np.ndarray, name: str = "e") -> np.ndarray:
    return check_range(name, e, 0.0, 1.0, low_open=True, high_open=False)


def check_positive(name: str, value: float | np.ndarray) -> np.ndarray:
    return check_range(name, value, 0.0, math.inf)
