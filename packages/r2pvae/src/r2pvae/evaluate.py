"""Test-set evaluation of a posterior estimator (any of the three): metrics (r, MAPE,
coverage) and the paper's figures."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from r2pvae.inference import Posterior
from r2pvae.metrics import (
    DEFAULT_LEVELS,
    binomial_band,
    coverage,
    mape,
    pearson_r,
    rank_uniformity,
    sbc_ranks,
)
from r2pvae.plots import calibration_plot, parity_plot, posterior_histograms, rank_histograms

#: bins of the SBC rank histograms and their χ² test
SBC_BINS = 10


def evaluate(post: Posterior, x, truth: np.ndarray, out_dir: str | os.PathLike | None = None,
             n: int = 1000, seed: int = 0) -> dict:
    """Posterior of every input x (normalised, (N, C, H, W)) against ``truth`` (N, D), CGS.

    Returns per-parameter Pearson r and MAPE (%) of the posterior mean, central-interval
    coverage per parameter and overall at DEFAULT_LEVELS with the 95% binomial band, and SBC
    rank χ² p-values per parameter (with at least 20 cases). With ``out_dir``:
    ``metrics.json``, ``parity.png``, ``calibration.png``, ``sbc_ranks.png`` and
    ``posterior_median_case.png`` (the case of median z-scored L2 error, as in the paper).
    """
    samples = post.sample(x, n, seed)
    return evaluate_samples(samples, truth, list(post.parameter_names),
                            post.module.stats.std.numpy(), out_dir)


def evaluate_samples(samples: np.ndarray, truth: np.ndarray, names: list[str],
                     scale: np.ndarray, out_dir: str | os.PathLike | None = None) -> dict:
    """The metrics and figures of :func:`evaluate` from posterior samples (N, n, D) of any
    source (one estimator, or an ensemble's pooled samples) against ``truth`` (N, D), CGS.

    ``scale`` (D,): the parameter scale of the median-error case's z-scored L2 error. Besides
    the metrics of :func:`evaluate`: ``posterior_sd_mean`` (the mean over cases of each
    parameter's posterior sd) and ``posterior_sd_rms`` (the root of the mean posterior
    variance), and ``rmse`` of the posterior mean, per parameter, CGS.
    """
    if truth.shape[0] < 2:
        raise ValueError(f"evaluate: {truth.shape[0]} case(s); Pearson r needs at least 2")
    n = samples.shape[1]
    mean = samples.mean(1)
    sd = samples.std(1, ddof=1)
    per, overall = coverage(samples, truth, DEFAULT_LEVELS)
    lo, hi = binomial_band(truth.shape[0], DEFAULT_LEVELS)

    def by_name(values: np.ndarray) -> dict[str, float]:
        return dict(zip(names, np.asarray(values).tolist(), strict=True))

    result = {
        "parameter_names": names, "n_cases": int(truth.shape[0]), "n_samples": n,
        "pearson_r": by_name(pearson_r(mean, truth)),
        "mape_percent": by_name(mape(mean, truth)),
        "rmse": by_name(np.sqrt(np.mean((mean - truth) ** 2, axis=0))),
        "posterior_sd_mean": by_name(sd.mean(0)),
        "posterior_sd_rms": by_name(np.sqrt(np.mean(sd ** 2, axis=0))),
        "levels": list(DEFAULT_LEVELS),
        "coverage": {name: per[:, d].tolist() for d, name in enumerate(names)},
        "coverage_overall": overall.tolist(), "band_lower": lo.tolist(), "band_upper": hi.tolist(),
    }
    ranks = sbc_ranks(samples, truth)
    if truth.shape[0] >= 2 * SBC_BINS:
        _, p_value = rank_uniformity(ranks, n, SBC_BINS)
        result["sbc_p_value"] = dict(zip(names, p_value.tolist(), strict=True))
    if out_dir is not None:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        (out / "metrics.json").write_text(json.dumps(result, indent=2))
        parity_plot(mean, truth, names, out / "parity.png")
        calibration_plot(samples, truth, names, out / "calibration.png")
        rank_histograms(ranks, n, names, out / "sbc_ranks.png", SBC_BINS)
        err = np.linalg.norm((mean - truth) / np.asarray(scale), axis=1)
        case = int(np.argsort(err)[len(err) // 2])
        posterior_histograms(samples[case], truth[case], names, out / "posterior_median_case.png")
    return result
