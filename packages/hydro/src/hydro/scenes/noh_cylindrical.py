"""The `noh_cylindrical` scene's time-dependent inflow: the exact pre-shock state at r_max.

Ahead of the shock, cylindrical Noh is a pressureless flow converging on the axis at the
constant speed u0, so its density grows as ρ0 (1 + u0 t/r) (continuity with ∂(rρ)/∂t =
u0 ∂(rρ)/∂r; `hydro.exact.Noh`). A constant inflow state would feed gas of density ρ0 instead and
start a density deficit at r_max that runs inward at u0: harmless to the shock until it catches
up, but not the Noh problem. The profile samples the exact solution at the ghost cells, with ρ0
and u0 read from the scene's inflow state, so the scene may be refined or enlarged freely.
"""

from __future__ import annotations

import numpy as np

from hydro.exact.noh import Noh
from hydro.scene import Scene, SceneError
from hydro.solver.boundaries.inflow import InflowProfile


def _check(scene: Scene) -> None:
    state = scene.boundaries.r_max.inflow
    if scene.grid.geometry != "cylindrical":
        raise SceneError("grid.geometry", scene.grid.geometry, "noh_cylindrical is cylindrical")
    if state is None:
        raise SceneError("boundaries.r_max", scene.boundaries.r_max.kind,
                         "noh_cylindrical needs the inflow of the pre-shock state at r_max")
    if not state.velocity_r < 0.0:
        raise SceneError("boundaries.r_max.velocity_r", state.velocity_r,
                         "the Noh inflow must move toward the axis (negative)")
    if state.pressure != 0.0 or state.velocity_z != 0.0:
        raise SceneError("boundaries.r_max", (state.pressure, state.velocity_z),
                         "the Noh inflow has zero pressure and no z velocity")


def exact_solution(scene: Scene) -> Noh:
    """The exact Noh solution of `scene` (γ of its gas, ρ0 and u0 of its r_max inflow)."""
    state = scene.boundaries.r_max.inflow
    gamma = scene.materials[state.material].eos.gamma
    return Noh(geometry="cylindrical", gamma=gamma, u0=-state.velocity_r, rho0=state.density)


def inflow_profiles(scene: Scene) -> dict[str, InflowProfile]:
    """{"r_max": the exact pre-shock state at time t} for the solver's inflow side.

    Raises `SceneError` if an override has made the scene something other than a Noh problem.
    """
    _check(scene)
    noh = exact_solution(scene)

    def profile(t: float, r: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, ...]:
        r, z = np.broadcast_arrays(np.asarray(r, dtype=float), np.asarray(z, dtype=float))
        if t <= 0.0:
            rho, u = np.full(r.shape, noh.rho0), np.full(r.shape, -noh.u0)
            p = np.zeros(r.shape)
        else:
            exact = noh.sample(r.ravel(), t)
            rho, u, p = (a.reshape(r.shape) for a in (exact.rho, exact.u, exact.p))
        return rho, p, u, np.zeros(r.shape)

    return {"r_max": profile}
