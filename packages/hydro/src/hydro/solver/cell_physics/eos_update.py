"""Pressure and sound speed of every interior cell from its density and specific energy.

The model dispatch happens once per call, outside the cell loop, so each loop calls one
model's point functions (`hydro.materials.gases`, `hydro.materials.mie_gruneisen`) and the
ideal-gas loop vectorises. A tabulated EoS's loops live in `eos_table` (only its id reaches
them). An unknown model id gives NaN, which the state check reports.
"""

import math

import numpy as np
from numba import njit

from hydro.materials import gases
from hydro.materials import mie_gruneisen as mg
from hydro.materials.layout import IDEAL_GAS, MIE_GRUNEISEN, STIFFENED_GAS, TABULATED
from hydro.solver.cell_physics.eos_table import table_update, table_update_present
from hydro.solver.grid.layout import NG


@njit(cache=True, error_model="numpy")
def _ideal(params, density, energy, pressure, soundspeed, nr, nz):
    for i_k in range(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            rho, e = density[k, j], energy[k, j]
            pressure[k, j] = gases.ideal_pressure(params, rho, e)
            soundspeed[k, j] = math.sqrt(max(gases.ideal_sound_speed_squared(params, rho, e),
                                             0.0))


@njit(cache=True, error_model="numpy")
def _stiffened(params, density, energy, pressure, soundspeed, nr, nz):
    for i_k in range(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            rho, e = density[k, j], energy[k, j]
            pressure[k, j] = gases.stiffened_pressure(params, rho, e)
            soundspeed[k, j] = math.sqrt(max(gases.stiffened_sound_speed_squared(params, rho, e),
                                             0.0))


@njit(cache=True, error_model="numpy")
def _mie_gruneisen(params, density, energy, pressure, soundspeed, nr, nz):
    for i_k in range(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            rho, e = density[k, j], energy[k, j]
            pressure[k, j] = mg.pressure(params, rho, e)
            soundspeed[k, j] = math.sqrt(max(mg.sound_speed_squared(params, rho, e), 0.0))


@njit(cache=True, error_model="numpy")
def eos_update(eos_id, eos_params, density, energy, pressure, soundspeed, nr, nz):
    """P (dyne/cm²) and c (cm/s) of one material from ρ (g/cm³) and E (erg/g); c² < 0 → c = 0."""
    if eos_id == IDEAL_GAS:
        _ideal(eos_params, density, energy, pressure, soundspeed, nr, nz)
    elif eos_id == STIFFENED_GAS:
        _stiffened(eos_params, density, energy, pressure, soundspeed, nr, nz)
    elif eos_id == MIE_GRUNEISEN:
        _mie_gruneisen(eos_params, density, energy, pressure, soundspeed, nr, nz)
    elif eos_id == TABULATED:
        table_update(eos_params, density, energy, pressure, soundspeed, nr, nz)
    else:
        pressure[:, :] = np.nan
        soundspeed[:, :] = np.nan


@njit(cache=True, error_model="numpy")
def _ideal_present(params, frac, density, energy, pressure, soundspeed, nr, nz):
    for i_k in range(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            if frac[k, j] > 0.0:
                rho, e = density[k, j], energy[k, j]
                pressure[k, j] = gases.ideal_pressure(params, rho, e)
                soundspeed[k, j] = math.sqrt(
                    max(gases.ideal_sound_speed_squared(params, rho, e), 0.0))


@njit(cache=True, error_model="numpy")
def _stiffened_present(params, frac, density, energy, pressure, soundspeed, nr, nz):
    for i_k in range(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            if frac[k, j] > 0.0:
                rho, e = density[k, j], energy[k, j]
                pressure[k, j] = gases.stiffened_pressure(params, rho, e)
                soundspeed[k, j] = math.sqrt(
                    max(gases.stiffened_sound_speed_squared(params, rho, e), 0.0))


@njit(cache=True, error_model="numpy")
def _mie_gruneisen_present(params, frac, density, energy, pressure, soundspeed, nr, nz):
    for i_k in range(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            if frac[k, j] > 0.0:
                rho = density[k, j]
                # one evaluation of the reference curve for P and c² = P_ρ + P P_E / ρ²
                p, dp_drho, dp_de = mg.pressure_derivatives(params, rho, energy[k, j])
                pressure[k, j] = p
                soundspeed[k, j] = math.sqrt(max(dp_drho + p * dp_de / (rho * rho), 0.0))


@njit(cache=True, error_model="numpy")
def eos_update_present(eos_id, eos_params, frac, density, energy, pressure, soundspeed, nr,
                       nz):
    """As `eos_update` for one material of a multi-material run, only in the interior cells
    where its volume fraction `frac` is positive (elsewhere P and c are left as they are)."""
    if eos_id == IDEAL_GAS:
        _ideal_present(eos_params, frac, density, energy, pressure, soundspeed, nr, nz)
    elif eos_id == STIFFENED_GAS:
        _stiffened_present(eos_params, frac, density, energy, pressure, soundspeed, nr, nz)
    elif eos_id == MIE_GRUNEISEN:
        _mie_gruneisen_present(eos_params, frac, density, energy, pressure, soundspeed, nr, nz)
    elif eos_id == TABULATED:
        table_update_present(eos_params, frac, density, energy, pressure, soundspeed, nr, nz)
    else:
        pressure[:, :] = np.nan
        soundspeed[:, :] = np.nan
