"""The map aluminium parameter → density field is continuous.

`hydro.sensitivity` runs a scene with a parameter multiplied by 1 + h for h = 1e-9 and 1e-6:
a continuous, piecewise-smooth map responds linearly, so the 1e-6 response is ~1000 × the
1e-9 one; a decision that flips (threshold, sign test, clip) gives a response that does not
shrink with h. Bounds of the issue: at 1e-9, RMS ≤ 1e-6 g/cm³ and every cell ≤ 1e-4 g/cm³;
ratio of the responses in [100, 10000].
"""

from __future__ import annotations

import tomllib

import numpy as np
import pytest

from hydro import load_scene, sensitivity
from hydro.materials import porosity
from hydro.scene import scene_from_document
from hydro.scenes.flyer_plate import inferred_parameters, overrides, planar_column
from hydro.solver.boundaries import free_surface
from hydro.solver.cell_physics import porous_update
from hydro.solver.grid.layout import NG
from hydro.solver.remap import interface

RMS_BOUND, CELL_BOUND = 1e-6, 1e-4
#: Round-off floor of a response (g/cm³ RMS, ~3e-11 of a 3 g/cm³ density): a shock front
#: turns the last bits into ~1e-11 g/cm³ by 12 µs (the low-speed column's aluminium shock, 3e-11
#: RMS and 2e-10 in a cell now, ~1.5e-11 before the contact fix, while its 1e-9 response to
#: gamma0 is 4e-13 to 6e-13). The ratio of two responses is checked unless both are at this
#: floor (the 1e-6 one scaled by 1e-3); a decision that flips moved the field by 1e-3 to 1e-1.
ROUNDOFF = 1e-10


def _assert_continuous(result, label):
    for t, time in enumerate(result.times):
        where = f"{label}, t = {time * 1e6:g} µs"
        assert result.rms[0, t] <= RMS_BOUND, where
        assert result.max[0, t] <= CELL_BOUND, where
        if result.rms[0, t] > ROUNDOFF or result.rms[1, t] > 1e3 * ROUNDOFF:
            assert 100.0 <= result.ratio[0, t] <= 1e4, where


COLUMN_TIMES = [0.3e-6, 2e-6, 4e-6, 8e-6, 12e-6]


@pytest.mark.parametrize("velocity", ["low", "medium", "high"])
def test_the_flyer_plate_column_responds_linearly_to_gamma0(velocity):
    """The issue's 1-D column (1 × 122 planar, no wall, strength, porosity or cutoff): the void
    gap closing at impact no longer flips a decision (it moved two cells by 2.8e-3 for a
    1e-15 change of gamma0), to 12 µs at every speed (the medium speed's ratio was ~100 from
    8 µs until contact came on time). At 0.3 µs the low and medium speeds' gap is still open
    (contact at 2 and 1 µs): the sample is at rest and its response round-off (1e-6: 1.6e-15
    and 1.7e-14 g/cm³ RMS; before the contact fix its top nodes moved with the steel already)."""
    scene = scene_from_document(planar_column(velocity=velocity))
    result = sensitivity(scene, "gamma0", rel_steps=(1e-9, 1e-6), times=COLUMN_TIMES)
    _assert_continuous(result, f"column {velocity}")


def test_the_flyer_plate_16x122_is_continuous_at_4_and_8_us():
    """The flyer plate at 16 × 122, all three speeds, each of the nine aluminium parameters,
    at 4 and 8 µs: within the bounds and linear (before: 0.03 g/cm³ RMS for gamma0 at the high
    speed at 4 µs, the PLIC, porous sound-speed and free-surface rules flipping on round-off;
    at 8 µs 12 of the 27 cases, the outflow side's free-surface blend at the case wall and the
    pure/mixed switch of the remap's face values flipping)."""
    for velocity in ("low", "medium", "high"):
        scene = load_scene("flyer_plate", {**overrides(velocity), "grid.nr": 16, "grid.nz": 122})
        for parameter in inferred_parameters():
            result = sensitivity(scene, parameter, rel_steps=(1e-9, 1e-6), times=[4e-6, 8e-6])
            _assert_continuous(result, f"flyer {velocity} {parameter}")


@pytest.mark.parametrize("parameter", ["gamma0", "ps"])
def test_the_flyer_plate_16x122_at_the_high_speed_is_continuous_to_12_us(parameter):
    """The paper's high speed to the end time (0 of 27 cases within the bar at 12 µs before
    the case's outer faces became `free` sides)."""
    scene = load_scene("flyer_plate", {**overrides("high"), "grid.nr": 16, "grid.nz": 122})
    result = sensitivity(scene, parameter, rel_steps=(1e-9, 1e-6), times=[4e-6, 8e-6, 12e-6])
    _assert_continuous(result, f"flyer high {parameter}")


@pytest.mark.parametrize(("velocity", "parameter"),
                         [("medium", "gamma0"), ("medium", "ps"), ("low", "ps"), ("low", "gamma0")])
def test_the_flyer_plate_16x122_is_continuous_at_every_output(velocity, parameter):
    """The acceptance check at 4, 8 and 12 µs for the low and medium speeds (before the
    viscosity limiter's ratio floor: ratio 0.7-92 at 12 µs in 16 of the 18 cases; low speed,
    gamma0, ratio 55 at 12 µs before the PLIC blend covered diffuse fractions)."""
    scene = load_scene("flyer_plate", {**overrides(velocity), "grid.nr": 16, "grid.nz": 122,
                                       "time.outputs": [4e-6, 8e-6, 12e-6]})
    result = sensitivity(scene, parameter, rel_steps=(1e-9, 1e-6))
    _assert_continuous(result, f"flyer {velocity} {parameter}")


@pytest.mark.parametrize("parameter", ["gamma0", "ps"])
def test_the_flyer_plate_32x244_at_the_high_speed_is_continuous_to_12_us(parameter):
    """The grid above the study's: the compacted sample and the steel flyer open spall zones
    of scattered void (1-40 % per cell) from ~4.5 µs; PLIC normals of those diffuse fractions,
    ratios of small differences, made the response saturate (gamma0: RMS 2e-2, ratio 1.5 at
    8 µs) until the blend toward the uniform share covered gradients below a quarter of a sharp
    interface's (`interface.GRAD_FULL`)."""
    scene = load_scene("flyer_plate", {**overrides("high"), "grid.nr": 32, "grid.nz": 244})
    result = sensitivity(scene, parameter, rel_steps=(1e-9, 1e-6), times=[4e-6, 8e-6, 12e-6])
    _assert_continuous(result, f"flyer 32 x 244 high {parameter}")


def test_the_nonlinear_region_of_a_linear_response_is_empty():
    """`nonlinear_region` on the column at the high speed, linear to 12 µs: no cell flagged,
    and the response outside the (empty) region scales with the step (1e-6 / 1e-9)."""
    from hydro.sensitivity import nonlinear_region

    scene = scene_from_document(planar_column(velocity="high"))
    document = tomllib.loads(scene.toml)
    document["time"].update(outputs=[2e-6, 4e-6], end=4e-6)
    region = nonlinear_region(scene_from_document(document), "gamma0")
    assert not region.mask.any()
    assert np.all(region.cell_share == 0.0) and np.all(np.isnan(region.extent))
    np.testing.assert_allclose(region.ratio_outside, 1000.0, rtol=0.05)


def test_a_weak_phase_gradient_blends_continuously_to_the_uniform_share():
    """A phase whose Youngs gradient is round-off gets (almost) the uniform share f, and the
    share moves continuously as the gradient grows (it jumped from f to the PLIC share of an
    arbitrary direction at the first non-zero bit). The void (the last phase) blends up to a
    quarter of a sharp interface's gradient: its diffuse distributions are no interface."""
    shares, void_shares = [], []
    for eps in (0.0, 1e-16, 1e-12, 1e-6, 1e-2, 0.5):
        frac = np.zeros((2, 3, 3))
        frac[0] = 0.5
        frac[0, 2, :] += eps  # the phase above has a bit more of it
        frac[1] = 1.0 - frac[0]
        owner = np.full((3, 3), interface.MIXED, dtype=np.int64)
        la, lb, ld = (np.zeros((2, 3, 3)) for _ in range(3))
        interface.reconstruct(frac, 2, owner, la, lb, ld)
        shares.append(interface.slab_fraction(frac[0, 1, 1], la[0, 1, 1], lb[0, 1, 1],
                                              ld[0, 1, 1], 0.0, 1.0, 0.9, 1.0))
        void_shares.append(interface.slab_fraction(frac[1, 1, 1], la[1, 1, 1], lb[1, 1, 1],
                                                   ld[1, 1, 1], 0.0, 1.0, 0.9, 1.0))
    assert shares[0] == 0.5
    assert abs(shares[1] - 0.5) < 1e-11
    assert abs(shares[2] - 0.5) < 1e-7
    assert shares[4] == pytest.approx(1.0)  # a real gradient: the material lies at the top
    assert shares[1] <= shares[2] <= shares[3] <= shares[4]
    # the void below it: |∇f|₁ = 4 eps, PLIC share of the top slab 0, uniform share 0.5
    weight = 0.04 / interface.VOID_GRAD_FULL
    assert void_shares[4] == pytest.approx((1.0 - weight) * 0.5)
    assert void_shares[5] == pytest.approx(0.0, abs=1e-12)  # a sharp interface: PLIC
    assert void_shares[0] >= void_shares[3] >= void_shares[4] >= void_shares[5]


def test_the_slab_area_keeps_its_digits_for_a_small_normal_component():
    """Factored corner area: a = 1e-12 gives the aligned area to 1e-12, not to round-off over
    a (the cancellation α² − (α − a)² lost 1e-4 of it)."""
    d = 0.3
    for a in (1e-12, 1e-9, 1e-6):
        area = interface.area_below(a, 1.0 - a, d, 0.0, 1.0, 0.0, 1.0)
        exact = (d - 0.5 * a) / (1.0 - a)
        assert area == pytest.approx(exact, rel=1e-13, abs=1e-15)


def test_the_porous_sound_speed_is_continuous_through_zero_pressure():
    """c² blends from the solid's c̄² (P ≤ 0) to h² c̄² over 0 ≤ P ≤ SOLID_BLEND Pe."""
    scene = load_scene("porous_piston")
    mat = scene.materials["aluminum"]
    ep, pp = mat.eos_params, mat.porosity_params
    alpha = mat.initial_alpha
    rho_p = mat.eos.rho0 / alpha
    state = porous_update._state.py_func
    speeds = [state(mat.eos_id, ep, pp, rho_p * (1.0 + x), 0.0, alpha)
              for x in (-1e-12, -1e-15, 1e-15, 1e-12)]
    cs = [c for _, c in speeds]
    assert speeds[0][0] < 0.0 < speeds[-1][0]
    assert max(cs) - min(cs) < 1e-6 * max(cs)


def test_a_slow_receding_boundary_node_is_a_partial_free_surface():
    """The free-surface weight rises linearly with the inward speed up to U_FREE, so a
    round-off velocity gives a round-off weight (it was all or nothing on its sign)."""
    nr = nz = 4
    shape = (nz + 2 * NG + 1, nr + 2 * NG + 1)
    vel_r, vel_z, free = np.zeros(shape), np.zeros(shape), np.zeros(shape)
    density = np.ones((nz + 2 * NG, nr + 2 * NG))
    volume = np.ones_like(density)
    bc = np.array([3, 3, 3, 3], dtype=np.int64)  # every side outflow
    from hydro.solver.grid.layout import OUTFLOW
    bc[:] = OUTFLOW
    k = NG + 2
    for u, weight in ((-1e-11, 0.0), (1e-11, 1e-9), (0.5 * free_surface.U_FREE, 0.5),
                      (10.0, 1.0)):
        vel_r[k, NG] = u  # the r_min side: inward is +r
        free_surface.receding_nodes(vel_r, vel_z, density, volume, bc, np.zeros(4), free, nr,
                                    nz)
        assert free[k, NG] == pytest.approx(weight, rel=1e-12, abs=1e-300)
        # a `free` side (vacuum beyond): a free surface whatever the direction
        free_surface.receding_nodes(vel_r, vel_z, density, volume, bc, np.ones(4), free, nr,
                                    nz)
        assert free[k, NG] == 1.0


def test_the_flat_part_rule_is_continuous_below_alpha0():
    """A tension start state one bit below α0 updates like the state at α0 (before: it
    integrated from its own (P^n, α^n), ~1e-7 in α away at P^n = −1e5 dyne/cm²)."""
    scene = load_scene("porous_piston")
    mat = scene.materials["aluminum"]
    ep, pp = mat.eos_params, mat.porosity_params
    a0 = mat.initial_alpha
    rho = 1.0005 * mat.eos.rho0 / a0  # compressed a little: P > 0 at α0
    new_alpha = porous_update._new_alpha.py_func
    p_at_a0 = porous_update._state.py_func(mat.eos_id, ep, pp, rho, 0.0, a0)[0]
    assert p_at_a0 > 0.0
    at_a0 = new_alpha(mat.eos_id, ep, pp, rho, 0.0, a0, -1e5, p_at_a0)
    # one bit below α0: as at α0 to well within round-off of P (a jump of ~1e-7 in α before)
    below = new_alpha(mat.eos_id, ep, pp, rho, 0.0, np.nextafter(a0, 0.0), -1e5, p_at_a0)
    assert abs(below - at_a0) < 1e-14
    # the start slides to the state's own over α0 − α^n up to |dα/dP|(α0) |P^n| ≈ 1.8e-7
    scale = abs(porosity.dalpha_dp_elastic(pp, a0)) * 1e5
    gaps = scale * np.array([1e-6, 0.1, 0.3, 0.6, 0.99, 1.5])
    values = [new_alpha(mat.eos_id, ep, pp, rho, 0.0, a0 - g, -1e5, p_at_a0) for g in gaps]
    own = porosity.update_alpha(mat.eos_id, ep, pp, rho, 0.0, a0 - gaps[-1], -1e5)
    assert values[-1] == pytest.approx(own, abs=1e-15)
    steps = np.diff([at_a0, *values])
    assert np.all(steps <= 1e-15) or np.all(steps >= -1e-15)
    assert abs(values[0] - at_a0) < 1e-5 * abs(own - at_a0)


def test_the_porous_piston_no_longer_amplifies_a_1e_15_change():
    """porous_piston (400 cells), gamma0 × (1 + 1e-15): the flat-part flip made the density
    move by 6.7e-6 g/cm³ RMS at 2.5 µs; now round-off growth in the precursor foot leaves
    ~1e-8 (not yet linear in the step: docs/solver.md 'Continuity')."""
    scene = load_scene("porous_piston", {"grid.nz": 400})
    result = sensitivity(scene, "gamma0", rel_steps=(1e-15,), times=[2.5e-6], cell_threshold=1e-9)
    assert result.rms[0, 0] < 2e-7


def test_a_nearly_pure_stencil_blends_the_van_leer_face_value_in():
    """The remap's face value of a material whose upwind neighbour holds 1e-11 of void (a
    'mixed' cell to `interface.classify`) is the pure run's van Leer value to round-off, and
    the slope fades out linearly over PURE_BLEND (before: donor cell as soon as the neighbour
    counted as mixed, a jump of the whole slope term)."""
    from hydro.solver.remap import mixed_remap

    pure_flux = mixed_remap._pure_flux.py_func
    blend = mixed_remap.PURE_BLEND
    r_u, r_d, r_w, e_u, e_d, e_w = 2.0, 2.5, 2.6, 1e10, 1.2e10, 1.3e10
    flux, vol = 0.1, 1.0

    def mass(f_u):
        return pure_flux(flux, 0, 0, f_u, 1.0, 1.0, r_u, r_d, r_w, e_u, e_d, e_w, vol, 1.0)[1]

    full, donor = mass(1.0), flux * r_d
    assert full - donor > 1e-3  # the slope term is real here
    assert mass(1.0 - 1e-11) == pytest.approx(full, rel=1e-9)
    assert mass(1.0 - 1.5 * blend) == pytest.approx(0.5 * (full + donor), rel=1e-9)
    assert mass(1.0 - 2.0 * blend) == pytest.approx(donor, rel=1e-12)
    assert mixed_remap.purity_weight(0.5, 1.0, 1.0) == 0.0


def test_the_viscosity_limiter_ignores_jumps_at_round_off_and_keeps_resolved_ones():
    """Christensen's ψ from r = Δu_nb Δu/(Δu² + δ²), δ = 1e-10 c: jumps far below δ (the
    background's round-off) give ψ = 0 whatever their signs, so q is its full, vanishing
    value and a last-bit change of a neighbour moves it by nothing; resolved jumps give the
    plain ratio's ψ to (δ/Δu)² (smooth: ψ = 1, q ≈ 0; a shock: ψ = 0)."""
    from hydro.solver.lagrange.viscosity import Q_LINEAR, Q_QUADRATIC, Q_RATIO_FLOOR, _limited_q

    rho, c = 2.7, 5.0e5
    du = -1.0e-11
    full = rho * (Q_QUADRATIC * du * du + Q_LINEAR * c * abs(du))
    for du_minus, du_plus in [(-1e-11, -1e-11), (2e-11, -3e-11), (-5e-12, 7e-12)]:
        q = _limited_q(du, du_minus, du_plus, rho, c, Q_QUADRATIC, Q_LINEAR)
        assert q == pytest.approx(full, rel=1e-9)
    # resolved: a smooth compression (equal jumps) has no q, an isolated jump the full one
    shock = rho * (Q_QUADRATIC * 100.0 + Q_LINEAR * c * 10.0)
    smooth = _limited_q(-10.0, -10.0, -10.0, rho, c, Q_QUADRATIC, Q_LINEAR)
    assert 0.0 <= smooth <= 2.0 * (Q_RATIO_FLOOR * c / 10.0) ** 2 * shock  # 1 − ψ = (δ/Δu)²
    assert _limited_q(-10.0, 0.0, 0.0, rho, c, Q_QUADRATIC, Q_LINEAR) == pytest.approx(shock)
    # void (c = 0) with a vanishing jump stays finite
    assert np.isfinite(_limited_q(-1e-170, 1e-170, -1e-170, 0.0, 0.0, Q_QUADRATIC, Q_LINEAR))
