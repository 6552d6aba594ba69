"""Strength across a material interface: planar impacts against `hydro.exact.planar_impact`.

A flyer moving toward −z hits a target at rest at z0 (planar, along z); one of the two has von
Mises strength, the other none. The mixed cell at the interface holds a material without
strength next to one with it (cell stress Σ f_m s_m, docs/solver.md "Strength"). Away from the
waves (8 cells and more from every exact front and from the interface) the longitudinal stress
σ = P − s_zz, the density and the velocity must match the exact wave trains within 2%
(the bar for strength): the elastic precursor and the plastic wave on the strength side,
one shock on the other, and the interface velocity and stress of the impedance match.
"""

from __future__ import annotations

import tomllib

import numba
import numpy as np
import pytest

from hydro.exact import planar_impact
from hydro.materials import layout as ML
from hydro.scene import scene_from_document
from hydro.scenes import builtin_scene_text
from hydro.solver.build import build_simulation
from hydro.solver.grid.layout import NG

END = 1.5e-6  # s
Z0 = 1.2  # cm, the impact plane
NZ = 440
LENGTH = 2.2  # cm
AL_STRENGTH = {"model": "von_mises", "poisson_ratio": 0.33, "yield_strength": 3.0e9}

#: whole-solver runs: minutes as plain Python (`nox -s nojit` runs the kernel tests)
needs_jit = pytest.mark.skipif(numba.config.DISABLE_JIT, reason="solver run: too slow without JIT")


def _materials(steel_strength: bool, al_strength: bool) -> dict:
    raw = tomllib.loads(builtin_scene_text("flyer_plate"))["materials"]
    steel = {"eos": raw["steel"]["eos"]}
    if steel_strength:
        steel["strength"] = raw["steel"]["strength"]  # the paper's 4130 steel
    al = {"eos": raw["aluminum"]["eos"]}  # solid: the porosity table is left out
    if al_strength:
        al["strength"] = AL_STRENGTH
    return {"steel": steel, "aluminum": al}


def _impact_doc(speed: float, steel_strength: bool, al_strength: bool) -> dict:
    return {
        "grid": {"nr": 1, "nz": NZ, "r": [0.0, LENGTH / NZ], "z": [0.0, LENGTH],
                 "geometry": "planar"},
        "time": {"end": END, "cfl": 0.5},
        "materials": _materials(steel_strength, al_strength),
        "regions": [
            {"name": "target", "material": "aluminum", "r": [0.0, 1.0], "z": [0.0, Z0]},
            {"name": "flyer", "material": "steel", "r": [0.0, 1.0], "z": [Z0, LENGTH],
             "velocity_z": -speed},
        ],
        "boundaries": {"r_min": "reflect", "r_max": "reflect", "z_min": "outflow",
                       "z_max": "outflow"},
    }


def _run(speed, steel_strength, al_strength):
    scene = scene_from_document(_impact_doc(speed, steel_strength, al_strength))
    sim = build_simulation(scene)
    sim.advance_to(END)
    f = sim.fields()
    dev = sim.strength.deviator(sim.mat.frac0, sim.mesh)
    sigma = f["pressure"][:, 0] - dev[ML.S_ZZ, :, 0]
    exact = planar_impact(scene.materials["steel"], scene.materials["aluminum"], speed)
    return scene, sim.mesh.z_cell[NG:-NG], sigma, f, exact


def _far_from_waves(z, exact, dz):
    fronts = [Z0 - exact.up * END]
    fronts += [Z0 - f.speed * END for f in exact.target.fronts]
    fronts += [Z0 + (f.speed - exact.speed) * END for f in exact.flyer.fronts]
    return np.all(np.abs(z[:, None] - np.array(fronts)[None, :]) > 8.0 * dz, axis=1), fronts


@needs_jit
@pytest.mark.parametrize(("speed", "steel_strength", "al_strength", "regimes"), [
    (5.0e4, False, True, ("two_wave", "shock")),  # strength target, fluid flyer
    (5.0e4, True, False, ("shock", "two_wave")),  # the paper's strength steel on fluid Al
])
def test_impact_with_strength_on_one_side_matches_the_exact_wave_trains(
        speed, steel_strength, al_strength, regimes):
    scene, z, sigma, f, exact = _run(speed, steel_strength, al_strength)
    kinds = tuple("two_wave" if len(t.fronts) == 2 else "shock"
                  for t in (exact.target, exact.flyer))
    assert kinds == regimes
    far, fronts = _far_from_waves(z, exact, scene.grid.dz)
    want = exact.sample(z, END, Z0)
    inside = far & (z > min(fronts) + 0.05) & (z < max(fronts) - 0.05)  # the disturbed part
    assert inside.sum() >= 150
    np.testing.assert_allclose(sigma[inside], want.sigma[inside], rtol=0.02)
    np.testing.assert_allclose(f["density"][inside, 0], want.rho[inside], rtol=0.02)
    # the final states on both sides of the interface (the exact σ is continuous there)
    shocked = inside & (np.abs(want.u + exact.up) <= 1e-9 * exact.up)
    assert shocked.sum() >= 40
    np.testing.assert_allclose(f["velocity_z"][shocked, 0], -exact.up, rtol=0.02)
    np.testing.assert_allclose(sigma[shocked], exact.sigma, rtol=0.02)
