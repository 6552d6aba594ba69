"""The fixed Eulerian mesh: cell volumes and face areas, planar or cylindrical (per radian).

Planar: V = Δr Δz, A_r = Δz, A_z = Δr. Cylindrical (r the axis at r = 0, per radian):
V = r_c Δr Δz, A_r = r_f Δz, A_z = r_c Δr, with r_c the cell-centre and r_f the face radius.
Ghost cells beyond the axis mirror the interior, so they take |r|. The Lagrangian step and the
remap only ever see these arrays, which is how one code serves both geometries.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hydro.scene import Grid
from hydro.solver.grid.layout import CYLINDRICAL, NG, PLANAR


@dataclass(frozen=True)
class Mesh:
    """Geometry of a grid with `NG` ghost layers (cm, cm², cm³; per radian if cylindrical)."""

    nr: int
    nz: int
    dr: float
    dz: float
    geometry: int
    volume: np.ndarray  # cells
    area_r: np.ndarray  # r-faces
    area_z: np.ndarray  # z-faces
    r_cell: np.ndarray  # cell-centre r of every column, ghosts included (cm)
    z_cell: np.ndarray  # cell-centre z of every row, ghosts included (cm)

    @property
    def interior(self) -> tuple[slice, slice]:
        """Index of the interior cells in a cell array."""
        return slice(NG, NG + self.nz), slice(NG, NG + self.nr)

    @property
    def interior_nodes(self) -> tuple[slice, slice]:
        """Index of the interior and boundary nodes in a node array."""
        return slice(NG, NG + self.nz + 1), slice(NG, NG + self.nr + 1)


def build_mesh(grid: Grid) -> Mesh:
    """Volumes and areas of `grid` with ghost layers."""
    nr, nz, dr, dz = grid.nr, grid.nz, grid.dr, grid.dz
    r_cell = grid.r[0] + (np.arange(-NG, nr + NG) + 0.5) * dr
    r_face = grid.r[0] + np.arange(-NG, nr + NG + 1) * dr
    z_cell = grid.z[0] + (np.arange(-NG, nz + NG) + 0.5) * dz
    ncz, ncr = nz + 2 * NG, nr + 2 * NG
    if grid.geometry == "cylindrical":
        geometry = CYLINDRICAL
        volume = np.broadcast_to(np.abs(r_cell) * dr * dz, (ncz, ncr))
        area_r = np.broadcast_to(np.abs(r_face) * dz, (ncz, ncr + 1))
        area_z = np.broadcast_to(np.abs(r_cell) * dr, (ncz + 1, ncr))
    else:
        geometry = PLANAR
        volume = np.full((ncz, ncr), dr * dz)
        area_r = np.full((ncz, ncr + 1), dz)
        area_z = np.full((ncz + 1, ncr), dr)
    return Mesh(
        nr=nr,
        nz=nz,
        dr=dr,
        dz=dz,
        geometry=geometry,
        volume=np.ascontiguousarray(volume),
        area_r=np.ascontiguousarray(area_r),
        area_z=np.ascontiguousarray(area_z),
        r_cell=r_cell,
        z_cell=z_cell,
    )
