"""Metrics against hand values and exact statistics; figures are written."""

from __future__ import annotations

import numpy as np
import pytest

from r2pvae.metrics import DEFAULT_LEVELS, binomial_band, coverage, density_errors, mape, pearson_r
from r2pvae.plots import calibration_plot, parity_plot, posterior_histograms


def test_pearson_and_mape_hand_values():
    true = np.array([[1.0, 2.0], [2.0, 4.0], [3.0, 8.0]])
    pred = np.array([[2.0, 2.0], [4.0, 3.0], [6.0, 9.0]])
    np.testing.assert_allclose(pearson_r(pred, true)[0], 1.0)
    np.testing.assert_allclose(pearson_r(pred, true)[1], np.corrcoef(pred[:, 1], true[:, 1])[0, 1])
    # column 0: |1/1|, |2/2|, |3/3| → 100 %; column 1: 0, 1/4, 1/8 → 12.5 %
    np.testing.assert_allclose(mape(pred, true), [100.0, 12.5])
    with pytest.raises(ValueError, match="zero"):
        mape(pred, np.zeros_like(true))


def test_coverage_counts_hand_example():
    samples = np.broadcast_to(np.arange(101.0)[None, :, None], (4, 101, 1))  # uniform 0..100
    true = np.array([[50.0], [20.0], [4.0], [99.0]])
    per, overall = coverage(samples, true, [0.5, 0.9])
    # 50 % interval [25, 75] holds only 50; 90 % interval [5, 95] holds 50 and 20
    np.testing.assert_array_equal(per[:, 0], [0.25, 0.5])
    np.testing.assert_array_equal(overall, [0.25, 0.5])


def test_exact_posterior_is_calibrated_within_the_band():
    rng = np.random.default_rng(0)
    n, s, d = 400, 1000, 3
    mean, std = rng.normal(size=(n, d)), np.exp(rng.normal(size=(n, d)))
    true = mean + std * rng.standard_normal((n, d))  # truths drawn from each posterior
    samples = mean[:, None] + std[:, None] * rng.standard_normal((n, s, d))
    per, _ = coverage(samples, true)
    lo, hi = binomial_band(n)
    inside = (per >= lo[:, None] - 0.01) & (per <= hi[:, None] + 0.01)  # 0.01: sample quantiles
    assert inside.mean() > 0.9  # a 95 % band, 57 (correlated) checks


def test_binomial_band_exact_small_case():
    lo, hi = binomial_band(4, [0.5], mass=0.75)
    # Binomial(4, ½) cdf: 1/16, 5/16, 11/16, 15/16, 1 → 12.5 % and 87.5 % quantiles are 1 and 3
    assert (lo[0], hi[0]) == (0.25, 0.75)
    lo, hi = binomial_band(1000, DEFAULT_LEVELS)
    assert np.all(lo < np.array(DEFAULT_LEVELS)) and np.all(hi > np.array(DEFAULT_LEVELS))
    assert abs((hi - lo)[9] - 2 * 1.96 * np.sqrt(0.25 / 1000)) < 0.005  # normal limit at p = ½


def test_density_errors_with_roi():
    z, r = np.array([0.5, 1.5, 2.5]), np.array([0.25, 0.75])
    true = np.zeros((3, 2))
    pred = np.array([[1.0, 0.0], [0.0, -2.0], [0.0, 0.0]])
    whole = density_errors(pred, true)
    assert whole == pytest.approx({"rmse": np.sqrt(5 / 6), "mae": 0.5, "linf": 2.0})
    roi = density_errors(pred, true, z, r, {"z": [1.0, 3.0], "r": [0.5, 1.0]})
    assert roi == pytest.approx({"rmse": np.sqrt(2.0), "mae": 1.0, "linf": 2.0})


def test_figures_are_written(tmp_path):
    rng = np.random.default_rng(1)
    names = ["rho0", "rho_p", "cs", "s"]
    true = rng.normal(size=(50, 4))
    samples = true[:, None] + rng.normal(size=(50, 200, 4))
    parity_plot(samples.mean(1), true, names, tmp_path / "parity.png")
    calibration_plot(samples, true, names, tmp_path / "calibration.png")
    posterior_histograms(samples[0], true[0], names, tmp_path / "posterior.png")
    for name in ("parity", "calibration", "posterior"):
        assert (tmp_path / f"{name}.png").read_bytes()[:4] == b"\x89PNG"


def test_sbc_ranks_uniform_for_a_calibrated_posterior_and_not_for_a_narrow_one():
    from r2pvae.metrics import rank_uniformity, sbc_ranks

    rng = np.random.default_rng(0)
    n, s = 2000, 99
    centre = rng.normal(size=(n, 2))  # posterior N(centre, 1); truth drawn from it
    truth = centre + rng.normal(size=(n, 2))
    good = centre[:, None, :] + rng.normal(size=(n, s, 2))
    narrow = centre[:, None, :] + 0.5 * rng.normal(size=(n, s, 2))
    ranks = sbc_ranks(good, truth)
    assert ranks.min() >= 0 and ranks.max() <= s
    _, p_good = rank_uniformity(ranks, s)
    _, p_narrow = rank_uniformity(sbc_ranks(narrow, truth), s)
    assert np.all(p_good > 0.001) and np.all(p_narrow < 1e-6)


def test_rank_uniformity_p_value_matches_the_chi2_distribution():
    """Wilson–Hilferty against scipy's exact χ² survival function."""
    from scipy.stats import chi2

    from r2pvae.metrics import rank_uniformity

    ranks = np.repeat(np.arange(10), [30, 20, 25, 15, 30, 20, 25, 15, 10, 10])[:, None]
    stat, p = rank_uniformity(ranks, 9, bins=10)
    assert p[0] == pytest.approx(chi2.sf(stat[0], 9), rel=0.05, abs=1e-4)
