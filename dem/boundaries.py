"""Boundaries: periodic box, Lees-Edwards shear images, and walls made of glued particles.

Geometry conventions: x in [0, Lx) flow, y gradient, z in [0, Lz) spanwise; x and z always periodic.
Lees-Edwards: the image of the box above (y + Ly) is displaced by shift(t) = gammadot Ly t (mod Lx)
and moves at +gammadot Ly in x. The mean flow is u_x = gammadot (y - yc), yc = Ly/2.
Plane shear: y not periodic; each wall is a layer of particles whose centres lie on the wall plane,
moving rigidly with it (infinite mass for the contact law), so a free particle meets half-buried bumps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass
class Geometry:
    Lx: float
    Ly: float
    Lz: float
    periodic_y: bool = True
    lees_edwards: bool = False
    gammadot: float = 0.0  # imposed (LE) or nominal (walls: U/H) shear rate; sets the affine reference flow
    ylo: float = 0.0  # lower edge of the cell grid in y
    ylen: float = 0.0  # extent of the cell grid in y (defaults to Ly)

    def __post_init__(self) -> None:
        if self.ylen <= 0.0:
            self.ylen = self.Ly

    @property
    def box(self) -> np.ndarray:
        return np.array([self.Lx, self.Ly, self.Lz], dtype=np.float64)

    @property
    def yc(self) -> float:
        # centre of the affine flow; for walls at 0 and H it is H/2 as well
        return self.ylo + 0.5 * self.ylen if not self.periodic_y else 0.5 * self.Ly

    @property
    def shear_velocity(self) -> float:
        """x velocity of the +y Lees-Edwards image (0 without Lees-Edwards)."""
        return self.gammadot * self.Ly if self.lees_edwards else 0.0

    def le_shift(self, t: float) -> float:
        """Current Lees-Edwards offset in [0, Lx)."""
        if not self.lees_edwards:
            return 0.0
        return math.fmod(self.gammadot * self.Ly * t, self.Lx) % self.Lx

    @property
    def volume(self) -> float:
        return self.Lx * self.Ly * self.Lz


def image_displacement(ri: np.ndarray, rj: np.ndarray, geo: Geometry, t: float) -> tuple[np.ndarray, np.ndarray]:
    """Nearest-image vector r_j' - r_i and the image's velocity offset (for tests and probes, plain numpy)."""
    d = np.asarray(rj, float) - np.asarray(ri, float)
    dv = np.zeros(3)
    if geo.periodic_y:
        sy = -math.floor(d[1] / geo.Ly + 0.5)
        d[1] += sy * geo.Ly
        d[0] += sy * geo.le_shift(t)
        dv[0] = sy * geo.shear_velocity
    d[0] -= math.floor(d[0] / geo.Lx + 0.5) * geo.Lx
    d[2] -= math.floor(d[2] / geo.Lz + 0.5) * geo.Lz
    return d, dv


WALL_LATTICES = ("staggered", "square", "random")
RANDOM_SPACING = 0.75  # least centre distance of a random wall, in d (see wall_layer)
LEAK_MARGIN = 0.9  # a wall is refused if a hole lets a free centre within sqrt(1 - 0.9^2) d = 0.44 d of the plane


def wall_layer(
    Lx: float,
    Lz: float,
    d: float,
    y: float,
    lattice: str = "staggered",
    count: int = 0,
    rng: np.random.Generator | None = None,
) -> np.ndarray:
    """One bumpy wall of spheres of diameter d with centres on the plane y, periodic in x and z.

    staggered: rows along x at spacing Lx/round(Lx/d) (= d for the paper's 25 d), rows in z staggered by
        half a spacing, as close to hexagonal (z pitch sqrt(3)/2 d) as an even row count allows.
    square: the same rows without the stagger (a rectangular lattice, the same count).
    random: `count` centres by random sequential addition with a least spacing RANDOM_SPACING d: the
        paper's ~695 spheres (about 1.1 per d^2 per wall) are denser than non-overlapping random discs
        can pack (0.70 per d^2 at jamming), so glued wall spheres overlap one another; 3/4 d is about the
        widest spacing random addition reaches at that density and leaves holes of about 0.85 d.
    Every wall is checked to have no hole a free sphere could pass (ValueError naming wall_lattice or
    wall_count otherwise).
    """
    if lattice not in WALL_LATTICES:
        raise ValueError(f"wall_lattice={lattice!r} is not allowed: allowed one of {', '.join(WALL_LATTICES)}")
    if lattice == "random":
        if rng is None:
            raise ValueError("a random wall needs a random generator")
        xz = _random_wall(Lx, Lz, d, int(count), rng)
    else:
        nx = max(1, int(round(Lx / d)))
        nz = int(math.floor(Lz / (math.sqrt(3.0) / 2.0 * d)))
        nz -= nz % 2  # even, so the staggering is periodic in z
        nz = max(nz, 2)
        ax = Lx / nx
        az = Lz / nz
        stagger = lattice == "staggered"
        xz = np.array(
            [
                (kx * ax + (0.5 * ax if (stagger and kz % 2) else 0.0), (kz + 0.5) * az)
                for kz in range(nz)
                for kx in range(nx)
            ],
            dtype=np.float64,
        )
    hole = largest_hole(xz, Lx, Lz, d)
    if hole >= LEAK_MARGIN * d:
        what = f"a random wall of {count} spheres" if lattice == "random" else f"wall_lattice={lattice!r}"
        raise ValueError(
            f"{what} leaves a hole of {hole / d:.3g} d in a {Lx:g} x {Lz:g} wall: "
            f"allowed holes < {LEAK_MARGIN:g} d (more wall particles, or another lattice)"
        )
    return np.column_stack([xz[:, 0], np.full(xz.shape[0], float(y)), xz[:, 1]])


def _random_wall(Lx: float, Lz: float, d: float, count: int, rng: np.random.Generator) -> np.ndarray:
    """Random sequential addition of count discs' centres at least RANDOM_SPACING d apart (periodic)."""
    s2 = (RANDOM_SPACING * d) ** 2
    pts = np.empty((count, 2))
    k = 0
    budget = 400 * max(count, 1)  # attempts; near jamming the acceptance falls steeply
    for _ in range(budget):
        if k == count:
            break
        p = rng.random(2) * (Lx, Lz)
        if k:
            dx = pts[:k, 0] - p[0]
            dz = pts[:k, 1] - p[1]
            dx -= np.round(dx / Lx) * Lx
            dz -= np.round(dz / Lz) * Lz
            if float(np.min(dx * dx + dz * dz)) < s2:
                continue
        pts[k] = p
        k += 1
    if k < count:
        dens = 0.547 / (math.pi / 4.0 * RANDOM_SPACING**2)  # random-addition jamming density per d^2
        raise ValueError(
            f"random addition at spacing {RANDOM_SPACING:g} d placed only {k} of {count} spheres "
            f"on a wall: allowed about < {0.9 * dens * Lx * Lz / d**2:.0f} per wall in this box"
        )
    return pts


def largest_hole(xz: np.ndarray, Lx: float, Lz: float, d: float) -> float:
    """Largest distance from a point of the (periodic) wall plane to the nearest wall centre.

    A free sphere of diameter d can cross the plane only where this exceeds d. Measured on a grid of
    pitch d/20 (plus that pitch's half-diagonal, so the bound is never below the true largest hole).
    """
    from scipy.spatial import cKDTree

    h = d / 20.0
    gx, gz = np.meshgrid(np.arange(0.0, Lx, h), np.arange(0.0, Lz, h), indexing="ij")
    pts = np.column_stack([np.mod(xz[:, 0], Lx), np.mod(xz[:, 1], Lz)])
    tree = cKDTree(pts, boxsize=(Lx, Lz))
    dist, _ = tree.query(np.column_stack([gx.ravel(), gz.ravel()]))
    return float(dist.max()) + h / math.sqrt(2.0)
