"""The records the numba kernels take: particle state, the neighbour list, the contact law, scratch, frame.

namedtuples of arrays and floats (numba unboxes them as one argument each, field access costs nothing in
compiled code), so no kernel takes more than a dozen arguments. dem.system.System owns the arrays and
builds these views on each call into numba (a few microseconds, once per list rebuild).
"""

from __future__ import annotations

from collections import namedtuple

# per particle (row i of every array): state, constants, reference of the rebuild test, contact statistics
Particles = namedtuple(
    "Particles", "pos vel force omega torque inv_mass inv_inertia radius mass free ids ref aff dur_sum dur_cnt"
)
# the half Verlet list (CSR rows off, partner idx, image code img) and per-entry state: contact start time
# (empty unless durations are tracked) and tangential history xi (empty without friction); defer/dlist: the
# particles in a pair that spans two thread blocks (finished after the parallel sweep, see dem.integrator)
Contacts = namedtuple("Contacts", "off idx img start xi defer dlist")
# the contact law's numbers: normal stiffness, dashpot prefactor, tangential stiffness, Coulomb coefficient
Law = namedtuple("Law", "k_n c_pref k_t mu")
# scratch, all-zero or overwritten between steps: per-block force and torque buffers (nblk, n, 3), each
# block's largest squared displacement, the image tables (ox, oy, oz, ov rows, one column per image code)
Work = namedtuple("Work", "buf tbuf d2blk tab")
# the frame: box, affine flow u_x = gammadot (y - yc), Lees-Edwards image velocity, step, skin, 2 r_max
Frame = namedtuple("Frame", "box yc gammadot le_shear dt skin rc_max")
# the cell grid of a rebuild: wrap and list parameters (dem.neighbour.build_list)
Grid = namedtuple("Grid", "box ylo ylen ncell periodic_y wrap_shift shear_vel le_shift skin")
