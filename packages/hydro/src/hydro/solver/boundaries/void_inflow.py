"""Outflow sides of a multi-material run let material out but only void in.

An `outflow` side copies its boundary cell into the ghost cells (zero gradient), so a face whose
flow turns inward draws in the boundary cell's material as if more of it lay beyond the grid,
which is unphysical for a body whose surface reaches the side. Here, in every remap sweep, the
ghost cells beyond each outflow face whose volume flux points into the grid are made all void
(after the material halo, before the classification and the PLIC reconstruction), so that face
moves void in — the body's surface leaves the side — and mass, energy and momentum come in
nowhere. Faces with outward flow keep the zero-gradient ghosts, so outflow is unchanged. A
`free` side (vacuum beyond it) has void ghosts at every face, in every sweep. The
single-material path (`single.SingleMaterialSimulation`, no void phase) keeps the plain
zero-gradient side.
"""

from numba import njit

from hydro.solver.grid.layout import NG, OUTFLOW, R_MAX, R_MIN, Z_MAX, Z_MIN


@njit(cache=True, error_model="numpy", inline="always")
def _make_void(frac, n, k, j):
    for m in range(n):
        frac[m, k, j] = 0.0
    frac[n, k, j] = 1.0


@njit(cache=True, error_model="numpy")
def void_ghosts_r(vol_flux_r, frac, n, bc, vacuum, nr, nz):
    """Void in the ghost cells of every interior row whose r-side outflow face has inflow, and
    beyond every face of a `free` side (`vacuum` = 1: nothing lies beyond it)."""
    for i_k in range(nz):
        k = NG + i_k
        if bc[R_MIN] == OUTFLOW and (vacuum[R_MIN] > 0.0 or vol_flux_r[k, NG] > 0.0):
            for i in range(NG):
                _make_void(frac, n, k, NG - 1 - i)
        if bc[R_MAX] == OUTFLOW and (vacuum[R_MAX] > 0.0 or vol_flux_r[k, NG + nr] < 0.0):
            for i in range(NG):
                _make_void(frac, n, k, NG + nr + i)


@njit(cache=True, error_model="numpy")
def void_ghosts_z(vol_flux_z, frac, n, bc, vacuum, nr, nz):
    """As `void_ghosts_r` for the ghost rows of the z-sides."""
    for i_j in range(nr):
        j = NG + i_j
        if bc[Z_MIN] == OUTFLOW and (vacuum[Z_MIN] > 0.0 or vol_flux_z[NG, j] > 0.0):
            for i in range(NG):
                _make_void(frac, n, NG - 1 - i, j)
        if bc[Z_MAX] == OUTFLOW and (vacuum[Z_MAX] > 0.0 or vol_flux_z[NG + nz, j] < 0.0):
            for i in range(NG):
                _make_void(frac, n, NG + nz + i, j)
