"""`[solver] remap_order`: 1 (donor cell) against 2 (van Leer, the default).

* the smooth isentropic pulse (`acoustic_pulse`) converges at first order with remap order 1.
  The remap's first-order error scales with the fluid speed (|u| ≤ 0.05 c here), so it outgrows
  the second-order error of the Lagrangian step only on fine grids: the fit uses 400, 800 and
  1600 cells (100–400 still give a pre-asymptotic 1.6). Order 2 stays second order
  (`test_solver_convergence`).
* conservation does not depend on the face values: the translating block keeps its volume,
  zero pressure and uniform velocity, the block's mass is conserved to round-off and the
  aluminium's books against what left through the outflow sides (1e-12, the round-off of the
  summed boundary fluxes), and a closed box of gas keeps its mass and energy to 1e-12;
* the donor-cell kernels send exactly flux × donor value; the output says which remap ran.
"""

from __future__ import annotations

import tomllib

import numpy as np
import pytest

from hydro import load_scene, run
from hydro.exact.norms import error_norms
from hydro.scene import scene_from_document
from hydro.scenes import acoustic_pulse, builtin_scene_text
from hydro.solver.boundaries import side_fluxes as sides
from hydro.solver.build import build_simulation
from hydro.solver.grid.layout import NG
from hydro.solver.remap import remap

FIRST = {"solver": {"remap_order": 1}}
SPEED = 1.0e5  # cm/s, the translating block


def _observed_order(cells: list[int], errors: list[float]) -> float:
    """Least-squares slope of log(error) against log(cell width)."""
    slope, _ = np.polyfit(np.log(1.0 / np.asarray(cells)), np.log(errors), 1)
    return float(slope)


def _pulse_l1(nz: int, order: int) -> float:
    document = {**acoustic_pulse.document(nz), "solver": {"remap_order": order}}
    rho = run(scene_from_document(document)).density.values[-1, :, 0]
    edges = np.linspace(0.0, acoustic_pulse.LENGTH, nz + 1)
    return error_norms(rho, edges,
                       lambda z: acoustic_pulse.exact_density(z, acoustic_pulse.END)).l1


def test_first_order_remap_converges_at_first_order_on_the_smooth_pulse():
    cells = [400, 800, 1600]
    errors = [_pulse_l1(n, 1) for n in cells]
    assert errors[0] > errors[1] > errors[2]
    assert 0.8 <= _observed_order(cells, errors) <= 1.2
    assert errors[0] > 1.5 * _pulse_l1(cells[0], 2)  # the slopes do reduce the error


def test_translating_block_at_first_order_conserves_mass_and_stays_at_rest():
    """The built-in scene: the steel block moves diagonally through aluminium that leaves
    through the outflow sides, so the aluminium's mass balances against the boundary book."""
    scene = scene_from_document({**tomllib.loads(builtin_scene_text("translating_block")),
                                 **FIRST})
    vr = SPEED
    sim = build_simulation(scene)
    assert sim.slope == 0.0
    before = sim.material_totals()
    sim.advance_to(scene.time.end)
    after = sim.material_totals()
    steel = scene.material_names.index("steel")
    assert after[0, steel] == pytest.approx(before[0, steel], rel=1e-13)  # the block's mass
    assert after[1, steel] == pytest.approx(before[1, steel], rel=1e-10)  # and its volume
    entered = sim.stats.boundary[sides.MASS_IN] * sim.measure  # < 0: the aluminium leaving
    assert entered < 0.0
    assert after[0].sum() == pytest.approx(before[0].sum() + entered, rel=1e-12)
    f = sim.fields()
    assert np.abs(f["pressure"]).max() <= 1e-6 * 7.81 * 4.58e5 ** 2
    held = f["volume_fraction"].sum(axis=0) > 1e-9
    assert np.abs(f["velocity_r"][held] - vr).max() <= 1e-6 * SPEED
    assert np.abs(f["velocity_z"][held] - SPEED).max() <= 1e-6 * SPEED


def test_closed_box_keeps_its_mass_to_round_off_at_first_order():
    scene = scene_from_document({
        "grid": {"nr": 16, "nz": 16, "r": [0.0, 1.0], "z": [0.0, 1.0], "geometry": "planar"},
        "time": {"end": 0.25, "outputs": [0.05, 0.15, 0.25]},
        "materials": {"gas": {"eos": {"model": "ideal_gas", "gamma": 1.4, "cv": 1.0}}},
        "regions": [
            {"name": "ambient", "material": "gas", "r": [0.0, 1.0], "z": [0.0, 1.0],
             "density": 1.0, "pressure": 0.1},
            {"name": "blast", "material": "gas", "r": [0.0, 0.3], "z": [0.0, 0.3],
             "density": 1.0, "pressure": 10.0},
        ],
        "boundaries": {"r_min": "reflect", "r_max": "reflect", "z_min": "reflect",
                       "z_max": "reflect"},
        **FIRST,
    })
    ds = run(scene)
    assert np.all(np.abs(ds.total_mass.values - 1.0) <= 1e-12)  # ρ V of the unit box
    energy = (10.0 * 0.09 + 0.1 * 0.91) / 0.4
    assert np.all(np.abs(ds.total_energy.values / energy - 1.0) <= 1e-12)  # DeBar heat too
    assert ds.attrs["remap_order"] == 1
    assert "donor-cell remap (first order)" in ds.attrs["physics"]
    document = tomllib.loads(scene.toml)
    del document["solver"]
    default = run(scene_from_document(document))
    assert default.attrs["remap_order"] == 2
    assert "van Leer remap (second order)" in default.attrs["physics"]


def test_donor_cell_kernel_sends_the_donor_value_and_the_default_is_van_leer():
    nr, nk = 6, 1 + 2 * NG
    width = nr + 2 * NG
    rho = np.tile(1.0 + 0.1 * np.arange(width) ** 2, (nk, 1))  # a curved profile: slopes ≠ 0
    e = np.tile(2.0 + np.sin(np.arange(width)), (nk, 1))
    pre = np.ones((nk, width))
    vfr = np.full((nk, width + 1), 0.3)  # every face flows toward +r: donor j − 1
    m0, e0 = np.zeros_like(vfr), np.zeros_like(vfr)
    remap.cell_fluxes_r(vfr, rho, e, pre, m0, e0, nr, 0.0)
    faces = NG + np.arange(nr + 1)
    np.testing.assert_array_equal(m0[:, faces], 0.3 * rho[:, faces - 1])
    np.testing.assert_array_equal(e0[:, faces], m0[:, faces] * e[:, faces - 1])
    m1, e1 = np.zeros_like(vfr), np.zeros_like(vfr)
    m2, e2 = np.zeros_like(vfr), np.zeros_like(vfr)
    remap.cell_fluxes_r(vfr, rho, e, pre, m1, e1, nr, 1.0)
    remap.cell_fluxes_r(vfr, rho, e, pre, m2, e2, nr)
    assert m1.tobytes() == m2.tobytes() and e1.tobytes() == e2.tobytes()
    assert np.all(m1[:, faces] > m0[:, faces])  # ρ rises along +r: the slope adds mass


def test_command_line_style_override_switches_the_order():
    assert load_scene("sod_z").solver.remap_order == 2
    assert load_scene("sod_z", {"solver.remap_order": 1}).solver.slope_factor == 0.0


def test_porous_piston_at_first_order_keeps_alpha_in_range_and_mass():
    """The α remap takes the factor too: compaction at order 1 keeps 1 ≤ α ≤ α0 and the mass."""
    scene = load_scene("porous_piston", {"solver.remap_order": 1})
    sim = build_simulation(scene)
    mass0 = sim.material_totals()[0].sum()
    sim.advance_to(scene.time.end)
    assert sim.material_totals()[0].sum() == pytest.approx(mass0, rel=1e-12)
    f = sim.fields()
    alpha = f["distension"][0][f["volume_fraction"][0] > 0.0]
    a0 = scene.materials["aluminum"].initial_alpha
    assert alpha.min() >= 1.0 and alpha.max() <= a0
    assert alpha.min() < a0 - 0.2  # the compaction wave did crush it
