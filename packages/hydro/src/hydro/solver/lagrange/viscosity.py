"""Artificial viscosity: quadratic + linear, per direction, with Christensen's limiter.

In each direction d the velocity jump across the cell, Δu_d (cm/s), is the difference of the
normal velocity between the cell's two node pairs. Where Δu_d < 0 (compression)

    q_d = (1 − ψ_d) ρ (C_Q Δu_d² + C_L c |Δu_d|),     ψ_d = max(0, min(½(r⁻ + r⁺), 2r⁻, 2r⁺, 1)),

r^± = Δu_d(neighbour ∓/±)/Δu_d(cell) (Christensen 1990; Caramana, Shashkov & Whalen 1998,
J. Comput. Phys. 144, 70). ψ → 1 where the velocity is smooth, so q is negligible away from
shocks and the smooth-flow accuracy stays second order; ψ = 0 across a shock.

The ratios are formed as r = Δu_nb Δu / (Δu² + δ²) with δ = `Q_RATIO_FLOOR` c (cm/s): the
ratio of two jumps that are round-off (a quiet region, the far foot of a wave) is not O(1)
noise but → 0, so ψ → 0 and q → the full, vanishing ρ (C_Q Δu² + C_L c |Δu|) there. Without
the floor the limiter is scale-invariant: in an elastic precursor's foot, where the jumps fall
to round-off, ψ picked 0 or 1 from the last bits cell by cell and the foot amplified round-off
by ~1.3 per step (docs/solver.md "Continuity"). Where |Δu| ≫ δ (1e-10 of the sound speed,
~1e-4 cm/s in a metal) the ratio is the unregularised one to (δ/Δu)² (≤ 1e-12 for a jump of
1e-4 c). Coefficients: `Q_QUADRATIC`, `Q_LINEAR` (below). `viscosity` gives q = q_r +
q_z (dyne/cm²), used as a scalar pressure by `lagrange`; `directional_viscosity` also keeps q_r
and q_z apart, for the uniaxial stresses of `lagrange_directional`.
"""

from typing import Final

from numba import njit, prange

from hydro.solver.grid.layout import NG
from hydro.solver.threads import row_kernel

# ---- artificial viscosity (per direction d, only in compression Δu_d < 0) --------------------
#   q_d = (1 − ψ_d) ρ (Q_QUADRATIC Δu_d² + Q_LINEAR c |Δu_d|)
# Δu_d is the jump of the normal velocity across the cell, ψ_d Christensen's (1990) limiter
# built from the neighbouring jumps (ψ → 1 in smooth flow, 0 at a shock). Q_QUADRATIC = 2 is
# the von Neumann–Richtmyer/Wilkins value CloverLeaf uses; the linear term damps the
# post-shock ringing the quadratic term alone leaves.
Q_QUADRATIC: Final = 2.0
Q_LINEAR: Final = 0.5

#: δ / c of the limiter's ratios (module doc): far above the round-off of a jump (1e-16 of the
#: largest velocity, i.e. ≤ 1e-10 of c for flows below 1e6 c), far below any resolved jump.
Q_RATIO_FLOOR = 1.0e-10
#: Added to δ (cm/s) so that δ² stays a normal number where c = 0 (void): a jump of 1e-170
#: cm/s squared underflows, and r would be inf or NaN.
_VELOCITY_TINY = 1.0e-100


@njit(cache=True, error_model="numpy", inline="always")
def _jump_r(u, k, j):
    return 0.5 * ((u[k, j + 1] + u[k + 1, j + 1]) - (u[k, j] + u[k + 1, j]))


@njit(cache=True, error_model="numpy", inline="always")
def _jump_z(w, k, j):
    return 0.5 * ((w[k + 1, j] + w[k + 1, j + 1]) - (w[k, j] + w[k, j + 1]))


@njit(cache=True, error_model="numpy")
def _limited_q(du, du_minus, du_plus, rho, c, c_quad, c_lin):
    if du >= 0.0:
        return 0.0
    floor = Q_RATIO_FLOOR * c + _VELOCITY_TINY  # a void cell has c = 0
    inv = du / (du * du + floor * floor)
    rm, rp = du_minus * inv, du_plus * inv
    psi = min(0.5 * (rm + rp), 2.0 * rm, 2.0 * rp, 1.0)
    psi = max(psi, 0.0)
    return (1.0 - psi) * rho * (c_quad * du * du - c_lin * c * du)


@row_kernel
def viscosity(vel_r, vel_z, density, soundspeed, visc, c_quad, c_lin, nr, nz):
    """Viscous pressure q (dyne/cm²) of every interior cell from the step's start velocities."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            rho, c = density[k, j], soundspeed[k, j]
            qr = _limited_q(_jump_r(vel_r, k, j), _jump_r(vel_r, k, j - 1),
                            _jump_r(vel_r, k, j + 1), rho, c, c_quad, c_lin)
            qz = _limited_q(_jump_z(vel_z, k, j), _jump_z(vel_z, k - 1, j),
                            _jump_z(vel_z, k + 1, j), rho, c, c_quad, c_lin)
            visc[k, j] = qr + qz


@row_kernel
def directional_viscosity(vel_r, vel_z, density, soundspeed, visc, visc_r, visc_z, c_quad, c_lin,
                          nr, nz):
    """q_r, q_z and their sum q (dyne/cm²) of every interior cell from the start velocities."""
    for i_k in prange(nz):
        k = NG + i_k
        for i_j in range(nr):
            j = NG + i_j
            rho, c = density[k, j], soundspeed[k, j]
            qr = _limited_q(_jump_r(vel_r, k, j), _jump_r(vel_r, k, j - 1),
                            _jump_r(vel_r, k, j + 1), rho, c, c_quad, c_lin)
            qz = _limited_q(_jump_z(vel_z, k, j), _jump_z(vel_z, k - 1, j),
                            _jump_z(vel_z, k + 1, j), rho, c, c_quad, c_lin)
            visc_r[k, j] = qr
            visc_z[k, j] = qz
            visc[k, j] = qr + qz
