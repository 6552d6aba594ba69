"""Accuracy and calibration metrics as the paper defines them.

* Pearson r per parameter between point estimates and true values.
* MAPE per parameter: 100 · mean_i |(ŷ_i - y_i) / y_i| (percent).
* Central-interval coverage: the fraction of cases whose true value lies in the quantile-based
  central credible interval of the posterior samples, per parameter and overall (all
  parameters pooled), at levels 0.05 … 0.95.
* Monte-Carlo band: the central 95% range of the coverage a perfectly calibrated posterior
  would show on N independent cases, Binomial(N, level) / N (exact quantiles).
* SBC ranks (Talts et al. 2018, "Validating Bayesian inference algorithms with
  simulation-based calibration"): the rank of each true value among its posterior samples; a
  calibrated posterior gives ranks uniform on 0 … S. Uniformity per parameter by Pearson's χ²
  over equal bins, its p-value by the Wilson–Hilferty normal approximation of χ².
* Density errors (g/cm³): RMSE, MAE and L∞ on the whole field or inside an ROI box.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

DEFAULT_LEVELS: tuple[float, ...] = tuple(np.round(np.arange(0.05, 0.951, 0.05), 2).tolist())


def pearson_r(pred: np.ndarray, true: np.ndarray) -> np.ndarray:
    """Pearson correlation per column of (N, D) arrays."""
    p = pred - pred.mean(0)
    t = true - true.mean(0)
    return (p * t).sum(0) / np.sqrt((p * p).sum(0) * (t * t).sum(0))


def mape(pred: np.ndarray, true: np.ndarray) -> np.ndarray:
    """Mean absolute percentage error per column, percent."""
    if np.any(true == 0):
        raise ValueError("mape: a true value is zero")
    return 100.0 * np.mean(np.abs((pred - true) / true), axis=0)


def coverage(samples: np.ndarray, true: np.ndarray, levels: Sequence[float] = DEFAULT_LEVELS
             ) -> tuple[np.ndarray, np.ndarray]:
    """Central-interval coverage of (N, S, D) samples for (N, D) truths.

    Returns (per-parameter (L, D), overall (L,)).
    """
    per = np.empty((len(levels), true.shape[1]))
    for k, level in enumerate(levels):
        lo, hi = np.quantile(samples, [(1 - level) / 2, (1 + level) / 2], axis=1)
        per[k] = np.mean((true >= lo) & (true <= hi), axis=0)
    return per, per.mean(1)


def binomial_band(n: int, levels: Sequence[float] = DEFAULT_LEVELS, mass: float = 0.95
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Central ``mass`` range of Binomial(n, p)/n for each level p: (lower (L,), upper (L,))."""
    k = np.arange(n + 1)
    log_choose = np.array([math.lgamma(n + 1) - math.lgamma(i + 1) - math.lgamma(n - i + 1)
                           for i in k])
    lo, hi = [], []
    for p in levels:
        cdf = np.cumsum(np.exp(log_choose + k * math.log(p) + (n - k) * math.log1p(-p)))
        lo.append(np.searchsorted(cdf, (1 - mass) / 2) / n)
        hi.append(np.searchsorted(cdf, (1 + mass) / 2) / n)
    return np.array(lo), np.array(hi)


def sbc_ranks(samples: np.ndarray, true: np.ndarray) -> np.ndarray:
    """Rank of each truth among its posterior samples: (N, S, D), (N, D) → (N, D) in 0 … S."""
    return np.sum(samples < true[:, None, :], axis=1)


def rank_uniformity(ranks: np.ndarray, n_samples: int, bins: int = 10
                    ) -> tuple[np.ndarray, np.ndarray]:
    """χ² statistic and its p-value per parameter for ranks (N, D) in 0 … n_samples."""
    if ranks.shape[0] < 2 * bins:
        raise ValueError(f"rank_uniformity: {ranks.shape[0]} cases are too few for {bins} bins")
    edges = np.linspace(0, n_samples + 1, bins + 1)
    counts = np.stack([np.histogram(ranks[:, d], edges)[0] for d in range(ranks.shape[1])], 1)
    expected = ranks.shape[0] / bins
    chi2 = ((counts - expected) ** 2 / expected).sum(0)
    k = bins - 1
    z = ((chi2 / k) ** (1 / 3) - (1 - 2 / (9 * k))) / math.sqrt(2 / (9 * k))
    p = np.array([0.5 * math.erfc(v / math.sqrt(2)) for v in z])
    return chi2, p


def density_errors(pred: np.ndarray, true: np.ndarray, z: np.ndarray | None = None,
                   r: np.ndarray | None = None, roi: dict | None = None) -> dict[str, float]:
    """RMSE, MAE, L∞ of (..., nz, nr) fields (g/cm³).

    ``roi={"r": [a, b], "z": [c, d]}`` (cm) keeps only the cells whose centres lie inside.
    """
    err = np.asarray(pred, np.float64) - np.asarray(true, np.float64)
    if roi is not None:
        if z is None or r is None:
            raise ValueError("density_errors: an roi needs the z and r cell centres")
        mz = (z >= roi["z"][0]) & (z <= roi["z"][1])
        mr = (r >= roi["r"][0]) & (r <= roi["r"][1])
        err = err[..., mz, :][..., mr]
    return {"rmse": float(np.sqrt(np.mean(err**2))), "mae": float(np.mean(np.abs(err))),
            "linf": float(np.max(np.abs(err)))}
