"""Linear-Gaussian toy problem with a closed-form posterior, for calibration checks.

Parameters θ ∈ R^D with prior N(m, diag(s²)); in standard units u = (θ - m)/s ~ N(0, I).
An image is y = A u + ε, ε ~ N(0, σ_n² I) on an H × W grid (A: one smooth Gaussian blob per
parameter, partly overlapping so the posterior is correlated). The exact posterior is Gaussian:

    Σ_u = (Aᵀ A / σ_n² + I)⁻¹,   μ_u = Σ_u Aᵀ y / σ_n²,
    μ_θ = m + s ⊙ μ_u,           Σ_θ = diag(s) Σ_u diag(s).

Blob amplitudes are solved for so that the exact marginal posterior stds of u are
``std_range`` (linearly or geometrically spaced from its first to its second value), overlaps
included. ``std_range=(s, s)`` gives every parameter the same posterior std: the paper σ-VAE's
decoder noise σ* is one scalar shared by all (z-scored) outputs, so a toy whose stds differ a lot
measures that design limit on the best-determined parameter rather than how well training
converged. :func:`unequal_width_problem` is such a toy on purpose: exact stds 0.08 … 0.9 prior
stds (11 × apart), with posterior correlations up to 0.69, for the estimators whose widths are
per parameter (:mod:`r2pvae.modules`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
from torch.utils.data import Dataset

from r2pvae.parameters import AL_2024_RANGES, PARAMETER_NAMES


@dataclass(frozen=True)
class LinearGaussianProblem:
    """The toy problem: design matrix, prior and noise (see module docstring)."""

    A: np.ndarray            # (H·W, D)
    prior_mean: np.ndarray   # m, (D,) physical units
    prior_std: np.ndarray    # s, (D,)
    noise_std: float
    shape: tuple[int, int]

    @property
    def dim(self) -> int:
        return self.A.shape[1]

    def posterior_u(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Exact posterior mean (N, D) and covariance (D, D) of u for images y (N, H·W)."""
        prec = self.A.T @ self.A / self.noise_std**2 + np.eye(self.dim)
        cov = np.linalg.inv(prec)
        return (y @ self.A) @ cov / self.noise_std**2, cov

    def posterior(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Exact posterior mean (N, D) and covariance (D, D) of θ in physical units."""
        mu_u, cov_u = self.posterior_u(y.reshape(y.shape[0], -1))
        s = self.prior_std
        return self.prior_mean + mu_u * s, cov_u * np.outer(s, s)

    def simulate(self, n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
        """n draws: θ (n, D) physical float64 and images (n, 1, H, W) float32."""
        rng = np.random.default_rng(seed)
        u = rng.standard_normal((n, self.dim))
        y = u @ self.A.T + self.noise_std * rng.standard_normal((n, self.A.shape[0]))
        theta = self.prior_mean + u * self.prior_std
        return theta, y.reshape(n, 1, *self.shape).astype(np.float32)


def _blobs(shape: tuple[int, int], dim: int, width: float, rng: np.random.Generator) -> np.ndarray:
    h, w = shape
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float64)
    side = int(np.ceil(np.sqrt(dim)))
    cols = []
    for k in range(dim):
        cy = (k // side + 0.5) * h / side + rng.uniform(-0.15, 0.15) * h / side
        cx = (k % side + 0.5) * w / side + rng.uniform(-0.15, 0.15) * w / side
        cols.append(np.exp(-((yy - cy) ** 2 + (xx - cx) ** 2) / (2 * width**2)).ravel())
    return np.stack(cols, axis=1)


def _solve_amplitudes(phi: np.ndarray, noise_std: float, target: np.ndarray) -> np.ndarray:
    """Amplitudes a with sqrt(diag((diag(a) ΦᵀΦ diag(a) / σ_n² + I)⁻¹)) = target."""
    gram = phi.T @ phi / noise_std**2
    # a column alone has precision 1 + a_k² g_kk = 1 / target_k²: exact without overlaps
    want = 1.0 / target**2 - 1.0
    amp = np.sqrt(want / np.diag(gram))
    for _ in range(500):
        cov = np.linalg.inv(amp[:, None] * gram * amp[None, :] + np.eye(len(amp)))
        var = np.diag(cov)
        if np.max(np.abs(np.sqrt(var) / target - 1.0)) < 1e-10:
            return amp
        amp = amp * np.sqrt(want / (1.0 / var - 1.0))
    raise ValueError(f"std_range: posterior stds {target} not reachable with these blobs")


def make_problem(shape: tuple[int, int] = (32, 32), dim: int = 9, noise_std: float = 1.0,
                 std_range: tuple[float, float] = (0.25, 0.7), width: float | None = None,
                 seed: int = 0, spacing: str = "linear") -> LinearGaussianProblem:
    """Build the toy problem; prior box = the aluminium box (centre, quarter width) when D = 9.

    Args:
        shape: image (H, W) in pixels. dim: number of parameters D (one blob each).
        noise_std: σ_n, the pixel noise. std_range: exact marginal posterior stds of u, each in
            (0, 1) (first and last, linearly spaced). width: blob std in pixels (0.22 min(H, W)
            by default); narrower blobs overlap less, so the posterior is less correlated.
        seed: jitter of the blob centres. spacing: ``linear`` or ``geometric`` spacing of the
            exact stds between the two ends of ``std_range``.
    """
    if not 0.0 < min(std_range) <= max(std_range) < 1.0:
        raise ValueError(f"std_range: {std_range} must lie in (0, 1) (prior std of u is 1)")
    spaced = {"linear": np.linspace, "geometric": np.geomspace}
    if spacing not in spaced:
        raise ValueError(f"spacing: unknown {spacing!r}, expected linear | geometric")
    rng = np.random.default_rng(seed)
    width = width if width is not None else 0.22 * min(shape)
    phi = _blobs(shape, dim, width, rng)
    amp = _solve_amplitudes(phi, noise_std, spaced[spacing](std_range[0], std_range[1], dim))
    if dim == len(PARAMETER_NAMES):
        lo, hi = np.array([AL_2024_RANGES[p] for p in PARAMETER_NAMES]).T
        mean, std = 0.5 * (lo + hi), 0.25 * (hi - lo)
    else:
        mean, std = np.linspace(-2.0, 3.0, dim), np.linspace(0.5, 2.0, dim)
    return LinearGaussianProblem(phi * amp, mean, std, noise_std, tuple(shape))


def unequal_width_problem(shape: tuple[int, int] = (16, 16), seed: int = 0
                          ) -> LinearGaussianProblem:
    """Nine parameters whose exact posterior stds are 0.08 … 0.9 prior stds (geometric, 11 ×
    apart), blobs of 0.2 · H px: four pairs with exact |correlation| ≥ 0.5 (up to 0.69 at
    16 × 16, seed 0). The calibration toy of the per-parameter estimators."""
    return make_problem(shape=shape, dim=9, std_range=(0.08, 0.9), width=0.2 * shape[0],
                        seed=seed, spacing="geometric")


def exact_correlation(problem: LinearGaussianProblem) -> np.ndarray:
    """The exact posterior correlation matrix (D, D); the same for every image."""
    _, cov = problem.posterior_u(np.zeros((1, problem.A.shape[0])))
    sd = np.sqrt(np.diag(cov))
    return cov / np.outer(sd, sd)


class ToyDataset(Dataset):
    """Draws of the toy problem, items shaped like :class:`ShardDataset`'s.

    Item i is simulated on demand from its own stream ``default_rng([seed, i])``: a long
    dataset is an endless supply of fresh, reproducible samples at no memory cost.
    """

    def __init__(self, problem: LinearGaussianProblem, n: int, seed: int):
        self.problem, self.n, self.seed = problem, n, seed

    def __len__(self) -> int:
        return self.n

    def __getitem__(self, i: int) -> dict:
        p = self.problem
        rng = np.random.default_rng([self.seed, i])
        u = rng.standard_normal(p.dim)
        y = p.A @ u + p.noise_std * rng.standard_normal(p.A.shape[0])
        theta = p.prior_mean + u * p.prior_std
        return {"x": torch.from_numpy(y.reshape(1, *p.shape).astype(np.float32)),
                "theta": torch.from_numpy(theta), "sample_id": i}
