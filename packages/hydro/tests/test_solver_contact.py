"""Contact must not start before the flyer reaches the target.

The flyer-plate column (`flyer_plate.planar_column`, planar, with the steel's strength, the
aluminium's porosity and the tension cutoffs) with ce = 4e5 cm/s: the steel crosses the 0.1 cm
void gap and strikes the porous aluminium at t_c = 0.1 cm / v. The aluminium's elastic
precursor (`hydro.exact.planar_impact`: 4.0e5 cm/s, u = 650 cm/s behind it at 5e4 cm/s) then
runs from z = 10 cm. Its half-amplitude point must be within 2 cells of 10 − c (t − t_c).

Fails today (xfail, strict): the node between the top aluminium cell and the cell the steel
enters moves with the steel as soon as steel mass is in that cell (the momentum remap's node
mass is a quarter of each cell's, wherever the material lies in it), so the aluminium is
compressed one cell-crossing time dz / v early: the front leads by 9.2 cells at 5e4 cm/s and
5.9 at 1e5 cm/s, at 122 and at 244 cells alike (2.3 / 1.2 µs and 1.5 / 0.74 µs early).
"""

from __future__ import annotations

import numpy as np
import pytest

from hydro.exact import planar_impact
from hydro.scene import scene_from_document
from hydro.scenes.flyer_plate import planar_column
from hydro.solver.build import build_simulation
from hydro.solver.grid.layout import NG

GAP_TOP = 10.0  # cm: the sample's top face; the flyer starts at 10.1


def _front_lead(speed: float, nz: int, after: float = 1.5e-6) -> float:
    """How many cells the simulated precursor (half amplitude) is below the exact one."""
    doc = planar_column(nz=nz, velocity=speed, porosity=True, strength=True, tension=True)
    doc["materials"]["aluminum"]["porosity"]["ce"] = 4.0e5
    scene = scene_from_document(doc)
    exact = planar_impact(scene.materials["steel"], scene.materials["aluminum"], speed)
    precursor = exact.target.fronts[0]
    t_contact = 0.1 / speed
    sim = build_simulation(scene)
    sim.advance_to(t_contact + after)
    u = -sim.fields()["velocity_z"][:, 0]
    z = sim.mesh.z_cell[NG:-NG]
    half = 0.5 * precursor.behind.u
    k = np.where((z < GAP_TOP) & (u >= half))[0].min()
    z_front = z[k - 1] + (half - u[k - 1]) / (u[k] - u[k - 1]) * (z[k] - z[k - 1])
    return (GAP_TOP - precursor.speed * after - z_front) / scene.grid.dz


@pytest.mark.xfail(reason="open: the node above the target moves with the "
                          "steel before contact", strict=True)
@pytest.mark.parametrize("speed", [5.0e4, 1.0e5])
@pytest.mark.parametrize("nz", [122, 244])
def test_the_precursor_starts_when_the_flyer_arrives(speed, nz):
    assert abs(_front_lead(speed, nz)) <= 2.0
