"""Ghost-layer (halo) kernels: reflecting wall, axis, outflow and inflow on the four sides.

`bc` is an int64 array of 4 kinds indexed by `layout.R_MIN, R_MAX, Z_MIN, Z_MAX`. A field is even
or odd under the mirror of a side: `parity_r`, `parity_z` = +1 or −1 (−1 for the velocity
component normal to that side and for fluxes through faces normal to it). Reflect and axis
mirror the interior (an odd field also vanishes on the boundary node itself); outflow copies the
boundary cell or face and extrapolates nodes from the first interior node (zero gradient).
Inflow sides hold a prescribed state that `hydro.solver.boundaries.inflow` writes into the ghost
cells and ghost nodes once per step: the cell kernel leaves those ghosts alone, the node kernel
gives the boundary node the prescribed velocity of its neighbouring ghost node (the prescribed
velocity is held uniform across the ghost layers, see `inflow`), and face fluxes are copied as
for outflow.
r-sides are filled first for the interior rows, then z-sides for every column, so the corners
are filled too.
"""

from numba import njit

from hydro.solver.grid.layout import INFLOW, NG, OUTFLOW, R_MAX, R_MIN, Z_MAX, Z_MIN


@njit(cache=True, error_model="numpy")
def halo_cells(a, nr, nz, bc):
    """Fill the NG ghost layers of cell field `a` (even under every mirror); inflow ghosts keep
    the prescribed state written by `hydro.solver.boundaries.inflow`."""
    for i_k in range(nz):
        k = NG + i_k
        for i in range(NG):
            lo, hi = NG - 1 - i, NG + nr + i
            if bc[R_MIN] != INFLOW:
                a[k, lo] = a[k, NG] if bc[R_MIN] == OUTFLOW else a[k, NG + i]
            if bc[R_MAX] != INFLOW:
                a[k, hi] = a[k, NG + nr - 1] if bc[R_MAX] == OUTFLOW else a[k, NG + nr - 1 - i]
    for j in range(a.shape[1]):
        for i in range(NG):
            lo, hi = NG - 1 - i, NG + nz + i
            if bc[Z_MIN] != INFLOW:
                a[lo, j] = a[NG, j] if bc[Z_MIN] == OUTFLOW else a[NG + i, j]
            if bc[Z_MAX] != INFLOW:
                a[hi, j] = a[NG + nz - 1, j] if bc[Z_MAX] == OUTFLOW else a[NG + nz - 1 - i, j]


@njit(cache=True, error_model="numpy")
def _boundary_node(kind, parity, own, interior, ghost, keep):
    """Value of a boundary node of kind `kind`: `own` its current value, `interior` the first
    interior node's, `ghost` the first ghost node's (the prescribed value on inflow sides);
    an outflow node with `keep` > 0 (a free-surface node, `free_surface`) keeps that share
    of its own (keep = 1: all of it) and takes the rest from the interior node, so the rule is
    continuous in the weight."""
    if kind == OUTFLOW:
        return keep * own + (1.0 - keep) * interior if keep > 0.0 else interior
    if kind == INFLOW:
        return ghost
    return 0.0 if parity < 0 else own


@njit(cache=True, error_model="numpy")
def halo_nodes(u, nr, nz, bc, parity_r, parity_z, keep):
    """Fill the boundary and ghost nodes of node field `u`.

    Mirror sides: an odd field is zeroed on the boundary node, ghosts mirror the interior.
    Outflow sides: the boundary node and its ghosts take the first interior node's value, so
    the boundary moves with the flow next to it (with copied ghost cells its pressure force
    vanishes and it would hold an arriving shock back like a wall) — except where `keep` > 0
    (the free-surface nodes of `free_surface`, moved by their own momentum), whose value stays
    and which their ghosts copy. Inflow sides: the boundary node takes the prescribed velocity
    of the ghost next to it; the ghosts keep theirs. `keep` is shaped like `u`.
    """
    j0, j1, k0, k1 = NG, NG + nr, NG, NG + nz
    for i_k in range(nz + 1):
        k = k0 + i_k
        u[k, j0] = _boundary_node(bc[R_MIN], parity_r, u[k, j0], u[k, j0 + 1], u[k, j0 - 1],
                                  keep[k, j0])
        u[k, j1] = _boundary_node(bc[R_MAX], parity_r, u[k, j1], u[k, j1 - 1], u[k, j1 + 1],
                                  keep[k, j1])
        for i in range(1, NG + 1):
            if bc[R_MIN] != INFLOW:
                u[k, j0 - i] = u[k, j0] if bc[R_MIN] == OUTFLOW else parity_r * u[k, j0 + i]
            if bc[R_MAX] != INFLOW:
                u[k, j1 + i] = u[k, j1] if bc[R_MAX] == OUTFLOW else parity_r * u[k, j1 - i]
    for j in range(u.shape[1]):
        u[k0, j] = _boundary_node(bc[Z_MIN], parity_z, u[k0, j], u[k0 + 1, j], u[k0 - 1, j],
                                  keep[k0, j])
        u[k1, j] = _boundary_node(bc[Z_MAX], parity_z, u[k1, j], u[k1 - 1, j], u[k1 + 1, j],
                                  keep[k1, j])
        for i in range(1, NG + 1):
            if bc[Z_MIN] != INFLOW:
                u[k0 - i, j] = u[k0, j] if bc[Z_MIN] == OUTFLOW else parity_z * u[k0 + i, j]
            if bc[Z_MAX] != INFLOW:
                u[k1 + i, j] = u[k1, j] if bc[Z_MAX] == OUTFLOW else parity_z * u[k1 - i, j]


@njit(cache=True, error_model="numpy")
def _copies(kind):
    return kind == OUTFLOW or kind == INFLOW


@njit(cache=True, error_model="numpy")
def halo_faces_r(f, nr, bc):
    """Fill the ghost r-faces (j < NG, j > NG + nr) of an r-face flux in every row (odd in r)."""
    j0, j1 = NG, NG + nr
    for k in range(f.shape[0]):
        for i in range(1, NG + 1):
            f[k, j0 - i] = f[k, j0] if _copies(bc[R_MIN]) else -f[k, j0 + i]
            f[k, j1 + i] = f[k, j1] if _copies(bc[R_MAX]) else -f[k, j1 - i]


@njit(cache=True, error_model="numpy")
def halo_faces_z(f, nz, bc):
    """Fill the ghost z-faces (k < NG, k > NG + nz) of a z-face flux in every column (odd in z)."""
    k0, k1 = NG, NG + nz
    for j in range(f.shape[1]):
        for i in range(1, NG + 1):
            f[k0 - i, j] = f[k0, j] if _copies(bc[Z_MIN]) else -f[k0 + i, j]
            f[k1 + i, j] = f[k1, j] if _copies(bc[Z_MAX]) else -f[k1 - i, j]
