"""The one-command setup: OpenFOAM v1912 from Debian, its headers and wmake, the project's C++, the venv.

Standard library only: this module runs under the system Python before the virtual environment exists.
Every step is idempotent and skipped (in well under a second) when its stamp says it is done.
Route and pitfalls: docs/openfoam-build.md.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
VENV = REPO / ".venv"
BUILD = REPO / "build"
APPBIN = BUILD / "bin"
LIBBIN = BUILD / "lib"
FOAM_SOURCES = REPO / "foam_cases" / "src"
# A user's dissipation model in a library of its own, loaded by controlDict's libs (tests/foam/test_user_model.py)
USER_MODEL_TEST = REPO / "tests" / "foam" / "userModel"
# Downloaded and extracted OpenFOAM sources are shared by every checkout on the machine.
CACHE = Path(os.environ.get("GRANULAR_CACHE", Path.home() / ".cache" / "granular-mkt"))
OPENFOAM_VERSION = "1912.200626"
OPENFOAM_SRC = CACHE / "OpenFOAM-v1912"
DEBIAN_FOAM_DIR = Path("/usr/share/openfoam")
# Where the setup records this checkout, so that a case folder copied anywhere finds the build (its Allrun)
BUILD_RECORD = Path(os.environ.get("XDG_CONFIG_HOME") or Path.home() / ".config") / "granular-mkt" / "root"
# The one tutorial the twoPhaseEulerFoam MKT test and foam_cases/fluidisedBedMKT start from.
FLUIDISED_BED = "tutorials/multiphase/twoPhaseEulerFoam/RAS/fluidisedBed"
PARAVIEW_PACKAGES = ("paraview", "xvfb")  # only with `setup --with-paraview`
APT_PACKAGES = ["openfoam", "g++", "make", "flex", "bzip2", "libopenmpi-dev", "lammps"]
DEB_SRC_FILE = Path("/etc/apt/sources.list.d/granular-mkt-src.sources")
# Library folders under the OpenFOAM tree that have no Make/ and so are skipped by wmakeLnIncludeAll.
EXTRA_LNINCLUDE = [
    "src/TurbulenceModels/phaseCompressible",
    "src/TurbulenceModels/phaseIncompressible",
]


INTERRUPT_GRACE_S = 300.0  # how long an interrupted step's program may take to stop (dpkg finishing a package)


class SetupError(RuntimeError):
    """A setup step failed; the message names the step and what to do."""


def _say(message: str) -> None:
    print(f"[setup] {message}", flush=True)


def _run(
    step: str,
    cmd: list[str] | str,
    hint: str,
    env: dict[str, str] | None = None,
    cwd: Path | None = None,
    log: Path | None = None,
) -> None:
    """Run one command of a step; on failure raise SetupError naming the step, the hint and the log tail."""
    shell = isinstance(cmd, str)
    try:
        proc = subprocess.Popen(
            cmd,
            shell=shell,
            env=env,
            cwd=cwd,
            text=True,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            executable="/bin/bash" if shell else None,
        )
    except FileNotFoundError as exc:
        raise SetupError(f"step '{step}' failed: {exc}. {hint}") from None
    try:
        output, _ = proc.communicate()
    except KeyboardInterrupt:
        _let_finish(step, proc)
        raise
    if log is not None:
        log.parent.mkdir(parents=True, exist_ok=True)
        log.write_text(output)
    if proc.returncode != 0:
        tail = "\n".join(output.strip().splitlines()[-15:])
        where = f" (full log: {log})" if log else ""
        raise SetupError(f"step '{step}' failed with exit code {proc.returncode}{where}:\n{tail}\n-> {hint}")


def _let_finish(step: str, proc: subprocess.Popen[str]) -> None:
    """Ctrl-C during a step: the program is given INTERRUPT_GRACE_S to stop by itself, instead of subprocess's
    SIGKILL 0.25 s later (apt-get and dpkg killed outright leave dpkg's database half-configured). A terminal's
    Ctrl-C has reached it too; one that reached only this process is passed on after 2 s. A second Ctrl-C
    kills it at once."""
    _say(f"interrupted: letting step '{step}' stop cleanly (Ctrl-C again to kill it now)")
    try:
        try:
            proc.communicate(timeout=2.0)
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGINT)
            proc.communicate(timeout=INTERRUPT_GRACE_S)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
    except KeyboardInterrupt:
        proc.kill()
        proc.communicate()


def _stamp_ok(stamp: Path, key: str) -> bool:
    return stamp.is_file() and stamp.read_text() == key


def _write_stamp(stamp: Path, key: str) -> None:
    stamp.parent.mkdir(parents=True, exist_ok=True)
    tmp = stamp.with_suffix(".tmp")
    tmp.write_text(key)
    tmp.replace(stamp)


def _tree_hash(root: Path, patterns: tuple[str, ...]) -> str:
    digest = hashlib.sha256()
    for path in sorted(p for pat in patterns for p in root.rglob(pat)):
        if "lnInclude" in path.parts or any(part.startswith("linux64") for part in path.parts):
            continue
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


# ---------------------------------------------------------------- step 1: Debian packages
def install_debian_packages(extra: tuple[str, ...] = ()) -> None:
    missing = [
        p
        for p in (*APT_PACKAGES, *extra)
        if subprocess.run(["dpkg-query", "-W", "-f=${Status}", p], capture_output=True, text=True).stdout
        != "install ok installed"
    ]
    if not missing:
        return
    if os.geteuid() != 0:
        raise SetupError(
            f"step 'apt' needs root to install {' '.join(missing)}: run the setup as root, "
            f"or install them with: sudo apt-get install {' '.join(missing)}"
        )
    _say(f"installing Debian packages: {' '.join(missing)}")
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    _run("apt", ["apt-get", "update", "-qq"], "check the network access to Debian's mirrors", env=env)
    _run("apt", ["apt-get", "install", "-y", "-qq", *missing], "see the apt output above", env=env)


# ---------------------------------------------------------------- step 2: OpenFOAM sources (headers, wmake)
def _ensure_deb_src() -> None:
    listed = Path("/etc/apt/sources.list.d")
    for f in [Path("/etc/apt/sources.list"), *listed.glob("*.sources"), *listed.glob("*.list")]:
        if f.is_file() and any(
            line.strip().startswith(("deb-src", "Types: deb-src", "Types: deb deb-src"))
            for line in f.read_text().splitlines()
        ):
            return
    main = listed / "debian.sources"
    if not main.is_file():
        raise SetupError(
            "step 'deb-src' failed: no /etc/apt/sources.list.d/debian.sources to copy the "
            "mirror from; add a deb-src entry for bookworm main by hand"
        )
    stanza = main.read_text().split("\n\n")[0]
    lines = [
        ("Types: deb-src" if ln.startswith("Types:") else ln) for ln in stanza.splitlines() if not ln.startswith("#")
    ]
    DEB_SRC_FILE.write_text("\n".join(lines) + "\n")
    _run("deb-src", ["apt-get", "update", "-qq"], "check the deb-src entry in " + str(DEB_SRC_FILE))


def fetch_openfoam_sources() -> None:
    stamp = OPENFOAM_SRC / ".granular-extracted"
    if _stamp_ok(stamp, OPENFOAM_VERSION):
        return
    CACHE.mkdir(parents=True, exist_ok=True)
    tarball = CACHE / f"openfoam_{OPENFOAM_VERSION}.orig.tar.bz2"
    if not tarball.is_file():
        if os.geteuid() != 0:
            raise SetupError(
                "step 'source' needs root once, to add a deb-src entry and download Debian's openfoam source package"
            )
        _ensure_deb_src()
        _say("downloading Debian's openfoam source package (45 MB) for its headers and wmake")
        _run(
            "source",
            ["apt-get", "source", "--download-only", "openfoam"],
            "check that the deb-src entry reaches Debian's mirror",
            cwd=CACHE,
        )
        found = sorted(CACHE.glob("openfoam_*.orig.tar.*"))
        if not found:
            raise SetupError("step 'source' failed: apt-get source wrote no openfoam_*.orig.tar.* in " + str(CACHE))
        found[-1].rename(tarball)
    _say("extracting the OpenFOAM sources (without tutorials and doc)")
    tmp = CACHE / "extract.tmp"
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir()
    _run(
        "extract",
        ["tar", "-xjf", str(tarball), "-C", str(tmp), "--exclude=*/tutorials", "--exclude=*/doc"],
        f"the tarball may be corrupt: delete {tarball} and run the setup again",
    )
    top = [p for p in tmp.iterdir() if p.is_dir()]
    if len(top) != 1:
        raise SetupError(f"step 'extract' failed: expected one folder in the tarball, found {top}")
    shutil.rmtree(OPENFOAM_SRC, ignore_errors=True)
    top[0].rename(OPENFOAM_SRC)
    tmp.rmdir()
    _write_stamp(stamp, OPENFOAM_VERSION)


def extract_fluidised_bed_tutorial() -> None:
    """Debian's fluidisedBed tutorial (twoPhaseEulerFoam), alone, into the extracted tree."""
    target = OPENFOAM_SRC / FLUIDISED_BED
    stamp = target / ".granular-extracted"
    if _stamp_ok(stamp, OPENFOAM_VERSION):
        return
    tarball = CACHE / f"openfoam_{OPENFOAM_VERSION}.orig.tar.bz2"
    _say("extracting the twoPhaseEulerFoam fluidisedBed tutorial")
    tmp = CACHE / "extract-tutorial.tmp"
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir()
    _run(
        "tutorial",
        ["tar", "-xjf", str(tarball), "-C", str(tmp), "--wildcards", f"*/{FLUIDISED_BED}"],
        f"the tarball may be corrupt: delete {tarball} and run the setup again",
    )
    found = list(tmp.glob(f"*/{FLUIDISED_BED}"))
    if len(found) != 1:
        raise SetupError(f"step 'tutorial' failed: no {FLUIDISED_BED} in {tarball}")
    shutil.rmtree(target, ignore_errors=True)
    target.parent.mkdir(parents=True, exist_ok=True)
    found[0].rename(target)
    shutil.rmtree(tmp)
    _write_stamp(stamp, OPENFOAM_VERSION)


def build_environment() -> dict[str, str]:
    """The environment of the extracted tree's etc/bashrc, with the project's own bin and lib folders."""
    script = (
        f"export USER=${{USER:-root}}; set +eu; "
        f"export FOAM_USER_APPBIN={APPBIN} FOAM_USER_LIBBIN={LIBBIN}; "
        f"source {OPENFOAM_SRC}/etc/bashrc WM_PROJECT_USER_DIR={BUILD / 'user'} >/dev/null 2>&1; "
        f"export FOAM_USER_APPBIN={APPBIN} FOAM_USER_LIBBIN={LIBBIN}; env -0"
    )
    out = subprocess.run(["bash", "-c", script], capture_output=True, check=True).stdout
    env = dict(item.split("=", 1) for item in out.decode().split("\0") if "=" in item)
    if "WM_PROJECT_DIR" not in env:
        raise SetupError(
            f"step 'environment' failed: sourcing {OPENFOAM_SRC}/etc/bashrc set no "
            f"WM_PROJECT_DIR; delete {OPENFOAM_SRC} and run the setup again"
        )
    env["LD_LIBRARY_PATH"] = f"{LIBBIN}:{env.get('LD_LIBRARY_PATH', '')}"
    return env


def build_wmake_and_headers() -> None:
    stamp = OPENFOAM_SRC / ".granular-wmake-built"
    if _stamp_ok(stamp, OPENFOAM_VERSION):
        return
    env = build_environment()
    logs = CACHE / "logs"
    _say("building wmake's tools")
    _run(
        "wmake",
        [str(OPENFOAM_SRC / "wmake/src/Allmake")],
        "see the log; g++, make and flex are needed",
        env=env,
        cwd=OPENFOAM_SRC / "wmake/src",
        log=logs / "wmake.log",
    )
    _say("making the lnInclude folders of the OpenFOAM sources")
    _run(
        "lnInclude", ["wmakeLnIncludeAll", "src"], "see the log", env=env, cwd=OPENFOAM_SRC, log=logs / "lnInclude.log"
    )
    for folder in EXTRA_LNINCLUDE:
        _run(
            "lnInclude",
            ["wmakeLnInclude", folder],
            "see the log",
            env=env,
            cwd=OPENFOAM_SRC,
            log=logs / "lnInclude-extra.log",
        )
    _write_stamp(stamp, OPENFOAM_VERSION)


# ---------------------------------------------------------------- step 3: the project's C++
def _wmake_targets() -> list[Path]:
    """Libraries first (solvers link them), each folder with a Make/files; then the user-model test library."""
    targets = sorted(p.parent.parent for p in FOAM_SOURCES.rglob("Make/files")) + [USER_MODEL_TEST]
    return sorted(targets, key=lambda p: 0 if "LIB" in (p / "Make/files").read_text() else 1)


def build_project_cpp() -> None:
    targets = _wmake_targets()
    key = OPENFOAM_VERSION + "".join(
        _tree_hash(root, ("*.C", "*.H", "files", "options")) for root in (FOAM_SOURCES, USER_MODEL_TEST)
    )
    stamp = BUILD / ".cpp-built"
    if _stamp_ok(stamp, key):
        return
    env = build_environment()
    APPBIN.mkdir(parents=True, exist_ok=True)
    LIBBIN.mkdir(parents=True, exist_ok=True)
    for target in targets:
        name = target.relative_to(FOAM_SOURCES if FOAM_SOURCES in target.parents else REPO)
        _say(f"building {name}")
        kind = ["libso"] if "LIB" in (target / "Make/files").read_text() else []
        log = BUILD / "logs" / f"wmake-{str(name).replace('/', '-')}.log"
        try:
            _run(
                f"build {name}",
                ["wmake", *kind],
                "fix the compile error shown (log kept)",
                env=env,
                cwd=target,
                log=log,
            )
        except SetupError:
            # wmake's Make/<platform> files can come out empty on a first build (seen once on a fresh
            # machine: 'sed: can't read Make/.../files', then a link without objects): clear them, try once more
            shutil.rmtree(target / "Make" / env.get("WM_OPTIONS", "linux64GccDPInt32Opt"), ignore_errors=True)
            _say(f"building {name} again, its Make/{env.get('WM_OPTIONS', '')} files cleared")
            _run(
                f"build {name}",
                ["wmake", *kind],
                "fix the compile error shown (log kept)",
                env=env,
                cwd=target,
                log=log,
            )
    _write_stamp(stamp, key)


def record_build(record: Path = BUILD_RECORD) -> None:
    """Write this checkout's path into `record` (foam_cases/*/Allrun read it when the case is not in the tree)."""
    if record.is_file() and record.read_text().strip() == str(REPO):
        return
    record.parent.mkdir(parents=True, exist_ok=True)
    tmp = record.with_suffix(".tmp")
    tmp.write_text(f"{REPO}\n")
    tmp.replace(record)


# ---------------------------------------------------------------- step 4: the virtual environment
def install_venv() -> None:
    pyproject = REPO / "pyproject.toml"
    key = hashlib.sha256(pyproject.read_bytes()).hexdigest() + sys.version
    stamp = VENV / ".granular-installed"
    if _stamp_ok(stamp, key):
        return
    if not (VENV / "bin" / "python").exists():
        _say(f"creating the virtual environment {VENV}")
        _run(
            "venv",
            [sys.executable, "-m", "venv", str(VENV)],
            "install Python's venv module (Debian: apt-get install python3-venv)",
        )
    _say("installing the project, its dependencies and the test tools into the virtual environment")
    pip = [str(VENV / "bin" / "python"), "-m", "pip", "install", "-q", "--disable-pip-version-check"]
    # the `test` extra (pyproject.toml): pytest, hypothesis, import-linter, ruff, mypy, clang-format, pre-commit
    _run("pip", [*pip, "-e", f"{REPO}[test]"], "check the network access to PyPI", log=BUILD / "logs" / "pip.log")
    _write_stamp(stamp, key)


def setup(verbose: bool = True, with_paraview: bool = False) -> float:
    """Run every step; return the wall time in seconds. with_paraview: also Debian's paraview and xvfb (the
    overlay test renders with pvbatch headless; about a minute to install)."""
    start = time.perf_counter()
    steps = [
        lambda: install_debian_packages(PARAVIEW_PACKAGES if with_paraview else ()),
        fetch_openfoam_sources,
        extract_fluidised_bed_tutorial,
        build_wmake_and_headers,
        build_project_cpp,
        record_build,
        install_venv,
    ]
    for step in steps:
        step()
    wall = time.perf_counter() - start
    if verbose:
        _say(f"ready in {wall:.1f} s (solver in {APPBIN}, venv in {VENV})")
    return wall


def main(argv: list[str] | None = None) -> int:
    args = list(argv or [])
    unknown = [a for a in args if a != "--with-paraview"]
    if unknown:
        print(f"setup: error: unknown option {unknown[0]!r}: allowed --with-paraview", file=sys.stderr)
        return 2
    try:
        setup(with_paraview="--with-paraview" in args)
    except SetupError as exc:
        print(f"setup: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:  # one line, not a traceback; each finished step's stamp is kept
        from pydriver.arguments import EXIT_INTERRUPTED, forget_interrupt_seen_in_exec

        forget_interrupt_seen_in_exec()
        print(
            "setup: interrupted: the steps completed are kept, and rerunning the same command continues",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    return 0


if __name__ == "__main__":
    sys.exit(main())
