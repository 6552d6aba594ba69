"""Porous compaction piston (precursor + compaction shock) and release along the elastic branch."""

import math

import numpy as np
import pytest

from hydro.exact import PlaneState, porous_piston, release_alpha
from hydro.materials import Material, MieGruneisen, PAlpha, hugoniot_state, precursor_state
from hydro.materials import porosity as pa

# fig_density_rad_vis aluminium of the paper, with ce at the ends of the paper's box
AL_EOS = MieGruneisen(rho0=2.771, cs=5.206e5, s=1.352, gamma0=2.274, cv=1.0e11)
CE_SMALL, CE_LARGE = 1.5e5, 5.0e5
UP_TWO_WAVE = 2.0e4  # partial compaction (P < Ps) behind a slower compaction shock
UP_SINGLE = 2.0e5  # fully compacted, overdriven


def _al(ce: float) -> Material:
    return Material("al", AL_EOS, PAlpha(rho_p=2.127, pe=5.421e8, ps=8.765e9, n=1.95, ce=ce))


def _jumps(a: PlaneState, b: PlaneState, speed: float) -> tuple[float, float, float]:
    """Relative residuals of mass, momentum and energy conservation across a front."""
    m = a.rho * (speed - a.u)
    mass = (m - b.rho * (speed - b.u)) / m
    mom = (b.sigma - a.sigma - m * (b.u - a.u)) / max(abs(a.sigma), abs(b.sigma))
    de = 0.5 * (a.sigma + b.sigma) * (1.0 / a.rho - 1.0 / b.rho)
    energy = (b.e - a.e - de) / max(abs(b.e), abs(a.e), abs(de))
    return mass, mom, energy


def _eos_residual(al: Material, st: PlaneState) -> float:
    p = al.eos.pressure(st.alpha * st.rho, st.e) / st.alpha
    return abs(p - st.p) / st.p


def _sound_speed(al: Material, st: PlaneState) -> float:
    c2 = pa.porous_sound_speed_squared(
        al.eos_id, al.eos_params, al.porosity_params, st.rho, st.e, st.alpha
    )
    return math.sqrt(c2)


@pytest.mark.parametrize("ce", [CE_SMALL, CE_LARGE])
def test_two_wave_jump_conditions_and_branches(ce):
    al = _al(ce)
    sol = porous_piston(al, UP_TWO_WAVE)
    assert sol.regime == "two_wave"
    pre, comp = sol.precursor, sol.compaction
    states = [sol.train.ahead, pre.behind, comp.behind]
    for a, front in zip(states[:-1], (pre, comp), strict=True):
        assert max(abs(r) for r in _jumps(a, front.behind, front.speed)) < 1e-10
        assert _eos_residual(al, front.behind) < 1e-10
    pp = al.porosity_params
    # precursor: up to the crush onset, α on the elastic branch from α0
    p_x, a_x = sol.crush_onset
    assert pre.behind.p == pytest.approx(p_x, rel=1e-13)
    assert al.porosity.pe < p_x
    a_el = pa.elastic_alpha(pp, al.initial_alpha, 0.0, p_x, 4096)
    assert pre.behind.alpha == pytest.approx(a_el, rel=1e-10)
    assert pre.behind.alpha == pytest.approx(a_x, rel=1e-12)
    # compaction: on the crush curve, partially compacted, driven by the piston
    assert comp.behind.alpha == pytest.approx(pa.alpha_max(pp, comp.behind.p), rel=1e-13)
    assert 1.0 < comp.behind.alpha < pre.behind.alpha
    assert comp.behind.u == UP_TWO_WAVE
    assert comp.speed < pre.speed
    assert sol.train.piston_velocity == UP_TWO_WAVE


def test_precursor_speed_slightly_above_ce():
    for ce, most in ((CE_SMALL, 0.10), (CE_LARGE, 0.005)):
        al = _al(ce)
        pre = porous_piston(al, UP_TWO_WAVE).precursor
        # Lax: supersonic with respect to the state ahead (c = ce), subsonic behind
        assert ce < pre.speed < _sound_speed(al, pre.behind) + pre.behind.u
        assert 0.0 < pre.speed / ce - 1.0 < most
    # a larger ce means a stiffer elastic path: the meeting point is closer to Pe
    excess = [porous_piston(_al(ce), UP_TWO_WAVE).crush_onset[0] / 5.421e8 - 1 for ce in
              (CE_SMALL, CE_LARGE)]
    assert excess[0] > excess[1] > 0.0


@pytest.mark.parametrize("ce", [CE_SMALL, CE_LARGE])
def test_single_wave_at_high_piston_speed_is_the_hugoniot_state(ce):
    al = _al(ce)
    sol = porous_piston(al, UP_SINGLE)
    assert sol.regime == "overdriven" and sol.precursor is None
    ref = hugoniot_state(al, UP_SINGLE)
    st = sol.compaction.behind
    for got, want in ((st.rho, ref.rho), (st.p, ref.p), (st.e, ref.e),
                      (sol.compaction.speed, ref.us), (st.alpha, ref.alpha)):
        assert got == pytest.approx(want, rel=1e-12)
    # valid because the single shock outruns the precursor
    assert sol.compaction.speed > precursor_state(al).us
    assert st.u == UP_SINGLE
    assert max(abs(r) for r in _jumps(sol.train.ahead, st, sol.compaction.speed)) < 1e-10


@pytest.mark.parametrize("ce", [CE_SMALL, CE_LARGE])
def test_solution_is_continuous_where_the_compaction_shock_overtakes_the_precursor(ce):
    al = _al(ce)
    lo, hi = UP_TWO_WAVE, UP_SINGLE
    for _ in range(56):  # down to round-off, where the two speeds are equal but for an ulp
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if porous_piston(al, mid).regime == "two_wave" else (lo, mid)
    below, above = porous_piston(al, lo), porous_piston(al, hi)
    assert below.regime == "two_wave" and above.regime == "overdriven"
    # collinear Rayleigh lines: the two-wave end state is the single-shock state
    for k in ("rho", "p", "e"):
        assert getattr(below.compaction.behind, k) == pytest.approx(
            getattr(above.compaction.behind, k), rel=1e-7)
    assert below.compaction.speed == pytest.approx(below.precursor.speed, rel=1e-7)
    assert above.compaction.speed == pytest.approx(below.precursor.speed, rel=1e-7)


def test_weak_piston_drives_one_elastic_shock():
    al = _al(CE_SMALL)
    u_x = precursor_state(al).up
    sol = porous_piston(al, 0.5 * u_x)
    assert sol.regime == "elastic" and len(sol.train.fronts) == 1
    st = sol.train.final
    assert st.p < sol.crush_onset[0]
    a_el = pa.elastic_alpha(al.porosity_params, al.initial_alpha, 0.0, st.p, 4096)
    assert st.alpha == pytest.approx(a_el, rel=1e-10)
    assert max(abs(r) for r in _jumps(sol.train.ahead, st, sol.train.fronts[0].speed)) < 1e-10


def test_sampler_places_fronts_and_states():
    al = _al(CE_SMALL)
    sol = porous_piston(al, UP_TWO_WAVE)
    pre, comp = sol.precursor, sol.compaction
    t, z0 = 2.0e-6, 1.0
    z_pre, z_comp, z_face = z0 + pre.speed * t, z0 + comp.speed * t, z0 + UP_TWO_WAVE * t
    z = np.array([z_face - 1e-3, 0.5 * (z_face + z_comp), 0.5 * (z_comp + z_pre), z_pre + 1e-3])
    prof = sol.sample(z, t, z0)
    assert math.isnan(prof.rho[0])
    rho_p = al.porosity.rho_p
    np.testing.assert_array_equal(prof.rho[1:], [comp.behind.rho, pre.behind.rho, rho_p])
    np.testing.assert_array_equal(prof.alpha[1:], [comp.behind.alpha, pre.behind.alpha,
                                                   al.initial_alpha])
    np.testing.assert_array_equal(prof.u[1:], [UP_TWO_WAVE, pre.behind.u, 0.0])
    np.testing.assert_allclose(sol.train.breakpoints(t, z0), [z_face, z_comp, z_pre], rtol=1e-12)
    # the same solution pointing toward −z, in the frame of the piston (a wall at rest)
    zw = z0 - (z - z0 - UP_TWO_WAVE * t)  # positions relative to the resting piston face
    wall = sol.sample(zw, t, z0, direction=-1, frame_velocity=-UP_TWO_WAVE)
    np.testing.assert_array_equal(wall.rho[1:], prof.rho[1:])
    np.testing.assert_allclose(wall.u[1:], [0.0, UP_TWO_WAVE - pre.behind.u, UP_TWO_WAVE])
    with pytest.raises(ValueError, match="direction"):
        sol.sample(z, t, z0, direction=0)


def test_release_recovers_only_the_elastic_part():
    al = _al(CE_SMALL)
    pp = al.porosity_params
    st = porous_piston(al, UP_TWO_WAVE).train.final  # on the crush curve, α ≈ 1.07
    a_r = release_alpha(al, st.alpha, st.p, 0.0)
    # compaction is irreversible: far below α0 = α_max(0), a little above the compacted α
    assert st.alpha < a_r < st.alpha + 0.1 * (al.initial_alpha - st.alpha)
    # elastic and reversible: reloading retraces it back to the compacted state
    assert pa.elastic_alpha(pp, a_r, 0.0, st.p, 4096) == pytest.approx(st.alpha, rel=1e-12)
    # along the whole path α follows the elastic slope dα/dP = (α²/K0)(1 − 1/h²)
    ps = np.linspace(st.p, 0.0, 9)
    path = release_alpha(al, st.alpha, st.p, ps)
    dp = 1e-4 * st.p
    for p, a in zip(ps[1:-1], path[1:-1], strict=True):
        slope = (release_alpha(al, st.alpha, st.p, p + dp) -
                 release_alpha(al, st.alpha, st.p, p - dp)) / (2 * dp)
        assert slope == pytest.approx(pa.dalpha_dp_elastic(pp, a), rel=1e-6)
        assert a < pa.alpha_max(pp, p)
    # fully compacted material (h = 1) stays fully compacted
    full = porous_piston(al, UP_SINGLE).train.final
    assert release_alpha(al, full.alpha, full.p, 0.0) == 1.0


def test_bad_arguments():
    solid = Material("s", AL_EOS)
    with pytest.raises(ValueError, match="no porosity"):
        porous_piston(solid, 1e4)
    with pytest.raises(ValueError, match="piston_velocity"):
        porous_piston(_al(CE_SMALL), -1.0)
    with pytest.raises(ValueError, match="alpha"):
        release_alpha(_al(CE_SMALL), 2.0, 1e9)
