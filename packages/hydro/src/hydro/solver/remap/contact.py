"""Contact-aware node masses: a cell's mass goes to the node row its material touches.

The staggered grid gives each node a quarter of its four cells' mass, and the momentum remap
moves mass between nodes through dual faces at the cell centres, the mean of the cell faces'
fluxes. In a cell that a flyer enters from above across a void gap, that puts half the
flyer's mass (and momentum) on the cell's lower nodes the moment the first steel enters the
cell's top, a whole cell before the steel reaches them: the target below is struck one
cell-crossing time dz / v early, and its elastic precursor leads by ce / v cells
(docs/solver.md "Contact").

Here each cell carries a z-share offset σ (dimensionless): its lower node row holds
(½ + σ) of its mass and its upper row (½ − σ), each split evenly between the row's two
nodes, so node (k, j) gets m/4 + σm/2 from the cells above it and m/4 − σm/2 from those below
(σ = 0: the standard quarter, bit for bit). The momentum remap keeps node masses and dual
fluxes consistent with σ (`momentum.node_masses_*`): a z-sweep moves σ to the cell's target
σ* (`contact_shares`) and the mass that changes node row on the way crosses the cell centre as
a dual flux carrying the donor node's velocity — which is how the steel's momentum reaches
the target's top nodes when it arrives; an r-sweep carries σ with the mass flux from its donor.

σ* ≠ 0 only where a void gap closes between the cell's material and one of its node rows: a
mixed cell holding void. The material's presence in the bottom and top bands of the cell
(`CONTACT_BAND` of its height, from the materials' PLIC lines), c_lo and c_hi relative to the
cell's non-void fraction, give the lower row the share s = (c_lo + η) / (c_lo + c_hi + 2η)
(η = `SHARE_EPS`); σ* = (s − ½) w_gap w_close. w_gap = min((1 − f_void) / `GAP_SOLID`, 1) of
the z-neighbour on the detached side keeps free surfaces (void beyond) standard, so no node
loses the mass of a cell whose other side is empty; w_close ramps from 0 to 1 as the cell's
z-jump of node velocity goes from 0 to −`U_CLOSE`, so a gap that opens (spall, a free surface
pulling away) and the diffuse void of a spall zone re-closing slowly keep the quarters. The
first and last rows keep σ = 0 (their mirror ghosts then need no sign flip). Every factor is
continuous in the fractions, lines and velocities, so σ* is too.
"""

from numba import njit, prange

from hydro.solver.grid.layout import NG
from hydro.solver.remap.interface import FRAC_EPS, GRAD_FULL, phase_line, slab_fraction
from hydro.solver.threads import row_kernel

#: Height (fraction of the cell) of the bottom and top bands whose material content decides
#: whether the cell's material touches its lower and upper nodes: contact then starts at most
#: this fraction of a cell-crossing time early.
CONTACT_BAND = 0.1
#: Floor of each band's content in the lower-row share: a cell with no material in either band
#: (a sliver between two gaps) splits evenly, and a fully separated row keeps η / (c + 2η).
SHARE_EPS = 1.0e-4
#: Closing speed (cm/s) of a cell's z-faces from which its gap counts fully. The flyer's gap
#: closes at its speed (5e4-5e5 cm/s; a two-cell gap's cells each see about half); the void of a
#: spall zone re-closes at ~3e3 cm/s, where a full share made the response to a parameter's last
#: bits grow ~10x faster (32 x 244, high speed, 12 µs), and an opening gap keeps the quarters.
U_CLOSE = 2.0e4
#: Material fraction of the z-neighbour on a detached side below which the detachment fades
#: (linearly to none for a neighbour of void only): the node row there keeps mass to move.
GAP_SOLID = 0.5


@njit(cache=True, error_model="numpy", inline="always")
def _band_contents(frac, n, k, j):
    """Shares (≤ 1 each) of the bottom and top bands of cell (k, j), `CONTACT_BAND` high, that
    its materials fill, from their PLIC lines in the current fractions (one line each)."""
    low, high = 0.0, 0.0
    for m in range(n):
        a, b, d = phase_line(frac[m], k, j, GRAD_FULL)
        f = frac[m, k, j]
        low += slab_fraction(f, a, b, d, 0.0, 1.0, 0.0, CONTACT_BAND)
        high += slab_fraction(f, a, b, d, 0.0, 1.0, 1.0 - CONTACT_BAND, 1.0)
    return min(low, 1.0), min(high, 1.0)


@njit(cache=True, error_model="numpy", inline="always")
def donor_share_fluxes(mass_flux_r, share, k, j):
    """(G_low, G_high) (g) of cell (k, j)'s two r-faces: each face's mass flux times its donor
    cell's σ, the σ m an r-sweep carries across it."""
    f_lo, f_hi = mass_flux_r[k, j], mass_flux_r[k, j + 1]
    g_lo = f_lo * (share[k, j - 1] if f_lo > 0.0 else share[k, j])
    g_hi = f_hi * (share[k, j] if f_hi > 0.0 else share[k, j + 1])
    return g_lo, g_hi


@njit(cache=True, error_model="numpy", inline="always")
def _gap_weight(f_void):
    return min((1.0 - f_void) / GAP_SOLID, 1.0)


@njit(cache=True, error_model="numpy", inline="always")
def _closing_weight(vel_z, k, j):
    """0…1 as the cell's z-jump of velocity goes from 0 to −`U_CLOSE` (cm/s): a gap closes."""
    jump = 0.5 * ((vel_z[k + 1, j] + vel_z[k + 1, j + 1]) - (vel_z[k, j] + vel_z[k, j + 1]))
    return min(max(-jump / U_CLOSE, 0.0), 1.0)


@row_kernel
def contact_shares(frac, vel_z, n, target, nr, nz):
    """target[k, j] = σ* (module doc) of every interior cell but the first and last rows from
    the volume fractions `frac` (n materials and the void) at the end of a z-sweep and the
    node velocities `vel_z` (cm/s); 0 where no gap closes."""
    target[:] = 0.0
    for i_k in prange(1, nz - 1):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            f_void = frac[n, k, j]
            if f_void <= FRAC_EPS or f_void >= 1.0 - FRAC_EPS:
                continue
            solid = 1.0 - f_void
            low, high = _band_contents(frac, n, k, j)
            c_lo, c_hi = low / solid, high / solid
            offset = (c_lo + SHARE_EPS) / (c_lo + c_hi + 2.0 * SHARE_EPS) - 0.5
            below, above = _gap_weight(frac[n, k - 1, j]), _gap_weight(frac[n, k + 1, j])
            target[k, j] = offset * (below if offset < 0.0 else above) \
                * _closing_weight(vel_z, k, j)


@row_kernel
def carry_shares_r(mass_flux_r, density, post_vol, share, share_new, nr, nz):
    """share_new = σ of every interior cell after an r-sweep: σ m carried with the mass,
    (σ m_pre + G_low − G_high) / m_post with G = σ_donor F through each r-face (g); 0 in
    cells left empty."""
    share_new[:] = 0.0
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            g_lo, g_hi = donor_share_fluxes(mass_flux_r, share, k, j)
            post = density[k, j] * post_vol[k, j]
            pre = post - mass_flux_r[k, j] + mass_flux_r[k, j + 1]
            if post > 0.0 and (share[k, j] != 0.0 or g_lo != 0.0 or g_hi != 0.0):
                share_new[k, j] = (share[k, j] * pre + g_lo - g_hi) / post


@row_kernel
def detach_z(share, pressure, visc_r, visc_z_raw, visc, visc_z, nr, nz):
    """The z-stress of every interior cell as its detached node row sees it (dyne/cm²).

    A cell whose material touches only one node row (σ = ∓½) cannot push the other: its
    z-faces move, for the pressure and the viscosity, as the row it touches, i.e. with the
    attachment a = 1 − 2|σ| times the cell's z-jump. The viscosity of that jump is a² q_z
    (its quadratic part exactly; a gap closing at the flyer's speed has q_z ≈ 2ρv², so even
    a = 1e-4 must not leave a q_z), and the work P ΔV_z + q_z ΔV_z and the z-forces (their
    transpose) carry one more a. Written into the uniaxial q_z that the Lagrangian kernels
    add to P on z-faces, q_z' = a³ q_z − (1 − a) P, so that P + q_z' = a (P + a² q_z), while
    the r-faces keep P; q = q_r + a² q_z for the time step. σ = 0 leaves q_z as it is."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            detached = 2.0 * abs(share[k, j])
            if detached > 0.0:
                attached = 1.0 - detached
                q_z = attached * attached * visc_z_raw[k, j]
                visc_z[k, j] = attached * q_z - detached * pressure[k, j]
                visc[k, j] = visc_r[k, j] + q_z
            else:
                visc_z[k, j] = visc_z_raw[k, j]


@row_kernel
def scale_attached(a, share, nr, nz):
    """a[c, k, j] *= 1 − 2|σ| in every interior cell with σ ≠ 0: the strength's strain rates
    and cell deviator, so the stress neither grows from a gap's closing nor pushes the node row
    its material does not touch (the transpose pair of `detach_z`'s z-stress)."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            if share[k, j] != 0.0:
                attached = 1.0 - 2.0 * abs(share[k, j])
                for c in range(a.shape[0]):
                    a[c, k, j] *= attached
