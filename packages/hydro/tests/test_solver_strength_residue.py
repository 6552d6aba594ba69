"""A round-off mass of a strength material must not reach its stress (the flyer-plate
blow-up at a corner of the paper's box).

A round-off velocity (1e-309 cm/s) at the steel case wall fluxed a subnormal steel mass
(~1e-320 g) into a neighbouring aluminium cell. The stress remap divided by it: 1/m = inf, a
steel stress 0·inf = NaN in a cell without steel, then 0·NaN = NaN in the cell deviator and
NaN node forces — "specific internal energy not finite" ten steps into the run, deep in the
quiet porous sample. Such a mass is a residue (`mixed_remap.FRAC_DROP`) and carries no stress.
"""

from __future__ import annotations

import numba
import numpy as np
import pytest

from hydro.scene import load_scene
from hydro.scenes.flyer_plate import overrides
from hydro.solver.build import build_simulation
from hydro.solver.cell_physics import strength_kernels as sk
from hydro.solver.cell_physics.strength_remap import remap_stress
from hydro.solver.grid.layout import NG

needs_jit = pytest.mark.skipif(numba.config.DISABLE_JIT, reason="solver run: too slow without JIT")

RHO = 7.81  # g/cm³, the donor material's density
VOLUME = 1.0e-2  # cm³, every cell's volume before the sweep
YIELD = 9.45e9  # dyne/cm²
#: donor deviator (s_rr, s_zz, s_θθ, s_rz), inside the yield surface (σ_eq = 4.5e9 < Y)
DONOR_STRESS = np.array([1.0e9, -2.0e9, 1.0e9, 3.0e8])


def _one_sweep(incoming_mass: float) -> np.ndarray:
    """Stress after an r-sweep of a row of three cells: a full donor at DONOR_STRESS, then two
    cells without the material; `incoming_mass` (g) crosses the donor's right face."""
    nr, nz = 3, 1
    shape = (nz + 2 * NG, nr + 2 * NG)
    k, j = NG, NG
    frac = np.zeros((2, *shape))
    frac[0, k, j] = 1.0
    frac[1] = 1.0 - frac[0]  # the rest void
    rho = np.full((1, *shape), RHO)
    pre_vol = np.full(shape, VOLUME)
    vol_flux = np.zeros((shape[0], shape[1] + 1))
    vol_flux[k, j + 1] = incoming_mass / RHO
    mflux = np.zeros((1, shape[0], shape[1] + 1))
    mflux[0, k, j + 1] = incoming_mass
    stress = np.zeros((1, sk.N_STRESS, *shape))
    stress[0, :, k, j] = DONOR_STRESS
    scratch = np.zeros((sk.N_STRESS + 2, *shape))
    remap_stress(vol_flux, frac, rho, pre_vol, mflux, np.array([0]), 0, 1, stress, scratch,
                 np.array([YIELD]), nr, nz)
    return stress[0, :, k, j:j + 3]


def test_a_subnormal_mass_into_an_empty_cell_carries_no_stress():
    out = _one_sweep(1.0e-320)  # subnormal: 1/m overflows to inf
    assert np.all(np.isfinite(out))
    assert np.array_equal(out[:, 1], np.zeros(sk.N_STRESS))
    np.testing.assert_allclose(out[:, 0], DONOR_STRESS, rtol=1e-12)


def test_a_real_mass_into_an_empty_cell_takes_the_donor_stress():
    # 1e-3 of the donor's mass: far above the residue floor, so Σ m s is carried exactly
    out = _one_sweep(1.0e-3 * RHO * VOLUME)
    np.testing.assert_allclose(out[:, 1], DONOR_STRESS, rtol=1e-12)
    np.testing.assert_allclose(out[:, 0], DONOR_STRESS, rtol=1e-12)
    assert np.array_equal(out[:, 2], np.zeros(sk.N_STRESS))


def test_update_stress_gives_an_absent_material_exactly_zero_even_from_garbage():
    nr, nz = 2, 1
    shape = (nz + 2 * NG, nr + 2 * NG)
    frac = np.zeros((2, *shape))
    frac[0, NG, NG] = 1.0
    base = np.zeros((1, sk.N_STRESS, *shape))
    base[0, :, NG, NG + 1] = np.nan  # what the old remap left in a cell without the material
    rate = np.zeros((sk.N_RATE, *shape))
    out = np.zeros_like(base)
    sk.update_stress(1e-8, rate, base, base, frac, np.array([0]), np.array([7.6e11]),
                     np.array([YIELD]), out, nr, nz)
    assert np.array_equal(out[0, :, NG, NG + 1], np.zeros(sk.N_STRESS))


@needs_jit
def test_flyer_plate_at_the_paper_box_corner_stays_finite():
    """The reported vector (high speed, 16 × 122) died at step 10, t = 0.35 µs."""
    vec = {"rho0": 2.707, "rho_p": 2.1, "cs": 525000.0, "s": 1.32, "gamma0": 2.48,
           "ps": 4.5e9, "pe": 4.0e8, "ce": 1.5e5, "n": 2.2}
    end = 0.6e-6
    scene = load_scene("flyer_plate", {**overrides("high", vec), "grid.nr": 16, "grid.nz": 122,
                                       "time.end": end, "time.outputs": [end]})
    sim = build_simulation(scene)
    sim.advance_to(end)
    assert sim.stats.steps > 10
    fields = sim.fields()
    for name in ("density", "energy", "pressure", "velocity_r", "velocity_z"):
        assert np.all(np.isfinite(fields[name])), name
    steel = scene.material_names.index("steel")
    deviator = sim.strength.material_deviator(steel, sim.mesh)
    absent = fields["volume_fraction"][steel] == 0.0
    assert np.all(deviator[:, absent] == 0.0)
