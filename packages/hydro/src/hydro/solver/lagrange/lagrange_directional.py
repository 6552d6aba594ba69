"""Lagrangian step with the artificial viscosity as two uniaxial stresses (single-material path).

Adding q = q_r + q_z to the pressure as a scalar (CloverLeaf's PdV and accelerate) makes it
also work on the hoop compression u_r/r of a converging cylindrical flow, which is smooth and
needs no dissipation: at a converging shock that is a spurious heating of relative size
O(Δr/r). Here each part is a stress along its own direction,
as in the edge viscosity of Caramana, Shashkov & Whalen (1998, J. Comput. Phys. 144, 70):

* q_r works on the cell's r-strain alone, Δt A_c (ū_right − ū_left), with A_c = V/Δr the area
  at the cell centre (r_c Δz cylindrical, Δz planar); its node force is the transpose,
  Σ ± A_c q_r over the four cells around the node (the discrete −(1/r)∂(r q_r)/∂r − q_r/r of a
  stress σ_rr = −q_r, σ_θθ = 0);
* q_z works on the z-strain (z-faces have no hoop part) and pushes along z alone.

The pressure keeps the full volume change and node force of `lagrange`. Forces stay the
transpose of the work, so the step conserves total energy exactly as before; in planar
geometry the only change is that q_r no longer pushes along z nor q_z along r.
"""

from numba import njit, prange

from hydro.solver.grid.layout import NG
from hydro.solver.lagrange.lagrange import node_mass
from hydro.solver.threads import row_kernel


@njit(cache=True, error_model="numpy", inline="always")
def _face_mean(a, b, k0, j0, k1, j1):
    return 0.25 * (a[k0, j0] + a[k1, j1] + b[k0, j0] + b[k1, j1])


@row_kernel
def pdv_directional(vel_r_a, vel_z_a, vel_r_b, vel_z_b, dt_frac, density0, energy0, pressure,
                    visc_r, visc_z, volume, area_r, area_z, dr, density1, energy1, nr, nz):
    """ρ1 (g/cm³), E1 (erg/g) after the volume change swept by face velocities ¼(a + a′ + b + b′).

    Predictor: a = b = u^n, dt_frac = dt/2, `pressure` = P^n. Corrector: a = u^n, b = u^{n+1},
    dt_frac = dt, `pressure` = P^{n+½}. The viscosity acts as uniaxial q_r, q_z:

    E1 = E0 − (P ΔV + q_r ΔV_r' + q_z ΔV_z)/m, ΔV_r' = Δt A_c (ū_right − ū_left) the r-strain
    without its hoop part (A_c = V/Δr, cm²), ΔV_z the z-faces' volume change (cm³).
    """
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            u_left = _face_mean(vel_r_a, vel_r_b, k, j, k + 1, j)
            u_right = _face_mean(vel_r_a, vel_r_b, k, j + 1, k + 1, j + 1)
            bottom = area_z[k, j] * _face_mean(vel_z_a, vel_z_b, k, j, k, j + 1)
            top = area_z[k + 1, j] * _face_mean(vel_z_a, vel_z_b, k + 1, j, k + 1, j + 1)
            strain_z = dt_frac * (top - bottom)
            change = dt_frac * (area_r[k, j + 1] * u_right - area_r[k, j] * u_left) + strain_z
            strain_r = dt_frac * volume[k, j] / dr * (u_right - u_left)
            mass = density0[k, j] * volume[k, j]
            density1[k, j] = mass / (volume[k, j] + change)
            energy1[k, j] = energy0[k, j] - (pressure[k, j] * change + visc_r[k, j] * strain_r
                                             + visc_z[k, j] * strain_z) / mass


@njit(cache=True, error_model="numpy", inline="always")
def node_forces(pressure, visc_r, visc_z, volume, area_r, area_z, dr, share, k, j, w_ll, w_lr,
                w_ul, w_ur):
    """(F_r, F_z) of the pressure and the uniaxial q_r, q_z on node (k, j), twice the force
    (the callers take half the step): each of its four cells (k − 1, j − 1), (k − 1, j),
    (k, j − 1), (k, j) weighted by w_ll, w_lr, w_ul, w_ur — 1, or 0 for a ghost cell that is
    vacuum (`free_surface`). A cell's r-faces push its two node rows as the rows share its mass
    (`remap.contact`): 1 + 2σ on its lower row, 1 − 2σ on its upper (σ = 0: exactly 1)."""
    r_ll = w_ll * (1.0 - 2.0 * share[k - 1, j - 1])
    r_lr = w_lr * (1.0 - 2.0 * share[k - 1, j])
    r_ul = w_ul * (1.0 + 2.0 * share[k, j - 1])
    r_ur = w_ur * (1.0 + 2.0 * share[k, j])
    force_r = (area_r[k, j] * (r_ur * pressure[k, j] - r_ul * pressure[k, j - 1])
               + area_r[k - 1, j] * (r_lr * pressure[k - 1, j]
                                     - r_ll * pressure[k - 1, j - 1])
               + (r_ur * volume[k, j] * visc_r[k, j] - r_ul * volume[k, j - 1] * visc_r[k, j - 1]
                  + r_lr * volume[k - 1, j] * visc_r[k - 1, j]
                  - r_ll * volume[k - 1, j - 1] * visc_r[k - 1, j - 1]) / dr)
    p_ll = w_ll * (pressure[k - 1, j - 1] + visc_z[k - 1, j - 1])
    p_lr = w_lr * (pressure[k - 1, j] + visc_z[k - 1, j])
    p_ul = w_ul * (pressure[k, j - 1] + visc_z[k, j - 1])
    p_ur = w_ur * (pressure[k, j] + visc_z[k, j])
    force_z = area_z[k, j] * (p_ur - p_lr) + area_z[k, j - 1] * (p_ul - p_ll)
    return force_r, force_z


@row_kernel
def accelerate_directional(dt, density0, volume, share, pressure, visc_r, visc_z, area_r, area_z,
                           dr, vel_r0, vel_z0, vel_r1, vel_z1, nr, nz):
    """u^{n+1} (cm/s) at interior and boundary nodes from the gradient of P^{n+½} and of q_r, q_z.

    Node mass: a quarter of each of the four surrounding cells' mass (ghost cells included),
    shifted by their z-share offsets `share` (`lagrange.node_mass`; zeros off the
    multi-material path).
    """
    for i_k in prange(nz + 1):
        k = NG + i_k
        for i_j in range(nr + 1):
            j = NG + i_j
            mass = node_mass(density0, volume, share, k, j)
            step = 0.5 * dt / mass if mass > 0.0 else 0.0  # a node in void keeps its velocity
            force_r, force_z = node_forces(pressure, visc_r, visc_z, volume, area_r, area_z, dr,
                                           share, k, j, 1.0, 1.0, 1.0, 1.0)
            vel_r1[k, j] = vel_r0[k, j] - step * force_r
            vel_z1[k, j] = vel_z0[k, j] - step * force_z
