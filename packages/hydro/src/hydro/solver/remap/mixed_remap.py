"""Remap of the per-material state: PLIC face fluxes per material, cell update, DeBar heat.

A sweep across faces of volume flux F (cm³, as in `remap`): the donor cell's swept slab is the
strip of width σ = |F|/V_pre at the face, in the cell's unit square. Each phase p (materials
and void) gets the share φ_p of the slab its PLIC half-plane covers (`interface`). The shares
are then made consistent: if Σφ > 1 they are scaled down; if Σφ < 1 the deficit is given to
the phases in proportion to what they still have in the donor beyond the slab (f_p/σ − φ_p),
so that Σφ = 1 and no phase leaves more than it has (0 ≤ σ φ_p ≤ f_p). A pure donor
(`interface.classify`) skips all that and sends only its material. Material m then moves
the volume F φ_m, the mass F φ_m ρ_m and the energy (mass) E_m of the donor. Where the donor
and its two neighbours along the sweep are all (nearly) of material m, the single-material
van Leer face values are used (`remap._face_fluxes`), so pure regions keep second order; in
mixed cells the donor values keep each material's density and energy bounded. Between the
two the slope is weighted by `purity_weight` (1 where the stencil's least fraction of m is
≥ 1 − `PURE_BLEND`, 0 below 1 − 2 `PURE_BLEND`), the same in the pure pass and the PLIC
path (docs/solver.md "Continuity"). `slope` (0 for
`[solver] remap_order = 1`, `remap` module doc) turns the pure-run slopes off too.

Mass and energy fluxes are face-based, so each material's mass is conserved to round-off.
A material whose volume in a cell falls below `FRAC_DROP` (1e-12) of the cell — the round-off
residue of emptying it, or a trace that a cell counted as pure (`interface.classify`) would
never send on — is merged into the cell's largest material (mass, volume and energy move; the
identity error is that trace); where there is no other material (it emptied into void) the
residue is dropped: at most 1e-12 of that cell's mass, in practice ~1e-17.
"""

import numpy as np
from numba import njit, prange

from hydro.solver.grid.layout import NG, TINY
from hydro.solver.remap.interface import MIXED, slab_fraction
from hydro.solver.remap.remap import _face_fluxes
from hydro.solver.threads import row_kernel

#: A material volume below this fraction of its cell is a residue (of emptying it, or a trace a
#: pure neighbour's flux cannot carry away): it is merged into the cell's largest material.
FRAC_DROP = 1.0e-12
#: Width of the blend of the van Leer slope into the face values of a nearly pure stencil: the
#: slope's weight rises from 0 where the least of the stencil's three fractions of the material
#: is 1 − 2 `PURE_BLEND` to 1 at 1 − `PURE_BLEND` (module doc). Wide against round-off of the
#: fractions (1e-16 moves the weight by 1e-10), narrow against any real mixed cell.
PURE_BLEND = 1.0e-6
#: Thinnest slab (fraction of the cell) used for the PLIC shares; thinner fluxes (round-off
#: velocities) take the shares of this slab, so the slab area never divides zero by zero.
SIGMA_MIN = 1.0e-10


@njit(cache=True, error_model="numpy", inline="always")
def purity_weight(f_u, f_d, f_w):
    """Weight (0…1) of the van Leer slope in the face value of a material whose fractions in
    the upwind, donor and downwind cells are `f_u`, `f_d`, `f_w` (`PURE_BLEND`): 1 for a
    run of cells the material fills, 0 where any of them is genuinely mixed, linear between."""
    lowest = min(f_u, f_d, f_w)
    return min(max((lowest - (1.0 - 2.0 * PURE_BLEND)) / PURE_BLEND, 0.0), 1.0)


@njit(cache=True, error_model="numpy", inline="always")
def _shares(frac, la, lb, ld, nphase, k, j, x0, x1, y0, y1, sigma, phi):
    """φ_p of every phase for the donor (k, j) and slab [x0, x1] × [y0, y1] (module doc)."""
    total = 0.0
    for p in range(nphase):
        # at most what the donor holds: the PLIC line constant is solved to a tolerance, so a
        # phase lying wholly inside the slab can come out up to ~1e-9 above f_p/σ
        phi[p] = min(slab_fraction(frac[p, k, j], la[p, k, j], lb[p, k, j], ld[p, k, j],
                                   x0, x1, y0, y1), frac[p, k, j] / sigma)
        total += phi[p]
    if total > 1.0:
        for p in range(nphase):
            phi[p] /= total
    elif total < 1.0:
        room = 0.0
        for p in range(nphase):
            room += max(frac[p, k, j] / sigma - phi[p], 0.0)
        if room > 0.0:
            deficit = (1.0 - total) / room
            for p in range(nphase):
                phi[p] += deficit * max(frac[p, k, j] / sigma - phi[p], 0.0)


@njit(cache=True, error_model="numpy", inline="always")
def _face(flux, frac, rho, ener, pre_vol, la, lb, ld, owner, n, ku, ju, kd, jd, kw, jw, x0,
          x1, y0, y1, sigma, phi, vflux, mflux, eflux, kf, jf, slope):
    """Per-material volume, mass and energy through face (kf, jf) from the mixed donor
    (kd, jd): PLIC shares; donor-cell density and energy, with the van Leer slope blended in
    for a material that nearly fills upwind (ku, ju), donor and downwind (kw, jw) cells
    (`purity_weight`), as a pure donor of it would have (`_pure_flux`)."""
    _shares(frac, la, lb, ld, n + 1, kd, jd, x0, x1, y0, y1, sigma, phi)
    for m in range(n):
        vol = flux * phi[m]
        w = purity_weight(frac[m, ku, ju], frac[m, kd, jd], frac[m, kw, jw])
        if w > 0.0:
            mass, energy = _face_fluxes(vol, rho[m, ku, ju], rho[m, kd, jd], rho[m, kw, jw],
                                        ener[m, ku, ju], ener[m, kd, jd], ener[m, kw, jw],
                                        pre_vol[kd, jd], slope * w)
        else:
            mass = vol * rho[m, kd, jd]
            energy = mass * ener[m, kd, jd]
        vflux[m, kf, jf] = vol
        mflux[m, kf, jf] = mass
        eflux[m, kf, jf] = energy


@njit(cache=True, error_model="numpy", inline="always")
def _pure_flux(f, m, o_d, f_u, f_d, f_w, r_u, r_d, r_w, e_u, e_d, e_w, vol_d, slope):
    """(volume, mass, energy) of material m through a face whose donor (owner o_d) it fills;
    zeros if it does not. Van Leer face values weighted by how nearly the material fills the
    upwind, donor and downwind cells (`purity_weight`: 1 when all three are pure, so a pure
    run keeps second order; donor cell next to a genuinely mixed cell)."""
    if o_d != m:
        return 0.0, 0.0, 0.0
    mass, energy = _face_fluxes(f, r_u, r_d, r_w, e_u, e_d, e_w, vol_d,
                                slope * purity_weight(f_u, f_d, f_w))
    return f, mass, energy


@row_kernel
def _pure_pass_r(vol_flux_r, fm, r, e, pre_vol, owner, m, vf, mf, ef, nr, slope):
    """Material m's fluxes through every r-face from pure donors (both donor choices are
    evaluated with fixed offsets and the flux sign picks one)."""
    for k in prange(1, owner.shape[0] - 1):
        for i_j in range(nr + 1):
            j = NG + i_j
            f = vol_flux_r[k, j]
            vp, mp, ep = _pure_flux(f, m, owner[k, j - 1], fm[k, j - 2], fm[k, j - 1], fm[k, j],
                                    r[k, j - 2], r[k, j - 1], r[k, j], e[k, j - 2],
                                    e[k, j - 1], e[k, j], pre_vol[k, j - 1], slope)
            vn, mn, en = _pure_flux(f, m, owner[k, j], fm[k, j + 1], fm[k, j], fm[k, j - 1],
                                    r[k, j + 1], r[k, j], r[k, j - 1], e[k, j + 1], e[k, j],
                                    e[k, j - 1], pre_vol[k, j], slope)
            pos = f > 0.0
            vf[k, j] = vp if pos else vn
            mf[k, j] = mp if pos else mn
            ef[k, j] = ep if pos else en


@row_kernel
def _pure_pass_z(vol_flux_z, fm, r, e, pre_vol, owner, m, vf, mf, ef, nz, slope):
    """As `_pure_pass_r` for the z-faces."""
    for i_k in prange(nz + 1):
        k = NG + i_k
        for j in range(1, owner.shape[1] - 1):
            f = vol_flux_z[k, j]
            vp, mp, ep = _pure_flux(f, m, owner[k - 1, j], fm[k - 2, j], fm[k - 1, j], fm[k, j],
                                    r[k - 2, j], r[k - 1, j], r[k, j], e[k - 2, j],
                                    e[k - 1, j], e[k, j], pre_vol[k - 1, j], slope)
            vn, mn, en = _pure_flux(f, m, owner[k, j], fm[k + 1, j], fm[k, j], fm[k - 1, j],
                                    r[k + 1, j], r[k, j], r[k - 1, j], e[k + 1, j], e[k, j],
                                    e[k - 1, j], pre_vol[k, j], slope)
            pos = f > 0.0
            vf[k, j] = vp if pos else vn
            mf[k, j] = mp if pos else mn
            ef[k, j] = ep if pos else en


@njit(cache=True, error_model="numpy", inline="always")
def _sum_materials(mflux, eflux, n, k, j):
    mass, energy = 0.0, 0.0
    for m in range(n):
        mass += mflux[m, k, j]
        energy += eflux[m, k, j]
    return mass, energy


@row_kernel
def material_fluxes_r(vol_flux_r, frac, rho, ener, pre_vol, la, lb, ld, owner, n, vflux,
                      mflux, eflux, mass_flux_r, energy_flux_r, nr, slope=1.0):
    """Material fluxes through the interior and boundary r-faces of every row but the outermost
    ghost rows; their sums into `mass_flux_r`, `energy_flux_r` (g, erg). Pure donors first,
    material by material; then the faces whose donor is mixed, with the PLIC shares."""
    for m in range(n):
        _pure_pass_r(vol_flux_r, frac[m], rho[m], ener[m], pre_vol, owner, m, vflux[m],
                     mflux[m], eflux[m], nr, slope)
    for k in prange(1, frac.shape[1] - 1):
        phi = np.empty(n + 1)  # scratch of this row's thread
        for i_j in range(nr + 1):
            j = NG + i_j
            f = vol_flux_r[k, j]
            if f > 0.0 and owner[k, j - 1] == MIXED:
                sigma = min(max(f / pre_vol[k, j - 1], SIGMA_MIN), 1.0)
                _face(f, frac, rho, ener, pre_vol, la, lb, ld, owner, n, k, j - 2, k, j - 1,
                      k, j, 1.0 - sigma, 1.0, 0.0, 1.0, sigma, phi, vflux, mflux, eflux, k, j,
                      slope)
            elif f < 0.0 and owner[k, j] == MIXED:
                sigma = min(max(-f / pre_vol[k, j], SIGMA_MIN), 1.0)
                _face(f, frac, rho, ener, pre_vol, la, lb, ld, owner, n, k, j + 1, k, j,
                      k, j - 1, 0.0, sigma, 0.0, 1.0, sigma, phi, vflux, mflux, eflux, k, j,
                      slope)
            mass_flux_r[k, j], energy_flux_r[k, j] = _sum_materials(mflux, eflux, n, k, j)


@row_kernel
def material_fluxes_z(vol_flux_z, frac, rho, ener, pre_vol, la, lb, ld, owner, n, vflux,
                      mflux, eflux, mass_flux_z, energy_flux_z, nz, slope=1.0):
    """Material fluxes through the interior and boundary z-faces of every column but the
    outermost ghost columns; their sums into `mass_flux_z`, `energy_flux_z` (g, erg)."""
    for m in range(n):
        _pure_pass_z(vol_flux_z, frac[m], rho[m], ener[m], pre_vol, owner, m, vflux[m],
                     mflux[m], eflux[m], nz, slope)
    for i_k in prange(nz + 1):
        k = NG + i_k
        phi = np.empty(n + 1)  # scratch of this row's thread
        for j in range(1, frac.shape[2] - 1):
            f = vol_flux_z[k, j]
            if f > 0.0 and owner[k - 1, j] == MIXED:
                sigma = min(max(f / pre_vol[k - 1, j], SIGMA_MIN), 1.0)
                _face(f, frac, rho, ener, pre_vol, la, lb, ld, owner, n, k - 2, j, k - 1, j,
                      k, j, 0.0, 1.0, 1.0 - sigma, 1.0, sigma, phi, vflux, mflux, eflux, k, j,
                      slope)
            elif f < 0.0 and owner[k, j] == MIXED:
                sigma = min(max(-f / pre_vol[k, j], SIGMA_MIN), 1.0)
                _face(f, frac, rho, ener, pre_vol, la, lb, ld, owner, n, k + 1, j, k, j,
                      k - 1, j, 0.0, 1.0, 0.0, sigma, sigma, phi, vflux, mflux, eflux, k, j,
                      slope)
            mass_flux_z[k, j], energy_flux_z[k, j] = _sum_materials(mflux, eflux, n, k, j)


@njit(cache=True, error_model="numpy", inline="always")
def _merge_residues(vol, mass, emass, post, n):
    """Merge emptied-material residues into the cell's largest material, or drop them where
    there is none (module doc)."""
    big = 0
    for m in range(1, n):
        if vol[m] > vol[big]:
            big = m
    floor = FRAC_DROP * post
    has_big = vol[big] > floor
    for m in range(n):
        # a material with real volume stays as it is, even with a bad mass (the check sees it)
        if vol[m] > floor:
            continue
        if has_big:
            vol[big] += vol[m]
            mass[big] += mass[m]
            emass[big] += emass[m]
        vol[m], mass[m], emass[m] = 0.0, 0.0, 0.0


@row_kernel
def _conserved(f, r, e, pre_vol, vf, mf, ef, dk, dj, wv, wm, we, nr, nz):
    """One material's volume (cm³), mass (g) and internal energy (erg) in each interior cell
    after the sweep's fluxes.

    What stays of the cell's own material is written as ρ (V_m − V_out) and E ρ (V_m − V_out)
    plus the outgoing fluxes' departure from the cell's own ρ and E (zero for donor-cell faces),
    not as m − m_out, which loses all its digits when a material nearly empties its cell.
    Algebraically the same sums."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            vm = f[k, j] * pre_vol[k, j]
            rho, ener = r[k, j], e[k, j]
            v_lo, v_hi = vf[k, j], vf[k + dk, j + dj]
            m_lo, m_hi = mf[k, j], mf[k + dk, j + dj]
            e_lo, e_hi = ef[k, j], ef[k + dk, j + dj]
            out_lo, out_hi = v_lo < 0.0, v_hi > 0.0
            v_out = (-v_lo if out_lo else 0.0) + (v_hi if out_hi else 0.0)
            v_in = (v_lo if not out_lo else 0.0) - (v_hi if not out_hi else 0.0)
            m_out = (-m_lo if out_lo else 0.0) + (m_hi if out_hi else 0.0)
            m_in = (m_lo if not out_lo else 0.0) - (m_hi if not out_hi else 0.0)
            e_out = (-e_lo if out_lo else 0.0) + (e_hi if out_hi else 0.0)
            e_in = (e_lo if not out_lo else 0.0) - (e_hi if not out_hi else 0.0)
            stay = vm - v_out
            m_extra = m_out - rho * v_out  # the outgoing faces' slope part (0: donor cell)
            wv[k, j] = stay + v_in
            wm[k, j] = rho * stay - m_extra + m_in
            we[k, j] = ener * (rho * stay - m_extra) - (e_out - ener * m_out) + e_in


@njit(cache=True, error_model="numpy", inline="always")
def _simple(wv, wm, n, k, j, floor):
    """True if no material of cell (k, j) is a residue (volume at most `floor` but not zero)."""
    for m in range(n):
        v, ms = wv[m, k, j], wm[m, k, j]
        if not (v > floor or (v == 0.0 and ms == 0.0)):
            return False
    return True


@row_kernel
def _residues(wv, wm, we, post_vol, n, nr, nz):
    """Merge or drop the emptied-material residues (module doc) in the cells that have any."""
    for i_k in prange(nz):
        k = NG + i_k
        vol = np.empty(n)  # scratch of this row's thread
        mass = np.empty(n)
        emass = np.empty(n)
        for i_j in range(nr):
            j = NG + i_j
            post = post_vol[k, j]
            if _simple(wv, wm, n, k, j, FRAC_DROP * post):
                continue
            for m in range(n):
                vol[m], mass[m], emass[m] = wv[m, k, j], wm[m, k, j], we[m, k, j]
            _merge_residues(vol, mass, emass, post, n)
            for m in range(n):
                wv[m, k, j], wm[m, k, j], we[m, k, j] = vol[m], mass[m], emass[m]


@row_kernel
def _material_state(wv, wm, we, post_vol, ref, f, r, e, nr, nz):
    """One material's f, ρ_m, E_m from its volume, mass and energy in each interior cell."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            v, ms = wv[k, j], wm[k, j]
            present = v > 0.0
            f[k, j] = min(v / post_vol[k, j], 1.0) if present else 0.0  # round-off above 1
            r[k, j] = ms / v if present else ref
            e[k, j] = we[k, j] / ms if present else 0.0


@row_kernel
def material_update(frac, rho, ener, pre_vol, post_vol, vflux, mflux, eflux, dk, dj, n,
                    ref_density, wv, wm, we, density, energy, nr, nz):
    """f, ρ_m, E_m and the cell ρ, E of the interior cells after a sweep's material fluxes.

    Face (k, j) is the low face of cell (k, j), (k + dk, j + dj) its high face: dj = 1 for an
    r-sweep, dk = 1 for a z-sweep. `wv`, `wm`, `we` (n, cells) are scratch arrays. The material
    volumes never sum above the cell's (the void's share of each flux is within what the
    donor's void holds), so the void fraction 1 − Σ f_m is ≥ 0 up to round-off (clamped).
    """
    for m in range(n):
        _conserved(frac[m], rho[m], ener[m], pre_vol, vflux[m], mflux[m], eflux[m], dk, dj,
                   wv[m], wm[m], we[m], nr, nz)
    _residues(wv, wm, we, post_vol, n, nr, nz)
    for m in range(n):
        _material_state(wv[m], wm[m], we[m], post_vol, ref_density[m], frac[m], rho[m],
                        ener[m], nr, nz)
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            vsum, msum, esum = 0.0, 0.0, 0.0
            for m in range(n):
                vsum += wv[m, k, j]
                msum += wm[m, k, j]
                esum += we[m, k, j]
            inv_post = 1.0 / post_vol[k, j]
            frac[n, k, j] = max(1.0 - vsum * inv_post, 0.0)
            density[k, j] = msum * inv_post
            energy[k, j] = esum / max(msum, TINY)


@row_kernel
def deposit_kinetic_energy_mixed(ke_lost, density, post_vol, frac, ener, n, node_heat, energy,
                                 nr, nz):
    """DeBar's correction with void: each node's lost kinetic energy (erg) heats its cells in
    proportion to their mass (void cells get none), the same specific amount for every
    material of a cell (erg/g added to E_m and to the cell E). `node_heat` (nodes) is a scratch
    array: the lost energy per gram of the mass around each node."""
    for i_k in prange(nz + 1):
        k = NG + i_k
        for i_j in range(nr + 1):
            j = NG + i_j
            around = (density[k - 1, j - 1] * post_vol[k - 1, j - 1]
                      + density[k - 1, j] * post_vol[k - 1, j]
                      + density[k, j - 1] * post_vol[k, j - 1] + density[k, j] * post_vol[k, j])
            node_heat[k, j] = ke_lost[k, j] / around if around > 0.0 else 0.0
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            de = (node_heat[k, j] + node_heat[k, j + 1] + node_heat[k + 1, j]
                  + node_heat[k + 1, j + 1])
            energy[k, j] += de
            for m in range(n):
                ener[m, k, j] += de if frac[m, k, j] > 0.0 else 0.0
