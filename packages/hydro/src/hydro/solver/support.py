"""What the solver can run today; anything else raises `UnsupportedSceneError` naming it."""

from __future__ import annotations

from hydro.materials import Material
from hydro.scene import Scene, SceneError
from hydro.solver.errors import UnsupportedSceneError


def single_material(scene: Scene) -> Material:
    """The one material a supported scene's regions use; raises for what is not built yet.

    Supported: one material (any EoS, no porosity — porous scenes run on the multi-material
    path — no strength), regions covering the grid
    (no void, checked when painting), boundaries reflect, outflow, axis or inflow.
    """
    used = sorted({region.material for region in scene.regions})
    if len(used) > 1:
        raise UnsupportedSceneError(
            "multi-material cells", f"regions use {', '.join(used)}; this solver has no interfaces"
        )
    material = scene.materials[used[0]]
    if material.porosity is not None:
        # α lives in the multi-material state: `build.build_simulation` sends porous scenes
        # there, so only a direct `single.SingleMaterialSimulation` of a porous scene gets here
        raise UnsupportedSceneError(
            "P–α porosity in the single-material solver",
            f"materials.{material.name}.porosity: run it with build.build_simulation "
            "(the multi-material path carries α)",
        )
    if material.strength is not None:
        # the deviator lives beside the multi-material state: `build.build_simulation` sends
        # strength scenes there, so only a direct `single.SingleMaterialSimulation` of one gets here
        raise UnsupportedSceneError(
            "material strength in the single-material solver",
            f"materials.{material.name}.strength: run it with build.build_simulation "
            "(the multi-material path carries the deviatoric stress)",
        )
    for side in ("r_min", "r_max", "z_min", "z_max"):
        kind = getattr(scene.boundaries, side).kind
        inflow = getattr(scene.boundaries, side).inflow
        if kind == "inflow" and inflow.material not in used:
            raise UnsupportedSceneError(
                "multi-material cells",
                f"boundaries.{side}.material = {inflow.material} is not the regions' material",
            )
        across = scene.grid.nr if side.startswith("r") else scene.grid.nz
        if kind == "outflow" and across < 2:
            # the outflow boundary node copies the first interior node: there must be one
            raise SceneError(f"boundaries.{side}", kind,
                             f"needs at least 2 cells across the grid (grid.n{side[0]} = 1)")
    return material
