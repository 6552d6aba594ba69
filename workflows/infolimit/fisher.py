"""Fisher information, Cramér–Rao and van Trees bounds under the radiograph noise model.

The noise model (`radiography.noise.corrupt`, in units of the normalised signal s = d/(C I0)):

    T = φ_db * G_blur * s + κ G_s * s + B(s) + η_g + η_p,
    η_c = φ_c * (Pois(γ_c s) − γ_c s) / γ_c         (c = gamma, photon)

Both random components are Poisson counts, scaled by 1/γ_c and convolved with a Gaussian
correlation kernel φ_c of unit sum of squares; there is no other (Gaussian read-out) noise term
in the package. Given the nuisance parameters (blur, scatter, background, rates), T has mean
μ = C I0 (blur(s) + B(s)) and covariance

    Σ = (C I0)² Σ_c A_c diag(s̃ / γ_c) A_cᵀ,

s̃ the mirror-padded signal on which the package draws the counts and A_c the convolution with
φ_c from the padded field to the image (the package's FFT product never wraps: the pad is the
kernel's reach). The information is taken in the Gaussian (large-count) form, mean term only:

    F = (∂μ/∂u)ᵀ Σ⁻¹ (∂μ/∂u).

For uncorrelated counts this is exactly the Poisson information Σ λ'²/λ; the Gaussian form's
covariance term ½ tr(Σ⁻¹ Σ' Σ⁻¹ Σ') is left out (it is not part of the Poisson information and
is O(1/(γ s)) ≈ 1e-3 of the mean term at γ_p ≈ 400). Nuisance noise parameters are KNOWN
(the `fixed` preset) in `noisy`; `efficient_fisher` marginalises the mean's nuisances (blur,
scatter, background: what `in_population` draws per frame) with a cos² prior on their ranges.

Bounds in normalised parameters (box → [0, 1]): the Cramér–Rao bound sqrt(diag F⁻¹); the van
Trees (Bayesian Cramér–Rao) bound sqrt(diag (E_prior F + J_prior)⁻¹) with the product prior
p(u) = Π 2 sin²(π u_k) on the box, whose information is J_prior = 4π² I. The uniform prior of
the box has infinite Fisher information (its density jumps at the edges), so van Trees needs a
prior that vanishes at the edges; among those on an interval, the cos² shape is the one of least
information (Gill & Levit 1995, Bernoulli 1, 59–79), so it is the least informative choice the
inequality allows. With no data the bound is 1/(2π) = 0.159 box widths, against the uniform
prior's sd 1/√12 = 0.289.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from radiography import kernels
from radiography.config import RadiographConfig, resolve_ranges

#: Fisher information of the prior 2 sin²(π u) on [0, 1] (normalised units): 4π².
COS2_PRIOR_INFORMATION = 4.0 * math.pi**2
#: Standard deviation of the uniform prior on [0, 1]: bounds ÷ this are in prior sds.
UNIFORM_PRIOR_SD = 1.0 / math.sqrt(12.0)


def noise_rates(preset: str = "fixed", config: Mapping[str, Any] | None = None
                ) -> dict[str, tuple[float, float]]:
    """(rate γ, correlation σ in pixels) of each enabled Poisson component of a preset whose
    ranges are single values (the package's own resolution of preset + config)."""
    cfg = RadiographConfig.from_mapping(dict(config or {}))
    ranges = resolve_ranges(preset, cfg)
    out = {}
    for component in ("gamma", "photon"):
        if component not in ranges:
            continue
        p = ranges[component]
        if p["rate"][0] != p["rate"][1] or p["corr_sigma"][0] != p["corr_sigma"][1]:
            raise ValueError(f"preset {preset!r}: {component} parameters are drawn from a range; "
                             "the Fisher information needs them known (a fixed value)")
        out[component] = (float(p["rate"][0]), float(p["corr_sigma"][0]))
    return out


def _convolution_matrix(image_shape: tuple[int, int], corr_sigma: float
                        ) -> tuple[sp.csr_matrix, int, tuple[int, int]]:
    """A (image pixels × padded pixels): φ convolved from the padded field, cropped (row-major)."""
    phi = kernels.correlation(corr_sigma)
    h = kernels.half_width(phi)
    shape = kernels.padded_shape(image_shape, h) if h else image_shape
    n0, n1 = image_shape
    i, j = np.meshgrid(np.arange(n0), np.arange(n1), indexing="ij")
    a, b = np.meshgrid(np.arange(-h, h + 1), np.arange(-h, h + 1), indexing="ij")
    rows = np.broadcast_to((i * n1 + j).reshape(-1, 1), (n0 * n1, a.size))
    cols = (i.reshape(-1, 1) + h + a.reshape(1, -1)) * shape[1] + (j.reshape(-1, 1) + h
                                                                    + b.reshape(1, -1))
    vals = np.broadcast_to(phi[a.reshape(-1) + h, b.reshape(-1) + h], rows.shape)
    matrix = sp.csr_matrix((vals.ravel(), (rows.ravel(), cols.ravel())),
                           shape=(n0 * n1, shape[0] * shape[1]))
    return matrix, h, shape


def noise_covariance(signal: np.ndarray, rates: Mapping[str, tuple[float, float]],
                     scale: float = 1.0) -> np.ndarray:
    """Covariance (pixels × pixels, row-major) of one frame's Poisson noise, units of I0².

    `signal` (rows, cols) is the normalised clean signal s; `rates` from `noise_rates`;
    `scale` = C I0 (the radiograph is `scale` × T)."""
    s = np.asarray(signal, np.float64)
    n = s.size
    cov = np.zeros((n, n))
    for rate, corr_sigma in rates.values():
        matrix, h, shape = _convolution_matrix(s.shape, corr_sigma)
        padded = np.maximum(kernels.pad_symmetric(s, h, shape), 0.0) if h else np.maximum(s, 0)
        weighted = matrix.multiply(padded.reshape(1, -1) / rate).tocsr()
        cov += (weighted @ matrix.T).toarray()
    return cov * scale**2


def bandwidth(covariance: np.ndarray) -> int:
    """Largest |i − j| with a non-zero covariance (a pixel's noise reaches ~2 kernel widths)."""
    rows, cols = np.nonzero(covariance)
    return int(np.max(np.abs(rows - cols))) if rows.size else 0


class BandedCholesky:
    """Cholesky factor of a symmetric positive-definite banded matrix (scipy's banded LAPACK):
    n b² work instead of n³/3 for a radiograph's noise covariance (b ≈ 2 kernel widths × a
    row of pixels ≈ 660 of n = 3,904 at 16 × 122)."""

    def __init__(self, matrix: np.ndarray) -> None:
        b = bandwidth(matrix)
        n = matrix.shape[0]
        band = np.zeros((b + 1, n))
        for k in range(b + 1):  # upper form: band[b − k, j] = A[j − k, j]
            band[b - k, k:] = np.diagonal(matrix, k)
        self.factor = sla.cholesky_banded(band, lower=False)

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """A⁻¹ rhs."""
        return sla.cho_solve_banded((self.factor, False), rhs)


def gaussian_fisher(derivative: np.ndarray, covariance: np.ndarray | None = None,
                    sigma: float | None = None) -> np.ndarray:
    """Mean-term Fisher information Dᵀ Σ⁻¹ D of a Gaussian observable.

    `derivative` (p, n): ∂μ/∂u per parameter (units of the observable per box width);
    either `covariance` (n, n) or an i.i.d. `sigma` (units of the observable). Returns (p, p)
    in 1/box width²."""
    d = np.asarray(derivative, np.float64).reshape(derivative.shape[0], -1)
    if covariance is None:
        if sigma is None:
            raise ValueError("give a covariance or sigma")
        return d @ d.T / sigma**2
    factor = sla.cho_factor(covariance, lower=True)
    return d @ sla.cho_solve(factor, d.T)


def poisson_fisher(rate_derivative: np.ndarray, rate: np.ndarray) -> np.ndarray:
    """Fisher information Σ_i λ_i,j λ_i,k / λ_i of independent Poisson counts N_i ~ Pois(λ_i).

    `rate_derivative` (p, n) ∂λ/∂u, `rate` (n,) λ > 0 (counts)."""
    d = np.asarray(rate_derivative, np.float64).reshape(rate_derivative.shape[0], -1)
    lam = np.asarray(rate, np.float64).reshape(-1)
    return (d / lam) @ d.T


def crb(fisher: np.ndarray) -> np.ndarray:
    """Cramér–Rao bounds sqrt(diag F⁻¹) (box widths); inf where F is singular along them."""
    fisher = np.asarray(fisher, np.float64)
    try:
        factor = sla.cho_factor(fisher, lower=True)
    except np.linalg.LinAlgError:
        w, v = np.linalg.eigh(fisher)
        tiny = w.max() * 1e-14
        inv = (v[:, w > tiny] / w[w > tiny]) @ v[:, w > tiny].T
        out = np.sqrt(np.diag(inv))
        out[np.abs(v[:, w <= tiny]).max(axis=1, initial=0.0) > 1e-6] = np.inf
        return out
    return np.sqrt(np.diag(sla.cho_solve(factor, np.eye(len(fisher)))))


def van_trees(mean_fisher: np.ndarray, prior_information: float = COS2_PRIOR_INFORMATION
              ) -> np.ndarray:
    """van Trees bounds sqrt(diag (E F + J_prior I)⁻¹) (box widths) of the RMS error of any
    estimator, averaged over the prior; J_prior per parameter (default: the cos² prior)."""
    j = np.asarray(mean_fisher, np.float64) + prior_information * np.eye(len(mean_fisher))
    return np.sqrt(np.diag(np.linalg.inv(j)))


def d_criterion(mean_fisher: np.ndarray, prior_information: float = COS2_PRIOR_INFORMATION
                ) -> float:
    """Bayesian D-optimality: log det (E F + J_prior I) (nats; larger is more informative)."""
    j = np.asarray(mean_fisher, np.float64) + prior_information * np.eye(len(mean_fisher))
    sign, logdet = np.linalg.slogdet(j)
    return float(logdet) if sign > 0 else -math.inf


def efficient_fisher(fisher: np.ndarray, n_interest: int, nuisance_prior: float = 0.0
                     ) -> np.ndarray:
    """Fisher information of the first `n_interest` parameters with the rest unknown: the
    Schur complement F_aa − F_ab (F_bb + J_b I)⁻¹ F_ba, `nuisance_prior` J_b the prior
    information of each nuisance parameter (0: nuisances free; 4π²: the cos² prior on their
    range, all in units of their ranges)."""
    a, b = slice(0, n_interest), slice(n_interest, None)
    fbb = fisher[b, b] + nuisance_prior * np.eye(fisher.shape[0] - n_interest)
    return fisher[a, a] - fisher[a, b] @ np.linalg.solve(fbb, fisher[b, a])
