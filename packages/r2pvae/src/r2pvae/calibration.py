"""An estimator's posterior samples against an exact Gaussian posterior (the toy's).

For N inputs with S samples each, all in the same units as the exact posterior:

* ``sd_ratio`` (D,): the samples' sd over the exact sd, per parameter, averaged over inputs
  (the exact covariance is the same for every input of a linear-Gaussian problem);
* ``mean_error`` (D,): |sample mean − exact mean| / exact sd, averaged over inputs;
* ``coverage[level]``: the fraction of true values inside the central ``level`` interval of the
  samples, all parameters pooled, and ``coverage_per_parameter[level]`` (D,);
* ``sbc_chi2``, ``sbc_p`` (D,): :func:`r2pvae.metrics.rank_uniformity` of the SBC ranks;
* ``correlation`` (D, D): the samples' correlation matrix averaged over inputs, beside
  ``exact_correlation``; ``correlation_error``: the largest |difference| off the diagonal.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from r2pvae.metrics import coverage, rank_uniformity, sbc_ranks


def compare_to_exact(samples: np.ndarray, truth: np.ndarray, exact_mean: np.ndarray,
                     exact_cov: np.ndarray, levels: Sequence[float] = (0.5, 0.9),
                     sbc_bins: int = 10) -> dict:
    """Calibration of (N, S, D) samples against the exact posterior (mean (N, D), covariance
    (D, D)) and the true values (N, D) drawn with each input (see module docstring)."""
    sd = np.sqrt(np.diag(exact_cov))
    per, overall = coverage(samples, truth, levels)
    chi2, p_value = rank_uniformity(sbc_ranks(samples, truth), samples.shape[1], sbc_bins)
    centred = samples - samples.mean(1, keepdims=True)
    cov = np.einsum("nsi,nsj->nij", centred, centred) / samples.shape[1]
    s = np.sqrt(np.einsum("nii->ni", cov))
    corr = (cov / (s[:, :, None] * s[:, None, :])).mean(0)
    exact_corr = exact_cov / np.outer(sd, sd)
    off = ~np.eye(len(sd), dtype=bool)
    return {
        "sd_ratio": (samples.std(1) / sd).mean(0),
        "mean_error": (np.abs(samples.mean(1) - exact_mean) / sd).mean(0),
        "coverage": {float(lv): float(overall[k]) for k, lv in enumerate(levels)},
        "coverage_per_parameter": {float(lv): per[k] for k, lv in enumerate(levels)},
        "sbc_chi2": chi2, "sbc_p": p_value,
        "correlation": corr, "exact_correlation": exact_corr,
        "correlation_error": float(np.abs(corr - exact_corr)[off].max()),
        "n_cases": int(samples.shape[0]), "n_samples": int(samples.shape[1]),
    }
