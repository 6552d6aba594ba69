"""The time loop of a multi-material run (several materials and/or void in the cells).

The phases of the Lagrange-remap step of `simulation.Simulation` for several materials: the
mixed-cell closure (`mixed_lagrange`) in the predictor and corrector, each material's EoS and
the cell mixture, and in every remap sweep the PLIC reconstruction (`interface`) with
per-material fluxes and update (`mixed_remap`). The node momentum remap, the uniaxial artificial
viscosity and its node forces (`lagrange_directional`) are shared unchanged, fed with the cell
mixture.
Materials with von Mises strength carry their deviatoric stress (`strength`): updated,
worked and pushing the nodes in the predictor and corrector, remapped with their material.
P–α porous materials carry their distension α: advanced with the pressure after the
predictor and the corrector (`porous_update`), remapped with their material (`alpha_remap`).
At the end of every step a material below its tension limit opens into void (`tension`).
Outflow sides let material out but only void in (`void_inflow`); their ghost cells move
along the side what the boundary cells move (`ghost_fluxes`); where their boundary moves into
the grid it is a free surface in the Lagrangian step (`free_surface`).
Single-material scenes without void or porosity never come here (`build.build_simulation`).
"""

from __future__ import annotations

import numpy as np

from hydro.materials.tabulated_eos import stack_eos_params
from hydro.scene import Scene
from hydro.solver import diagnostics as diag
from hydro.solver.boundaries import halo as bnd
from hydro.solver.boundaries import side_fluxes as sides
from hydro.solver.boundaries.free_surface import free_surface_nodes, receding_nodes
from hydro.solver.boundaries.ghost_fluxes import outflow_ghost_fluxes_r, outflow_ghost_fluxes_z
from hydro.solver.boundaries.void_inflow import void_ghosts_r, void_ghosts_z
from hydro.solver.cell_physics.eos_update import eos_update
from hydro.solver.cell_physics.porosity_step import Porosity, build_porosity
from hydro.solver.cell_physics.strength import Strength, build_strength
from hydro.solver.cell_physics.table_check import check_tables
from hydro.solver.cell_physics.tension import tension_cutoff, tension_limits
from hydro.solver.errors import SolverError
from hydro.solver.grid import initial
from hydro.solver.grid.mixed_state import MaterialState, allocate_materials
from hydro.solver.lagrange.lagrange_directional import accelerate_directional
from hydro.solver.lagrange.mixed_lagrange import mix_cells, pdv_mixed
from hydro.solver.mixed_checks import REASONS, first_bad_cell_mixed
from hydro.solver.remap.contact import carry_shares_r, contact_shares, detach_z
from hydro.solver.remap.interface import classify, reconstruct
from hydro.solver.remap.kinetic_energy import KINETIC_ENERGY_FIX
from hydro.solver.remap.mixed_remap import (
    deposit_kinetic_energy_mixed,
    material_fluxes_r,
    material_fluxes_z,
    material_update,
)
from hydro.solver.remap.momentum import (
    advect_velocity_r,
    advect_velocity_z,
    node_masses_r,
    node_masses_z,
)
from hydro.solver.remap.remap import sweep_volumes
from hydro.solver.simulation import Simulation


class MultiMaterialSimulation(Simulation):
    """A Lagrange-remap run of `scene` with every scene material (its order) and void."""

    def __init__(self, scene: Scene, kinetic_energy_fix: bool = KINETIC_ENERGY_FIX,
                 fractions: np.ndarray | None = None) -> None:
        """`fractions`: the scene's region volume fractions with void allowed
        (`initial.region_fractions`) where the caller has them, else computed here."""
        super().__init__(scene, kinetic_energy_fix)
        names = scene.material_names
        materials = [scene.materials[name] for name in names]
        self.n = len(materials)
        self.eos_ids = np.array([mat.eos_id for mat in materials], dtype=np.int64)
        self.eos_params_all = np.ascontiguousarray(stack_eos_params(materials))
        self.ref_density = np.array([initial.reference_or_one(mat) for mat in materials])
        self.por_params_all = np.ascontiguousarray(np.stack([mat.porosity_params
                                                             for mat in materials]))
        self.alpha_ref = np.array([mat.initial_alpha for mat in materials])
        #: P–α porosity (`porosity_step`); None: the step calls none of it
        self.porosity: Porosity | None = build_porosity(self.eos_ids, self.eos_params_all,
                                                        self.por_params_all, self.alpha_ref)
        #: indices of the P–α materials (α0 > 1): only they pay for α
        self.porous = self.porosity.mat if self.porosity is not None else []
        #: tension limit P_min of each material (dyne/cm²; −inf: none), `tension`
        self.tension_limit = tension_limits(materials)
        #: material cells opened into void by the tension cutoff so far
        self.spall_cells = 0
        #: the cell deviator `free_surface_nodes` reads when there is no strength (never used)
        self._no_stress = np.zeros((4, 1, 1))
        #: the viscosity's q_z before `_detach` (dyne/cm²)
        self._visc_z_raw = np.zeros_like(self.state.visc_z)
        if fractions is None:
            fractions = initial.region_fractions(scene, allow_void=True)
        self._initial_state(materials, fractions)
        self._halo_start()
        self._check()

    # ---- set-up ---------------------------------------------------------------------------
    def _initial_state(self, materials: list, fractions: np.ndarray) -> None:
        """Per-material state, strength and node velocities of the scene's regions."""
        s, m, n = self.state, self.mesh, self.n
        self.mat: MaterialState = allocate_materials(m, n)
        #: von Mises strength (`strength`); None: the step calls none of it
        self.strength: Strength | None = build_strength(materials, m)
        ms = self.mat
        for arr in (ms.rho0, ms.rho1):
            arr[:] = self.ref_density[:, None, None]
        for arr in (ms.alpha0, ms.alpha1):
            arr[:] = self.alpha_ref[:, None, None]
        frac, rho_m, ener_m, mom_r, mom_z = initial.material_state(self.scene, fractions)
        cells, nodes = m.interior, m.interior_nodes
        every = (slice(None), *cells)
        ms.frac0[(slice(0, n), *cells)] = frac
        ms.frac0[(n, *cells)] = np.maximum(1.0 - frac.sum(axis=0), 0.0)
        self.has_void = bool(ms.frac0[(n, *cells)].max() > initial.VOID_TOLERANCE)
        ms.rho0[every], ms.ener0[every] = rho_m, ener_m
        rho = (frac * rho_m).sum(axis=0)
        u, w = initial.node_velocities(rho, mom_r, mom_z, m.volume[cells])
        s.vel_r0[nodes], s.vel_z0[nodes] = u, w
        self._mix(ms.frac0, ms.rho0, ms.ener0, s.density0, s.energy0)

    def _mix(self, frac, rho, ener, density, energy, update_alpha: bool = False) -> None:
        """Each material's EoS, then the cell mixture ρ, E, P, c (interior cells).

        Porous materials: at the current α (level 0), or with `update_alpha` the P–α update
        from the start of the step (α^n, P^n) into `alpha1`."""
        ms, m = self.mat, self.mesh
        for i in range(self.n):
            if i not in self.porous:
                eos_update(int(self.eos_ids[i]), self.eos_params_all[i], frac[i], rho[i],
                           ener[i], ms.mat_pressure[i], ms.mat_soundspeed[i], m.nr, m.nz)
        if self.porosity is not None:
            if update_alpha:
                self.porosity.update(ms, frac, rho, ener, m)
            else:
                self.porosity.eos(ms, frac, rho, ener, m)
        self._cell_mixture(frac, rho, ener, density, energy)

    def _cell_mixture(self, frac, rho, ener, density, energy) -> None:
        """The cell ρ, E, P, c from the materials' (`mix_cells`), c with the strength
        materials' elastic sound speed."""
        s, ms, m = self.state, self.mat, self.mesh
        mix_cells(frac, rho, ener, ms.mat_pressure, ms.mat_soundspeed, self.n, density, energy,
                  s.pressure, s.soundspeed, m.nr, m.nz)
        if self.strength is not None:
            self.strength.soundspeed(frac, rho, ms.mat_soundspeed, s.soundspeed, m)

    def _tension(self) -> None:
        """Open the cells where a material is below its tension limit into void (`tension`),
        then mix the cells again if any opened."""
        s, ms, m, n = self.state, self.mat, self.mesh, self.n
        opened = 0
        for i in range(n):
            if np.isfinite(self.tension_limit[i]):
                opened += tension_cutoff(int(self.eos_ids[i]), self.eos_params_all[i],
                                         self.por_params_all[i], i in self.porous,
                                         self.tension_limit[i], ms.frac0[i], ms.frac0[n],
                                         ms.rho0[i], ms.ener0[i], ms.alpha0[i],
                                         ms.mat_pressure[i], ms.mat_soundspeed[i], m.nr, m.nz)
        if opened:
            self.spall_cells += opened
            self._cell_mixture(ms.frac0, ms.rho0, ms.ener0, s.density0, s.energy0)

    # ---- the phases of one step (the skeleton is `Simulation.step`) -----------------
    def _lagrange_start(self) -> None:
        """P^n of the porous materials, the free-surface nodes of the sides and the pure /
        mixed classification, for the Lagrangian phase."""
        s, ms, m, bc = self.state, self.mat, self.mesh, self.bc
        if self.porosity is not None:
            self.porosity.start(ms)
        self._free = receding_nodes(s.vel_r0, s.vel_z0, s.density0, m.volume, bc, self.vacuum,
                                    self.free_nodes, m.nr, m.nz)
        classify(ms.frac0, self.n, ms.owner)

    def _viscosity(self) -> None:
        """The artificial viscosity of `Simulation._viscosity`, its z-part kept apart
        (`_visc_z_raw`) for the detached node rows of `_detach`."""
        s = self.state
        super()._viscosity()
        self._visc_z_raw[:] = s.visc_z
        self._detach()

    def _detach(self) -> None:
        """q_z of the cells whose material touches one node row only, with the current P
        (`contact.detach_z`), and its halo."""
        s, nr, nz, bc = self.state, self.mesh.nr, self.mesh.nz, self.bc
        detach_z(s.share, s.pressure, s.visc_r, self._visc_z_raw, s.viscosity, s.visc_z, nr,
                 nz)
        bnd.halo_cells(s.visc_z, nr, nz, bc)
        bnd.halo_cells(s.viscosity, nr, nz, bc)

    def _pdv(self, dt: float, predictor: bool) -> None:
        """PdV work of every material (`mixed_lagrange.pdv_mixed`) and the strength's: the
        predictor over dt/2 with the start velocities, then each material's EoS and the P–α
        update to the half step; the corrector over dt with the mean of both velocities,
        then α^{n+1} of the Lagrangian state (its P and c come from `_check` after the remap)."""
        s, ms, m, n = self.state, self.mat, self.mesh, self.n
        scratch = (ms.owner, ms.change, ms.work_change, ms.strain_r, ms.strain_z)
        if predictor:
            pdv_mixed(s.vel_r0, s.vel_z0, s.vel_r0, s.vel_z0, 0.5 * dt, ms.frac0, ms.rho0,
                      ms.ener0, ms.mat_pressure, ms.mat_soundspeed, s.pressure, s.visc_r,
                      s.visc_z, m.volume, m.area_r, m.area_z, m.dr, s.share, self.ref_density,
                      *scratch, ms.frac1, ms.rho1, ms.ener1, n, m.nr, m.nz)
            if self.strength is not None:  # before the EoS: its work is in E_m
                self.strength.predictor(s.vel_r0, s.vel_z0, 0.5 * dt, ms.frac0, ms.rho0,
                                        ms.ener1, s.share, m, self.bc)
            self._mix(ms.frac1, ms.rho1, ms.ener1, s.density1, s.energy1, update_alpha=True)
            bnd.halo_cells(s.pressure, m.nr, m.nz, self.bc)
            self._detach()  # with P^{n+½}
            return
        pdv_mixed(s.vel_r0, s.vel_z0, s.vel_r1, s.vel_z1, dt, ms.frac0, ms.rho0, ms.ener0,
                  ms.mat_pressure, ms.mat_soundspeed, s.pressure, s.visc_r, s.visc_z, m.volume,
                  m.area_r, m.area_z, m.dr, s.share, self.ref_density, *scratch, ms.frac1,
                  ms.rho1, ms.ener1, n, m.nr, m.nz)
        if self.strength is not None:
            self.strength.corrector(s.vel_r0, s.vel_z0, s.vel_r1, s.vel_z1, dt, ms.frac0,
                                    ms.rho0, ms.ener1, s.share, m)
        if self.porosity is not None:  # α^{n+1}; its P and c come from `_check`
            self.porosity.update(ms, ms.frac1, ms.rho1, ms.ener1, m, with_state=False)

    def _accelerate(self, dt: float) -> None:
        """u^{n+1} of the nodes: pressure and viscosity forces (`lagrange_directional`), the
        strength's, the free-surface nodes of the sides (`free_surface`), then the node halo."""
        s, m, nr, nz, bc = self.state, self.mesh, self.mesh.nr, self.mesh.nz, self.bc
        accelerate_directional(dt, s.density0, m.volume, s.share, s.pressure, s.visc_r,
                               s.visc_z, m.area_r, m.area_z, m.dr, s.vel_r0, s.vel_z0, s.vel_r1,
                               s.vel_z1, nr, nz)
        if self.strength is not None:
            self.strength.forces(dt, s.density0, s.share, m, s.vel_r1, s.vel_z1)
        if self._free:  # boundary nodes with vacuum beyond (`free_surface`)
            with_stress = self.strength is not None
            free_surface_nodes(dt, self.free_nodes, s.density0, m.volume, s.share, s.pressure,
                               s.visc_r, s.visc_z,
                               self.strength.cell if with_stress else self._no_stress,
                               with_stress, m.area_r, m.area_z, m.dr, m.dz, s.vel_r0, s.vel_z0,
                               s.vel_r1, s.vel_z1, nr, nz)
        bnd.halo_nodes(s.vel_r1, nr, nz, bc, -1.0, 1.0, self.free_nodes)
        bnd.halo_nodes(s.vel_z1, nr, nz, bc, 1.0, -1.0, self.free_nodes)

    def _swap_time_levels(self) -> None:
        """The bulk state's, the materials' and the deviator's time levels."""
        super()._swap_time_levels()
        self.mat.swap()
        if self.strength is not None:
            self.strength.swap()

    def _halo_materials(self) -> None:
        ms, nr, nz, bc = self.mat, self.mesh.nr, self.mesh.nz, self.bc
        for p in range(self.n + 1):
            bnd.halo_cells(ms.frac1[p], nr, nz, bc)
        for i in range(self.n):
            bnd.halo_cells(ms.rho1[i], nr, nz, bc)
            bnd.halo_cells(ms.ener1[i], nr, nz, bc)
        if self.porosity is not None:
            self.porosity.halo(ms, self.mesh, bc)
        if self.strength is not None:
            self.strength.halo(self.mesh, bc)

    def _sweep(self, along_r: bool, first: bool) -> None:
        """One remap sweep: PLIC, per-material cell fluxes, then both node velocities."""
        s, ms, m, nr, nz, bc, n = self.state, self.mat, self.mesh, self.mesh.nr, self.mesh.nz, \
            self.bc, self.n
        s.ke_lost[:] = 0.0
        sweep_volumes(m.volume, s.vol_flux_r, s.vol_flux_z, along_r, first, s.pre_vol,
                      s.post_vol)
        self._halo_materials()
        if along_r:  # outflow sides let only void in (`void_inflow`)
            void_ghosts_r(s.vol_flux_r, ms.frac1, n, bc, self.vacuum, nr, nz)
        else:
            void_ghosts_z(s.vol_flux_z, ms.frac1, n, bc, self.vacuum, nr, nz)
        classify(ms.frac1, n, ms.owner)
        reconstruct(ms.frac1, n + 1, ms.owner, ms.line_a, ms.line_b, ms.line_d)
        lines = (ms.line_a, ms.line_b, ms.line_d, ms.owner)
        if along_r:  # face (k, j) is the low face of cell (k, j); (dk, dj) to its high face
            vol_flux, vf, mf, ef, af = (s.vol_flux_r, ms.vflux_r, ms.mflux_r, ms.eflux_r,
                                        ms.aflux_r)
            mass_flux, energy_flux, n_along, dk, dj = s.mass_flux_r, s.energy_flux_r, nr, 0, 1
            fluxes, ghost_fluxes, advected, halo_faces, node_masses, advect = (
                material_fluxes_r, outflow_ghost_fluxes_r, sides.boundary_advection_r,
                bnd.halo_faces_r, node_masses_r, advect_velocity_r)
        else:
            vol_flux, vf, mf, ef, af = (s.vol_flux_z, ms.vflux_z, ms.mflux_z, ms.eflux_z,
                                        ms.aflux_z)
            mass_flux, energy_flux, n_along, dk, dj = s.mass_flux_z, s.energy_flux_z, nz, 1, 0
            fluxes, ghost_fluxes, advected, halo_faces, node_masses, advect = (
                material_fluxes_z, outflow_ghost_fluxes_z, sides.boundary_advection_z,
                bnd.halo_faces_z, node_masses_z, advect_velocity_z)
        fluxes(vol_flux, ms.frac1, ms.rho1, ms.ener1, s.pre_vol, *lines, n, vf, mf, ef,
               mass_flux, energy_flux, n_along, self.slope)
        ghost_fluxes(vol_flux, vf, mf, ef, mass_flux, energy_flux, n, bc, nr, nz)
        advected(mass_flux, energy_flux, s.vel_r1, s.vel_z1, nr, nz, self.stats.boundary)
        if self.porosity is not None:
            self.porosity.fluxes(along_r, ms, vol_flux, vf, mf, af, s.pre_vol, dk, dj, m,
                                 self.slope)
        if self.strength is not None:
            self.strength.remap(along_r, vol_flux, ms.frac1, ms.rho1, s.pre_vol, mf, m)
        material_update(ms.frac1, ms.rho1, ms.ener1, s.pre_vol, s.post_vol, vf, mf, ef, dk, dj,
                        n, self.ref_density, ms.vol_after, ms.mass_after, ms.energy_after,
                        s.density1, s.energy1, nr, nz)
        if self.porosity is not None:
            self.porosity.after_sweep(ms, m)
        if along_r:  # the z-share offsets: carried with the mass, or their targets (`contact`)
            carry_shares_r(mass_flux, s.density1, s.post_vol, s.share, s.share_new, nr, nz)
        else:
            for p in range(n + 1):
                bnd.halo_cells(ms.frac1[p], nr, nz, bc)
            contact_shares(ms.frac1, s.vel_z1, n, s.share_new, nr, nz)
        bnd.halo_cells(s.share_new, nr, nz, bc)
        self._remap_velocities(mass_flux, n_along, halo_faces, node_masses, advect)
        if self.kinetic_energy_fix:
            deposit_kinetic_energy_mixed(s.ke_lost, s.density1, s.post_vol, ms.frac1, ms.ener1,
                                         n, s.ke_flux, s.energy1, nr, nz)
        bnd.halo_nodes(s.vel_r1, nr, nz, bc, -1.0, 1.0, self.free_nodes)
        bnd.halo_nodes(s.vel_z1, nr, nz, bc, 1.0, -1.0, self.free_nodes)

    # ---- checks and read-out ------------------------------------------------------------
    def _check(self) -> None:
        s, ms, m, st = self.state, self.mat, self.mesh, self.stats
        self._mix(ms.frac0, ms.rho0, ms.ener0, s.density0, s.energy0)
        self._tension()
        check_tables(self.scene, st.steps, st.time, ms.frac0, ms.rho0, ms.ener0, ms.alpha0)
        code = first_bad_cell_mixed(ms.frac0, ms.rho0, ms.ener0, ms.mat_pressure,
                                    ms.mat_soundspeed, s.vel_r0, s.vel_z0, self.n, m.nr, m.nz,
                                    self._cell)
        if code != diag.OK:
            raise SolverError(st.steps, st.time, (int(self._cell[0]), int(self._cell[1])),
                              REASONS[code])

    def fields(self) -> dict[str, np.ndarray]:
        """Interior cell fields at the current time: the bulk ones of `Simulation.fields`
        plus ``volume_fraction``, ``partial_density`` and ``distension`` (α; NaN where the
        material is absent) (n, nz, nr) and ``temperature`` (eV, mass-weighted over the
        materials; NaN in all-void cells)."""
        s, ms, m = self.state, self.mat, self.mesh
        self._mix(ms.frac0, ms.rho0, ms.ener0, s.density0, s.energy0)
        bulk = super().fields()
        cells = m.interior
        every = (slice(None), *cells)
        frac = ms.frac0[(slice(0, self.n), *cells)].copy()
        rho, ener = ms.rho0[every], ms.ener0[every]
        partial = frac * rho
        heat = np.zeros(frac.shape[1:])
        alpha = ms.alpha0[every]
        for i, name in enumerate(self.scene.material_names):
            # a porous material's temperature is its solid's, at ρ_s = αρ
            t = np.asarray(self.scene.materials[name].eos.temperature(alpha[i] * rho[i],
                                                                      ener[i]))
            heat += np.where(frac[i] > 0.0, partial[i] * t, 0.0)
        with np.errstate(invalid="ignore", divide="ignore"):
            temperature = np.where(bulk["density"] > 0.0, heat / bulk["density"], np.nan)
        return {
            **bulk,
            "volume_fraction": frac,
            "partial_density": partial,
            "temperature": temperature,
            "distension": np.where(frac > 0.0, alpha, np.nan),
        }

    def material_totals(self) -> np.ndarray:
        """Mass (g) and volume (cm³) of each material in the interior, shape (2, n); per cm
        of depth (planar) or over 2π (cylindrical)."""
        ms, m = self.mat, self.mesh
        cells = m.interior
        v = m.volume[cells]
        frac = ms.frac0[(slice(0, self.n), *cells)]
        rho = ms.rho0[(slice(None), *cells)]
        return np.stack([(frac * rho * v).sum(axis=(1, 2)), (frac * v).sum(axis=(1, 2))]) \
            * self.measure
