"""Index constants and numerical coefficients of the solver: the one place that fixes them.

Array layout (all float64, C-contiguous, row index k along z, column index j along r):

* cells ``(nz + 2 NG, nr + 2 NG)``; interior cells ``k ∈ [NG, NG + nz)``, ``j ∈ [NG, NG + nr)``;
* nodes ``(nz + 2 NG + 1, nr + 2 NG + 1)``; node (k, j) is the lower-left corner (z_min, r_min
  side) of cell (k, j); interior and boundary nodes ``k ∈ [NG, NG + nz]``, ``j ∈ [NG, NG + nr]``;
* r-faces ``(nz + 2 NG, nr + 2 NG + 1)``; face (k, j) is the r_min face of cell (k, j);
* z-faces ``(nz + 2 NG + 1, nr + 2 NG)``; face (k, j) is the z_min face of cell (k, j).

Kernels loop over a zero-based counter and add the offset (``for i_j in range(nr): j = NG +
i_j``): written as ``range(NG, NG + nr)`` the same loops do not vectorise and run ~5× slower.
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

# ---- artificial viscosity (per direction d, only in compression Δu_d < 0) --------------------
#   q_d = (1 − ψ_d) ρ (Q_QUADRATIC Δu_d² + Q_LINEAR c |Δu_d|)
# Δu_d is the jump of the normal velocity across the cell, ψ_d Christensen's (1990) limiter
# built from the neighbouring jumps (ψ → 1 in smooth flow, 0 at a shock). Q_QUADRATIC = 2 is
# the von Neumann–Richtmyer/Wilkins value CloverLeaf uses; the linear term damps the
# post-shock ringing the quadratic term alone leaves.
Q_QUADRATIC: Final = 2.0
Q_LINEAR: Final = 0.5

# ---- remap ----------------------------------------------------------------------------------
#: Return the kinetic energy the momentum remap destroys to the cells as heat (DeBar 1974).
KINETIC_ENERGY_FIX: Final = True

# ---- time step ----------------------------------------------------------------------------
#: Largest ratio of one step to the previous one (lets the first steps settle).
DT_RISE: Final = 1.5
#: A step shorter than DT_FLOOR_FRACTION × the first step stops the run (collapsed time step).
DT_FLOOR_FRACTION: Final = 1.0e-9
#: Smallest positive number the kernels divide by in place of zero.
TINY: Final = 1.0e-300
