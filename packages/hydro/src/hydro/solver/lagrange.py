"""Lagrangian step on the staggered grid: PdV (predictor and corrector) and nodal acceleration.

The scheme is CloverLeaf's (Mallinson et al. 2013; Herdman et al. 2012), itself the compatible
staggered-grid predictor–corrector of Wilkins (1964):

1. predictor: ΔV from the start velocities over dt/2, E^{n+½} = E^n − (P^n + q) ΔV / m,
   ρ^{n+½} = ρ^n V/(V + ΔV); the EoS then gives P^{n+½};
2. acceleration: u^{n+1} = u^n − dt/m_node Σ A ΔP^{n+½} (and −ΔA q);
3. corrector: ΔV from the average ½(u^n + u^{n+1}) over dt, with P^{n+½} + q.

ΔV = Σ_faces ± A_f ū_f dt, where ū_f is the mean of the face's two node velocities. Because the
forces of step 2 are the transpose of the volume change of step 3, the Lagrangian step
conserves total energy exactly (planar and, in this linearised volume form, cylindrical). In
cylindrical geometry the face areas and volumes carry the radius (`mesh`), and the force on a
node from r-face areas evaluated at the node radius needs no separate hoop term.
"""

from numba import njit

from hydro.solver.layout import NG


@njit(cache=True, error_model="numpy", inline="always")
def node_mass(density, volume, k, j):
    """Mass (g, per radian or per cm) of node (k, j): a quarter of each of its four cells'
    (ghost cells included)."""
    return 0.25 * (density[k - 1, j - 1] * volume[k - 1, j - 1]
                   + density[k - 1, j] * volume[k - 1, j]
                   + density[k, j] * volume[k, j]
                   + density[k, j - 1] * volume[k, j - 1])


@njit(cache=True, error_model="numpy")
def pdv(vel_r_a, vel_z_a, vel_r_b, vel_z_b, dt_frac, density0, energy0, pressure, visc,
        volume, area_r, area_z, density1, energy1, nr, nz):
    """ρ1 (g/cm³), E1 (erg/g) after the volume change swept by face velocities ¼(a + a′ + b + b′).

    Predictor: a = b = u^n, dt_frac = dt/2, `pressure` = P^n. Corrector: a = u^n, b = u^{n+1},
    dt_frac = dt, `pressure` = P^{n+½}.
    """
    for i_k in range(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            left = area_r[k, j] * 0.25 * (vel_r_a[k, j] + vel_r_a[k + 1, j]
                                          + vel_r_b[k, j] + vel_r_b[k + 1, j])
            right = area_r[k, j + 1] * 0.25 * (vel_r_a[k, j + 1] + vel_r_a[k + 1, j + 1]
                                               + vel_r_b[k, j + 1] + vel_r_b[k + 1, j + 1])
            bottom = area_z[k, j] * 0.25 * (vel_z_a[k, j] + vel_z_a[k, j + 1]
                                            + vel_z_b[k, j] + vel_z_b[k, j + 1])
            top = area_z[k + 1, j] * 0.25 * (vel_z_a[k + 1, j] + vel_z_a[k + 1, j + 1]
                                             + vel_z_b[k + 1, j] + vel_z_b[k + 1, j + 1])
            change = dt_frac * ((right - left) + (top - bottom))
            mass = density0[k, j] * volume[k, j]
            density1[k, j] = mass / (volume[k, j] + change)
            energy1[k, j] = energy0[k, j] - (pressure[k, j] + visc[k, j]) * change / mass


@njit(cache=True, error_model="numpy")
def accelerate(dt, density0, volume, pressure, visc, area_r, area_z, vel_r0, vel_z0,
               vel_r1, vel_z1, nr, nz):
    """u^{n+1} (cm/s) at interior and boundary nodes from the gradient of P^{n+½} + q.

    Node mass: a quarter of each of the four surrounding cells' mass (ghost cells included); a
    node with no mass around it (void) keeps its velocity.
    """
    for i_k in range(nz + 1):
        k = NG + i_k
        for i_j in range(nr + 1):
            j = NG + i_j
            mass = node_mass(density0, volume, k, j)
            step = 0.5 * dt / mass if mass > 0.0 else 0.0  # a node in void stays
            p_ll = pressure[k - 1, j - 1] + visc[k - 1, j - 1]
            p_lr = pressure[k - 1, j] + visc[k - 1, j]
            p_ul = pressure[k, j - 1] + visc[k, j - 1]
            p_ur = pressure[k, j] + visc[k, j]
            force_r = area_r[k, j] * (p_ur - p_ul) + area_r[k - 1, j] * (p_lr - p_ll)
            force_z = area_z[k, j] * (p_ur - p_lr) + area_z[k, j - 1] * (p_ul - p_ll)
            vel_r1[k, j] = vel_r0[k, j] - step * force_r
            vel_z1[k, j] = vel_z0[k, j] - step * force_z
