"""Typed, validated scene objects. Built by `hydro.scene.loader.load_scene`; CGS units, T in eV."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from hydro.materials import Material

Geometry = Literal["cylindrical", "planar"]
BoundaryKind = Literal["axis", "reflect", "outflow", "free", "inflow"]

BOUNDARY_SIDES = ("r_min", "r_max", "z_min", "z_max")
BOUNDARY_KINDS = ("axis", "reflect", "outflow", "free", "inflow")
OPTIONAL_FIELDS = (
    "volume_fraction",
    "pressure",
    "velocity_r",
    "velocity_z",
    "distension",
    "temperature",
)
ALWAYS_WRITTEN_FIELDS = ("density", "partial_density")

#: Initial temperature of every material unless a region says otherwise: 298 K in eV.
ROOM_TEMPERATURE_EV = 0.025693


@dataclass(frozen=True)
class Grid:
    """Uniform cells on [r0, r1] × [z0, z1] (cm); r is the symmetry axis at r = 0 if cylindrical."""

    nr: int
    nz: int
    r: tuple[float, float]
    z: tuple[float, float]
    geometry: Geometry = "cylindrical"

    @property
    def dr(self) -> float:
        """Cell width in r (cm)."""
        return (self.r[1] - self.r[0]) / self.nr

    @property
    def dz(self) -> float:
        """Cell height in z (cm)."""
        return (self.z[1] - self.z[0]) / self.nz

    @property
    def r_centres(self) -> np.ndarray:
        """Cell-centre r coordinates (cm), ascending; column 0 is next to r_min."""
        return self.r[0] + (np.arange(self.nr) + 0.5) * self.dr

    @property
    def z_centres(self) -> np.ndarray:
        """Cell-centre z coordinates (cm), ascending; row 0 is next to z_min."""
        return self.z[0] + (np.arange(self.nz) + 0.5) * self.dz


@dataclass(frozen=True)
class TimeControl:
    """End time and output times (s), CFL number (dimensionless)."""

    end: float
    outputs: tuple[float, ...]
    cfl: float = 0.5
    max_steps: int = 1_000_000


@dataclass(frozen=True)
class Region:
    """A box of one material in its initial state; later regions overwrite earlier ones.

    `density` (g/cm³) defaults to the material's reference density (ρ_p for a porous material);
    the thermal state is given by at most one of `pressure` (dyne/cm²), `specific_energy`
    (erg/g) or `temperature` (eV); with none of them E = 0 (P = 0 at the reference density).
    Velocities are signed (cm/s): negative `velocity_z` moves toward z = 0.
    """

    name: str
    material: str
    r: tuple[float, float]
    z: tuple[float, float]
    velocity_r: float = 0.0
    velocity_z: float = 0.0
    density: float | None = None
    pressure: float | None = None
    specific_energy: float | None = None
    temperature: float | None = None


@dataclass(frozen=True)
class InflowState:
    """State prescribed on an inflow boundary: one material at (ρ, v, P)."""

    material: str
    density: float
    velocity_r: float = 0.0
    velocity_z: float = 0.0
    pressure: float = 0.0


@dataclass(frozen=True)
class Boundary:
    """Kind of one side of the domain; `inflow` carries its prescribed state."""

    kind: BoundaryKind
    inflow: InflowState | None = None


@dataclass(frozen=True)
class Boundaries:
    r_min: Boundary
    r_max: Boundary
    z_min: Boundary
    z_max: Boundary


@dataclass(frozen=True)
class Output:
    """Fields written at each output time besides `density` and `partial_density`, and the
    gauge cadence: gauges are sampled at t = 0, after every `gauge_every`-th step and at the
    end."""

    fields: tuple[str, ...] = ()
    gauge_every: int = 1


#: `[solver] remap_order` values: 1 donor cell (first order), 2 van Leer (second order)
REMAP_ORDERS = (1, 2)


@dataclass(frozen=True)
class SolverOptions:
    """Numerical switches of the solver (`[solver]` table).

    `remap_order`: 2 (default) gives every remap face value the van Leer limited slope
    (`hydro.solver.remap.remap`), 1 drops the slope term, leaving the donor cell's value (first
    order; for the accuracy benchmark's first- against second-order comparison).
    `threads`: Numba threads of one run (default 1; `hydro.solver.threads`): the fields are
    bit-identical for any count, so it is a speed choice only.
    """

    remap_order: int = 2
    threads: int = 1

    @property
    def slope_factor(self) -> float:
        """Factor on the limited slope term of every remap face value: 1.0 or 0.0."""
        return 1.0 if self.remap_order == 2 else 0.0


GaugeKind = Literal["point", "surface"]
GAUGE_KINDS = ("point", "surface")
GAUGE_FACINGS = ("+z", "-z")
#: what each kind of gauge records, in the order of its samples: the output variables are
#: `gauge_<name>_<field>` (docs/solver.md "Gauges")
GAUGE_FIELDS = {
    "point": ("density", "pressure", "velocity_r", "velocity_z"),
    "surface": ("z", "velocity_z"),
}


@dataclass(frozen=True)
class Gauge:
    """A named time history recorded during the run (Eulerian: fixed in space).

    `point`: the fields at (r, z) (cm). `surface`: the z position and z velocity of the
    surface of `material` crossing the line r = `r`, searched for within z ∈ `window` (cm);
    `facing` is the direction of the surface's outward normal (`+z`: the material lies below
    it, e.g. a flyer's rear surface when the flyer moves toward z = 0).
    """

    name: str
    kind: GaugeKind
    r: float
    z: float | None = None
    material: str | None = None
    facing: str | None = None
    window: tuple[float, float] | None = None


@dataclass(frozen=True)
class Scene:
    """A validated scene: everything a run needs, and the TOML text it was resolved from."""

    name: str
    grid: Grid
    time: TimeControl
    materials: dict[str, Material]
    regions: tuple[Region, ...]
    boundaries: Boundaries
    output: Output
    description: str = ""
    gauges: tuple[Gauge, ...] = ()
    solver: SolverOptions = field(default_factory=SolverOptions)
    toml: str = field(default="", repr=False)

    @property
    def material_names(self) -> tuple[str, ...]:
        """Material names in the scene's order (the `material` coordinate of the output)."""
        return tuple(self.materials)

    def region(self, name: str) -> Region:
        """The region called `name`."""
        for region in self.regions:
            if region.name == name:
                return region
        raise KeyError(f"scene {self.name!r} has no region named {name!r}")
