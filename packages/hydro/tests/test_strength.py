"""Von Mises: radial return onto the yield surface, shear modulus from ν and K0."""

import math

import numpy as np
import pytest

from hydro.materials import Material, MieGruneisen, VonMises, layout
from hydro.materials import strength as st
from hydro.materials.reference import radial_return_reference

Y = 9.45e9


def _deviator(rng, scale):
    s_rr, s_zz, s_rz = rng.standard_normal(3) * scale
    return np.array([s_rr, s_zz, -(s_rr + s_zz), s_rz])


def test_trial_outside_lands_on_yield_surface():
    rng = np.random.default_rng(3)
    for _ in range(50):
        trial = _deviator(rng, 3 * Y)
        if st.von_mises_stress(*trial) <= Y:
            continue
        *out, scale = st.radial_return(*trial, Y)
        out = np.array(out)
        assert math.sqrt(1.5 * (out[:3] @ out[:3] + 2 * out[3] ** 2)) == pytest.approx(Y, rel=1e-12)
        assert 0.0 < scale < 1.0
        np.testing.assert_allclose(out, trial * scale, rtol=1e-12)  # radial: same direction
        assert abs(out[:3].sum()) <= 1e-15 * Y  # stays deviatoric
        np.testing.assert_allclose(out, radial_return_reference(trial, Y), rtol=1e-12)


def test_trial_inside_is_untouched():
    rng = np.random.default_rng(4)
    for _ in range(50):
        trial = _deviator(rng, 0.1 * Y)
        assert st.von_mises_stress(*trial) < Y
        *out, scale = st.radial_return(*trial, Y)
        assert scale == 1.0
        assert tuple(out) == tuple(trial)
        np.testing.assert_array_equal(radial_return_reference(trial, Y), trial)


def test_uniaxial_stress_yields_at_y():
    # uniaxial σ_zz = σ: deviator (−σ/3, 2σ/3, −σ/3, 0), von Mises stress |σ|
    sigma = 1.7 * Y
    assert st.von_mises_stress(-sigma / 3, 2 * sigma / 3, -sigma / 3, 0.0) == pytest.approx(sigma)
    # pure shear τ: σ_eq = √3 τ
    assert st.von_mises_stress(0.0, 0.0, 0.0, 1e9) == pytest.approx(math.sqrt(3) * 1e9)


def test_zero_yield_is_a_fluid():
    *out, scale = st.radial_return(1e9, -2e9, 1e9, 5e8, 0.0)
    assert out == [0.0, 0.0, 0.0, 0.0] and scale == 0.0


def test_shear_modulus_from_poisson_and_bulk_modulus():
    steel = MieGruneisen(rho0=7.81, cs=4.58e5, s=1.49, gamma0=1.69, cv=5.091e10)
    vm = VonMises(poisson_ratio=0.3, yield_strength=Y)
    k = steel.bulk_modulus
    g = vm.shear_modulus(k)
    # isotropic elasticity: Young's modulus E = 3K(1 − 2ν) = 2G(1 + ν)
    assert 2 * g * 1.3 == pytest.approx(3 * k * 0.4, rel=1e-12)
    assert VonMises(0.25, Y).shear_modulus(k) == pytest.approx(0.6 * k, rel=1e-12)
    assert VonMises(0.0, Y).shear_modulus(k) == pytest.approx(1.5 * k, rel=1e-12)
    packed = Material("steel", steel, strength=vm).strength_params
    assert packed[layout.VM_SHEAR_MODULUS] == pytest.approx(g, rel=1e-12)
    assert packed[layout.VM_YIELD] == Y
