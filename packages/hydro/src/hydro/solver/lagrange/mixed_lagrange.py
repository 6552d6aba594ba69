"""Lagrangian step of mixed cells: the volume change shared among the materials and the void.

The cell's volume change ΔV (from the node velocities, exactly as in
`lagrange_directional.pdv_directional`) is split:

1. **void first**: in compression the void closes before any material is squeezed
   (ΔV_void = max(ΔV, −V_void)); in expansion the void grows with its share f_void ΔV, the
   materials with the rest, so a material next to void expands with its cell (a free surface);
2. **materials by compressibility, relaxing toward one pressure**: with w_m = V_m/(ρ_m c_m²)
   (V_m = f_m V) and P* = Σ w_m P_m / Σ w_m,

       ΔV_m = w_m ΔV_mat / Σ w  +  θ w_m (P_m − P*),

   the first term changes every material's pressure by the same amount (an equilibrium stays
   one to first order), the second closes the pressure differences that are there (θ = 1: in
   one step, to first order, but no material's volume moves by more than `RELAX_STRAIN` of
   itself per call). ρc² is floored at `K_REL_FLOOR` of the cell's stiffest material (a
   material in deep tension can have c = 0), and the softest material takes what the others
   leave of ΔV_mat, so the changes sum to ΔV_mat to round-off. This is the pressure-relaxation
   family of Tipton (LLNL 1989) and Miller & Puckett (J. Comput. Phys. 128, 134 (1996)),
   reviewed by Shashkov, Kamm et al. ("A comparative study of various pressure relaxation
   closure models for one-dimensional two-material Lagrangian hydrodynamics", Int. J. Numer.
   Meth. Fluids 65, 1311 (2011));
   the relaxation time is the time step;
3. **energy per material by its own pdV**: m_m ΔE_m = −P_m ΔV_m + (f_m/Σf) R, where R is what
   makes the cell's total exact: the nodes did the work P ΔV + W_q with the cell pressure
   P = Σ f_m P_m and the uniaxial viscous stresses of `lagrange_directional` (W_q = q_r ΔV_r'
   + q_z ΔV_z), so R = −P ΔV − W_q + Σ P_m ΔV_m: the viscous heat, shared by volume, plus —
   zero in a cell of one material, with or without expanding void — the heat of the
   irreversible relaxation and of closing void at the cell's pressure. Total energy is then
   conserved by the Lagrangian step as in the single-material scheme.

Void carries no mass, pressure or energy. Absent materials keep their reference density and
zero energy, so their EoS evaluations stay finite.
"""

import numpy as np
from numba import njit, prange

from hydro.solver.grid.layout import NG, TINY
from hydro.solver.remap.interface import ALL_VOID
from hydro.solver.threads import row_kernel

#: Largest relative volume change of one material that the relaxation term may cause per call.
RELAX_STRAIN = 0.1
#: Bulk modulus floor (dyne/cm²) for a cell whose materials all have c = 0.
K_FLOOR = 1.0
#: A material's modulus in the weights is at least this fraction of the cell's stiffest.
K_REL_FLOOR = 1.0e-3


@njit(cache=True, error_model="numpy", inline="always")
def _void_change(change, f_void, v0):
    if change < 0.0:
        return max(change, -f_void * v0)
    return f_void * change


@njit(cache=True, error_model="numpy", inline="always")
def _modulus_floor(frac0, rho0, mat_c, n, k, j):
    """Smallest bulk modulus ρc² (dyne/cm²) a material of cell (k, j) is given: `K_REL_FLOOR`
    of the stiffest one's (and at least `K_FLOOR`), so a material with c = 0 (deep tension)
    takes most of the volume change without making the weights differ by more than 1/K_REL_FLOOR
    (which would drown the relaxation in round-off)."""
    stiffest = 0.0
    for m in range(n):
        if frac0[m, k, j] > 0.0:
            stiffest = max(stiffest, rho0[m, k, j] * mat_c[m, k, j] ** 2)
    return max(K_REL_FLOOR * stiffest, K_FLOOR)


@njit(cache=True, error_model="numpy", inline="always")
def _weight(frac0, rho0, mat_c, m, k, j, v0, floor):
    """w_m = V_m / (ρ_m c_m²) (cm³ per dyne/cm²)."""
    return frac0[m, k, j] * v0 / max(rho0[m, k, j] * mat_c[m, k, j] ** 2, floor)


@njit(cache=True, error_model="numpy", inline="always")
def _volume_changes(frac0, rho0, mat_p, mat_c, n, k, j, v0, dv_mat, dv):
    """ΔV_m of every material of mixed cell (k, j) into `dv`; returns Σ f_m (0: all void).

    The softest material (largest w) takes dv_mat minus the others' changes, so Σ ΔV_m =
    dv_mat to round-off of its own volume."""
    floor = _modulus_floor(frac0, rho0, mat_c, n, k, j)
    wsum, wp, fmat, soft, wsoft = 0.0, 0.0, 0.0, -1, -1.0
    for m in range(n):
        dv[m] = 0.0
        if frac0[m, k, j] > 0.0:
            w = _weight(frac0, rho0, mat_c, m, k, j, v0, floor)
            wsum += w
            wp += w * mat_p[m, k, j]
            fmat += frac0[m, k, j]
            if w > wsoft:
                soft, wsoft = m, w
    if fmat <= 0.0:
        return 0.0
    pstar = wp / wsum
    scale = 1.0
    for m in range(n):
        f = frac0[m, k, j]
        if f > 0.0:
            relax = abs(_weight(frac0, rho0, mat_c, m, k, j, v0, floor) * (mat_p[m, k, j] - pstar))
            if relax * scale > RELAX_STRAIN * f * v0:
                scale = RELAX_STRAIN * f * v0 / relax
    others = 0.0
    for m in range(n):
        if frac0[m, k, j] > 0.0 and m != soft:
            w = _weight(frac0, rho0, mat_c, m, k, j, v0, floor)
            dv[m] = w * dv_mat / wsum + scale * w * (mat_p[m, k, j] - pstar)
            others += dv[m]
    dv[soft] = dv_mat - others
    return fmat


@njit(cache=True, error_model="numpy", inline="always")
def _r_face_velocity(vel_r_a, vel_r_b, sigma, k, j):
    """ū (cm/s) of the r-face at node column j of cell row k as the cell's material sees it: the
    mean of its two nodes, each weighted by its row's share of the cell's mass, ½ + σ below and
    ½ − σ above (`remap.contact`; the transpose of `lagrange_directional.node_forces`'
    r-weights). σ = 0: the plain mean, bit for bit."""
    if sigma == 0.0:
        return 0.25 * (vel_r_a[k, j] + vel_r_a[k + 1, j] + vel_r_b[k, j] + vel_r_b[k + 1, j])
    return 0.5 * ((0.5 + sigma) * (vel_r_a[k, j] + vel_r_b[k, j])
                  + (0.5 - sigma) * (vel_r_a[k + 1, j] + vel_r_b[k + 1, j]))


@row_kernel
def _changes(vel_r_a, vel_z_a, vel_r_b, vel_z_b, dt_frac, volume, area_r, area_z, dr, share,
             change, work_change, strain_r, strain_z, nr, nz):
    """Volume change ΔV (cm³) of every interior cell, as the remap's face fluxes sweep it (the
    faces' plain mean velocities, as `lagrange_directional.pdv_directional`), and what the
    pressure and q_r work on: ΔV_w and the r-strain Δt A_c (ū_right − ū_left) without the hoop
    part (A_c = V/Δr), with the r-faces moving as the node rows the cell's material touches
    (`_r_face_velocity`, z-share offsets `share`), the transpose of the node forces, so that
    total energy is conserved; ΔV_w = ΔV where σ = 0. The z-faces' change is the same in both."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            sigma = share[k, j]
            u_left = _r_face_velocity(vel_r_a, vel_r_b, sigma, k, j)
            u_right = _r_face_velocity(vel_r_a, vel_r_b, sigma, k, j + 1)
            bottom = area_z[k, j] * 0.25 * (vel_z_a[k, j] + vel_z_a[k, j + 1]
                                            + vel_z_b[k, j] + vel_z_b[k, j + 1])
            top = area_z[k + 1, j] * 0.25 * (vel_z_a[k + 1, j] + vel_z_a[k + 1, j + 1]
                                             + vel_z_b[k + 1, j] + vel_z_b[k + 1, j + 1])
            dz_change = dt_frac * (top - bottom)
            work_change[k, j] = dt_frac * (area_r[k, j + 1] * u_right - area_r[k, j] * u_left) \
                + dz_change
            strain_r[k, j] = dt_frac * volume[k, j] / dr * (u_right - u_left)
            strain_z[k, j] = dz_change
            if sigma == 0.0:
                change[k, j] = work_change[k, j]
            else:
                u_left = _r_face_velocity(vel_r_a, vel_r_b, 0.0, k, j)
                u_right = _r_face_velocity(vel_r_a, vel_r_b, 0.0, k, j + 1)
                change[k, j] = dt_frac * (area_r[k, j + 1] * u_right
                                          - area_r[k, j] * u_left) + dz_change


@row_kernel
def _pure_pass(m, f0, r0, e0, p, visc_r, visc_z, volume, change, work_change, strain_r, strain_z,
               owner, ref, f1, r1, e1, nr, nz):
    """Material m in the cells one material fills: the filler takes the whole ΔV (as
    `lagrange_directional.pdv_directional`), traces of others keep their volume; mixed cells
    are left alone."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            own = owner[k, j]
            if own < 0:
                continue
            v0, ch = volume[k, j], change[k, j]
            f = f0[k, j]
            vm = f * v0
            if own == m:
                mass = r0[k, j] * vm
                f1[k, j] = (vm + ch) / (v0 + ch)
                r1[k, j] = mass / (vm + ch)
                work = p[k, j] * work_change[k, j] + visc_r[k, j] * strain_r[k, j] \
                    + visc_z[k, j] * strain_z[k, j]
                e1[k, j] = e0[k, j] - work / mass
            elif f > 0.0:
                f1[k, j] = vm / (v0 + ch)
                r1[k, j] = r0[k, j]
                e1[k, j] = e0[k, j]
            else:
                f1[k, j] = 0.0
                r1[k, j] = ref
                e1[k, j] = 0.0


@njit(cache=True, error_model="numpy", inline="always")
def _mixed_cell(frac0, rho0, ener0, mat_p, mat_c, pressure, visc_work, v0, change,
                ref_density, frac1, rho1, ener1, n, k, j, dv):
    """The closure of the module doc in one mixed (or all-void) cell; `visc_work` (erg) is
    q_r ΔV_r' + q_z ΔV_z, `dv` (n) scratch space."""
    v_lag = v0 + change
    f_void = frac0[n, k, j]
    dv_void = _void_change(change, f_void, v0)
    frac1[n, k, j] = (f_void * v0 + dv_void) / v_lag
    fmat = _volume_changes(frac0, rho0, mat_p, mat_c, n, k, j, v0, change - dv_void, dv)
    resid = -pressure * change - visc_work
    for m in range(n):
        resid += mat_p[m, k, j] * dv[m]  # dv = 0 for absent materials
    for m in range(n):
        f = frac0[m, k, j]
        if f > 0.0:
            vm = f * v0
            mass = rho0[m, k, j] * vm
            frac1[m, k, j] = (vm + dv[m]) / v_lag
            rho1[m, k, j] = mass / (vm + dv[m])
            ener1[m, k, j] = ener0[m, k, j] + (-mat_p[m, k, j] * dv[m] + (f / fmat) * resid) / mass
        else:
            frac1[m, k, j] = 0.0
            rho1[m, k, j] = ref_density[m]
            ener1[m, k, j] = 0.0


@njit(cache=True, error_model="numpy", inline="always")
def _empty_cell(frac0, frac1, rho1, ener1, ref_density, n, k, j, v0, change):
    """A cell of void only (no material trace): what `_mixed_cell` does there, without the
    closure — the void takes the whole change, absent materials keep their reference state.
    Returns False (and does nothing) if a material is present."""
    for m in range(n):
        if frac0[m, k, j] > 0.0:
            return False
    frac1[n, k, j] = (frac0[n, k, j] * v0 + _void_change(change, frac0[n, k, j], v0)) \
        / (v0 + change)
    for m in range(n):
        frac1[m, k, j] = 0.0
        rho1[m, k, j] = ref_density[m]
        ener1[m, k, j] = 0.0
    return True


@row_kernel
def pdv_mixed(vel_r_a, vel_z_a, vel_r_b, vel_z_b, dt_frac, frac0, rho0, ener0, mat_p, mat_c,
              pressure, visc_r, visc_z, volume, area_r, area_z, dr, share, ref_density, owner,
              change, work_change, strain_r, strain_z, frac1, rho1, ener1, n, nr, nz):
    """Per-material f, ρ_m (g/cm³), E_m (erg/g) after the cell volume change (module doc).

    Velocities and `dt_frac` as in `lagrange_directional.pdv_directional` (predictor: u^n twice,
    dt/2, pressures at t^n; corrector: u^n and u^{n+1}, dt, pressures at t^{n+½}); `pressure` is
    the cell pressure the nodes were pushed with, `mat_p`, `mat_c` the materials' P and c. A
    cell that one material fills (`owner`, `interface.classify`) takes the single-material
    update, in per-material passes. The artificial viscosity is the uniaxial q_r, q_z of
    `lagrange_directional` (its work q_r ΔV_r' + q_z ΔV_z heats the materials of a mixed cell by
    volume share); `change`, `work_change`, `strain_r`, `strain_z` (cells) are scratch arrays
    (`_changes`: the pressure works on `work_change`, the volumes follow `change`).
    """
    _changes(vel_r_a, vel_z_a, vel_r_b, vel_z_b, dt_frac, volume, area_r, area_z, dr, share,
             change, work_change, strain_r, strain_z, nr, nz)
    for m in range(n):
        _pure_pass(m, frac0[m], rho0[m], ener0[m], mat_p[m], visc_r, visc_z, volume, change,
                   work_change, strain_r, strain_z, owner, ref_density[m], frac1[m], rho1[m],
                   ener1[m], nr, nz)
    for i_k in prange(nz):
        k = NG + i_k
        dv = np.empty(n)  # scratch of this row's thread
        for i_j in range(nr):
            j = NG + i_j
            v0 = volume[k, j]
            if owner[k, j] >= 0:
                frac1[n, k, j] = frac0[n, k, j] * v0 / (v0 + change[k, j])
            elif owner[k, j] == ALL_VOID and _empty_cell(frac0, frac1, rho1, ener1, ref_density,
                                                         n, k, j, v0, change[k, j]):
                continue
            else:
                # the closure's residual then holds −P ΔV_w − q work (`_changes`)
                visc_work = visc_r[k, j] * strain_r[k, j] + visc_z[k, j] * strain_z[k, j] \
                    + pressure[k, j] * (work_change[k, j] - change[k, j])
                _mixed_cell(frac0, rho0, ener0, mat_p, mat_c, pressure[k, j], visc_work, v0,
                            change[k, j], ref_density, frac1, rho1, ener1, n, k, j, dv)


@row_kernel
def _add_material(f, r, e, p, c, density, internal, pressure, soundspeed, nr, nz):
    """Add one material's share to the cell sums (branch-free: absent cells add zero)."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            x = f[k, j]
            present = x > 0.0
            m = x * r[k, j]
            density[k, j] += m
            internal[k, j] += m * e[k, j]
            pressure[k, j] += x * p[k, j] if present else 0.0
            soundspeed[k, j] = max(soundspeed[k, j], c[k, j] if present else 0.0)


@row_kernel
def mix_cells(frac, rho, ener, mat_p, mat_c, n, density, energy, pressure, soundspeed, nr, nz):
    """Cell ρ = Σ f ρ_m, E = Σ f ρ_m E_m / ρ, P = Σ f P_m, c = max c_m over present materials.

    A cell that is all void has ρ = E = P = c = 0. (Absent materials hold finite reference
    values, so their zero-weighted terms vanish.)
    """
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            density[k, j] = 0.0
            energy[k, j] = 0.0
            pressure[k, j] = 0.0
            soundspeed[k, j] = 0.0
    for m in range(n):
        _add_material(frac[m], rho[m], ener[m], mat_p[m], mat_c[m], density, energy, pressure,
                      soundspeed, nr, nz)
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            energy[k, j] = energy[k, j] / max(density[k, j], TINY)
