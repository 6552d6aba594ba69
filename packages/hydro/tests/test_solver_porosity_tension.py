"""Tension cutoff (`hydro.solver.cell_physics.tension`): spall instead of unbounded tension.

Two steel plates in contact flying apart at ±1e4 cm/s (void outside them). Without a cutoff the
contact would sit at P* ≈ −ρ0 c0 u = −3.6e10 dyne/cm²; with steel's default limit
P_min = −0.01 ρ0 cs² = −1.64e10 the plates separate: each inner face is a free surface at
P_min, so the material behind the release moves at ∓(u − Δu), Δu = ∫_{P_min}^0 dP/(ρc) along
the isentrope from the reference state (integrated here with the EoS point functions), and the
gap between them opens at 2(u − Δu). A scene-set `tension_limit` replaces the default: a less
negative one pulls back less and opens a wider gap; `"none"` lets the contact carry P*.
"""

from __future__ import annotations

import numpy as np
import pytest

from hydro.materials import eos as eos_point
from hydro.scene import load_scene, scene_from_document
from hydro.solver.build import build_simulation
from hydro.solver.cell_physics.tension import cut_density, default_tension_limit, tension_cutoff

STEEL = {"model": "mie_gruneisen", "rho0": 7.81, "cs": 4.58e5, "s": 1.49, "gamma0": 1.69,
         "cv": 5.091e10}
U = 1.0e4


def _plates(tension_limit=None):
    steel = {"eos": STEEL}
    if tension_limit is not None:
        steel["tension_limit"] = tension_limit
    return scene_from_document({
        "name": "pull_apart", "description": "two steel plates flying apart",
        "grid": {"nr": 1, "nz": 220, "r": [0.0, 0.01], "z": [0.0, 2.2], "geometry": "planar"},
        "time": {"end": 1.0e-6, "outputs": [1.0e-6], "cfl": 0.5},
        "materials": {"steel": steel},
        "regions": [
            {"name": "left", "material": "steel", "r": [0.0, 1.0], "z": [0.1, 1.1],
             "velocity_z": -U},
            {"name": "right", "material": "steel", "r": [0.0, 1.0], "z": [1.1, 2.1],
             "velocity_z": U},
        ],
        "boundaries": {"r_min": "reflect", "r_max": "reflect", "z_min": "outflow",
                       "z_max": "outflow"},
        "output": {"fields": ["pressure"]},
    })


def _isentrope_pullback(material, p_min: float, steps: int = 20000) -> float:
    """Δu = ∫ c dρ/ρ (cm/s) along the isentrope from (ρ0, E = 0) down to P = p_min."""
    eid, ep = material.eos_id, material.eos_params
    rho0 = material.reference_density
    rho_end = cut_density(eid, ep, 1.0, 0.5 * rho0, 0.0, p_min)  # a start below the state
    h = (rho_end - rho0) / steps
    rho, e, du = rho0, 0.0, 0.0
    for _ in range(steps):  # midpoint rule in ρ, dE = P dρ/ρ²
        p = eos_point.pressure(eid, ep, rho, e)
        rm, em = rho + 0.5 * h, e + 0.5 * h * p / rho ** 2
        pm = eos_point.pressure(eid, ep, rm, em)
        du -= np.sqrt(eos_point.sound_speed_squared(eid, ep, rm, em)) * h / rm
        e += h * pm / rm ** 2
        rho += h
    return du


def test_plates_pulled_apart_spall_at_the_tension_limit():
    scene = _plates()
    material = scene.materials["steel"]
    p_min = default_tension_limit(material)
    assert p_min == pytest.approx(-0.01 * 7.81 * 4.58e5 ** 2)
    sim = build_simulation(scene)
    before = sim.totals()
    sim.advance_to(scene.time.end)
    after = sim.totals()
    f = sim.fields()
    present = f["volume_fraction"][0] > 0.0
    assert sim.spall_cells > 0
    assert np.all(sim.mat.mat_pressure[0][2:-2, 2:-2][present] >= p_min * (1.0 + 1e-9))
    z = scene.grid.z_centres
    gap = (z > 1.0) & (z < 1.2)
    assert f["volume_fraction"][0, gap, 0].min() < 0.9  # a void opened between the plates
    du = _isentrope_pullback(material, p_min)
    assert du == pytest.approx(-p_min / (7.81 * 4.58e5), rel=0.01)  # the acoustic estimate
    behind = (z > 0.75) & (z < 1.0)  # the left plate behind the release from its inner face
    u_left = np.median(f["velocity_z"][behind, 0])
    assert u_left == pytest.approx(-U + du, abs=0.02 * du)
    assert after[0] == pytest.approx(before[0], rel=1e-13)  # mass
    assert after[3] + after[4] == pytest.approx(before[3] + before[4], rel=1e-12)  # energy


def _run_checking_each_step(scene):
    """Run `scene` to its end; the smallest steel pressure (dyne/cm²) after any step."""
    sim = build_simulation(scene)
    lowest = np.inf
    while sim.stats.time < scene.time.end * (1.0 - 1e-12):
        sim.step(scene.time.end)
        present = sim.mat.frac0[0][2:-2, 2:-2] > 0.0
        lowest = min(lowest, float(sim.mat.mat_pressure[0][2:-2, 2:-2][present].min()))
    return sim, lowest


def _gap_void(sim, scene) -> float:
    """Void width (cm) between the plates: Σ (1 − f) dz over the cells around the contact."""
    z = scene.grid.z_centres
    gap = (z > 1.0) & (z < 1.2)
    return float((1.0 - sim.fields()["volume_fraction"][0, gap, 0]).sum() * scene.grid.dz)


def test_scene_tension_limit_holds_the_pressure_and_widens_the_spall():
    p_min = -5.0e9  # less tension than steel's default −1.64e10
    scene = _plates(tension_limit=p_min)
    sim, lowest = _run_checking_each_step(scene)
    assert sim.spall_cells > 0
    assert lowest >= p_min * (1.0 + 1e-9)  # after every step, in every steel cell
    assert lowest <= p_min * (1.0 - 1e-9)  # and the cutoff did act at that limit
    du = _isentrope_pullback(scene.materials["steel"], p_min)
    t = scene.time.end
    gap = _gap_void(sim, scene)
    assert gap == pytest.approx(2.0 * (U - du) * t, rel=0.05)
    z = scene.grid.z_centres
    u_left = np.median(sim.fields()["velocity_z"][(z > 0.75) & (z < 1.0), 0])
    assert u_left == pytest.approx(-U + du, abs=0.03 * du)
    default = _plates()
    sim_default, lowest_default = _run_checking_each_step(default)
    assert lowest_default < p_min  # the default limit lets the steel pull harder
    assert gap > 1.3 * _gap_void(sim_default, default)  # so its spall opens less


def test_tension_limit_none_lets_the_contact_carry_the_full_tension():
    scene = _plates(tension_limit="none")
    sim, lowest = _run_checking_each_step(scene)
    assert sim.spall_cells == 0
    assert lowest < -0.9 * 7.81 * 4.58e5 * U  # P* ≈ −ρ0 c0 u, far below the default limit
    assert _gap_void(sim, scene) < 1e-12  # no spall: the plates stay in contact


@pytest.mark.parametrize("porous", [False, True])
def test_cutoff_puts_the_material_at_its_limit_keeping_mass_energy_and_volume(porous):
    scene = load_scene("porous_piston")
    if porous:
        material = scene.materials["aluminum"]
    else:
        material = load_scene("impact_steel_aluminium").materials["steel"]
    eid, ep, pp = material.eos_id, material.eos_params, material.porosity_params
    p_min = default_tension_limit(material)
    shape = (5, 5)
    a0 = material.initial_alpha
    rho = np.full(shape, 0.98 * material.reference_density)  # stretched: P < p_min
    ener = np.full(shape, 1.0e6)
    alpha = np.full(shape, a0)
    frac = np.full(shape, 0.7)
    void = 1.0 - frac
    p = np.array([[eos_point.pressure(eid, ep, a0 * r, e) / a0 for r, e in
                   zip(rr, ee, strict=True)] for rr, ee in zip(rho, ener, strict=True)])
    assert p[2, 2] < p_min
    c = np.zeros(shape)
    mass0, e0 = frac * rho, ener.copy()
    count = tension_cutoff(eid, ep, pp, porous, p_min, frac, void, rho, ener, alpha, p, c, 1, 1)
    assert count == 1  # the one interior cell (2 ghost layers all round)
    assert p[2, 2] == pytest.approx(p_min, rel=1e-10)
    assert frac[2, 2] * rho[2, 2] == pytest.approx(mass0[2, 2], rel=1e-12)
    assert ener[2, 2] == e0[2, 2]
    assert frac[2, 2] + void[2, 2] == pytest.approx(1.0, abs=1e-15)
    assert void[2, 2] > 0.3 and c[2, 2] > 0.0
    assert 1.0 <= alpha[2, 2] <= a0


@pytest.mark.parametrize(("limit", "multi"), [(None, False), ("none", False), (-5.0e9, True)])
def test_a_scene_set_finite_limit_sends_one_material_to_the_multi_material_path(limit, multi):
    from hydro.solver.build import needs_multi_material
    from hydro.solver.multi import MultiMaterialSimulation

    steel = {"eos": STEEL} if limit is None else {"eos": STEEL, "tension_limit": limit}
    scene = scene_from_document({
        "grid": {"nr": 1, "nz": 8, "r": [0.0, 0.01], "z": [0.0, 0.08], "geometry": "planar"},
        "time": {"end": 1.0e-8}, "materials": {"steel": steel},
        "regions": [{"name": "all", "material": "steel", "r": [0.0, 1.0], "z": [0.0, 1.0]}],
        "boundaries": {"r_min": "reflect", "r_max": "reflect"},
    })
    assert needs_multi_material(scene) is multi
    assert isinstance(build_simulation(scene), MultiMaterialSimulation) is multi
