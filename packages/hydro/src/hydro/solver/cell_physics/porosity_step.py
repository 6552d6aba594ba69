"""P–α porosity of a multi-material run: the calls of one step, as a plug-in.

`build_porosity(materials, …)` gives a `Porosity` for the scene's materials whose initial
distension α0 exceeds 1, or None when there are none — the step then calls none of this (a
scene without porosity pays nothing), as `strength.build_strength` does for strength. The
distension α of each material lives in the per-material state (`MaterialState.alpha0/1`,
with its α-mass scratch arrays); the kernels are in `porous_update` (α with the pressure, the
fixed-α EoS) and `alpha_remap` (α with its material through the remap).

Hooks, in the order the step calls them: `start` (P^n of the start state), `update` (the
consistent P–α update after the predictor, with P and c, and after the corrector, α only),
`eos` (P and c at the current α: the end-of-step check), `halo`, `fluxes` (α-mass through the
faces of a sweep, before the material update) and `after_sweep` (α from its α-mass).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hydro.solver.boundaries import halo as bnd
from hydro.solver.cell_physics.alpha_remap import (
    alpha_fluxes_r,
    alpha_fluxes_z,
    alpha_from_mass,
    alpha_mass,
)
from hydro.solver.cell_physics.porous_update import porous_eos, porous_state_update
from hydro.solver.grid.mesh import Mesh
from hydro.solver.grid.mixed_state import MaterialState


@dataclass
class Porosity:
    """The P–α materials (scene indices `mat`) and the packed parameters of every material."""

    mat: list[int]
    eos_ids: np.ndarray
    eos_params: np.ndarray
    por_params: np.ndarray
    alpha_ref: np.ndarray

    def __contains__(self, i: int) -> bool:
        return i in self.mat

    def start(self, ms: MaterialState) -> None:
        """P^n of the start state, consistent with α^n (the previous step's check)."""
        for i in self.mat:
            ms.pres_old[i][:] = ms.mat_pressure[i]

    def update(self, ms: MaterialState, frac, rho, ener, mesh: Mesh,
               with_state: bool = True) -> None:
        """α^{new} (into `alpha1`) from the new ρ_m, E_m and the start-of-step α^n, P^n, and
        with `with_state` their P_m, c_m (`porous_update.porous_state_update`)."""
        for i in self.mat:
            porous_state_update(int(self.eos_ids[i]), self.eos_params[i], self.por_params[i],
                                  frac[i], rho[i], ener[i], ms.alpha0[i], ms.pres_old[i],
                                  ms.alpha1[i], ms.mat_pressure[i], ms.mat_soundspeed[i],
                                  mesh.nr, mesh.nz, with_state)

    def eos(self, ms: MaterialState, frac, rho, ener, mesh: Mesh) -> None:
        """P_m, c_m at the current α (level 0; `porous_update.porous_eos`)."""
        for i in self.mat:
            porous_eos(int(self.eos_ids[i]), self.eos_params[i], self.por_params[i],
                               frac[i], rho[i], ener[i], ms.alpha0[i], ms.mat_pressure[i],
                               ms.mat_soundspeed[i], mesh.nr, mesh.nz)

    def halo(self, ms: MaterialState, mesh: Mesh, bc) -> None:
        """Ghost cells of α (level 1) for the sweep."""
        for i in self.mat:
            bnd.halo_cells(ms.alpha1[i], mesh.nr, mesh.nz, bc)

    def fluxes(self, along_r: bool, ms: MaterialState, vol_flux, vf, mf, af, pre_vol, dk, dj,
               mesh: Mesh, slope: float) -> None:
        """α-mass through the faces of a sweep and each cell's α-mass after it
        (`alpha_remap`); call before `mixed_remap.material_update` changes f and ρ."""
        alpha_fluxes = alpha_fluxes_r if along_r else alpha_fluxes_z
        for i in self.mat:
            alpha_fluxes(vol_flux, vf[i], mf[i], ms.alpha1[i], ms.rho1[i], ms.frac1[i],
                         pre_vol, af[i], mesh.nr, mesh.nz, slope)
            alpha_mass(ms.frac1[i], ms.rho1[i], ms.alpha1[i], pre_vol, af[i], dk, dj,
                       ms.amass_after[i], mesh.nr, mesh.nz)

    def after_sweep(self, ms: MaterialState, mesh: Mesh) -> None:
        """α from its α-mass and the material's mass after a sweep."""
        for i in self.mat:
            alpha_from_mass(ms.amass_after[i], ms.mass_after[i], self.alpha_ref[i], ms.alpha1[i],
                            mesh.nr, mesh.nz)


def build_porosity(eos_ids: np.ndarray, eos_params: np.ndarray, por_params: np.ndarray,
                   alpha_ref: np.ndarray) -> Porosity | None:
    """The `Porosity` of the materials whose initial distension `alpha_ref` exceeds 1, or None
    when no material is porous. Arrays: one row per material, in the scene's order."""
    porous = [i for i in range(len(alpha_ref)) if alpha_ref[i] > 1.0]
    if not porous:
        return None
    return Porosity(porous, eos_ids, eos_params, por_params, alpha_ref)
