"""Planar impact of the flyer-plate scene's steel (with strength) on its porous aluminium."""

import numpy as np
import pytest

from hydro.exact import planar_impact
from hydro.materials import (
    Material,
    MieGruneisen,
    PAlpha,
    VonMises,
    hugoniot_state,
    impedance_match,
    two_wave_state,
)

# materials of the built-in flyer_plate scene (paper's steel table, fig_density_rad_vis Al)
STEEL_EOS = MieGruneisen(rho0=7.81, cs=4.58e5, s=1.49, gamma0=1.69, cv=5.091e10)
STEEL_Y = 9.45e9
AL = Material(
    "aluminum",
    MieGruneisen(rho0=2.771, cs=5.206e5, s=1.352, gamma0=2.274, cv=1.0e11),
    PAlpha(rho_p=2.127, pe=5.421e8, ps=8.765e9, n=1.95, ce=2.137e5),
)
HIGH, LOW = 5.0e5, 5.0e4


def _steel(y: float = STEEL_Y) -> Material:
    return Material("steel", STEEL_EOS, strength=VonMises(poisson_ratio=0.3, yield_strength=y))


@pytest.fixture(scope="module")
def matches():
    return {(v, y): planar_impact(_steel(y), AL, v) for v in (HIGH, LOW) for y in (STEEL_Y, 0.0)}


def test_match_conditions(matches):
    for (v, _), m in matches.items():
        assert m.target.final.sigma == pytest.approx(m.flyer.final.sigma, rel=1e-10)
        assert m.target.piston_velocity == m.up
        assert m.up + m.flyer.piston_velocity == pytest.approx(v, rel=1e-12)
        assert m.target.final.sigma == m.target.final.p  # no strength in the aluminium


def test_zero_strength_high_speed_is_the_hydrodynamic_impedance_match(matches):
    m = matches[(HIGH, 0.0)]
    ref = impedance_match(Material("steel", STEEL_EOS), AL, HIGH)
    assert len(m.target.fronts) == 1  # the compaction shock overruns the precursor
    assert m.up == pytest.approx(ref.up, rel=1e-10)
    assert m.sigma == pytest.approx(ref.p, rel=1e-10)
    assert m.target.final.rho == pytest.approx(ref.target.rho, rel=1e-10)


def test_zero_strength_low_speed_matches_the_two_wave_target(matches):
    m = matches[(LOW, 0.0)]
    pre, comp = two_wave_state(AL, m.up)
    assert pre is not None  # precursor ahead of the compaction shock
    assert m.target.final.rho == pytest.approx(comp.rho, rel=1e-12)
    assert comp.p == pytest.approx(hugoniot_state(Material("s", STEEL_EOS), LOW - m.up).p,
                                   rel=1e-10)


def test_steel_waves_with_strength(matches):
    hi, lo = matches[(HIGH, STEEL_Y)], matches[(LOW, STEEL_Y)]
    # high speed: one overdriven plastic shock in the steel, σ = P + 2Y/3
    assert [f.kind for f in hi.flyer.fronts] == ["plastic"]
    assert hi.flyer.final.sigma - hi.flyer.final.p == pytest.approx(2 * STEEL_Y / 3, rel=1e-12)
    # low speed: the steel's elastic precursor runs ahead of its plastic wave
    assert [f.kind for f in lo.flyer.fronts] == ["elastic", "plastic"]
    assert [f.kind for f in lo.target.fronts] == ["precursor", "compaction"]


def test_strength_raises_the_pressure_more_at_low_speed(matches):
    change = {v: matches[(v, STEEL_Y)].sigma / matches[(v, 0.0)].sigma - 1 for v in (HIGH, LOW)}
    # the steel's stress–velocity curve lies above the hydrodynamic one by less than its offset
    for v in (HIGH, LOW):
        assert 0.0 < matches[(v, STEEL_Y)].sigma - matches[(v, 0.0)].sigma < 2 * STEEL_Y / 3
    assert change[LOW] > change[HIGH] > 0.0
    assert matches[(HIGH, STEEL_Y)].up > matches[(HIGH, 0.0)].up


def test_sampler_is_continuous_at_the_interface(matches):
    m = matches[(LOW, STEEL_Y)]
    t, z0 = 2.0e-6, 10.0
    zi = z0 - m.up * t
    prof = m.sample(np.array([zi - 1e-6, zi + 1e-6, z0 + 10.0]), t, z0)
    np.testing.assert_allclose(prof.u[:2], [-m.up, -m.up], rtol=1e-12)
    np.testing.assert_allclose(prof.sigma[:2], [m.sigma, m.sigma], rtol=1e-10)
    assert prof.rho[0] == m.target.final.rho and prof.rho[1] == m.flyer.final.rho
    assert prof.u[2] == -LOW and prof.rho[2] == STEEL_EOS.rho0  # flyer still undisturbed
    with pytest.raises(ValueError, match="speed"):
        planar_impact(_steel(), AL, -1.0)
