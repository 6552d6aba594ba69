"""CFL time step: the shorter of the sound (with viscosity) and advection crossing times.

A Lagrange-remap step has two stability limits, taken separately as in CloverLeaf
(`calc_dt`: `dtc_safe` on the sound speed, `dtu_safe` on the velocity): the Lagrangian phase
moves with the material, so only sound (stiffened by the viscosity, c_q² = c² + 2q/ρ) must not
cross a cell in a step, whatever the flow speed; the remap must not sweep more than a cell, so
|u| Δt < Δ. The time step is the CFL number times the shorter of Δ/c_q and Δ/|u| in each
direction.

The kernel writes each interior cell's time into a scratch array; the driver takes its minimum
(and, if the step collapses, the cell that set it) with NumPy. Split this way the loop
vectorises; a running minimum with the cell index does not.
"""

import math
from typing import Final

from numba import njit, prange

from hydro.solver.grid.layout import NG, TINY
from hydro.solver.threads import row_kernel

#: Largest ratio of one step to the previous one (lets the first steps settle).
DT_RISE: Final = 1.5
#: A step shorter than DT_FLOOR_FRACTION × the first step stops the run (collapsed time step).
DT_FLOOR_FRACTION: Final = 1.0e-9


@njit(cache=True, error_model="numpy", inline="always")
def _cell_time(density, soundspeed, visc, vel_r, vel_z, dr, dz, k, j):
    c = math.sqrt(soundspeed[k, j] ** 2 + 2.0 * visc[k, j] / max(density[k, j], TINY))
    ur = max(abs(vel_r[k, j]), abs(vel_r[k, j + 1]), abs(vel_r[k + 1, j]),
             abs(vel_r[k + 1, j + 1]))
    uz = max(abs(vel_z[k, j]), abs(vel_z[k, j + 1]), abs(vel_z[k + 1, j]),
             abs(vel_z[k + 1, j + 1]))
    return min(dr / max(c, ur, TINY), dz / max(c, uz, TINY))


@row_kernel
def cell_times(density, soundspeed, visc, vel_r, vel_z, dr, dz, nr, nz, out):
    """out[k, j] = min(Δr/max(c_q, |u_r|), Δz/max(c_q, |u_z|)) (s) of interior cell (k, j).

    c_q² = c² + 2q/ρ (q = 0 in void, where ρ = 0); |u| the largest over the cell's four corner
    nodes. The time step is the CFL number times the minimum; a NaN state gives NaN there.
    """
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            out[i_k, i_j] = _cell_time(density, soundspeed, visc, vel_r, vel_z, dr, dz, k,
                                       NG + i_j)
