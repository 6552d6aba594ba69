"""The state check of a multi-material run: fractions, material states and velocities sane."""

import math

from numba import njit

from hydro.solver import diagnostics as diag
from hydro.solver.grid.layout import NG

#: Round-off allowed on a volume fraction outside [0, 1] and on their sum above 1.
FRAC_SLACK = 1.0e-9

BAD_FRACTION = 5  # a volume fraction outside [0, 1] or materials filling more than the cell
REASONS = {**diag.REASONS, BAD_FRACTION: "volume fraction outside [0, 1] or summing above 1"}


@njit(cache=True, error_model="numpy", inline="always")
def _cell_code(frac, rho, ener, mat_p, mat_c, n, k, j):
    total = 0.0
    for m in range(n):
        f = frac[m, k, j]
        if not (-FRAC_SLACK <= f <= 1.0 + FRAC_SLACK):
            return BAD_FRACTION
        total += f
        if f > 0.0:
            if not (rho[m, k, j] > 0.0 and math.isfinite(rho[m, k, j])):
                return diag.BAD_DENSITY
            if not math.isfinite(ener[m, k, j]):
                return diag.BAD_ENERGY
            if not (math.isfinite(mat_p[m, k, j]) and math.isfinite(mat_c[m, k, j])):
                return diag.BAD_PRESSURE
    if total > 1.0 + FRAC_SLACK or not (frac[n, k, j] >= -FRAC_SLACK):
        return BAD_FRACTION
    return diag.OK


@njit(cache=True, error_model="numpy")
def _suspect(frac, rho, ener, mat_p, mat_c, vel_r, vel_z, n, nr, nz):
    """A branch-free scan: True if some interior cell may fail `_cell_code` (non-finite
    values poison a sum; bad fractions and densities count)."""
    poison = 0.0
    count = 0
    for i_k in range(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            total = 0.0
            for m in range(n):
                x = frac[m, k, j]
                total += x
                count += (x < -FRAC_SLACK) | (x > 1.0 + FRAC_SLACK)
            count += (total > 1.0 + FRAC_SLACK) | (frac[n, k, j] < -FRAC_SLACK)
    for m in range(n):
        f, r, e, p, c = frac[m], rho[m], ener[m], mat_p[m], mat_c[m]
        for i_k in range(nz):
            k = NG + i_k
            for i_j in range(nr):
                j = NG + i_j
                present = f[k, j] > 0.0
                poison += (0.0 * (r[k, j] + e[k, j] + p[k, j] + c[k, j])) if present else 0.0
                count += present & (r[k, j] <= 0.0)
    for i_k in range(nz + 1):
        k = NG + i_k
        for i_j in range(nr + 1):
            j = NG + i_j
            poison += 0.0 * (vel_r[k, j] + vel_z[k, j])
    return count > 0 or not (poison == 0.0)


@njit(cache=True, error_model="numpy")
def first_bad_cell_mixed(frac, rho, ener, mat_p, mat_c, vel_r, vel_z, n, nr, nz, out_cell):
    """Reason code (`REASONS`) of the first interior cell (row-major) that is not sane, else OK.

    Void cells are sane; a material present in a cell needs ρ_m > 0 and finite E_m, P_m, c_m.
    A fast scan (`_suspect`) runs first; the row-major search only when it finds something.
    """
    if not _suspect(frac, rho, ener, mat_p, mat_c, vel_r, vel_z, n, nr, nz):
        return diag.OK
    for i_k in range(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            code = _cell_code(frac, rho, ener, mat_p, mat_c, n, k, j)
            if code == diag.OK and not (math.isfinite(vel_r[k, j])
                                        and math.isfinite(vel_z[k, j])):
                code = diag.BAD_VELOCITY
            if code != diag.OK:
                out_cell[0] = i_k
                out_cell[1] = i_j
                return code
    return diag.OK
