"""The time loop: one Lagrange-remap step as a short list of kernel calls, and advance-to-time."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hydro.materials import Material
from hydro.scene import Scene
from hydro.solver import diagnostics as diag
from hydro.solver.boundaries import halo as bnd
from hydro.solver.boundaries import side_fluxes as sides
from hydro.solver.boundaries.inflow import Inflow, InflowProfile
from hydro.solver.cell_physics.eos_table import check_tables
from hydro.solver.cell_physics.eos_update import eos_update
from hydro.solver.errors import SolverError
from hydro.solver.grid import initial
from hydro.solver.grid import layout as L
from hydro.solver.grid.mesh import Mesh, build_mesh
from hydro.solver.grid.state import State, allocate
from hydro.solver.lagrange.lagrange_directional import accelerate_directional, pdv_directional
from hydro.solver.lagrange.timestep import DT_FLOOR_FRACTION, DT_RISE, cell_times
from hydro.solver.lagrange.viscosity import Q_LINEAR, Q_QUADRATIC, directional_viscosity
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
    volume_fluxes,
)

#: a `free` side is an outflow side (ghost copies, void inflow) whose boundary nodes are
#: always free surfaces (`free_surface`): `vacuum` marks it
_BC_IDS = {"reflect": L.REFLECT, "outflow": L.OUTFLOW, "free": L.OUTFLOW, "axis": L.AXIS,
           "inflow": L.INFLOW}


@dataclass
class RunStats:
    """What a run did: steps, smallest and last CFL-allowed dt (s), and what entered the sides
    (`boundary`, slots `side_fluxes.MASS_IN` … `MOMENTUM_Z_IN`; per radian if cylindrical)."""

    steps: int = 0
    time: float = 0.0
    dt_min: float = np.inf
    dt_last: float = 0.0
    dt_first: float = 0.0
    boundary: np.ndarray = field(default_factory=lambda: np.zeros(sides.N_BOUNDARY))


class Simulation:
    """A single-material Lagrange-remap run of `scene` on its fixed grid (CGS units)."""

    def __init__(self, scene: Scene, material: Material,
                 kinetic_energy_fix: bool = KINETIC_ENERGY_FIX,
                 inflow: dict[str, InflowProfile] | None = None,
                 fractions: np.ndarray | None = None) -> None:
        """`fractions` (n_regions' materials, nz, nr): the scene's region volume fractions
        (`initial.region_fractions`) where the caller has them (`build.build_simulation`),
        else computed here."""
        self._common(scene, kinetic_energy_fix, inflow)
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

    def _common(self, scene: Scene, kinetic_energy_fix: bool,
                inflow: dict[str, InflowProfile] | None) -> None:
        """What every variant holds: mesh, state, sides, step controls and statistics."""
        self.scene = scene
        self.kinetic_energy_fix = kinetic_energy_fix
        self.mesh: Mesh = build_mesh(scene.grid)
        self.state: State = allocate(self.mesh)
        b = scene.boundaries
        self.bc = np.array([_BC_IDS[s.kind] for s in (b.r_min, b.r_max, b.z_min, b.z_max)],
                           dtype=np.int64)
        #: 1 on the sides of kind `free` (vacuum beyond, `free_surface`), 0 elsewhere
        self.vacuum = np.array([float(s.kind == "free") for s in (b.r_min, b.r_max, b.z_min,
                                                                   b.z_max)])
        self.cfl = scene.time.cfl
        #: factor on the remap's limited slopes: 1.0 van Leer, 0.0 donor cell (`[solver]`)
        self.slope = scene.solver.slope_factor
        self.max_steps = scene.time.max_steps
        self.stats = RunStats()
        self._cell = np.zeros(2, dtype=np.int64)
        #: 1 on the boundary nodes that are free surfaces this step (`free_surface`; only the
        #: multi-material path marks any), 0 elsewhere
        self.free_nodes = np.zeros_like(self.state.vel_r0)
        self.inflow = Inflow(scene, self.mesh, inflow)  # profiles: hydro.solver.boundaries.inflow

    def _halo_start(self) -> None:
        s, nr, nz, bc = self.state, self.mesh.nr, self.mesh.nz, self.bc
        self.inflow.apply(s, self.stats.time)
        bnd.halo_cells(s.density0, nr, nz, bc)
        bnd.halo_cells(s.energy0, nr, nz, bc)
        bnd.halo_nodes(s.vel_r0, nr, nz, bc, -1.0, 1.0, self.free_nodes)
        bnd.halo_nodes(s.vel_z0, nr, nz, bc, 1.0, -1.0, self.free_nodes)

    # ---- one step -------------------------------------------------------------------------
    def step(self, t_target: float) -> float:
        """Advance one step, not past `t_target` (s); returns the step taken (s). The phases
        of docs/solver.md "One time step", each a method; the multi-material variant
        (`multi`) runs the same skeleton with its own phases."""
        self._halo_start()  # P and c of the start state are current: `_check` computed them
        self._viscosity()
        dt, dt_allowed = self._timestep(t_target)
        self._lagrange_start()
        self._pdv(dt, predictor=True)
        self._accelerate(dt)
        self._pdv(dt, predictor=False)
        self._fluxes(dt)
        r_first = self.stats.steps % 2 == 0
        self._sweep(along_r=r_first, first=True)
        self._sweep(along_r=not r_first, first=False)
        self._finish(dt, dt_allowed)
        return dt

    def _lagrange_start(self) -> None:
        """What the Lagrangian phase needs besides the start state: nothing for one material
        (the multi-material variant classifies its cells and marks free-surface nodes)."""

    def _viscosity(self) -> None:
        """Artificial viscosity of the start state (`viscosity`), with its halo."""
        s, nr, nz, bc = self.state, self.mesh.nr, self.mesh.nz, self.bc
        directional_viscosity(s.vel_r0, s.vel_z0, s.density0, s.soundspeed, s.viscosity,
                              s.visc_r, s.visc_z, Q_QUADRATIC, Q_LINEAR, nr, nz)
        for q in (s.viscosity, s.visc_r, s.visc_z):
            bnd.halo_cells(q, nr, nz, bc)

    def _pdv(self, dt: float, predictor: bool) -> None:
        """PdV work (`lagrange_directional.pdv_directional`): the predictor over dt/2 with the
        start velocities, then the EoS at the half step and its halo; the corrector over dt
        with the mean of both velocities (the Lagrangian ρ¹, E¹)."""
        s, m, nr, nz = self.state, self.mesh, self.mesh.nr, self.mesh.nz
        if predictor:
            pdv_directional(s.vel_r0, s.vel_z0, s.vel_r0, s.vel_z0, 0.5 * dt, s.density0,
                            s.energy0, s.pressure, s.visc_r, s.visc_z, m.volume, m.area_r,
                            m.area_z, m.dr, s.density1, s.energy1, nr, nz)
            eos_update(self.eos_id, self.eos_params, s.density1, s.energy1, s.pressure,
                       s.soundspeed, nr, nz)
            bnd.halo_cells(s.pressure, nr, nz, self.bc)
            return
        pdv_directional(s.vel_r0, s.vel_z0, s.vel_r1, s.vel_z1, dt, s.density0, s.energy0,
                        s.pressure, s.visc_r, s.visc_z, m.volume, m.area_r, m.area_z, m.dr,
                        s.density1, s.energy1, nr, nz)

    def _accelerate(self, dt: float) -> None:
        """u^{n+1} of the nodes from the pressure and viscosity forces, then the node halo."""
        s, m, nr, nz, bc = self.state, self.mesh, self.mesh.nr, self.mesh.nz, self.bc
        accelerate_directional(dt, s.density0, m.volume, s.pressure, s.visc_r, s.visc_z,
                               m.area_r, m.area_z, m.dr, s.vel_r0, s.vel_z0, s.vel_r1, s.vel_z1,
                               nr, nz)
        bnd.halo_nodes(s.vel_r1, nr, nz, bc, -1.0, 1.0, self.free_nodes)
        bnd.halo_nodes(s.vel_z1, nr, nz, bc, 1.0, -1.0, self.free_nodes)

    def _fluxes(self, dt: float) -> None:
        """Face volume fluxes of the step (`remap.volume_fluxes`) and the work and impulse of
        the sides (`diagnostics`)."""
        s, m = self.state, self.mesh
        volume_fluxes(dt, m.area_r, m.area_z, s.vel_r0, s.vel_z0, s.vel_r1, s.vel_z1,
                      s.vol_flux_r, s.vol_flux_z)
        sides.boundary_forces_directional(dt, s.pressure, s.visc_r, s.visc_z, s.vol_flux_r,
                                         s.vol_flux_z, m.volume, m.area_r, m.area_z, m.dr,
                                         self.free_nodes, m.nr, m.nz, self.stats.boundary)

    def _finish(self, dt: float, dt_allowed: float) -> None:
        """Swap the time levels, count the step, and the end-of-step EoS and check."""
        self._swap_time_levels()
        self._record(dt, dt_allowed)
        self._check()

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

    def _remap_velocities(self, mass_flux, n_along, halo_faces, node_masses, advect) -> None:
        """Node velocities after a sweep (both variants): the density halo, the dual-face
        mass fluxes and node masses (`momentum.node_masses_*`), then each component advected
        (`momentum.advect_velocity_*`) with the kernels of the sweep's direction."""
        s, nr, nz, bc = self.state, self.mesh.nr, self.mesh.nz, self.bc
        bnd.halo_cells(s.density1, nr, nz, bc)
        halo_faces(mass_flux, n_along, bc)
        node_masses(mass_flux, s.density1, s.post_vol, s.node_flux, s.node_mass_pre,
                    s.node_mass_post, nr, nz)
        for vel in (s.vel_r1, s.vel_z1):
            advect(vel, s.node_flux, s.node_mass_pre, s.node_mass_post, s.mom_flux, s.ke_flux,
                   s.ke_lost, nr, nz, self.slope)

    def _swap_time_levels(self) -> None:
        s = self.state
        s.density0, s.density1 = s.density1, s.density0
        s.energy0, s.energy1 = s.energy1, s.energy0
        s.vel_r0, s.vel_r1 = s.vel_r1, s.vel_r0
        s.vel_z0, s.vel_z1 = s.vel_z1, s.vel_z0

    # ---- time step control and checks ---------------------------------------------------
    def _timestep(self, t_target: float) -> tuple[float, float]:
        """(step to take, step the CFL and rise limits allow) in s; the first may be shorter to
        land on `t_target`."""
        s, m, st = self.state, self.mesh, self.stats
        cell_times(s.density0, s.soundspeed, s.viscosity, s.vel_r0, s.vel_z0, m.dr, m.dz, m.nr,
                   m.nz, s.cell_time)
        dt = self.cfl * min(float(s.cell_time.min()), self.inflow.crossing_time)
        if st.steps == 0:
            st.dt_first = dt
        else:
            dt = min(dt, DT_RISE * st.dt_last)
        if not dt >= DT_FLOOR_FRACTION * st.dt_first:
            k, j = np.unravel_index(int(np.argmin(s.cell_time)), s.cell_time.shape)
            raise SolverError(st.steps, st.time, (int(k), int(j)),
                              f"time step {dt:.3e} s below the floor "
                              f"{DT_FLOOR_FRACTION:g} × first step {st.dt_first:.3e} s")
        return min(dt, t_target - st.time), dt

    def _record(self, dt: float, dt_allowed: float) -> None:
        """Count the step; the rise limit and the smallest-dt statistic use the allowed step,
        so a step shortened to land on an output time neither slows the next nor shows up."""
        st = self.stats
        st.steps += 1
        st.time += dt
        st.dt_last = dt_allowed
        st.dt_min = min(st.dt_min, dt_allowed)

    def _check(self) -> None:
        s, m, st = self.state, self.mesh, self.stats
        eos_update(self.eos_id, self.eos_params, s.density0, s.energy0, s.pressure,
                   s.soundspeed, m.nr, m.nz)
        check_tables(self.scene, st.steps, st.time, None, s.density0, s.energy0, None)
        code = diag.first_bad_cell(s.density0, s.energy0, s.pressure, s.soundspeed, s.vel_r0,
                                   s.vel_z0, m.nr, m.nz, self._cell)
        if code != diag.OK:
            raise SolverError(st.steps, st.time, (int(self._cell[0]), int(self._cell[1])),
                              diag.REASONS[code])

    def advance_to(self, t_target: float, on_step=None) -> None:
        """Step until the simulated time reaches `t_target` (s); `on_step(dt)` after each step."""
        st = self.stats
        while t_target - st.time > 1.0e-12 * max(t_target, st.dt_last):
            if st.steps >= self.max_steps:
                raise SolverError(st.steps, st.time, None,
                                  f"step limit time.max_steps = {self.max_steps} reached")
            dt = self.step(t_target)
            if on_step is not None:
                on_step(dt)
        st.time = t_target  # within round-off of it: the last step was clipped to land there

    # ---- read-out -------------------------------------------------------------------------
    def totals(self) -> np.ndarray:
        """Interior mass, momentum (r, z), internal and kinetic energy (g, g cm/s, erg).

        Planar totals are per cm of depth; cylindrical ones over the full 2π.
        """
        s, m = self.state, self.mesh
        out = np.zeros(diag.N_TOTALS)
        diag.totals(s.density0, s.energy0, s.vel_r0, s.vel_z0, m.volume, m.nr, m.nz, out)
        return out * self.measure

    @property
    def measure(self) -> float:
        """2π for cylindrical (volumes are per radian), 1 for planar."""
        return 2.0 * np.pi if self.mesh.geometry == L.CYLINDRICAL else 1.0

    def fields(self) -> dict[str, np.ndarray]:
        """Interior cell fields at the current time, each (nz, nr): ρ, E, P, c, u_r, u_z."""
        s, m = self.state, self.mesh
        eos_update(self.eos_id, self.eos_params, s.density0, s.energy0, s.pressure,
                   s.soundspeed, m.nr, m.nz)
        cells, nodes = m.interior, m.interior_nodes

        def centred(v: np.ndarray) -> np.ndarray:
            n = v[nodes]
            return 0.25 * (n[:-1, :-1] + n[:-1, 1:] + n[1:, :-1] + n[1:, 1:])

        return {
            "density": s.density0[cells].copy(),
            "energy": s.energy0[cells].copy(),
            "pressure": s.pressure[cells].copy(),
            "soundspeed": s.soundspeed[cells].copy(),
            "velocity_r": centred(s.vel_r0),
            "velocity_z": centred(s.vel_z0),
        }
