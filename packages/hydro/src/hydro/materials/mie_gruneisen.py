"""Mie–Grüneisen EoS in the CTH isentrope form: Numba point functions on packed parameters.

With μ = 1 − ρ0/ρ (ρ in g/cm³) the reference curve is the isentrope through the linear
Us = cs + s·up Hugoniot, written as the five-term series

    Y(μ) = Σ_{k=0..4} a_k μ^k,   a0 = 1, a1 = s/3,
    a_k = ((Γ0 + k s) a_{k−1} − Γ0 s a_{k−2})/(k + 2),
    E_R(μ) = cs² μ² Y(μ) / (2 (1 − s μ))          (erg/g; E0 = P0 = 0 at ρ0),
    P_R(μ) = ρ0 dE_R/dμ,   T_R(μ) = T0 exp(Γ0 μ),

and off the reference curve (Γρ = Γ0 ρ0 constant, constant cv)

    P(ρ, E) = P_R + Γ0 ρ0 (E − E_R),   E(ρ, T) = E_R + cv (T − T_R).

Because P_R = ρ0 dE_R/dμ and dμ = ρ0 dρ/ρ², E_R is exactly an isentrope of this EoS for any
smooth E_R(μ); T_R = T0 exp(Γ0 μ) is the temperature on it (d ln T/d ln ρ = Γ). The two
continuations below keep that property, so they are thermodynamically consistent.

Tension (μ < 0). The series is a fit to compression data. In tension we use the quadratic
E_R = ½ cs² μ², i.e. P_R = ρ0 cs² μ (the linear bulk modulus K0 = ρ0 cs²), which matches
E_R, P_R and dP_R/dμ (hence the sound speed) at μ = 0; only d²P_R/dμ² jumps there. The
pressure becomes negative and the solver's tension cutoff decides when the material spalls.

1 − sμ → 0. E_R of the series diverges at μ = 1/s (ρ/ρ0 = s/(s − 1), ≈ 3.8 for aluminium,
pressures of order 10 TPa, far beyond any flyer-plate state). For μ > μ_cap = 0.9/s
(`layout.MG_CAP_MARGIN`) E_R is continued by its second-order Taylor polynomial at μ_cap, so
P_R grows linearly in μ with the (very large) slope it has at μ_cap: pressure, energy and sound
speed stay finite and continuous (C¹ in P) for any ρ > 0, at the price of a stiffness frozen
at its μ_cap value. States there are unphysical; the continuation only keeps a solver from
producing infinities or NaNs.
"""

import math

from numba import njit

from hydro.materials.layout import (
    MG_A0,
    MG_A1,
    MG_A2,
    MG_A3,
    MG_A4,
    MG_CS,
    MG_CV,
    MG_GAMMA0,
    MG_MU_CAP,
    MG_RHO0,
    MG_S,
    MG_T0,
)


@njit(cache=True, inline="always")
def _series(params, mu):
    """E_R, dE_R/dμ, d²E_R/dμ² of the five-term series (erg/g), for 0 ≤ μ < 1/s."""
    a0 = params[MG_A0]
    a1 = params[MG_A1]
    a2 = params[MG_A2]
    a3 = params[MG_A3]
    a4 = params[MG_A4]
    y = a0 + mu * (a1 + mu * (a2 + mu * (a3 + mu * a4)))
    y1 = a1 + mu * (2.0 * a2 + mu * (3.0 * a3 + mu * 4.0 * a4))
    y2 = 2.0 * a2 + mu * (6.0 * a3 + mu * 12.0 * a4)
    n0 = mu * mu * y
    n1 = 2.0 * mu * y + mu * mu * y1
    n2 = 2.0 * y + 4.0 * mu * y1 + mu * mu * y2
    s = params[MG_S]
    inv_d = 1.0 / (1.0 - s * mu)
    half_cs2 = 0.5 * params[MG_CS] * params[MG_CS]
    f0 = n0 * inv_d
    f1 = (n1 + s * f0) * inv_d
    f2 = (n2 + 2.0 * s * f1) * inv_d
    return half_cs2 * f0, half_cs2 * f1, half_cs2 * f2


@njit(cache=True, inline="always")
def reference_curve(params, mu):
    """E_R(μ), dE_R/dμ, d²E_R/dμ² in erg/g, with the tension and μ_cap continuations."""
    if mu < 0.0:
        cs2 = params[MG_CS] * params[MG_CS]
        return 0.5 * cs2 * mu * mu, cs2 * mu, cs2
    mu_cap = params[MG_MU_CAP]
    if mu > mu_cap:
        e0, e1, e2 = _series(params, mu_cap)
        dm = mu - mu_cap
        return e0 + dm * (e1 + 0.5 * dm * e2), e1 + dm * e2, e2
    return _series(params, mu)


@njit(cache=True, inline="always")
def compression(params, rho):
    """μ = 1 − ρ0/ρ (−)."""
    return 1.0 - params[MG_RHO0] / rho


@njit(cache=True, inline="always")
def reference_temperature(params, mu):
    """T_R = T0 exp(Γ0 μ), eV."""
    return params[MG_T0] * math.exp(params[MG_GAMMA0] * mu)


@njit(cache=True, inline="always")
def pressure(params, rho, e):
    """P(ρ, E) in dyne/cm² for ρ in g/cm³, E in erg/g."""
    rho0 = params[MG_RHO0]
    er, der, _ = reference_curve(params, compression(params, rho))
    return rho0 * der + params[MG_GAMMA0] * rho0 * (e - er)


@njit(cache=True, inline="always")
def sound_speed_squared(params, rho, e):
    """c² = ∂P/∂ρ|_E + (P/ρ²) ∂P/∂E|_ρ in cm²/s²."""
    rho0 = params[MG_RHO0]
    g0 = params[MG_GAMMA0]
    er, der, d2er = reference_curve(params, compression(params, rho))
    p = rho0 * der + g0 * rho0 * (e - er)
    ratio = rho0 / rho
    return ratio * ratio * (d2er - g0 * der) + g0 * rho0 * p / (rho * rho)


@njit(cache=True, inline="always")
def pressure_derivatives(params, rho, e):
    """(P, ∂P/∂ρ|_E, ∂P/∂E|_ρ) in dyne/cm², erg/g (= cm²/s²), g/cm³."""
    rho0 = params[MG_RHO0]
    g0 = params[MG_GAMMA0]
    er, der, d2er = reference_curve(params, compression(params, rho))
    ratio = rho0 / rho
    return rho0 * der + g0 * rho0 * (e - er), ratio * ratio * (d2er - g0 * der), g0 * rho0


@njit(cache=True, inline="always")
def pressure_sound_speed_squared(params, rho, e):
    """(P, c²) from one evaluation of the reference curve: dyne/cm², cm²/s²."""
    p, dp_drho, dp_de = pressure_derivatives(params, rho, e)
    return p, dp_drho + p * dp_de / (rho * rho)


@njit(cache=True, inline="always")
def temperature(params, rho, e):
    """T(ρ, E) = T_R + (E − E_R)/cv in eV."""
    mu = compression(params, rho)
    er, _, _ = reference_curve(params, mu)
    return reference_temperature(params, mu) + (e - er) / params[MG_CV]


@njit(cache=True, inline="always")
def energy_from_temperature(params, rho, t):
    """E(ρ, T) = E_R + cv (T − T_R) in erg/g."""
    mu = compression(params, rho)
    er, _, _ = reference_curve(params, mu)
    return er + params[MG_CV] * (t - reference_temperature(params, mu))


@njit(cache=True, inline="always")
def energy_from_pressure(params, rho, p):
    """E(ρ, P) = E_R + (P − P_R)/(Γ0 ρ0) in erg/g (Γ0 > 0 required)."""
    rho0 = params[MG_RHO0]
    er, der, _ = reference_curve(params, compression(params, rho))
    return er + (p - rho0 * der) / (params[MG_GAMMA0] * rho0)
