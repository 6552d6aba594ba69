"""Mie–Grüneisen in the solver: a symmetric steel-on-steel impact (one material, planar).

Two steel slabs meet at z = 1 cm with ∓v. By symmetry the interface is at rest and each side
carries a shock whose state is the Hugoniot state at particle speed v, which
`hydro.materials.hugoniot_state` computes independently from the same EoS. The plateau
between the two shocks must match it (1% is asked for Mie–Grüneisen problems): pressure
and interface velocity everywhere on it, density away from the impact plane (wall heating).
"""

from __future__ import annotations

import tomllib

import numpy as np
import pytest

from hydro import run
from hydro.materials import hugoniot_state
from hydro.scene import scene_from_document
from hydro.scenes import builtin_scene_text

END = 1.0e-6  # s


def _impact(speed: float, nz: int = 200) -> dict:
    steel = tomllib.loads(builtin_scene_text("flyer_plate"))["materials"]["steel"]["eos"]
    return {
        "grid": {"nr": 1, "nz": nz, "r": [0.0, 2.0 / nz], "z": [0.0, 2.0], "geometry": "planar"},
        "time": {"end": END, "cfl": 0.5},
        "materials": {"steel": {"eos": steel}},
        "regions": [
            {"name": "lower", "material": "steel", "r": [0.0, 1.0], "z": [0.0, 1.0],
             "velocity_z": speed},
            {"name": "upper", "material": "steel", "r": [0.0, 1.0], "z": [1.0, 2.0],
             "velocity_z": -speed},
        ],
        "boundaries": {"r_min": "reflect", "r_max": "reflect", "z_min": "outflow",
                       "z_max": "outflow"},
        "output": {"fields": ["pressure", "velocity_z"]},
    }


@pytest.mark.parametrize("speed", [5.0e4, 5.0e5])  # the paper's low and high flyer speeds
def test_symmetric_steel_impact_reaches_the_hugoniot_state(speed):
    scene = scene_from_document(_impact(speed))
    ds = run(scene)
    shock = hugoniot_state(scene.materials["steel"], speed)
    z = ds.z.values
    plateau = np.abs(z - 1.0) < 0.6 * (shock.us - speed) * END  # well inside both shocks
    assert plateau.sum() >= 10
    pressure = ds.pressure.values[-1, plateau, 0]
    np.testing.assert_allclose(pressure, shock.p, rtol=0.01)
    # the two cells at the impact plane carry the classic wall-heating error of artificial
    # viscosity (excess entropy where the shocks were born: density low, by 3% at 5e5 cm/s)
    away = plateau & (np.abs(z - 1.0) > 2.0 * scene.grid.dz)
    np.testing.assert_allclose(ds.density.values[-1, away, 0], shock.rho, rtol=0.01)
    assert np.max(np.abs(ds.velocity_z.values[-1, plateau, 0])) <= 0.01 * speed
