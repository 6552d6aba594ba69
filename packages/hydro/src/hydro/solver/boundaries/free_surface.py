"""Outflow sides of a multi-material run: where the flow turns inward, the side is vacuum.

An outflow side copies its boundary cell into the ghost cells (zero gradient) and gives the
boundary node its first interior neighbour's velocity, so waves and material leave as if the
material went on beyond the grid. What comes in through such a side is void (`void_inflow`):
where the boundary moves into the grid the material recedes from the side and leaves vacuum
behind it. The Lagrangian step sees the same vacuum here: a boundary node (corners excepted)
whose velocity at the start of the step points into the grid, and next to which the interior
cells carry mass, is moved by its own momentum equation with nothing beyond the side — no
pressure, viscosity, deviatoric stress or mass in the ghost cells — instead of copying its
neighbour (`receding_nodes`, `free_surface_nodes`), and the node halo keeps its velocity
through the remap (which advects it like any node) into the next step, where its own
velocity decides again (`halo.halo_nodes`, `keep`). The pressure of a receding boundary cell
then pushes its boundary node outward, as a free surface's does; a material at zero pressure
receding from a side (a translating block's trailing face) moves on with its own velocity, as
with the copy. Nodes moving outward keep the copy, so outflow is unchanged. The outside does
no work through the faces of these nodes (`side_fluxes.boundary_forces_directional` weighs
each side face by the share of its two nodes that copy).

The switch is a blend, not a sign test: a node's weight is
w = min(max(into · u_normal / `U_FREE`, 0), 1) (times the mass test), the node halo gives it
w × its own velocity + (1 − w) × the copy, and the boundary work weighs its faces by 1 − w.

Node layout as in `layout`: r-side nodes (k, NG) and (k, NG + nr), z-side nodes (NG, j) and
(NG + nz, j); the cells around node (k, j) are (k − 1, j − 1), (k − 1, j), (k, j − 1), (k, j).
"""

from numba import njit

from hydro.solver.cell_physics.strength_kernels import stress_node_forces
from hydro.solver.grid.layout import NG, OUTFLOW, R_MAX, R_MIN, Z_MAX, Z_MIN
from hydro.solver.lagrange.lagrange_directional import node_forces

#: Inward normal speed (cm/s) over which a boundary node goes from the copy (0) to the free
#: surface (1): far below any physical speed of these scenes, far above round-off motion.
U_FREE = 1.0e-2


@njit(cache=True, error_model="numpy", inline="always")
def _inside(k, j, nr, nz):
    return 1.0 if NG <= k < NG + nz and NG <= j < NG + nr else 0.0


@njit(cache=True, error_model="numpy", inline="always")
def _interior_quarters(density, volume, k, j, nr, nz):
    """A quarter of the mass (g) of the interior cells around node (k, j)."""
    mass = 0.0
    for kc, jc in ((k - 1, j - 1), (k - 1, j), (k, j - 1), (k, j)):
        mass += _inside(kc, jc, nr, nz) * density[kc, jc] * volume[kc, jc]
    return 0.25 * mass


@njit(cache=True, error_model="numpy", inline="always")
def _interior_mass(density, volume, share, k, j, nr, nz):
    """The mass (g) node (k, j) takes from the interior cells around it: the quarters shifted
    by the cells' z-share offsets (`lagrange.node_mass`)."""
    offset = 0.0
    for kc, jc, side in ((k - 1, j - 1, -1.0), (k - 1, j, -1.0), (k, j - 1, 1.0), (k, j, 1.0)):
        offset += side * share[kc, jc] * _inside(kc, jc, nr, nz) * density[kc, jc] \
            * volume[kc, jc]
    return _interior_quarters(density, volume, k, j, nr, nz) + 0.5 * offset


@njit(cache=True, error_model="numpy", inline="always")
def _side_node(free, k, j, kind, vacuum, u_normal, into, density, volume, nr, nz):
    """Weight free[k, j] in [0, 1] of boundary node (k, j) of a side of kind `kind`: outflow,
    carrying mass, and its normal velocity `u_normal` into the grid (`into` = +1 on the low
    sides, −1 on the high ones) as a fraction of `U_FREE` (module doc); 1 on a `free` side
    (`vacuum` = 1) whatever the direction; 0 otherwise. Returns 1 if the weight is positive."""
    free[k, j] = 0.0
    if kind != OUTFLOW or not _interior_quarters(density, volume, k, j, nr, nz) > 0.0:
        return 0
    if vacuum > 0.0:
        free[k, j] = 1.0
        return 1
    if into * u_normal > 0.0:
        free[k, j] = min(into * u_normal / U_FREE, 1.0)
        return 1
    return 0


@njit(cache=True, error_model="numpy")
def receding_nodes(vel_r, vel_z, density, volume, bc, vacuum, free, nr, nz):
    """free[k, j] > 0 (up to 1, `_side_node`) on the outflow sides' boundary nodes (corners
    excepted) whose velocity points into the grid and that carry mass, 0 on the other boundary
    nodes; returns how many are marked. `vel_r`, `vel_z` (cm/s) the start-of-step node
    velocities, `density` (g/cm³) the cells', `vacuum[side]` 1 on the `free` sides, whose
    nodes carrying mass are all marked 1."""
    count = 0
    j0, j1, k0, k1 = NG, NG + nr, NG, NG + nz
    for k in range(k0 + 1, k1):
        count += _side_node(free, k, j0, bc[R_MIN], vacuum[R_MIN], vel_r[k, j0], 1.0, density,
                            volume, nr, nz)
        count += _side_node(free, k, j1, bc[R_MAX], vacuum[R_MAX], vel_r[k, j1], -1.0, density,
                            volume, nr, nz)
    for j in range(j0 + 1, j1):
        count += _side_node(free, k0, j, bc[Z_MIN], vacuum[Z_MIN], vel_z[k0, j], 1.0, density,
                            volume, nr, nz)
        count += _side_node(free, k1, j, bc[Z_MAX], vacuum[Z_MAX], vel_z[k1, j], -1.0, density,
                            volume, nr, nz)
    return count


@njit(cache=True, error_model="numpy", inline="always")
def _free_node(dt, density0, volume, share, pressure, visc_r, visc_z, cell_s, with_stress, area_r,
               area_z, dr, dz, vel_r0, vel_z0, vel_r1, vel_z1, k, j, nr, nz):
    """u^{n+1} of node (k, j) as `accelerate_directional` and `stress_forces` give it, with
    every ghost cell around it empty (no mass, pressure, viscosity or stress)."""
    w_ll = _inside(k - 1, j - 1, nr, nz)
    w_lr = _inside(k - 1, j, nr, nz)
    w_ul = _inside(k, j - 1, nr, nz)
    w_ur = _inside(k, j, nr, nz)
    mass = _interior_mass(density0, volume, share, k, j, nr, nz)
    force_r, force_z = node_forces(pressure, visc_r, visc_z, volume, area_r, area_z, dr, share,
                                   k, j, w_ll, w_lr, w_ul, w_ur)
    u = vel_r0[k, j] - 0.5 * dt / mass * force_r
    w = vel_z0[k, j] - 0.5 * dt / mass * force_z
    if with_stress:
        f_r, f_z = stress_node_forces(cell_s, volume, area_r, dr, dz, k, j, w_ll, w_lr, w_ul,
                                      w_ur)
        u -= dt / mass * f_r
        w -= dt / mass * f_z
    vel_r1[k, j] = u
    vel_z1[k, j] = w


@njit(cache=True, error_model="numpy")
def free_surface_nodes(dt, free, density0, volume, share, pressure, visc_r, visc_z, cell_s,
                       with_stress, area_r, area_z, dr, dz, vel_r0, vel_z0, vel_r1, vel_z1,
                       nr, nz):
    """u^{n+1} (cm/s) of the marked boundary nodes (`receding_nodes`) by their own momentum
    equation with vacuum beyond the side (`_free_node`; `cell_s` the cell deviator, read only
    with `with_stress`). Call before the node halo of u^{n+1}, which keeps these values
    (`halo.halo_nodes` with `keep` = `free`) and copies them into the ghosts."""
    j0, j1, k0, k1 = NG, NG + nr, NG, NG + nz
    for k in range(k0 + 1, k1):
        for j in (j0, j1):
            if free[k, j] > 0.0:
                _free_node(dt, density0, volume, share, pressure, visc_r, visc_z, cell_s,
                           with_stress, area_r, area_z, dr, dz, vel_r0, vel_z0, vel_r1, vel_z1,
                           k, j, nr, nz)
    for j in range(j0 + 1, j1):
        for k in (k0, k1):
            if free[k, j] > 0.0:
                _free_node(dt, density0, volume, share, pressure, visc_r, visc_z, cell_s,
                           with_stress, area_r, area_z, dr, dz, vel_r0, vel_z0, vel_r1, vel_z1,
                           k, j, nr, nz)
