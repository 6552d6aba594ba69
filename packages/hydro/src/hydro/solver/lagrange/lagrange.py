"""Lagrangian step on the staggered grid: the scheme, and the node mass its kernels share.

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
node from r-face areas evaluated at the node radius needs no separate hoop term. The kernels
are `lagrange_directional` (one material) and `mixed_lagrange` (several).
"""

from numba import njit


@njit(cache=True, error_model="numpy", inline="always")
def node_mass(density, volume, share, k, j):
    """Mass (g, per radian or per cm) of node (k, j): a quarter of each of its four cells'
    (ghost cells included), shifted by the cells' z-share offsets σ (`remap.contact`: + σm/2
    from the two cells above the node, − σm/2 from the two below; σ = 0 adds exactly 0)."""
    quarters = 0.25 * (density[k - 1, j - 1] * volume[k - 1, j - 1]
                       + density[k - 1, j] * volume[k - 1, j]
                       + density[k, j] * volume[k, j]
                       + density[k, j - 1] * volume[k, j - 1])
    return quarters + 0.5 * (share[k, j - 1] * density[k, j - 1] * volume[k, j - 1]
                             + share[k, j] * density[k, j] * volume[k, j]
                             - share[k - 1, j - 1] * density[k - 1, j - 1] * volume[k - 1, j - 1]
                             - share[k - 1, j] * density[k - 1, j] * volume[k - 1, j])


