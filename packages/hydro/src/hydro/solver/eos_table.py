"""Pressure and sound speed of the cells of a tabulated material (`hydro.materials.tabulated`).

Per cell: T from Ẽ(ρ, T) = E (bracketed Newton on the interpolant), then P = ρ² F̃_ρ and
c² = ∂P/∂ρ|_E + (P/ρ²) ∂P/∂E|_ρ from the same F̃; c² < 0 → c = 0. Outside the table P and c
are NaN; the state check then reports the cell, and `hydro.materials.tabulated_eos.explain`
names the material, the variable and the value.
"""

import math

from numba import njit

from hydro.materials import tabulated as tab
from hydro.solver.layout import NG


@njit(cache=True, error_model="numpy")
def table_update(params, density, energy, pressure, soundspeed, nr, nz):
    """P (dyne/cm²) and c (cm/s) of every interior cell from ρ (g/cm³) and E (erg/g)."""
    for i_k in range(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            rho = density[k, j]
            p, dp_drho, dp_de = tab.pressure_derivatives(params, rho, energy[k, j])
            pressure[k, j] = p
            soundspeed[k, j] = math.sqrt(max(dp_drho + p * dp_de / (rho * rho), 0.0))


@njit(cache=True, error_model="numpy")
def table_update_present(params, frac, density, energy, pressure, soundspeed, nr, nz):
    """As `table_update`, only in the interior cells where the volume fraction `frac` > 0."""
    for i_k in range(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            if frac[k, j] > 0.0:
                rho = density[k, j]
                p, dp_drho, dp_de = tab.pressure_derivatives(params, rho, energy[k, j])
                pressure[k, j] = p
                soundspeed[k, j] = math.sqrt(max(dp_drho + p * dp_de / (rho * rho), 0.0))


def table_reason(scene, frac, rho, ener, alpha, cell) -> str | None:
    """Why the interior `cell` (z index, r index) of a run failed, if a tabulated material
    present there is outside its table (`TableRangeError` text naming the material, the
    variable and the value); None otherwise. `frac`, `rho`, `ener`, `alpha`: per material
    arrays with ghost cells (`MaterialState`), or 2-D bulk arrays for one material."""
    from hydro.materials.tabulated_eos import explain

    k, j = NG + cell[0], NG + cell[1]
    names = scene.material_names
    for m, name in enumerate(names):
        material = scene.materials[name]
        if frac is None:
            reason = explain(name, material, rho[k, j], ener[k, j])
        elif frac[m, k, j] > 0.0:
            reason = explain(name, material, rho[m, k, j], ener[m, k, j], alpha[m, k, j])
        else:
            reason = None
        if reason:
            return reason
    return None
