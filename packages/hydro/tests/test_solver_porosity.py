"""P–α porosity in the solver: a piston into porous aluminium against `exact.porous_piston`.

The `porous_piston` scene runs in the piston's frame: the porous aluminium streams at −u_p onto
a rigid wall at z = 0, so the exact fronts move at U_s − u_p and the states behind them at
u − u_p. Front positions come from the pressure profile (the jump's integral between the
plateaus, a sub-cell measure), their speeds from two output times (which cancels the start-up
offset); plateau states are medians between the fronts. Both regimes of the issue are run:
ce = 1.5e5 (far below cs: precursor at 1.6e5 cm/s, a partial compaction to α = 1.073) and
ce = 5e5 (near cs: a fast precursor, full compaction to α = 1 behind it).
"""

from __future__ import annotations

import numpy as np
import pytest

from hydro.exact.piston import porous_piston, release_alpha
from hydro.scene import load_scene
from hydro.solver.build import build_simulation

TOL = 0.02  # the bar: front speeds and states within 2% of the exact solution


def _piston_scene(ce: float, up: float, length: float, nz: int, t_end: float, **extra):
    return load_scene("porous_piston", {
        "materials.aluminum.porosity.ce": ce, "regions.sample.velocity_z": -up,
        "grid.z": [0.0, length], "regions.sample.z": [0.0, length], "grid.nz": nz,
        "time.end": t_end, "time.outputs": [t_end], **extra})


def _profiles(scene, times):
    """Pressure, density, velocity and α along z (planar, one column) at each time."""
    sim = build_simulation(scene)
    out = []
    for t in times:
        sim.advance_to(t)
        f = sim.fields()
        out.append({"p": f["pressure"][:, 0], "rho": f["density"][:, 0],
                    "u": f["velocity_z"][:, 0], "alpha": f["distension"][0, :, 0]})
    return sim, out


def _front(z, dz, p, z1, z2, p_behind, p_ahead):
    """Position (cm) of the jump from p_behind (low z) to p_ahead within [z1, z2]."""
    sel = (z > z1) & (z < z2)
    share = (p[sel] - p_ahead) / (p_behind - p_ahead)
    return z[sel][0] - 0.5 * dz + share.sum() * dz


def _plateau(z, values, z1, z2):
    return float(np.median(values[(z > z1) & (z < z2)]))


CASES = [  # ce, u_p, grid length, cells, end time
    pytest.param(1.5e5, 2.0e4, 1.0, 200, 5.0e-6, id="small_ce_partial_compaction"),
    pytest.param(5.0e5, 5.0e4, 1.5, 300, 2.6e-6, id="large_ce_full_compaction"),
]


@pytest.mark.parametrize(("ce", "up", "length", "nz", "t_end"), CASES)
def test_piston_precursor_and_compaction_wave_match_the_exact_solution(ce, up, length, nz,
                                                                       t_end):
    scene = _piston_scene(ce, up, length, nz, t_end)
    material = scene.materials["aluminum"]
    exact = porous_piston(material, up)
    assert exact.regime == "two_wave"
    pre, comp = exact.precursor, exact.compaction
    times = (0.5 * t_end, t_end)
    _, prof = _profiles(scene, times)
    z, dz = scene.grid.z_centres, length / nz
    positions = {"precursor": [], "compaction": []}
    for t, pr in zip(times, prof, strict=True):
        zc, zp = (comp.speed - up) * t, (pre.speed - up) * t
        states = {
            "compaction": (10 * dz, zc - 6 * dz),
            "precursor": (zc + 6 * dz, zp - 6 * dz),
        }
        p_c = _plateau(z, pr["p"], *states["compaction"])
        p_x = _plateau(z, pr["p"], *states["precursor"])
        positions["compaction"].append(_front(z, dz, pr["p"], 0.5 * zc, 0.5 * (zc + zp), p_c,
                                              p_x))
        positions["precursor"].append(_front(z, dz, pr["p"], 0.5 * (zc + zp),
                                             min(zp + 0.5 * (zp - zc), length - 4 * dz), p_x,
                                             0.0))
        if t != t_end:
            continue
        for front, (z1, z2) in states.items():
            behind = (comp if front == "compaction" else pre).behind
            got = {key: _plateau(z, pr[key], z1, z2) for key in ("p", "rho", "alpha", "u")}
            assert got["p"] == pytest.approx(behind.p, rel=TOL), front
            assert got["rho"] == pytest.approx(behind.rho, rel=TOL), front
            assert got["alpha"] == pytest.approx(behind.alpha, rel=TOL), front
            # velocity relative to the unshocked material, 2% of the jump
            assert got["u"] + up == pytest.approx(behind.u, rel=TOL, abs=TOL * up), front
            # α between the bounds of the model where there is material (void enters the
            # top through the outflow side as the material streams down)
            alpha = pr["alpha"][np.isfinite(pr["alpha"])]
            assert np.all((alpha >= 1.0) & (alpha <= material.initial_alpha))
    for front, exact_front in (("precursor", pre), ("compaction", comp)):
        za, zb = positions[front]
        speed = (zb - za) / (times[1] - times[0]) + up
        assert speed == pytest.approx(exact_front.speed, rel=TOL), front


def test_unloading_recovers_alpha_only_along_the_elastic_branch():
    """A 0.3 cm porous slab (free surface to void behind it) on the wall: the compaction wave
    crushes the slab near the wall to the exact state (α_c, P_c); the release from the free
    surface then brings it down to P ≈ 0 (spalling at the tension limit). The α left there
    is the elastic-branch release from (α_c, P_c) (`release_alpha`), far below α0."""
    ce, up = 1.5e5, 2.0e4
    scene = load_scene("porous_piston", {
        "materials.aluminum.porosity.ce": ce, "regions.sample.velocity_z": -up,
        "grid.z": [0.0, 0.6], "regions.sample.z": [0.0, 0.3], "grid.nz": 120,
        "time.end": 8.0e-6, "time.outputs": [8.0e-6]})
    material = scene.materials["aluminum"]
    crushed = porous_piston(material, up).compaction.behind
    sim, (pr,) = _profiles(scene, [8.0e-6])
    # 0.015–0.065 cm: crushed by the exact compaction wave first. The three cells at the wall
    # keep the start-up's boundary layer: the crush starts there from rest, and the slab's
    # spall void next to the wall is remapped as a diffuse fraction (no interface): they fall
    # 100 %, 14 % and 2.2 % short of the elastic part's recovery (the bar below is 2 %)
    near_wall = slice(3, 13)
    present = np.isfinite(pr["alpha"][near_wall])  # spall gaps are void
    assert present.sum() >= 6
    p, alpha = pr["p"][near_wall][present], pr["alpha"][near_wall][present]
    assert np.all(np.abs(p) < 1e-3 * crushed.p)  # released
    assert sim.spall_cells > 0  # the rebound pulled the slab apart at the tension limit
    released = release_alpha(material, crushed.alpha, crushed.p, p)
    a0 = material.initial_alpha
    assert np.all(released > crushed.alpha)  # the elastic part does come back …
    np.testing.assert_allclose(alpha, released, atol=TOL * (released - crushed.alpha).min())
    assert np.all(alpha < crushed.alpha + 0.05 * (a0 - crushed.alpha))  # … the rest does not


def test_update_kernel_agrees_with_the_point_update_including_its_shortcuts():
    """`porous_state_update` against `porosity.update` cell by cell: a crushing state, an
    elastic one below the crush curve, a fully compacted one (the α = 1 shortcut) and an
    unshocked one in round-off tension at α0 (the tension shortcut, from (0, α0))."""
    from hydro.materials import porosity as pa
    from hydro.solver.cell_physics.porous_update import porous_state_update

    material = load_scene("porous_piston").materials["aluminum"]
    eid, ep, pp = material.eos_id, material.eos_params, material.porosity_params
    a0 = material.initial_alpha
    #                 ρ (g/cm³), E (erg/g), α_old, P_old (dyne/cm²)
    states = np.array([[2.40, 5.0e7, 1.20, 1.5e9],
                       [2.30, 4.0e7, 1.10, 3.0e9],
                       [2.90, 3.0e8, 1.00, 2.0e10],
                       [2.127 * (1.0 - 1e-15), 0.0, a0, -1.0e-3]])
    shape = (5, len(states) + 4)  # one interior row (2 ghost layers all round)
    cells = (2, slice(2, 2 + len(states)))

    def field(col):
        out = np.ones(shape)
        out[cells] = states[:, col]
        return out

    rho, ener, a_old, p_old = (field(c) for c in range(4))
    frac = np.ones(shape)
    alpha, p, c = np.zeros(shape), np.zeros(shape), np.zeros(shape)
    porous_state_update(eid, ep, pp, frac, rho, ener, a_old, p_old, alpha, p, c,
                          len(states), 1)
    for i, (r, e, ao, po) in enumerate(states):
        ref_a, ref_p = pa.update(eid, ep, pp, r, e, ao, max(po, 0.0) if ao >= a0 else po)
        assert alpha[2, 2 + i] == pytest.approx(ref_a, rel=1e-12, abs=1e-12)
        assert p[2, 2 + i] == pytest.approx(ref_p, rel=1e-9, abs=1e-6)
        assert 1.0 <= alpha[2, 2 + i] <= a0 and c[2, 2 + i] > 0.0
    assert alpha[2, 4] == 1.0 and alpha[2, 5] == a0 and p[2, 5] <= 0.0


def test_a_scene_without_porosity_calls_no_porosity_kernel(monkeypatch):
    import hydro.solver.cell_physics.porosity_step as porosity_step

    def forbidden(*args):
        raise AssertionError("a P–α kernel ran in a scene without porosity")

    for name in ("porous_state_update", "porous_eos", "alpha_fluxes_r",
                 "alpha_fluxes_z", "alpha_mass", "alpha_from_mass"):
        monkeypatch.setattr(porosity_step, name, forbidden)
    scene = load_scene("impact_steel_aluminium", {"grid.nz": 60})
    sim = build_simulation(scene)
    assert sim.porosity is None and sim.porous == []
    for _ in range(5):
        sim.step(scene.time.end)
    assert sim.stats.steps == 5
