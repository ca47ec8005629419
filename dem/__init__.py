"""dem: a numba discrete-element code for frictionless linear spring-dashpot spheres (the paper's reference)."""
from dem.version import __version__  # noqa: F401


def __getattr__(name):
    # lazy, so `import dem.contact` (used by pydriver) does not pull in the whole engine
    if name in ("run", "Result", "estimate_cost"):
        from . import runner
        return getattr(runner, name)
    if name in ("SimpleShear", "PlaneShear", "Cooling", "SCENES"):
        from . import scenes
        return getattr(scenes, name)
    raise AttributeError(name)
