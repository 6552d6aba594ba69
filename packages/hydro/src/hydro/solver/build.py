"""Which solver a scene gets: the single-material core, or the multi-material one.

A scene whose regions use one material without porosity or strength and cover the grid runs
`single.SingleMaterialSimulation`, which has no interface code at all; anything else (several
materials, void, a P–α porous material, whose α only the multi-material state carries, a
material with von Mises strength, whose deviator lives beside it in `strength`, or a material
whose scene sets a finite `tension_limit`, whose cutoff opens void) runs
`multi.MultiMaterialSimulation`. Capabilities still missing raise `UnsupportedSceneError`.
"""

from __future__ import annotations

import math

import numpy as np

from hydro.scene import Scene, SceneError
from hydro.solver.errors import UnsupportedSceneError
from hydro.solver.grid import initial
from hydro.solver.multi import MultiMaterialSimulation
from hydro.solver.simulation import Simulation
from hydro.solver.single import SingleMaterialSimulation
from hydro.solver.support import single_material


def needs_multi_material(scene: Scene, fractions: np.ndarray | None = None) -> bool:
    """True if the regions use more than one material, a porous one, one with strength or one
    with a finite scene-set tension limit, have a `free` side, or leave any cell partly void.
    `fractions`: the scene's region fractions with void allowed, if the caller has them."""
    used = {region.material for region in scene.regions}
    if len(used) > 1 or any(scene.materials[name].porosity is not None for name in used):
        return True
    sides = scene.boundaries
    if any(side.kind == "free" for side in (sides.r_min, sides.r_max, sides.z_min, sides.z_max)):
        return True  # void comes in where the material recedes from a free side
    if any(scene.materials[name].strength is not None for name in used):
        return True  # the deviatoric stress lives beside the per-material state (`strength`)
    limits = [scene.materials[name].tension_limit for name in used]
    if any(p_min is not None and math.isfinite(p_min) for p_min in limits):
        return True  # a scene-set tension cutoff opens void, which only `multi` carries
    if fractions is None:
        fractions = initial.region_fractions(scene, allow_void=True)
    void = 1.0 - fractions.sum(axis=0)
    return bool(void.max() > initial.VOID_TOLERANCE)


def check_multi_material(scene: Scene) -> None:
    """Raise for what the multi-material solver cannot run yet (inflow)."""
    for side in ("r_min", "r_max", "z_min", "z_max"):
        kind = getattr(scene.boundaries, side).kind
        if kind == "inflow":
            raise UnsupportedSceneError("inflow boundary with several materials or void",
                                        f"boundaries.{side}")
        across = scene.grid.nr if side.startswith("r") else scene.grid.nz
        if kind in ("outflow", "free") and across < 2:
            raise SceneError(f"boundaries.{side}", kind,
                             f"needs at least 2 cells across the grid (grid.n{side[0]} = 1)")


def build_simulation(scene: Scene) -> Simulation:
    """The simulation object for `scene`: single-material where it can be, else multi. The
    region fractions are computed once, here, and handed to the variant chosen."""
    fractions = initial.region_fractions(scene, allow_void=True)
    if needs_multi_material(scene, fractions):
        check_multi_material(scene)
        return MultiMaterialSimulation(scene, fractions=fractions)
    return SingleMaterialSimulation(scene, single_material(scene), fractions=fractions)
