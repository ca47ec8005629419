"""numba's cache is keyed on every DEM source file, not only the cached kernel's own.

Numba alone would keep integrator.py's compiled step (which inlines contact.py's law) after contact.py
changes; dem points the cache at a folder named by a hash of all of dem/*.py instead.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def _cache_dir(root: Path, env: dict[str, str]) -> str:
    out = subprocess.run(
        [sys.executable, "-c", "import dem; print(dem.KERNEL_CACHE)"],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return out.stdout.strip()


def test_editing_another_dem_file_changes_the_kernel_cache(tmp_path: Path) -> None:
    shutil.copytree(REPO / "dem", tmp_path / "dem", ignore=shutil.ignore_patterns("__pycache__"))
    env = {**os.environ, "PYTHONPATH": str(tmp_path), "XDG_CACHE_HOME": str(tmp_path / "cache")}
    env.pop("NUMBA_CACHE_DIR", None)
    first = _cache_dir(tmp_path, env)
    assert first == _cache_dir(tmp_path, env)  # same sources, same cache
    assert Path(first).is_dir() and Path(first).is_relative_to(tmp_path / "cache")
    contact = tmp_path / "dem" / "contact.py"
    contact.write_text(contact.read_text().replace("fmax = mu * max(fn, 0.0)", "fmax = mu * abs(fn)"))
    assert _cache_dir(tmp_path, env) != first  # the kernels inlining the law are compiled afresh
    env["NUMBA_CACHE_DIR"] = str(tmp_path / "mine")
    assert _cache_dir(tmp_path, env) == "None"  # a user's own cache folder is left alone


_RUN_BOTH_LAWS = """
import numba
numba.set_num_threads(2)
from dem.scenes import SimpleShear, build
from dem import integrator
for mu in (0.0, 0.3):
    s = build(SimpleShear(phi=0.5, e=0.9, kstar=1e5, d=1, rho=1, gammadot=1, T0=1, particles=500, strain=0.2,
                          mu=mu, threads=2)).system
    s.run(30)
misses = sum(sum(k.stats.cache_misses.values()) for ks in integrator._KERNELS.values() for k in ks)
hits = sum(sum(k.stats.cache_hits.values()) for ks in integrator._KERNELS.values() for k in ks)
print(misses, hits, len(integrator._sweep.signatures))
"""


def test_a_second_process_loads_the_law_specialised_kernels_from_the_cache() -> None:
    """The kernels are closures over (friction, tracking) bools and call literal-dispatched functions:
    numba keys a closure's cache on its cell values, so a second process compiles nothing."""
    env = {**os.environ}
    env.pop("NUMBA_CACHE_DIR", None)

    def run() -> list[str]:
        return subprocess.run(
            [sys.executable, "-c", _RUN_BOTH_LAWS], cwd=REPO, env=env, capture_output=True, text=True, check=True
        ).stdout.split()

    run()  # compiles into dem's cache folder unless it is warm already
    misses, hits, compiled = (int(v) for v in run())
    assert misses == 0 and hits >= 4, (misses, hits)  # forces and advance of both laws, from the cache
    assert compiled == 0  # the block sweep was not compiled in this process either
