"""hydro: an open Eulerian Lagrange-remap hydrocode for flyer-plate impacts on porous materials.

Units are CGS throughout (cm, g, s, dyne/cm², erg), temperature in eV.

Public API: `load_scene(name_or_path, overrides)` → `Scene`; `run(scene, progress=False)` →
`xarray.Dataset` (DESIGN's output schema); `SceneError` for invalid input; material models in
`hydro.materials`; exact solutions in `hydro.exact`; built-in scenes listed by
`hydro.scenes.builtin_scenes()`; `sensitivity(scene, parameter, rel_steps, times)` checks that
the density field responds continuously to a parameter (`hydro.sensitivity`).
"""

from hydro.run import run
from hydro.scene import Scene, SceneError, load_scene
from hydro.sensitivity import sensitivity

__version__ = "0.1.0"

__all__ = ["Scene", "SceneError", "__version__", "load_scene", "run", "sensitivity"]
