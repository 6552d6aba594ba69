"""Tabulated EoS: Numba point functions of a biquintic Hermite interpolant of F(ρ, T).

The table holds, at every node (ρ_i, T_j) of a tensor grid (not necessarily uniform), the
Helmholtz free energy F (erg/g) and its derivatives D^{p,q}F = ∂^{p+q}F/∂ρ^p ∂T^q for
p, q ∈ {0, 1, 2} (`table_build` derives them from P and E). On a cell [ρ_i, ρ_i+1] × [T_j, T_j+1]
with s = (ρ − ρ_i)/h_ρ, u = (T − T_j)/h_T

    F̃(ρ, T) = Σ_{a,b ∈ {0,1}} Σ_{p,q ≤ 2} D^{p,q}F(ρ_i+a, T_j+b) h_ρ^p H_{a,p}(s) h_T^q H_{b,q}(u)

with the quintic Hermite basis ψ0 = 1 − 10s³ + 15s⁴ − 6s⁵, ψ1 = s − 6s³ + 8s⁴ − 3s⁵,
ψ2 = ½(s² − 3s³ + 3s⁴ − s⁵) (H_{0,p} = ψ_p(s), H_{1,p} = (−1)^p ψ_p(1 − s)); F̃ is C² and
its second derivatives match the nodal ones (Timmes & Swesty 2000, ApJS 126, 501, §2.3).
Every quantity comes from this one function (ρ g/cm³, T eV):

    P = ρ² F_ρ,   E = F − T F_T,   C_v = ∂E/∂T|_ρ = −T F_TT,   P_T = ρ² F_ρT,
    ∂P/∂ρ|_T = 2ρF_ρ + ρ²F_ρρ,   ∂E/∂ρ|_T = F_ρ − T F_ρT,
    ∂P/∂E|_ρ = P_T / C_v,   ∂P/∂ρ|_E = ∂P/∂ρ|_T − P_T ∂E/∂ρ|_T / C_v,
    c² = ∂P/∂ρ|_E + (P/ρ²) ∂P/∂E|_ρ,

so P = ρ² ∂F/∂ρ and E = F − T ∂F/∂T hold identically (thermodynamic consistency by
construction), and P, E, c² are continuous functions of (ρ, T) everywhere in the table, also
across cell edges (F̃ ∈ C²): no cell choice can make the solver jump.

The solver works in (ρ, E): `temperature` solves Ẽ(ρ, T) = E for T. The node interval is
found by bisection over the nodes T_j at fixed ρ (Ẽ(ρ, T_j) uses only the ρ-direction basis),
then a Newton iteration runs inside it, kept in the bracket [T_lo, T_hi] that each residual
sign narrows (bisection where a step would leave it). It ends when the step falls below
`TOL_STEP` h_T: the error Newton leaves is then ≈ (step)² C_v'/(2 C_v) ~ 1e-24 h_T, far under
the round-off of T, so where it ends cannot change the answer above round-off (the continuity
requirement); on a node the two neighbouring intervals give the same root because
Ẽ is continuous there. `energy_from_pressure` solves P̃(ρ, T) = P the same way.

Continuations. Beyond the edge isotherms T_0 and T_last (E < E_0(ρ) = Ẽ(ρ, T_0) or
E > Ẽ(ρ, T_last)) P(ρ, E) is continued in Mie–Grüneisen form from that edge,

    P = P_j(ρ) + Γρ_j(ρ) (E − E_j(ρ)),   Γρ_j = ∂P/∂E|_ρ = P_T/C_v at (ρ, T_j),

so P is C¹ and c² continuous across the edge (Γρ_j is a function of ρ alone, so this is a
thermodynamically consistent EoS of its own); for the project's Mie–Grüneisen solids (P linear
in E at fixed ρ) it is the model itself to the table's accuracy. Beyond the density grid P is
continued linearly in ρ at fixed E from the edge (P and c² continuous; ∂P/∂E|_ρ is taken from
the edge, so there the derivatives are not exactly those of the continued P). `temperature`
is NaN outside the table.

Why continue at all: the P–α update and the tension cutoff evaluate the solid EoS at trial
states far from any physical one (the fully compacted trial α = 1 of a distended sample puts
the solid at the bulk density with the bulk energy: T < 0 for the analytic aluminium), and
the interface's mixed cells carry traces of a material (volume fraction ~1e-11) at extreme
densities; a NaN there would stop the run. A material that is really present outside its
table is an error: the solver's end-of-step check (`hydro.solver.cell_physics.table_check`)
stops the run when a tabulated material with volume fraction ≥
`hydro.solver.cell_physics.table_check.FRAC_CHECK` is at a density outside the grid or an
energy above the last isotherm, naming the material, the variable and the value
(`TableRangeError`). Below the first isotherm is allowed: that
continuation is the Mie–Grüneisen physics of the cold edge.

Packed layout (`params`, float64): slots of `layout` (`TB_NR`, `TB_NT`, …) then the ρ grid
(NR), the T grid (NT) and the node data, 9 values per node (T-major: node (i, j) at
`EOS_NPARAM + NR + NT + 9 (j NR + i)`, value k = 3p + q).
"""

import math

from numba import njit

from hydro.materials.layout import EOS_NPARAM, TB_NR, TB_NT

#: Newton in T stops once a step is below this fraction of the node interval (module doc).
TOL_STEP = 1.0e-10
_MAX_ITER = 60

E_TARGET = 0
P_TARGET = 1


@njit(cache=True, inline="always")
def _psi(s):
    """ψ0, ψ1, ψ2 and their first and second derivatives at s."""
    s2 = s * s
    s3 = s2 * s
    s4 = s3 * s
    s5 = s4 * s
    return (1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5,
            -30.0 * s2 + 60.0 * s3 - 30.0 * s4,
            -60.0 * s + 180.0 * s2 - 120.0 * s3,
            s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5,
            1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4,
            -36.0 * s + 96.0 * s2 - 60.0 * s3,
            0.5 * (s2 - 3.0 * s3 + 3.0 * s4 - s5),
            0.5 * (2.0 * s - 9.0 * s2 + 12.0 * s3 - 5.0 * s4),
            0.5 * (2.0 - 18.0 * s + 36.0 * s2 - 20.0 * s3))


@njit(cache=True, inline="always")
def _basis(s, h):
    """18 weights w[(3a + p) 3 + d]: d-th x-derivative of h^p H_{a,p}(s), x = x_a + s h."""
    a0, a1, a2, b0, b1, b2, c0, c1, c2 = _psi(s)
    r0, r1, r2, q0, q1, q2, t0, t1, t2 = _psi(1.0 - s)
    ih = 1.0 / h
    ih2 = ih * ih
    hh = h * h
    return (a0, a1 * ih, a2 * ih2,
            h * b0, b1, b2 * ih,
            hh * c0, h * c1, c2,
            r0, -r1 * ih, r2 * ih2,
            -h * q0, q1, -q2 * ih,
            hh * t0, -h * t1, t2)


@njit(cache=True, inline="always")
def n_rho(params):
    return int(params[TB_NR])


@njit(cache=True, inline="always")
def n_t(params):
    return int(params[TB_NT])


@njit(cache=True, inline="always")
def _cell(params, offset, n, x):
    """Interval index i with grid[i] ≤ x ≤ grid[i+1] (bisection), or −1 outside the grid."""
    lo = params[offset]
    hi = params[offset + n - 1]
    if not (x >= lo and x <= hi):  # also NaN
        return -1
    i, k = 0, n - 1
    while k - i > 1:
        m = (i + k) // 2
        if params[offset + m] <= x:
            i = m
        else:
            k = m
    return i


@njit(cache=True, inline="always")
def free_energy(params, rho, t):
    """(F, F_ρ, F_T, F_ρρ, F_ρT, F_TT) of the interpolant at (ρ, T); NaN outside the table."""
    nr = n_rho(params)
    nt = n_t(params)
    ro = EOS_NPARAM
    to = ro + nr
    do = to + nt
    i = _cell(params, ro, nr, rho)
    j = _cell(params, to, nt, t)
    if i < 0 or j < 0:
        return math.nan, math.nan, math.nan, math.nan, math.nan, math.nan
    hx = params[ro + i + 1] - params[ro + i]
    hy = params[to + j + 1] - params[to + j]
    bx = _basis((rho - params[ro + i]) / hx, hx)
    by = _basis((t - params[to + j]) / hy, hy)
    f = fr = ft = frr = frt = ftt = 0.0
    for a in range(2):
        for b in range(2):
            base = do + 9 * ((j + b) * nr + i + a)
            for p in range(3):
                wx = 9 * a + 3 * p
                for q in range(3):
                    c = params[base + 3 * p + q]
                    wy = 9 * b + 3 * q
                    f += c * bx[wx] * by[wy]
                    fr += c * bx[wx + 1] * by[wy]
                    ft += c * bx[wx] * by[wy + 1]
                    frr += c * bx[wx + 2] * by[wy]
                    frt += c * bx[wx + 1] * by[wy + 1]
                    ftt += c * bx[wx] * by[wy + 2]
    return f, fr, ft, frr, frt, ftt


@njit(cache=True, inline="always")
def _edge(params, rho, j):
    """(F, F_T, F_TT, F_ρ, F_ρT, F_ρTT, F_ρρ, F_ρρT) at (ρ, T_j) on the isotherm of node j:
    only the ρ-direction basis enters there. NaN outside the density grid."""
    nr = n_rho(params)
    ro = EOS_NPARAM
    do = ro + nr + n_t(params)
    i = _cell(params, ro, nr, rho)
    if i < 0:
        nan = math.nan
        return nan, nan, nan, nan, nan, nan, nan, nan
    hx = params[ro + i + 1] - params[ro + i]
    bx = _basis((rho - params[ro + i]) / hx, hx)
    f = ft = ftt = fr = frt = frtt = frr = frrt = 0.0
    for a in range(2):
        base = do + 9 * (j * nr + i + a)
        for p in range(3):
            c0 = params[base + 3 * p]
            c1 = params[base + 3 * p + 1]
            c2 = params[base + 3 * p + 2]
            w0 = bx[9 * a + 3 * p]
            w1 = bx[9 * a + 3 * p + 1]
            w2 = bx[9 * a + 3 * p + 2]
            f += c0 * w0
            ft += c1 * w0
            ftt += c2 * w0
            fr += c0 * w1
            frt += c1 * w1
            frtt += c2 * w1
            frr += c0 * w2
            frrt += c1 * w2
    return f, ft, ftt, fr, frt, frtt, frr, frrt


@njit(cache=True, inline="always")
def _target(which, rho, t, f, fr, ft):
    if which == E_TARGET:
        return f - t * ft
    return rho * rho * fr


@njit(cache=True)
def _node_value(params, which, rho, j):
    """E or P of the interpolant at (ρ, T_j) (on a node's isotherm only the ρ-basis enters)."""
    t = params[EOS_NPARAM + n_rho(params) + j]
    f, ft, _, fr, _, _, _, _ = _edge(params, rho, j)
    return _target(which, rho, t, f, fr, ft)


@njit(cache=True)
def solve_temperature(params, which, rho, x):
    """T (eV) with Ẽ(ρ, T) = x (`which` = `E_TARGET`, x erg/g) or P̃(ρ, T) = x (`P_TARGET`,
    x dyne/cm²); NaN where x lies outside the values at the table's first and last T."""
    nr = n_rho(params)
    nt = n_t(params)
    to = EOS_NPARAM + nr
    lo, hi = 0, nt - 1
    g_lo = _node_value(params, which, rho, lo) - x
    g_hi = _node_value(params, which, rho, hi) - x
    if not (g_lo <= 0.0 and g_hi >= 0.0):  # also NaN (ρ outside the table)
        return math.nan
    while hi - lo > 1:
        m = (lo + hi) // 2
        g = _node_value(params, which, rho, m) - x
        if g <= 0.0:
            lo, g_lo = m, g
        else:
            hi, g_hi = m, g
    t_lo = params[to + lo]
    t_hi = params[to + hi]
    width = t_hi - t_lo
    if g_lo == 0.0:
        return t_lo
    if g_hi == 0.0:
        return t_hi
    t = t_lo - g_lo * width / (g_hi - g_lo)
    for _ in range(_MAX_ITER):
        f, fr, ft, _, frt, ftt = free_energy(params, rho, t)
        if which == E_TARGET:
            g = f - t * ft - x
            dg = -t * ftt
        else:
            g = rho * rho * fr - x
            dg = rho * rho * frt
        if g == 0.0:
            return t
        if g < 0.0:
            t_lo = t
        else:
            t_hi = t
        step = -g / dg if dg > 0.0 else math.nan
        if abs(step) <= TOL_STEP * width:
            # converged: a step this small leaves an error ~ step² C_v'/C_v, far below the
            # round-off of T, and near the root g's sign (hence the bracket) is round-off
            return t + step
        t = t + step
        if not (t > t_lo and t < t_hi):  # also NaN: bisect
            t = 0.5 * (t_lo + t_hi)
    return t


@njit(cache=True)
def _isotherm(params, rho, j):
    """(E_j, P_j, Γρ_j, dE_j/dρ, dP_j/dρ, dΓρ_j/dρ) on the isotherm of node j (0: the cold
    edge, NT − 1: the hot edge): E_j = F − T_j F_T, P_j = ρ² F_ρ, Γρ_j = ∂P/∂E|_ρ = P_T/C_v."""
    tj = params[EOS_NPARAM + n_rho(params) + j]
    f, ft, ftt, fr, frt, frtt, frr, frrt = _edge(params, rho, j)
    r2 = rho * rho
    cv = -tj * ftt
    p_t = r2 * frt
    g = p_t / cv
    dp_t = 2.0 * rho * frt + r2 * frrt
    dcv = -tj * frtt
    return (f - tj * ft, r2 * fr, g, fr - tj * frt, 2.0 * rho * fr + r2 * frr,
            (dp_t * cv - p_t * dcv) / (cv * cv))


@njit(cache=True)
def _state_on_grid(params, rho, e):
    """(P, ∂P/∂ρ|_E, ∂P/∂E|_ρ) at (ρ, E), ρ on the density grid: the interpolant between the
    edge isotherms, the Mie–Grüneisen continuation P = P_j + Γρ_j (E − E_j) beyond them."""
    e0, p0, g, de0, dp0, dg = _isotherm(params, rho, 0)
    if e < e0:
        return p0 + g * (e - e0), dp0 + dg * (e - e0) - g * de0, g
    e1, p1, g1, de1, dp1, dg1 = _isotherm(params, rho, n_t(params) - 1)
    if e > e1:
        return p1 + g1 * (e - e1), dp1 + dg1 * (e - e1) - g1 * de1, g1
    t = solve_temperature(params, E_TARGET, rho, e)
    _, fr, _, frr, frt, ftt = free_energy(params, rho, t)
    r2 = rho * rho
    p = r2 * fr
    p_t = r2 * frt
    cv = -t * ftt
    dp_drho_t = 2.0 * rho * fr + r2 * frr
    de_drho_t = fr - t * frt
    dp_de = p_t / cv
    return p, dp_drho_t - dp_de * de_drho_t, dp_de


@njit(cache=True)
def _state(params, rho, e):
    """(P, ∂P/∂ρ|_E, ∂P/∂E|_ρ) at (ρ, E) with the continuations of the module doc; NaN only
    for a NaN input."""
    nr = n_rho(params)
    lo = params[EOS_NPARAM]
    hi = params[EOS_NPARAM + nr - 1]
    rc = min(max(rho, lo), hi)
    p, dp_drho, dp_de = _state_on_grid(params, rc, e)
    # beyond the density grid: linear in ρ at fixed E from its edge
    return p + dp_drho * (rho - rc), dp_drho, dp_de


@njit(cache=True)
def pressure(params, rho, e):
    """P(ρ, E) = ρ² F̃_ρ(ρ, T(ρ, E)) (the cold continuation below E_0(ρ)), dyne/cm²."""
    p, _, _ = _state(params, rho, e)
    return p


@njit(cache=True)
def pressure_derivatives(params, rho, e):
    """(P, ∂P/∂ρ|_E, ∂P/∂E|_ρ): dyne/cm², cm²/s², g/cm³."""
    return _state(params, rho, e)


@njit(cache=True)
def sound_speed_squared(params, rho, e):
    """c² = ∂P/∂ρ|_E + (P/ρ²) ∂P/∂E|_ρ, cm²/s²."""
    p, dp_drho, dp_de = _state(params, rho, e)
    return dp_drho + p * dp_de / (rho * rho)


@njit(cache=True)
def pressure_sound_speed_squared(params, rho, e):
    """(P, c²) of one temperature solve: dyne/cm², cm²/s²."""
    p, dp_drho, dp_de = _state(params, rho, e)
    return p, dp_drho + p * dp_de / (rho * rho)


@njit(cache=True)
def inside(params, rho, e):
    """Whether (ρ, E) is inside the table as far as the solver's check goes: ρ on the density
    grid and E ≤ Ẽ(ρ, T_last) (below the first isotherm is the cold continuation)."""
    nr = n_rho(params)
    if not (params[EOS_NPARAM] <= rho <= params[EOS_NPARAM + nr - 1]):
        return False
    e1, _, _, _, _, _ = _isotherm(params, rho, n_t(params) - 1)
    return e <= e1


@njit(cache=True)
def temperature(params, rho, e):
    """T(ρ, E), eV."""
    return solve_temperature(params, E_TARGET, rho, e)


@njit(cache=True)
def energy_from_temperature(params, rho, t):
    """E(ρ, T) = F̃ − T F̃_T, erg/g."""
    f, _, ft, _, _, _ = free_energy(params, rho, t)
    return f - t * ft


@njit(cache=True)
def energy_from_pressure(params, rho, p):
    """E(ρ, P): T from P̃(ρ, T) = P, then Ẽ(ρ, T) (the cold continuation below P_0(ρ)), erg/g."""
    e0, p0, g, _, _, _ = _isotherm(params, rho, 0)
    if p < p0:
        return e0 + (p - p0) / g
    t = solve_temperature(params, P_TARGET, rho, p)
    return energy_from_temperature(params, rho, t)
