"""What every run shares: one Lagrange-remap step as a list of phases, and advance-to-time.

`Simulation` holds the mesh, the bulk state, the sides and the step controls; its `step` is
the phases of docs/solver.md "One time step" in order. The phases that differ between one
material and several (`_lagrange_start`, `_pdv`, `_accelerate`, `_sweep`, `_check`) are each
variant's: `single.SingleMaterialSimulation` and `multi.MultiMaterialSimulation`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hydro.scene import Scene
from hydro.solver import diagnostics as diag
from hydro.solver.boundaries import halo as bnd
from hydro.solver.boundaries import side_fluxes as sides
from hydro.solver.boundaries.inflow import Inflow, InflowProfile
from hydro.solver.errors import SolverError
from hydro.solver.grid import layout as L
from hydro.solver.grid.mesh import Mesh, build_mesh
from hydro.solver.grid.state import State, allocate
from hydro.solver.lagrange.timestep import DT_FLOOR_FRACTION, DT_RISE, cell_times
from hydro.solver.lagrange.viscosity import Q_LINEAR, Q_QUADRATIC, directional_viscosity
from hydro.solver.remap.remap import volume_fluxes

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


def node_average(vel: np.ndarray, nodes: tuple) -> np.ndarray:
    """The mean of a node field over each interior cell's four corners, (nz, nr)."""
    n = vel[nodes]
    return 0.25 * (n[:-1, :-1] + n[:-1, 1:] + n[1:, :-1] + n[1:, 1:])


class Simulation:
    """A Lagrange-remap run of `scene` on its fixed grid (CGS units): the common part.

    Build one with `build.build_simulation`, which picks the variant."""

    def __init__(self, scene: Scene, kinetic_energy_fix: bool,
                 inflow: dict[str, InflowProfile] | None = None) -> None:
        """Mesh, state, sides, step controls and statistics; the variant fills the state."""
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

    # ---- one step -------------------------------------------------------------------------
    def step(self, t_target: float) -> float:
        """Advance one step, not past `t_target` (s); returns the step taken (s). The phases
        of docs/solver.md "One time step", each a method."""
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

    def _halo_start(self) -> None:
        """The inflow sides' state and the ghost layers of the start state."""
        s, nr, nz, bc = self.state, self.mesh.nr, self.mesh.nz, self.bc
        self.inflow.apply(s, self.stats.time)
        bnd.halo_cells(s.density0, nr, nz, bc)
        bnd.halo_cells(s.energy0, nr, nz, bc)
        bnd.halo_nodes(s.vel_r0, nr, nz, bc, -1.0, 1.0, self.free_nodes)
        bnd.halo_nodes(s.vel_z0, nr, nz, bc, 1.0, -1.0, self.free_nodes)

    def _viscosity(self) -> None:
        """Artificial viscosity of the start state (`viscosity`), with its halo."""
        s, nr, nz, bc = self.state, self.mesh.nr, self.mesh.nz, self.bc
        directional_viscosity(s.vel_r0, s.vel_z0, s.density0, s.soundspeed, s.viscosity,
                              s.visc_r, s.visc_z, Q_QUADRATIC, Q_LINEAR, nr, nz)
        for q in (s.viscosity, s.visc_r, s.visc_z):
            bnd.halo_cells(q, nr, nz, bc)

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

    def _lagrange_start(self) -> None:
        """What the Lagrangian phase needs besides the start state (nothing by default)."""

    def _pdv(self, dt: float, predictor: bool) -> None:
        """PdV work: the predictor over dt/2, then the EoS at the half step; the corrector."""
        raise NotImplementedError

    def _accelerate(self, dt: float) -> None:
        """u^{n+1} of the nodes, then the node halo."""
        raise NotImplementedError

    def _fluxes(self, dt: float) -> None:
        """Face volume fluxes of the step (`remap.volume_fluxes`) and the work and impulse of
        the sides (`side_fluxes`)."""
        s, m = self.state, self.mesh
        volume_fluxes(dt, m.area_r, m.area_z, s.vel_r0, s.vel_z0, s.vel_r1, s.vel_z1,
                      s.vol_flux_r, s.vol_flux_z)
        sides.boundary_forces_directional(dt, s.pressure, s.visc_r, s.visc_z, s.vol_flux_r,
                                         s.vol_flux_z, m.volume, m.area_r, m.area_z, m.dr,
                                         self.free_nodes, m.nr, m.nz, self.stats.boundary)

    def _sweep(self, along_r: bool, first: bool) -> None:
        """One remap sweep: cells, then both node velocity components."""
        raise NotImplementedError

    def _remap_velocities(self, mass_flux, n_along, halo_faces, node_masses, advect) -> None:
        """Node velocities after a sweep (both variants): the density halo, the dual-face
        mass fluxes and node masses (`momentum.node_masses_*`), then each component advected
        (`momentum.advect_velocity_*`) with the kernels of the sweep's direction."""
        s, nr, nz, bc = self.state, self.mesh.nr, self.mesh.nz, self.bc
        bnd.halo_cells(s.density1, nr, nz, bc)
        halo_faces(mass_flux, n_along, bc)
        node_masses(mass_flux, s.density1, s.post_vol, s.share, s.share_new, s.node_flux,
                    s.node_mass_pre, s.node_mass_post, nr, nz)
        for vel in (s.vel_r1, s.vel_z1):
            advect(vel, s.node_flux, s.node_mass_pre, s.node_mass_post, s.mom_flux, s.ke_flux,
                   s.ke_lost, nr, nz, self.slope)

    def _finish(self, dt: float, dt_allowed: float) -> None:
        """Swap the time levels, count the step, and the end-of-step EoS and check."""
        self._swap_time_levels()
        self._record(dt, dt_allowed)
        self._check()

    def _swap_time_levels(self) -> None:
        s = self.state
        s.density0, s.density1 = s.density1, s.density0
        s.energy0, s.energy1 = s.energy1, s.energy0
        s.vel_r0, s.vel_r1 = s.vel_r1, s.vel_r0
        s.vel_z0, s.vel_z1 = s.vel_z1, s.vel_z0

    def _record(self, dt: float, dt_allowed: float) -> None:
        """Count the step; the rise limit and the smallest-dt statistic use the allowed step,
        so a step shortened to land on an output time neither slows the next nor shows up."""
        st = self.stats
        st.steps += 1
        st.time += dt
        st.dt_last = dt_allowed
        st.dt_min = min(st.dt_min, dt_allowed)

    def _check(self) -> None:
        """The end-of-step EoS of the new state and the check that it can go on."""
        raise NotImplementedError

    # ---- time loop and read-out ---------------------------------------------------------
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

    def totals(self) -> np.ndarray:
        """Interior mass, momentum (r, z), internal and kinetic energy (g, g cm/s, erg).

        Planar totals are per cm of depth; cylindrical ones over the full 2π.
        """
        s, m = self.state, self.mesh
        out = np.zeros(diag.N_TOTALS)
        diag.totals(s.density0, s.energy0, s.vel_r0, s.vel_z0, m.volume, s.share, m.nr, m.nz,
                    out)
        return out * self.measure

    @property
    def measure(self) -> float:
        """2π for cylindrical (volumes are per radian), 1 for planar."""
        return 2.0 * np.pi if self.mesh.geometry == L.CYLINDRICAL else 1.0

    def fields(self) -> dict[str, np.ndarray]:
        """Interior cell fields at the current time, each (nz, nr): ρ, E, P, c, u_r, u_z."""
        s, m = self.state, self.mesh
        cells, nodes = m.interior, m.interior_nodes
        return {
            "density": s.density0[cells].copy(),
            "energy": s.energy0[cells].copy(),
            "pressure": s.pressure[cells].copy(),
            "soundspeed": s.soundspeed[cells].copy(),
            "velocity_r": node_average(s.vel_r0, nodes),
            "velocity_z": node_average(s.vel_z0, nodes),
        }
