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
    gammadot: float = 0.0   # imposed (LE) or nominal (walls: U/H) shear rate; sets the affine reference flow
    ylo: float = 0.0        # lower edge of the cell grid in y
    ylen: float = 0.0       # extent of the cell grid in y (defaults to Ly)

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


def wall_layer(Lx: float, Lz: float, d: float, y: float) -> np.ndarray:
    """One bumpy wall: rows along x at spacing Lx/round(Lx/d) (= d for the paper's 25 d), rows in z
    staggered by half a spacing, as close to hexagonal (z pitch sqrt(3)/2 d) as an even row count allows.
    Gaps are narrower than a particle, so no free particle can cross the wall.
    """
    nx = max(1, int(round(Lx / d)))
    nz = int(math.floor(Lz / (math.sqrt(3.0) / 2.0 * d)))
    nz -= nz % 2  # even, so the staggering is periodic in z
    nz = max(nz, 2)
    ax = Lx / nx
    az = Lz / nz
    pts = []
    for kz in range(nz):
        off = 0.5 * ax if kz % 2 else 0.0
        for kx in range(nx):
            pts.append((kx * ax + off, y, (kz + 0.5) * az))
    return np.array(pts, dtype=np.float64)
