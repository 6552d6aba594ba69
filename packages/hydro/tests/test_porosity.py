"""P–α: crush curve, both branches, irreversible compaction, sound speed, Numba vs reference."""

import itertools
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from hydro.materials import Material, MieGruneisen, PAlpha, eos
from hydro.materials import porosity as pa
from hydro.materials.reference import PAlphaReference

SOLID = MieGruneisen(rho0=2.771, cs=5.206e5, s=1.352, gamma0=2.274, cv=1.0e11)
POR = PAlpha(rho_p=2.127, pe=5.421e8, ps=8.765e9, n=1.95, ce=2.137e5)
AL = Material("aluminum", SOLID, porosity=POR)
PP = AL.porosity_params
A0 = AL.initial_alpha
K0 = SOLID.rho0 * SOLID.cs**2


def _update(rho, e, alpha, p):
    return pa.update(AL.eos_id, AL.eos_params, PP, rho, e, alpha, p)


def _elastic_ode(alpha_start, p_start, p_end):
    """The elastic branch integrated independently (SciPy)."""

    def rhs(_p, a):
        h = 1 + (POR.ce - SOLID.cs) / SOLID.cs * (a[0] - 1) / (A0 - 1)
        return [a[0] ** 2 / K0 * (1 - 1 / h**2)]

    sol = solve_ivp(rhs, (p_start, p_end), [alpha_start], rtol=1e-12, atol=1e-14)
    return sol.y[0, -1]


def test_crush_curve_end_points():
    assert pa.alpha_max(PP, POR.pe) == A0
    assert pa.alpha_max(PP, POR.ps) == 1.0
    assert pa.alpha_max(PP, 2 * POR.ps) == 1.0
    assert pa.alpha_max(PP, 0.0) == A0


def test_compaction_slope_is_derivative_of_crush_curve():
    for p in np.linspace(POR.pe, POR.ps, 9)[1:-1]:
        h = 1e-6 * p
        fd = (pa.alpha_max(PP, p + h) - pa.alpha_max(PP, p - h)) / (2 * h)
        assert pa.dalpha_dp_compaction(PP, p) == pytest.approx(fd, rel=1e-7)


def test_elastic_slope_at_alpha0_has_the_1_over_k0_factor():
    expected = A0**2 * (1 - SOLID.cs**2 / POR.ce**2) / (SOLID.rho0 * SOLID.cs**2)
    assert pa.dalpha_dp_elastic(PP, A0) == pytest.approx(expected, rel=1e-12)
    # and the integrated branch leaves α0 with that slope
    # one-sided: unloading below P = 0 from α0 is clipped at α0
    dp = 1e3
    fd = (pa.elastic_alpha(PP, A0, 0.0, dp, 8) - A0) / dp
    assert fd == pytest.approx(expected, rel=1e-5)


def test_porous_sound_speed_end_points():
    def c(rho, alpha):
        c2 = pa.porous_sound_speed_squared(AL.eos_id, AL.eos_params, PP, rho, 0.0, alpha)
        return math.sqrt(c2)

    c_ref = c(POR.rho_p, A0)
    assert c_ref == pytest.approx(POR.ce, rel=1e-12)
    c_full = c(SOLID.rho0, 1.0)
    assert c_full == pytest.approx(SOLID.cs, rel=1e-12)


def test_porous_pressure_is_solid_pressure_over_alpha():
    rho, e, a = 2.4, 1e9, 1.1
    assert pa.porous_pressure(AL.eos_id, AL.eos_params, PP, rho, e, a) == pytest.approx(
        SOLID.pressure(a * rho, e) / a, rel=1e-12
    )


def _path(rhos, state=(A0, 0.0), e0=0.0):
    """Drive the update along bulk densities; E follows dE = −P dV (trapezoid)."""
    alpha, p = state
    e = e0
    out = []
    rho_prev = rhos[0]
    for rho in rhos:
        e_try = e + p * (1 / rho_prev - 1 / rho)
        _a_new, p_new = _update(rho, e_try, alpha, p)
        e = e + 0.5 * (p + p_new) * (1 / rho_prev - 1 / rho)
        alpha, p = _update(rho, e, alpha, p)
        out.append((rho, e, alpha, p))
        rho_prev = rho
    return out


def test_load_past_crush_curve_then_unload():
    p_x, a_x = pa.crush_onset(PP)
    load = _path(np.linspace(POR.rho_p, 2.5, 200))
    alphas = np.array([s[2] for s in load])
    pressures = np.array([s[3] for s in load])
    p_peak, a_peak = pressures[-1], alphas[-1]
    assert p_x < p_peak < POR.ps
    assert np.all(np.diff(alphas) <= 1e-15)  # loading only compacts
    on_curve = pressures > p_x * 1.001
    np.testing.assert_allclose(
        alphas[on_curve], [pa.alpha_max(PP, p) for p in pressures[on_curve]], rtol=1e-12
    )
    # unload to well below the peak: α recovers only along the elastic branch from the peak
    unload = _path(np.linspace(2.5, 2.3, 120), state=(a_peak, p_peak), e0=load[-1][1])
    for _, _, a, p in unload[::20]:
        assert a == pytest.approx(_elastic_ode(a_peak, p_peak, p), rel=1e-10)
    a_end, p_end = unload[-1][2], unload[-1][3]
    assert p_end < 0.2 * p_peak
    assert a_peak < a_end < a_x  # the compaction below α_x is permanent
    assert a_end < A0 - 0.5 * (a_x - a_peak)
    assert all(1.0 <= s[2] <= A0 for s in load + unload)


def test_full_compaction_is_permanent():
    load = _path(np.linspace(POR.rho_p, 3.2, 300))
    assert load[-1][3] > POR.ps
    assert load[-1][2] == 1.0
    unload = _path(np.linspace(3.2, 2.6, 100), state=load[-1][2:], e0=load[-1][1])
    assert all(s[2] == 1.0 for s in unload)
    assert unload[-1][3] < 0.0  # now in tension, and still never below α = 1


def test_tension_never_opens_beyond_alpha0():
    alpha, p = _update(0.95 * POR.rho_p, 0.0, A0, 0.0)
    assert p < 0.0
    assert alpha == A0


def test_numba_update_equals_numpy_reference():
    ref = PAlphaReference(AL)
    rng = np.random.default_rng(7)
    states = _path(np.linspace(POR.rho_p, 2.6, 60))
    states += _path(np.linspace(2.6, 2.35, 30), state=states[-1][2:], e0=states[-1][1])
    for (_, _, a_old, p_old), (rho, e, _, _) in itertools.pairwise(states):
        rho = rho * (1 + 1e-3 * rng.standard_normal())
        a_n, p_n = _update(rho, e, a_old, p_old)
        a_r, p_r = ref.update(rho, e, a_old, p_old)
        assert a_n == pytest.approx(a_r, rel=1e-12)
        assert p_n == pytest.approx(p_r, rel=1e-10, abs=1e-12 * K0)
        # consistency: the returned pair satisfies the P–α pressure law exactly
        assert p_n == pytest.approx(SOLID.pressure(a_n * rho, e) / a_n, rel=1e-12, abs=1.0)


def test_alpha0_to_one_is_guarded():
    por = PAlpha(SOLID.rho0 * (1 - 1e-13), 5e8, 8e9, 2.0, 3e5)
    nearly_dense = Material("d", SOLID, porosity=por)
    pp = nearly_dense.porosity_params
    assert not pa.is_porous(pp)
    assert pa.sound_speed_ratio(pp, 1.0) == 1.0
    alpha, p = pa.update(nearly_dense.eos_id, nearly_dense.eos_params, pp, 3.0, 1e9, 1.0, 0.0)
    assert alpha == 1.0
    assert p == SOLID.pressure(3.0, 1e9)
    assert math.isfinite(pa.dalpha_dp_elastic(pp, 1.0))


def test_ce_equal_cs_has_no_elastic_pore_collapse():
    m = Material("c", SOLID, porosity=PAlpha(2.2, 5e8, 8e9, 2.0, SOLID.cs))
    pp = m.porosity_params
    assert pa.dalpha_dp_elastic(pp, m.initial_alpha) == 0.0
    assert pa.crush_onset(pp)[0] == pytest.approx(5e8, rel=1e-12)


@pytest.mark.parametrize("rho", [2.2, 2.5, 2.9, 3.4])
def test_shock_in_one_step_matches_reference_and_bracketed_solver(rho):
    """A whole shock jump in one update (Newton from P = 0) on every branch of α(P)."""
    ref = PAlphaReference(AL)
    e = 0.5 * (rho - POR.rho_p) / (rho * POR.rho_p) * 1e10  # some positive energy
    a_n, p_n = _update(rho, e, A0, 0.0)
    a_r, p_r = ref.update(rho, e, A0, 0.0)
    a_b = pa._alpha_bracketed(AL.eos_id, AL.eos_params, PP, rho, e, A0, 0.0)
    p_b = pa.porous_pressure(AL.eos_id, AL.eos_params, PP, rho, e, a_b)
    assert a_n == pytest.approx(a_r, rel=1e-12) and a_n == pytest.approx(a_b, rel=1e-12)
    assert p_n == pytest.approx(p_r, rel=1e-10) and p_n == pytest.approx(p_b, rel=1e-10)
    assert a_n == pytest.approx(pa.alpha_max(PP, p_n), rel=1e-12)  # loading ends on α_max
    if p_n >= POR.ps:
        assert a_n == 1.0


def test_unchanged_state_is_a_fixed_point():
    """Re-applying the update to its own result changes nothing (no drift in quiet cells)."""
    for rho, e, alpha, p in _path(np.linspace(POR.rho_p, 2.6, 40))[::3]:
        a2, p2 = _update(rho, e, alpha, p)
        assert a2 == pytest.approx(alpha, rel=1e-12)
        assert p2 == pytest.approx(p, rel=1e-12, abs=1e-14 * K0)


def test_newton_update_agrees_with_bracketed_solve_across_the_paper_box():
    """Random materials of the al_2024_ranges box (ce up to 5e5 ≤ cs), random old states on or
    elastically below the loading path, random new (ρ, E) incl. tension and full compaction."""
    rng = np.random.default_rng(1)
    u = rng.uniform
    for _ in range(120):
        solid = MieGruneisen(u(2.707, 2.815), u(5.2e5, 5.25e5), u(1.32, 1.38), u(2.24, 2.48), 1e11)
        ps = u(4.5e9, 1.0e10)
        por = PAlpha(u(2.1, 2.175), u(4e8, 8e8), ps, u(1.9, 2.2), u(1.5e5, 5.0e5))
        m = Material("a", solid, porosity=por)
        pp, ep = m.porosity_params, m.eos_params
        p_peak = u(0.0, 1.3 * ps)
        a_peak = pa.loading_alpha(pp, p_peak)
        p_old = p_peak * u(0.3, 1.0) if rng.random() < 0.5 else p_peak
        a_old = pa.elastic_alpha(pp, a_peak, p_peak, p_old, 64)
        rho = solid.rho0 * (1 + p_old / solid.bulk_modulus) / a_old * u(0.9, 1.15)
        e = u(0.0, 3e10)
        a1, p1 = pa.update(m.eos_id, ep, pp, rho, e, a_old, p_old)
        a2 = pa._alpha_bracketed(m.eos_id, ep, pp, rho, e, a_old, p_old)
        p2 = pa.porous_pressure(m.eos_id, ep, pp, rho, e, a2)
        assert 1.0 <= a1 <= m.initial_alpha
        assert a1 == pytest.approx(a2, rel=1e-11)
        assert p1 == pytest.approx(p2, rel=1e-9, abs=1e-12 * solid.bulk_modulus)


def _small_increment_states(start, rng):
    """(ρ, E, α_old, P_old) below Pe with a pressure change of 1e-2 to 5e2 dyne/cm²: an old
    state on the elastic branch (or at α0 on the flat part, P = 0) and a slightly denser ρ."""
    for dp in (1e-2, 1e1, 1e2, 5e2):
        for _ in range(20):
            if start == "elastic":  # a consistent old state below Pe, elastically unloaded
                e = rng.uniform(0.0, 1e7)
                a_old = pa.elastic_alpha(PP, A0, 0.0, rng.uniform(1e3, 2e8), 64)
                rho_old = SOLID.rho0 / a_old * (1 + rng.uniform(-1e-4, 1e-4))
                p_old = pa.porous_pressure(AL.eos_id, AL.eos_params, PP, rho_old, e, a_old)
                sign = rng.choice([-1.0, 1.0])
            else:  # at α0 with P̄ = 0 (solid slightly expanded, warmed to zero pressure)
                a_old, p_old = A0, 0.0
                rho_s = SOLID.rho0 * (1 - rng.uniform(1e-6, 1e-4))
                e = eos.energy_from_pressure(AL.eos_id, AL.eos_params, rho_s, 0.0)
                rho_old = rho_s / A0
                sign = 1.0  # loaded: onto the elastic branch
            assert p_old < POR.pe
            # ΔP̄ ≈ K Δρ/ρ: a first Newton step of 0.6–1.25 dp, inside the exit's 1e-9 K0 = 750
            rho = rho_old * (1 + sign * 10 * dp / K0 * rng.uniform(0.5, 1.0))
            yield dp, rho, e, a_old, p_old


@pytest.mark.parametrize("start", ["elastic", "at_alpha0"])
def test_small_elastic_increment_ends_after_one_newton_step(start, monkeypatch):
    """The one-Newton-step exit (module doc) fires for small elastic increments — one EoS
    evaluation (counted on the Python version of `update_alpha`) — and its α agrees with the
    bracketed Illinois solve to round-off and with the iteration run on without the exit."""
    rng = np.random.default_rng(3)
    states = list(_small_increment_states(start, rng))
    kernel = [pa.update(AL.eos_id, AL.eos_params, PP, *state[1:])[0] for state in states]
    calls = []
    compiled = pa.pressure_derivatives

    def counted(*args):
        calls.append(1)
        return compiled(*args)

    monkeypatch.setattr(pa, "pressure_derivatives", counted)
    for (dp, rho, e, a_old, p_old), a_kernel in zip(states, kernel, strict=True):
        calls.clear()
        a1 = pa.update_alpha.py_func(AL.eos_id, AL.eos_params, PP, rho, e, a_old, p_old)
        assert len(calls) == 1
        with monkeypatch.context() as m:  # the same update with the exit switched off
            m.setattr(pa, "_ONE_STEP_TOL", 0.0)
            calls.clear()
            a_full = pa.update_alpha.py_func(AL.eos_id, AL.eos_params, PP, rho, e, a_old, p_old)
            if dp >= 1e2:  # steps above Newton's own tolerance (1e-7 |P| + 1e-16 K0) go on
                assert len(calls) >= 2
        a2 = pa._alpha_bracketed(AL.eos_id, AL.eos_params, PP, rho, e, a_old, p_old)
        assert 1.0 < a1 < A0
        assert a1 == pytest.approx(a2, rel=1e-12)
        assert a1 == pytest.approx(a_full, rel=1e-12)
        assert a_kernel == a1  # the compiled update takes the same path
