"""Reads granularFoam results back: the cell fields from foamToVTK's VTU with meshio, the solver's time series
(postProcessing/granularFoam/0/series.dat) and status file (postProcessing/granularFoam/status.json), a patch's
entries, y-profiles as CSV.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass
class Fields:
    time: float
    centres: np.ndarray  # (n, 3) cell centres, m
    alpha: np.ndarray
    Theta: np.ndarray
    U: np.ndarray | None  # (n, 3) or None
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


def read_internal_field(case: str | Path, time_name: str, name: str) -> np.ndarray | None:
    """The internalField of an ASCII field file at full precision (uniform values expanded by the caller)."""
    path = Path(case) / time_name / name
    if not path.is_file():
        return None
    text = path.read_text()
    m = re.search(r"internalField\s+nonuniform\s+List<(\w+)>\s*(\d+)\s*\((.*?)\)\s*;", text, re.S)
    if m:
        body = m.group(3).replace("(", " ").replace(")", " ")
        vals = np.array(body.split(), dtype=float)
        return vals.reshape(int(m.group(2)), -1) if m.group(1) == "vector" else vals
    m = re.search(r"internalField\s+uniform\s+(\([^)]*\)|\S+?)\s*;", text)
    if m:
        return np.array(m.group(1).strip("()").split(), dtype=float)
    return None


def read_patch_entry(case: str | Path, time_name: str, name: str, patch: str, key: str = "value") -> np.ndarray:
    """One entry of a patch of an ASCII field file ('uniform x', 'uniform (x y z)' or a list), as a flat array."""
    text = (Path(case) / time_name / name).read_text().split("boundaryField", 1)[1]
    block = re.search(rf"\n\s*{re.escape(patch)}\s*\{{(.*?)\}}", text, re.S)
    entry = re.search(rf"\b{re.escape(key)}\s+(.*?);", block.group(1), re.S) if block else None
    if entry is None:
        raise KeyError(f"{name}: no entry '{key}' in patch '{patch}' at time {time_name}")
    body = re.sub(r"nonuniform\s+List<\w+>\s*\d+|uniform", " ", entry.group(1))
    return np.array(body.replace("(", " ").replace(")", " ").split(), dtype=float)


def latest_time(case: str | Path) -> str:
    """The name of the latest time directory of a case."""
    times = [(float(d.name), d.name) for d in Path(case).iterdir() if d.is_dir() and _is_time(d.name)]
    return max(times)[1]


def read_cell_fields(
    case: str | Path, names: tuple[str, ...] | None = None
) -> tuple[float, np.ndarray, dict[str, np.ndarray]]:
    """The latest time, the cell centres and every cell field (or those in `names` that exist): geometry and
    fields from foamToVTK's VTU with meshio; a field's values are then taken at full precision from the
    ASCII time directory (foamToVTK writes float32) when both agree to float32 precision. Vector fields
    are (n, 3), tensors (n, k); any solver's fields (alpha.particles, U.air, ...) are read the same way."""
    import meshio

    path, t = latest_vtu(case)
    mesh = meshio.read(path)
    data = {k: np.concatenate([np.asarray(b) for b in v]) for k, v in mesh.cell_data.items()}
    pts = mesh.points
    centres = np.concatenate([pts[block.data].mean(axis=1) for block in mesh.cells])
    n = centres.shape[0]
    times = sorted((float(d.name), d.name) for d in Path(case).iterdir() if d.is_dir() and _is_time(d.name))
    time_name = times[-1][1] if times else None
    out: dict[str, np.ndarray] = {}
    for name in names if names is not None else tuple(data):
        vtu = data.get(name)
        if vtu is None or name == "cellID":
            continue
        vtu = np.asarray(vtu, dtype=float)
        vtu = vtu.ravel() if vtu.size == n else vtu.reshape(n, -1)  # scalars flat, vectors and tensors (n, k)
        exact = read_internal_field(case, time_name, name) if time_name else None
        if exact is not None and exact.size in (1, 3, vtu.size):
            exact = (
                np.broadcast_to(exact, vtu.shape).astype(float)
                if exact.size in (1, 3) and exact.size != vtu.size
                else exact.reshape(vtu.shape)
            )
            scale = max(float(np.max(np.abs(vtu))), 1e-300)
            if np.max(np.abs(exact - vtu)) <= 1e-6 * scale:
                vtu = np.array(exact)
        out[name] = vtu
    return t, centres, out


def read_fields(case: str | Path) -> Fields:
    """The granularFoam fields (alpha, Theta, U, p) of the latest time (read_cell_fields)."""
    t, centres, out = read_cell_fields(case, ("alpha", "Theta", "U", "p"))
    return Fields(t, centres, out["alpha"], out["Theta"], out.get("U"), out.get("p"))


def _is_time(name: str) -> bool:
    try:
        float(name)
        return True
    except ValueError:
        return False


def mesh_cells(case: str | Path) -> int | None:
    """The number of cells of a case's mesh: from constant/polyMesh/owner's note (nCells) when the mesh exists,
    else from system/blockMeshDict's hex blocks; None when neither tells."""
    case = Path(case)
    owner = case / "constant" / "polyMesh" / "owner"
    if owner.is_file():
        with open(owner, errors="replace") as f:
            m = re.search(r"nCells:\s*(\d+)", f.read(4096))
        if m:
            return int(m.group(1))
    for mesh_dict in (case / "system" / "blockMeshDict", case / "constant" / "polyMesh" / "blockMeshDict"):
        if mesh_dict.is_file():
            text = re.sub(r"//[^\n]*|/\*.*?\*/", " ", mesh_dict.read_text(errors="replace"), flags=re.S)
            blocks = re.findall(r"\bhex\s*\([^()]*\)\s*(?:\w+\s*)?\(\s*(\d+)\s+(\d+)\s+(\d+)\s*\)", text)
            if blocks:
                return sum(int(a) * int(b) * int(c) for a, b, c in blocks)
            return None
    return None


STATUS = Path("postProcessing") / "granularFoam" / "status.json"
STATUS_FORMAT = 1  # the "format" of status.json this driver reads


def read_status(case: str | Path) -> dict | None:
    """granularFoam's status file (postProcessing/granularFoam/status.json, docs/solver.md "The status file"):
    why the run ended, whether it is steady, its residual, and the steps taken back, bounded or limited; None
    when the case has none (not run by granularFoam, or by a build older than the file). A file of another
    format raises ValueError naming the format."""
    path = Path(case) / STATUS
    if not path.is_file():
        return None
    import json

    status = json.loads(path.read_text())
    if status.get("solver") != "granularFoam" or status.get("format") != STATUS_FORMAT:
        raise ValueError(
            f"{path}: format {status.get('format')!r} of {status.get('solver')!r}, this driver reads "
            f"granularFoam's format {STATUS_FORMAT}: rerun `python3 -m pydriver setup`"
        )
    return status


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
