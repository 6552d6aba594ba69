"""The paper's planar impact: 4130 steel with von Mises strength on porous 2024 aluminium.

At 5e5 and 5e4 cm/s (the paper's high and low flyer speeds), planar, the
shocked aluminium's density and pressure and the interface velocity must match the impedance
match with the porous Hugoniot within 2%, with the steel's strength in the exact solution
(`hydro.exact.planar_impact`: the steel's elastic precursor and plastic wave, σ = P + 2Y/3
behind it; the porous aluminium's precursor and compaction wave of `porous_piston`). Both
materials are the flyer-plate scene's. Compared away from the waves (8 cells and more from
every exact front and from the interface). The flyer (1 cm) has void behind it, as in the
scene; the run ends before the release from its free rear surface reaches the interface.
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

#: end times (s): the low speed's compaction wave is slow, so it runs longer to leave room
#: behind it; both end before the release from the flyer's rear surface reaches the interface
END = {5.0e5: 1.2e-6, 5.0e4: 2.0e-6}
#: on the flyer side only this close to the interface (cm): at 5e4 cm/s the steel's elastic
#: precursor has come back from the rear surface as a release and met the plastic wave
NEAR = 0.3
#: steel this close to the interface (cm) is left out of the pressure check (see the test)
HEATED = 0.15
Z0 = 2.0  # cm, the impact plane
FLYER = 1.0  # cm, flyer thickness
NZ = 600
LENGTH = 3.3  # cm: void behind the flyer

#: whole-solver runs: minutes as plain Python (`nox -s nojit` runs the kernel tests)
needs_jit = pytest.mark.skipif(numba.config.DISABLE_JIT, reason="solver run: too slow without JIT")


def _doc(speed: float) -> dict:
    raw = tomllib.loads(builtin_scene_text("flyer_plate"))["materials"]
    return {
        "grid": {"nr": 1, "nz": NZ, "r": [0.0, LENGTH / NZ], "z": [0.0, LENGTH],
                 "geometry": "planar"},
        "time": {"end": END[speed], "cfl": 0.5},
        "materials": {"steel": raw["steel"], "aluminum": raw["aluminum"]},
        "regions": [
            {"name": "target", "material": "aluminum", "r": [0.0, 1.0], "z": [0.0, Z0]},
            {"name": "flyer", "material": "steel", "r": [0.0, 1.0], "z": [Z0, Z0 + FLYER],
             "velocity_z": -speed},
        ],
        "boundaries": {"r_min": "reflect", "r_max": "reflect", "z_min": "outflow",
                       "z_max": "outflow"},
    }


@needs_jit
@pytest.mark.parametrize("speed", [5.0e5, 5.0e4])
def test_strength_steel_on_porous_aluminium_matches_the_impedance_match(speed):
    scene = scene_from_document(_doc(speed))
    steel, al = scene.materials["steel"], scene.materials["aluminum"]
    assert steel.strength is not None and al.porosity is not None
    sim = build_simulation(scene)
    end = END[speed]
    sim.advance_to(end)
    f = sim.fields()
    dev = sim.strength.deviator(sim.mat.frac0, sim.mesh)
    sigma = f["pressure"][:, 0] - dev[ML.S_ZZ, :, 0]
    z = sim.mesh.z_cell[NG:-NG]
    exact = planar_impact(steel, al, speed)
    fronts = [Z0 - exact.up * end]
    fronts += [Z0 - fr.speed * end for fr in exact.target.fronts]
    fronts += [Z0 + (fr.speed - exact.speed) * end for fr in exact.flyer.fronts]
    far = np.all(np.abs(z[:, None] - np.array(fronts)[None, :]) > 8.0 * scene.grid.dz, axis=1)
    want = exact.sample(z, end, Z0)
    interface = Z0 - exact.up * end
    final = far & (np.abs(want.u + exact.up) <= 1e-9 * exact.up)  # both sides' final states
    final &= z < interface + NEAR
    target = final & (z < interface)
    assert target.sum() >= 20 and (final & (z > interface)).sum() >= 20
    al_final = exact.target.final
    np.testing.assert_allclose(f["density"][target, 0], al_final.rho, rtol=0.02)
    np.testing.assert_allclose(f["pressure"][target, 0], al_final.p, rtol=0.02)
    np.testing.assert_allclose(f["velocity_z"][final, 0], -exact.up, rtol=0.02)
    np.testing.assert_allclose(sigma[final], exact.sigma, rtol=0.02)
    # the steel's strength: behind its plastic wave P = σ − 2Y/3 (a third below σ at 5e4 cm/s).
    # Within HEATED of the interface the steel's P is high (by 15% next to it at 5e4 cm/s, 0.4%
    # at 5e5) and its deviator below yield by as much, σ still right: the interface rings while
    # the compaction wave forms (σ up to 1.23× the final value in the first 0.2 µs) and the
    # elastic unloading from the overshoots leaves the steel below yield (docs/solver.md
    # "Strength"); against solid aluminium the same steel is within 0.3%.
    flyer = final & (z > interface + HEATED)
    assert flyer.sum() >= 15
    np.testing.assert_allclose(f["pressure"][flyer, 0], exact.flyer.final.p, rtol=0.02)
    assert exact.flyer.final.p == pytest.approx(
        exact.sigma - 2.0 / 3.0 * steel.strength.yield_strength, rel=1e-9)
