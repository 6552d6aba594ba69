"""Hugoniot states and planar impedance match against closed forms."""

import itertools
import math

import numpy as np
import pytest

from hydro.materials import (
    IdealGas,
    Material,
    MieGruneisen,
    PAlpha,
    hugoniot_state,
    impedance_match,
    precursor_state,
    two_wave_state,
)
from hydro.materials import porosity as pa

STEEL = (7.81, 4.58e5, 1.49, 1.69, 5.091e10)
AL_FIG = (2.771, 5.206e5, 1.352, 2.274, 1.0e11)  # fig_density_rad_vis
AL_POROSITY = PAlpha(rho_p=2.127, pe=5.421e8, ps=8.765e9, n=1.95, ce=2.137e5)
# corners of paper.yaml al_2024_ranges (rho0, cs, s, gamma0; cv fixed)
AL_CORNERS = [
    (*c, 1.0e11)
    for c in itertools.product((2.707, 2.815), (5.2e5, 5.25e5), (1.32, 1.38), (2.24, 2.48))
]


def _solid(params, name="m"):
    return Material(name, MieGruneisen(*params))


@pytest.mark.parametrize("params", [STEEL, AL_FIG, *AL_CORNERS])
def test_mg_hugoniot_reproduces_linear_us_up(params):
    m = _solid(params)
    _, cs, s, _, _ = params
    for up in np.linspace(0.01, 0.4, 14) * cs:
        st = hugoniot_state(m, up)
        assert st.us == pytest.approx(cs + s * up, rel=2e-3)
        # jump conditions hold exactly
        assert st.p == pytest.approx(params[0] * st.us * up, rel=1e-12)
        assert st.rho * (st.us - up) == pytest.approx(params[0] * st.us, rel=1e-12)
        assert st.e == pytest.approx(0.5 * up**2, rel=1e-12)
        assert m.eos.pressure(st.rho, st.e) == pytest.approx(st.p, rel=1e-10)


def test_ideal_gas_hugoniot_from_given_state_is_exact():
    gamma, rho1, e1 = 5.0 / 3.0, 1.0e-3, 2.0e9
    gas = Material("gas", IdealGas(gamma=gamma, cv=1.0e11))
    c1 = math.sqrt(gamma * (gamma - 1) * e1)
    for up in (0.1 * c1, c1, 10 * c1):
        st = hugoniot_state(gas, up, initial=(rho1, e1))
        k = (gamma + 1) / 4 * up
        assert st.us == pytest.approx(k + math.sqrt(k * k + c1 * c1), rel=1e-12)


def _quadratic_match(flyer, target, v):
    """Interface up of two linear Us–up Hugoniots: ρB(cB + sB u)u = ρA(cA + sA(v − u))(v − u)."""
    ra, ca, sa = flyer[:3]
    rb, cb, sb = target[:3]
    a = rb * sb - ra * sa
    b = rb * cb + ra * ca + 2 * ra * sa * v
    c = -ra * (ca * v + sa * v * v)
    u = (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a) if a != 0 else -c / b
    return u, rb * (cb + sb * u) * u


@pytest.mark.parametrize("speed", [5.0e4, 1.0e5, 5.0e5])
def test_impedance_match_steel_on_solid_aluminum(speed):
    match = impedance_match(_solid(STEEL), _solid(AL_FIG), speed)
    u_lin, p_lin = _quadratic_match(STEEL, AL_FIG, speed)
    # the Us–up fit error of each EoS at the matched state
    eps_t = match.target.us / (AL_FIG[1] + AL_FIG[2] * match.up) - 1
    eps_f = match.flyer.us / (STEEL[1] + STEEL[2] * (speed - match.up)) - 1
    # ln P_B(u) − ln P_A(v − u) has slope > 1/u, so the interface moves by at most
    # u |ln(1+εA) − ln(1+εB)|, and ln P by at most twice that plus |ln(1+εB)|
    du = abs(math.log1p(eps_f) - math.log1p(eps_t))
    assert abs(match.up - u_lin) <= 1.01 * du * max(match.up, u_lin) + 1e-9 * speed
    assert abs(math.log(match.p / p_lin)) <= 1.01 * (2 * du + abs(math.log1p(eps_t))) + 1e-9
    assert match.target.p == pytest.approx(match.flyer.p, rel=1e-12)
    assert match.up + match.flyer.up == pytest.approx(speed, rel=1e-12)
    assert max(abs(eps_t), abs(eps_f)) < 1e-2


def test_porous_hugoniot_states_are_consistent():
    al = Material("al", MieGruneisen(*AL_FIG), porosity=AL_POROSITY)
    rho_p = AL_POROSITY.rho_p
    pp = al.porosity_params
    for up in (1.0e3, 2.0e4, 1.0e5, 4.0e5):
        st = hugoniot_state(al, up)
        assert st.p == pytest.approx(rho_p * st.us * up, rel=1e-12)
        assert st.rho * (st.us - up) == pytest.approx(rho_p * st.us, rel=1e-12)
        assert st.e == pytest.approx(0.5 * up**2, rel=1e-12)
        assert st.alpha == pytest.approx(pa.loading_alpha(pp, st.p), rel=1e-12)
        assert al.eos.pressure(st.alpha * st.rho, st.e) / st.alpha == pytest.approx(st.p, rel=1e-9)
        if st.p >= AL_POROSITY.ps:
            assert st.alpha == 1.0
    high = hugoniot_state(al, 4.0e5)
    assert high.alpha == 1.0


def test_precursor_is_weak_shock_slightly_faster_than_ce():
    al = Material("al", MieGruneisen(*AL_FIG), porosity=AL_POROSITY)
    pre = precursor_state(al)
    p_x, a_x = pa.crush_onset(al.porosity_params)
    assert pre.p == pytest.approx(p_x, rel=1e-12)
    assert AL_POROSITY.pe < pre.p < 1.5 * AL_POROSITY.pe
    assert pre.alpha == pytest.approx(a_x, rel=1e-12)
    # the meeting point is on the elastic branch from α0
    a_el = pa.elastic_alpha(al.porosity_params, al.initial_alpha, 0.0, p_x, 4096)
    assert a_x == pytest.approx(a_el, rel=1e-12)
    # Lax condition of a compressive shock: supersonic ahead (ce), subsonic behind
    c_behind = math.sqrt(
        pa.porous_sound_speed_squared(
            al.eos_id, al.eos_params, al.porosity_params, pre.rho, pre.e, pre.alpha
        )
    )
    assert AL_POROSITY.ce < pre.us < c_behind + pre.up


def test_bad_arguments():
    m = _solid(STEEL)
    with pytest.raises(ValueError, match="up"):
        hugoniot_state(m, -1.0)
    with pytest.raises(ValueError, match="speed"):
        impedance_match(m, m, 0.0)
    with pytest.raises(ValueError, match="reference state"):
        hugoniot_state(Material("g", IdealGas(gamma=1.4, cv=1e10)), 1e4)


def test_two_wave_structure_of_porous_aluminum():
    al = Material("al", MieGruneisen(*AL_FIG), porosity=AL_POROSITY)
    pre0 = precursor_state(al)
    for up in (5.0e3, 2.0e4, 5.0e4):
        pre, main = two_wave_state(al, up)
        assert pre is not None and pre == pre0
        assert main.us < pre.us  # the compaction shock trails the precursor
        # jump conditions of the second shock, in the frame of the precursor state
        w = main.us - pre.up
        assert main.p - pre.p == pytest.approx(pre.rho * w * (up - pre.up), rel=1e-12)
        assert main.rho * (main.us - up) == pytest.approx(pre.rho * w, rel=1e-12)
        de = 0.5 * (main.p + pre.p) * (1 / pre.rho - 1 / main.rho)
        assert main.e - pre.e == pytest.approx(de, rel=1e-12)
        assert main.alpha == pytest.approx(pa.loading_alpha(al.porosity_params, main.p), rel=1e-12)
    # overdriven: one shock
    pre, main = two_wave_state(al, 4.0e5)
    assert pre is None and main == hugoniot_state(al, 4.0e5)
    # below the precursor's particle velocity: one weak elastic shock
    pre, main = two_wave_state(al, 0.5 * pre0.up)
    assert pre is None and main.p < pre0.p
