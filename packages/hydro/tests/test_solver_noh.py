"""Noh's implosion against its exact solution (`hydro.exact.Noh`), through the inflow boundary.

Cylindrical (the built-in `noh_cylindrical`: γ = 5/3, ρ0 = 1, u0 = 1 toward the axis, t = 0.6,
shock at D t = 0.2, post-shock density 16): the plateau away from the axis, the shock radius,
the time-dependent inflow of the exact pre-shock state, energy and mass with the boundary fluxes
counted. Planar (constant inflow, a reflecting wall at r = 0): post-shock density 4. And the
inflow boundary on a z side against the exact Riemann solution of its state and the gas inside.
"""

from __future__ import annotations

import numba
import numpy as np
import pytest

from hydro import load_scene, run
from hydro.exact import PrimitiveState, ideal_gas_riemann
from hydro.exact.norms import error_norms
from hydro.scene import scene_from_document
from hydro.scenes.noh_cylindrical import exact_solution
from hydro.solver import SingleMaterialSimulation
from hydro.solver.diagnostics import INTERNAL_ENERGY, KINETIC_ENERGY, MASS

T_END = 0.6
CELLS = (100, 200, 400)
# Resolution studies take minutes as plain Python (`nox -s nojit`); the kernels they use are
# exercised there by the single-grid tests of this file.
needs_jit = pytest.mark.skipif(numba.config.DISABLE_JIT, reason="resolution study: too slow "
                               "without JIT")


def _noh(nr: int):
    return load_scene("noh_cylindrical", {"grid.nr": nr, "grid.z": [0.0, 1.0 / nr]})


def _initial(scene) -> np.ndarray:
    return SingleMaterialSimulation(scene, scene.materials["gas"]).totals()


@pytest.fixture(scope="module")
def runs():
    return {n: run(_noh(n)) for n in CELLS}


def _plateau(ds, exact):
    """Density of the cells with 0.25 R ≤ r ≤ 0.85 R: the shocked gas away from the axis (the
    first cells hold the wall-heating dip of every artificial-viscosity code, Noh 1987)."""
    rho, r = ds.density.values[-1, 0], ds.r.values
    radius = exact.shock_radius(T_END)
    return rho[(r >= 0.25 * radius) & (r <= 0.85 * radius)]


@needs_jit
def test_post_shock_density_is_16_within_5_percent_on_the_finest_grid(runs):
    exact = exact_solution(_noh(100))
    assert exact.post_shock_density == pytest.approx(16.0)
    plateau = _plateau(runs[400], exact)
    assert plateau.size >= 40
    assert np.all(np.abs(plateau / 16.0 - 1.0) <= 0.05)


@needs_jit
def test_plateau_error_decreases_with_resolution(runs):
    exact = exact_solution(_noh(100))
    errors = [np.mean(np.abs(_plateau(runs[n], exact) / 16.0 - 1.0)) for n in CELLS]
    assert errors[0] > errors[1] > errors[2]


@needs_jit
def test_shock_radius_is_t_over_3_within_two_cells(runs):
    for n, ds in runs.items():
        rho, r = ds.density.values[-1, 0], ds.r.values
        face = np.argmax(rho[:-1] - rho[1:])  # steepest drop, between cells face and face + 1
        radius = 0.5 * (r[face] + r[face + 1])
        # the steepest drop sits on a face, so the error is a whole number of cells (up to the
        # round-off of the face positions)
        assert abs(radius - T_END / 3.0) <= 2.0 / n * (1.0 + 1.0e-9), n


@needs_jit
def test_energy_and_mass_balance_with_the_boundary_fluxes(runs):
    """Grid contents minus what entered through r_max equal the initial contents (the scheme
    conserves both exactly, the inflow's kinetic energy and mass included)."""
    for n, ds in runs.items():
        start = _initial(_noh(n))  # over the full 2π, as the dataset
        energy0 = start[INTERNAL_ENERGY] + start[KINETIC_ENERGY]
        entered = (ds.boundary_internal_energy_in + ds.boundary_kinetic_energy_in
                   + ds.boundary_work_in).values
        assert np.all(np.abs((ds.total_energy.values - entered) / energy0 - 1.0) <= 1e-10)
        mass = ds.total_mass.values - ds.boundary_mass_in.values
        assert np.all(np.abs(mass / start[MASS] - 1.0) <= 1e-12)
        assert ds.boundary_mass_in.values[-1] > 0.5 * start[MASS]  # a lot came in


@needs_jit
def test_no_negative_density_or_energy(runs):
    """ρ > 0 and E ≥ 0 (P = (γ − 1) ρ E ≥ 0) up to the round-off of the cold gas."""
    for ds in runs.values():
        assert np.all(ds.density.values > 0.0)
        assert ds.pressure.values.min() >= -1e-14  # ρ0 u0² = 1: round-off only
        assert np.all(np.isfinite(ds.pressure.values))


def test_inflow_feeds_the_exact_time_dependent_pre_shock_state():
    """The scene module's profile keeps the convergent pre-shock flow exact up to r_max; a
    constant inflow state (ρ0) instead starts a density deficit at r_max that runs inward."""
    scene = _noh(100)
    r = scene.grid.r_centres
    outside = r > 0.35  # ahead of the shock and its foot
    exact = 1.0 + T_END / r[outside]
    errors = {}
    for name, profiles in (("exact", None), ("constant", {})):
        sim = SingleMaterialSimulation(scene, scene.materials["gas"], inflow=profiles)
        sim.advance_to(T_END)
        errors[name] = np.max(np.abs(sim.fields()["density"][0, outside] / exact - 1.0))
    assert errors["exact"] < 0.01
    assert errors["constant"] > 0.3  # R/r instead of (r + t)/r where the deficit has come


def _planar_noh(nr: int) -> dict:
    return {
        "grid": {"nr": nr, "nz": 1, "r": [0.0, 1.0], "z": [0.0, 1.0 / nr], "geometry": "planar"},
        "time": {"end": T_END},
        "materials": {"gas": {"eos": {"model": "ideal_gas", "gamma": 5.0 / 3.0, "cv": 1.0}}},
        "regions": [{"name": "gas", "material": "gas", "r": [0.0, 1.0], "z": [0.0, 1.0],
                     "density": 1.0, "velocity_r": -1.0, "pressure": 0.0}],
        "boundaries": {"r_min": "reflect", "z_min": "reflect", "z_max": "reflect",
                       "r_max": {"kind": "inflow", "material": "gas", "density": 1.0,
                                 "velocity_r": -1.0}},
    }


def test_planar_noh_with_a_constant_inflow():
    """Planar Noh: the inflow state is constant in time; post-shock density (γ+1)/(γ−1) = 4
    within 2% away from the wall, shock at t/3 within a cell, energy with fluxes conserved."""
    nr = 100
    scene = scene_from_document(_planar_noh(nr))
    ds = run(scene)
    rho, r = ds.density.values[-1, 0], ds.r.values
    plateau = rho[(r >= 0.05) & (r <= 0.17)]
    assert np.all(np.abs(plateau / 4.0 - 1.0) <= 0.02)
    face = np.argmax(rho[:-1] - rho[1:])
    assert abs(0.5 * (r[face] + r[face + 1]) - T_END / 3.0) <= 1.0 / nr
    start = _initial(scene)
    entered = (ds.boundary_internal_energy_in + ds.boundary_kinetic_energy_in
               + ds.boundary_work_in).values[-1]
    energy = ds.total_energy.values[-1] - entered
    assert energy == pytest.approx(start[INTERNAL_ENERGY] + start[KINETIC_ENERGY], rel=1e-10)


INFLOW = PrimitiveState(1.0, 2.0, 0.4)  # supersonic (c = 0.75): every wave runs into the grid
RESTING = PrimitiveState(0.5, 0.0, 0.2)


def _riemann_inflow(nz: int) -> dict:
    return {
        "grid": {"nr": 1, "nz": nz, "r": [0.0, 1.0 / nz], "z": [0.0, 1.0], "geometry": "planar"},
        "time": {"end": 0.25, "outputs": [0.0, 0.25]},
        "materials": {"gas": {"eos": {"model": "ideal_gas", "gamma": 1.4, "cv": 1.0}}},
        "regions": [{"name": "gas", "material": "gas", "r": [0.0, 1.0], "z": [0.0, 1.0],
                     "density": RESTING.rho, "pressure": RESTING.p}],
        "boundaries": {"r_min": "reflect", "r_max": "reflect", "z_max": "outflow",
                       "z_min": {"kind": "inflow", "material": "gas", "density": INFLOW.rho,
                                 "velocity_z": INFLOW.u, "pressure": INFLOW.p}},
    }


@needs_jit
def test_inflow_on_a_z_side_is_the_riemann_problem_of_its_state():
    """Gas at rest fed through z_min by a supersonic inflow: the solution in z > 0 is the exact
    Riemann solution of (inflow | gas) at z = 0, since all its waves move up. Density L1 falls
    at order ≥ 0.6 (Sod's bound: shock and contact), the cells next to the side keep the
    inflow state, and mass, z momentum and energy balance with what came through the side."""
    exact = ideal_gas_riemann(INFLOW, RESTING, 1.4)
    assert min(exact.breakpoints(0.25, 0.0)) > 0.0
    errors = []
    for nz in (100, 200, 400):
        ds = run(scene_from_document(_riemann_inflow(nz)))
        rho = ds.density.values[-1, :, 0]
        errors.append(error_norms(rho, np.linspace(0.0, 1.0, nz + 1),
                                  lambda z: exact.sample(z, 0.25, 0.0).rho,
                                  breakpoints=exact.breakpoints(0.25, 0.0)).l1)
        near = ds.z.values < 0.05  # a third of the way to the first wave at t = 0.25
        assert np.all(np.abs(rho[near] / INFLOW.rho - 1.0) <= 1e-6)
        entered = (ds.boundary_internal_energy_in + ds.boundary_kinetic_energy_in
                   + ds.boundary_work_in).values
        energy = ds.total_energy.values - entered
        assert energy[-1] == pytest.approx(energy[0], rel=1e-12)
        mass = ds.total_mass.values - ds.boundary_mass_in.values
        assert mass[-1] == pytest.approx(mass[0], rel=1e-12)
        momentum = ds.momentum_z.values - ds.boundary_momentum_z_in.values
        assert momentum[-1] == pytest.approx(momentum[0], rel=1e-9)
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders >= 0.6)
