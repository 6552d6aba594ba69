"""Index constants of the solver's arrays, sides and geometry: the one place that fixes them.

Array layout (all float64, C-contiguous, row index k along z, column index j along r):

* cells ``(nz + 2 NG, nr + 2 NG)``; interior cells ``k ∈ [NG, NG + nz)``, ``j ∈ [NG, NG + nr)``;
* nodes ``(nz + 2 NG + 1, nr + 2 NG + 1)``; node (k, j) is the lower-left corner (z_min, r_min
  side) of cell (k, j); interior and boundary nodes ``k ∈ [NG, NG + nz]``, ``j ∈ [NG, NG + nr]``;
* r-faces ``(nz + 2 NG, nr + 2 NG + 1)``; face (k, j) is the r_min face of cell (k, j);
* z-faces ``(nz + 2 NG + 1, nr + 2 NG)``; face (k, j) is the z_min face of cell (k, j).

Kernels loop over a zero-based counter and add the offset (``for i_j in range(nr): j = NG +
i_j``): written as ``range(NG, NG + nr)`` the same loops do not vectorise and run ~5× slower.

The coefficients of the physics live with it: the viscosity's `Q_QUADRATIC`, `Q_LINEAR` in
`lagrange.viscosity`, the time step's `DT_RISE`, `DT_FLOOR_FRACTION` in `lagrange.timestep`,
`KINETIC_ENERGY_FIX` in `remap.kinetic_energy`. Only `TINY`, the guard that every kernel
family divides by, stays here.
"""

from typing import Final

#: Ghost layers around the interior (the van Leer remap reaches two cells upwind).
NG: Final = 2

# ---- boundary kinds, as the kernels see them ---------------------------------------------------
REFLECT: Final = 0  # rigid wall: normal velocity zero, fields mirrored
OUTFLOW: Final = 1  # zero-gradient (transmissive) copy of the boundary cell / node
AXIS: Final = 2  # r = 0 of a cylindrical grid: treated as a mirror, r-face area zero
INFLOW: Final = 3  # prescribed state: ghost cells and nodes hold it (`boundaries.inflow`)

# ---- sides, in the order of the `bc` array handed to the halo kernels --------------------------
R_MIN: Final = 0
R_MAX: Final = 1
Z_MIN: Final = 2
Z_MAX: Final = 3

# ---- geometry ---------------------------------------------------------------------------------
PLANAR: Final = 0
CYLINDRICAL: Final = 1

# ---- numerical guard ------------------------------------------------------------------------
#: Smallest positive number the kernels divide by in place of zero.
TINY: Final = 1.0e-300
