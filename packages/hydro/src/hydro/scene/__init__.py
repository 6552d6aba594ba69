"""Scene format: TOML documents validated into typed objects (see DESIGN "Scene TOML")."""

from hydro.scene.errors import SceneError
from hydro.scene.loader import load_scene, scene_from_document
from hydro.scene.model import (
    Boundaries,
    Boundary,
    Gauge,
    Grid,
    InflowState,
    Output,
    Region,
    Scene,
    SolverOptions,
    TimeControl,
)

__all__ = [
    "Boundaries",
    "Boundary",
    "Gauge",
    "Grid",
    "InflowState",
    "Output",
    "Region",
    "Scene",
    "SceneError",
    "SolverOptions",
    "TimeControl",
    "load_scene",
    "scene_from_document",
]
