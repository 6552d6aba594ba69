"""Total-variation Abel inversion: adjoint, exactness as α → 0, and jumps kept under noise."""

from __future__ import annotations

import numpy as np
import pytest

from radiography import abel, grid
from radiography.errors import RadiographyInputError
from radiography.inversion import TikhonovAbel, choose_weight, rmse
from radiography.tv import TVAbel, _grad, _grad_adjoint, tv_invert

NR, NZ = 16, 24
R_EDGES = np.linspace(0.0, 1.6, NR + 1)
R_C = grid.centres(R_EDGES)
Z_C = np.linspace(0.0, 3.0, NZ)


def _step(seed: int) -> np.ndarray:
    """A sample of 2 g/cm³ inside r < 1.2 cm compressed by 1 + c above a random z_s."""
    rng = np.random.default_rng(seed)
    z_s, c = rng.uniform(0.8, 2.2), rng.uniform(0.2, 0.5)
    return 2.0 * (R_C[None, :] < 1.2) * np.where(Z_C[:, None] > z_s, 1.0 + c, 1.0)


def test_gradient_adjoint_is_exact():
    rng = np.random.default_rng(0)
    x, q = rng.normal(size=(7, 5)), rng.normal(size=(2, 7, 5))
    assert np.sum(_grad(x) * q) == pytest.approx(np.sum(x * _grad_adjoint(q)), rel=1e-12)


def test_exact_projection_is_recovered_as_alpha_goes_to_zero():
    inv = TikhonovAbel(R_EDGES, grid.detector_edges(R_EDGES))
    rho = _step(0)
    b = abel.project(rho, inv.matrix)
    at_zero = tv_invert(inv.matrix, b, 0.0, iterations=20000, tol=1e-9)
    assert rmse(at_zero, rho) < 1e-5 * rho.max()
    # TV's bias is first order in α: a factor 10 in α, ~10 in error.
    big, small = (rmse(tv_invert(inv.matrix, b, a, iterations=20000, tol=1e-9), rho)
                  for a in (1e-3, 1e-4))
    assert 3.0 < big / small < 30.0


def test_tv_keeps_jumps_that_tikhonov_rounds_under_noise():
    inv = TikhonovAbel(R_EDGES, grid.detector_edges(R_EDGES))

    def cases(seeds):
        out = []
        for seed in seeds:
            rho = _step(seed)
            b = abel.project(rho, inv.matrix)
            noise = np.random.default_rng(seed + 1000).normal(0.0, 0.02 * b.max(), b.shape)
            out.append((b + noise, rho))
        return out

    val, test = cases(range(3)), cases(range(100, 103))
    lam, _ = choose_weight(inv, val, np.logspace(-5, 1, 13))
    tv = TVAbel(inv, start_weight=lam)
    alpha, _ = choose_weight(tv, val, np.logspace(-2, 1, 4))
    areal, truth = np.stack([c[0] for c in test]), np.stack([c[1] for c in test])
    assert rmse(tv.invert(areal, alpha), truth) < 0.5 * rmse(inv.invert(areal, lam), truth)


@pytest.mark.parametrize(("args", "match"), [
    ((np.zeros((NZ, 5)), 0.1), r"one frame \(nz, 32\)"),
    ((np.zeros((NZ, 32)), -1.0), "alpha must be finite and ≥ 0 g/cm, got -1.0"),
])
def test_bad_input_is_named(args, match):
    inv = TikhonovAbel(R_EDGES, grid.detector_edges(R_EDGES))
    with pytest.raises(RadiographyInputError, match=match):
        tv_invert(inv.matrix, *args)
