"""Von Mises strength of a multi-material run: the stress state and the calls of one step.

`build_strength(materials, mesh)` gives a `Strength` for the scene's materials that have a
`strength` table, or None when none has one — the step then calls none of this (a scene
without strength pays nothing). Arrays (float64, cell layout of `hydro.solver.grid.layout`):

* ``stress0/1`` (ns, N_STRESS, cells): the deviator s_rr, s_zz, s_θθ, s_rz (dyne/cm²) of each
  strength material, at t^n and (during the step) s^{n+½}, then s^{n+1} and the remapped value;
  zero where the material is absent;
* ``cell`` (N_STRESS, cells): the cell deviator Σ f_m s_m that pushes the nodes;
* ``rate`` (N_RATE, cells): the strain rates and spin of the current predictor or corrector;
* ``remap_scratch`` (N_STRESS + 2, cells): scratch space of the remap.

The kernels are in `strength_kernels` (Lagrangian step) and `strength_remap`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hydro.materials import Material
from hydro.materials import layout as ML
from hydro.solver.boundaries import halo as bnd
from hydro.solver.cell_physics import strength_kernels as sk
from hydro.solver.cell_physics.strength_remap import remap_stress
from hydro.solver.grid.alloc import zeros
from hydro.solver.grid.mesh import Mesh
from hydro.solver.remap.contact import scale_attached


@dataclass
class Strength:
    """Stress state and parameters of the `ns` strength materials (scene indices `mat`)."""

    mat: np.ndarray
    shear: np.ndarray
    yield_strength: np.ndarray
    stress0: np.ndarray
    stress1: np.ndarray
    cell: np.ndarray
    rate: np.ndarray
    remap_scratch: np.ndarray

    # ---- Lagrangian step --------------------------------------------------------------------
    def predictor(self, vel_r0, vel_z0, dt_half, frac0, rho0, ener1, share, mesh: Mesh,
                  bc) -> None:
        """Stress work of s^n over Δt/2 into E_m; s^{n+½} into `stress1`; the cell deviator
        Σ f_m s_m^{n+½} with its ghosts (for `forces`). Rates and cell deviator are weighed
        by the cells' attachment 1 − 2|σ| (`contact.scale_attached`, `share` = σ)."""
        m = mesh
        sk.strain_rates(vel_r0, vel_z0, vel_r0, vel_z0, m.volume, m.area_r, m.dr, m.dz,
                        self.rate, m.nr, m.nz)
        scale_attached(self.rate, share, m.nr, m.nz)
        sk.add_stress_work(dt_half, self.rate, self.stress0, frac0, rho0, self.mat, ener1, m.nr,
                           m.nz)
        sk.update_stress(dt_half, self.rate, self.stress0, self.stress0, frac0, self.mat,
                         self.shear, self.yield_strength, self.stress1, m.nr, m.nz)
        sk.cell_stress(frac0, self.stress1, self.mat, self.cell, m.nr, m.nz)
        scale_attached(self.cell, share, m.nr, m.nz)
        for c in range(sk.N_STRESS):
            self._halo(self.cell[c], c, mesh, bc)

    def forces(self, dt, density0, share, mesh: Mesh, vel_r1, vel_z1) -> None:
        """Node accelerations of the cell deviator (after the pressure and viscosity's; the
        same node masses, `share` the cells' z-share offsets)."""
        m = mesh
        sk.stress_forces(dt, density0, m.volume, share, self.cell, m.area_r, m.dr, m.dz, vel_r1,
                         vel_z1, m.nr, m.nz)

    def corrector(self, vel_r0, vel_z0, vel_r1, vel_z1, dt, frac0, rho0, ener1, share,
                  mesh: Mesh) -> None:
        """Stress work of s^{n+½} over Δt with the mean velocity (the transpose of `forces`,
        so total energy is conserved) into E_m; then s^{n+1} from s^n, rotated with s^{n+½};
        the rates weighed as in `predictor`."""
        m = mesh
        sk.strain_rates(vel_r0, vel_z0, vel_r1, vel_z1, m.volume, m.area_r, m.dr, m.dz,
                        self.rate, m.nr, m.nz)
        scale_attached(self.rate, share, m.nr, m.nz)
        sk.add_stress_work(dt, self.rate, self.stress1, frac0, rho0, self.mat, ener1, m.nr,
                           m.nz)
        sk.update_stress(dt, self.rate, self.stress0, self.stress1, frac0, self.mat, self.shear,
                         self.yield_strength, self.stress1, m.nr, m.nz)

    # ---- remap ------------------------------------------------------------------------------
    def halo(self, mesh: Mesh, bc) -> None:
        """Ghosts of every material's deviator at the current level (`stress1`)."""
        for i in range(self.mat.shape[0]):
            for c in range(sk.N_STRESS):
                self._halo(self.stress1[i, c], c, mesh, bc)

    def remap(self, along_r: bool, vol_flux, frac1, rho1, pre_vol, mflux, mesh: Mesh) -> None:
        """One sweep's stress remap; call after the material fluxes and before
        `mixed_remap.material_update` (it needs the pre-sweep f_m, ρ_m)."""
        dk, dj = (0, 1) if along_r else (1, 0)
        remap_stress(vol_flux, frac1, rho1, pre_vol, mflux, self.mat, dk, dj, self.stress1,
                     self.remap_scratch, self.yield_strength, mesh.nr, mesh.nz)

    def swap(self) -> None:
        """Exchange the time levels."""
        self.stress0, self.stress1 = self.stress1, self.stress0

    # ---- sound speed and read-out -----------------------------------------------------------
    def soundspeed(self, frac, rho, mat_c, soundspeed, mesh: Mesh) -> None:
        """Raise the cell sound speed to the longitudinal one of its strength materials."""
        sk.elastic_soundspeed(frac, rho, mat_c, self.mat, self.shear, soundspeed, mesh.nr,
                              mesh.nz)

    def deviator(self, frac0, mesh: Mesh) -> np.ndarray:
        """Cell deviator Σ f_m s_m (dyne/cm²) at t^n, (N_STRESS, nz, nr) in the order of
        `hydro.materials.layout` (S_RR, S_ZZ, S_TT, S_RZ)."""
        out = np.zeros_like(self.cell)
        sk.cell_stress(frac0, self.stress0, self.mat, out, mesh.nr, mesh.nz)
        return out[(slice(None), *mesh.interior)].copy()

    def material_deviator(self, index: int, mesh: Mesh) -> np.ndarray:
        """Deviator of scene material `index` at t^n, (N_STRESS, nz, nr); zeros if it has no
        strength."""
        hits = np.flatnonzero(self.mat == index)
        if hits.size == 0:
            return np.zeros((sk.N_STRESS, mesh.nz, mesh.nr))
        return self.stress0[(int(hits[0]), slice(None), *mesh.interior)].copy()

    @staticmethod
    def _halo(a, component, mesh: Mesh, bc) -> None:
        bnd.halo_cells(a, mesh.nr, mesh.nz, bc)
        if component == ML.S_RZ:  # the shear stress is odd under every mirror
            sk.negate_mirrored_ghosts(a, mesh.nr, mesh.nz, bc)


def build_strength(materials: list[Material], mesh: Mesh) -> Strength | None:
    """The `Strength` of the materials (scene order) that have von Mises strength, or None."""
    mat = [i for i, material in enumerate(materials) if material.strength is not None]
    if not mat:
        return None
    params = [materials[i].strength_params for i in mat]
    ncz, ncr = mesh.volume.shape
    ns = len(mat)
    arrays = zeros({"stress0": (ns, sk.N_STRESS, ncz, ncr), "stress1": (ns, sk.N_STRESS, ncz, ncr),
                    "cell": (sk.N_STRESS, ncz, ncr), "rate": (sk.N_RATE, ncz, ncr),
                    "remap_scratch": (sk.N_STRESS + 2, ncz, ncr)})
    return Strength(mat=np.array(mat, dtype=np.int64),
                    shear=np.array([p[ML.VM_SHEAR_MODULUS] for p in params]),
                    yield_strength=np.array([p[ML.VM_YIELD] for p in params]), **arrays)
