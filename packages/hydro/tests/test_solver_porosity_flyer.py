"""The paper's flyer plate with P–α aluminium (and the steel's strength) runs, and its outflow
sides let only void in (`hydro.solver.boundaries.void_inflow`)."""

from __future__ import annotations

import tomllib

import numpy as np

from hydro.scene import scene_from_document
from hydro.scenes import builtin_scene_text
from hydro.solver import diagnostics as diag
from hydro.solver.boundaries import side_fluxes as sides
from hydro.solver.build import build_simulation


def _flyer(nr: int, nz: int):
    doc = tomllib.loads(builtin_scene_text("flyer_plate"))
    doc["grid"].update(nr=nr, nz=nz)
    return scene_from_document(doc)


def test_flyer_plate_with_porosity_runs_to_12_microseconds_and_takes_in_no_mass():
    scene = _flyer(16, 122)
    assert scene.materials["aluminum"].porosity is not None
    sim = build_simulation(scene)
    assert sim.porous == [scene.material_names.index("aluminum")]
    start = sim.totals()[diag.MASS]
    a0 = scene.materials["aluminum"].initial_alpha
    al = scene.material_names.index("aluminum")
    grid_mass, books = [], []
    for t in np.linspace(1.0e-6, 12.0e-6, 12):
        sim.advance_to(t)
        f = sim.fields()
        assert np.all(np.isfinite(f["pressure"])) and np.all(f["density"] >= 0.0)
        frac = f["volume_fraction"]
        assert frac.min() >= 0.0 and frac.sum(axis=0).max() <= 1.0 + 1e-12
        alpha = f["distension"][al][frac[al] > 0.0]
        assert alpha.min() >= 1.0 and alpha.max() <= a0
        mass = sim.totals()[diag.MASS]
        came_in = sim.stats.boundary[sides.MASS_IN] * sim.measure
        grid_mass.append(mass)
        books.append(mass - came_in)
    assert sim.stats.time == 12.0e-6
    assert alpha.min() < 1.0 + 0.5 * (a0 - 1.0)  # the sample was crushed
    np.testing.assert_allclose(books, start, rtol=1e-12)  # mass in the grid = start + net in
    # nothing enters through the outflow sides: the grid mass never rises above the start
    # (with zero-gradient ghosts the case wall drew steel in, +44% by 12 µs at 64 x 488)
    assert max(grid_mass) <= start * (1.0 + 1e-12)
    assert np.all(np.diff(grid_mass) <= 1e-12 * start)
