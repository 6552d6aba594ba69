"""Ideal and stiffened gas: Numba point functions on packed parameters (verification problems).

Ideal gas:      P = (γ − 1) ρ E,          E = cv T,              c² = γ P/ρ.
Stiffened gas:  P = (γ − 1) ρ E − γ p∞,   E = cv T + p∞/ρ,       c² = γ (P + p∞)/ρ.

The stiffened-gas caloric law E = cv T + p∞/ρ is the one that makes P = (γ − 1) ρ cv T − p∞
consistent with (∂E/∂V)_T = T (∂P/∂T)_V − P. Units: ρ g/cm³, E erg/g, P dyne/cm², T eV.
Neither gas has a reference density; tension is legal for the stiffened gas down to P = −p∞.
"""

from numba import njit

from hydro.materials.layout import IG_CV, IG_GAMMA, SG_CV, SG_GAMMA, SG_P_INF


@njit(cache=True, inline="always")
def ideal_pressure(params, rho, e):
    return (params[IG_GAMMA] - 1.0) * rho * e


@njit(cache=True, inline="always")
def ideal_sound_speed_squared(params, rho, e):
    g = params[IG_GAMMA]
    return g * (g - 1.0) * e


@njit(cache=True, inline="always")
def ideal_temperature(params, rho, e):
    return e / params[IG_CV]


@njit(cache=True, inline="always")
def ideal_energy_from_temperature(params, rho, t):
    return params[IG_CV] * t


@njit(cache=True, inline="always")
def ideal_energy_from_pressure(params, rho, p):
    return p / ((params[IG_GAMMA] - 1.0) * rho)


@njit(cache=True, inline="always")
def ideal_pressure_derivatives(params, rho, e):
    gm1 = params[IG_GAMMA] - 1.0
    return gm1 * rho * e, gm1 * e, gm1 * rho


@njit(cache=True, inline="always")
def ideal_pressure_sound_speed_squared(params, rho, e):
    return ideal_pressure(params, rho, e), ideal_sound_speed_squared(params, rho, e)


@njit(cache=True, inline="always")
def stiffened_pressure_derivatives(params, rho, e):
    g = params[SG_GAMMA]
    return (g - 1.0) * rho * e - g * params[SG_P_INF], (g - 1.0) * e, (g - 1.0) * rho


@njit(cache=True, inline="always")
def stiffened_pressure(params, rho, e):
    g = params[SG_GAMMA]
    return (g - 1.0) * rho * e - g * params[SG_P_INF]


@njit(cache=True, inline="always")
def stiffened_sound_speed_squared(params, rho, e):
    g = params[SG_GAMMA]
    p = (g - 1.0) * rho * e - g * params[SG_P_INF]
    return g * (p + params[SG_P_INF]) / rho


@njit(cache=True, inline="always")
def stiffened_temperature(params, rho, e):
    return (e - params[SG_P_INF] / rho) / params[SG_CV]


@njit(cache=True, inline="always")
def stiffened_energy_from_temperature(params, rho, t):
    return params[SG_CV] * t + params[SG_P_INF] / rho


@njit(cache=True, inline="always")
def stiffened_energy_from_pressure(params, rho, p):
    g = params[SG_GAMMA]
    return (p + g * params[SG_P_INF]) / ((g - 1.0) * rho)


@njit(cache=True, inline="always")
def stiffened_pressure_sound_speed_squared(params, rho, e):
    return stiffened_pressure(params, rho, e), stiffened_sound_speed_squared(params, rho, e)
