"""The ParaView overlay with the real client: pvbatch (headless under xvfb) loads a plane-shear OpenFOAM case
and DEM particle frames written by the DEM's own writer, and saves a screenshot that is not blank.

Needs Debian's paraview and xvfb: `python3 -m pydriver setup --with-paraview` (CI asks for them)."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from pydriver.report.overlay import render, write_overlay_script

PVBATCH, XVFB = shutil.which("pvbatch"), shutil.which("xvfb-run")
needs_paraview = pytest.mark.skipif(
    PVBATCH is None or XVFB is None,
    reason="ParaView's pvbatch or xvfb-run is missing: run `python3 -m pydriver setup --with-paraview`",
)


def _particles(out: Path, L: float, H: float, W: float, d: float) -> Path:
    """Two wall rows and a loose bed between them, in the DEM's frame (lower wall at y = 0), via its writer."""
    from dem.output import FrameWriter

    rng = np.random.default_rng(3)
    xs, zs = np.meshgrid(np.arange(d / 2, L, d), np.arange(d / 2, W, d))
    walls = [np.column_stack([xs.ravel(), np.full(xs.size, y), zs.ravel()]) for y in (0.0, H)]
    bed = np.column_stack([rng.uniform(0, L, 300), rng.uniform(d, H - d, 300), rng.uniform(0, W, 300)])
    pos = np.vstack([*walls, bed])
    free = np.r_[np.zeros(2 * xs.size, np.int8), np.ones(len(bed), np.int8)]
    vel = np.zeros_like(pos)
    vel[:, 0] = (pos[:, 1] / H - 0.5) * 0.2
    frames = FrameWriter(out)
    frames.write(0.0, pos, vel, np.full(len(pos), d / 2), np.arange(len(pos)), free)
    pvd = out / "particles.pvd"
    assert pvd.is_file(), list(out.iterdir())
    return pvd


@pytest.mark.openfoam
@needs_paraview
def test_pvbatch_renders_case_and_particles_in_one_view(tmp_path: Path) -> None:
    from pydriver.foam.command import run_scene

    result = run_scene("plane-shear", "kt", {"cells": 10}, case=tmp_path / "case", show_progress=False)
    pvd = _particles(tmp_path / "dem", L=0.2, H=0.2, W=0.1, d=0.008)
    png = tmp_path / "overlay.png"
    script = write_overlay_script(tmp_path / "overlay.py", result["case"], pvd, png, size=(600, 450))
    run = render(script, timeout=240)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    import matplotlib.image as mpimg

    image = mpimg.imread(png)[..., :3]
    assert image.shape[:2] == (450, 600)
    coloured = np.any(np.abs(image - 1.0) > 0.1, axis=-1)  # not the white background
    assert coloured.mean() > 0.05, f"only {coloured.mean():.1%} of the screenshot is not background"
    # the channel and the particles are both drawn: the screenshot is far from one flat colour
    distinct = np.unique(np.round(image[coloured] * 8).astype(int), axis=0)
    assert len(distinct) > 20, f"only {len(distinct)} colours drawn"
    assert image[coloured].std(axis=0).max() > 0.1


_STUB = '''"""A stand-in for paraview.simple that records what a script sets (no ParaView needed)."""
SET = []
__all__ = ["GetActiveViewOrCreate", "OpenFOAMReader", "ForceTime", "Show", "ColorBy", "PVDReader",
           "GetColorTransferFunction", "GetScalarBar", "Render", "SaveScreenshot"]


class _Proxy:
    def __init__(self, name):
        object.__setattr__(self, "_name", name)

    def __getattr__(self, key):
        return _Proxy(f"{self._name}.{key}")

    def __setattr__(self, key, value):
        SET.append((self._name, key, value))

    def __call__(self, *args, **kwargs):
        return _Proxy(f"{self._name}()")

    def __iter__(self):
        return iter([0.0])


def __getattr__(name):
    return _Proxy(name)


def GetScalarBar(lut, view):
    return _Proxy("ScalarBar")
'''


def test_the_colour_bar_has_a_title_with_the_unit_and_numbers(tmp_path: Path, monkeypatch) -> None:
    """Without ParaView: the script run against a stand-in paraview.simple sets the colour bar's title (field
    and unit), its tick and range labels, and dark text on the white background (results/overlay.png had
    neither title nor numbers: ParaView's default white text on the white view)."""
    import runpy
    import sys

    from pydriver.report import overlay

    pkg = tmp_path / "stub" / "paraview"
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "simple.py").write_text(_STUB)
    monkeypatch.syspath_prepend(str(tmp_path / "stub"))
    for name in [m for m in sys.modules if m == "paraview" or m.startswith("paraview.")]:
        monkeypatch.delitem(sys.modules, name)
    case = tmp_path / "case"
    case.mkdir()
    script = write_overlay_script(tmp_path / "overlay.py", case, tmp_path / "particles.pvd", tmp_path / "o.png")
    runpy.run_path(str(script), run_name="__main__")
    import paraview.simple as stub

    bar = {key: value for name, key, value in stub.SET if name == "ScalarBar"}
    assert "Theta" in bar["Title"] and bar["ComponentTitle"] == "(m^2/s^2)" == overlay.BAR_UNIT
    assert bar["DrawTickLabels"] == 1 and bar["AddRangeLabels"] == 1 and bar["Visibility"] == 1
    assert "e" in bar["LabelFormat"] and "e" in bar["RangeLabelFormat"]
    assert bar["TitleColor"] == bar["LabelColor"] == [0.0, 0.0, 0.0]  # dark on the white background


def test_fig6_sections_render_headless_without_vtk_warnings(tmp_path: Path) -> None:
    """Fig. 6 in a process without an X display, as the reproduction on a server: a non-blank PNG, the slab
    the particles within half a diameter of the mid-plane (counted here from the positions) plus the wall row
    nearest it, and, where EGL is installed, no 'bad X server connection' from VTK trying X first."""
    import ctypes.util
    import json
    import os
    import subprocess
    import sys

    import meshio

    d = 0.008
    _particles(tmp_path / "dem", L=0.2, H=0.2, W=0.1, d=d)
    (vtu,) = sorted((tmp_path / "dem").rglob("*.vtu"))
    png = tmp_path / "fig6.png"
    code = (
        "import json, sys\n"
        "from pydriver.report.render import render_sections\n"
        f"(s,) = render_sections([('t = 0', {str(vtu)!r})], {str(png)!r}, window=(400, 400))\n"
        "print(json.dumps({'n': len(s.radius), 'walls': int(s.wall.sum())}))\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "VTK_DEFAULT_OPENGL_WINDOW")}
    run = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-2000:]
    if ctypes.util.find_library("EGL"):
        assert "bad X server" not in run.stderr, run.stderr[-2000:]
    found = json.loads(run.stdout.strip().splitlines()[-1])
    mesh = meshio.read(vtu)
    pos, wall = mesh.points, np.asarray(mesh.point_data["wall"], bool)
    z_mid = 0.5 * (pos[:, 2].min() + pos[:, 2].max())
    dz = np.abs(pos[:, 2] - z_mid)
    free_in_slab = int(np.sum(~wall & (dz < 0.5 * d)))
    nearest_walls = int(np.sum(wall & (dz <= dz[wall].min() + 1e-9 * d)))
    assert found == {"n": free_in_slab + nearest_walls, "walls": nearest_walls}
    import matplotlib.image as mpimg

    image = mpimg.imread(png)[..., :3]
    assert image.shape[:2] == (400, 400) and np.ptp(image) > 0.2  # drawn, not one flat colour
