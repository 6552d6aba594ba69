"""Exact Riemann solvers against published exact values and the conservation laws.

Reference values: E. F. Toro, *Riemann Solvers and Numerical Methods for Fluid Dynamics*,
3rd ed. (Springer 2009), Table 4.1 (initial data of the five tests, γ = 1.4) and Table 4.2
(exact star values p*, u*, ρ*L, ρ*R, printed to the digits reproduced below and
checked to one unit in the last printed digit). Test 1 is Sod's
problem (G. A. Sod, J. Comput. Phys. 27 (1978) 1–31).
"""

from __future__ import annotations

import numpy as np
import pytest

from hydro.exact import PrimitiveState, StiffenedGas, ideal_gas_riemann, stiffened_gas_riemann
from hydro.exact.norms import cell_averages

GAMMA = 1.4
# (left (ρ, u, p), right (ρ, u, p)) — Toro Table 4.1
TORO_TESTS = {
    1: ((1.0, 0.0, 1.0), (0.125, 0.0, 0.1)),
    2: ((1.0, -2.0, 0.4), (1.0, 2.0, 0.4)),
    3: ((1.0, 0.0, 1000.0), (1.0, 0.0, 0.01)),
    4: ((1.0, 0.0, 0.01), (1.0, 0.0, 100.0)),
    5: ((5.99924, 19.5975, 460.894), (5.99242, -6.19633, 46.0950)),
}
# Toro Table 4.2 as printed: (p*, u*, ρ*L, ρ*R), each as (value, number of decimals printed)
TORO_STAR = {
    1: ((0.30313, 5), (0.92745, 5), (0.42632, 5), (0.26557, 5)),
    2: ((0.00189, 5), (0.00000, 5), (0.02185, 5), (0.02185, 5)),
    3: ((460.894, 3), (19.5975, 4), (0.57506, 5), (5.99924, 5)),
    4: ((46.0950, 4), (-6.19633, 5), (5.99242, 5), (0.57511, 5)),
    5: ((1691.64, 2), (8.68975, 5), (14.2823, 4), (31.0426, 4)),
}


def _solve(test: int):
    if test == 5:
        # Test 5 is the collision of the right shock of test 3 with the left shock of test 4;
        # Table 4.1 prints its data rounded to six digits, which moves u* by 2e-5, so the
        # star states are taken at full precision as Toro did.
        a, b = _solve(3), _solve(4)
        left = (a.right.rho_star, a.u_star, a.p_star)
        right = (b.left.rho_star, b.u_star, b.p_star)
    else:
        left, right = TORO_TESTS[test]
    return ideal_gas_riemann(PrimitiveState(*left), PrimitiveState(*right), GAMMA)


@pytest.mark.parametrize("test", sorted(TORO_TESTS))
def test_star_state_matches_toro_table(test: int) -> None:
    sol = _solve(test)
    computed = (sol.p_star, sol.u_star, sol.left.rho_star, sol.right.rho_star)
    for value, (published, decimals) in zip(computed, TORO_STAR[test], strict=True):
        # half a unit in the last printed digit: the table is the exact solution rounded
        assert abs(value - published) <= 0.5 * 10.0**-decimals


def test_toro_test5_data_are_the_rounded_shocked_states_of_tests_3_and_4() -> None:
    sol = _solve(5)
    full = ((sol.left_state[0], sol.left_state[1], sol.left_state[2]),
            (sol.right_state[0], sol.right_state[1], sol.right_state[2]))
    for computed, printed in zip(full, TORO_TESTS[5], strict=True):
        np.testing.assert_allclose(computed, printed, rtol=1e-5)


def test_sod_wave_pattern_and_shock_speed() -> None:
    sol = _solve(1)
    assert (sol.left.kind, sol.right.kind) == ("rarefaction", "shock")
    c_l = np.sqrt(GAMMA)  # c = √(γp/ρ) with p = ρ = 1
    assert sol.left.head == pytest.approx(-c_l, rel=1e-12)
    # Right shock speed from the Rankine–Hugoniot relation, Toro (4.59): 1.75216 for Sod
    assert sol.right.head == pytest.approx(1.75216, abs=5e-6)


def test_sod_shock_satisfies_rankine_hugoniot() -> None:
    sol = _solve(1)
    s = sol.right.head
    pre, post = sol.sample_xi([s + 1e-9]), sol.sample_xi([s - 1e-9])
    m_pre = pre.rho * (pre.u - s)
    m_post = post.rho * (post.u - s)
    np.testing.assert_allclose(m_post, m_pre, rtol=1e-12)
    np.testing.assert_allclose(post.p + m_post * (post.u - s), pre.p + m_pre * (pre.u - s),
                               rtol=1e-12)
    h_pre = pre.e + pre.p / pre.rho + 0.5 * (pre.u - s) ** 2
    h_post = post.e + post.p / post.rho + 0.5 * (post.u - s) ** 2
    np.testing.assert_allclose(h_post, h_pre, rtol=1e-12)


@pytest.mark.parametrize("test", [1, 2, 3])
def test_rarefaction_fan_is_isentropic_with_constant_invariant(test: int) -> None:
    sol = _solve(test)
    xi = np.linspace(sol.left.head, sol.left.tail, 41)[1:-1]
    q = sol.sample_xi(xi)
    c = np.sqrt(GAMMA * q.p / q.rho)
    rho_l, u_l, p_l = TORO_TESTS[test][0]
    entropy = q.p / q.rho**GAMMA
    np.testing.assert_allclose(entropy, p_l / rho_l**GAMMA, rtol=1e-12)
    invariant = q.u + 2.0 * c / (GAMMA - 1.0)  # J+ is carried through a left fan unchanged
    np.testing.assert_allclose(invariant, u_l + 2.0 * np.sqrt(GAMMA * p_l / rho_l) / (GAMMA - 1),
                               rtol=1e-12)
    np.testing.assert_allclose(q.u - c, xi, atol=1e-12 * np.max(np.abs(xi)) + 1e-14)


def _conserved(sol, x, t):
    """Mass, momentum and total energy densities of the sampled solution, shape (3, n)."""
    q = sol.sample(x, t)
    return np.vstack([q.rho, q.rho * q.u, q.rho * (q.e + 0.5 * q.u**2)])


def check_conservation(sol, t: float, half_width: float) -> None:
    """∫U dx over [−L, L] at t equals its initial value plus t (F(U_L) − F(U_R)).

    The box is wide enough that no wave reaches its ends, so the boundary fluxes are those of
    the initial states — a check on every region of the sampled solution, fans included.
    """
    edges = np.linspace(-half_width, half_width, 2)
    bp = sol.breakpoints(t)
    totals = [
        2 * half_width * cell_averages(lambda x, k=k: _conserved(sol, x, t)[k], edges,
                                       points=16, breakpoints=bp)[0]
        for k in range(3)
    ]

    def flux(state):
        rho, u, p, e = state
        return np.array([rho * u, rho * u * u + p, u * (rho * (e + 0.5 * u * u) + p)])

    def density(state):
        rho, u, _, e = state
        return np.array([rho, rho * u, rho * (e + 0.5 * u * u)])

    initial = half_width * (density(sol.left_state) + density(sol.right_state))
    expected = initial + t * (flux(sol.left_state) - flux(sol.right_state))
    scale = np.abs(initial) + t * np.abs(flux(sol.left_state)) + 1.0
    np.testing.assert_allclose(np.array(totals), expected, atol=1e-10 * scale.max())


@pytest.mark.parametrize("test", sorted(TORO_TESTS))
def test_sampled_solution_conserves_mass_momentum_energy(test: int) -> None:
    sol = _solve(test)
    fastest = max(abs(sol.left.head), abs(sol.right.head), abs(sol.u_star))
    t = 0.1
    check_conservation(sol, t, half_width=1.5 * fastest * t)


def test_sampling_is_self_similar_and_labels_materials() -> None:
    sol = _solve(1)
    x = np.linspace(0.0, 1.0, 101)
    a = sol.sample(x, 0.2, x0=0.5)
    b = sol.sample(0.5 + 2.0 * (x - 0.5), 0.4, x0=0.5)
    np.testing.assert_array_equal(a.rho, b.rho)
    contact = 0.5 + sol.u_star * 0.2
    np.testing.assert_array_equal(a.material, (x >= contact).astype(int))


@pytest.mark.parametrize(
    ("left", "right", "eos_l", "eos_r"),
    [
        # water (stiffened, p∞ = 6e9 dyne/cm²) against air: a shock into air, rarefaction back
        ((1.0, 0.0, 1e10), (1.2e-3, 0.0, 1e6), StiffenedGas(4.4, 6e9), StiffenedGas(1.4)),
        # two stiffened liquids colliding: two shocks
        ((1.0, 2e4, 1e6), (1.1, -2e4, 1e6), StiffenedGas(4.4, 6e9), StiffenedGas(6.0, 3e9)),
    ],
)
def test_stiffened_gas_conserves_and_reduces_pressure_continuity(left, right, eos_l, eos_r) -> None:
    sol = stiffened_gas_riemann(PrimitiveState(*left), PrimitiveState(*right), eos_l, eos_r)
    t = 1e-6
    fastest = max(abs(sol.left.head), abs(sol.right.head))
    check_conservation(sol, t, half_width=1.5 * fastest * t)
    # across the contact: p and u continuous, each side on its own EoS
    q = sol.sample_xi([sol.u_star - 1e-6, sol.u_star + 1e-6])
    np.testing.assert_allclose(q.p, sol.p_star, rtol=1e-13)
    np.testing.assert_allclose(eos_l.pressure(q.rho[0], q.e[0]), sol.p_star, rtol=1e-10)
    np.testing.assert_allclose(eos_r.pressure(q.rho[1], q.e[1]), sol.p_star, rtol=1e-10)


def test_stiffened_gas_with_zero_p_inf_is_the_ideal_gas() -> None:
    left, right = (PrimitiveState(*s) for s in TORO_TESTS[3])
    a = ideal_gas_riemann(left, right, 1.4)
    b = stiffened_gas_riemann(left, right, StiffenedGas(1.4, 0.0))
    assert a.p_star == b.p_star


def test_vacuum_generation_is_refused() -> None:
    # |Δu| above the critical 2(cL + cR)/(γ − 1) opens a vacuum (Toro §4.6)
    with pytest.raises(ValueError, match="cavity"):
        ideal_gas_riemann(PrimitiveState(1.0, -10.0, 0.4), PrimitiveState(1.0, 10.0, 0.4))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [({"rho": -1.0, "u": 0.0, "p": 1.0}, "rho"), ({"rho": 1.0, "u": np.nan, "p": 1.0}, "finite")],
)
def test_bad_states_are_rejected(kwargs, match) -> None:
    with pytest.raises(ValueError, match=match):
        PrimitiveState(**kwargs)


def test_bad_eos_and_time_are_rejected() -> None:
    with pytest.raises(ValueError, match="gamma"):
        StiffenedGas(1.0)
    with pytest.raises(ValueError, match="p_inf"):
        StiffenedGas(1.4, -1.0)
    with pytest.raises(ValueError, match="t must be positive"):
        _solve(1).sample([0.0], 0.0)
