"""Remap of the deviatoric stress of every strength material, with its material's mass.

The stress is carried per unit mass of its material, like E_m (`mixed_remap`): through each
face it moves with the material's mass flux (g, from `mixed_remap.material_fluxes_*`) and the
donor cell's value (first-order donor cell; the van Leer slopes of the mass and energy fluxes are
not applied to it), so Σ m_m s_m of every component is conserved by the sweep. The new value
is (m_pre s + in − out)/(m_pre + Δm) with m_pre = f_m ρ_m V_pre from the state before
`mixed_remap.material_update`. A mass-weighted mean of stresses inside the yield surface is
inside it (the surface is convex); the radial return after the update only catches the
round-off of a cell whose material has just emptied.

A material whose mass after the sweep is a round-off residue — below `FRAC_DROP` of the mass
the cell would hold full of it, the residue that `mixed_remap.material_update` merges away —
gets zero stress.
"""

from numba import prange

from hydro.materials.layout import S_RR, S_RZ, S_TT, S_ZZ
from hydro.solver.cell_physics.strength_kernels import N_STRESS, return_factor
from hydro.solver.grid.layout import NG
from hydro.solver.remap.mixed_remap import FRAC_DROP
from hydro.solver.threads import row_kernel


@row_kernel
def _masses(frac, rho, pre_vol, mf, dk, dj, pre, inv, nr, nz):
    """A material's mass before the sweep (g) and 1/(its mass after it): 0 where what is left is
    a residue, at most `FRAC_DROP` of ρ_m V_pre (module doc; ρ_m is the reference density
    where the material is absent)."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            m_pre = frac[k, j] * rho[k, j] * pre_vol[k, j]
            post = m_pre + mf[k, j] - mf[k + dk, j + dj]
            pre[k, j] = m_pre
            floor = FRAC_DROP * rho[k, j] * pre_vol[k, j]
            inv[k, j] = 1.0 / post if post > floor else 0.0


@row_kernel
def _component(vol_flux, mf, s, pre, inv, dk, dj, out, nr, nz):
    """One component: (m_pre s + mass flux × donor s in − out) / m_post (dyne/cm²); both donor
    choices are loaded and the flux sign selects one (branch-free, so the loop vectorises)."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            lo_up, here, hi_up = s[k - dk, j - dj], s[k, j], s[k + dk, j + dj]
            lo = mf[k, j] * (lo_up if vol_flux[k, j] > 0.0 else here)
            hi = mf[k + dk, j + dj] * (here if vol_flux[k + dk, j + dj] > 0.0 else hi_up)
            out[k, j] = (pre[k, j] * here + lo - hi) * inv[k, j]


@row_kernel
def remap_stress(vol_flux, frac, rho, pre_vol, mflux, mat, dk, dj, stress, scratch, yield_strength,
                 nr, nz):
    """Every strength material's deviator after one sweep (interior cells; call before
    `material_update` changes `frac`, `rho`). Face (k, j) is the low face of cell (k, j),
    (k + dk, j + dj) its high face (dj = 1: r-sweep, dk = 1: z-sweep); `scratch`
    (N_STRESS + 2, cells) is scratch space; ghosts of `stress` must be filled."""
    pre, inv = scratch[N_STRESS], scratch[N_STRESS + 1]
    for i in range(mat.shape[0]):
        m = mat[i]
        s = stress[i]
        _masses(frac[m], rho[m], pre_vol, mflux[m], dk, dj, pre, inv, nr, nz)
        for c in range(N_STRESS):
            _component(vol_flux, mflux[m], s[c], pre, inv, dk, dj, scratch[c], nr, nz)
        for i_k in prange(nz):
            k = NG + i_k
            for i_j in range(nr):
                j = NG + i_j
                t_rr, t_zz = scratch[S_RR, k, j], scratch[S_ZZ, k, j]
                t_tt, t_rz = scratch[S_TT, k, j], scratch[S_RZ, k, j]
                scale = return_factor(t_rr, t_zz, t_tt, t_rz, yield_strength[i])
                s[S_RR, k, j], s[S_ZZ, k, j] = scale * t_rr, scale * t_zz
                s[S_TT, k, j], s[S_RZ, k, j] = scale * t_tt, scale * t_rz
