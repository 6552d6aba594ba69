"""The case wall's column carries no numerical bands.

At 16 × 122, high speed, 12 µs, the column of the steel case wall (r = 1.5-1.6 cm) once held
aluminium and steel in bands 4-5 cells long at z ≈ 3-4 cm (aluminium partial density 1.7, 2.1,
2.1, 1.5, 0.96, 1.7, 2.9 … g/cm³, steel 4.0 … 0 … 4.2) that changed with the time step at a
fixed grid (at CFL 0.25 a nearly uniform mixture): aluminium carried into the wall at the
r = 1.5 cm face and bunched by the step, the horizontal stripes of the clean radiograph
(docs/flyer_plate.md "The case wall's column"). The wall is steel and the sample's
aluminium reaches it only as the remap's trace at that face, so in the wall column each
material's partial density must not zig-zag along z (two successive differences of opposite
sign both above `COMB_BOUND`) and not depend on the time step (CFL 0.25 against 0.5 within
`STEP_BOUND`), over z = 2-4.5 cm; above it the compacted sample pushes into the wall at
12 µs (aluminium rising to 1 g/cm³ by z = 5), a front whose position depends on the step as
every front does.
"""

from __future__ import annotations

import numpy as np

from hydro import load_scene, run
from hydro.scenes.flyer_plate import overrides

COMB_BOUND = 0.05  # g/cm³: the bands zig-zagged by 0.4-2 g/cm³ from cell to cell
STEP_BOUND = 0.1  # g/cm³: CFL 0.25 and 0.5 differed by 1-3 g/cm³ in the bands


def _wall_column(cfl: float) -> tuple[np.ndarray, np.ndarray]:
    scene = load_scene("flyer_plate", {**overrides("high"), "grid.nr": 16, "grid.nz": 122,
                                       "time.outputs": [12e-6], "time.cfl": cfl})
    ds = run(scene)
    z = ds.z.values
    band = (z > 2.0) & (z < 4.5)
    assert 1.5 < ds.r.values[-1] < 1.6
    return ds.partial_density.values[0][:, band, -1], z[band]


def test_the_wall_column_has_no_bands_and_does_not_depend_on_the_time_step():
    coarse, z = _wall_column(0.5)
    fine, _ = _wall_column(0.25)
    step = np.diff(coarse, axis=1)
    zigzag = np.where(step[:, 1:] * step[:, :-1] < 0.0,
                      np.minimum(np.abs(step[:, 1:]), np.abs(step[:, :-1])), 0.0)
    where = z[1:-1][zigzag.max(axis=0).argmax()]
    assert zigzag.max() <= COMB_BOUND, f"zig-zag {zigzag.max():.3g} g/cm³ at z = {where:.2f}"
    assert np.abs(coarse - fine).max() <= STEP_BOUND
