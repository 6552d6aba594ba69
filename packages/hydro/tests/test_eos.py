"""EoS identities: thermodynamic sound speed, temperature round trip, the CTH isentrope."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from hydro.materials import IdealGas, MieGruneisen, StiffenedGas, eos, layout
from hydro.materials import mie_gruneisen as mg

STEEL = MieGruneisen(rho0=7.81, cs=4.58e5, s=1.49, gamma0=1.69, cv=5.091e10)
# aluminium of paper.yaml figure_parameters.fig_density_rad_vis
ALUMINUM = MieGruneisen(rho0=2.771, cs=5.206e5, s=1.352, gamma0=2.274, cv=1.0e11)
AIR = IdealGas(gamma=1.4, cv=7.2e10)
WATER = StiffenedGas(gamma=4.4, p_inf=6.0e9, cv=1.4e11)


def _isentrope_energy(model, rho, e, rho_to, steps=8):
    """E at rho_to on the isentrope through (rho, e): RK4 on dE/dρ = P/ρ²."""
    h = (rho_to - rho) / steps

    def f(r, x):
        return model.pressure(r, x) / r**2

    for _ in range(steps):
        k1 = f(rho, e)
        k2 = f(rho + h / 2, e + h * k1 / 2)
        k3 = f(rho + h / 2, e + h * k2 / 2)
        k4 = f(rho + h, e + h * k3)
        e += h * (k1 + 2 * k2 + 2 * k3 + k4) / 6
        rho += h
    return e


def _mg_states(m):
    mu_cap = m.mu_cap
    ratios = [0.9, 0.97, 1.05, 1.15, 1.3, 1.5, 1.0 / (1.0 - 0.5 * (mu_cap + 1.0 / m.s))]
    return [(m.rho0 * r, e) for r in ratios for e in (0.0, 1.0e9, 1.0e10, 5.0e10)]


CASES = [
    (STEEL, _mg_states(STEEL)),
    (ALUMINUM, _mg_states(ALUMINUM)),
    (AIR, [(r, e) for r in (1e-3, 1.0, 10.0) for e in (1e9, 1e11)]),
    (WATER, [(r, e) for r in (0.9, 1.0, 1.2) for e in (1.0e10, 3.0e10, 1.0e11)]),
]


@pytest.mark.parametrize(("model", "states"), CASES, ids=["steel", "aluminum", "ideal", "stiff"])
def test_sound_speed_is_isentropic_derivative(model, states):
    for rho, e in states:
        h = 1e-4 * rho
        p_plus = model.pressure(rho + h, _isentrope_energy(model, rho, e, rho + h))
        p_minus = model.pressure(rho - h, _isentrope_energy(model, rho, e, rho - h))
        c2_fd = (p_plus - p_minus) / (2 * h)
        c2 = model.sound_speed_squared(rho, e)
        assert c2 > 0.0
        assert c2 == pytest.approx(c2_fd, rel=1e-6), (rho, e)


@pytest.mark.parametrize(("model", "states"), CASES, ids=["steel", "aluminum", "ideal", "stiff"])
def test_temperature_round_trip(model, states):
    rho = np.array([s[0] for s in states])
    e = np.array([s[1] for s in states]) + 1.0e9
    t = model.temperature(rho, e)
    back = model.energy_from_temperature(rho, t)
    scale = np.abs(e) + model.cv * np.abs(t)
    if isinstance(model, MieGruneisen):
        scale = scale + np.abs(model.reference_energy(rho)) + model.cv * model.t0 * 10
    np.testing.assert_array_less(np.abs(back - e), 1e-12 * scale)


@pytest.mark.parametrize("model", [STEEL, ALUMINUM, AIR, WATER], ids=["st", "al", "ig", "sg"])
def test_energy_from_pressure_inverts_pressure(model):
    rho = (model.reference_density or 1.0) * np.array([0.95, 1.0, 1.2])
    p = np.array([1e8, 1e10, 1e11])
    e = model.energy_from_pressure(rho, p)
    np.testing.assert_allclose(model.pressure(rho, e), p, rtol=1e-10)


def test_reference_state_is_zero_pressure_at_t0():
    for m in (STEEL, ALUMINUM):
        assert m.pressure(m.rho0, 0.0) == 0.0
        assert m.temperature(m.rho0, 0.0) == pytest.approx(m.t0, rel=1e-12)
        assert m.sound_speed_squared(m.rho0, 0.0) == pytest.approx(m.cs**2, rel=1e-12)


@pytest.mark.parametrize("m", [STEEL, ALUMINUM], ids=["steel", "aluminum"])
def test_reference_energy_is_isentrope_of_linear_hugoniot(m):
    """E_R against dE/dμ = P_H/ρ0 + Γ0 (E − E_H) from Us = cs + s up (five-term truncation)."""

    def rhs(mu, y):
        p_h = m.rho0 * m.cs**2 * mu / (1 - m.s * mu) ** 2
        return [p_h / m.rho0 + m.gamma0 * (y[0] - p_h * mu / (2 * m.rho0))]

    mu = np.linspace(0.01, 0.3, 30)
    sol = solve_ivp(rhs, (0.0, 0.3), [0.0], t_eval=mu, method="DOP853", rtol=1e-12, atol=1e-3)
    rel = np.abs(m.reference_energy(m.rho0 / (1 - mu)) / sol.y[0] - 1)
    assert rel.max() <= 3e-3
    # the series is exact through μ⁴ in Y, so the relative error falls like μ³
    assert rel[mu <= 0.1].max() <= 3e-3 * (0.1 / 0.3) ** 3


def test_y_coefficients_recursion_packed():
    p = ALUMINUM.pack()
    s, g = ALUMINUM.s, ALUMINUM.gamma0
    a = [1.0, s / 3]
    for k in (2, 3, 4):
        a.append(((g + k * s) * a[k - 1] - g * s * a[k - 2]) / (k + 2))
    np.testing.assert_allclose(p[layout.MG_A0 : layout.MG_A4 + 1], a, rtol=1e-12)
    assert p.shape == (layout.EOS_NPARAM,)


@pytest.mark.parametrize("m", [STEEL, ALUMINUM], ids=["steel", "aluminum"])
def test_tension_and_cap_continuations_are_continuous(m):
    params = m.pack()
    for mu0 in (0.0, m.mu_cap):
        lo = mg.reference_curve(params, mu0 - 1e-9)
        hi = mg.reference_curve(params, mu0 + 1e-9)
        for a, b in zip(lo[:2], hi[:2], strict=True):
            assert a == pytest.approx(b, rel=1e-6, abs=1e-6 * m.cs**2)
        assert lo[2] == pytest.approx(hi[2], rel=1e-6)  # sound speed continuous too
    # tension: linear bulk modulus
    rho = m.rho0 * 0.8
    assert m.reference_pressure(rho) == pytest.approx(m.rho0 * m.cs**2 * (1 - m.rho0 / rho))
    # far beyond 1 − sμ = 0: still finite
    rho_far = m.rho0 / (1 - 1.2 / m.s)
    assert np.isfinite(m.pressure(rho_far, 0.0)) and m.sound_speed_squared(rho_far, 0.0) > 0


def test_array_wrappers_broadcast_and_match_point_functions():
    rho = np.linspace(2.5, 3.5, 6).reshape(2, 3)
    e = np.array([0.0, 1e9, 1e10])
    p = ALUMINUM.pressure(rho, e)
    assert p.shape == (2, 3)
    params = ALUMINUM.pack()
    assert p[1, 2] == eos.pressure(layout.MIE_GRUNEISEN, params, rho[1, 2], e[2])
    assert isinstance(ALUMINUM.pressure(2.9, 1e9), float)


def test_unknown_model_id_gives_nan():
    assert np.isnan(eos.pressure(99, ALUMINUM.pack(), 2.7, 0.0))


def test_gas_closed_forms():
    assert AIR.pressure(1.2e-3, 2.0e9) == pytest.approx(0.4 * 1.2e-3 * 2.0e9, rel=1e-12)
    c2 = WATER.sound_speed_squared(1.0, 1e10)
    assert c2 == pytest.approx(4.4 * (WATER.pressure(1.0, 1e10) + 6e9), rel=1e-12)


@pytest.mark.parametrize(("model", "states"), CASES, ids=["steel", "aluminum", "ideal", "stiff"])
def test_pressure_derivatives(model, states):
    params = model.pack()
    for rho, e in states:
        p, dp_drho, dp_de = eos.pressure_derivatives(model.model_id, params, rho, e)
        assert p == model.pressure(rho, e)
        h_r, h_e = 1e-6 * rho, 1e-3 * max(abs(e), 1e10)  # P is linear in E
        fd_r = (model.pressure(rho + h_r, e) - model.pressure(rho - h_r, e)) / (2 * h_r)
        fd_e = (model.pressure(rho, e + h_e) - model.pressure(rho, e - h_e)) / (2 * h_e)
        assert dp_drho == pytest.approx(fd_r, rel=1e-7)
        assert dp_de == pytest.approx(fd_e, rel=1e-7)
        c2 = dp_drho + p / rho**2 * dp_de
        assert c2 == pytest.approx(model.sound_speed_squared(rho, e), rel=1e-13)
