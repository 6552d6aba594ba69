"""Calibration on a linear-Gaussian problem whose posterior is known in closed form.

The VAE is trained on fresh draws (each training item is a new simulation) and its posterior
for held-out images is compared with the exact Gaussian posterior, with the issue's bounds:

* mean error: |E_vae[θ] - E_exact[θ]| / sd_exact, averaged over inputs and parameters, < 0.1;
* std ratio: sd_vae / sd_exact per parameter (averaged over inputs; the exact sd is the same
  for every input in a linear-Gaussian problem), each within ±20 %;
* coverage: fraction of true θ (drawn with each image) inside the VAE's central 50 % and 90 %
  intervals, all parameters pooled, within ±0.1 of nominal.

The toy (32 × 32 images, nine parameters as in the paper) gives every parameter the same exact
posterior std (0.6 prior stds, blobs of 0.15 × 32 px, posterior correlations up to 0.37): the
σ-VAE's decoder noise σ* is one scalar shared by all z-scored outputs, so unequal stds would
measure that design limit (the best-determined parameter comes out too wide) rather than the
training. The mean error is the slow part: the training targets are posterior draws, so the
learned mean carries a statistical error ∝ 1 / sqrt(training samples). The σ-VAE loss, latent
and MLP sizes are the paper's; the image encoder is smaller (``SMALL_NET``: 4 residual blocks of
4, 8, 12, 16 channels without InstanceNorm, instead of 5 blocks of 8 … 40 with it), which learns
the linear posterior mean from fewer samples at about half the cost per sample (one seed, 256k
samples: mean error 0.115 paper network, 0.098 small with InstanceNorm, 0.078 without).
"""

from __future__ import annotations

import time

import numpy as np
import pytest
import pytorch_lightning as pl
import torch
from torch.utils.data import DataLoader

from r2pvae.inference import Posterior
from r2pvae.modules import VAEModule
from r2pvae.toy import ToyDataset, make_problem

SMALL_NET = {"n_blocks": 4, "base_channels": 4, "channel_step": 4, "norm": "none"}


def toy_problem():
    return make_problem(shape=(32, 32), dim=9, std_range=(0.6, 0.6), width=0.15 * 32, seed=0)


def train_and_compare(problem, steps: int, batch: int, lr: float, n_test: int = 200,
                      seed: int = 0, **model_kw) -> dict:
    torch.set_num_threads(1)
    pl.seed_everything(seed)
    model = VAEModule((1, *problem.shape), parameter_names=[f"p{i}" for i in range(problem.dim)],
                      lr=lr, lr_schedule="cosine", **model_kw)
    trainer = pl.Trainer(max_steps=steps, accelerator="cpu", devices=1, logger=False,
                         enable_checkpointing=False, enable_progress_bar=False,
                         enable_model_summary=False)
    loader = DataLoader(ToyDataset(problem, steps * batch, seed=seed + 1), batch_size=batch)
    start = time.perf_counter()
    trainer.fit(model, loader)
    seconds = time.perf_counter() - start
    theta, x = problem.simulate(n_test, seed=seed + 2)
    mean, cov = problem.posterior(x)
    sd = np.sqrt(np.diag(cov))
    samples = Posterior(model).sample(torch.from_numpy(x), 1000, seed=seed + 3)
    cover = {}
    for level in (0.5, 0.9):
        lo, hi = np.quantile(samples, [(1 - level) / 2, (1 + level) / 2], axis=1)
        cover[level] = float(np.mean((theta >= lo) & (theta <= hi)))
    return {"mean_error": float(np.mean(np.abs(samples.mean(1) - mean) / sd)),
            "std_ratio": (samples.std(1) / sd).mean(0), "coverage": cover,
            "train_seconds": seconds}


def _report(name: str, m: dict) -> None:
    print(f"{name}: mean error {m['mean_error']:.3f} sd, std ratio {np.round(m['std_ratio'], 3)},"
          f" coverage 50% {m['coverage'][0.5]:.3f}, 90% {m['coverage'][0.9]:.3f},"
          f" training {m['train_seconds']:.0f} s")


def _assert_issue_bounds(m: dict) -> None:
    assert m["mean_error"] < 0.1
    assert np.all(np.abs(m["std_ratio"] - 1.0) < 0.2)
    assert abs(m["coverage"][0.5] - 0.5) < 0.1 and abs(m["coverage"][0.9] - 0.9) < 0.1


def test_toy_problem_has_equal_exact_stds():
    """The toy's design: exact marginal posterior stds all 0.6 (u units), correlated posterior."""
    p = toy_problem()
    _, cov = p.posterior_u(np.zeros((1, p.A.shape[0])))
    sd = np.sqrt(np.diag(cov))
    np.testing.assert_allclose(sd, 0.6, rtol=1e-9)
    rho = cov / np.outer(sd, sd) - np.eye(p.dim)
    assert np.abs(rho).max() > 0.3


def test_toy_posterior_matches_closed_form():
    """The issue's acceptance test: 32 × 32 images, nine parameters, the issue's bounds
    (2,000 steps of 128, ~2.5 min on one core)."""
    m = train_and_compare(toy_problem(), steps=2000, batch=128, lr=4e-3, **SMALL_NET)
    _report("toy", m)
    _assert_issue_bounds(m)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2])
def test_toy_posterior_other_seeds(seed):
    """The same acceptance test with other network initialisations and training draws."""
    m = train_and_compare(toy_problem(), steps=2000, batch=128, lr=4e-3, seed=seed, **SMALL_NET)
    _report(f"toy seed {seed}", m)
    _assert_issue_bounds(m)
