"""Pressure and sound speed of the cells of one material from their density and specific energy.

One cell loop, written once (`_eos_loop`) and compiled once per EoS model with that model's
(P, c²) point function (`hydro.materials.eos.MODELS`): the model is fixed inside each compiled
loop, so no cell tests the model id and the ideal-gas loop of a one-material run vectorises
(a per-cell dispatch made that loop 10× slower, measured). `eos_update` picks the model's loop
by its id. c² < 0 (strong tension) gives c = 0. An unknown model id gives NaN, which the state
check reports.
"""

import math
import types

import numpy as np
from numba import prange

from hydro.materials import eos
from hydro.solver.grid.layout import NG
from hydro.solver.threads import row_kernel


def _eos_loop(params, frac, density, energy, pressure, soundspeed, nr, nz):
    """P, c in the interior cells where `frac` > 0, or in every one with `frac` None (compiled
    apart: that loop has no test at all). `pressure_sound_speed_squared` is the model's, bound
    by `_instantiate`."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            if frac is None or frac[k, j] > 0.0:
                p, c2 = pressure_sound_speed_squared(params, density[k, j],  # noqa: F821
                                                     energy[k, j])
                pressure[k, j] = p
                soundspeed[k, j] = math.sqrt(max(c2, 0.0))


def _instantiate(model_id: int, model) -> object:
    """`_eos_loop` with the model's point function as its global, under a name of its own (so
    that each model's compiled loop has its own Numba cache file; a closure would not be
    cached across processes)."""
    name = f"eos_loop_{model_id}"
    env = {**globals(), "pressure_sound_speed_squared": model.pressure_sound_speed_squared}
    loop = types.FunctionType(_eos_loop.__code__, env, name)
    loop.__qualname__ = name
    loop.__doc__ = _eos_loop.__doc__
    return row_kernel(loop)


_LOOPS = {model_id: _instantiate(model_id, model) for model_id, model in eos.MODELS.items()}


def eos_update(eos_id: int, eos_params: np.ndarray, frac: np.ndarray | None,
               density: np.ndarray, energy: np.ndarray, pressure: np.ndarray,
               soundspeed: np.ndarray, nr: int, nz: int) -> None:
    """P (dyne/cm²) and c (cm/s) of one material from ρ (g/cm³) and E (erg/g) in the interior
    cells where its volume fraction `frac` is positive (elsewhere P and c are left as they
    are); `frac` None: every interior cell (a one-material run)."""
    loop = _LOOPS.get(int(eos_id))
    if loop is None:
        pressure[:, :] = np.nan
        soundspeed[:, :] = np.nan
        return
    loop(eos_params, frac, density, energy, pressure, soundspeed, nr, nz)
