"""Outflow sides where the boundary recedes into the grid are free surfaces (`free_surface`).

A steel slab at P0 = 1e10 dyne/cm² (0.6% compression) moves away from the z_min outflow side
at u0 = 2e4 cm/s, void above it. Nothing lies beyond the side, so the face it leaves is a free
surface: a rarefaction runs into the slab and behind it the steel is at P = 0 with velocity
u0 − ∫ dP/(ρc) ≈ u0 − P0/(ρ0 c0) (the Riemann invariant of a simple wave; the acoustic value is
within ~1% for this compression). Bounds: |P| ≤ 2% of P0 and the velocity change within 3%
behind the rarefaction, what the same slab's free surface inside the grid (void beyond it)
gives at this resolution (1.5% ringing). With the zero-gradient copy the side held the slab at P0
and u0, as if more steel lay beyond it.
"""

from __future__ import annotations

import numpy as np
import pytest

from hydro import run
from hydro.scene import scene_from_document

STEEL = {"model": "mie_gruneisen", "rho0": 7.81, "cs": 4.58e5, "s": 1.49, "gamma0": 1.69,
         "cv": 5.091e10}
P0 = 1.0e10
U0 = 2.0e4
END = 6.0e-7  # s: the rarefaction head (c + u0 ≈ 4.8e5 cm/s) at z ≈ 0.3 cm


def _scene(velocity_z: float, cfl: float = 0.5, z_min: str = "outflow"):
    return scene_from_document({
        "name": "receding_slab",
        "grid": {"nr": 3, "nz": 100, "r": [0.0, 0.03], "z": [0.0, 1.0], "geometry": "planar"},
        "time": {"end": END, "outputs": [END], "cfl": cfl},
        "materials": {"steel": {"eos": STEEL}},
        "regions": [{"name": "slab", "material": "steel", "r": [0.0, 0.03], "z": [0.0, 0.7],
                     "pressure": P0, "velocity_z": velocity_z}],
        "boundaries": {"r_min": "reflect", "r_max": "reflect", "z_min": z_min,
                       "z_max": "outflow"},
        "output": {"fields": ["density", "partial_density", "pressure", "velocity_z"]},
    })


@pytest.mark.parametrize("cfl", [0.5, 0.2, 0.1])
def test_a_slab_receding_from_an_outflow_side_releases_as_from_a_free_surface(cfl):
    """At every step size: the free node keeps its own velocity from step to step (a kick
    from the copied neighbour's velocity each step released less the smaller the step)."""
    ds = run(_scene(U0, cfl))
    z = ds.z.values
    behind = (z > 0.04) & (z < 0.15)  # between the free surface (≈ 0.012) and the fan
    pressure = ds.pressure.values[-1, behind, 1]
    velocity = ds.velocity_z.values[-1, behind, 1]
    impedance = STEEL["rho0"] * STEEL["cs"]
    # a free surface inside the grid (void beyond, no side) rings to ~1.5% of P0 here too
    assert np.abs(pressure).max() <= 0.02 * P0
    np.testing.assert_allclose(U0 - velocity, P0 / impedance, rtol=0.03)
    ahead = (z > 0.35) & (z < 0.4)  # not yet reached by either release
    np.testing.assert_allclose(ds.pressure.values[-1, ahead, 1], P0, rtol=0.01)


def test_outward_flow_keeps_the_transmissive_side():
    """The same slab moving toward the side: its boundary node copies its neighbour and no
    release runs in from there (the steel next to the side keeps P0)."""
    ds = run(_scene(-U0))
    z = ds.z.values
    near = (z > 0.02) & (z < 0.2)
    np.testing.assert_allclose(ds.pressure.values[-1, near, 1], P0, rtol=0.01)


@pytest.mark.parametrize("velocity_z", [U0, -U0])
def test_a_free_side_is_a_free_surface_whichever_way_the_material_moves(velocity_z):
    """A `free` side has vacuum beyond it: moving toward it as well as away, the slab releases
    from it, to P ≈ 0 with its velocity changed by P0/(ρ0 c0) away from the slab's interior
    (the bounds of the receding test above), where an outflow side held P0 (the test above)."""
    ds = run(_scene(velocity_z, z_min="free"))
    z = ds.z.values
    behind = (z > 0.04) & (z < 0.15)
    pressure = ds.pressure.values[-1, behind, 1]
    velocity = ds.velocity_z.values[-1, behind, 1]
    impedance = STEEL["rho0"] * STEEL["cs"]
    assert np.abs(pressure).max() <= 0.02 * P0
    np.testing.assert_allclose(velocity_z - velocity, P0 / impedance, rtol=0.03)
    # between the two heads: from the side at c + u0 (lab), from the top face at 0.7 at c − u0
    head_bottom, head_top = (STEEL["cs"] + velocity_z) * END, 0.7 - (STEEL["cs"] - velocity_z) * END
    ahead = (z > head_bottom + 0.04) & (z < head_top - 0.04)  # the heads spread ~3 cells
    assert ahead.sum() >= 3
    np.testing.assert_allclose(ds.pressure.values[-1, ahead, 1], P0, rtol=0.01)
