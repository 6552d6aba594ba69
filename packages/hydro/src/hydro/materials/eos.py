"""EoS dispatch: Numba point functions `(model_id, params, ...)` for the solver, and array maps.

`model_id` is one of `layout.IDEAL_GAS`, `layout.STIFFENED_GAS`, `layout.MIE_GRUNEISEN`,
`layout.TABULATED`; `params` the model's packed float64 array (`layout.EOS_NPARAM` long, from
`pack()`; a table's is longer). The table's functions (`tabulated`) are called, not inlined,
and only a table's id reaches them: a scene without a table never runs them.
Units: ρ g/cm³, E specific internal energy erg/g, P dyne/cm², T eV, c² cm²/s².
An unknown model id returns NaN (kernels cannot raise); the parameter classes never produce one.

The `*_array` functions broadcast NumPy arrays through the same point functions (tests, plots).
"""

import numpy as np
from numba import njit

from hydro.materials import gases
from hydro.materials import mie_gruneisen as mg
from hydro.materials import tabulated as tab
from hydro.materials.layout import IDEAL_GAS, MIE_GRUNEISEN, STIFFENED_GAS, TABULATED


@njit(cache=True, inline="always")
def pressure(model_id, params, rho, e):
    """P(ρ, E), dyne/cm²."""
    if model_id == MIE_GRUNEISEN:
        return mg.pressure(params, rho, e)
    if model_id == IDEAL_GAS:
        return gases.ideal_pressure(params, rho, e)
    if model_id == STIFFENED_GAS:
        return gases.stiffened_pressure(params, rho, e)
    if model_id == TABULATED:
        return tab.pressure(params, rho, e)
    return np.nan


@njit(cache=True, inline="always")
def sound_speed_squared(model_id, params, rho, e):
    """c² = ∂P/∂ρ|_E + (P/ρ²) ∂P/∂E|_ρ, cm²/s² (may be ≤ 0 in strong tension; not clamped)."""
    if model_id == MIE_GRUNEISEN:
        return mg.sound_speed_squared(params, rho, e)
    if model_id == IDEAL_GAS:
        return gases.ideal_sound_speed_squared(params, rho, e)
    if model_id == STIFFENED_GAS:
        return gases.stiffened_sound_speed_squared(params, rho, e)
    if model_id == TABULATED:
        return tab.sound_speed_squared(params, rho, e)
    return np.nan


@njit(cache=True, inline="always")
def pressure_derivatives(model_id, params, rho, e):
    """(P, ∂P/∂ρ|_E, ∂P/∂E|_ρ): dyne/cm², cm²/s², g/cm³ (c² = ∂P/∂ρ + P/ρ² ∂P/∂E)."""
    if model_id == MIE_GRUNEISEN:
        return mg.pressure_derivatives(params, rho, e)
    if model_id == IDEAL_GAS:
        return gases.ideal_pressure_derivatives(params, rho, e)
    if model_id == STIFFENED_GAS:
        return gases.stiffened_pressure_derivatives(params, rho, e)
    if model_id == TABULATED:
        return tab.pressure_derivatives(params, rho, e)
    return np.nan, np.nan, np.nan


@njit(cache=True, inline="always")
def temperature(model_id, params, rho, e):
    """T(ρ, E), eV."""
    if model_id == MIE_GRUNEISEN:
        return mg.temperature(params, rho, e)
    if model_id == IDEAL_GAS:
        return gases.ideal_temperature(params, rho, e)
    if model_id == STIFFENED_GAS:
        return gases.stiffened_temperature(params, rho, e)
    if model_id == TABULATED:
        return tab.temperature(params, rho, e)
    return np.nan


@njit(cache=True, inline="always")
def energy_from_temperature(model_id, params, rho, t):
    """E(ρ, T), erg/g."""
    if model_id == MIE_GRUNEISEN:
        return mg.energy_from_temperature(params, rho, t)
    if model_id == IDEAL_GAS:
        return gases.ideal_energy_from_temperature(params, rho, t)
    if model_id == STIFFENED_GAS:
        return gases.stiffened_energy_from_temperature(params, rho, t)
    if model_id == TABULATED:
        return tab.energy_from_temperature(params, rho, t)
    return np.nan


@njit(cache=True, inline="always")
def energy_from_pressure(model_id, params, rho, p):
    """E(ρ, P), erg/g: the energy that gives pressure P at density ρ (all three are linear in E)."""
    if model_id == MIE_GRUNEISEN:
        return mg.energy_from_pressure(params, rho, p)
    if model_id == IDEAL_GAS:
        return gases.ideal_energy_from_pressure(params, rho, p)
    if model_id == STIFFENED_GAS:
        return gases.stiffened_energy_from_pressure(params, rho, p)
    if model_id == TABULATED:
        return tab.energy_from_pressure(params, rho, p)
    return np.nan


# ---- array maps ------------------------------------------------------------------------------

_PRESSURE = 0
_SOUND_SPEED_SQUARED = 1
_TEMPERATURE = 2
_ENERGY_FROM_TEMPERATURE = 3
_ENERGY_FROM_PRESSURE = 4


@njit(cache=True, inline="always")
def _map(which, model_id, params, rho, x, out):
    for i in range(rho.size):
        if which == _PRESSURE:
            out[i] = pressure(model_id, params, rho[i], x[i])
        elif which == _SOUND_SPEED_SQUARED:
            out[i] = sound_speed_squared(model_id, params, rho[i], x[i])
        elif which == _TEMPERATURE:
            out[i] = temperature(model_id, params, rho[i], x[i])
        elif which == _ENERGY_FROM_TEMPERATURE:
            out[i] = energy_from_temperature(model_id, params, rho[i], x[i])
        else:
            out[i] = energy_from_pressure(model_id, params, rho[i], x[i])


def _broadcast(which: int, model_id: int, params: np.ndarray, rho, x) -> np.ndarray | float:
    r, v = np.broadcast_arrays(np.asarray(rho, dtype=np.float64), np.asarray(x, dtype=np.float64))
    out = np.empty(r.shape, dtype=np.float64)
    _map(which, model_id, params, np.ascontiguousarray(r).ravel(), np.ascontiguousarray(v).ravel(),
         out.reshape(-1))
    return float(out) if out.ndim == 0 else out


def pressure_array(model_id: int, params: np.ndarray, rho, e) -> np.ndarray | float:
    """P(ρ, E) broadcast over arrays, dyne/cm²."""
    return _broadcast(_PRESSURE, model_id, params, rho, e)


def sound_speed_squared_array(model_id: int, params: np.ndarray, rho, e) -> np.ndarray | float:
    """c²(ρ, E) broadcast over arrays, cm²/s²."""
    return _broadcast(_SOUND_SPEED_SQUARED, model_id, params, rho, e)


def temperature_array(model_id: int, params: np.ndarray, rho, e) -> np.ndarray | float:
    """T(ρ, E) broadcast over arrays, eV."""
    return _broadcast(_TEMPERATURE, model_id, params, rho, e)


def energy_from_temperature_array(model_id: int, params: np.ndarray, rho, t) -> np.ndarray | float:
    """E(ρ, T) broadcast over arrays, erg/g."""
    return _broadcast(_ENERGY_FROM_TEMPERATURE, model_id, params, rho, t)


def energy_from_pressure_array(model_id: int, params: np.ndarray, rho, p) -> np.ndarray | float:
    """E(ρ, P) broadcast over arrays, erg/g."""
    return _broadcast(_ENERGY_FROM_PRESSURE, model_id, params, rho, p)
