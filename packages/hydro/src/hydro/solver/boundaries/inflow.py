"""Inflow sides: the prescribed state written into the ghost layers, constant or time dependent.

A side of kind ``inflow`` holds a prescribed state outside the grid. Once per step, before any
halo call, `Inflow.apply` writes it into both time levels of the ghost cells beyond the side
(ρ, E from the EoS at the prescribed P, P, c; artificial viscosity q = 0) and into the ghost
nodes and the boundary node (u_r, u_z); the halo kernels then leave those ghosts alone
(`hydro.solver.boundaries.halo`). The remap takes its inflowing mass, energy and momentum from them,
so what enters is counted in the boundary history like any other flux (`diagnostics`).

The state is given by a *profile*, ``profile(t, r, z) -> (ρ, P, u_r, u_z)`` (s, cm → g/cm³,
dyne/cm², cm/s; arrays broadcast over r, z). Densities and pressures are evaluated at each
ghost cell's centre; the velocity at the boundary node's position and held across the ghost
layers (so every node on and beyond the side moves as the boundary itself). A scene's TOML
gives a constant state (`constant_profile`); a flow that is steady only in the frame of the
solution, like the convergent pre-shock flow of cylindrical Noh (ρ = ρ0 (1 + u0 t/r)), needs a
time-dependent one. A built-in scene provides it through its module: `hydro.scenes.<name>`
defining ``inflow_profiles(scene) -> {side: profile}`` (see `hydro.scenes.noh_cylindrical`);
`SingleMaterialSimulation(..., inflow=...)` overrides the lookup.

The state is evaluated at the start of each step (t^n). The time step also sees the ghost
cells' crossing times, so an inflow faster than the gas inside cannot sweep more than a cell.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping

import numpy as np

from hydro.materials.eos import energy_from_pressure_array, sound_speed_squared_array
from hydro.scene import InflowState, Scene
from hydro.solver.grid.layout import NG, R_MAX, R_MIN, TINY, Z_MAX, Z_MIN
from hydro.solver.grid.mesh import Mesh
from hydro.solver.grid.state import State

#: profile(t s, r cm, z cm) -> (density g/cm³, pressure dyne/cm², velocity_r, velocity_z cm/s)
InflowProfile = Callable[[float, np.ndarray, np.ndarray],
                         tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]

SIDES = {"r_min": R_MIN, "r_max": R_MAX, "z_min": Z_MIN, "z_max": Z_MAX}


def constant_profile(state: InflowState) -> InflowProfile:
    """The scene's constant prescribed state as a profile."""

    def profile(t: float, r: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, ...]:
        shape = np.broadcast(r, z).shape
        return (np.full(shape, state.density), np.full(shape, state.pressure),
                np.full(shape, state.velocity_r), np.full(shape, state.velocity_z))

    return profile


def builtin_profiles(scene: Scene) -> dict[str, InflowProfile]:
    """Time-dependent profiles a built-in scene's module supplies (empty if none)."""
    from hydro.scenes import builtin_scenes

    if scene.name not in builtin_scenes():
        return {}
    try:
        module = importlib.import_module(f"hydro.scenes.{scene.name}")
    except ModuleNotFoundError:
        return {}
    hook = getattr(module, "inflow_profiles", None)
    return dict(hook(scene)) if hook is not None else {}


class _Side:
    """Ghost-cell and node index boxes of one inflow side, with their coordinates (cm)."""

    def __init__(self, side: int, mesh: Mesh) -> None:
        nr, nz = mesh.nr, mesh.nz
        ncz, ncr = mesh.volume.shape
        r_node = mesh.r_cell - 0.5 * mesh.dr
        r_node = np.append(r_node, r_node[-1] + mesh.dr)
        z_node = mesh.z_cell - 0.5 * mesh.dz
        z_node = np.append(z_node, z_node[-1] + mesh.dz)
        rows, cols = slice(0, ncz), slice(0, ncr)
        node_rows, node_cols = slice(0, ncz + 1), slice(0, ncr + 1)
        if side in (R_MIN, R_MAX):
            cols = slice(0, NG) if side == R_MIN else slice(NG + nr, ncr)
            node_cols = slice(0, NG + 1) if side == R_MIN else slice(NG + nr, ncr + 1)
            boundary = r_node[NG] if side == R_MIN else r_node[NG + nr]
            self.node_r, self.node_z = np.full(node_cols.stop - node_cols.start, boundary), z_node
            self.width = mesh.dr
        else:
            rows = slice(0, NG) if side == Z_MIN else slice(NG + nz, ncz)
            node_rows = slice(0, NG + 1) if side == Z_MIN else slice(NG + nz, ncz + 1)
            boundary = z_node[NG] if side == Z_MIN else z_node[NG + nz]
            self.node_r, self.node_z = r_node, np.full(node_rows.stop - node_rows.start, boundary)
            self.width = mesh.dz
        self.cells = (rows, cols)
        self.nodes = (node_rows, node_cols)
        self.cell_r = np.abs(mesh.r_cell[cols])[None, :]
        self.cell_z = mesh.z_cell[rows][:, None]
        self.node_r, self.node_z = self.node_r[None, :], self.node_z[:, None]
        self.normal_r = side in (R_MIN, R_MAX)


class Inflow:
    """The prescribed states of a scene's inflow sides, written into a `State`'s ghosts."""

    def __init__(self, scene: Scene, mesh: Mesh,
                 profiles: Mapping[str, InflowProfile] | None = None) -> None:
        b = scene.boundaries
        has_inflow = any(getattr(b, name).kind == "inflow" for name in SIDES)
        if profiles is not None:
            chosen = dict(profiles)
        else:
            chosen = builtin_profiles(scene) if has_inflow else {}
        self.sides: list[tuple[_Side, InflowProfile, int, np.ndarray]] = []
        for name, index in SIDES.items():
            boundary = getattr(b, name)
            if boundary.kind != "inflow":
                if name in chosen:
                    raise ValueError(f"inflow profile given for boundaries.{name}, which is "
                                     f"{boundary.kind!r}, not 'inflow'")
                continue
            material = scene.materials[boundary.inflow.material]
            profile = chosen.get(name, constant_profile(boundary.inflow))
            self.sides.append((_Side(index, mesh), profile, material.eos_id,
                               np.ascontiguousarray(material.eos_params)))
        self.crossing_time = np.inf

    def apply(self, state: State, t: float) -> None:
        """Write the state at time `t` (s) into the ghosts of both time levels of `state`."""
        self.crossing_time = np.inf
        for side, profile, eos_id, params in self.sides:
            rho, p, _, _ = (np.asarray(a, dtype=float) for a in
                            profile(t, side.cell_r, side.cell_z))
            _, _, ur, uz = (np.asarray(a, dtype=float) for a in
                            profile(t, side.node_r, side.node_z))
            shape = np.broadcast(side.cell_r, side.cell_z).shape
            rho, p = np.broadcast_to(rho, shape), np.broadcast_to(p, shape)
            e = np.asarray(energy_from_pressure_array(eos_id, params, rho, p), dtype=float)
            c = np.sqrt(np.maximum(sound_speed_squared_array(eos_id, params, rho, e), 0.0))
            cells, nodes = side.cells, side.nodes
            for a, value in ((state.density0, rho), (state.density1, rho),
                             (state.energy0, e), (state.energy1, e), (state.pressure, p),
                             (state.soundspeed, c), (state.viscosity, 0.0),
                             (state.visc_r, 0.0), (state.visc_z, 0.0)):
                a[cells] = value
            for a, value in ((state.vel_r0, ur), (state.vel_r1, ur), (state.vel_z0, uz),
                             (state.vel_z1, uz)):
                a[nodes] = value
            normal = np.abs(ur if side.normal_r else uz)
            speed = max(c.max(), normal.max())  # as `timestep.cell_times`
            self.crossing_time = min(self.crossing_time, side.width / max(speed, TINY))
