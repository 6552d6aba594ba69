"""Total-variation Abel inversion of one frame by preconditioned Chambolle–Pock.

    ρ̂ = argmin ½ ‖A ρ − b‖² + α Σ_cells √((D_r ρ)² + (D_z ρ)²)

A the exact column-averaged chord matrix (columns, nr) in cm acting on each row of the frame
ρ (nz, nr) g/cm³, b the areal density (nz, columns) g/cm², D forward differences of
neighbouring cells (zero across the outer faces), α in g·cm⁻¹ (so both terms are (g/cm²)²).
The isotropic TV keeps jumps (shock fronts, material edges) that a quadratic penalty rounds.

Primal–dual iteration with K = [A; ∇] and the diagonal preconditioners of Pock & Chambolle
(ICCV 2011), τ_j = 1/Σ_i |K_ij|, σ_i = 1/Σ_j |K_ij|, which converge without a step size:

    p ← (p + σ_p (A ρ̄ − b)) / (1 + σ_p)          (dual of the data term)
    q ← proj_{|q| ≤ α}(q + σ_q ∇ρ̄)               (dual of the TV term, per cell)
    ρ⁺ = ρ − τ (Aᵀ p + ∇ᵀ q),   ρ̄ = 2ρ⁺ − ρ.

It stops when the largest change of ρ in an iteration falls below `tol` · max |ρ| or after
`iterations`.
"""

from __future__ import annotations

import numpy as np

from radiography.errors import RadiographyInputError


def _grad(rho: np.ndarray) -> np.ndarray:
    """(2, nz, nr): forward differences along r and z, zero in the last cell of each."""
    g = np.zeros((2, *rho.shape))
    g[0, :, :-1] = rho[:, 1:] - rho[:, :-1]
    g[1, :-1, :] = rho[1:, :] - rho[:-1, :]
    return g


def _grad_adjoint(q: np.ndarray) -> np.ndarray:
    """∇ᵀ q (nz, nr), the adjoint of `_grad` (minus the discrete divergence)."""
    out = np.zeros(q.shape[1:])
    out[:, :-1] -= q[0, :, :-1]
    out[:, 1:] += q[0, :, :-1]
    out[:-1, :] -= q[1, :-1, :]
    out[1:, :] += q[1, :-1, :]
    return out


def tv_invert(
    matrix: np.ndarray,
    areal: np.ndarray,
    alpha: float,
    start: np.ndarray | None = None,
    iterations: int = 3000,
    tol: float = 1e-6,
) -> np.ndarray:
    """TV-regularised density (nz, nr) g/cm³ of one frame's areal density (nz, columns) g/cm².

    matrix: the forward chord matrix (columns, nr) cm, e.g. `TikhonovAbel(...).matrix`;
    alpha ≥ 0 (g/cm); start: a first guess (nz, nr), e.g. the Tikhonov solution.
    """
    a = np.asarray(matrix, np.float64)
    b = np.asarray(areal, np.float64)
    if b.ndim != 2 or a.ndim != 2 or b.shape[1] != a.shape[0]:
        raise RadiographyInputError(
            f"areal density must be one frame (nz, {a.shape[0]}) for a matrix of shape "
            f"{a.shape}, got {b.shape}"
        )
    if not np.isfinite(alpha) or alpha < 0.0:
        raise RadiographyInputError(f"alpha must be finite and ≥ 0 g/cm, got {alpha}")
    nz, nr = b.shape[0], a.shape[1]
    rho = np.zeros((nz, nr)) if start is None else np.array(start, np.float64)
    if rho.shape != (nz, nr):
        raise RadiographyInputError(f"start must have shape {(nz, nr)}, got {rho.shape}")
    abs_a = np.abs(a)
    # Column sums of |K| per cell: |A| down the column plus at most 2 per difference (r and z).
    deg = np.zeros((nz, nr))
    deg[:, :-1] += 1.0
    deg[:, 1:] += 1.0
    deg[:-1, :] += 1.0
    deg[1:, :] += 1.0
    tau = 1.0 / (abs_a.sum(0)[None, :] + deg)
    sigma_p = 1.0 / np.maximum(abs_a.sum(1), 1e-300)[None, :]
    sigma_q = 0.5  # each difference row of K has two entries of magnitude 1
    p = np.zeros_like(b)
    q = np.zeros((2, nz, nr))
    bar = rho.copy()
    for _ in range(iterations):
        p = (p + sigma_p * (bar @ a.T - b)) / (1.0 + sigma_p)
        q = q + sigma_q * _grad(bar)
        norm = np.sqrt(q[0] ** 2 + q[1] ** 2)
        q = q / np.maximum(1.0, norm / alpha) if alpha > 0.0 else np.zeros_like(q)
        new = rho - tau * (p @ a + _grad_adjoint(q))
        change = np.max(np.abs(new - rho))
        bar = 2.0 * new - rho
        rho = new
        if change <= tol * max(np.max(np.abs(rho)), 1e-300):
            break
    return rho


class TVAbel:
    """`tv_invert` frame by frame, started from a Tikhonov solution; the interface of
    `TikhonovAbel.invert`, so `choose_weight` picks α on validation cases as it picks λ.

    tikhonov: the grid's `TikhonovAbel`; start_weight: its λ (cm²) for the first guess.
    """

    def __init__(self, tikhonov, start_weight: float = 0.0, iterations: int = 3000,
                 tol: float = 1e-6) -> None:
        self.tikhonov = tikhonov
        self.start_weight = float(start_weight)
        self.iterations = int(iterations)
        self.tol = float(tol)

    @property
    def nr(self) -> int:
        return self.tikhonov.nr

    def invert(self, areal: np.ndarray, alpha: float) -> np.ndarray:
        """Density (..., nz, nr) g/cm³ from areal density (..., nz, columns) g/cm²."""
        start = self.tikhonov.invert(areal, self.start_weight)
        b = np.asarray(areal, np.float64)
        frames = b.reshape(-1, *b.shape[-2:])
        out = np.stack([
            tv_invert(self.tikhonov.matrix, frame, alpha, guess, self.iterations, self.tol)
            for frame, guess in zip(frames, start.reshape(-1, *start.shape[-2:]), strict=True)
        ])
        return out.reshape(start.shape)
