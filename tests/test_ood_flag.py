"""The out-of-distribution flag's statistics against what probability theory fixes.

* Mahalanobis: for Gaussian embeddings of covariance Σ, d² = (h − μ)ᵀ Σ⁻¹ (h − μ) has mean D
  (χ²(D)); fitted on 20,000 draws (shrinkage off), the mean over fresh draws is D within its
  sampling error (sd √(2D/N)).
* ROC area: scores N(0, 1) against N(δ, 1) have area Φ(δ/√2); identical score sets have area
  ½ (every pair a tie); fully separated sets area 1 and TPR 1 at FPR 0.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "workflows"))

from pipeline.ood_flag import fit_gaussian, mahalanobis2, roc


def test_the_squared_distance_of_gaussian_embeddings_has_mean_d():
    rng = np.random.default_rng(0)
    d = 6
    a = rng.normal(size=(d, d))
    cov = a @ a.T + d * np.eye(d)
    chol = np.linalg.cholesky(cov)
    mean = np.arange(d, dtype=float)
    train = mean + rng.normal(size=(20000, d)) @ chol.T
    fresh = mean + rng.normal(size=(20000, d)) @ chol.T
    mu, precision = fit_gaussian(train, shrink=0.0)
    d2 = mahalanobis2(fresh, mu, precision)
    assert d2.mean() == pytest.approx(d, abs=4 * math.sqrt(2 * d / d2.size) + 0.02)
    np.testing.assert_allclose(precision, np.linalg.inv(cov), rtol=0.05, atol=0.005)


def test_the_roc_area_of_two_unit_gaussians_is_phi_of_half_the_separation():
    rng = np.random.default_rng(1)
    delta = 1.0
    neg, pos = rng.normal(size=4000), rng.normal(delta, 1.0, size=4000)
    exact = 0.5 * (1 + math.erf(delta / math.sqrt(2) / math.sqrt(2)))  # Φ(δ/√2)
    assert roc(neg, pos)["auc"] == pytest.approx(exact, abs=0.015)


def test_ties_and_separation():
    same = np.array([1.0, 2.0, 3.0])
    assert roc(same, same)["auc"] == pytest.approx(0.5)
    apart = roc(np.array([0.1, 0.2, 0.3]), np.array([1.0, 2.0]))
    assert apart["auc"] == 1.0 and apart["tpr_at_fpr"] == 1.0 and apart["fpr_used"] == 0.0
    assert 0.3 < apart["threshold"] <= 1.0
