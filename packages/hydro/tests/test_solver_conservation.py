"""Conservation and steady states of the solver: mass to round-off with closed walls; total
energy to round-off with DeBar's kinetic-energy fix and within 1% without it; uniform states
stay uniform in planar and cylindrical geometry."""

from __future__ import annotations

import numpy as np
import pytest

from hydro import load_scene, run
from hydro.scene import scene_from_document
from hydro.solver import SingleMaterialSimulation
from hydro.solver.diagnostics import INTERNAL_ENERGY, KINETIC_ENERGY

GAS = {"gas": {"eos": {"model": "ideal_gas", "gamma": 1.4, "cv": 1.0}}}
WALLS = {"r_min": "reflect", "r_max": "reflect", "z_min": "reflect", "z_max": "reflect"}


def _box_blast(geometry: str, n: int = 16) -> dict:
    """A square box of gas with a high-pressure corner block: a genuinely 2D flow."""
    boundaries = dict(WALLS)
    if geometry == "cylindrical":
        boundaries["r_min"] = "axis"
    return {
        "grid": {"nr": n, "nz": n, "r": [0.0, 1.0], "z": [0.0, 1.0], "geometry": geometry},
        "time": {"end": 0.25, "outputs": [0.05, 0.15, 0.25], "cfl": 0.5},
        "materials": GAS,
        "regions": [
            {"name": "ambient", "material": "gas", "r": [0.0, 1.0], "z": [0.0, 1.0],
             "density": 1.0, "pressure": 0.1},
            {"name": "blast", "material": "gas", "r": [0.0, 0.3], "z": [0.0, 0.3],
             "density": 1.0, "pressure": 10.0},
        ],
        "boundaries": boundaries,
        "output": {"fields": ["pressure", "velocity_r", "velocity_z"]},
    }


@pytest.mark.parametrize("geometry", ["planar", "cylindrical"])
def test_mass_is_conserved_to_round_off_with_closed_walls(geometry):
    ds = run(scene_from_document(_box_blast(geometry)))
    mass = ds.total_mass.values
    initial = 1.0 * (1.0 if geometry == "planar" else np.pi)  # ρ V: box of unit side (2π r dr)
    assert np.all(np.abs(mass / initial - 1.0) <= 1e-12)
    assert np.all(ds.boundary_mass_in.values == 0.0)


SOD_ENERGY = (1.0 / 0.4 * 0.5 + 0.1 / 0.4 * 0.5) * 0.01  # Σ P/(γ−1) V of the halves, at rest


def test_total_energy_is_conserved_with_the_kinetic_energy_fix():
    ds = run(load_scene("sod_z", {"time.outputs": [0.05, 0.1, 0.15, 0.2]}))
    assert np.all(np.abs(ds.total_energy.values / SOD_ENERGY - 1.0) <= 1e-12)
    box = run(scene_from_document(_box_blast("planar")))
    box_energy = (10.0 * 0.09 + 0.1 * 0.91) / 0.4
    assert np.all(np.abs(box.total_energy.values / box_energy - 1.0) <= 1e-12)


def test_without_the_fix_the_remap_loses_kinetic_energy_within_one_percent():
    scene = load_scene("sod_z")
    sim = SingleMaterialSimulation(scene, scene.materials["gas"], kinetic_energy_fix=False)
    sim.advance_to(0.2)
    totals = sim.totals()
    drift = (totals[INTERNAL_ENERGY] + totals[KINETIC_ENERGY]) / SOD_ENERGY - 1.0
    assert -0.01 <= drift < -1e-6  # a real loss (momentum is remapped, not kinetic energy)


def _uniform(geometry: str, velocity_z: float, boundaries: dict) -> dict:
    return {
        "grid": {"nr": 8, "nz": 12, "r": [0.0, 0.8], "z": [0.0, 1.2], "geometry": geometry},
        "time": {"end": 2.0, "cfl": 0.5},
        "materials": GAS,
        "regions": [{"name": "all", "material": "gas", "r": [0.0, 0.8], "z": [0.0, 1.2],
                     "density": 1.3, "pressure": 0.7, "velocity_z": velocity_z}],
        "boundaries": boundaries,
        "output": {"fields": ["pressure", "velocity_r", "velocity_z"]},
    }


@pytest.mark.parametrize(
    "geometry, velocity_z, boundaries",
    [
        ("planar", 0.0, WALLS),
        ("cylindrical", 0.0, {**WALLS, "r_min": "axis"}),
        ("planar", 0.3, {**WALLS, "z_min": "outflow", "z_max": "outflow"}),
        ("cylindrical", -0.3, {**WALLS, "r_min": "axis", "z_min": "outflow",
                               "z_max": "outflow"}),
    ],
)
def test_uniform_state_stays_uniform(geometry, velocity_z, boundaries):
    ds = run(scene_from_document(_uniform(geometry, velocity_z, boundaries)))
    assert ds.steps > 10
    np.testing.assert_allclose(ds.density.values, 1.3, rtol=1e-13)
    np.testing.assert_allclose(ds.pressure.values, 0.7, rtol=1e-13)
    np.testing.assert_allclose(ds.velocity_z.values, velocity_z, rtol=1e-13, atol=1e-14)
    np.testing.assert_allclose(ds.velocity_r.values, 0.0, atol=1e-14)


def test_outflow_lets_a_shock_leave_and_books_the_mass():
    """Sod with open ends at t = 0.35: the shock left at t ≈ 0.29. Behind the contact the gas
    must still be in the exact post-shock state (a wall-like side would have reflected the
    shock into it), and the mass in the grid plus what left must equal the initial mass."""
    from hydro.exact import PrimitiveState, ideal_gas_riemann

    t = 0.35
    ds = run(load_scene("sod_z", {"grid.nz": 200, "grid.r": [0.0, 0.005],
                                  "boundaries.z_min": "outflow", "boundaries.z_max": "outflow",
                                  "time.end": t, "time.outputs": [0.2, t]}))
    exact = ideal_gas_riemann(PrimitiveState(1.0, 0.0, 1.0), PrimitiveState(0.125, 0.0, 0.1))
    z = ds.z.values
    window = (z > 0.85) & (z < 0.95)
    assert exact.breakpoints(t, 0.5)[-2] < 0.85  # the window lies between contact and side
    np.testing.assert_allclose(ds.density.values[-1, window, 0], exact.right.rho_star,
                               rtol=0.02)
    np.testing.assert_allclose(ds.velocity_z.values[-1, window, 0], exact.u_star, rtol=0.02)
    initial = (0.5 * 1.0 + 0.5 * 0.125) * 0.005
    balance = ds.total_mass.values - ds.boundary_mass_in.values
    np.testing.assert_allclose(balance, initial, rtol=1e-12)
    assert ds.boundary_mass_in.values[-1] < 0.0  # mass did leave
    # energy, with what crossed the sides counted (required: drift ≤ 1%; measured 2e-4)
    energy0 = SOD_ENERGY / 0.01 * 0.005
    crossed = (ds.boundary_internal_energy_in + ds.boundary_kinetic_energy_in
               + ds.boundary_work_in).values
    assert crossed[-1] < -0.05 * energy0  # a real outflow of energy
    assert np.all(np.abs(ds.total_energy.values - energy0 - crossed) <= 0.01 * energy0)


def test_momentum_in_a_closed_tube_is_the_wall_impulse():
    """Sod in a closed tube: until the waves reach the walls, the walls hold P = 1 and
    P = 0.1, so the gas gains z momentum (1 − 0.1) A t (A = 0.01 cm² per cm of depth)."""
    ds = run(load_scene("sod_z", {"time.outputs": [0.05, 0.1, 0.2]}))
    exact = 0.9 * 0.01 * ds.time.values
    np.testing.assert_allclose(ds.momentum_z.values, exact, rtol=1e-12)
    np.testing.assert_allclose(ds.boundary_momentum_z_in.values, exact, rtol=1e-12)
    np.testing.assert_array_equal(ds.boundary_work_in.values, 0.0)  # walls do no work


def test_momentum_is_conserved_while_the_walls_see_only_ambient_gas():
    """A dense blob moving diagonally in a box at uniform pressure: until its waves reach the
    walls their pressures balance, so total momentum must stay constant to round-off. (The
    numerical stencil spreads two cells per step; the walls' pressure, still exactly ambient,
    shows it has not reached them.)"""
    ds = run(scene_from_document({
        "grid": {"nr": 40, "nz": 40, "r": [0.0, 1.0], "z": [0.0, 1.0], "geometry": "planar"},
        "time": {"end": 0.06, "outputs": [0.0, 0.03, 0.06]},
        "materials": GAS,
        "regions": [
            {"name": "air", "material": "gas", "r": [0.0, 1.0], "z": [0.0, 1.0],
             "density": 1.0, "pressure": 1.0},
            {"name": "blob", "material": "gas", "r": [0.4, 0.6], "z": [0.4, 0.6],
             "density": 4.0, "pressure": 1.0, "velocity_r": 0.3, "velocity_z": -0.2},
        ],
        "boundaries": WALLS,
        "output": {"fields": ["pressure"]},
    }))
    blob = 4.0 * 0.2 * 0.2  # g per cm of depth
    for name, velocity in (("momentum_r", 0.3), ("momentum_z", -0.2)):
        history = ds[name].values
        assert history[0] == pytest.approx(blob * velocity, rel=1e-12)
        np.testing.assert_allclose(history, history[0], rtol=1e-12)
    np.testing.assert_array_equal(ds.pressure.values[-1][:, [0, -1]], 1.0)  # walls untouched
