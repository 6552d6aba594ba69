"""Per-material state of a multi-material run, beside the bulk `State`.

Phases: the scene's materials in its order, indices 0 … n − 1, and the void, index n (`void`).
Arrays (float64, C-contiguous, the cell layout of `hydro.solver.grid.layout` behind a leading phase
or material axis):

* ``frac0/1`` (n + 1, ncz, ncr): volume fraction of each phase; Σ = 1, void = 1 − Σ materials;
* ``rho0/1`` (n, …): material density ρ_m = m_m / V_m (g/cm³; the reference density where the
  material is absent, so its EoS stays finite);
* ``ener0/1`` (n, …): specific internal energy E_m (erg/g; 0 where absent);
* ``mat_pressure``, ``mat_soundspeed`` (n, …): P_m, c_m from each material's EoS;
* ``line_a/b/d`` (n + 1, …): the PLIC line of each phase (`interface.reconstruct`);
* ``owner`` (ncz, ncr) int64: the material filling a cell, or `interface.ALL_VOID`/`MIXED`
  (`interface.classify`), for the pure-cell fast paths;
* ``vflux_*``, ``mflux_*``, ``eflux_*`` (n, faces): volume (cm³), mass (g) and internal energy
  (erg) of each material through the faces in one sweep;
* ``change``, ``work_change``, ``strain_r``, ``strain_z`` (cells): the Lagrangian volume
  change of each cell, the change its pressure works on (the r-faces moving with the node rows
  its material touches, `remap.contact`) and the uniaxial parts of the work
  (`mixed_lagrange.pdv_mixed`);
* ``vol_after``, ``mass_after``, ``energy_after`` (n, cells): each material's volume, mass and
  energy after a sweep's fluxes (`mixed_remap.material_update`);
* ``alpha0/1`` (n, …): distension α_m of each material (α0 of a porous material where it is
  absent, 1 for a material without porosity; only porous materials' arrays change,
  `porous_update`); ``pres_old`` (n, …): P_m at the start of the step, from which the P–α
  update integrates; ``aflux_r``, ``aflux_z`` (n, faces), ``amass_after`` (n, cells): α-mass (g)
  through the faces and in the cells in one sweep (`alpha_remap`).

The bulk arrays of `State` hold the mixture: ρ = Σ f_m ρ_m, E = Σ f_m ρ_m E_m / ρ, P = Σ f_m P_m,
c = max over present materials. α_m (and the deviatoric stress) is per unit mass of
its material, so it is fluxed like E_m (mass flux × donor value, `alpha_remap`) and advanced
with the pressure per material after the Lagrangian closure (`porous_update`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hydro.solver.grid.alloc import zeros
from hydro.solver.grid.mesh import Mesh


@dataclass
class MaterialState:
    """Per-phase arrays of one multi-material run; `n` materials, phase `n` is the void."""

    n: int
    frac0: np.ndarray
    frac1: np.ndarray
    rho0: np.ndarray
    rho1: np.ndarray
    ener0: np.ndarray
    ener1: np.ndarray
    mat_pressure: np.ndarray
    mat_soundspeed: np.ndarray
    line_a: np.ndarray
    line_b: np.ndarray
    line_d: np.ndarray
    owner: np.ndarray
    vflux_r: np.ndarray
    mflux_r: np.ndarray
    eflux_r: np.ndarray
    vflux_z: np.ndarray
    mflux_z: np.ndarray
    eflux_z: np.ndarray
    change: np.ndarray
    work_change: np.ndarray
    strain_r: np.ndarray
    strain_z: np.ndarray
    vol_after: np.ndarray
    mass_after: np.ndarray
    energy_after: np.ndarray
    alpha0: np.ndarray
    alpha1: np.ndarray
    pres_old: np.ndarray
    aflux_r: np.ndarray
    aflux_z: np.ndarray
    amass_after: np.ndarray

    @property
    def void(self) -> int:
        """Phase index of the void."""
        return self.n

    def swap(self) -> None:
        """Exchange the two time levels."""
        self.frac0, self.frac1 = self.frac1, self.frac0
        self.rho0, self.rho1 = self.rho1, self.rho0
        self.ener0, self.ener1 = self.ener1, self.ener0
        self.alpha0, self.alpha1 = self.alpha1, self.alpha0


def allocate_materials(mesh: Mesh, n: int) -> MaterialState:
    """A zeroed `MaterialState` for `n` materials on `mesh` (arrays at staggered page offsets,
    `alloc.zeros`)."""
    ncz, ncr = mesh.volume.shape
    cells, phases = (n, ncz, ncr), (n + 1, ncz, ncr)
    shapes = {
        "frac0": phases, "frac1": phases, "rho0": cells, "rho1": cells, "ener0": cells,
        "ener1": cells, "mat_pressure": cells, "mat_soundspeed": cells, "line_a": phases,
        "line_b": phases, "line_d": phases, "vflux_r": (n, ncz, ncr + 1),
        "mflux_r": (n, ncz, ncr + 1), "eflux_r": (n, ncz, ncr + 1),
        "vflux_z": (n, ncz + 1, ncr), "mflux_z": (n, ncz + 1, ncr),
        "eflux_z": (n, ncz + 1, ncr), "change": (ncz, ncr), "work_change": (ncz, ncr),
        "strain_r": (ncz, ncr),
        "strain_z": (ncz, ncr), "vol_after": cells, "mass_after": cells,
        "energy_after": cells, "alpha0": cells, "alpha1": cells, "pres_old": cells,
        "aflux_r": (n, ncz, ncr + 1), "aflux_z": (n, ncz + 1, ncr), "amass_after": cells,
    }
    return MaterialState(n=n, owner=np.zeros((ncz, ncr), dtype=np.int64), **zeros(shapes))
