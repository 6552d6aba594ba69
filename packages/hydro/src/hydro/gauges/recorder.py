"""`GaugeRecorder`: samples a scene's gauges from a running simulation and builds their output.

The recorder fixes each gauge's cells and weights once (the grid is Eulerian and fixed), then
each `sample(sim)` reads the current state — after a step the solver's level-0 arrays hold
ρ, P (the EoS and mixture of the state check), node velocities and volume fractions of t^{n+1}
— into a growing buffer. Only a scene that declares gauges builds a recorder.
"""

from __future__ import annotations

import math

import numpy as np

from hydro.gauges import sample as K
from hydro.output import GaugeHistory
from hydro.scene import Scene
from hydro.scene.gauges import variable_names
from hydro.scene.model import GAUGE_FIELDS, Gauge
from hydro.solver import Simulation
from hydro.solver.grid.layout import NG
from hydro.solver.multi import MultiMaterialSimulation
from hydro.solver.support import single_material

_UNITS = {"density": "g/cm^3", "pressure": "dyne/cm^2", "velocity_r": "cm/s",
          "velocity_z": "cm/s", "z": "cm"}
_LONG = {
    "point": {
        "density": "density of the cell holding the point",
        "pressure": "pressure of the cell holding the point",
        "velocity_r": "radial velocity, bilinear in the cell from its nodes",
        "velocity_z": "axial velocity, bilinear in the cell from its nodes",
    },
    "surface": {
        "z": "z of the material surface on the line r = r0 (from volume fractions)",
        "velocity_z": "axial velocity of the material surface (node row at or inside it)",
    },
}


class GaugeRecorder:
    """Time histories of `scene.gauges` (CGS units), sampled every `scene.output.gauge_every`
    steps, at t = 0 and at the end."""

    def __init__(self, scene: Scene) -> None:
        g = scene.grid
        self.scene = scene
        self.every = scene.output.gauge_every
        self.points = [x for x in scene.gauges if x.kind == "point"]
        self.surfaces = [x for x in scene.gauges if x.kind == "surface"]
        cells = [_cell(x.r, g.r[0], g.dr, g.nr) for x in self.points]
        rows = [_cell(x.z, g.z[0], g.dz, g.nz) for x in self.points]
        self._k = np.array([k for k, _ in rows], dtype=np.int64)
        self._j = np.array([j for j, _ in cells], dtype=np.int64)
        self._wr = np.array([w for _, w in cells])
        self._wz = np.array([w for _, w in rows])
        self._columns = [_cell(x.r, g.r[0], g.dr, g.nr) for x in self.surfaces]
        self._windows = [_window(x.window, g.z[0], g.dz, g.nz) for x in self.surfaces]
        self._n_values = K.POINT_VALUES * len(self.points) + 2 * len(self.surfaces)
        self._time = np.empty(64)
        self._data = np.empty((64, self._n_values))
        self._count = 0
        self._last_step = -1
        self._row = np.empty(self._n_values)
        self._uniform: dict[str, np.ndarray] = {}  # single-material runs: fraction 1 or 0

    # ---- sampling -------------------------------------------------------------------------
    def sample(self, sim: Simulation) -> None:
        """Record the gauges at the simulation's current time."""
        s = sim.state
        row = self._row
        if self.points:
            K.sample_points(s.density0, s.pressure, s.vel_r0, s.vel_z0, self._k, self._j,
                            self._wr, self._wz, row)
        o = K.POINT_VALUES * len(self.points)
        nz = sim.mesh.nz
        for gauge, (j, wr), (k_lo, k_hi) in zip(self.surfaces, self._columns, self._windows,
                                               strict=True):
            up = gauge.facing == "+z"
            edge = (k_hi == NG + nz) if up else (k_lo == NG)
            position = K.surface_position(self._fraction(sim, gauge.material), j, k_lo, k_hi,
                                          up, edge)
            row[o + 1] = K.surface_velocity(s.vel_z0, j, wr, position, up, NG, NG + nz)
            row[o] = sim.scene.grid.z[0] + (position - NG) * sim.mesh.dz
            o += 2
        self._append(sim.stats.time, row)
        self._last_step = sim.stats.steps

    def _fraction(self, sim: Simulation, material: str) -> np.ndarray:
        """Volume fraction of `material` (cells with ghosts) at the current time."""
        if isinstance(sim, MultiMaterialSimulation):
            return sim.mat.frac0[sim.scene.material_names.index(material)]
        if material not in self._uniform:  # one material fills the grid: no surface in it
            present = float(single_material(sim.scene).name == material)
            self._uniform[material] = np.full(sim.state.density0.shape, present)
        return self._uniform[material]

    def after_step(self, sim: Simulation) -> None:
        """Sample if this step is one of the cadence's."""
        if sim.stats.steps % self.every == 0:
            self.sample(sim)

    def finish(self, sim: Simulation) -> None:
        """Sample the final state unless the last step was sampled already."""
        if self._last_step != sim.stats.steps:
            self.sample(sim)

    def _append(self, time: float, row: np.ndarray) -> None:
        if self._count == self._time.size:
            self._time = np.concatenate([self._time, np.empty_like(self._time)])
            self._data = np.concatenate([self._data, np.empty_like(self._data)])
        self._time[self._count] = time
        self._data[self._count] = row
        self._count += 1

    # ---- output ---------------------------------------------------------------------------
    @property
    def times(self) -> np.ndarray:
        """Sample times (s)."""
        return self._time[: self._count].copy()

    def history(self) -> GaugeHistory:
        """Everything recorded so far, for `hydro.output.build_dataset`."""
        return GaugeHistory(time=self.times, variables=self.variables(), every=self.every)

    def variables(self) -> dict[str, tuple[np.ndarray, dict[str, object]]]:
        """`gauge_<name>_<field>` → (values over `gauge_time`, attributes), in scene order."""
        columns = {}
        o = 0
        for gauge in [*self.points, *self.surfaces]:
            for name, field in zip(variable_names(gauge), GAUGE_FIELDS[gauge.kind], strict=True):
                columns[gauge.name, name] = (self._data[: self._count, o].copy(),
                                             _attrs(gauge, field))
                o += 1
        return {name: columns[gauge.name, name] for gauge in self.scene.gauges
                for name in variable_names(gauge)}


def _cell(x: float, lo: float, width: float, n: int) -> tuple[int, float]:
    """(ghosted index of the cell holding x, fraction of x across it); x on the grid's far
    edge belongs to the last cell, x on a face between cells to the upper one."""
    i = min(max(math.floor((x - lo) / width), 0), n - 1)
    return NG + i, (x - lo) / width - i


def _window(window: tuple[float, float], lo: float, width: float, n: int) -> tuple[int, int]:
    """Ghosted cell range [k_lo, k_hi) of the cells the window overlaps."""
    k_lo = min(max(math.floor((window[0] - lo) / width), 0), n)
    k_hi = min(max(math.ceil((window[1] - lo) / width), 0), n)
    return NG + k_lo, NG + k_hi


def _attrs(gauge: Gauge, field: str) -> dict[str, object]:
    attrs: dict[str, object] = {"units": _UNITS[field], "long_name": _LONG[gauge.kind][field],
                                "gauge": gauge.name, "gauge_kind": gauge.kind,
                                "gauge_r": gauge.r}
    if gauge.kind == "point":
        attrs["gauge_z"] = gauge.z
    else:
        attrs.update(gauge_material=gauge.material, gauge_facing=gauge.facing,
                     gauge_window=np.array(gauge.window))
    return attrs
