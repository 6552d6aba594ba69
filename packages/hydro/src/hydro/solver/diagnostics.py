"""Conservation sums over the interior and the check that the state is sane."""

import math

import numpy as np
from numba import njit

from hydro.solver.grid.layout import NG

# slots of the `totals` array
MASS = 0  # g
MOMENTUM_R = 1  # g cm/s
MOMENTUM_Z = 2  # g cm/s
INTERNAL_ENERGY = 3  # erg
KINETIC_ENERGY = 4  # erg
N_TOTALS = 5


@njit(cache=True, error_model="numpy")
def totals(density, energy, vel_r, vel_z, volume, share, nr, nz, out):
    """Mass, momentum and energy of the interior cells into `out` (per unit `volume` measure).

    A cell's kinetic energy and momentum use its mass and the mean over its four corner nodes,
    weighed as the node masses are: (½ + σ)/2 each for its lower corners and (½ − σ)/2 for its
    upper ones (`share` = σ, `remap.contact`; σ = 0 adds exactly 0 to the plain quarters).
    """
    out[:] = 0.0
    for i_k in range(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            m = density[k, j] * volume[k, j]
            ur = 0.25 * (vel_r[k, j] + vel_r[k, j + 1] + vel_r[k + 1, j] + vel_r[k + 1, j + 1])
            uz = 0.25 * (vel_z[k, j] + vel_z[k, j + 1] + vel_z[k + 1, j] + vel_z[k + 1, j + 1])
            u2 = 0.25 * (vel_r[k, j] ** 2 + vel_r[k, j + 1] ** 2 + vel_r[k + 1, j] ** 2
                         + vel_r[k + 1, j + 1] ** 2 + vel_z[k, j] ** 2 + vel_z[k, j + 1] ** 2
                         + vel_z[k + 1, j] ** 2 + vel_z[k + 1, j + 1] ** 2)
            sigma = share[k, j]
            if sigma != 0.0:  # lower row − upper row, times σ/2
                ur += 0.5 * sigma * (vel_r[k, j] + vel_r[k, j + 1] - vel_r[k + 1, j]
                                     - vel_r[k + 1, j + 1])
                uz += 0.5 * sigma * (vel_z[k, j] + vel_z[k, j + 1] - vel_z[k + 1, j]
                                     - vel_z[k + 1, j + 1])
                u2 += 0.5 * sigma * (vel_r[k, j] ** 2 + vel_r[k, j + 1] ** 2
                                     - vel_r[k + 1, j] ** 2 - vel_r[k + 1, j + 1] ** 2
                                     + vel_z[k, j] ** 2 + vel_z[k, j + 1] ** 2
                                     - vel_z[k + 1, j] ** 2 - vel_z[k + 1, j + 1] ** 2)
            out[MASS] += m
            out[MOMENTUM_R] += m * ur
            out[MOMENTUM_Z] += m * uz
            out[INTERNAL_ENERGY] += m * energy[k, j]
            out[KINETIC_ENERGY] += 0.5 * m * u2


# reasons returned by `first_bad_cell`
OK = 0
BAD_DENSITY = 1  # density ≤ 0 or not finite
BAD_ENERGY = 2  # specific energy not finite
BAD_PRESSURE = 3  # pressure or sound speed not finite
BAD_VELOCITY = 4  # a corner velocity not finite
REASONS = {
    BAD_DENSITY: "density not positive or not finite",
    BAD_ENERGY: "specific internal energy not finite",
    BAD_PRESSURE: "pressure or sound speed not finite",
    BAD_VELOCITY: "velocity not finite",
}


@njit(cache=True, error_model="numpy")
def first_bad_cell(density, energy, pressure, soundspeed, vel_r, vel_z, nr, nz, out_cell):
    """Reason code of the first interior cell (row-major) whose state is not sane, else OK."""
    for i_k in range(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            code = OK
            if not (density[k, j] > 0.0 and math.isfinite(density[k, j])):
                code = BAD_DENSITY
            elif not math.isfinite(energy[k, j]):
                code = BAD_ENERGY
            elif not (math.isfinite(pressure[k, j]) and math.isfinite(soundspeed[k, j])):
                code = BAD_PRESSURE
            elif not (np.isfinite(vel_r[k, j]) and np.isfinite(vel_z[k, j])):
                code = BAD_VELOCITY
            if code != OK:
                out_cell[0] = k - NG
                out_cell[1] = j - NG
                return code
    return OK
