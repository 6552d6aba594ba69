"""Remap of the cell fields back to the fixed grid: directionally split, van Leer limited.

After the Lagrangian step each face has swept the volume `vol_flux` (cm³, positive toward +r or
+z). A sweep in direction d moves mass and internal energy across the d-faces (CloverLeaf's
advec_cell, Mallinson et al. 2013): the first sweep of a step starts from the Lagrangian volume
V + ΔV_r + ΔV_z and ends at V + ΔV_other, the second from V + ΔV_d to V. Face values are the
upwind (donor) cell's value plus a van Leer (1977) harmonic-mean slope,

    q_f = q_D + ½ (1 − σ) φ(q_D − q_U, q_W − q_D),   φ(a, b) = 2ab/(a + b) if ab > 0 else 0,

(U upwind, D donor, W downwind cell along the flow; σ the fraction of the donor swept), which
is second order where smooth and monotone. Density is advected by volume, specific energy by
mass, so mass and internal energy are conserved to round-off.

`slope` (the scene's `[solver] remap_order`: 1.0 for order 2, 0.0 for order 1) multiplies the
limited slope term of every face value; 0 leaves the donor cell's value (first-order donor cell).
The same factor reaches the per-material (`mixed_remap`), α (`alpha_remap`) and node-momentum
(`momentum`) remaps; the stress remap (`strength_remap`) is donor cell at either order. The
public kernels default to `slope = 1.0`. `0.5 * slope` is loop-invariant, so order 2 costs what
it did before the switch.
"""

from numba import njit, prange

from hydro.solver.grid.layout import NG
from hydro.solver.threads import row_kernel


@njit(cache=True, error_model="numpy")
def van_leer(d_up, d_down):
    """Harmonic-mean (van Leer) limited difference; zero at an extremum."""
    prod = d_up * d_down
    if prod <= 0.0:
        return 0.0
    return 2.0 * prod / (d_up + d_down)


@row_kernel
def volume_fluxes(dt, area_r, area_z, vel_r0, vel_z0, vel_r1, vel_z1, vol_flux_r, vol_flux_z):
    """Volume (cm³) swept through every face by the step's mean velocity ½(u^n + u^{n+1})."""
    for k in prange(vol_flux_r.shape[0]):
        for j in range(vol_flux_r.shape[1]):
            vol_flux_r[k, j] = 0.25 * dt * area_r[k, j] * (
                vel_r0[k, j] + vel_r0[k + 1, j] + vel_r1[k, j] + vel_r1[k + 1, j])
    for k in prange(vol_flux_z.shape[0]):
        for j in range(vol_flux_z.shape[1]):
            vol_flux_z[k, j] = 0.25 * dt * area_z[k, j] * (
                vel_z0[k, j] + vel_z0[k, j + 1] + vel_z1[k, j] + vel_z1[k, j + 1])


@row_kernel
def sweep_volumes(volume, vol_flux_r, vol_flux_z, along_r, first, pre_vol, post_vol):
    """Cell volumes (cm³) before and after a sweep along r (`along_r`) or z, first or second."""
    for k in prange(volume.shape[0]):
        for j in range(volume.shape[1]):
            dv_r = vol_flux_r[k, j + 1] - vol_flux_r[k, j]
            dv_z = vol_flux_z[k + 1, j] - vol_flux_z[k, j]
            dv_d = dv_r if along_r else dv_z
            if first:
                pre_vol[k, j] = volume[k, j] + (dv_r + dv_z)
                post_vol[k, j] = pre_vol[k, j] - dv_d
            else:
                pre_vol[k, j] = volume[k, j] + dv_d
                post_vol[k, j] = volume[k, j]


@njit(cache=True, error_model="numpy")
def _face_fluxes(flux, rho_u, rho_d, rho_w, e_u, e_d, e_w, vol_d, slope):
    """Mass (g) and internal energy (erg) through one face of volume flux `flux`; `slope` (1 or
    0) scales the limited slope term (module doc)."""
    sigma = abs(flux) / vol_d
    mass = flux * (rho_d + 0.5 * slope * (1.0 - sigma) * van_leer(rho_d - rho_u, rho_w - rho_d))
    sigma_m = abs(mass) / (rho_d * vol_d)
    energy = mass * (e_d + 0.5 * slope * (1.0 - sigma_m) * van_leer(e_d - e_u, e_w - e_d))
    return mass, energy


@njit(cache=True, error_model="numpy")
def _upwind_fluxes(f, rho_m2, rho_m1, rho_0, rho_p1, e_m2, e_m1, e_0, e_p1, vol_m1, vol_0,
                   slope):
    """Fluxes through the face between cells m1 and 0 (neighbours m2, p1 beyond them).

    Both donor choices are evaluated and the sign of the volume flux `f` picks one: fixed
    offsets instead of flow-dependent indices let the loop vectorise.
    """
    m_pos, e_pos = _face_fluxes(f, rho_m2, rho_m1, rho_0, e_m2, e_m1, e_0, vol_m1, slope)
    m_neg, e_neg = _face_fluxes(f, rho_p1, rho_0, rho_m1, e_p1, e_0, e_m1, vol_0, slope)
    positive = f > 0.0
    return (m_pos if positive else m_neg), (e_pos if positive else e_neg)


@row_kernel
def cell_fluxes_r(vol_flux_r, density, energy, pre_vol, mass_flux_r, energy_flux_r, nr,
                  slope=1.0):
    """Mass and energy through the interior and boundary r-faces, every row (ghost rows too)."""
    for k in prange(density.shape[0]):
        for i_j in range(nr + 1):
            j = NG + i_j
            m, e = _upwind_fluxes(vol_flux_r[k, j], density[k, j - 2], density[k, j - 1],
                                  density[k, j], density[k, j + 1], energy[k, j - 2],
                                  energy[k, j - 1], energy[k, j], energy[k, j + 1],
                                  pre_vol[k, j - 1], pre_vol[k, j], slope)
            mass_flux_r[k, j] = m
            energy_flux_r[k, j] = e


@row_kernel
def cell_fluxes_z(vol_flux_z, density, energy, pre_vol, mass_flux_z, energy_flux_z, nz,
                  slope=1.0):
    """Mass and energy through the interior and boundary z-faces, every column."""
    for i_k in prange(nz + 1):
        k = NG + i_k
        for j in range(density.shape[1]):
            m, e = _upwind_fluxes(vol_flux_z[k, j], density[k - 2, j], density[k - 1, j],
                                  density[k, j], density[k + 1, j], energy[k - 2, j],
                                  energy[k - 1, j], energy[k, j], energy[k + 1, j],
                                  pre_vol[k - 1, j], pre_vol[k, j], slope)
            mass_flux_z[k, j] = m
            energy_flux_z[k, j] = e


@njit(cache=True, error_model="numpy")
def _update(rho, e, pre, post, m_in, m_out, e_in, e_out):
    pre_mass = rho * pre
    post_mass = pre_mass + m_in - m_out
    return post_mass / post, (e * pre_mass + e_in - e_out) / post_mass


@row_kernel
def cell_update_r(density, energy, pre_vol, post_vol, mass_flux_r, energy_flux_r, nr, nz):
    """ρ and E of the interior cells after the r-sweep's fluxes."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            density[k, j], energy[k, j] = _update(
                density[k, j], energy[k, j], pre_vol[k, j], post_vol[k, j],
                mass_flux_r[k, j], mass_flux_r[k, j + 1],
                energy_flux_r[k, j], energy_flux_r[k, j + 1])


@row_kernel
def cell_update_z(density, energy, pre_vol, post_vol, mass_flux_z, energy_flux_z, nr, nz):
    """ρ and E of the interior cells after the z-sweep's fluxes."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            density[k, j], energy[k, j] = _update(
                density[k, j], energy[k, j], pre_vol[k, j], post_vol[k, j],
                mass_flux_z[k, j], mass_flux_z[k + 1, j],
                energy_flux_z[k, j], energy_flux_z[k + 1, j])
