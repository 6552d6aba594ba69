"""The solver state: named arrays of one time level, plus the scratch arrays of one step.

Single-material for now. The multi-material extension (docs/solver.md) adds, per cell and per
material m, arrays shaped ``(n_materials, nz + 2 NG, nr + 2 NG)``: volume fraction, density,
specific internal energy, distension α, and ``(n_materials, N_STRESS, ...)`` deviatoric stress.
The bulk arrays below then become the mixture values the Lagrangian step already uses
(ρ = Σ f_m ρ_m, E = Σ f_m ρ_m E_m / ρ, P from the mixed-cell closure), so the kernels of this
package keep their signatures.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from hydro.solver.grid.alloc import zeros
from hydro.solver.grid.mesh import Mesh


@dataclass
class State:
    """Arrays of the staggered grid (layout in `hydro.solver.grid.layout`); CGS units.

    Cell-centred: ``density0/1`` (g/cm³; 0 at the start of a step, 1 after the Lagrangian step
    and during the remap), ``energy0/1`` (specific internal energy, erg/g), ``pressure``
    (dyne/cm²), ``soundspeed`` (cm/s), ``viscosity`` (artificial viscous pressure, dyne/cm²;
    ``visc_r``, ``visc_z`` its uniaxial parts, `viscosity.directional_viscosity`),
    ``pre_vol``/``post_vol`` (cm³, a remap sweep's volumes), ``share`` (the z-share offset σ of
    the cell's mass between its node rows, `remap.contact`; 0 on the single-material path)
    and ``share_new`` (its next value, scratch). Node-centred: ``vel_r0/1``,
    ``vel_z0/1`` (cm/s), ``node_mass_pre/post`` (g), ``node_flux`` (g), ``ke_flux`` and
    ``ke_lost`` (erg: kinetic energy through the dual faces, and lost by the remap). Face-centred:
    ``vol_flux_r/z`` (cm³ swept in one step), ``mass_flux_r/z`` (g), ``energy_flux_r/z`` (erg),
    ``mom_flux`` (g cm/s through the dual faces of one sweep). Interior only, (nz, nr):
    ``cell_time`` (s, each cell's CFL crossing time).
    """

    density0: np.ndarray
    density1: np.ndarray
    energy0: np.ndarray
    energy1: np.ndarray
    pressure: np.ndarray
    soundspeed: np.ndarray
    viscosity: np.ndarray
    visc_r: np.ndarray
    visc_z: np.ndarray
    pre_vol: np.ndarray
    post_vol: np.ndarray
    share: np.ndarray
    share_new: np.ndarray
    vel_r0: np.ndarray
    vel_z0: np.ndarray
    vel_r1: np.ndarray
    vel_z1: np.ndarray
    node_mass_pre: np.ndarray
    node_mass_post: np.ndarray
    node_flux: np.ndarray
    mom_flux: np.ndarray
    ke_flux: np.ndarray
    ke_lost: np.ndarray
    vol_flux_r: np.ndarray
    vol_flux_z: np.ndarray
    mass_flux_r: np.ndarray
    mass_flux_z: np.ndarray
    energy_flux_r: np.ndarray
    energy_flux_z: np.ndarray
    cell_time: np.ndarray


_CELL = ("density0", "density1", "energy0", "energy1", "pressure", "soundspeed", "viscosity",
         "visc_r", "visc_z", "pre_vol", "post_vol", "share", "share_new")
_NODE = ("vel_r0", "vel_z0", "vel_r1", "vel_z1", "node_mass_pre", "node_mass_post",
         "node_flux", "mom_flux", "ke_flux", "ke_lost")
_FACE_R = ("vol_flux_r", "mass_flux_r", "energy_flux_r")
_FACE_Z = ("vol_flux_z", "mass_flux_z", "energy_flux_z")


def allocate(mesh: Mesh) -> State:
    """A zeroed `State` for `mesh`."""
    ncz, ncr = mesh.volume.shape
    shapes = {}
    shapes.update(dict.fromkeys(_CELL, (ncz, ncr)))
    shapes.update(dict.fromkeys(_NODE, (ncz + 1, ncr + 1)))
    shapes.update(dict.fromkeys(_FACE_R, (ncz, ncr + 1)))
    shapes.update(dict.fromkeys(_FACE_Z, (ncz + 1, ncr)))
    shapes["cell_time"] = (mesh.nz, mesh.nr)
    assert set(shapes) == {f.name for f in fields(State)}
    return State(**zeros(shapes))  # staggered page offsets: no 4 KiB aliasing (`alloc`)
