"""Von Mises strength in the solver: kernels against NumPy references, energy conservation,
and the elastic–plastic piston against `hydro.exact.elastic_plastic_piston`.

The piston (`scenes/elastic_plastic_piston.toml`: solid aluminium, ν = 0.33, Y = 3e9 dyne/cm²,
moving at 3e4 cm/s onto a wall) must give the elastic precursor's speed (the exact elastic
shock, and √((K + 4G/3)/ρ0) of linear elasticity) and amplitude, the plastic wave's speed and
the final state within 2%.
"""

from __future__ import annotations

import math

import numba
import numpy as np
import pytest

from hydro.exact import elastic_plastic_piston
from hydro.materials import layout as ML
from hydro.scene import Grid, load_scene, scene_from_document
from hydro.solver.build import build_simulation
from hydro.solver.cell_physics import strength_kernels as sk
from hydro.solver.grid.layout import NG
from hydro.solver.grid.mesh import build_mesh
from hydro.solver.multi import MultiMaterialSimulation

UP = 3.0e4  # cm/s, the scene's piston speed
RNG_SEED = 20261212
#: whole-solver runs: minutes as plain Python (`nox -s nojit` runs the kernel tests)
needs_jit = pytest.mark.skipif(numba.config.DISABLE_JIT, reason="solver run: too slow without JIT")


# ---- NumPy references ------------------------------------------------------------------------
def _reference_update(s, rot, rates, shear, y, dt):
    """Trial stress with the Jaumann terms, then radial return (one cell; NumPy)."""
    drr, dzz, dtt, drz, w = rates
    dev = np.array([drr, dzz, dtt, drz]) - np.array([1.0, 1.0, 1.0, 0.0]) * (drr + dzz + dtt) / 3
    spin = np.array([2.0 * w * rot[3], -2.0 * w * rot[3], 0.0, w * (rot[1] - rot[0])])
    trial = s + dt * (2.0 * shear * dev + spin)
    seq = math.sqrt(1.5 * (trial[0] ** 2 + trial[1] ** 2 + trial[2] ** 2 + 2.0 * trial[3] ** 2))
    return trial * min(1.0, y / seq) if seq > 0.0 else trial


def _grid(geometry: str, nr: int = 6, nz: int = 5):
    r0 = 0.0 if geometry == "cylindrical" else 0.3
    return build_mesh(Grid(nr=nr, nz=nz, r=(r0, 1.5), z=(0.0, 1.0), geometry=geometry))


@pytest.mark.parametrize("geometry", ["planar", "cylindrical"])
def test_strain_rates_of_a_linear_velocity_field_are_exact(geometry):
    m = _grid(geometry)
    a, b, c, d = 0.7, -0.4, 1.3, 0.25  # u_r = a r + b z, u_z = c r + d z (1/s)
    r_node = m.r_cell[0] - 0.5 * m.dr + np.arange(m.r_cell.size + 1) * m.dr
    z_node = m.z_cell[0] - 0.5 * m.dz + np.arange(m.z_cell.size + 1) * m.dz
    rr, zz = np.meshgrid(r_node, z_node)
    u, w = a * rr + b * zz, c * rr + d * zz
    if geometry == "cylindrical":
        u = a * rr  # an r-velocity with b ≠ 0 is not a motion of an axisymmetric body at r = 0
        b_used = 0.0
    else:
        b_used = b
    rate = np.zeros((sk.N_RATE, *m.volume.shape))
    sk.strain_rates(u, w, u, w, m.volume, m.area_r, m.dr, m.dz, rate, m.nr, m.nz)
    inner = (slice(None), *m.interior)
    got = rate[inner]
    np.testing.assert_allclose(got[sk.D_RR], a, rtol=1e-12)
    np.testing.assert_allclose(got[sk.D_ZZ], d, rtol=1e-12)
    np.testing.assert_allclose(got[sk.D_RZ], 0.5 * (b_used + c), rtol=1e-12)
    np.testing.assert_allclose(got[sk.SPIN], 0.5 * (b_used - c), rtol=1e-12)
    # hoop strain u_r/r at the cell: exactly a for u_r = a r (cylindrical), 0 planar
    np.testing.assert_allclose(got[sk.D_TT], a if geometry == "cylindrical" else 0.0,
                               atol=1e-12)


def test_update_stress_matches_the_numpy_reference_and_stays_on_the_yield_surface():
    rng = np.random.default_rng(RNG_SEED)
    m = _grid("planar", nr=7, nz=6)
    shape = m.volume.shape
    ns, shear, y, dt = 1, 2.9e11, 3.0e9, 2.0e-9
    base = np.zeros((ns, sk.N_STRESS, *shape))
    tr = rng.normal(0.0, 1.0e9, (3, *shape))
    base[0, ML.S_RR], base[0, ML.S_ZZ] = tr[0], tr[1]
    base[0, ML.S_TT] = -(tr[0] + tr[1])
    base[0, ML.S_RZ] = tr[2]
    rot = base + rng.normal(0.0, 1.0e8, base.shape)
    rate = rng.normal(0.0, 3.0e3, (sk.N_RATE, *shape))
    frac = np.ones((2, *shape))
    frac[0, NG, NG] = 0.0  # absent material: no stress
    out = np.zeros_like(base)
    sk.update_stress(dt, rate, base, rot, frac, np.array([0]), np.array([shear]),
                     np.array([y]), out, m.nr, m.nz)
    plastic = 0
    for k in range(NG, NG + m.nz):
        for j in range(NG, NG + m.nr):
            if k == NG and j == NG:
                assert np.all(out[0, :, k, j] == 0.0)
                continue
            want = _reference_update(base[0, :, k, j], rot[0, :, k, j], rate[:, k, j], shear,
                                     y, dt)
            np.testing.assert_allclose(out[0, :, k, j], want, rtol=1e-12, atol=1e-3)
            s = out[0, :, k, j]
            seq = math.sqrt(1.5 * (s[0] ** 2 + s[1] ** 2 + s[2] ** 2 + 2.0 * s[3] ** 2))
            assert seq <= y * (1.0 + 1e-12)
            plastic += seq > y * (1.0 - 1e-12)
            assert abs(s[0] + s[1] + s[2]) <= 1e-6 * y  # stays deviatoric
    assert 0 < plastic < m.nr * m.nz - 1  # both branches were exercised


def test_jaumann_rate_rotates_the_stress_with_the_spin():
    """Pure spin ω for a time T: s(T) = R s0 Rᵀ with R the rotation by ωT; the corrector's
    midpoint (rotated with the half-step stress) is second order."""
    m = _grid("planar", nr=1, nz=1)
    shape = m.volume.shape
    omega, total, steps = 2.0e5, 4.0e-6, 400  # a rotation by 0.8 rad
    dt = total / steps
    s = np.zeros((1, sk.N_STRESS, *shape))
    s0 = np.array([2.0e9, -0.5e9, -1.5e9, 0.7e9])
    s[0, :, NG, NG] = s0
    rate = np.zeros((sk.N_RATE, *shape))
    rate[sk.SPIN] = omega
    frac = np.ones((2, *shape))
    args = (frac, np.array([0]), np.array([2.9e11]), np.array([1.0e12]))
    half, new = np.zeros_like(s), np.zeros_like(s)
    for _ in range(steps):
        sk.update_stress(0.5 * dt, rate, s, s, *args, half, m.nr, m.nz)
        sk.update_stress(dt, rate, s, half, *args, new, m.nr, m.nz)
        s[:] = new
    th = omega * total
    rot = np.array([[math.cos(th), math.sin(th)], [-math.sin(th), math.cos(th)]])
    t0 = np.array([[s0[0], s0[3]], [s0[3], s0[1]]])
    want = rot @ t0 @ rot.T
    got = s[0, :, NG, NG]
    np.testing.assert_allclose([got[0], got[1], got[3]], [want[0, 0], want[1, 1], want[0, 1]],
                               rtol=0, atol=2e-5 * np.abs(s0).max())
    assert got[2] == s0[2]  # the hoop component does not rotate


# ---- whole-solver checks -------------------------------------------------------------------
def _box(geometry: str) -> dict:
    """A closed box of aluminium with strength: a fast block inside it shears and yields the
    material around it (2D flow, all four stress components)."""
    al = {"model": "mie_gruneisen", "rho0": 2.771, "cs": 5.206e5, "s": 1.352, "gamma0": 2.274,
          "cv": 1.0e11}
    return {
        "grid": {"nr": 20, "nz": 20, "r": [0.0, 1.0], "z": [0.0, 1.0], "geometry": geometry},
        "time": {"end": 1.0e-6, "cfl": 0.5},
        "materials": {"al": {"eos": al, "strength": {"model": "von_mises",
                                                      "poisson_ratio": 0.33,
                                                      "yield_strength": 3.0e9}}},
        "regions": [{"name": "all", "material": "al", "r": [0.0, 1.0], "z": [0.0, 1.0]},
                    {"name": "block", "material": "al", "r": [0.0, 0.4], "z": [0.3, 0.6],
                     "velocity_z": 2.0e4, "velocity_r": 1.0e4}],
        "boundaries": {"r_min": "axis" if geometry == "cylindrical" else "reflect",
                       "r_max": "reflect", "z_min": "reflect", "z_max": "reflect"},
    }


@pytest.mark.parametrize(("geometry", "end", "tol"), [
    ("planar", 2.5e-7, 1e-13), ("cylindrical", 2.5e-7, 1e-13),
    # once the waves reach the outer walls: planar still round-off; cylindrical picks up the
    # wall ghosts' drift that the pressure alone gives too (the ghost cells beyond r_max are not
    # mirrored volumes; 1.1e-9 without strength, 7.9e-9 with it)
    ("planar", 1.0e-6, 1e-13), ("cylindrical", 1.0e-6, 2e-8)])
def test_stress_work_and_forces_conserve_total_energy(geometry, end, tol):
    """The forces are the transpose of the stress work: total energy to round-off while the
    waves stay off the walls (the axis included)."""
    sim = build_simulation(scene_from_document(_box(geometry)))
    assert isinstance(sim, MultiMaterialSimulation) and sim.strength is not None
    before = sim.totals()
    sim.advance_to(end)
    after = sim.totals()
    dev = sim.strength.deviator(sim.mat.frac0, sim.mesh)
    seq = np.sqrt(1.5 * (dev[0] ** 2 + dev[1] ** 2 + dev[2] ** 2 + 2.0 * dev[3] ** 2))
    assert seq.max() == pytest.approx(3.0e9, rel=1e-3)  # it yielded (the remap mixes)
    assert seq.max() <= 3.0e9 * (1.0 + 1e-12)
    assert np.abs(dev[3]).max() > 0.1 * 3.0e9  # and sheared
    e0 = before[3] + before[4]
    assert abs(after[3] + after[4] - e0) <= tol * e0
    assert after[0] == pytest.approx(before[0], rel=1e-13)


def test_a_uniform_material_at_rest_next_to_the_axis_stays_at_rest():
    doc = _box("cylindrical")
    doc["regions"] = doc["regions"][:1]
    sim = build_simulation(scene_from_document(doc))
    sim.advance_to(2.0e-7)
    assert np.abs(sim.state.vel_r0).max() == 0.0 and np.abs(sim.state.vel_z0).max() == 0.0


def test_a_scene_without_strength_calls_no_strength_code():
    sim = build_simulation(load_scene("impact_steel_aluminium"))
    assert isinstance(sim, MultiMaterialSimulation) and sim.strength is None


# ---- the elastic–plastic piston -------------------------------------------------------------
def _crossing(z, sigma, level):
    """Largest z at which σ (falling toward +z ahead of the wave) crosses `level` (cm)."""
    above = np.flatnonzero(sigma >= level)
    k = above.max()
    return z[k] + (z[k + 1] - z[k]) * (sigma[k] - level) / (sigma[k] - sigma[k + 1])


@pytest.fixture(scope="module")
def piston():
    scene = load_scene("elastic_plastic_piston")
    sim = build_simulation(scene)
    out = {}
    for t in scene.time.outputs:
        sim.advance_to(t)
        f = sim.fields()
        dev = sim.strength.deviator(sim.mat.frac0, sim.mesh)
        out[t] = (f["pressure"][:, 0] - dev[ML.S_ZZ, :, 0], f["density"][:, 0],
                  f["velocity_z"][:, 0])
    exact = elastic_plastic_piston(scene.materials["aluminum"], UP)
    return scene, sim.mesh.z_cell[NG:-NG], out, exact


@needs_jit
def test_piston_is_two_waves_of_the_exact_solution(piston):
    _, _, _, exact = piston
    assert exact.regime == "two_wave"


@needs_jit
def test_elastic_precursor_speed_and_amplitude(piston):
    scene, z, out, exact = piston
    (t1, t2) = scene.time.outputs
    hel = exact.hel
    level = 0.5 * hel.state.sigma
    speed = (_crossing(z, out[t2][0], level) - _crossing(z, out[t1][0], level)) / (t2 - t1) + UP
    assert speed == pytest.approx(hel.speed, rel=0.02)
    assert speed == pytest.approx(hel.c_l, rel=0.02)  # √((K + 4G/3)/ρ0)
    plastic = exact.train.front("plastic")
    sigma = out[t2][0]
    between = (z > (plastic.speed - UP) * t2 + 0.03) & (z < (hel.speed - UP) * t2 - 0.03)
    assert between.sum() >= 20
    np.testing.assert_allclose(sigma[between], hel.state.sigma, rtol=0.02)
    np.testing.assert_allclose(out[t2][1][between], hel.state.rho, rtol=0.02)
    np.testing.assert_allclose(out[t2][2][between], hel.state.u - UP, rtol=0.02)


@needs_jit
def test_plastic_wave_speed_and_final_state(piston):
    scene, z, out, exact = piston
    (t1, t2) = scene.time.outputs
    final, plastic = exact.train.final, exact.train.front("plastic")
    level = 0.5 * (exact.hel.state.sigma + final.sigma)
    speed = (_crossing(z, out[t2][0], level) - _crossing(z, out[t1][0], level)) / (t2 - t1) + UP
    assert speed == pytest.approx(plastic.speed, rel=0.02)
    behind = (z > 3.0 * scene.grid.dz) & (z < (plastic.speed - UP) * t2 - 0.05)
    assert behind.sum() >= 100
    sigma, rho, w = (a[behind] for a in out[t2])
    np.testing.assert_allclose(sigma, final.sigma, rtol=0.02)
    np.testing.assert_allclose(rho, final.rho, rtol=0.02)
    assert np.abs(w).max() <= 0.02 * UP  # at rest with the wall (the piston face)
