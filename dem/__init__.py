"""dem: a numba discrete-element code for frictionless linear spring-dashpot spheres (the paper's reference)."""

import hashlib
import os
import shutil
from pathlib import Path

from dem.version import __version__  # noqa: F401

KEEP_CACHES = 4  # kernel caches of older source versions kept (worktrees, branches), newest first


def _kernel_cache_dir() -> Path | None:
    """Point numba's on-disk cache at a folder named by a hash of all of dem's sources.

    Numba invalidates a cached kernel only when the kernel's own file changes: the step kernels in
    integrator.py inline the contact law of contact.py, and an edit there kept running the old law from
    the cache (seen: a changed Coulomb cap gave bit-identical results). A user's NUMBA_CACHE_DIR wins.
    """
    if os.environ.get("NUMBA_CACHE_DIR"):
        return None
    import numba

    here = Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for f in sorted(here.glob("*.py")):
        digest.update(f.name.encode() + b"\0" + f.read_bytes())
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "granular-mkt" / "numba"
    folder = base / digest.hexdigest()[:16]
    try:
        folder.mkdir(parents=True, exist_ok=True)
        os.utime(folder)
        old = sorted((d for d in base.iterdir() if d.is_dir()), key=lambda d: d.stat().st_mtime, reverse=True)
        for d in old[KEEP_CACHES:]:
            shutil.rmtree(d, ignore_errors=True)
    except OSError:  # a read-only home: numba's default (__pycache__ beside the sources) still works
        return None
    # read when each @njit(cache=True) is applied, i.e. at import below (numba.config sets its names at run time)
    numba.config.CACHE_DIR = str(folder)  # type: ignore[attr-defined]
    return folder


KERNEL_CACHE = _kernel_cache_dir()


def __getattr__(name):
    # lazy, so `import dem.contact` (used by pydriver) does not pull in the whole engine
    if name in ("run", "Result", "estimate_cost"):
        from . import runner

        return getattr(runner, name)
    if name in ("SimpleShear", "PlaneShear", "Cooling", "SCENES"):
        from . import scenes

        return getattr(scenes, name)
    raise AttributeError(name)
