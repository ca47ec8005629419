"""`pydriver reproduce [--quick | --full] [--out DIR]`: the paper's comparisons, with figures, tables and a report.

Every run goes through a resumable sweep under DIR/sweeps/, so a reproduction killed at any point picks
up where it stopped. Parts, in order (data flows one way: runs -> tables -> figures -> report):
  1. theory: Figs. 1, 2 and the runaway table (closures only);
  2. simple shear, continuum: the OpenFOAM solver for KT, MKT, EKT over e and phi (Fig. 4 curves);
  3. simple shear, DEM: the bundled DEM at selected (e, phi) (Fig. 4 points, Fig. 3 regime probe);
  4. plane shear, DEM: e = 0.95 and 0.9 (Figs. 6-10 reference);
  5. specularity: Psi fitted so that the steady MKT solution has the DEM's wall slip (the paper's choice);
  6. plane shear, continuum: OpenFOAM KT, MKT, EKT at that Psi (Figs. 7-10);
  7. mesh refinement of the OpenFOAM plane shear (error against run time);
  8. figures, the error-against-run-time table and the report.
"""

from __future__ import annotations

import math
import platform
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from pydriver import __version__
from pydriver.atomic import write_text_atomic
from pydriver.report import plots
from pydriver.study.comparison import Profile, dem_wall_slip, profile_errors, read_csv_columns, relative_error
from pydriver.study.sweeps import SweepSummary, run_sweep, sweep_from_dict
from pydriver.theory.scene import PlaneShearScene, SimpleShearScene

#: the paper's material and boxes: the scene model's defaults (d, rho, e; the plane shear's U, H, L, W and its
#: 695 wall particles, Table II; the k* of each scene). A size below replaces a scene key where it names one.
SHEAR_SCENE = SimpleShearScene()
PLANE_SCENE = PlaneShearScene()


def _default_kstar(scene: SimpleShearScene | PlaneShearScene) -> float:
    """A scene's default k*: a number (k* and k_n are alternatives; the defaults give k*)."""
    if scene.kstar is None:
        raise ValueError(f"{scene.NAME}: the scene's defaults give no k*")
    return scene.kstar


SHEAR_KSTAR = _default_kstar(SHEAR_SCENE)
PLANE_KSTAR = _default_kstar(PLANE_SCENE)
WALL_COUNT = PLANE_SCENE.wall_count  # the paper's glued particles (both walls); N_free = N - 695 gives its phi


@dataclass(frozen=True)
class Sizes:
    """What a reproduction runs. `quick` fits 15 minutes on 2 cores; `full` is the paper's size."""

    # fmt: off
    name: str
    shear_e: tuple[float, ...] = plots.PAPER_RESTITUTIONS
    shear_phi: tuple[float, ...] = tuple(np.round(np.linspace(0.05, 0.62, 12), 4))
    kstar: float = SHEAR_KSTAR                           # simple shear stiffness (Fig. 4): 1e5
    dem_shear_e: tuple[float, ...] = (0.7, 0.9)
    dem_shear_phi: tuple[float, ...] = (0.2, 0.4, 0.5, 0.57)
    dem_shear_particles: int = 500
    dem_shear_strain: float = 30.0
    plane_e: tuple[float, ...] = (0.95, 0.9)
    plane_phi_mean: float = 0.456                        # the paper's 7500 particles
    plane_density_phi: tuple[float, ...] = ()            # more phi_mean at e = 0.9 (the paper's 0.19, 0.35)
    plane_density_time: float = 0.0                      # their s of shear (0: plane_time); looser boxes
                                                         # relax for longer (docs/dem.md)
    plane_walls: tuple[str, ...] = ()                    # more wall lattices at every e, plane_phi_mean (the
                                                         # paper gives none; docs/dem.md "Plane shear walls")
    dem_shear_kstar_alt: float | None = None             # DEM simple shear again at e = 0.9, this k*
    plane_L: float = 0.1                                 # box length and width (the profiles are 1D in y)
    plane_W: float = 0.05
    plane_time: float = 20.0                             # s of shear after the elastic phase; the paper's box
                                                         # relaxes for ~150 s at e = 0.9 (docs/dem.md): full
                                                         # runs 360 s, averaged over the second half
    plane_kstar: float = PLANE_KSTAR                     # 2e5; with gammadot = U/H: k_n = 276 N/m
    plane_cells: int = 40
    mesh_cells: tuple[int, ...] = (10, 20, 40, 80)
    threads: int = 2
    probe_e: float = 0.9                                 # the representative simple-shear point: stiffness
    probe_phi: float = 0.5                               # scan, system size, DEM error against run length
    stiffness_kstars: tuple[float, ...] = (2e4, 1e5, 1e6)
    size_particles: tuple[int, ...] = (250,)             # besides dem_shear_particles, for the size effect
    fit_time_limit: float = 120.0                        # s for all BVP solves of one specularity fit
    stability: str = "quick"                             # the stability matrix: full | quick | smoke
    kmap_kstars: tuple[float, ...] = ()                  # the k* map's other stiffnesses (kstar's points are
                                                         # the DEM simple shear's): DEM at N, strain above
    kmap_e: tuple[float, ...] = ()                       # their e and phi; empty: the map's grid at that k*
    kmap_phi: tuple[float, ...] = ()                     # (pydriver.report.kstar_map.GRID)
    # fmt: on

    def plane_scene(self, **changes: Any) -> PlaneShearScene:
        """The plane-shear box of these sizes: the scene's defaults with plane_L, plane_W, plane_kstar and
        plane_phi_mean (and CHANGES, scene keys)."""
        return PLANE_SCENE.with_(
            **{
                "L": self.plane_L,
                "W": self.plane_W,
                "kstar": self.plane_kstar,
                "phi_mean": self.plane_phi_mean,
                **changes,
            }
        )

    def describe(self) -> str:
        box = self.plane_scene()
        n_free = round(self.plane_phi_mean * box.L * box.H * box.W / (math.pi * box.d**3 / 6))
        return (
            f"{self.name}: simple-shear continuum e = {list(self.shear_e)}, {len(self.shear_phi)} values of phi "
            f"in [{min(self.shear_phi)}, {max(self.shear_phi)}], k* = {self.kstar:g}; DEM simple shear "
            f"N = {self.dem_shear_particles}, strain {self.dem_shear_strain:g}, e = {list(self.dem_shear_e)}, "
            f"phi = {list(self.dem_shear_phi)}; DEM plane shear box {self.plane_L} x {box.H:g} x {self.plane_W} m "
            f"({n_free} free particles, phi_mean = {self.plane_phi_mean}), {self.plane_time:g} s of shear, "
            f"k* = {self.plane_kstar:g}"
            + (
                f"; also phi_mean = {list(self.plane_density_phi)} at e = 0.9, "
                f"{self.plane_density_time or self.plane_time:g} s"
                if self.plane_density_phi
                else ""
            )
            + f"; OpenFOAM plane shear {self.plane_cells} cells; mesh study "
            f"{list(self.mesh_cells)} cells"
        )


# quick: DEM runs long enough to pass their own steady test (N = 2000, strain 60: 1000 particles cannot
# start at phi = 0.57; a plane-shear box 10 x 20 x 5 cm sheared 240 s, whose core settles by ~90 s: at
# 5 cm in x the core T wanders for minutes and the test fails at 240 and 480 s alike, docs/dem.md),
# within 15 minutes on 2 cores (one DEM thread: at ~1000 particles the two-thread step is slower than one)
QUICK = Sizes(
    "quick",
    dem_shear_particles=2000,
    dem_shear_strain=60.0,
    dem_shear_phi=(0.2, 0.5, 0.57),
    size_particles=(1000,),
    plane_L=0.1,
    plane_W=0.05,
    plane_time=240.0,
    threads=1,
)
FULL = Sizes(
    "full",
    shear_phi=tuple(np.round(np.linspace(0.05, 0.62, 24), 4)),
    dem_shear_e=plots.PAPER_RESTITUTIONS,
    dem_shear_phi=(0.1, 0.2, 0.3, 0.4, 0.5, 0.55, 0.57, 0.6),
    dem_shear_particles=2000,
    dem_shear_strain=100.0,
    plane_L=PLANE_SCENE.L,
    plane_W=PLANE_SCENE.W,
    plane_time=360.0,
    plane_density_phi=(0.19, 0.35),
    plane_density_time=600.0,
    plane_walls=("square",),
    dem_shear_kstar_alt=2e5,
    mesh_cells=(10, 20, 40, 80, 160),
    stability="quick",
    stiffness_kstars=(2e4, 5e4, 1e5, 2e5, 5e5, 1e6),
    size_particles=(1000,),
    kmap_kstars=(2e4, 1e6, 1e7),
)
# seconds-scale, for the end-to-end test: every part runs for real, on tiny systems
TEST = Sizes(
    "test",
    shear_e=(0.9,),
    shear_phi=(0.3, 0.5),
    dem_shear_e=(0.9,),
    dem_shear_phi=(0.3,),
    dem_shear_particles=64,
    dem_shear_strain=2.0,
    plane_e=(0.9,),
    plane_L=0.05,
    plane_W=0.05,
    plane_time=1.0,
    plane_cells=10,
    mesh_cells=(5, 10),
    threads=1,
    stability="smoke",
    probe_e=0.9,
    probe_phi=0.3,
    stiffness_kstars=(2e4,),
    size_particles=(32,),
    plane_density_phi=(0.3,),
    plane_density_time=1.5,
    plane_walls=("square",),
    dem_shear_kstar_alt=2e5,
    kmap_kstars=(2e4,),
    kmap_e=(0.9,),
    kmap_phi=(0.3,),
)
SIZES = {"quick": QUICK, "full": FULL, "test": TEST}


def _say(message: str) -> None:
    print(f"[reproduce] {message}", flush=True)


def _versions() -> str:
    names = ["numpy", "scipy", "matplotlib", "numba", "meshio", "pyvista", "PyFoam", "fluids"]
    found = []
    for name in names:
        try:
            found.append(f"{name} {metadata.version(name)}")
        except metadata.PackageNotFoundError:
            found.append(f"{name} (not installed)")
    return f"pydriver {__version__}, Python {platform.python_version()}, OpenFOAM v1912 (Debian), " + ", ".join(found)


def _sweep(out: Path, name: str, spec: dict[str, Any], workers: int) -> tuple[SweepSummary, list[dict[str, Any]]]:
    from pydriver.study.sweeps import read_result

    sweep = sweep_from_dict(spec, source=f"reproduce:{name}")
    start = time.perf_counter()
    # a point another part already ran (the stiffness scan's k* on the k* map, at the grid's e and phi) is
    # copied from that part's sweep, not run twice
    others = sorted(p for p in (out / "sweeps").glob("*") if p.is_dir() and p.name != name)
    summary = run_sweep(sweep, out / "sweeps" / name, workers=workers, progress=False, reuse_from=others)
    records = [r for c in sweep.cases() if (r := read_result(out / "sweeps" / name / "cases" / c.case_id))]
    reused = f", {summary.cases_reused} of them from other parts" if summary.cases_reused else ""
    _say(
        f"{name}: {summary.cases_total} cases ({summary.cases_skipped} found complete{reused}, "
        f"{summary.cases_done} run, {summary.cases_failed} failed) in {time.perf_counter() - start:.0f} s"
    )
    for failure in summary.failures:
        _say(f"  failed: {failure['case_id']}: {failure['reason'][:300]}")
    for text in summary.warnings:
        _say(f"  warning (some cases): {text}")
    return summary, records


def plane_particles(sizes: Sizes, phi_mean: float | None = None) -> int:
    """DEM particle count (free + the scene's wall_count, the paper's 695) giving phi_mean over the box."""
    phi_mean = sizes.plane_phi_mean if phi_mean is None else phi_mean
    box = sizes.plane_scene()
    n_free = round(phi_mean * box.L * box.H * box.W / (math.pi * box.d**3 / 6))
    return n_free + box.wall_count


def _dem_frames_every(sizes: Sizes, e: float) -> int:
    """Steps between particle frames so that about five frames span the run (start ... steady state)."""
    from dem.contact import contact_time, kn_from_kstar

    box = sizes.plane_scene()
    m = box.rho * math.pi * box.d**3 / 6
    kn = kn_from_kstar(sizes.plane_kstar, box.rho, box.d, box.U / box.H)
    dt = contact_time(kn, e, m / 2) / 50
    return max(1, int((sizes.plane_time + 1.0) / dt / 4))


# tuple sizes that may be empty (no extra boxes); every other list needs a value (min() of none fails later)
_MAY_BE_EMPTY = ("plane_density_phi", "plane_walls")


def _check_size(key: str, text: str, value: Any) -> None:
    """One --set size, refused by name before the reproduction starts: a non-empty list unless it may be empty,
    numbers finite and positive (counts at least 1), words from their list."""
    from dem.boundaries import WALL_LATTICES
    from pydriver.study.stability import LEVELS
    from pydriver.theory.validation import ParameterError

    items = value if isinstance(value, tuple) else (value,)
    if isinstance(value, tuple) and not value and key not in _MAY_BE_EMPTY:
        raise ParameterError(key, text, "a non-empty comma-separated list")
    allowed = {"stability": LEVELS, "plane_walls": WALL_LATTICES}.get(key)
    for item in items:
        if allowed is not None and item not in allowed:
            raise ParameterError(
                key, text, "one of " + ", ".join(allowed) + (" (comma-separated)" if isinstance(value, tuple) else "")
            )
        if isinstance(item, (int, float)) and not (math.isfinite(item) and item > 0):
            raise ParameterError(
                key,
                text,
                "positive finite numbers"
                if isinstance(value, tuple)
                else f"a positive finite {'whole ' if isinstance(item, int) else ''}number",
            )


def sizes_with(size: str, overrides: dict[str, str] | None = None) -> Sizes:
    """A named size with some fields replaced (`reproduce --set dem_shear_strain=50`); the report shows them."""
    import dataclasses

    from pydriver.theory.validation import ParameterError

    sizes = SIZES[size]
    if not overrides:
        return sizes
    fields = {f.name: f for f in dataclasses.fields(Sizes) if f.name != "name"}
    changed: dict[str, Any] = {}
    for key, text in overrides.items():
        if key not in fields:
            raise ParameterError("--set", key, "one of " + ", ".join(sorted(fields)))
        default = getattr(sizes, key)
        try:
            if isinstance(default, tuple):
                kind = str if "str" in str(fields[key].type) else type(default[0]) if default else float
                value: Any = tuple(kind(v) for v in text.split(",") if v.strip())
            elif isinstance(default, bool) or isinstance(default, str):
                value = text
            elif isinstance(default, int):
                value = int(text)
            else:
                value = float(text)
        except ValueError:
            raise ParameterError(key, text, f"a value like {default!r} (tuples comma-separated)") from None
        _check_size(key, text, value)
        changed[key] = value
    label = sizes.name + " with " + ", ".join(f"{k} = {v}" for k, v in changed.items())
    return dataclasses.replace(sizes, name=label, **changed)


def reproduce(out: str | Path = "results", size: str = "quick", overrides: dict[str, str] | None = None) -> int:
    sizes = sizes_with(size, overrides)
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    wall0 = time.perf_counter()
    _say(f"writing into {out}; sizes {sizes.describe()}")
    findings: dict[str, Any] = {}
    timing: dict[str, float] = {}

    failed: list[str] = []

    def part(name: str) -> float:
        timing[name] = time.perf_counter()
        _say(f"part {len(timing)}: {name}")
        return timing[name]

    def sweep(name: str, spec: dict[str, Any], workers: int) -> list[dict[str, Any]]:
        summary, records = _sweep(out, name, spec, workers)
        failed.extend(f"{name}/{f['case_id']}: {f['reason'][:200]}" for f in summary.failures)
        return records

    # 1. theory ------------------------------------------------------------------------------------
    part("theory")
    fig1 = plots.collision_frequency(out)
    fig2 = plots.k_forms(out)
    fig4_theory = plots.simple_shear_theory(out, kstar=sizes.kstar)
    thresholds = plots.minimum_kstar_table(0.57)

    # 2. simple shear, OpenFOAM --------------------------------------------------------------------
    part("simple shear, OpenFOAM (KT, MKT, EKT)")
    shear_foam = sweep(
        "simple-shear-openfoam",
        {
            "scene": "simple-shear",
            "model": ["kt", "mkt", "ekt"],
            "parameters": {"e": list(sizes.shear_e), "phi": list(sizes.shear_phi), "kstar": sizes.kstar},
        },
        workers=2,
    )

    # 3. simple shear, DEM -------------------------------------------------------------------------
    part("simple shear, DEM")
    shear_dem = sweep(
        "simple-shear-dem",
        {
            "scene": "simple-shear",
            "model": "dem",
            "parameters": {
                "e": list(sizes.dem_shear_e),
                "phi": list(sizes.dem_shear_phi),
                "kstar": sizes.kstar,
                "particles": sizes.dem_shear_particles,
                "strain": sizes.dem_shear_strain,
                "threads": 1,
            },
        },
        workers=2,
    )
    # continuum at exactly the DEM's points, for the error table
    shear_foam_at_dem = sweep(
        "simple-shear-openfoam-at-dem",
        {
            "scene": "simple-shear",
            "model": ["kt", "mkt", "ekt"],
            "parameters": {"e": list(sizes.dem_shear_e), "phi": list(sizes.dem_shear_phi), "kstar": sizes.kstar},
        },
        workers=2,
    )

    # 3b. the representative point: stiffness scan and system size ------------------------------------
    part("simple shear, DEM: stiffness scan and system size")
    probe = {"e": sizes.probe_e, "phi": sizes.probe_phi, "strain": sizes.dem_shear_strain, "threads": 1}
    stiffness_dem = sweep(
        "simple-shear-dem-stiffness",
        {
            "scene": "simple-shear",
            "model": "dem",
            "parameters": {**probe, "kstar": list(sizes.stiffness_kstars), "particles": sizes.dem_shear_particles},
        },
        workers=2,
    )
    size_dem = sweep(
        "simple-shear-dem-size",
        {
            "scene": "simple-shear",
            "model": "dem",
            "parameters": {**probe, "kstar": sizes.kstar, "particles": list(sizes.size_particles)},
        },
        workers=2,
    )

    shear_dem_alt: list[dict[str, Any]] = []
    shear_foam_alt: list[dict[str, Any]] = []
    if sizes.dem_shear_kstar_alt is not None:
        alt = {"e": 0.9, "phi": list(sizes.dem_shear_phi), "kstar": sizes.dem_shear_kstar_alt}
        shear_dem_alt = sweep(
            f"simple-shear-dem-kstar{sizes.dem_shear_kstar_alt:g}",
            {
                "scene": "simple-shear",
                "model": "dem",
                "parameters": {
                    **alt,
                    "particles": sizes.dem_shear_particles,
                    "strain": sizes.dem_shear_strain,
                    "threads": 1,
                },
            },
            workers=2,
        )
        shear_foam_alt = sweep(
            f"simple-shear-openfoam-kstar{sizes.dem_shear_kstar_alt:g}",
            {"scene": "simple-shear", "model": ["kt", "mkt", "ekt"], "parameters": alt},
            workers=2,
        )

    # 4. plane shear, DEM: every box (the e list; at e = 0.9 the other phi_mean and walls) in one sweep,
    # two side by side on one thread each (at 7500 particles two one-thread runs do 1.3x the work of one
    # two-thread run, docs/dem.md; at ~1000 particles the second thread buys nothing)
    part("plane shear, DEM")
    # the looser boxes at e = 0.9 (the paper's), every other wall lattice at every e
    extra = [(0.9, phi_mean, "staggered") for phi_mean in sizes.plane_density_phi]
    walls = [wall for wall in sizes.plane_walls if wall != "staggered"]
    extra += [(e, sizes.plane_phi_mean, wall) for wall in walls for e in sizes.plane_e]
    boxes = [(e, sizes.plane_phi_mean, "staggered") for e in sizes.plane_e] + extra
    plane_records = _plane_dem(sweep, sizes, boxes)
    plane_dem: dict[float, dict[str, Any]] = {
        e: plane_records[(e, sizes.plane_phi_mean, "staggered")] for e in sizes.plane_e
    }

    # 5. specularity from the DEM slip ---------------------------------------------------------------
    part("specularity fitted to the DEM wall slip")
    psi = {e: _fit_specularity(plane_dem[e], sizes) for e in sizes.plane_e}

    # 6. plane shear, OpenFOAM ---------------------------------------------------------------------
    part("plane shear, OpenFOAM (KT, MKT, EKT)")
    plane_foam: dict[float, list[dict[str, Any]]] = {}
    for e in sizes.plane_e:
        plane_foam[e] = sweep(
            f"plane-shear-openfoam-e{e:g}",
            {
                "scene": "plane-shear",
                "model": ["kt", "mkt", "ekt"],
                "parameters": {
                    "e": e,
                    "phi_mean": sizes.plane_phi_mean,
                    "specularity": psi[e]["psi"],
                    "kstar": sizes.plane_kstar,
                    "cells": sizes.plane_cells,
                },
            },
            workers=2,
        )

    # 6b. plane shear at other mean solid fractions and on other walls: Psi fitted to the DEM,
    # KT/MKT/EKT; the default wall keeps its case names, another wall is named in its own
    density: dict[tuple[float, float, str], dict[str, Any]] = {}
    if extra:
        part("plane shear, other phi_mean and walls (OpenFOAM)")
    for e, phi_mean, wall in extra:
        suffix = f"-phi{phi_mean:g}" + ("" if wall == "staggered" else f"-{wall}")
        dem_rec = plane_records[(e, phi_mean, wall)]
        fit = _fit_specularity(dem_rec, sizes)
        foam = sweep(
            f"plane-shear-openfoam-e{e:g}{suffix}",
            {
                "scene": "plane-shear",
                "model": ["kt", "mkt", "ekt"],
                "parameters": {
                    "e": e,
                    "phi_mean": phi_mean,
                    "specularity": fit["psi"],
                    "kstar": sizes.plane_kstar,
                    "cells": sizes.plane_cells,
                },
            },
            workers=2,
        )
        density[(e, phi_mean, wall)] = {"dem": dem_rec, "psi": fit, "foam": foam}

    # 7. mesh refinement -----------------------------------------------------------------------------
    part("mesh refinement (OpenFOAM plane shear, MKT)")
    e_mesh = sizes.plane_e[-1]
    mesh = sweep(
        "plane-shear-mesh",
        {
            "scene": "plane-shear",
            "model": "mkt",
            "parameters": {
                "e": e_mesh,
                "phi_mean": sizes.plane_phi_mean,
                "specularity": psi[e_mesh]["psi"],
                "kstar": sizes.plane_kstar,
                "cells": list(sizes.mesh_cells),
            },
        },
        workers=2,
    )

    # 8. stability matrix ----------------------------------------------------------------------------
    part(f"stability matrix ({sizes.stability})")
    from pydriver.study import stability

    stability_rows = stability.run_matrix(out / "stability", sizes.stability)

    # 8b. the k* map: the DEM simple shear over stiffness, and its page (docs/report.md, "The k* map") -----
    kmap_page = None
    if sizes.kmap_kstars:
        part("the k* map (DEM simple shear over stiffness)")
        kmap_page = _kstar_map(out, sizes, sweep)

    # 9. figures, errors, report ------------------------------------------------------------------------
    part("figures, error table, validity map, trade-off, report")
    fig4 = plots.simple_shear_overlay(out, shear_foam, shear_dem, sizes.kstar)
    fig3 = plots.regime_probe(out, shear_dem)
    profiles = _plane_profiles(plane_dem, plane_foam)
    box = sizes.plane_scene()
    fig789 = plots.plane_shear_profiles(out, profiles, U=box.U, H=box.H)
    fig10 = plots.plane_shear_temperature_models(out, profiles, H=box.H)
    fig6 = _render_sections(out, plane_dem)
    errors = _error_table(shear_dem, shear_foam_at_dem, plane_dem, plane_foam, profiles, mesh)
    fig_err = plots.error_against_time(out, errors)
    header = list(dict.fromkeys(k for r in errors for k in r)) or ["none"]  # rows differ in keys (e, phi)
    plots.write_csv_atomic(out / "error_vs_runtime.csv", header, [[r.get(k, "") for k in header] for r in errors])
    slips = {
        e: {
            model: dem_wall_slip(prof, box.U, box.H)
            if model == "dem"
            else abs(float(prof.at(np.array([0.0])).u[0]) + box.U / 2)
            for model, prof in profs.items()
        }
        for e, profs in profiles.items()
    }
    validity = _validity_rows(shear_dem, sizes.kstar)
    fig_validity = plots.validity_map(out, validity)
    fig_dilute = plots.dilute_reference(out, shear_dem) if any(r["status"] == "done" for r in shear_dem) else None
    fig_stiffness = plots.stiffness_scan(out, stiffness_dem, sizes.probe_phi, sizes.probe_e)
    dem_lengths, tradeoff = _tradeoff(shear_dem, errors, plane_dem, profiles, sizes)
    fig_tradeoff = plots.error_tradeoff(out, dem_lengths, tradeoff)
    sizes_found = [
        (r["params"]["particles"], r["outputs"]["T_star"], r["outputs"]["T_star_err"])
        for r in size_dem + [_probe_record(shear_dem, sizes)]
        if r and r["status"] == "done"
    ]
    mesh_rel = _mesh_core_error(mesh, sizes.plane_cells)  # the continuum cores' own error, for readings.closer
    findings.update(
        psi=psi,
        profiles=profiles,
        slips=slips,
        cores=_cores(plane_dem, profiles, mesh_rel),
        errors=errors,
        thresholds=thresholds,
        stability=stability_rows,
        validity=validity,
        tradeoff=tradeoff,
        sizes=sizes_found,
        failed=failed,
        density=_density_cores(density, mesh_rel),
        mesh_core_error=mesh_rel,
        shear_points=shear_point_rows(shear_dem, shear_foam_at_dem),
        stiffness_scan=_stiffness_scan(stiffness_dem, sizes),
        stiffness_alt=_stiffness_alt(shear_dem, shear_dem_alt, shear_foam_at_dem, shear_foam_alt, sizes),
    )
    overlay = _overlay(out, plane_dem, plane_foam)
    figs = {
        "overlay": overlay,
        "fig1": fig1,
        "fig2": fig2,
        "fig4_theory": fig4_theory,
        "fig4": fig4,
        "fig3": fig3,
        "fig789": fig789,
        "fig10": fig10,
        "fig6": fig6,
        "fig_err": fig_err,
        "fig_validity": fig_validity,
        "fig_stiffness": fig_stiffness,
        "fig_tradeoff": fig_tradeoff,
        "fig_dilute": fig_dilute,
    }
    from pydriver.report.document import build_report

    report = build_report(
        out=out,
        sizes=sizes,
        versions=_versions(),
        figs=figs,
        findings=findings,
        shear_dem=shear_dem,
        plane_dem=plane_dem,
        plane_foam=plane_foam,
        wall_s=time.perf_counter() - wall0,
    )
    write_text_atomic(out / "report.md", report)
    _say(f"report: {out / 'report.md'} ({time.perf_counter() - wall0:.0f} s)")
    if kmap_page is not None:
        _say(f"k* map: {kmap_page}")
    # the test size's boxes are too small for granularFoam's cores to settle fast (26 min for three): no models
    _say(f"results page: {_results_page(out, plane_models=not sizes.name.startswith('test'))}")
    if failed:
        _say(f"{len(failed)} run(s) failed (listed in the report): exit 1")
        return 1
    return 0


def _kstar_map(
    out: Path, sizes: Sizes, sweep: Callable[[str, dict[str, Any], int], list[dict[str, Any]]]
) -> Path | None:
    """The DEM simple shear at each of sizes.kmap_kstars (on the map's grid unless kmap_e/kmap_phi say), then
    every DEM simple-shear case of this reproduction collected into out/dem-simple-shear.csv and the page
    out/kstar-map.md (with figures/kstar-regime-map.png) rendered from it; kstar's points are the DEM simple
    shear's own sweep. None (and said) where no run finished."""
    from pydriver.report import kstar_map

    for k in sizes.kmap_kstars:
        grid_e, grid_phi = kstar_map.GRID.get(k, ((), ()))
        es, phis = sizes.kmap_e or grid_e, sizes.kmap_phi or grid_phi
        if not es or not phis:
            _say(f"  k* = {k:g}: not on the map's grid and no kmap_e/kmap_phi given: skipped")
            continue
        params = {
            "e": list(es),
            "phi": list(phis),
            "kstar": k,
            "particles": sizes.dem_shear_particles,
            "strain": sizes.dem_shear_strain,
            "threads": 1,
        }
        sweep(f"simple-shear-dem-kmap-{k:g}", {"scene": "simple-shear", "model": "dem", "parameters": params}, 2)
    folders = sorted(p for p in (out / "sweeps").glob("simple-shear-dem*") if (p / "cases").is_dir())
    store, page = out / "dem-simple-shear.csv", out / "kstar-map.md"
    counts = kstar_map.collect(folders, store)  # each case's result.json records its commit
    _say(f"  collected into {store}: {counts}")
    try:
        kstar_map.render(store, page, command=f"pydriver report kmap --data {store} --to {page}")
    except kstar_map.NoStoredRuns:
        _say("  no DEM simple-shear run finished: no k* map")
        return None
    return page


def _results_page(out: Path, plane_models: bool = True) -> Path:
    """This reproduction's DEM runs collected into the versioned stores' layout, out/data/ (every DEM simple-shear
    sweep into dem-simple-shear.csv; the plane-shear DEM sweep into dem-plane-shear.csv and its profiles), and
    out/results.md rendered from them by the
    renderer of docs/results.md (pydriver report results; plane_models=False: --no-plane-models)."""
    from pydriver.report import kstar_map, plane_shear_store, results_page

    data = out / "data"
    sweeps = out / "sweeps"
    simple = sorted(p for p in sweeps.glob("simple-shear-dem*") if (p / "cases").is_dir())
    to = data / results_page.SIMPLE_STORE
    _say(f"  collected into {to}: {kstar_map.collect(simple, to)}")
    plane = [p for p in [sweeps / "plane-shear-dem"] if (p / "cases").is_dir()]
    if plane:
        to = data / results_page.PLANE_STORE
        _say(f"  collected into {to}: {plane_shear_store.collect(plane, to)}")
    page = out / "results.md"
    command = f"pydriver report results --data {data} --to {page}" + ("" if plane_models else " --no-plane-models")
    return results_page.render(data, page, plane_models=plane_models, command=command)


def _plane_dem(
    sweep: Callable[[str, dict[str, Any], int], list[dict[str, Any]]],
    sizes: Sizes,
    boxes: list[tuple[float, float, str]],
) -> dict[tuple[float, float, str], dict[str, Any]]:
    """Run the plane-shear DEM boxes (e, phi_mean, wall lattice) as one sweep of points, two at a time on
    one thread each, the largest first so that the last one to start is the shortest; the records by box.
    The boxes of the e list (staggered wall, plane_phi_mean) write particle frames for Fig. 6."""
    points = []
    for e, phi_mean, wall in boxes:
        looser = phi_mean != sizes.plane_phi_mean and sizes.plane_density_time > 0
        point: dict[str, Any] = {
            "e": e,
            "particles": plane_particles(sizes, phi_mean),
            "time": sizes.plane_density_time if looser else sizes.plane_time,
        }
        if wall != "staggered":
            point["wall_lattice"] = wall
        elif phi_mean == sizes.plane_phi_mean:
            point["frames"] = _dem_frames_every(sizes, e)
        points.append(point)
    # the costliest first (particles x shear time), so that the last to start is the shortest
    order = sorted(range(len(boxes)), key=lambda i: -points[i]["particles"] * points[i]["time"])
    workers = min(2, len(boxes))
    common = {
        "L": sizes.plane_L,
        "W": sizes.plane_W,
        "kstar": sizes.plane_kstar,
        "threads": 1 if workers > 1 else sizes.threads,
    }
    records = sweep(
        "plane-shear-dem",
        {"scene": "plane-shear", "model": "dem", "parameters": common, "points": [points[i] for i in order]},
        workers,
    )
    from pydriver.study.backends import case_identity

    by_box: dict[tuple[float, float, str], dict[str, Any]] = {}
    for box, point in zip(boxes, points):
        wanted = {**common, **point}
        # the run of this box is the record of its scene's identity (scene.identity(numerics), as the backend
        # built it; computed from the parameters for a result.json written before it was recorded)
        identity = case_identity("plane-shear", "dem", "dem", wanted)
        found = [r for r in records if identity is not None and r.get("identity") == identity]
        by_box[box] = (
            found[0] if found else {"status": "failed", "params": wanted, "outputs": {}, "reason": "no result recorded"}
        )
    return by_box


#: the specularity the continuum runs at where none could be fitted to the DEM slip (no verdict is drawn there)
ASSUMED_PSI = 0.1


def _fit_specularity(dem_record: dict[str, Any], sizes: Sizes) -> dict[str, Any]:
    """Psi of the steady MKT solution whose wall slip equals the DEM's (the paper's calibration), as the
    results page fits it (plane_shear_store.fit_psi on the run's own box); ASSUMED_PSI where it cannot."""
    from pydriver.report.plane_shear_store import box_row, fit_psi

    if dem_record["status"] != "done":
        return {
            "psi": ASSUMED_PSI,
            "dem_slip": math.nan,
            "note": f"DEM failed ({dem_record.get('reason')}); Psi = {ASSUMED_PSI} assumed",
        }
    row, _ = box_row(dem_record, Path(dem_record["outputs"]["out"]))
    fit, _ = fit_psi(row, band=False, time_limit=sizes.fit_time_limit)
    if fit.psi is None:  # the models still run (their profiles), judged nowhere
        return {"psi": ASSUMED_PSI, "dem_slip": fit.dem_slip, "note": f"{fit.note}; Psi = {ASSUMED_PSI} assumed"}
    return {"psi": fit.psi, "dem_slip": fit.dem_slip, "bvp_slip": fit.bvp_slip, "note": "fitted"}


def _plane_profiles(
    plane_dem: dict[float, dict[str, Any]], plane_foam: dict[float, list[dict[str, Any]]]
) -> dict[float, dict[str, Profile]]:
    profiles: dict[float, dict[str, Profile]] = {}
    for e, dem_record in plane_dem.items():
        profiles[e] = {}
        if dem_record["status"] == "done":
            profiles[e]["dem"] = Profile.from_dem(Path(dem_record["outputs"]["out"]) / "profiles.csv")
        for rec in plane_foam[e]:
            if rec["status"] == "done":
                profiles[e][rec["model"]] = Profile.from_continuum(rec["outputs"]["profiles"])
    return profiles


def _render_sections(out: Path, plane_dem: dict[float, dict[str, Any]]) -> plots.Figure | None:
    from pydriver.report.render import render_sections

    panels: list[tuple[str, str]] = []
    for e, rec in plane_dem.items():
        if rec["status"] != "done":
            continue
        frames = sorted((Path(rec["outputs"]["out"]) / "frames").glob("*.vtu"))
        if len(frames) >= 2:
            panels += [
                (f"e = {e:g}, t = 0 (lattice start)", str(frames[0])),
                (f"e = {e:g}, end of run", str(frames[-1])),
            ]
    if not panels:
        return None
    png = out / "fig6_sections.png"
    try:
        sections = render_sections(panels, png, window=(500 * len(panels), 520))
    except Exception as exc:  # off-screen rendering unavailable: the report says so, the rest stands
        _say(f"fig6 not rendered: {exc}")
        return None
    return plots.Figure(
        png,
        png,
        "Fig. 6: section through the centre (one diameter thick), start and end of the "
        "DEM plane shear; walls grey, free particles coloured by speed.",
        {"phi_slab": [(title, s.phi_slab) for (title, _), s in zip(panels, sections)]},
    )


def _error_table(shear_dem, shear_foam, plane_dem, plane_foam, profiles, mesh) -> list[dict[str, Any]]:
    """One row per (scene, case, model): error against the DEM (or the finest mesh) and wall times."""
    rows: list[dict[str, Any]] = []
    dem_by_point = {(r["params"]["e"], r["params"]["phi"]): r for r in shear_dem if r["status"] == "done"}
    for rec in shear_foam:
        key = (rec["params"]["e"], rec["params"]["phi"])
        dem = dem_by_point.get(key)
        if dem is None:
            continue
        t_model = rec["outputs"].get("T_star") if rec["status"] == "done" else None
        why = f"{rec.get('reason')} {(rec.get('outputs') or {}).get('reason')}".lower()
        t_dem = dem["outputs"]["T_star"]
        rows.append(
            {
                "scene": "simple-shear",
                "case": f"e={key[0]:g} phi={key[1]:g}",
                "e": key[0],
                "phi": key[1],
                "model": rec["model"],
                "quantity": "T*",
                "error": relative_error(t_model, t_dem),
                # signed, for readings.closer (the side of the DEM); a runaway has no steady state
                "deviation": None if t_model is None or not t_dem else (t_model - t_dem) / abs(t_dem),
                "runaway": t_model is None and "runaway" in why,
                "reference_stat_error": dem["outputs"]["T_star_err"] / dem["outputs"]["T_star"],
                "reference_steady": bool(dem["outputs"].get("steady")),
                "reference_drift": (dem["outputs"].get("steady_detail") or {}).get("trend_rel"),
                "model_wall_s": rec["outputs"].get("wall_s") or rec["wall_s"],
                "reference_wall_s": dem["outputs"]["wall_s"],
                "reference": "DEM",
                "note": "" if t_model is not None else (rec["outputs"].get("reason") or rec.get("reason") or ""),
            }
        )
    for e, profs in profiles.items():
        if "dem" not in profs:
            continue
        for rec in plane_foam[e]:
            if rec["status"] != "done" or rec["model"] not in profs:
                continue
            err = profile_errors(profs[rec["model"]], profs["dem"])
            for q in ("T", "u", "phi"):
                rows.append(
                    {
                        "scene": "plane-shear",
                        "case": f"e={e:g}",
                        "model": rec["model"],
                        "quantity": q,
                        "error": err[f"L2_{q}"],
                        "reference_stat_error": math.nan,
                        "model_wall_s": rec["outputs"]["wall_s"],
                        "reference_wall_s": plane_dem[e]["outputs"]["wall_s"],
                        "reference": "DEM",
                        "note": "",
                    }
                )
    done = sorted((r for r in mesh if r["status"] == "done"), key=lambda r: r["params"]["cells"])
    if len(done) >= 2:
        finest = Profile.from_continuum(done[-1]["outputs"]["profiles"])
        for rec in done[:-1]:
            prof = Profile.from_continuum(rec["outputs"]["profiles"])
            on_fine = prof.at(finest.y)
            rows.append(
                {
                    "scene": "plane-shear mesh",
                    "case": f"cells={rec['params']['cells']}",
                    "model": "mkt",
                    "quantity": "T",
                    "error": float(np.sqrt(np.mean((on_fine.T - finest.T) ** 2)) / np.sqrt(np.mean(finest.T**2))),
                    "reference_stat_error": math.nan,
                    "model_wall_s": rec["outputs"]["wall_s"],
                    "reference_wall_s": done[-1]["outputs"]["wall_s"],
                    "reference": f"{done[-1]['params']['cells']} cells",
                    "note": "",
                }
            )
    for rec in shear_dem:
        if rec["status"] == "done":
            o = rec["outputs"]
            rows.append(
                {
                    "scene": "simple-shear DEM",
                    "case": f"e={rec['params']['e']:g} phi={rec['params']['phi']:g}",
                    "model": "dem",
                    "quantity": "T* (statistical)",
                    "error": o["T_star_err"] / o["T_star"],
                    "reference_stat_error": math.nan,
                    "model_wall_s": o["wall_s"],
                    "reference_wall_s": math.nan,
                    "reference": "block averages",
                    "note": "" if o["steady"] else "steady-state test failed",
                }
            )
    return rows


def _overlay(
    out: Path, plane_dem: dict[float, dict[str, Any]], plane_foam: dict[float, list[dict[str, Any]]]
) -> plots.Figure | None:
    """overlay.py (ParaView: the MKT case and the DEM particles of the same e in one view), run by pvbatch
    under xvfb when ParaView is installed (`setup --with-paraview`); the script is written either way."""
    from pydriver.report.overlay import render, write_overlay_script

    for e, rec in plane_dem.items():
        pvd = Path(rec["outputs"]["out"]) / "particles.pvd" if rec["status"] == "done" else None
        case = next(
            (r["outputs"]["case"] for r in plane_foam.get(e, []) if r["status"] == "done" and r["model"] == "mkt"), None
        )
        if pvd is None or not pvd.is_file() or case is None:
            continue
        png = out / "overlay.png"
        script = write_overlay_script(out / "overlay.py", case, pvd, png)
        try:
            run = render(script)
        except FileNotFoundError:
            _say("overlay.py written; ParaView is not installed (setup --with-paraview), so no overlay.png")
            return None
        if run.returncode != 0 or not png.is_file():
            _say(f"overlay.png not rendered: {(run.stderr or run.stdout).strip().splitlines()[-1:]}")
            return None
        return plots.Figure(
            png,
            script,
            f"ParaView overlay (pvbatch, overlay.py): the MKT case's Theta at e = {e:g} "
            "and the DEM's last particle frame, walls grey, in one view.",
        )
    return None


def _validity_rows(shear_dem: list[dict[str, Any]], kstar: float) -> list[dict[str, Any]]:
    """For every DEM point, the t_c/t_DEM that makes MKT's T* equal the DEM's, and its range from T* -+ error."""
    from pydriver.theory.validity import contact_time_for

    rows = []
    for r in shear_dem:
        if r["status"] != "done":
            continue
        e, phi = r["params"]["e"], r["params"]["phi"]
        t, err = r["outputs"]["T_star"], r["outputs"]["T_star_err"]
        fit = contact_time_for(t, phi, e, kstar=kstar)
        low = contact_time_for(t - err, phi, e, kstar=kstar).ratio if math.isfinite(err) else math.nan
        high = contact_time_for(t + err, phi, e, kstar=kstar).ratio if math.isfinite(err) else math.nan
        rows.append(
            {
                "e": e,
                "phi": phi,
                "T_star": t,
                "T_star_err": err,
                "T_star_kt": fit.T_star_kt,
                "ratio": fit.ratio,
                "ratio_low": low,
                "ratio_high": high,
                "stable": fit.stable,
                "note": fit.reason,
            }
        )
    return rows


def _probe_record(shear_dem: list[dict[str, Any]], sizes: Sizes) -> dict[str, Any] | None:
    """The DEM run at the representative point (probe_e, nearest phi to probe_phi), if it completed."""
    done = [r for r in shear_dem if r["status"] == "done" and r["params"]["e"] == sizes.probe_e]
    return min(done, key=lambda r: abs(r["params"]["phi"] - sizes.probe_phi)) if done else None


def _dem_lengths(record: dict[str, Any] | None, column: str) -> list[dict[str, float]]:
    """The DEM's statistical error against averaging length, with the wall time each length costs."""
    from pydriver.study.comparison import error_against_run_length

    if record is None or record["status"] != "done" or record["outputs"].get("t_avg0") is None:
        return []
    series = read_csv_columns(Path(record["outputs"]["out"]) / "timeseries.csv")
    t0 = float(record["outputs"]["t_avg0"])
    rows = error_against_run_length(series["t"], series[column], t0)
    per_sim_s = record["outputs"]["wall_s"] / float(series["t"][-1])  # wall s per simulated s, start included
    for r in rows:
        r["wall_s"] = (t0 + r["length_s"]) * per_sim_s
    return rows


def _tradeoff(shear_dem, errors, plane_dem, profiles, sizes: Sizes) -> tuple[dict[str, list[dict]], list[dict]]:
    """Per scene: the DEM's error against wall time, and each model's error, wall time and the DEM wall time
    that reaches the same error (from err ~ 1/sqrt(length) fitted to the measured lengths)."""
    from pydriver.study.comparison import run_length_for_error

    probe = _probe_record(shear_dem, sizes)
    plane = plane_dem.get(sizes.plane_e[-1])
    lengths = {"simple shear": _dem_lengths(probe, "T_star"), "plane shear": _dem_lengths(plane, "T_core_star")}
    models = []
    if probe is not None:
        case = f"e={probe['params']['e']:g} phi={probe['params']['phi']:g}"
        for r in errors:
            if r["scene"] == "simple-shear" and r["case"] == case:
                models.append(
                    {
                        "scene": "simple-shear",
                        "case": case,
                        "model": r["model"],
                        "error": r["error"],
                        "wall_s": r["model_wall_s"],
                        "lengths": "simple shear",
                    }
                )
    e = sizes.plane_e[-1]
    dem_prof = profiles.get(e, {}).get("dem")
    if dem_prof is not None:
        dem_core = dem_prof.core(PLANE_SCENE.H)["T_core"]
        for r in errors:
            if r["scene"] == "plane-shear" and r["case"] == f"e={e:g}" and r["quantity"] == "T":
                core = profiles[e][r["model"]].core(PLANE_SCENE.H)["T_core"]
                models.append(
                    {
                        "scene": "plane-shear",
                        "case": f"e={e:g} core",
                        "model": r["model"],
                        "error": relative_error(core, dem_core),
                        "wall_s": r["model_wall_s"],
                        "lengths": "plane shear",
                    }
                )
    for m in models:
        rows = lengths[m.pop("lengths")]
        m["dem_lengths"] = bool(rows)
        length, extrapolated = run_length_for_error(rows, m["error"])
        if len(rows) >= 2 and math.isfinite(length):  # wall time is linear in length: start + length x cost
            slope = (rows[-1]["wall_s"] - rows[0]["wall_s"]) / (rows[-1]["length_s"] - rows[0]["length_s"])
            m["dem_wall_s_same_error"] = rows[0]["wall_s"] + slope * (length - rows[0]["length_s"])
        else:
            m["dem_wall_s_same_error"] = math.nan
        m["extrapolated"] = extrapolated
    return lengths, models


def shear_point_rows(shear_dem: list[dict[str, Any]], shear_foam: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per DEM simple-shear point: its T* with block error and steady verdict, the contact-time
    ratio and elastic share, and KT/MKT/EKT's T* at the same (e, phi): "runaway" where the solver stopped
    a thermal runaway, "not steady" or "failed" otherwise, None where the model did not run."""
    models: dict[tuple[float, float], dict[str, Any]] = {}
    for rec in shear_foam:
        key = (rec["params"]["e"], rec["params"]["phi"])
        outputs = rec.get("outputs") or {}
        why = f"{rec.get('reason')} {outputs.get('reason')}".lower()
        if rec["status"] == "done" and outputs.get("steady", True) is not False:
            value: Any = outputs.get("T_star")
        elif "runaway" in why:  # the solver stopped it (done, not steady) or the case failed on it
            value = "runaway"
        else:
            value = "not steady" if rec["status"] == "done" else "failed"
        models.setdefault(key, {})[rec["model"]] = value
    rows = []
    for rec in shear_dem:
        if rec["status"] != "done":
            continue
        o, key = rec["outputs"], (rec["params"]["e"], rec["params"]["phi"])
        rows.append(
            {
                "e": key[0],
                "phi": key[1],
                "T_star": o["T_star"],
                "T_star_err": o["T_star_err"],
                "steady": bool(o.get("steady")),
                "tc_ratio": o.get("tc_ratio"),
                "elastic_fraction": o.get("elastic_fraction"),
                **{m: models.get(key, {}).get(m) for m in ("kt", "mkt", "ekt")},
            }
        )
    return sorted(rows, key=lambda r: (r["e"], r["phi"]))


def _stiffness_scan(
    records: list[dict[str, Any]], sizes: Sizes
) -> tuple[list[tuple[Any, Any, Any]], dict[Any, float | None], float | None]:
    """The DEM points (k*, T*, error) of the stiffness scan, MKT's T* (t_c = t_DEM) at each k* (None where
    it runs away) and KT's T*, at the representative point."""
    from pydriver.theory.homogeneous import simple_shear

    points = [
        (r["params"]["kstar"], r["outputs"]["T_star"], r["outputs"]["T_star_err"])
        for r in records
        if r["status"] == "done"
    ]
    mkt = {}
    for k, _, _ in points:
        state = simple_shear(sizes.probe_phi, sizes.probe_e, "mkt", kstar=k)
        mkt[k] = state.T_star if state.steady else None
    return points, mkt, simple_shear(sizes.probe_phi, sizes.probe_e, "kt").T_star


def _density_cores(
    density: dict[tuple[float, float, str], dict[str, Any]], mesh_rel: float | None = None
) -> dict[tuple[float, float, str], dict[str, Any]]:
    """For each extra box (e, phi_mean, wall lattice): the cores of the DEM and of each model (with the mesh error
    mesh_rel, as _cores), the fitted specularity and the DEM's wall slip."""
    found: dict[tuple[float, float, str], dict[str, Any]] = {}
    for key, parts in density.items():
        cores: dict[str, Any] = {}
        if parts["dem"]["status"] == "done":
            cores["dem"] = _dem_core(parts["dem"])
        for rec in parts["foam"]:
            if rec["status"] == "done":
                cores[rec["model"]] = _model_core(Profile.from_continuum(rec["outputs"]["profiles"]), mesh_rel)
        found[key] = {
            "cores": cores,
            "psi": parts["psi"],
            "steady": parts["dem"]["status"] == "done" and bool(parts["dem"]["outputs"].get("steady")),
        }
    return found


def _stiffness_alt(dem_a, dem_b, foam_a, foam_b, sizes: Sizes) -> list[dict[str, Any]]:
    """At e = 0.9 and each phi: T* at the second stiffness over T* at the first, for the DEM (with its error)
    and for MKT (KT does not depend on k*)."""
    if sizes.dem_shear_kstar_alt is None:
        return []

    def by_phi(records, model=None):
        return {
            r["params"]["phi"]: r["outputs"]
            for r in records
            if r["status"] == "done" and r["params"]["e"] == 0.9 and (model is None or r["model"] == model)
        }

    da, db = by_phi(dem_a), by_phi(dem_b)
    ma, mb = by_phi(foam_a, "mkt"), by_phi(foam_b, "mkt")
    rows = []
    for phi in sorted(set(da) & set(db)):
        ratio = db[phi]["T_star"] / da[phi]["T_star"]
        err = ratio * math.hypot(da[phi]["T_star_err"] / da[phi]["T_star"], db[phi]["T_star_err"] / db[phi]["T_star"])
        mkt = (
            mb[phi]["T_star"] / ma[phi]["T_star"]
            if phi in ma and phi in mb and ma[phi].get("T_star") and mb[phi].get("T_star")
            else math.nan
        )
        rows.append(
            {
                "phi": phi,
                "kstar_a": sizes.kstar,
                "kstar_b": sizes.dem_shear_kstar_alt,
                "dem_ratio": ratio,
                "dem_ratio_err": err,
                "mkt_ratio": mkt,
            }
        )
    return rows


def _cores(plane_dem, profiles, mesh_rel: float | None = None) -> dict[tuple[float, str], Any]:
    """The core of every plane-shear profile, the DEM's with its error bar when its profile has one, a
    continuum's with its mesh error (mesh_rel, relative, times its core T; None: not measured, taken as 0)."""
    cores = {}
    for e, profs in profiles.items():
        for model, prof in profs.items():
            if model == "dem":
                cores[(e, model)] = _dem_core(plane_dem[e])
            else:
                cores[(e, model)] = _model_core(prof, mesh_rel)
    return cores


def _model_core(profile: Profile, mesh_rel: float | None) -> Any:
    """A continuum profile's core (y = H/2) with its mesh error mesh_rel (relative; None: not measured)."""
    from pydriver.report.readings import Core

    c = profile.core(PLANE_SCENE.H)
    return Core(T=c["T_core"], phi=c["phi_core"], T_err=None if mesh_rel is None else mesh_rel * abs(c["T_core"]))


def _mesh_core_error(mesh: list[dict[str, Any]], cells: int) -> float | None:
    """The relative mesh error of granularFoam's plane-shear core T at `cells` cells, from the mesh study
    (MKT at one e): |T_core(cells) - T_core(finest)| / T_core(finest), the finest the study's largest (160
    cells at the full sizes against the report's 40). Where `cells` is the finest or was not run, the step
    from the next coarser to the finest (an upper bound); None with fewer than two meshes."""
    done = sorted((r for r in mesh if r["status"] == "done"), key=lambda r: r["params"]["cells"])
    if len(done) < 2:
        return None
    core = {
        r["params"]["cells"]: Profile.from_continuum(r["outputs"]["profiles"]).core(PLANE_SCENE.H)["T_core"]
        for r in done
    }
    finest = done[-1]["params"]["cells"]
    at = cells if cells in core and cells != finest else done[-2]["params"]["cells"]
    return abs(core[at] - core[finest]) / abs(core[finest]) if core[finest] else None


def _dem_core(record: dict[str, Any]) -> Any:
    """A plane-shear DEM run's core (y = H/2) with its error bar, its steady verdict and its drift, as the
    plane-shear store reads the run (plane_shear_store.box_row, dem_core)."""
    from pydriver.report.plane_shear_store import box_row, dem_core

    row, _ = box_row(record, Path(record["outputs"]["out"]))
    return dem_core(row)[0]


if __name__ == "__main__":
    sys.exit(reproduce())
