"""EoS dispatch: Numba point functions `(model_id, params, ...)` for the solver, and array maps.

`model_id` is one of `layout.IDEAL_GAS`, `layout.STIFFENED_GAS`, `layout.MIE_GRUNEISEN`,
`layout.TABULATED`; `params` the model's packed float64 array (`layout.EOS_NPARAM` long, from
`pack()`; a table's is longer). Every model provides the same point functions under the same
names (`MODELS`), and one dispatch, `_dispatch`, builds each function of this module from
them: adding a model is one entry in `MODELS` and one branch in `_dispatch`. The table's
functions (`tabulated`) are called, not inlined, and only a table's id reaches them: a scene
without a table never runs them.
Units: ρ g/cm³, E specific internal energy erg/g, P dyne/cm², T eV, c² cm²/s².
An unknown model id returns NaN (kernels cannot raise); the parameter classes never produce one.

The `*_array` functions broadcast NumPy arrays through the same point functions (tests, plots).
"""

from types import SimpleNamespace

import numpy as np
from numba import njit

from hydro.materials import gases
from hydro.materials import mie_gruneisen as mg
from hydro.materials import tabulated as tab
from hydro.materials.layout import IDEAL_GAS, MIE_GRUNEISEN, STIFFENED_GAS, TABULATED

#: The point functions every EoS model provides, each `(params, rho, x)` with x = E (erg/g),
#: except T (eV) for `energy_from_temperature` and P (dyne/cm²) for `energy_from_pressure`.
#: `pressure_sound_speed_squared` is (P, c²) in one evaluation, the solver's cell update.
POINT_FUNCTIONS = ("pressure", "sound_speed_squared", "pressure_derivatives",
                   "pressure_sound_speed_squared", "temperature", "energy_from_temperature",
                   "energy_from_pressure")


def _gas(prefix: str) -> SimpleNamespace:
    return SimpleNamespace(**{name: getattr(gases, f"{prefix}_{name}")
                              for name in POINT_FUNCTIONS})


#: Each model id's point functions (module or namespace with the names of `POINT_FUNCTIONS`).
MODELS = {
    MIE_GRUNEISEN: mg,
    IDEAL_GAS: _gas("ideal"),
    STIFFENED_GAS: _gas("stiffened"),
    TABULATED: tab,
}


def _dispatch(name: str, unknown):
    """The point function `name(model_id, params, rho, x)`: the model's own, chosen by id in
    the order of the most used first; `unknown` (NaN, or a tuple of NaN) for any other id."""
    mie, ideal, stiffened, table = (getattr(MODELS[i], name) for i in
                                    (MIE_GRUNEISEN, IDEAL_GAS, STIFFENED_GAS, TABULATED))

    @njit(cache=True, inline="always")
    def point(model_id, params, rho, x):
        if model_id == MIE_GRUNEISEN:
            return mie(params, rho, x)
        if model_id == IDEAL_GAS:
            return ideal(params, rho, x)
        if model_id == STIFFENED_GAS:
            return stiffened(params, rho, x)
        if model_id == TABULATED:
            return table(params, rho, x)
        return unknown

    return point


_NAN3 = (np.nan, np.nan, np.nan)

#: P(ρ, E), dyne/cm².
pressure = _dispatch("pressure", np.nan)
#: c² = ∂P/∂ρ|_E + (P/ρ²) ∂P/∂E|_ρ, cm²/s² (may be ≤ 0 in strong tension; not clamped).
sound_speed_squared = _dispatch("sound_speed_squared", np.nan)
#: (P, ∂P/∂ρ|_E, ∂P/∂E|_ρ): dyne/cm², cm²/s², g/cm³ (c² = ∂P/∂ρ + P/ρ² ∂P/∂E).
pressure_derivatives = _dispatch("pressure_derivatives", _NAN3)
#: (P, c²) of one evaluation: dyne/cm², cm²/s² (c² not clamped).
pressure_sound_speed_squared = _dispatch("pressure_sound_speed_squared", (np.nan, np.nan))
#: T(ρ, E), eV.
temperature = _dispatch("temperature", np.nan)
#: E(ρ, T), erg/g.
energy_from_temperature = _dispatch("energy_from_temperature", np.nan)
#: E(ρ, P), erg/g: the energy that gives pressure P at density ρ (linear in E but the table).
energy_from_pressure = _dispatch("energy_from_pressure", np.nan)


# ---- array maps ------------------------------------------------------------------------------

def _array_map(point, what: str):
    """`point` broadcast over NumPy arrays of ρ and x (one compiled loop per point function)."""

    @njit(cache=True)
    def each(model_id, params, rho, x, out):
        for i in range(rho.size):
            out[i] = point(model_id, params, rho[i], x[i])

    def broadcast(model_id: int, params: np.ndarray, rho, x) -> np.ndarray | float:
        r, v = np.broadcast_arrays(np.asarray(rho, dtype=np.float64),
                                   np.asarray(x, dtype=np.float64))
        out = np.empty(r.shape, dtype=np.float64)
        each(model_id, params, np.ascontiguousarray(r).ravel(), np.ascontiguousarray(v).ravel(),
             out.reshape(-1))
        return float(out) if out.ndim == 0 else out

    broadcast.__doc__ = f"{what} broadcast over arrays."
    return broadcast


pressure_array = _array_map(pressure, "P(ρ, E), dyne/cm²,")
sound_speed_squared_array = _array_map(sound_speed_squared, "c²(ρ, E), cm²/s²,")
temperature_array = _array_map(temperature, "T(ρ, E), eV,")
energy_from_temperature_array = _array_map(energy_from_temperature, "E(ρ, T), erg/g,")
energy_from_pressure_array = _array_map(energy_from_pressure, "E(ρ, P), erg/g,")
