"""`pydriver reproduce`: the paper's comparisons as figures, tables and a Markdown report.

This stage writes the theory figures (Figs. 2 and 4 from the closures) and the runaway table; the
OpenFOAM and DEM parts join as their issues land (see the report's "not yet" section).
"""

from __future__ import annotations

import os
import platform
import sys
import tempfile
import time
from importlib import metadata
from pathlib import Path

from pydriver import __version__, plots


def _versions() -> str:
    names = ["numpy", "scipy", "matplotlib", "numba", "meshio", "pyvista", "PyFoam", "fluids"]
    found = []
    for name in names:
        try:
            found.append(f"{name} {metadata.version(name)}")
        except metadata.PackageNotFoundError:
            found.append(f"{name} (not installed)")
    return f"pydriver {__version__}, Python {platform.python_version()}, " + ", ".join(found)


def _write_atomic(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    with os.fdopen(fd, "w") as handle:
        handle.write(text)
    os.replace(tmp, path)


def reproduce(out: str | Path = "results", size: str = "quick") -> int:
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    print(f"[reproduce] writing into {out} ({size})", flush=True)
    kstar = 1e5
    fig4 = plots.simple_shear_theory(out, kstar=kstar)
    print(f"[reproduce] {fig4.png.name}", flush=True)
    fig1 = plots.collision_frequency(out)
    print(f"[reproduce] {fig1.png.name}", flush=True)
    fig2 = plots.k_forms(out)
    print(f"[reproduce] {fig2.png.name}", flush=True)
    thresholds = plots.minimum_kstar_table(0.57)
    rows = "\n".join(f"| {e:g} | {k:.3g} |" for e, k in thresholds)
    last = fig4.findings["last_steady_phi"]
    runaway = "; ".join(f"e = {e:g}: {'none up to 0.62' if p is None else f'beyond phi = {p:.3f}'}"
                        for e, p in last.items())
    report = f"""# Modified kinetic theory: reproduction of the paper's comparisons

Paper: Physics of Fluids 29, 043302 (2017). Model as implemented: docs/model.md.
Software: {_versions()}.
Size: {size}. Wall time: {time.perf_counter() - start:.1f} s.

## Homogeneous simple shear, theory (Fig. 4)
![fig4]({fig4.png.name})

{fig4.caption} Data: `{fig4.csv.name}`.

Reading: MKT raises T* above KT where K < 1, increasingly with phi and with e (K falls as T rises).
At k* = {kstar:g} the MKT steady state ceases to exist ({runaway}): there the dissipation
T^1.5 exp(-b sqrt(T)) can no longer balance the heating ~ sqrt(T) (thermal runaway). The smallest
stiffness with a steady state at phi = 0.57:

| e | smallest k* |
|---|---|
{rows}

## Collision frequency (Fig. 1)
![fig1]({fig1.png.name})

{fig1.caption} Data: `{fig1.csv.name}`.

Reading: the paper says eq. 9 and Kumaran's expression agree to 7 % up to phi = 0.62. With Torquato's g0
(the paper's appendix) we find Kumaran's value {fig1.findings["ratio_at_0.62"]:.2f} times eq. 9 at
phi = 0.62 and {fig1.findings["ratio_at_0.5"]:.2f} times at phi = 0.5; even Enskog's rate (twice eq. 9)
is {fig1.findings["ratio_at_0.62"] / 2:.2f} times below Kumaran's at 0.62. We could not reproduce the
7 % agreement; the paper does not state the scaling of its nu*, which may differ from ours
(nu* = t_E^-1 d / sqrt(T), T per unit mass).

## The K correction (Fig. 2)
![fig2]({fig2.png.name})

{fig2.caption} Data: `{fig2.csv.name}`.

## Not yet in this report
DEM points on Fig. 4, the plane-shear profiles (Figs. 7-10), the configuration views (Fig. 6), the
regime probe (Fig. 3) and the error-against-run-time table come with the solver, DEM and driver work.
"""
    _write_atomic(out / "report.md", report)
    print(f"[reproduce] report: {out / 'report.md'} ({time.perf_counter() - start:.1f} s)", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(reproduce())
