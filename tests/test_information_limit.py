"""The Fisher / bound code of `workflows/infolimit` on problems with closed-form answers.

No hydro run: each problem's information is known exactly, and every tolerance below is a
bound on the error the computation can make (round-off, a finite-difference step, a Monte
Carlo estimate's spread), not a value the code once printed.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy import integrate

WORKFLOWS = Path(__file__).resolve().parent.parent / "workflows"
sys.path.insert(0, str(WORKFLOWS))

from infolimit import fisher  # noqa: E402

from radiography import noise as corruption  # noqa: E402


def _central_difference(f, theta, h):
    theta = np.asarray(theta, np.float64)
    rows = []
    for k in range(theta.size):
        e = np.zeros_like(theta)
        e[k] = h
        rows.append((f(theta + e) - f(theta - e)) / (2 * h))
    return np.array(rows)


def test_straight_line_fit_has_the_textbook_bounds():
    # y_i = a + b x_i + N(0, σ²), x_i = 0..n−1: F = X'X/σ², and the slope's bound is
    # σ / sqrt(Σ (x − x̄)²) = σ sqrt(12 / (n (n² − 1))), the intercept's σ sqrt(Σx² / (n Sxx)).
    n, sigma = 50, 0.3
    x = np.arange(n, dtype=np.float64)

    def model(theta):
        return theta[0] + theta[1] * x

    # a central difference of a linear map is exact up to round-off: |y| ε / h ≈ 1e-12 here
    d = _central_difference(model, [1.0, 2.0], 1e-3)
    f = fisher.gaussian_fisher(d, sigma=sigma)
    sxx = n * (n**2 - 1) / 12.0
    np.testing.assert_allclose(f, np.array([[n, x.sum()], [x.sum(), (x**2).sum()]]) / sigma**2,
                               rtol=1e-9)
    bounds = fisher.crb(f)
    # F's condition number is ~4n² = 1e4, so 1e-12 errors in F stay below 1e-7 in F⁻¹
    assert bounds[1] == pytest.approx(sigma * math.sqrt(12.0 / (n * (n**2 - 1))), rel=1e-7)
    assert bounds[0] == pytest.approx(sigma * math.sqrt((x**2).sum() / (n * sxx)), rel=1e-7)
    # the same through an explicit (diagonal) covariance
    f_cov = fisher.gaussian_fisher(d, covariance=sigma**2 * np.eye(n))
    np.testing.assert_allclose(f_cov, f, rtol=1e-9)


def test_mean_of_correlated_gaussian_samples():
    # n samples with AR(1) correlation ρ^|i−j| and variance σ²: the information about their
    # common mean is 1ᵀ Σ⁻¹ 1 = (n − (n − 2) ρ) / (σ² (1 + ρ)) (tridiagonal inverse of AR(1)).
    n, rho, sigma = 40, 0.6, 2.0
    lag = np.abs(np.subtract.outer(np.arange(n), np.arange(n)))
    cov = sigma**2 * rho**lag
    f = fisher.gaussian_fisher(np.ones((1, n)), covariance=cov)
    expected = (n - (n - 2) * rho) / (sigma**2 * (1 + rho))
    # Σ's condition number is ((1 + ρ)/(1 − ρ))² = 16: the solve loses ~2 digits of 16
    assert f[0, 0] == pytest.approx(expected, rel=1e-10)
    assert fisher.crb(f)[0] == pytest.approx(expected**-0.5, rel=1e-10)


def test_poisson_counts_through_a_known_attenuation():
    # N_j ~ Pois(I0 exp(−μ x_j)): ∂λ/∂μ = −x λ, so F(μ) = Σ_j I0 x_j² exp(−μ x_j).
    i0, mu = 1.0e4, 0.8
    x = np.array([0.5, 1.0, 2.5, 4.0])

    def rate(theta):
        return i0 * np.exp(-theta[0] * x)

    d = _central_difference(rate, [mu], 1e-5)
    expected = float(np.sum(i0 * x**2 * np.exp(-mu * x)))
    # the step's truncation error is h² x² / 6 relative ≤ 3e-10 for x ≤ 4
    f = fisher.poisson_fisher(d, rate([mu]))
    assert f[0, 0] == pytest.approx(expected, rel=1e-8)
    # a Gaussian of the same mean and variance λ has the same mean-term information
    f_gauss = fisher.gaussian_fisher(d, covariance=np.diag(rate([mu])))
    assert f_gauss[0, 0] == pytest.approx(expected, rel=1e-8)
    # one thickness: F = I0 x² e^{−μx} is largest at x = 2/μ, where it is 4 I0 / (μ e)²
    thick = np.array([1.0, 2.0 / mu, 4.0])
    lam = i0 * np.exp(-mu * thick)
    per_thickness = [fisher.poisson_fisher(np.array([[-t * l]]), np.array([l]))[0, 0]
                     for t, l in zip(thick, lam, strict=True)]
    assert per_thickness[1] == pytest.approx(4 * i0 / (mu * math.e) ** 2, rel=1e-12)
    assert per_thickness[1] > max(per_thickness[0], per_thickness[2])


def test_cos2_prior_information_and_the_no_data_van_trees_bound():
    # p(u) = 2 sin²(πu) on [0, 1]: ∫ p'² / p du = 4π² (quadrature to 1e-10)
    def integrand(u):
        return (2 * math.pi * math.sin(2 * math.pi * u)) ** 2 / (2 * math.sin(math.pi * u) ** 2)

    value, _ = integrate.quad(integrand, 1e-12, 1 - 1e-12, epsabs=1e-12, epsrel=1e-12)
    assert value == pytest.approx(fisher.COS2_PRIOR_INFORMATION, rel=1e-9)
    bounds = fisher.van_trees(np.zeros((3, 3)))
    np.testing.assert_allclose(bounds, 1.0 / (2 * math.pi), rtol=1e-12)
    # a very informative experiment leaves the bound at the Cramér–Rao bound
    f = np.diag([1e12, 4e12, 9e12])
    np.testing.assert_allclose(fisher.van_trees(f), fisher.crb(f), rtol=1e-9)


def test_nuisance_parameter_marginalised_by_the_schur_complement():
    # y_i = a + b x_i: the slope's information with the intercept unknown is Sxx/σ²
    n, sigma = 20, 1.0
    x = np.arange(n, dtype=np.float64)
    d = np.vstack([x, np.ones(n)])  # slope first, intercept (nuisance) second
    f = fisher.efficient_fisher(fisher.gaussian_fisher(d, sigma=sigma), 1)
    assert f[0, 0] == pytest.approx(n * (n**2 - 1) / 12.0, rel=1e-9)


def test_noise_covariance_of_a_flat_field_is_the_rates():
    # On a flat field the padded field is flat too and each kernel has unit sum of squares, so
    # every pixel's variance is s/γ_g + s/γ_p exactly (to round-off of the kernel sums).
    rates = fisher.noise_rates("fixed")
    s = np.full((12, 10), 0.37)
    cov = fisher.noise_covariance(s, rates, scale=2.0)
    expected = 4.0 * 0.37 * sum(1.0 / rate for rate, _ in rates.values())
    np.testing.assert_allclose(np.diag(cov), expected, rtol=1e-12)


def test_noise_covariance_matches_the_package_draws():
    # Monte Carlo of radiography.noise.poisson_noise on a non-flat image: the sample variance of
    # each pixel from N draws has relative sd sqrt(2/N) (Gaussian-like sums of many counts);
    # 5 sd over 40 pixels is exceeded with probability < 1e-4. The lag-1 covariance is checked
    # against its own sd, sqrt((σ_i² σ_j² + c²)/N).
    rates = {"photon": (395.0, 0.7), "gamma": (44_000.0, 2.0)}
    y, x = np.mgrid[0:8, 0:5]
    s = 0.2 + 0.6 * np.exp(-((y - 3.0) ** 2 + (x - 1.0) ** 2) / 6.0)
    cov = fisher.noise_covariance(s, rates)
    rng = np.random.default_rng(1)
    n = 4000
    draws = np.empty((n, s.size))
    for k in range(n):
        field = sum(corruption.poisson_noise(s, rate, corr, rng) for rate, corr in rates.values())
        draws[k] = field.ravel()
    sample = np.cov(draws, rowvar=False)
    var = np.diag(cov)
    assert np.all(np.abs(np.diag(sample) / var - 1) < 5 * math.sqrt(2 / n))
    i, j = np.arange(s.size - 1), np.arange(1, s.size)
    sd = np.sqrt((var[i] * var[j] + cov[i, j] ** 2) / n)
    assert np.all(np.abs(sample[i, j] - cov[i, j]) < 5 * sd)


def test_banded_cholesky_solves_the_noise_covariance():
    # the banded factor solves the same system as a dense solve: residual at round-off level
    # (cond(Σ) is bounded by the kernels' transfer functions; 1e-8 leaves 1e6 × ε of room)
    rates = fisher.noise_rates("fixed")
    y, x = np.mgrid[0:30, 0:8]
    s = 0.3 + 0.5 * np.exp(-((y - 12.0) ** 2 + (x - 3.0) ** 2) / 20.0)
    cov = fisher.noise_covariance(s, rates)
    rhs = np.random.default_rng(0).normal(size=(s.size, 3))
    sol = fisher.BandedCholesky(cov).solve(rhs)
    ref = np.linalg.solve(cov, rhs)
    assert np.linalg.norm(sol - ref) < 1e-8 * np.linalg.norm(ref)
