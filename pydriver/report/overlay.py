"""A ParaView Python script that shows a plane-shear OpenFOAM case and the DEM particles of the same scene
in one view, and saves a screenshot: `pvbatch overlay.py` (headless: `xvfb-run -a pvbatch overlay.py`),
`pvpython overlay.py`, or ParaView's Python shell.

Both are in metres with the lower wall at y = 0 (the case writer's blockMeshDict and the DEM's box share
that frame), so no transform is applied: the continuum's Theta colours the channel, the particles are
Point Gaussians scaled by their radius, the walls' particles grey. The colour bar is titled with the field and
its unit (BAR_TITLE, BAR_UNIT) and labelled with numbers, dark on the white background.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

from pydriver.atomic import write_text_atomic

_TEMPLATE = '''"""Overlay of a plane-shear OpenFOAM case and the DEM particles of the same scene (written by pydriver).

Run: xvfb-run -a pvbatch {script_name}   (or pvpython, or paste into ParaView's Python shell)
"""
from paraview.simple import *  # noqa: F401,F403  (ParaView's own scripting API)

FOAM_CASE = {foam!r}
PARTICLES = {pvd!r}
SCREENSHOT = {png!r}

view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [{width}, {height}]
view.Background = [1.0, 1.0, 1.0]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
view.OrientationAxesVisibility = 1



def last_time(source):
    """The source's last time step (TimestepValues is a vector, a number or empty)."""
    values = source.TimestepValues
    try:
        values = list(values)
    except TypeError:
        values = [values] if values is not None else []
    return values[-1] if values else 0.0


# the continuum: the OpenFOAM reader on the case, cell fields alpha, U, Theta at its latest (pseudo-)time;
# each source is pinned to its own last time (ForceTime), since OpenFOAM's and the DEM's clocks differ
foam = OpenFOAMReader(FileName=FOAM_CASE)
foam.MeshRegions = ["internalMesh"]
foam.CellArrays = ["alpha", "U", "Theta"]
foam.UpdatePipelineInformation()
foam_now = ForceTime(Input=foam, ForcedTime=last_time(foam), IgnorePipelineTime=1)
continuum = Show(foam_now, view)
ColorBy(continuum, ("CELLS", "Theta"))
continuum.RescaleTransferFunctionToDataRange(True, False)
continuum.SetScalarBarVisibility(view, True)
continuum.Opacity = 0.5
# the colour bar: the field and its unit as the title, numbers at the ends and between, dark on the white
# background (ParaView's default text is white: on this background neither title nor numbers showed)
bar = GetScalarBar(GetColorTransferFunction("Theta"), view)
bar.Title = {bar_title!r}
bar.ComponentTitle = {bar_unit!r}
bar.TitleColor = [0.0, 0.0, 0.0]
bar.LabelColor = [0.0, 0.0, 0.0]
bar.TitleFontSize = 16
bar.LabelFontSize = 14
bar.DrawTickLabels = 1
bar.AddRangeLabels = 1
bar.AutomaticLabelFormat = 0
bar.LabelFormat = "%-#6.2e"
bar.RangeLabelFormat = "%-#6.2e"
bar.Visibility = 1

# the DEM: the particle frames (PVD of VTU point clouds), last frame, Point Gaussians of the true radius
dem = PVDReader(FileName=PARTICLES)
dem.UpdatePipelineInformation()
dem_now = ForceTime(Input=dem, ForcedTime=last_time(dem), IgnorePipelineTime=1)
particles = Show(dem_now, view)
particles.SetRepresentationType("Point Gaussian")
particles.ScaleByArray = 1
particles.SetScaleArray = ["POINTS", "radius"]
particles.GaussianRadius = 1.0
particles.ScaleTransferFunction.Points = [0.0, 0.0, 0.5, 0.0, 1.0, 1.0, 0.5, 0.0]
ColorBy(particles, ("POINTS", "wall"))
wall_lut = GetColorTransferFunction("wall")
wall_lut.RGBPoints = [0.0, 0.85, 0.33, 0.1, 1.0, 0.6, 0.6, 0.6]

view.ResetCamera()
camera = view.GetActiveCamera()
camera.SetViewUp(0.0, 1.0, 0.0)
view.ResetCamera()
Render(view)
SaveScreenshot(SCREENSHOT, view, ImageResolution=[{width}, {height}])
print("overlay written to", SCREENSHOT)
'''


BAR_TITLE = "Theta, granular temperature"
BAR_UNIT = "(m^2/s^2)"


def write_overlay_script(
    script: str | Path,
    foam_case: str | Path,
    particles_pvd: str | Path,
    screenshot: str | Path,
    size: tuple[int, int] = (1000, 700),
) -> Path:
    """Write the ParaView script for a case folder (its case.foam is created if missing) and a DEM PVD."""
    script, foam_case = Path(script), Path(foam_case)
    foam_file = foam_case / "case.foam" if foam_case.is_dir() else foam_case
    if not foam_file.exists():
        foam_file.touch()  # ParaView's OpenFOAM reader opens the case through an empty .foam file
    text = _TEMPLATE.format(
        script_name=script.name,
        foam=str(foam_file.resolve()),
        pvd=str(Path(particles_pvd).resolve()),
        png=str(Path(screenshot).resolve()),
        width=size[0],
        height=size[1],
        bar_title=BAR_TITLE,
        bar_unit=BAR_UNIT,
    )
    write_text_atomic(script, text)
    return script


def render(script: str | Path, timeout: float = 600.0) -> subprocess.CompletedProcess[str]:
    """Run the script with pvbatch under a virtual X server. Debian's pvbatch 5.11 now and then dies while
    probing OpenGL (vtkPVRenderingCapabilitiesInformation) before the script starts: one retry for that."""
    pvbatch, xvfb = shutil.which("pvbatch"), shutil.which("xvfb-run")
    if pvbatch is None or xvfb is None:
        raise FileNotFoundError(
            "ParaView's pvbatch or xvfb-run is missing: run `python3 -m pydriver setup --with-paraview`"
        )
    for _attempt in range(2):
        run = subprocess.run([xvfb, "-a", pvbatch, str(script)], capture_output=True, text=True, timeout=timeout)
        probing_crash = run.returncode != 0 and "RenderingCapabilities" in (run.stdout + run.stderr)
        if not probing_crash:
            break
    return run
