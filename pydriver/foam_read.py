"""Reads granularFoam results back: the cell fields from foamToVTK's VTU with meshio, the solver's time series
(postProcessing/granularFoam/0/series.dat), y-profiles as CSV.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass
class Fields:
    time: float
    centres: np.ndarray           # (n, 3) cell centres, m
    alpha: np.ndarray
    Theta: np.ndarray
    U: np.ndarray | None          # (n, 3) or None
    p: np.ndarray | None


def latest_vtu(case: str | Path) -> tuple[Path, float]:
    """The internal.vtu of the latest time foamToVTK wrote, and that time."""
    case = Path(case)
    vtk = case / "VTK"
    cands = []
    for d in vtk.glob(f"{case.name}_*"):
        if d.is_dir() and (d / "internal.vtu").is_file():
            cands.append((int(d.name.rsplit("_", 1)[1]), d / "internal.vtu"))
    if not cands:
        raise FileNotFoundError(f"no VTK/{case.name}_<n>/internal.vtu in {case}: run foamToVTK")
    cands.sort()
    path = cands[-1][1]
    times = sorted((float(t.name), t) for t in case.iterdir() if t.is_dir() and re.fullmatch(r"[0-9.eE+-]+", t.name))
    return path, (times[-1][0] if times else float("nan"))


def read_fields(case: str | Path) -> Fields:
    import meshio

    path, t = latest_vtu(case)
    mesh = meshio.read(path)
    data = {k: np.concatenate([np.asarray(b) for b in v]) for k, v in mesh.cell_data.items()}
    pts = mesh.points
    centres = np.concatenate([pts[block.data].mean(axis=1) for block in mesh.cells])
    U = data.get("U")
    return Fields(t, centres, data["alpha"].ravel(), data["Theta"].ravel(),
                  None if U is None else U.reshape(-1, 3), None if "p" not in data else data["p"].ravel())


def read_series(case: str | Path) -> np.ndarray:
    """Columns: time, mean Theta, min Theta, max Theta, mean alpha, solid volume, residual."""
    path = Path(case) / "postProcessing" / "granularFoam" / "0" / "series.dat"
    return np.loadtxt(path, comments="#", ndmin=2)


def profiles(fields: Fields) -> dict[str, np.ndarray]:
    """y-profiles of a plane-shear case, sorted by y: y, u (x-velocity), T, phi."""
    order = np.argsort(fields.centres[:, 1])
    u = fields.U[order, 0] if fields.U is not None else np.full(order.size, np.nan)
    return {"y": fields.centres[order, 1], "u": u, "T": fields.Theta[order], "phi": fields.alpha[order]}


def write_profiles_csv(prof: dict[str, np.ndarray], path: str | Path) -> Path:
    path = Path(path)
    arr = np.column_stack([prof["y"], prof["u"], prof["T"], prof["phi"]])
    np.savetxt(path, arr, delimiter=",", header="y,u,T,phi", comments="", fmt="%.17g")
    return path
