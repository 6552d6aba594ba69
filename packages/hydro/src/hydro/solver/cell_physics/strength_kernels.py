"""Von Mises strength in the Lagrangian step: strain rates, stress update, work and node forces.

Per strength material i (scene material `mat[i]`) and cell the deviatoric stress s has the four
components of `hydro.materials.layout` (S_RR, S_ZZ, S_TT, S_RZ; dyne/cm²). From the node
velocities ū (the mean of two time levels, as in `lagrange_directional`) each cell gets the
discrete velocity gradient (1/s) of the same face means the volume change uses:

    D_rr = (ū_R − ū_L)/Δr,  D_zz = (w̄_T − w̄_B)/Δz,
    D_θθ = [(A_r⁺ ū_R − A_r⁻ ū_L) − A_c (ū_R − ū_L)] / V   (the hoop strain u_r/r; 0 planar),
    D_rz = ½[(ū_T − ū_B)/Δz + (w̄_R − w̄_L)/Δr],  ω = ½[(ū_T − ū_B)/Δz − (w̄_R − w̄_L)/Δr],

ū_L the mean r-velocity of the cell's left nodes, w̄_T of its top nodes, A_c = V/Δr. Then

* **hypoelastic update with the Jaumann rate** (Wilkins 1964): s_trial = s^n + Δt [2G (D − ⅓ tr D I)
  + W s − s W], W = [[0, ω], [−ω, 0]] in (r, z), i.e. ṡ_rr += 2ω s_rz, ṡ_zz −= 2ω s_rz,
  ṡ_rz += ω (s_zz − s_rr), s_θθ not rotated; the rotated stress is s^{n+½} in the corrector;
* **radial return** to √(3/2)|s| ≤ Y (the scale of `hydro.materials.strength.radial_return`,
  branch-free, `return_factor`);
* **work**: W = Δt V s:D = Δt V (s_rr D_rr + s_zz D_zz + s_θθ D_θθ + 2 s_rz D_rz) (erg), all of
  it into the internal energy (elastic shear energy and plastic heat, the model of
  `hydro.exact.elastic_plastic`); material m of a mixed cell gets f_m W(s_m);
* **node forces**: the transpose of the work, F_a = −∂(W/Δt)/∂ū_a summed over the four cells
  around node a, with the cell stress Σ f_m s_m (a material without strength adds nothing).
  The r-force holds the hoop term: with A_r at the faces and A_c at the centre, a uniform
  s_rr = s_θθ exerts no force and s_rr ≠ s_θθ gives the −(s_rr − s_θθ)/r of the r-equation.

Because the forces are the transpose of the work, the Lagrangian step still conserves total
energy exactly. Rates are computed once per predictor/corrector into ``rate`` (N_RATE, cells).
"""

import math

from numba import njit, prange

from hydro.materials.layout import S_RR, S_RZ, S_TT, S_ZZ
from hydro.solver.grid.layout import AXIS, NG, R_MAX, R_MIN, REFLECT, TINY, Z_MAX, Z_MIN
from hydro.solver.lagrange.lagrange import node_mass
from hydro.solver.threads import row_kernel

# ---- rows of the cell `rate` array ------------------------------------------------------------
D_RR = 0
D_ZZ = 1
D_TT = 2
D_RZ = 3
SPIN = 4  # ω = ½(∂u_r/∂z − ∂u_z/∂r), 1/s
N_RATE = 5
#: Deviatoric stress components per material and cell (`hydro.materials.layout` order).
N_STRESS = 4


@njit(cache=True, error_model="numpy", inline="always")
def _mean2(a, b, k0, j0, k1, j1):
    """Mean over two nodes of the mean of two time levels (cm/s)."""
    return 0.25 * (a[k0, j0] + a[k1, j1] + b[k0, j0] + b[k1, j1])


@row_kernel
def strain_rates(vel_r_a, vel_z_a, vel_r_b, vel_z_b, volume, area_r, dr, dz, rate, nr, nz):
    """D_rr, D_zz, D_θθ, D_rz and the spin ω (1/s) of every interior cell from the node
    velocities ¼(a + a′ + b + b′) (module doc)."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            u_l = _mean2(vel_r_a, vel_r_b, k, j, k + 1, j)
            u_r = _mean2(vel_r_a, vel_r_b, k, j + 1, k + 1, j + 1)
            u_b = _mean2(vel_r_a, vel_r_b, k, j, k, j + 1)
            u_t = _mean2(vel_r_a, vel_r_b, k + 1, j, k + 1, j + 1)
            w_l = _mean2(vel_z_a, vel_z_b, k, j, k + 1, j)
            w_r = _mean2(vel_z_a, vel_z_b, k, j + 1, k + 1, j + 1)
            w_b = _mean2(vel_z_a, vel_z_b, k, j, k, j + 1)
            w_t = _mean2(vel_z_a, vel_z_b, k + 1, j, k + 1, j + 1)
            v = volume[k, j]
            d_rr = (u_r - u_l) / dr
            du_dz = (u_t - u_b) / dz
            dw_dr = (w_r - w_l) / dr
            rate[D_RR, k, j] = d_rr
            rate[D_ZZ, k, j] = (w_t - w_b) / dz
            rate[D_TT, k, j] = (area_r[k, j + 1] * u_r - area_r[k, j] * u_l) / v - d_rr
            rate[D_RZ, k, j] = 0.5 * (du_dz + dw_dr)
            rate[SPIN, k, j] = 0.5 * (du_dz - dw_dr)


@njit(cache=True, error_model="numpy", inline="always")
def trial_stress(srr, szz, stt, srz, rrr, rzz, rtt, rrz, drr, dzz, dtt, drz, spin, shear,
                 dt):
    """s^n + Δt [2G D' + W s_rot − s_rot W] (dyne/cm²): base stress s, rotated stress r
    (s^n in the predictor, s^{n+½} in the corrector), rates D and ω (1/s), G (dyne/cm²)."""
    third = (drr + dzz + dtt) / 3.0
    g2 = 2.0 * shear
    t_rr = srr + dt * (g2 * (drr - third) + 2.0 * spin * rrz)
    t_zz = szz + dt * (g2 * (dzz - third) - 2.0 * spin * rrz)
    t_tt = stt + dt * (g2 * (dtt - third))
    t_rz = srz + dt * (g2 * drz + spin * (rzz - rrr))
    return t_rr, t_zz, t_tt, t_rz


@njit(cache=True, error_model="numpy", inline="always")
def return_factor(s_rr, s_zz, s_tt, s_rz, yield_strength):
    """min(1, Y/σ_eq): the radial-return scale of `hydro.materials.strength.radial_return`,
    branch-free so that the cell loops vectorise (inside the surface Y/max(σ_eq, Y) = 1; Y = 0
    gives 0, a fluid)."""
    seq = math.sqrt(1.5 * (s_rr * s_rr + s_zz * s_zz + s_tt * s_tt + 2.0 * s_rz * s_rz))
    return yield_strength / max(seq, yield_strength, TINY)


@row_kernel
def update_stress(dt_frac, rate, stress_base, stress_rot, frac0, mat, shear, yield_strength,
                  stress_out, nr, nz):
    """Deviator of every strength material i after `dt_frac` (s): trial stress from the base
    stress, rotated with `stress_rot`, then radial return to Y_i; zero where material mat[i]
    is absent (f = 0). `stress_out` may be `stress_rot` (each cell reads before it writes)."""
    for i in range(mat.shape[0]):
        m, g, y = mat[i], shear[i], yield_strength[i]
        for i_k in prange(nz):
            k = NG + i_k
            for i_j in range(nr):
                j = NG + i_j
                t_rr, t_zz, t_tt, t_rz = trial_stress(
                    stress_base[i, S_RR, k, j], stress_base[i, S_ZZ, k, j],
                    stress_base[i, S_TT, k, j], stress_base[i, S_RZ, k, j],
                    stress_rot[i, S_RR, k, j], stress_rot[i, S_ZZ, k, j],
                    stress_rot[i, S_TT, k, j], stress_rot[i, S_RZ, k, j],
                    rate[D_RR, k, j], rate[D_ZZ, k, j], rate[D_TT, k, j], rate[D_RZ, k, j],
                    rate[SPIN, k, j], g, dt_frac)
                scale = return_factor(t_rr, t_zz, t_tt, t_rz, y)
                present = frac0[m, k, j] > 0.0
                # select, not a zero scale: an absent material holds exactly 0 (0 · NaN is NaN)
                stress_out[i, S_RR, k, j] = scale * t_rr if present else 0.0
                stress_out[i, S_ZZ, k, j] = scale * t_zz if present else 0.0
                stress_out[i, S_TT, k, j] = scale * t_tt if present else 0.0
                stress_out[i, S_RZ, k, j] = scale * t_rz if present else 0.0


@njit(cache=True, error_model="numpy", inline="always")
def stress_power(s, i, rate, k, j):
    """s:D (erg/(cm³ s)) of strength material i in cell (k, j)."""
    return (s[i, S_RR, k, j] * rate[D_RR, k, j] + s[i, S_ZZ, k, j] * rate[D_ZZ, k, j]
            + s[i, S_TT, k, j] * rate[D_TT, k, j] + 2.0 * s[i, S_RZ, k, j] * rate[D_RZ, k, j])


@row_kernel
def add_stress_work(dt_frac, rate, stress, frac0, rho0, mat, ener1, nr, nz):
    """E_m += Δt s_m:D / ρ_m (erg/g) for every strength material where it is present: its
    share f_m V Δt s_m:D of the cell's stress work over its mass f_m ρ_m V (ρ_m at t^n)."""
    for i in range(mat.shape[0]):
        m = mat[i]
        for i_k in prange(nz):
            k = NG + i_k
            for i_j in range(nr):
                j = NG + i_j
                de = dt_frac * stress_power(stress, i, rate, k, j) / rho0[m, k, j]
                ener1[m, k, j] += de if frac0[m, k, j] > 0.0 else 0.0


@row_kernel
def cell_stress(frac0, stress, mat, out, nr, nz):
    """Cell deviator Σ_i f_{mat[i]} s_i (dyne/cm²) in the interior: materials without strength
    and void carry none, so a mixed cell's stress is the volume-fraction-weighted mean."""
    for c in range(N_STRESS):
        for i_k in prange(nz):
            k = NG + i_k
            for i_j in range(nr):
                out[c, NG + i_k, NG + i_j] = 0.0
        for i in range(mat.shape[0]):
            m = mat[i]
            for i_k in prange(nz):
                k = NG + i_k
                for i_j in range(nr):
                    j = NG + i_j
                    out[c, k, j] += frac0[m, k, j] * stress[i, c, k, j]


@njit(cache=True, error_model="numpy", inline="always")
def _mirrors(kind):
    return kind == REFLECT or kind == AXIS


@njit(cache=True, error_model="numpy")
def negate_mirrored_ghosts(a, nr, nz, bc):
    """After `halo.halo_cells`, make cell field `a` odd under the mirror sides (reflect,
    axis): s_rz changes sign under both the r and the z mirror. Outflow and inflow ghosts keep
    their copies. (r-ghosts of interior rows first, then z-ghosts of every column, as the halo
    fills them, so a corner ghost is odd under both mirrors.)"""
    for i_k in range(nz):
        k = NG + i_k
        for i in range(NG):
            if _mirrors(bc[R_MIN]):
                a[k, NG - 1 - i] = -a[k, NG + i]
            if _mirrors(bc[R_MAX]):
                a[k, NG + nr + i] = -a[k, NG + nr - 1 - i]
    for j in range(a.shape[1]):
        for i in range(NG):
            if _mirrors(bc[Z_MIN]):
                a[NG - 1 - i, j] = -a[NG + i, j]
            if _mirrors(bc[Z_MAX]):
                a[NG + nz + i, j] = -a[NG + nz - 1 - i, j]


@njit(cache=True, error_model="numpy", inline="always")
def _gradient(s, volume, area_r, dr, dz, k, j, right, top):
    """∂(W/Δt)/∂ū (cm², times stress: dyne) of cell (k, j) with respect to the r- and
    z-velocity of its corner node on side `right` (±1) and `top` (±1)."""
    v = volume[k, j]
    srr, szz, stt, srz = s[S_RR, k, j], s[S_ZZ, k, j], s[S_TT, k, j], s[S_RZ, k, j]
    a_c = v / dr
    if right > 0:
        radial = (srr - stt) * a_c + stt * area_r[k, j + 1]
    else:
        radial = -(srr - stt) * a_c - stt * area_r[k, j]
    g_r = 0.5 * radial + 0.5 * top * srz * v / dz
    g_z = 0.5 * top * szz * v / dz + 0.5 * right * srz * v / dr
    return g_r, g_z


@njit(cache=True, error_model="numpy", inline="always")
def stress_node_forces(s, volume, area_r, dr, dz, k, j, w_ll, w_lr, w_ul, w_ur):
    """(Σ ∂(W/Δt)/∂u_r, Σ ∂(W/Δt)/∂u_z) (dyne) over the four cells around node (k, j), each
    weighted as in `lagrange_directional.node_forces` (0: a vacuum ghost)."""
    r1, z1 = _gradient(s, volume, area_r, dr, dz, k - 1, j - 1, 1, 1)
    r2, z2 = _gradient(s, volume, area_r, dr, dz, k - 1, j, -1, 1)
    r3, z3 = _gradient(s, volume, area_r, dr, dz, k, j - 1, 1, -1)
    r4, z4 = _gradient(s, volume, area_r, dr, dz, k, j, -1, -1)
    return (w_ll * r1 + w_lr * r2 + w_ul * r3 + w_ur * r4,
            w_ll * z1 + w_lr * z2 + w_ul * z3 + w_ur * z4)


@row_kernel
def stress_forces(dt, density0, volume, share, cell_s, area_r, dr, dz, vel_r1, vel_z1, nr,
                  nz):
    """u¹ −= Δt/m_node Σ_cells ∂(W/Δt)/∂ū (cm/s): the deviatoric stress's node forces, added
    after `lagrange_directional.accelerate_directional` (same node mass, ghost cells included;
    a node with no mass keeps its velocity)."""
    for i_k in prange(nz + 1):
        k = NG + i_k
        for i_j in range(nr + 1):
            j = NG + i_j
            mass = node_mass(density0, volume, share, k, j)
            step = dt / mass if mass > 0.0 else 0.0  # a node in void keeps its velocity
            f_r, f_z = stress_node_forces(cell_s, volume, area_r, dr, dz, k, j, 1.0, 1.0, 1.0,
                                          1.0)
            vel_r1[k, j] -= step * f_r
            vel_z1[k, j] -= step * f_z


@row_kernel
def elastic_soundspeed(frac, rho, mat_c, mat, shear, soundspeed, nr, nz):
    """Raise the cell sound speed to the longitudinal c_L = √(c² + 4G/(3ρ)) (cm/s) of every
    strength material present (the time step and the viscosity then see the elastic
    precursor's speed √((K + 4G/3)/ρ))."""
    for i in range(mat.shape[0]):
        m, g = mat[i], shear[i]
        for i_k in prange(nz):
            k = NG + i_k
            for i_j in range(nr):
                j = NG + i_j
                c_l = math.sqrt(mat_c[m, k, j] ** 2 + 4.0 * g / (3.0 * rho[m, k, j]))
                c_l = c_l if frac[m, k, j] > 0.0 else 0.0
                soundspeed[k, j] = max(soundspeed[k, j], c_l)
