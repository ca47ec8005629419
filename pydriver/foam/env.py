"""The run environment of the project's OpenFOAM programs, so that no user sources any bashrc.

Debian's OpenFOAM v1912 needs only WM_PROJECT_DIR=/usr/share/openfoam (its etc/ files) and an
LD_LIBRARY_PATH that holds the project's own libraries (build/lib); the project's programs are in
build/bin. Debian's /usr/share/openfoam/etc/bashrc is broken and is never sourced.
"""

from __future__ import annotations

import os
import shutil

from pydriver.setup_env import APPBIN, BUILD, DEBIAN_FOAM_DIR, LIBBIN, REPO  # noqa: F401  (where the setup built)

CASES = REPO / "foam_cases"
SOLVER = "granularFoam"


class FoamNotBuilt(RuntimeError):
    """The project's solver or libraries are missing: run the setup."""


def run_environment(base: dict[str, str] | None = None) -> dict[str, str]:
    """A copy of `base` (default os.environ) set up to run Debian's and the project's OpenFOAM programs."""
    env = dict(os.environ if base is None else base)
    env["WM_PROJECT_DIR"] = str(DEBIAN_FOAM_DIR)
    env.setdefault("USER", "root")
    env["LD_LIBRARY_PATH"] = ":".join(p for p in (str(LIBBIN), env.get("LD_LIBRARY_PATH", "")) if p)
    env["PATH"] = ":".join((str(APPBIN), env.get("PATH", "/usr/bin:/bin")))
    env["FOAM_USER_APPBIN"] = str(APPBIN)
    env["FOAM_USER_LIBBIN"] = str(LIBBIN)
    # Open MPI as root inside containers
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    # ranks that spin while waiting starve each other on a busy machine (20-cell plane shear, 2 ranks: 64 s -> 16 s)
    env.setdefault("OMPI_MCA_mpi_yield_when_idle", "1")
    return env


def program(name: str) -> str:
    """Full path of an OpenFOAM program: the project's build/bin first, then Debian's /usr/bin."""
    own = APPBIN / name
    if own.is_file():
        return str(own)
    found = shutil.which(name, path="/usr/bin:/bin")
    if found is None:
        raise FoamNotBuilt(
            f"OpenFOAM program '{name}' not found in {APPBIN} or /usr/bin: run `python3 -m pydriver setup`"
        )
    return found


def is_openfoam_application(path: str | os.PathLike) -> bool:
    """Whether a program is an OpenFOAM application: the project's (build/bin) or one linked to OpenFOAM's
    core library (every Debian OpenFOAM program is; /usr/bin/true, a script or another tool is not)."""
    from pathlib import Path

    path = Path(path).resolve()
    if path.parent == APPBIN.resolve():
        return True
    try:
        with open(path, "rb") as f:
            head = f.read(4)
            if head != b"\x7fELF":
                return False
            return b"libOpenFOAM.so" in f.read()
    except OSError:
        return False


def missing_build(closures_only: bool = False) -> str | None:
    """None when the solver, the closures utility and both libraries are built; else what is missing."""
    need = [APPBIN / "granularClosures", LIBBIN / "libgranularKineticTheory.so"]
    if not closures_only:
        need += [APPBIN / SOLVER, LIBBIN / "libgranularWallBCs.so"]
    missing = [str(p) for p in need if not p.is_file()]
    if shutil.which("blockMesh", path="/usr/bin") is None:
        missing.append("/usr/bin/blockMesh (Debian's openfoam package)")
    return ", ".join(missing) if missing else None
