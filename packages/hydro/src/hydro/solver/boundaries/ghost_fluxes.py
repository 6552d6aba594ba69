"""Tangential material fluxes in the ghost cells of outflow sides, copied from the boundary cells.

A remap sweep along z also computes the z-face fluxes of the ghost columns beyond the r-sides
(and a sweep along r those of the ghost rows beyond the z-sides): `momentum.node_masses_z`
averages them with the boundary column's into the dual mass flux of the boundary nodes, whose
mass after the sweep is taken from the ghost cells' halo copy of the boundary cell. On an
outflow side (a zero-gradient copy) the ghost cell's own PLIC reconstruction has no gradient
across the side, so its interface normal, and with it the share of each material in the swept
slab, can differ completely from the boundary cell's.

Here, after the sweep's material fluxes, every ghost column (row) of an outflow side takes the
fluxes of the boundary column (row) it copies, per unit of volume flux: material m moves
F_g φ_m ρ_m with the boundary cell's shares φ_m ρ_m = mflux_m / F_b (and likewise volume and
energy), zero where the boundary face moves nothing or the other way. That is what the copied
state moves, so the boundary nodes' masses stay consistent with the cells around them. Mirror
sides (their ghosts mirror the data, so their reconstruction is mirrored too) and inflow sides
(a prescribed state) are left as computed.
"""

from numba import njit

from hydro.solver.grid.layout import NG, OUTFLOW, R_MAX, R_MIN, Z_MAX, Z_MIN


@njit(cache=True, error_model="numpy", inline="always")
def _copy_face(vol_flux, vflux, mflux, eflux, mass_flux, energy_flux, n, kg, jg, kb, jb):
    """Fluxes through ghost face (kg, jg) from those of boundary face (kb, jb), per unit of
    volume flux (module doc)."""
    f_b, f_g = vol_flux[kb, jb], vol_flux[kg, jg]
    scale = f_g / f_b if f_b * f_g > 0.0 else 0.0
    mass, energy = 0.0, 0.0
    for m in range(n):
        vflux[m, kg, jg] = scale * vflux[m, kb, jb]
        mflux[m, kg, jg] = scale * mflux[m, kb, jb]
        eflux[m, kg, jg] = scale * eflux[m, kb, jb]
        mass += mflux[m, kg, jg]
        energy += eflux[m, kg, jg]
    mass_flux[kg, jg] = mass
    energy_flux[kg, jg] = energy


@njit(cache=True, error_model="numpy")
def outflow_ghost_fluxes_z(vol_flux_z, vflux, mflux, eflux, mass_flux_z, energy_flux_z, n, bc,
                           nr, nz):
    """z-face fluxes (cm³, g, erg) of the ghost columns of outflow r-sides (module doc)."""
    for i_k in range(nz + 1):
        k = NG + i_k
        for i in range(NG):
            if bc[R_MIN] == OUTFLOW:
                _copy_face(vol_flux_z, vflux, mflux, eflux, mass_flux_z, energy_flux_z, n, k,
                           NG - 1 - i, k, NG)
            if bc[R_MAX] == OUTFLOW:
                _copy_face(vol_flux_z, vflux, mflux, eflux, mass_flux_z, energy_flux_z, n, k,
                           NG + nr + i, k, NG + nr - 1)


@njit(cache=True, error_model="numpy")
def outflow_ghost_fluxes_r(vol_flux_r, vflux, mflux, eflux, mass_flux_r, energy_flux_r, n, bc,
                           nr, nz):
    """r-face fluxes (cm³, g, erg) of the ghost rows of outflow z-sides (module doc)."""
    for i_j in range(nr + 1):
        j = NG + i_j
        for i in range(NG):
            if bc[Z_MIN] == OUTFLOW:
                _copy_face(vol_flux_r, vflux, mflux, eflux, mass_flux_r, energy_flux_r, n,
                           NG - 1 - i, j, NG, j)
            if bc[Z_MAX] == OUTFLOW:
                _copy_face(vol_flux_r, vflux, mflux, eflux, mass_flux_r, energy_flux_r, n,
                           NG + nz + i, j, NG + nz - 1, j)
