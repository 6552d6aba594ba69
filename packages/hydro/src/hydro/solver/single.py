"""The phases of a single-material run: one material covering the grid, no interface code.

The step skeleton, time-step control and time loop are `simulation.Simulation`'s; here are
the PdV work and EoS, the acceleration, the remap sweep and the end-of-step check of one
material (`build.build_simulation` sends a scene here when it can).
"""

from __future__ import annotations

import numpy as np

from hydro.materials import Material
from hydro.scene import Scene
from hydro.solver import diagnostics as diag
from hydro.solver.boundaries import halo as bnd
from hydro.solver.boundaries import side_fluxes as sides
from hydro.solver.boundaries.inflow import InflowProfile
from hydro.solver.cell_physics.eos_update import eos_update
from hydro.solver.cell_physics.table_check import check_tables
from hydro.solver.errors import SolverError
from hydro.solver.grid import initial
from hydro.solver.lagrange.lagrange_directional import accelerate_directional, pdv_directional
from hydro.solver.remap.kinetic_energy import KINETIC_ENERGY_FIX, deposit_kinetic_energy_nonnegative
from hydro.solver.remap.momentum import (
    advect_velocity_r,
    advect_velocity_z,
    node_masses_r,
    node_masses_z,
)
from hydro.solver.remap.remap import (
    cell_fluxes_r,
    cell_fluxes_z,
    cell_update_r,
    cell_update_z,
    sweep_volumes,
)
from hydro.solver.simulation import Simulation


class SingleMaterialSimulation(Simulation):
    """A single-material Lagrange-remap run of `scene` on its fixed grid (CGS units)."""

    def __init__(self, scene: Scene, material: Material,
                 kinetic_energy_fix: bool = KINETIC_ENERGY_FIX,
                 inflow: dict[str, InflowProfile] | None = None,
                 fractions: np.ndarray | None = None) -> None:
        """`fractions` (n_regions' materials, nz, nr): the scene's region volume fractions
        (`initial.region_fractions`) where the caller has them (`build.build_simulation`),
        else computed here."""
        super().__init__(scene, kinetic_energy_fix, inflow)
        self.eos_id = material.eos_id
        self.eos_params = np.ascontiguousarray(material.eos_params)
        if fractions is None:
            fractions = initial.region_fractions(scene)
        s, m = self.state, self.mesh
        rho, e, mom_r, mom_z = initial.cell_state(scene, fractions)
        cells, nodes = m.interior, m.interior_nodes
        s.density0[cells], s.energy0[cells] = rho, e
        u, w = initial.node_velocities(rho, mom_r, mom_z, m.volume[cells])
        s.vel_r0[nodes], s.vel_z0[nodes] = u, w
        self._halo_start()
        self._check()

    def _eos(self, density: np.ndarray, energy: np.ndarray) -> None:
        s, m = self.state, self.mesh
        eos_update(self.eos_id, self.eos_params, None, density, energy, s.pressure, s.soundspeed,
                   m.nr, m.nz)

    def _pdv(self, dt: float, predictor: bool) -> None:
        """PdV work (`lagrange_directional.pdv_directional`): the predictor over dt/2 with the
        start velocities, then the EoS at the half step and its halo; the corrector over dt
        with the mean of both velocities (the Lagrangian ρ¹, E¹)."""
        s, m, nr, nz = self.state, self.mesh, self.mesh.nr, self.mesh.nz
        if predictor:
            pdv_directional(s.vel_r0, s.vel_z0, s.vel_r0, s.vel_z0, 0.5 * dt, s.density0,
                            s.energy0, s.pressure, s.visc_r, s.visc_z, m.volume, m.area_r,
                            m.area_z, m.dr, s.density1, s.energy1, nr, nz)
            self._eos(s.density1, s.energy1)
            bnd.halo_cells(s.pressure, nr, nz, self.bc)
            return
        pdv_directional(s.vel_r0, s.vel_z0, s.vel_r1, s.vel_z1, dt, s.density0, s.energy0,
                        s.pressure, s.visc_r, s.visc_z, m.volume, m.area_r, m.area_z, m.dr,
                        s.density1, s.energy1, nr, nz)

    def _accelerate(self, dt: float) -> None:
        """u^{n+1} of the nodes from the pressure and viscosity forces, then the node halo."""
        s, m, nr, nz, bc = self.state, self.mesh, self.mesh.nr, self.mesh.nz, self.bc
        accelerate_directional(dt, s.density0, m.volume, s.share, s.pressure, s.visc_r,
                               s.visc_z, m.area_r, m.area_z, m.dr, s.vel_r0, s.vel_z0, s.vel_r1,
                               s.vel_z1, nr, nz)
        bnd.halo_nodes(s.vel_r1, nr, nz, bc, -1.0, 1.0, self.free_nodes)
        bnd.halo_nodes(s.vel_z1, nr, nz, bc, 1.0, -1.0, self.free_nodes)

    def _sweep(self, along_r: bool, first: bool) -> None:
        """One remap sweep: cells (mass, energy), then both node velocity components."""
        s, m, nr, nz, bc = self.state, self.mesh, self.mesh.nr, self.mesh.nz, self.bc
        s.ke_lost[:] = 0.0
        sweep_volumes(m.volume, s.vol_flux_r, s.vol_flux_z, along_r, first, s.pre_vol,
                      s.post_vol)
        bnd.halo_cells(s.density1, nr, nz, bc)
        bnd.halo_cells(s.energy1, nr, nz, bc)
        if along_r:  # the direction's arrays and kernels, chosen once
            vol_flux, mass_flux, energy_flux, n_along = (s.vol_flux_r, s.mass_flux_r,
                                                         s.energy_flux_r, nr)
            fluxes, advected, update, halo_faces, node_masses, advect = (
                cell_fluxes_r, sides.boundary_advection_r, cell_update_r, bnd.halo_faces_r,
                node_masses_r, advect_velocity_r)
        else:
            vol_flux, mass_flux, energy_flux, n_along = (s.vol_flux_z, s.mass_flux_z,
                                                         s.energy_flux_z, nz)
            fluxes, advected, update, halo_faces, node_masses, advect = (
                cell_fluxes_z, sides.boundary_advection_z, cell_update_z, bnd.halo_faces_z,
                node_masses_z, advect_velocity_z)
        fluxes(vol_flux, s.density1, s.energy1, s.pre_vol, mass_flux, energy_flux, n_along,
               self.slope)
        advected(mass_flux, energy_flux, s.vel_r1, s.vel_z1, nr, nz, self.stats.boundary)
        update(s.density1, s.energy1, s.pre_vol, s.post_vol, mass_flux, energy_flux, nr, nz)
        self._remap_velocities(mass_flux, n_along, halo_faces, node_masses, advect)
        if self.kinetic_energy_fix:
            deposit_kinetic_energy_nonnegative(s.ke_lost, s.density1, s.post_vol, s.energy1, nr,
                                               nz)
        bnd.halo_nodes(s.vel_r1, nr, nz, bc, -1.0, 1.0, self.free_nodes)
        bnd.halo_nodes(s.vel_z1, nr, nz, bc, 1.0, -1.0, self.free_nodes)

    def _check(self) -> None:
        s, m, st = self.state, self.mesh, self.stats
        self._eos(s.density0, s.energy0)
        check_tables(self.scene, st.steps, st.time, None, s.density0, s.energy0, None)
        code = diag.first_bad_cell(s.density0, s.energy0, s.pressure, s.soundspeed, s.vel_r0,
                                   s.vel_z0, m.nr, m.nz, self._cell)
        if code != diag.OK:
            raise SolverError(st.steps, st.time, (int(self._cell[0]), int(self._cell[1])),
                              diag.REASONS[code])

    def fields(self) -> dict[str, np.ndarray]:
        """Interior cell fields at the current time, each (nz, nr): ρ, E, P, c, u_r, u_z."""
        s = self.state
        self._eos(s.density0, s.energy0)
        return super().fields()
