"""Elastic–plastic piston into solid aluminium with von Mises strength (uniaxial strain)."""

import math

import numpy as np
import pytest

from hydro.exact import (
    PlaneState,
    elastic_plastic_piston,
    hugoniot_elastic_limit,
    merge_velocity,
)
from hydro.materials import Material, MieGruneisen, VonMises, hugoniot_state
from hydro.materials.strength import von_mises_stress

# fig_density_rad_vis aluminium of the paper, solid, with documented strength parameters
AL_EOS = MieGruneisen(rho0=2.771, cs=5.206e5, s=1.352, gamma0=2.274, cv=1.0e11)
NU, Y = 0.33, 3.0e9
UP_TWO_WAVE = 3.0e4


def _al(y: float = Y, nu: float = NU) -> Material:
    return Material("al", AL_EOS, strength=VonMises(poisson_ratio=nu, yield_strength=y))


def _jumps(a: PlaneState, b: PlaneState, speed: float) -> tuple[float, float, float]:
    """Relative residuals of mass, momentum and energy conservation across a front."""
    m = a.rho * (speed - a.u)
    mass = (m - b.rho * (speed - b.u)) / m
    mom = (b.sigma - a.sigma - m * (b.u - a.u)) / max(abs(a.sigma), abs(b.sigma))
    de = 0.5 * (a.sigma + b.sigma) * (1.0 / a.rho - 1.0 / b.rho)
    energy = (b.e - a.e - de) / max(abs(b.e), abs(a.e), abs(de))
    return mass, mom, energy


def _moduli(nu: float = NU) -> tuple[float, float]:
    k0 = AL_EOS.rho0 * AL_EOS.cs**2
    return k0, 3.0 * k0 * (1.0 - 2.0 * nu) / (2.0 * (1.0 + nu))


def test_linear_elastic_speed_and_amplitude_formulas():
    k0, g = _moduli()
    hel = hugoniot_elastic_limit(_al())
    assert hel.shear_modulus == pytest.approx(g, rel=1e-12)
    assert hel.c_l == pytest.approx(math.sqrt((k0 + 4.0 * g / 3.0) / AL_EOS.rho0), rel=1e-12)
    assert hel.sigma_linear == pytest.approx(Y * (1.0 - NU) / (1.0 - 2.0 * NU), rel=1e-12)
    # the same amplitude from linear elasticity: (K0 + 4G/3) ε with ε = Y/(2G)
    assert hel.sigma_linear == pytest.approx((k0 + 4.0 * g / 3.0) * Y / (2.0 * g), rel=1e-12)


def test_hel_state_is_at_yield_in_uniaxial_strain():
    _, g = _moduli()
    hel = hugoniot_elastic_limit(_al())
    st = hel.state
    assert st.rho == pytest.approx(AL_EOS.rho0 * math.exp(Y / (2.0 * g)), rel=1e-12)
    s_zz = st.p - st.sigma
    assert s_zz == pytest.approx(-2.0 * Y / 3.0, rel=1e-12)
    assert von_mises_stress(-0.5 * s_zz, s_zz, -0.5 * s_zz, 0.0) == pytest.approx(Y, rel=1e-12)
    assert st.p == pytest.approx(AL_EOS.pressure(st.rho, st.e), rel=1e-13)
    ref = PlaneState(AL_EOS.rho0, 0.0, 0.0, 0.0, 0.0)
    assert max(abs(r) for r in _jumps(ref, st, hel.speed)) < 1e-12


def test_exact_precursor_tends_to_the_linear_formulas_as_y_goes_to_zero():
    """Speed and amplitude exceed c_L and σ_HEL by O(ε_HEL): tenfold smaller for Y/10."""
    excess = []
    for y in (Y, Y / 10.0):
        hel = hugoniot_elastic_limit(_al(y))
        excess.append((hel.speed / hel.c_l - 1.0, hel.state.sigma / hel.sigma_linear - 1.0))
    for big, small in zip(excess[0], excess[1], strict=True):
        assert 0.0 < big < 0.02 and 0.0 < small
        assert big / small == pytest.approx(10.0, rel=0.05)


def test_two_wave_jump_conditions():
    al = _al()
    sol = elastic_plastic_piston(al, UP_TWO_WAVE)
    assert sol.regime == "two_wave"
    el, pl = sol.train.fronts
    assert (el.kind, pl.kind) == ("elastic", "plastic")
    assert el.behind == sol.hel.state and el.speed == sol.hel.speed
    for a, front in ((sol.train.ahead, el), (el.behind, pl)):
        assert max(abs(r) for r in _jumps(a, front.behind, front.speed)) < 1e-10
    st = pl.behind
    assert st.u == UP_TWO_WAVE
    assert st.sigma - st.p == pytest.approx(2.0 * Y / 3.0, rel=1e-12)
    assert st.p == pytest.approx(AL_EOS.pressure(st.rho, st.e), rel=1e-12)
    assert pl.speed < el.speed


def test_weak_piston_is_elastic():
    _, g = _moduli()
    al = _al()
    up = 0.5 * hugoniot_elastic_limit(al).state.u
    sol = elastic_plastic_piston(al, up)
    assert sol.regime == "elastic" and len(sol.train.fronts) == 1
    st = sol.train.final
    assert st.sigma - st.p == pytest.approx(4.0 / 3.0 * g * math.log(st.rho / AL_EOS.rho0),
                                            rel=1e-12)
    assert st.sigma - st.p < 2.0 * Y / 3.0
    assert max(abs(r) for r in _jumps(sol.train.ahead, st, sol.train.fronts[0].speed)) < 1e-10


@pytest.mark.parametrize("up", [1.0e4, 1.0e5, 5.0e5])
def test_zero_strength_is_the_hydrodynamic_hugoniot(up):
    sol = elastic_plastic_piston(_al(0.0), up)
    ref = hugoniot_state(Material("solid", AL_EOS), up)
    assert sol.regime == "hydrodynamic" and len(sol.train.fronts) == 1
    st = sol.train.final
    for got, want in ((st.rho, ref.rho), (st.p, ref.p), (st.sigma, ref.p), (st.e, ref.e),
                      (sol.train.fronts[0].speed, ref.us)):
        assert got == pytest.approx(want, rel=1e-10)
    # and a weak strength is close to it: the stress offset is 2Y/3 ≪ P
    weak = elastic_plastic_piston(_al(1.0e3), up).train.final
    assert weak.sigma == pytest.approx(ref.p, rel=1e-5)


def test_waves_merge_above_the_merge_velocity():
    al = _al()
    u_m = merge_velocity(al)
    hel = hugoniot_elastic_limit(al)
    assert hel.state.u < u_m
    below = elastic_plastic_piston(al, u_m * (1.0 - 1e-7))
    at = elastic_plastic_piston(al, u_m)
    above = elastic_plastic_piston(al, 1.5 * u_m)
    assert below.regime == "two_wave"
    assert at.regime == "overdriven" and above.regime == "overdriven"
    # the single plastic shock from the reference state at u_m moves exactly at the precursor
    # speed, and its state is the two-wave state (collinear Rayleigh lines)
    assert at.train.fronts[0].speed == pytest.approx(hel.speed, rel=1e-10)
    for k in ("rho", "p", "sigma", "e"):
        assert getattr(below.train.final, k) == pytest.approx(getattr(at.train.final, k),
                                                              rel=1e-6)
    assert below.train.fronts[1].speed == pytest.approx(hel.speed, rel=1e-6)
    assert above.train.fronts[0].speed > hel.speed
    # one ulp below u_m: still two waves, of equal speed (ordered despite round-off)
    ulp_below = elastic_plastic_piston(al, float(np.nextafter(u_m, 0.0)))
    assert ulp_below.regime == "two_wave"
    assert ulp_below.train.fronts[1].speed == pytest.approx(hel.speed, rel=1e-12)
    assert max(abs(r) for r in _jumps(above.train.ahead, above.train.final,
                                      above.train.fronts[0].speed)) < 1e-10


def test_sampler_deviator_and_positions():
    sol = elastic_plastic_piston(_al(), UP_TWO_WAVE)
    el, pl = sol.train.fronts
    t = 1.0e-6
    z = np.array([0.5 * (UP_TWO_WAVE + pl.speed), 0.5 * (pl.speed + el.speed), 1.01 * el.speed]) * t
    prof = sol.sample(z, t)
    np.testing.assert_array_equal(prof.sigma, [pl.behind.sigma, el.behind.sigma, 0.0])
    np.testing.assert_allclose(prof.p - prof.sigma, [-2 * Y / 3, -2 * Y / 3, 0.0], atol=1e-6 * Y)
    np.testing.assert_array_equal(prof.u, [UP_TWO_WAVE, el.behind.u, 0.0])


def test_bad_arguments():
    with pytest.raises(ValueError, match="no strength"):
        elastic_plastic_piston(Material("s", AL_EOS), 1e4)
    with pytest.raises(ValueError, match="piston_velocity"):
        elastic_plastic_piston(_al(), 0.0)
