"""What entered the grid through its sides: advected mass, energy and momentum, and the work
and impulse of the pressure on the sides (the cumulative `RunStats.boundary` array)."""

from numba import njit

from hydro.solver.grid.layout import NG

# slots of the cumulative `boundary` array: what entered the grid through its sides
MASS_IN = 0  # g, advected
INTERNAL_ENERGY_IN = 1  # erg, advected
KINETIC_ENERGY_IN = 2  # erg, advected (face velocity: mean of the face's two nodes)
WORK_IN = 3  # erg, done on the grid by the pressure (and q) of the boundary cells' faces
MOMENTUM_R_IN = 4  # g cm/s, advected plus the impulse of the boundary pressure
MOMENTUM_Z_IN = 5  # g cm/s
N_BOUNDARY = 6


@njit(cache=True, error_model="numpy", inline="always")
def _advected(out, m, e, ur, uz):
    out[MASS_IN] += m
    out[INTERNAL_ENERGY_IN] += e
    out[KINETIC_ENERGY_IN] += 0.5 * m * (ur * ur + uz * uz)
    out[MOMENTUM_R_IN] += m * ur
    out[MOMENTUM_Z_IN] += m * uz


@njit(cache=True, error_model="numpy")
def boundary_advection_r(mass_flux_r, energy_flux_r, vel_r, vel_z, nr, nz, out):
    """Add what a remap sweep along r carried in through the r-sides (g, erg, g cm/s)."""
    for i_k in range(nz):
        k = NG + i_k
        for j, sign in ((NG, 1.0), (NG + nr, -1.0)):
            _advected(out, sign * mass_flux_r[k, j], sign * energy_flux_r[k, j],
                      0.5 * (vel_r[k, j] + vel_r[k + 1, j]),
                      0.5 * (vel_z[k, j] + vel_z[k + 1, j]))


@njit(cache=True, error_model="numpy")
def boundary_advection_z(mass_flux_z, energy_flux_z, vel_r, vel_z, nr, nz, out):
    """Add what a remap sweep along z carried in through the z-sides (g, erg, g cm/s)."""
    for i_j in range(nr):
        j = NG + i_j
        for k, sign in ((NG, 1.0), (NG + nz, -1.0)):
            _advected(out, sign * mass_flux_z[k, j], sign * energy_flux_z[k, j],
                      0.5 * (vel_r[k, j] + vel_r[k, j + 1]),
                      0.5 * (vel_z[k, j] + vel_z[k, j + 1]))


@njit(cache=True, error_model="numpy")
def boundary_forces_directional(dt, pressure, visc_r, visc_z, vol_flux_r, vol_flux_z, volume,
                                area_r, area_z, dr, free, nr, nz, out):
    """Add the work (erg) and impulse (g cm/s) of the boundary cells' P, q_r, q_z on the sides.

    The corrector's P^{n+½} of a boundary cell acts on its face in the side: work in = P × the
    volume the face sweeps inward, impulse in = P A Δt along the inward normal (on walls the
    first vanishes and the second is the wall's push). On the r-sides the cell's q_r acts
    through the area at its centre, A_c = V/Δr (its work is q_r A_c ū Δt with ū Δt = swept
    volume / face area); on the z-sides q_z acts through the z-face area like the pressure.
    A side face acts with the share of its two nodes that are not free-surface nodes
    (`free` = 1 there, `free_surface`): vacuum beyond a free node does no work.
    """
    for i_k in range(nz):
        k = NG + i_k
        for j_cell, j_face, sign in ((NG, NG, 1.0), (NG + nr - 1, NG + nr, -1.0)):
            a_c = volume[k, j_cell] / dr
            a_f = area_r[k, j_face]
            swept = vol_flux_r[k, j_face]
            share = sign * (1.0 - 0.5 * (free[k, j_face] + free[k + 1, j_face]))
            q_work = visc_r[k, j_cell] * a_c * swept / a_f if a_f > 0.0 else 0.0
            out[WORK_IN] += share * (pressure[k, j_cell] * swept + q_work)
            out[MOMENTUM_R_IN] += share * dt * (pressure[k, j_cell] * a_f
                                                + visc_r[k, j_cell] * a_c)
    for i_j in range(nr):
        j = NG + i_j
        lo, hi = NG, NG + nz - 1
        s_lo = 1.0 - 0.5 * (free[NG, j] + free[NG, j + 1])
        s_hi = 1.0 - 0.5 * (free[NG + nz, j] + free[NG + nz, j + 1])
        p_lo = s_lo * (pressure[lo, j] + visc_z[lo, j])
        p_hi = s_hi * (pressure[hi, j] + visc_z[hi, j])
        out[WORK_IN] += p_lo * vol_flux_z[NG, j] - p_hi * vol_flux_z[NG + nz, j]
        out[MOMENTUM_Z_IN] += dt * (p_lo * area_z[NG, j] - p_hi * area_z[NG + nz, j])
