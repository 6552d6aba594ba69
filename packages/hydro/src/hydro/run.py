"""`hydro.run(scene)`: run a scene to its output times and return the output dataset."""

from __future__ import annotations

import math
import time as _time
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from hydro.gauges import GaugeRecorder
from hydro.output import SCHEMA_VERSION, Snapshot, build_dataset
from hydro.scene import Scene
from hydro.solver import Simulation
from hydro.solver import diagnostics as diag
from hydro.solver.boundaries import side_fluxes as sides
from hydro.solver.build import build_simulation
from hydro.solver.lagrange import viscosity
from hydro.solver.multi import MultiMaterialSimulation
from hydro.solver.support import single_material

if TYPE_CHECKING:
    import xarray as xr


def run(scene: Scene, progress: bool = False) -> xr.Dataset:
    """Run `scene` and return its output dataset (DESIGN "Output dataset", CGS units).

    `progress=True` shows a progress bar in simulated time. A scene of one material covering
    the grid runs the single-material solver; several materials or void run the
    multi-material one (`hydro.solver.build`). Raises `hydro.solver.UnsupportedSceneError`
    (a `NotImplementedError`) for a scene needing what is not built yet (porosity, strength,
    inflow with several materials), and
    `hydro.solver.SolverError` naming step, time, cell and reason when a run cannot go on.
    The same scene gives the same bits, for any `[solver] threads` (fixed operation order;
    `hydro.solver.threads`).
    A scene's `[[gauges]]` are sampled at t = 0, every `output.gauge_every` steps and at the
    end, into `gauge_<name>_<field>` over the dim `gauge_time`; a scene without gauges runs
    no gauge code.
    """
    from hydro.solver import threads

    with threads.using(scene.solver.threads):
        return _run(scene, progress)


def _run(scene: Scene, progress: bool) -> xr.Dataset:
    from hydro import __version__

    start = _time.perf_counter()
    if progress:
        _announce_compilation(scene)
    sim = build_simulation(scene)
    recorder = GaugeRecorder(scene) if scene.gauges else None
    snapshots = []
    with _progress_bar(scene, progress) as bar:
        on_step = _after_step(sim, bar, recorder)
        if recorder is not None:
            recorder.sample(sim)
        for t_out in scene.time.outputs:
            sim.advance_to(t_out, on_step)
            snapshots.append(_snapshot(sim))
        sim.advance_to(scene.time.end, on_step)
    if recorder is not None:
        recorder.finish(sim)
    attrs = {
        "title": f"hydro run of scene {scene.name!r}",
        "scene_toml": scene.toml,
        "hydro_version": __version__,
        "schema_version": SCHEMA_VERSION,
        "steps": int(sim.stats.steps),
        "wall_seconds": float(_time.perf_counter() - start),
        "smallest_dt": float(sim.stats.dt_min if sim.stats.steps else 0.0),
        "physics": ", ".join(physics_used(scene, sim)),
        "remap_order": int(scene.solver.remap_order),
        "threads": int(scene.solver.threads),
        "geometry": scene.grid.geometry,
        "totals_measure": "per cm of depth" if scene.grid.geometry == "planar"
        else "over the full 2 pi",
    }
    return build_dataset(scene, snapshots, attrs,
                         recorder.history() if recorder is not None else None)


def _announce_compilation(scene: Scene) -> None:
    """One line on stderr before a run whose kernels are not in Numba's cache yet."""
    import sys

    from hydro.solver.build import needs_multi_material
    from hydro.solver.kernel_cache import compile_note

    note = compile_note(needs_multi_material(scene), threaded=scene.solver.threads > 1)
    if note is not None:
        print(note, file=sys.stderr, flush=True)


def _after_step(sim: Simulation, bar: _MicrosecondBar | None,
                recorder: GaugeRecorder | None) -> Callable[[float], None] | None:
    """What runs after every step: nothing at all without a progress bar and gauges."""
    update = bar.update if bar is not None else None
    if recorder is None:
        return update

    def after(dt: float) -> None:
        recorder.after_step(sim)
        if update is not None:
            update(dt)

    return after


def physics_used(scene: Scene, sim: Simulation) -> list[str]:
    """Names of the physics a run of `scene` switches on (the `physics` attribute)."""
    if isinstance(sim, MultiMaterialSimulation):
        used = [name for name in scene.material_names
                if any(region.material == name for region in scene.regions)]
        eos = sorted({scene.materials[name].eos.model for name in used})
        cells = [f"multi-material cells ({len(used)} materials"
                 + (", void)" if sim.has_void else ")"),
                 "Youngs PLIC interface reconstruction",
                 "void-first compressibility-weighted pressure-relaxation closure"]
        cells += _material_physics(scene, used)
    else:
        eos = [single_material(scene).eos.model]
        cells = ["single material"]
    return [
        "hydrodynamics",
        *(f"eos {model}" for model in eos),
        *cells,
        f"artificial viscosity (quadratic {viscosity.Q_QUADRATIC:g}, "
        f"linear {viscosity.Q_LINEAR:g}, Christensen limiter)",
        "split van Leer remap (second order)" if scene.solver.remap_order == 2
        else "split donor-cell remap (first order)",
        f"{scene.grid.geometry} geometry",
    ]


def _material_physics(scene: Scene, used: list[str]) -> list[str]:
    """P–α, strength and tension-cutoff entries of the `physics` attribute (multi-material path)."""
    from hydro.solver.cell_physics.tension import tension_limit

    entries = []
    for name in used:
        material = scene.materials[name]
        if material.porosity is not None:
            entries.append(f"P-alpha porosity ({name})")
        if material.strength is not None:
            entries.append(f"von Mises elastic-perfectly-plastic strength ({name})")
        limit = tension_limit(material)
        if math.isfinite(limit):
            entries.append(f"tension cutoff {limit:.3g} dyne/cm^2 ({name})")
    if scene.gauges:
        entries.append(f"{len(scene.gauges)} gauges")
    return entries


def _snapshot(sim: Simulation) -> Snapshot:
    f = sim.fields()
    totals = sim.totals()
    inflow = sim.stats.boundary * sim.measure
    history = {
        "total_mass": totals[diag.MASS],
        "momentum_r": totals[diag.MOMENTUM_R],
        "momentum_z": totals[diag.MOMENTUM_Z],
        "internal_energy": totals[diag.INTERNAL_ENERGY],
        "kinetic_energy": totals[diag.KINETIC_ENERGY],
        "total_energy": totals[diag.INTERNAL_ENERGY] + totals[diag.KINETIC_ENERGY],
        "boundary_mass_in": inflow[sides.MASS_IN],
        "boundary_internal_energy_in": inflow[sides.INTERNAL_ENERGY_IN],
        "boundary_kinetic_energy_in": inflow[sides.KINETIC_ENERGY_IN],
        "boundary_work_in": inflow[sides.WORK_IN],
        "boundary_momentum_r_in": inflow[sides.MOMENTUM_R_IN],
        "boundary_momentum_z_in": inflow[sides.MOMENTUM_Z_IN],
    }
    distension = None
    if isinstance(sim, MultiMaterialSimulation):
        temperature = f["temperature"]
        fraction, partial = f["volume_fraction"], f["partial_density"]
        distension = f.get("distension")
    else:
        material = single_material(sim.scene)
        temperature = np.asarray(material.eos.temperature(f["density"], f["energy"]))
        fraction = np.stack([np.full(f["density"].shape, float(name == material.name))
                             for name in sim.scene.material_names])
        partial = fraction * f["density"]
    return Snapshot(time=sim.stats.time, density=f["density"], pressure=f["pressure"],
                    velocity_r=f["velocity_r"], velocity_z=f["velocity_z"],
                    temperature=temperature, volume_fraction=fraction,
                    partial_density=partial, history={k: float(v) for k, v in history.items()},
                    distension=distension)


class _NoBar:
    def __enter__(self) -> None:
        return None

    def __exit__(self, *exc: object) -> None:
        return None


def _progress_bar(scene: Scene, progress: bool):
    if not progress:
        return _NoBar()
    from tqdm import tqdm

    return _MicrosecondBar(tqdm(total=scene.time.end * 1e6, unit="µs", desc=scene.name,
                                bar_format="{l_bar}{bar}| {n:.3g}/{total:.3g} µs simulated "
                                "[{elapsed}<{remaining}]"))


class _MicrosecondBar:
    """A tqdm bar counting simulated time in µs (a step's dt arrives in s). Its clock starts
    after the first step, so the ETA leaves out what the first call compiles."""

    def __init__(self, bar) -> None:
        self._bar = bar
        self._first = True

    def __enter__(self) -> _MicrosecondBar:
        self._bar.__enter__()
        return self

    def __exit__(self, *exc: object) -> None:
        self._bar.__exit__(*exc)

    def update(self, dt: float) -> None:
        bar = self._bar
        if self._first:  # the ETA from the steps after the first
            self._first = False
            bar.start_t = bar.last_print_t = bar._time()
        bar.update(max(0.0, min(dt * 1e6, bar.total - bar.n)))  # no overshoot by round-off
