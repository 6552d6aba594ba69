"""Whether a tabulated material (`hydro.materials.tabulated`) has left its table.

`check_tables`, called by the end-of-step check of a scene with a table, stops the run where
a tabulated material is present outside its table, naming the material, the variable and the
value. (Its P and c are the common EoS loop's, `eos_update`; beyond the table they follow the
table's continuations.)
"""

import numpy as np
from numba import njit

from hydro.materials import tabulated as tab
from hydro.solver.grid.layout import NG

#: A tabulated material outside its table stops the run where its volume fraction is at least
#: this (`hydro.materials.tabulated`, "Continuations"): the traces of a material that the
#: interface leaves in mixed cells (fractions ~1e-11) may sit anywhere on the continuations
#: without stopping it. The check never changes a result; it only ends the run.
FRAC_CHECK = 1.0e-3


@njit(cache=True, error_model="numpy")
def first_outside(params, frac, rho, ener, alpha, porous, f_min, nr, nz, out_cell):
    """Whether an interior cell holds the material (f ≥ `f_min`) at a state (αρ, E) outside
    its table (`tabulated.inside`; α = 1 unless `porous`); its (z, r) index into out_cell."""
    for i_k in range(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            if not frac[k, j] >= f_min:
                continue
            a = alpha[k, j] if porous else 1.0
            if not tab.inside(params, a * rho[k, j], ener[k, j]):
                out_cell[0] = i_k
                out_cell[1] = i_j
                return True
    return False


def check_tables(scene, steps: int, time: float, frac, rho, ener, alpha) -> None:
    """Raise `SolverError` (naming the cell, the material, the variable and the value) if a
    tabulated material of `scene` is present outside its table. `frac`, `rho`, `ener`,
    `alpha`: per-material arrays with ghost cells (`MaterialState`; `frac` and `alpha` None
    for a one-material run, whose bulk arrays are then `rho` and `ener`)."""
    from hydro.materials.tabulated_eos import TabulatedEos, explain
    from hydro.solver.errors import SolverError

    cell = np.zeros(2, dtype=np.int64)
    for m, name in enumerate(scene.material_names):
        material = scene.materials[name]
        if not isinstance(material.eos, TabulatedEos):
            continue
        one = frac is None
        r = rho if one else rho[m]
        e = ener if one else ener[m]
        f = np.ones_like(r) if one else frac[m]
        a = f if one else alpha[m]
        nz, nr = r.shape[0] - 2 * NG, r.shape[1] - 2 * NG
        if first_outside(material.eos.packed, f, r, e, a, not one, FRAC_CHECK, nr, nz, cell):
            k, j = NG + int(cell[0]), NG + int(cell[1])
            state_alpha = 1.0 if one else float(a[k, j])
            reason = explain(name, material, float(r[k, j]), float(e[k, j]), state_alpha)
            raise SolverError(steps, time, (int(cell[0]), int(cell[1])),
                              reason or f"material {name!r} outside its table")
