"""Continuity check of the map parameter → density field.

Inference treats a run as a function of the material parameters. `sensitivity(scene,
parameter)` runs the scene once as given and once per relative step h with the parameter
multiplied by 1 + h, and reports, per output time, the RMS and the largest change of one
material's partial density f_m ρ_m (g/cm³) over the grid, and the ratio of the responses of
successive steps. For a continuous, piecewise-smooth map the response is linear in h, so
steps a factor 1000 apart give ratios near 1000; a decision in the step that flips (a
threshold, a clip, an iteration exit) shows as a response that does not shrink with h, i.e.
a ratio far below it.
"""

from __future__ import annotations

import tomllib
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from hydro.scene import Scene, load_scene, scene_from_document
from hydro.scene.overrides import apply_overrides

#: Where the short names of a material's parameters live (the flyer plate's nine and cv).
PARAMETER_TABLE = {
    "rho0": "eos", "cs": "eos", "s": "eos", "gamma0": "eos", "cv": "eos",
    "rho_p": "porosity", "pe": "porosity", "ps": "porosity", "n": "porosity", "ce": "porosity",
}


@dataclass(frozen=True)
class Sensitivity:
    """Responses of one material's partial density to relative parameter steps.

    `rms[i, t]`, `max[i, t]` (g/cm³): RMS and largest |Δ(f ρ)| over the cells for step
    `rel_steps[i]` at output time `times[t]` (s); `ratio[i, t]` = rms[i + 1, t] / rms[i, t]
    (the response of the next larger step over this one's; NaN where this one is zero);
    `cells[i, t]`: how many cells changed by more than `cell_threshold`."""

    parameter: str
    key: str
    value: float
    rel_steps: tuple[float, ...]
    times: tuple[float, ...]
    rms: np.ndarray
    max: np.ndarray
    ratio: np.ndarray
    cells: np.ndarray
    cell_threshold: float

    def table(self) -> str:
        """A markdown table: one row per (time, step)."""
        lines = ["| t (µs) | rel. step | RMS Δρ (g/cm³) | max Δρ | cells > "
                 f"{self.cell_threshold:g} | ratio to next step |", "|---|---|---|---|---|---|"]
        for t, time in enumerate(self.times):
            for i, h in enumerate(self.rel_steps):
                ratio = f"{self.ratio[i, t]:.4g}" if i < len(self.rel_steps) - 1 else ""
                lines.append(f"| {time * 1e6:g} | {h:g} | {self.rms[i, t]:.3g} | "
                             f"{self.max[i, t]:.3g} | {int(self.cells[i, t])} | {ratio} |")
        return "\n".join(lines)


def parameter_key(scene: Scene, parameter: str, material: str = "aluminum") -> str:
    """The dotted scene key of `parameter`: a short name (`gamma0`, `ps`, …) of `material`'s
    EoS or porosity table, or a dotted key (`materials.steel.eos.cs`) as it is."""
    if "." in parameter:
        return parameter
    if parameter not in PARAMETER_TABLE:
        raise ValueError(f"parameter {parameter!r}: a dotted scene key or one of "
                         f"{', '.join(PARAMETER_TABLE)}")
    return f"materials.{material}.{PARAMETER_TABLE[parameter]}.{parameter}"


def _lookup(document: dict[str, Any], key: str) -> float:
    node: Any = document
    for part in key.split("."):
        if isinstance(node, list):  # regions / gauges by name, as `apply_overrides` does
            node = next(item for item in node if item.get("name") == part)
        else:
            node = node[part]
    return float(node)


def perturbed(scene: Scene, key: str, factor: float) -> Scene:
    """`scene` with the value at dotted `key` multiplied by `factor`."""
    document = tomllib.loads(scene.toml)
    value = _lookup(document, key)
    return scene_from_document(apply_overrides(document, {key: value * factor}), scene.name)


def partial_density(scene: Scene, material: str) -> np.ndarray:
    """f_m ρ_m (g/cm³) of `material` at the scene's output times, (time, z, r)."""
    from hydro.run import run

    ds = run(scene)
    return np.asarray(ds["partial_density"].sel(material=material).transpose("time", "z", "r"))


def sensitivity(scene: Scene | str, parameter: str,
                rel_steps: Sequence[float] = (1e-9, 1e-6, 1e-3),
                times: Sequence[float] | None = None, material: str = "aluminum",
                cell_threshold: float = 1e-6) -> Sensitivity:
    """Response of `material`'s partial density to `parameter` × (1 + h) for each h.

    `scene` a `Scene` or a built-in name/TOML path; `parameter` a short name of `material`'s
    EoS/porosity parameters or any dotted scene key; `times` (s) the output times (default
    the scene's). Runs the scene 1 + len(rel_steps) times."""
    if isinstance(scene, str):
        scene = load_scene(scene)
    if times is not None:
        document = apply_overrides(tomllib.loads(scene.toml),
                                   {"time.outputs": list(times), "time.end": max(times)})
        scene = scene_from_document(document, scene.name)
    key = parameter_key(scene, parameter, material)
    base = partial_density(scene, material)
    steps = tuple(float(h) for h in rel_steps)
    nt = base.shape[0]
    rms, big, cells = (np.zeros((len(steps), nt)) for _ in range(3))
    for i, h in enumerate(steps):
        delta = partial_density(perturbed(scene, key, 1.0 + h), material) - base
        rms[i] = np.sqrt(np.mean(delta ** 2, axis=(1, 2)))
        big[i] = np.abs(delta).max(axis=(1, 2))
        cells[i] = (np.abs(delta) > cell_threshold).sum(axis=(1, 2))
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.full_like(rms, np.nan)
        ratio[:-1] = np.where(rms[:-1] > 0.0, rms[1:] / rms[:-1], np.nan)
    value = _lookup(tomllib.loads(scene.toml), key)
    return Sensitivity(parameter, key, value, steps, tuple(scene.time.outputs), rms, big, ratio,
                       cells, cell_threshold)


@dataclass(frozen=True)
class NonlinearRegion:
    """Where the response is not linear in the step, per output time.

    `mask[t]` (z, r): cells whose response to the small step differs from (small/large) × the
    response to the large step by more than `tolerance` of the latter (and by more than
    `floor` g/cm³); `cell_share[t]`, `volume_share[t]`: their share of the cells and of the
    volume (r-weighted in cylindrical geometry); `extent[t]`: (r_min, r_max, z_min, z_max) of
    the masked cell centres (cm; NaN where none); `rms_outside[t]` (g/cm³) and
    `ratio_outside[t]`: the small step's RMS response over the grid with the region's cells
    set to zero, and the large step's over it (≈ large/small where linear)."""

    times: tuple[float, ...]
    mask: np.ndarray
    cell_share: np.ndarray
    volume_share: np.ndarray
    extent: np.ndarray
    rms_outside: np.ndarray
    ratio_outside: np.ndarray


def nonlinear_region(scene: Scene, parameter: str, small: float = 1e-9, large: float = 1e-6,
                     material: str = "aluminum", tolerance: float = 0.1,
                     floor: float = 1e-10) -> NonlinearRegion:
    """The cells where `material`'s partial density does not respond linearly to `parameter`
    (three runs: as given, × (1 + small), × (1 + large)) at the scene's output times."""
    key = parameter_key(scene, parameter, material)
    base = partial_density(scene, material)
    d_small = partial_density(perturbed(scene, key, 1.0 + small), material) - base
    d_large = partial_density(perturbed(scene, key, 1.0 + large), material) - base
    linear = d_large * (small / large)
    mask = np.abs(d_small - linear) > np.maximum(tolerance * np.abs(linear), floor)
    grid = scene.grid
    r = grid.r[0] + (np.arange(grid.nr) + 0.5) * grid.dr
    z = grid.z[0] + (np.arange(grid.nz) + 0.5) * grid.dz
    weight = np.broadcast_to(r if grid.geometry == "cylindrical" else np.ones_like(r),
                             (grid.nz, grid.nr))
    nt = base.shape[0]
    cell_share, volume_share, rms_out, ratio_out = (np.zeros(nt) for _ in range(4))
    extent = np.full((nt, 4), np.nan)
    for t in range(nt):
        m = mask[t]
        cell_share[t] = m.mean()
        volume_share[t] = (weight * m).sum() / weight.sum()
        if m.any():
            kk, jj = np.nonzero(m)
            extent[t] = r[jj].min(), r[jj].max(), z[kk].min(), z[kk].max()
        rms_out[t] = np.sqrt(np.mean(np.where(m, 0.0, d_small[t]) ** 2))
        rms_large = np.sqrt(np.mean(np.where(m, 0.0, d_large[t]) ** 2))
        ratio_out[t] = rms_large / rms_out[t] if rms_out[t] > 0.0 else np.nan
    return NonlinearRegion(tuple(scene.time.outputs), mask, cell_share, volume_share, extent,
                           rms_out, ratio_out)
