"""Fig. 6: section views through the centre of a DEM particle configuration, rendered off-screen by pyvista.

Reads the DEM's VTU frames with meshio (points with `radius` and, for plane shear, `wall`), keeps the
particles whose centres lie within one diameter of the mid-plane z = W/2, and draws them as spheres
seen along z (x across, y up), walls grey and free particles coloured by their speed.
"""

from __future__ import annotations

import contextlib
import ctypes.util
import os
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import meshio
import numpy as np


@dataclass(frozen=True)
class Section:
    centres: np.ndarray  # (n, 3) of the particles in the slab
    radius: np.ndarray
    wall: np.ndarray  # bool
    speed: np.ndarray
    phi_slab: float  # solid fraction of free particles in the slab's middle third of height


def read_section(vtu: str | Path, thickness_in_d: float = 1.0) -> Section:
    mesh = meshio.read(vtu)
    pos = np.asarray(mesh.points, dtype=float)
    radius = np.asarray(mesh.point_data["radius"], dtype=float)
    wall = np.asarray(mesh.point_data.get("wall", np.zeros(len(pos))), dtype=bool)
    vel = np.asarray(mesh.point_data.get("velocity", np.zeros_like(pos)), dtype=float)
    d = 2.0 * float(np.median(radius))
    z_mid = 0.5 * (pos[:, 2].min() + pos[:, 2].max())
    dz = np.abs(pos[:, 2] - z_mid)
    keep = dz < 0.5 * thickness_in_d * d
    if np.any(wall):  # the wall rows nearest the mid-plane, wherever their stagger puts them
        keep |= wall & (dz <= dz[wall].min() + 1e-9 * d)
    lo, hi = pos[:, 1].min(), pos[:, 1].max()
    core = keep & ~wall & (pos[:, 1] > lo + (hi - lo) / 3) & (pos[:, 1] < hi - (hi - lo) / 3)
    slab_volume = (pos[:, 0].max() - pos[:, 0].min()) * (hi - lo) / 3 * thickness_in_d * d
    phi = float(np.sum(4.0 / 3.0 * np.pi * radius[core] ** 3) / slab_volume) if slab_volume > 0 else 0.0
    return Section(pos[keep], radius[keep], wall[keep], np.linalg.norm(vel[keep], axis=1), phi)


def render_sections(
    frames: Sequence[tuple[str, str | Path]], png: str | Path, window: tuple[int, int] = (1200, 600)
) -> list[Section]:
    """Render one panel per (title, vtu) side by side into png; return the sections drawn."""
    with _headless_window():
        return _render(frames, png, window)


@contextlib.contextmanager
def _headless_window() -> Iterator[None]:
    """Without an X display, VTK tries X first and prints 'bad X server connection' before it falls back to
    EGL: ask for EGL directly where its library is (a user's VTK_DEFAULT_OPENGL_WINDOW wins), for this
    render only, so that no program started later (pvbatch) inherits the choice."""
    key = "VTK_DEFAULT_OPENGL_WINDOW"
    if os.environ.get("DISPLAY") or key in os.environ or not ctypes.util.find_library("EGL"):
        yield
        return
    os.environ[key] = "vtkEGLRenderWindow"
    try:
        yield
    finally:
        os.environ.pop(key, None)


def _render(frames: Sequence[tuple[str, str | Path]], png: str | Path, window: tuple[int, int]) -> list[Section]:
    import pyvista as pv

    pv.OFF_SCREEN = True
    sections = [read_section(vtu) for _, vtu in frames]
    plotter = pv.Plotter(off_screen=True, shape=(1, len(frames)), window_size=list(window))
    vmax = max((float(s.speed[~s.wall].max()) for s in sections if np.any(~s.wall)), default=1.0)
    for i, ((title, _), sec) in enumerate(zip(frames, sections)):
        plotter.subplot(0, i)
        for mask, kwargs in (
            (sec.wall, {"color": "grey"}),
            (~sec.wall, {"scalars": "speed", "cmap": "viridis", "clim": (0.0, vmax)}),
        ):
            if not np.any(mask):
                continue
            cloud = pv.PolyData(sec.centres[mask])
            cloud["radius"] = sec.radius[mask]
            if "scalars" in kwargs:  # walls carry no speed array, so their plain colour is not overridden
                cloud["speed"] = sec.speed[mask]
            glyphs = cloud.glyph(
                geom=pv.Sphere(radius=1.0, theta_resolution=12, phi_resolution=12), scale="radius", orient=False
            )
            if "scalars" not in kwargs:
                glyphs.point_data.clear()
            plotter.add_mesh(glyphs, show_scalar_bar=False, **kwargs)
        plotter.add_text(f"{title}  (core phi in slab {sec.phi_slab:.2f})", font_size=10)
        plotter.view_xy()
    png = Path(png)
    tmp = png.with_name(f".{png.stem}.tmp.png")
    plotter.screenshot(str(tmp))
    plotter.close()
    os.replace(tmp, png)
    return sections
