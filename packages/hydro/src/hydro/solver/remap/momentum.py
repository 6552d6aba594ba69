"""Conservative remap of node momentum (CloverLeaf's advec_mom, with a van Leer limiter).

Each sweep follows the cell sweep of the same direction. The dual (node-centred) cells exchange
mass through dual faces at the cell centres: the mass flux through dual face n (between nodes n
and n + 1) is the mean of the four cell-face mass fluxes around it. The node mass after the
sweep is a quarter of its four cells' mass (the cells' post-sweep density × post-sweep volume),
and before it that minus the net dual inflow. Where a void gap separates a cell's material from
one of its node rows (`contact`), the cell's z-share offset σ moves mass between its rows: node
masses shift by ± σm/2 and the dual fluxes carry the change of σm, so the two stay consistent;
σ = 0 everywhere gives the plain scheme bit for bit. Each velocity component is then advected
with those mass fluxes and van Leer limited face values, so momentum is conserved to round-off
in the interior. `slope` (0 for `[solver] remap_order = 1`, `remap` module doc) leaves the
donor node's velocity.
"""

from numba import njit, prange

from hydro.solver.grid.layout import NG
from hydro.solver.remap.contact import donor_share_fluxes
from hydro.solver.remap.remap import van_leer
from hydro.solver.threads import row_kernel

#: A node whose mass falls below this fraction of its mass before the sweep has been emptied
#: (material left it for void): its remapped velocity would be round-off over round-off.
EMPTIED = 1.0e-9


@njit(cache=True, error_model="numpy", inline="always")
def _offset_mass(share, density, post_vol, k, j):
    """σ m (g) of cell (k, j): its lower node row's mass above the even half (`contact`)."""
    return share[k, j] * density[k, j] * post_vol[k, j]


@njit(cache=True, error_model="numpy", inline="always")
def _node_mass_post(density, post_vol, share, n, j):
    """Node (n, j)'s mass (g) after a sweep: the quarters of its four cells, shifted by the
    cells' z-share offsets (`contact`; 0 gives the plain quarters bit for bit)."""
    quarters = 0.25 * (density[n - 1, j - 1] * post_vol[n - 1, j - 1]
                       + density[n - 1, j] * post_vol[n - 1, j]
                       + density[n, j - 1] * post_vol[n, j - 1]
                       + density[n, j] * post_vol[n, j])
    return quarters + 0.5 * (_offset_mass(share, density, post_vol, n, j - 1)
                             + _offset_mass(share, density, post_vol, n, j)
                             - _offset_mass(share, density, post_vol, n - 1, j - 1)
                             - _offset_mass(share, density, post_vol, n - 1, j))


@row_kernel
def node_masses_r(mass_flux_r, density, post_vol, share, share_new, node_flux, node_mass_pre,
                  node_mass_post, nr, nz):
    """Dual-face mass fluxes (g) and node masses before and after an r-sweep.

    The z-share offset σ of each cell (`contact`) moves with the mass: the mass through an
    r-face carries its donor's σ, G = σ_donor F, into the acceptor (`contact.carry_shares_r`
    gives the new σ, `share_new`), and the part of it in the donor's lower node row crosses
    the dual faces with it. `share` is updated to `share_new`.
    """
    ncr = density.shape[1]
    for i_k in prange(nz + 1):
        k = NG + i_k
        for n in range(node_flux.shape[1] - 1):
            flux = 0.25 * (mass_flux_r[k - 1, n] + mass_flux_r[k, n]
                           + mass_flux_r[k - 1, n + 1] + mass_flux_r[k, n + 1])
            if n >= 1 and n + 1 < ncr:
                flux += 0.5 * (_sigma_flux(mass_flux_r, share, k, n)
                               - _sigma_flux(mass_flux_r, share, k - 1, n))
            node_flux[k, n] = flux
    share[:] = share_new
    for i_k in prange(nz + 1):
        k = NG + i_k
        for i_n in range(node_flux.shape[1] - 2):
            n = 1 + i_n
            post = _node_mass_post(density, post_vol, share, k, n)
            node_mass_post[k, n] = post
            node_mass_pre[k, n] = post - node_flux[k, n - 1] + node_flux[k, n]


@njit(cache=True, error_model="numpy", inline="always")
def _sigma_flux(mass_flux_r, share, k, n):
    """G of the two r-faces of cell (k, n) (g) together (`contact.donor_share_fluxes`)."""
    g_lo, g_hi = donor_share_fluxes(mass_flux_r, share, k, n)
    return g_lo + g_hi


@row_kernel
def node_masses_z(mass_flux_z, density, post_vol, share, share_new, node_flux, node_mass_pre,
                  node_mass_post, nr, nz):
    """Dual-face mass fluxes (g) and node masses before and after a z-sweep.

    Each cell's z-share offset goes from σ (`share`) to its target σ* (`share_new`,
    `contact.contact_shares`); the mass that changes node row, Δ(σ m), crosses the cell
    centre's dual face with the rest. `share` is updated to σ*.
    """
    for n in prange(node_flux.shape[0] - 1):
        for i_j in range(nr + 1):
            j = NG + i_j
            flux = 0.25 * (mass_flux_z[n, j - 1] + mass_flux_z[n, j]
                           + mass_flux_z[n + 1, j - 1] + mass_flux_z[n + 1, j])
            flux -= 0.5 * (_offset_change(mass_flux_z, density, post_vol, share, share_new, n,
                                          j - 1)
                           + _offset_change(mass_flux_z, density, post_vol, share, share_new,
                                            n, j))
            node_flux[n, j] = flux
    share[:] = share_new
    for i_n in prange(node_flux.shape[0] - 2):
        n = 1 + i_n
        for i_j in range(nr + 1):
            j = NG + i_j
            post = _node_mass_post(density, post_vol, share, n, j)
            node_mass_post[n, j] = post
            node_mass_pre[n, j] = post - node_flux[n - 1, j] + node_flux[n, j]


@njit(cache=True, error_model="numpy", inline="always")
def _offset_change(mass_flux_z, density, post_vol, share, share_new, k, j):
    """Δ(σ m) (g) of cell (k, j) over a z-sweep: σ* m_post − σ m_pre."""
    if share[k, j] == 0.0 and share_new[k, j] == 0.0:
        return 0.0
    post = density[k, j] * post_vol[k, j]
    pre = post - mass_flux_z[k, j] + mass_flux_z[k + 1, j]
    return share_new[k, j] * post - share[k, j] * pre


@njit(cache=True, error_model="numpy")
def _face_velocity(flux, v_u, v_d, v_w, mass_d, slope):
    # σ ≤ 1 under the CFL condition; a donor node without mass (void) gets the donor value
    sigma = abs(flux) / mass_d if abs(flux) < mass_d else 1.0
    return v_d + 0.5 * slope * (1.0 - sigma) * van_leer(v_d - v_u, v_w - v_d)


@njit(cache=True, error_model="numpy")
def _upwind_velocity(f, v_m1, v_0, v_p1, v_p2, mass_0, mass_p1, slope):
    """Velocity on the dual face between nodes 0 and p1; the sign of `f` picks the donor.

    Both choices are evaluated (fixed offsets vectorise, flow-dependent indices do not).
    """
    pos = _face_velocity(f, v_m1, v_0, v_p1, mass_0, slope)
    neg = _face_velocity(f, v_p2, v_p1, v_0, mass_p1, slope)
    return neg if f < 0.0 else pos


@row_kernel
def advect_velocity_r(vel, node_flux, node_mass_pre, node_mass_post, mom_flux, ke_flux, ke_lost,
                      nr, nz, slope=1.0):
    """One velocity component (cm/s) of the interior and boundary nodes after an r-sweep.

    Adds to `ke_lost` (erg) the kinetic energy of this component that the remap destroys at
    each node: what the node held and received minus what its remapped velocity carries.
    """
    for i_k in prange(nz + 1):
        k = NG + i_k
        for i_n in range(nr + 2):
            n = NG - 1 + i_n
            f = node_flux[k, n]
            v_face = _upwind_velocity(f, vel[k, n - 1], vel[k, n], vel[k, n + 1], vel[k, n + 2],
                                      node_mass_pre[k, n], node_mass_pre[k, n + 1], slope)
            mom_flux[k, n] = f * v_face
            ke_flux[k, n] = 0.5 * mom_flux[k, n] * v_face
        for i_n in range(nr + 1):
            n = NG + i_n
            old = vel[k, n]
            post = node_mass_post[k, n]
            new = (old * node_mass_pre[k, n] + mom_flux[k, n - 1] - mom_flux[k, n]) / post
            # a node left in void (or holding a round-off residue of mass) keeps its velocity
            new = new if post > EMPTIED * abs(node_mass_pre[k, n]) and post > 0.0 else old
            vel[k, n] = new
            ke_lost[k, n] += (0.5 * node_mass_pre[k, n] * old * old + ke_flux[k, n - 1]
                              - ke_flux[k, n] - 0.5 * post * new * new)


@row_kernel
def advect_velocity_z(vel, node_flux, node_mass_pre, node_mass_post, mom_flux, ke_flux, ke_lost,
                      nr, nz, slope=1.0):
    """One velocity component (cm/s) of the nodes after a z-sweep; `ke_lost` as for r."""
    for i_n in prange(nz + 2):
        n = NG - 1 + i_n
        for i_j in range(nr + 1):
            j = NG + i_j
            f = node_flux[n, j]
            v_face = _upwind_velocity(f, vel[n - 1, j], vel[n, j], vel[n + 1, j], vel[n + 2, j],
                                      node_mass_pre[n, j], node_mass_pre[n + 1, j], slope)
            mom_flux[n, j] = f * v_face
            ke_flux[n, j] = 0.5 * mom_flux[n, j] * v_face
    for i_n in prange(nz + 1):
        n = NG + i_n
        for i_j in range(nr + 1):
            j = NG + i_j
            old = vel[n, j]
            post = node_mass_post[n, j]
            new = (old * node_mass_pre[n, j] + mom_flux[n - 1, j] - mom_flux[n, j]) / post
            # a node left in void (or holding a round-off residue of mass) keeps its velocity
            new = new if post > EMPTIED * abs(node_mass_pre[n, j]) and post > 0.0 else old
            vel[n, j] = new
            ke_lost[n, j] += (0.5 * node_mass_pre[n, j] * old * old + ke_flux[n - 1, j]
                              - ke_flux[n, j] - 0.5 * post * new * new)
