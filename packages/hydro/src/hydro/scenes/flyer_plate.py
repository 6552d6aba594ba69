"""Defaults and helpers of the built-in `flyer_plate` scene.

Reference: the seed paper, "Learning robust parameter inference and density reconstruction in
flyer plate impact experiments", Tables "Initial geometry of the flyer plate experiment",
"Steel 4130 properties", "Aluminum 2024 property ranges" and "Parameter values used in figures".
The numbers live in `hydro/data/paper_reference.toml`; the geometry in `flyer_plate.toml`.
"""

from __future__ import annotations

import tomllib
import warnings
from collections.abc import Mapping, Sequence
from functools import cache
from importlib import resources
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from hydro.scene import Scene

#: Below this speed (cm/s) a flyer speed was most likely typed in km/s or m/s.
MIN_SPEED = 1.0e3


class FlyerSpeedWarning(UserWarning):
    """The flyer-plate scene's flyer moves away from the target, or implausibly slowly."""

#: Which table of the aluminium material each inferred parameter belongs to.
PARAMETER_TABLE = {
    "rho0": "eos",
    "cs": "eos",
    "s": "eos",
    "gamma0": "eos",
    "cv": "eos",
    "rho_p": "porosity",
    "pe": "porosity",
    "ps": "porosity",
    "n": "porosity",
    "ce": "porosity",
}

#: Units of the aluminium parameters (CGS).
PARAMETER_UNITS = {
    "rho0": "g/cm^3",
    "rho_p": "g/cm^3",
    "cs": "cm/s",
    "s": "1",
    "gamma0": "1",
    "cv": "erg/(g eV)",
    "ps": "dyne/cm^2",
    "pe": "dyne/cm^2",
    "ce": "cm/s",
    "n": "1",
}


@cache
def paper_reference() -> dict[str, Any]:
    """The paper's numbers used by this scene (velocities, aluminium box, figure parameters)."""
    text = (
        resources.files("hydro.data").joinpath("paper_reference.toml").read_text(encoding="utf-8")
    )
    return tomllib.loads(text)


def inferred_parameters() -> tuple[str, ...]:
    """Names of the nine inferred aluminium parameters, in the order of the paper's tables."""
    return tuple(paper_reference()["inferred_parameters"])


def velocities() -> dict[str, float]:
    """Impact speeds (cm/s, toward z = 0) by name: low, medium, high."""
    return dict(paper_reference()["velocities"])


def parameter_box() -> dict[str, tuple[float, float]]:
    """The paper's sampling box of the aluminium parameters: name → (lo, hi)."""
    return {k: (float(v[0]), float(v[1])) for k, v in paper_reference()["al_2024_ranges"].items()}


def figure_parameters(row: str) -> dict[str, float]:
    """A row of the paper's "Parameter values used in figures" table as name → value."""
    values: Sequence[float] = paper_reference()["figure_parameters"][row]
    return dict(zip(inferred_parameters(), values, strict=True))


def speed(velocity: str | float) -> float:
    """An impact speed in cm/s from a name (`low`, `medium`, `high`) or a number."""
    if isinstance(velocity, str):
        table = velocities()
        if velocity not in table:
            raise ValueError(
                f"velocity = {velocity!r}: must be one of {', '.join(table)} or a speed in cm/s"
            )
        return float(table[velocity])
    return float(velocity)


def overrides(
    velocity: str | float = "high", aluminum: Mapping[str, float] | None = None
) -> dict[str, float]:
    """Dotted-key overrides for `load_scene("flyer_plate", ...)`: flyer speed, aluminium values.

    `velocity` is a speed toward the target (a name or cm/s); the flyer's `velocity_z` is minus it.
    """
    result: dict[str, float] = {"regions.flyer.velocity_z": -speed(velocity)}
    for name, value in (aluminum or {}).items():
        if name not in PARAMETER_TABLE:
            raise ValueError(
                f"aluminium parameter {name!r} unknown (known: {', '.join(PARAMETER_TABLE)})"
            )
        result[f"materials.aluminum.{PARAMETER_TABLE[name]}.{name}"] = value
    return result


def speed_problem(scene: Scene) -> str | None:
    """Why the flyer's `velocity_z` looks wrong (moving away, or below 1e3 cm/s), or None.

    The target is the region `sample`; the flyer approaches it when `velocity_z` points from
    the flyer toward it. Scenes without both regions are not judged.
    """
    names = {region.name: region for region in scene.regions}
    if "flyer" not in names or "sample" not in names:
        return None
    flyer, sample = names["flyer"], names["sample"]
    toward = -1.0 if sum(flyer.z) > sum(sample.z) else 1.0
    v = flyer.velocity_z
    key = f"regions.flyer.velocity_z = {v:g}"
    if v * toward <= 0.0:
        return (f"{key} cm/s moves the flyer away from the target (region 'sample'); toward "
                f"it is {'negative' if toward < 0 else 'positive'}, e.g. {toward * 5e5:g}")
    if abs(v) < MIN_SPEED:
        return (f"{key} cm/s: a speed below 1e3 cm/s (10 m/s); speeds are in cm/s "
                "(5 km/s is 5e5), was it typed in km/s?")
    return None


def warn_speed(scene: Scene) -> None:
    """Warn (`FlyerSpeedWarning`, naming the key) when `speed_problem` finds one."""
    problem = speed_problem(scene)
    if problem:
        warnings.warn(problem, FlyerSpeedWarning, stacklevel=3)


def planar_column(nz: int = 122, velocity: str | float = "high",
                  aluminum: Mapping[str, float] | None = None, porosity: bool = False,
                  strength: bool = False, tension: bool = False) -> dict[str, Any]:
    """The flyer-plate scene cut to one planar column along the axis, as a scene document.

    One cell across (r in [0, 0.1] cm, reflecting sides), `nz` cells along z; no case wall; the
    flyer, the void gap, the sample and the case bottom as in the scene. By default without
    the steel's strength, the aluminium's porosity and any tension cutoff (the multi-material
    core only: the void gap closing at impact); `porosity`, `strength`, `tension` keep them.
    `velocity`, `aluminum` as in `overrides`. Build the scene with
    `hydro.scene.scene_from_document(planar_column(...))`.
    """
    from hydro.scene.overrides import apply_overrides
    from hydro.scenes import builtin_scene_text

    document = tomllib.loads(builtin_scene_text("flyer_plate"))
    document = apply_overrides(document, overrides(velocity, aluminum))
    document["name"] = "flyer_plate_column"
    document["grid"].update(nr=1, nz=nz, r=[0.0, 0.1], geometry="planar")
    document["regions"] = [dict(region, r=[0.0, 1.0]) for region in document["regions"]
                           if region["name"] != "case_wall"]
    document["boundaries"].update(r_min="reflect", r_max="reflect")
    document.pop("gauges", None)
    steel, aluminium = document["materials"]["steel"], document["materials"]["aluminum"]
    if not strength:
        steel.pop("strength", None)
    if not porosity:
        aluminium.pop("porosity", None)
    if not tension:
        steel["tension_limit"] = aluminium["tension_limit"] = "none"
    return document
