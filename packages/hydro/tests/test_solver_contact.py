"""Contact must not start before the flyer reaches the target.

The flyer-plate column (`flyer_plate.planar_column`, planar, with the steel's strength, the
aluminium's porosity and the tension cutoffs) with ce = 4e5 cm/s: the steel crosses the 0.1 cm
void gap and strikes the porous aluminium at t_c = 0.1 cm / v. The aluminium's elastic
precursor (`hydro.exact.planar_impact`: 4.0e5 cm/s, u = 650 cm/s behind it at 5e4 cm/s) then
runs from z = 10 cm, ce / v = 8 cells per cell-crossing time dz / v at 5e4 cm/s.

The control is the same impact with the flyer starting on the sample (no gap, contact at
t = 0 by construction), read at the same time after contact: the scheme's own front, whose
half-amplitude point leads the exact one by 2.4–3.0 cells at both resolutions (the linear
artificial viscosity's smearing of the 650 cm/s precursor ahead of the 46,000 cm/s
compaction shock: 1.0–1.6 cells without it; docs/solver.md "Contact"). Across the gap the
front must stand where the control's does. Before the contact-aware node masses
(`remap.contact`) the node above the target moved with the steel as soon as steel entered
the cell above it, and the gap run's front led the control's by 6.7 cells at 5e4 cm/s
(9.2 against the exact front) and 2.9 at 1e5 cm/s.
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
GAP = 0.1  # cm
AFTER = 1.5e-6  # s after contact


def _front_lead(speed: float, nz: int, gap: bool) -> float:
    """Cells by which the simulated precursor (half amplitude) is below the exact one,
    `AFTER` after contact."""
    doc = planar_column(nz=nz, velocity=speed, porosity=True, strength=True, tension=True)
    doc["materials"]["aluminum"]["porosity"]["ce"] = 4.0e5
    flyer = doc["regions"][0]
    assert flyer["name"] == "flyer" and flyer["z"][0] == GAP_TOP + GAP
    if not gap:
        flyer["z"] = [GAP_TOP, flyer["z"][1] - GAP]
    scene = scene_from_document(doc)
    exact = planar_impact(scene.materials["steel"], scene.materials["aluminum"], speed)
    precursor = exact.target.fronts[0]
    sim = build_simulation(scene)
    sim.advance_to((GAP / speed if gap else 0.0) + AFTER)
    u = -sim.fields()["velocity_z"][:, 0]
    z = sim.mesh.z_cell[NG:-NG]
    half = 0.5 * precursor.behind.u
    k = np.where((z < GAP_TOP) & (u >= half))[0].min()
    z_front = z[k - 1] + (half - u[k - 1]) / (u[k] - u[k - 1]) * (z[k] - z[k - 1])
    return (GAP_TOP - precursor.speed * AFTER - z_front) / scene.grid.dz


@pytest.mark.parametrize("speed", [5.0e4, 1.0e5])
@pytest.mark.parametrize("nz", [122, 244])
def test_the_precursor_starts_when_the_flyer_arrives(speed, nz):
    # the contact band (`contact.CONTACT_BAND`, 0.1 of a cell) lets contact start at most a
    # tenth of a crossing time early: 0.8 cells of precursor at 5e4 cm/s, 0.4 at 1e5
    assert abs(_front_lead(speed, nz, gap=True) - _front_lead(speed, nz, gap=False)) <= 0.5
