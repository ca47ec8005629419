"""Output: run metadata (JSON), time series and profiles (CSV), particle frames (VTU + .pvd), checkpoints."""

from __future__ import annotations

import json
import math
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from pydriver.atomic import write_atomic, write_text_atomic


def _clean(v: Any) -> Any:
    # JSON has no NaN/inf; None says "not measured"
    if isinstance(v, (np.floating, float)):
        f = float(v)
        return f if math.isfinite(f) else None
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, np.bool_):
        return bool(v)
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    if isinstance(v, np.ndarray):
        return [_clean(x) for x in v.tolist()]
    return v


def write_json(path: Path, obj: dict) -> None:
    write_text_atomic(path, json.dumps(_clean(obj), indent=2, sort_keys=False) + "\n")


def dumps(obj: dict) -> str:
    return json.dumps(_clean(obj))


def write_csv(path: Path, columns: dict[str, Iterable[float]]) -> None:
    names = list(columns)
    data = np.column_stack([np.asarray(list(columns[k]), dtype=float) for k in names]) if names else np.zeros((0, 0))
    # atomic: a full disk leaves the old file or none, and the error names the file
    write_atomic(
        path, lambda handle: np.savetxt(handle, data, delimiter=",", header=",".join(names), comments="", fmt="%.10g")
    )


def read_csv(path: Path) -> dict[str, np.ndarray]:
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {n: data[:, k] for k, n in enumerate(names)}


class FrameWriter:
    """Particle frames as VTU (points with velocity, radius, id, wall flag) and a ParaView .pvd collection."""

    def __init__(self, out: Path, name: str = "particles", entries: list[tuple[float, str]] | None = None) -> None:
        self.dir = Path(out) / "frames"
        self.dir.mkdir(parents=True, exist_ok=True)
        self.pvd = Path(out) / f"{name}.pvd"
        self.name = name
        # a restarted run continues the numbering and the .pvd of the frames written before its checkpoint
        self.entries: list[tuple[float, str]] = [(float(t), str(f)) for t, f in (entries or [])]

    def write(
        self, t: float, pos: np.ndarray, vel: np.ndarray, radius: np.ndarray, ids: np.ndarray, free: np.ndarray
    ) -> None:
        import meshio

        order = np.argsort(ids)  # stable particle order across frames (the code sorts spatially)
        n = pos.shape[0]
        fname = f"{self.name}_{len(self.entries):06d}.vtu"
        mesh = meshio.Mesh(
            points=pos[order],
            cells=[("vertex", np.arange(n).reshape(-1, 1))],
            point_data={
                "velocity": vel[order],
                "radius": radius[order],
                "diameter": 2.0 * radius[order],
                "id": ids[order].astype(np.int64),
                "wall": (free[order] == 0).astype(np.int32),
            },
        )
        mesh.write(self.dir / fname)
        self.entries.append((t, f"frames/{fname}"))
        self._write_pvd()

    def _write_pvd(self) -> None:
        lines = [
            '<?xml version="1.0"?>',
            '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
            "  <Collection>",
        ]
        for t, f in self.entries:
            lines.append(f'    <DataSet timestep="{t:.10g}" group="" part="0" file="{f}"/>')
        lines += ["  </Collection>", "</VTKFile>", ""]
        self.pvd.write_text("\n".join(lines))


class CheckpointError(ValueError):
    """A checkpoint that cannot be continued from: unreadable, truncated, or written by another run."""


def save_checkpoint(path: Path, arrays: dict[str, np.ndarray], meta: dict) -> None:
    """One .npz with every state array plus the run metadata as JSON text.

    Atomic and durable: written to a temporary file, fsync'd, then renamed over the old checkpoint, so a
    kill or a full disk at any moment leaves the previous checkpoint intact and no temporary behind."""
    entries: dict[str, Any] = {"__meta__": np.array(json.dumps(_clean(meta))), **arrays}
    write_atomic(path, lambda handle: np.savez(handle, **entries), binary=True)


def load_checkpoint(path: Path) -> tuple[dict[str, np.ndarray], dict]:
    """Every array and the metadata of a checkpoint; CheckpointError if it cannot be read in full."""
    try:
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files if k != "__meta__"}
            meta = json.loads(str(z["__meta__"]))
    except FileNotFoundError:
        raise
    except Exception as exc:  # truncated zip, bad CRC, garbage, missing metadata: all mean "not usable"
        raise CheckpointError(f"checkpoint {path} is unreadable ({type(exc).__name__}: {exc})") from exc
    if not isinstance(meta, dict):
        raise CheckpointError(f"checkpoint {path} has no run metadata")
    return arrays, meta
