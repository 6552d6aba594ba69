"""Remap of the distension α of a porous material with its material, mass-weighted.

α is a per-unit-mass quantity of its material (like E_m): its conserved form is the α-mass
α m = ρ_s V, the solid density ρ_s = αρ times the volume. A sweep moves α-mass through each
face and the cell's new α is its α-mass after the fluxes over its new mass:

    α_new = (α f ρ V_pre + A_low − A_high) / m_new.

The face α-mass A is the face's material volume times the solid density at the face — the
same van Leer face value (`remap.van_leer`, the limiter and swept-fraction factor of the
density) applied to ρ_s = αρ, its slope weighted by how nearly the material fills the donor
and both its neighbours along the sweep (`mixed_remap.purity_weight`, as for the density),
and mass flux × donor α where that weight is 0 (genuinely mixed cells).

`slope` (0 for `[solver] remap_order = 1`, `remap` module doc) drops the ρ_s slope term.

α is clipped to [1, α0] after the sweep (the ratio of two separately limited fluxes can leave
the range by round-off-sized amounts). A material absent after the sweep gets α0. A residue
merged into another material (`mixed_remap._merge_residues`, ≤ 1e-12 of a cell) brings its
mass but not its α-mass; the clip bounds that round-off-sized error.
"""

from numba import njit, prange

from hydro.solver.grid.layout import NG
from hydro.solver.remap.mixed_remap import purity_weight
from hydro.solver.remap.remap import van_leer
from hydro.solver.threads import row_kernel


@njit(cache=True, error_model="numpy", inline="always")
def _face(f, vol_m, mass_m, f_u, f_d, f_w, a_u, a_d, a_w, r_u, r_d, r_w, pre_d, slope):
    """α-mass (g) through one face: ρ_s with the van Leer slope weighted as the density's
    (`mixed_remap.purity_weight` of the material's fractions f_u, f_d, f_w), or, where that
    weight is 0, mass flux × donor α."""
    w = purity_weight(f_u, f_d, f_w)
    if w > 0.0:
        s_u, s_d, s_w = a_u * r_u, a_d * r_d, a_w * r_w
        sigma = abs(f) / pre_d
        return vol_m * (s_d + 0.5 * slope * w * (1.0 - sigma) * van_leer(s_d - s_u, s_w - s_d))
    return mass_m * a_d


@row_kernel
def alpha_fluxes_r(vol_flux_r, vflux, mflux, alpha, rho, frac, pre_vol, aflux, nr, nz,
                   slope=1.0):
    """α-mass (g) of material m through the r-faces of the interior rows (module doc)."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr + 1):
            j = NG + i_j
            f = vol_flux_r[k, j]
            if f > 0.0:
                aflux[k, j] = _face(f, vflux[k, j], mflux[k, j], frac[k, j - 2],
                                    frac[k, j - 1], frac[k, j], alpha[k, j - 2],
                                    alpha[k, j - 1], alpha[k, j], rho[k, j - 2], rho[k, j - 1],
                                    rho[k, j], pre_vol[k, j - 1], slope)
            else:
                aflux[k, j] = _face(f, vflux[k, j], mflux[k, j], frac[k, j + 1],
                                    frac[k, j], frac[k, j - 1], alpha[k, j + 1], alpha[k, j],
                                    alpha[k, j - 1], rho[k, j + 1], rho[k, j], rho[k, j - 1],
                                    pre_vol[k, j], slope)


@row_kernel
def alpha_fluxes_z(vol_flux_z, vflux, mflux, alpha, rho, frac, pre_vol, aflux, nr, nz,
                   slope=1.0):
    """As `alpha_fluxes_r` through the z-faces of the interior columns."""
    for i_k in prange(nz + 1):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            f = vol_flux_z[k, j]
            if f > 0.0:
                aflux[k, j] = _face(f, vflux[k, j], mflux[k, j], frac[k - 2, j],
                                    frac[k - 1, j], frac[k, j], alpha[k - 2, j],
                                    alpha[k - 1, j], alpha[k, j], rho[k - 2, j], rho[k - 1, j],
                                    rho[k, j], pre_vol[k - 1, j], slope)
            else:
                aflux[k, j] = _face(f, vflux[k, j], mflux[k, j], frac[k + 1, j],
                                    frac[k, j], frac[k - 1, j], alpha[k + 1, j], alpha[k, j],
                                    alpha[k - 1, j], rho[k + 1, j], rho[k, j], rho[k - 1, j],
                                    pre_vol[k, j], slope)


@row_kernel
def alpha_mass(frac, rho, alpha, pre_vol, aflux, dk, dj, amass_after, nr, nz):
    """α-mass of one material in each interior cell after the sweep's fluxes (call before
    `mixed_remap.material_update` changes f and ρ). dj = 1 for an r-sweep, dk = 1 for z."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            held = alpha[k, j] * frac[k, j] * rho[k, j] * pre_vol[k, j]
            amass_after[k, j] = held + aflux[k, j] - aflux[k + dk, j + dj]


@row_kernel
def alpha_from_mass(amass_after, mass, alpha0, alpha, nr, nz):
    """α = α-mass / mass, clipped to [1, α0]; α0 where the material's mass is zero."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            m = mass[k, j]
            a = amass_after[k, j] / m if m > 0.0 else alpha0
            alpha[k, j] = min(max(a, 1.0), alpha0)
