"""Multi-material cells and void in the solver, against exact solutions and conservation laws.

* translating block (scene `translating_block`): both materials at their reference state, so
  the exact solution is the initial state moved by v t — pressure zero, velocity uniform, the
  block's volume constant, its edges sharp (required: |P| ≤ 1e-6 ρ0 cs², velocity to 1e-6
  relative, volume to 1e-10, at most two mixed cells across an edge);
* two-material Mie–Grüneisen Riemann problem (scene `riemann_steel_aluminium`) against
  `hydro.exact.eos_riemann`, and the planar steel-on-aluminium impact with void behind the
  flyer (scene `impact_steel_aluminium`) against `hydro.materials.impedance_match`: plateau
  pressure and contact velocity within 1%;
* mass of every material conserved to 1e-12 in a closed box with void (and total energy, in
  planar geometry, to 1e-12: the closure and the DeBar heat are exactly conservative); output
  schema; a single-material scene runs the class without interface code.
"""

from __future__ import annotations

import tomllib

import numpy as np
import pytest

from hydro import load_scene, run
from hydro.exact.riemann_eos import EosCallables, MaterialState, eos_riemann
from hydro.materials import impedance_match
from hydro.scene import scene_from_document
from hydro.scenes import builtin_scene_text
from hydro.solver import SingleMaterialSimulation
from hydro.solver import diagnostics as diag
from hydro.solver.build import build_simulation
from hydro.solver.multi import MultiMaterialSimulation

SPEED = 1.0e5  # cm/s, the translating block
MIXED = 1.0e-6  # a cell is mixed if its block fraction is in (MIXED, 1 − MIXED)


def _block(surround: bool, direction: str, geometry: str = "planar"):
    doc = tomllib.loads(builtin_scene_text("translating_block"))
    vr = SPEED if direction in ("r", "diagonal") else 0.0
    vz = SPEED if direction in ("z", "diagonal") else 0.0
    doc["grid"]["geometry"] = geometry
    if geometry == "cylindrical":
        doc["boundaries"]["r_min"] = "axis"
        doc["regions"][1]["r"] = [0.0, 0.26]
    for region in doc["regions"]:
        region["velocity_r"], region["velocity_z"] = vr, vz
    if not surround:
        doc["regions"] = doc["regions"][1:]
    return scene_from_document(doc), vr, vz


def _mixed_across(fraction: np.ndarray, centre: int) -> tuple[int, int]:
    """Mixed cells on each side of `centre` along a line of fractions."""
    mixed = (fraction > MIXED) & (fraction < 1.0 - MIXED)
    return int(mixed[:centre].sum()), int(mixed[centre:].sum())


CASES = [(s, d, "planar") for s in (False, True) for d in ("z", "r", "diagonal")]
CASES += [(s, "z", "cylindrical") for s in (False, True)]


@pytest.mark.parametrize("surround, direction, geometry", CASES)
def test_translating_block_stays_at_rest_in_its_frame_with_sharp_edges(surround, direction,
                                                                        geometry):
    scene, vr, vz = _block(surround, direction, geometry)
    sim = build_simulation(scene)
    assert isinstance(sim, MultiMaterialSimulation)
    steel = scene.material_names.index("steel")
    volume0 = sim.material_totals()[1, steel]
    sim.advance_to(scene.time.end)
    f = sim.fields()
    rho0cs2 = 7.81 * 4.58e5 ** 2
    assert np.abs(f["pressure"]).max() <= 1e-6 * rho0cs2
    held = f["volume_fraction"].sum(axis=0) > 1e-9
    assert np.abs(f["velocity_r"][held] - vr).max() <= 1e-6 * SPEED
    assert np.abs(f["velocity_z"][held] - vz).max() <= 1e-6 * SPEED
    assert sim.material_totals()[1, steel] == pytest.approx(volume0, rel=1e-10)
    block = scene.region("block")
    t, g = scene.time.end, scene.grid
    centre_r = 0.5 * (block.r[0] + block.r[1]) + vr * t
    centre_z = 0.5 * (block.z[0] + block.z[1]) + vz * t
    j = int(centre_r / g.dr) if geometry == "planar" else 2
    k = int(centre_z / g.dz)
    fraction = f["volume_fraction"][steel]
    for line, centre in ((fraction[:, j], k), (fraction[k, :], j)):
        assert max(_mixed_across(line, centre)) <= 2
    assert fraction[k, j] == pytest.approx(1.0, abs=1e-12)  # the block really is there


def test_translating_block_is_deterministic():
    scene, _, _ = _block(False, "diagonal")
    first, second = run(scene), run(scene)
    for name in ("density", "partial_density", "volume_fraction", "pressure"):
        assert first[name].values.tobytes() == second[name].values.tobytes()


def _callables(material):
    eos = material.eos
    return EosCallables(eos.pressure, lambda r, e: np.sqrt(eos.sound_speed_squared(r, e)))


def _plateau(z: np.ndarray, edges: list[float], margin: float) -> np.ndarray:
    """Cells inside (edges[0], edges[1]) ∪ (edges[1], edges[2]), `margin` from every edge."""
    lo, mid, hi = edges
    return ((z > lo + margin) & (z < mid - margin)) | ((z > mid + margin) & (z < hi - margin))


def test_steel_aluminium_riemann_problem_matches_the_exact_plateau():
    scene = load_scene("riemann_steel_aluminium")
    ds = run(scene)
    steel, alu = scene.materials["steel"], scene.materials["aluminum"]
    high = scene.region("steel").pressure
    e_steel = float(steel.eos.energy_from_pressure(7.81, high))
    exact = eos_riemann(MaterialState(7.81, 0.0, e_steel, _callables(steel)),
                        MaterialState(2.771, 0.0, 0.0, _callables(alu)))
    assert (exact.left.kind, exact.right.kind) == ("rarefaction", "shock")
    t, x0 = scene.time.end, 1.0
    edges = [x0 + exact.left.tail * t, x0 + exact.u_star * t, x0 + exact.right.head * t]
    plateau = _plateau(ds.z.values, edges, 10 * scene.grid.dz)
    assert plateau.sum() >= 50
    np.testing.assert_allclose(ds.pressure.values[-1, plateau, 0], exact.p_star, rtol=0.01)
    np.testing.assert_allclose(ds.velocity_z.values[-1, plateau, 0], exact.u_star, rtol=0.01)
    assert ds.total_mass.values[-1] == pytest.approx(ds.total_mass.values[0], rel=1e-12)


def test_planar_steel_on_aluminium_impact_with_void_behind_the_flyer():
    scene = load_scene("impact_steel_aluminium")
    ds = run(scene)
    speed = scene.region("flyer").velocity_z
    match = impedance_match(scene.materials["steel"], scene.materials["aluminum"], speed)
    t, x0 = scene.time.end, scene.region("target").z[0]
    edges = [x0 + (speed - match.flyer.us) * t, x0 + match.up * t, x0 + match.target.us * t]
    plateau = _plateau(ds.z.values, edges, 5 * scene.grid.dz)
    assert plateau.sum() >= 50
    np.testing.assert_allclose(ds.pressure.values[-1, plateau, 0], match.p, rtol=0.01)
    np.testing.assert_allclose(ds.velocity_z.values[-1, plateau, 0], match.up, rtol=0.01)
    # the rear surface moved into the void at the flyer's speed (no release reached it yet)
    flyer = ds.partial_density.values[-1, 0, :, 0]
    rear = ds.z.values[np.argmax(flyer > 0.5 * 7.81)] - 0.5 * scene.grid.dz
    assert rear == pytest.approx(scene.region("flyer").z[0] + speed * t, abs=2 * scene.grid.dz)
    assert np.all(ds.density.values >= 0.0)


def _closed_box(geometry: str):
    doc = tomllib.loads(builtin_scene_text("translating_block"))
    doc["grid"].update(nr=24, nz=24, geometry=geometry)
    doc["boundaries"] = {"r_min": "axis" if geometry == "cylindrical" else "reflect",
                         "r_max": "reflect", "z_min": "reflect", "z_max": "reflect"}
    doc["regions"] = [
        {"name": "target", "material": "aluminum", "r": [0.0, 1.0], "z": [0.0, 0.6]},
        {"name": "charge", "material": "steel", "r": [0.0, 0.37], "z": [0.2, 0.45],
         "pressure": 1.0e11, "velocity_z": 2.0e4},
    ]  # z > 0.6 is void: the aluminium's surface is free
    doc["time"] = {"end": 2.0e-6, "cfl": 0.5}
    return scene_from_document(doc)


@pytest.mark.parametrize("geometry", ["planar", "cylindrical"])
def test_mass_of_every_material_is_conserved_in_a_closed_box_with_void(geometry):
    scene = _closed_box(geometry)
    sim = build_simulation(scene)
    start = sim.material_totals()[0]
    total0 = sim.totals()
    sim.advance_to(scene.time.end)
    assert sim.stats.steps > 20
    np.testing.assert_allclose(sim.material_totals()[0], start, rtol=1e-12)
    total = sim.totals()
    assert total[0] == pytest.approx(total0[0], rel=1e-12)
    if geometry == "planar":  # closed walls, DeBar fix on: total energy exact (4e-15 measured)
        energy = total[diag.INTERNAL_ENERGY] + total[diag.KINETIC_ENERGY]
        energy0 = total0[diag.INTERNAL_ENERGY] + total0[diag.KINETIC_ENERGY]
        assert energy == pytest.approx(energy0, rel=1e-12)
    f = sim.fields()
    assert np.all(f["volume_fraction"] >= 0.0) and np.all(f["volume_fraction"] <= 1.0)
    assert np.all(f["volume_fraction"].sum(axis=0) <= 1.0 + 1e-12)
    assert np.all(f["density"] >= 0.0)
    # the free surface moved out into the void
    alu = scene.material_names.index("aluminum")
    assert f["volume_fraction"][alu][int(0.6 / scene.grid.dz) + 1].max() > 0.0


def test_output_has_per_material_fields_summing_to_the_density_and_names_the_machinery():
    ds = run(_closed_box("planar"))
    np.testing.assert_allclose(ds.partial_density.sum("material").values, ds.density.values,
                               rtol=1e-12, atol=0.0)
    assert "multi-material cells (2 materials, void)" in ds.attrs["physics"]
    assert "Youngs PLIC" in ds.attrs["physics"]


def test_a_single_material_scene_without_void_runs_no_interface_code():
    scene = load_scene("sod_z", {"grid.nz": 20, "grid.r": [0.0, 0.05]})
    sim = build_simulation(scene)
    assert type(sim) is SingleMaterialSimulation  # the class with no interface kernels in its step
    ds = run(scene)
    assert "single material" in ds.attrs["physics"]
    assert "PLIC" not in ds.attrs["physics"]
    np.testing.assert_array_equal(ds.partial_density.values[:, 0], ds.density.values)


def test_a_non_finite_material_state_stops_the_run_naming_the_cell():
    from hydro.solver import SolverError

    scene, _, _ = _block(True, "z")
    sim = build_simulation(scene)
    steel = scene.material_names.index("steel")
    k, j = 2 + 12, 2 + 12  # an interior cell inside the block (ghost offset 2)
    assert sim.mat.frac0[steel, k, j] == 1.0
    sim.mat.ener0[steel, k, j] = np.nan
    with pytest.raises(SolverError, match="not finite") as info:
        sim.step(scene.time.end)
    assert info.value.cell is not None


def test_three_material_flyer_plate_runs_to_12_microseconds_at_low_resolution():
    doc = tomllib.loads(builtin_scene_text("flyer_plate"))
    for material in doc["materials"].values():  # porosity and strength are tested elsewhere
        material.pop("porosity", None)
        material.pop("strength", None)
    doc["grid"].update(nr=16, nz=122)
    doc["time"]["outputs"] = [0.0, 6.0e-6, 12.0e-6]
    doc["output"]["fields"] = ["pressure", "volume_fraction"]
    ds = run(scene_from_document(doc))
    assert np.all(np.isfinite(ds.pressure.values)) and np.all(ds.density.values >= 0.0)
    fraction = ds.volume_fraction.values
    assert fraction.min() >= 0.0 and fraction.max() <= 1.0
    assert fraction.sum(axis=1).max() <= 1.0 + 1e-12
    # the outflow sides pass mass both ways; what is in the grid is what came in plus the start
    books = ds.total_mass.values - ds.boundary_mass_in.values
    np.testing.assert_allclose(books, ds.total_mass.values[0], rtol=1e-12)
