"""Calibration of the per-parameter estimators on a toy whose exact widths are 11 × apart.

`r2pvae.toy.unequal_width_problem`: 16 × 16 images, nine parameters with exact posterior stds
0.08 … 0.9 prior stds (geometric) and exact correlations up to −0.69. The paper σ-VAE's one σ*
cannot be right for all of these (README, "Estimators"; the benchmark reports it); the σ-VAE
with a σ per parameter and the flow must be. Both are trained on fresh draws with a small
image encoder (2 residual blocks of 8 and 16 channels, no InstanceNorm, MLP 256), AdamW with
cosine decay, and compared on 100 held-out images (500 samples each) with the bounds of the
issue, fixed by the exact posterior:

* sd ratio (estimated / exact, per parameter): within [0.8, 1.25];
* coverage of the central 50 % and 90 % intervals, all parameters pooled: within ±0.1 of
  nominal; per parameter within ±0.1 plus 3 binomial standard errors of 100 cases;
* flow only: every posterior correlation within ±0.1 of the exact one (the σ-VAE's are printed
  as they come out; its latent need not carry them).
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
import pytorch_lightning as pl
import torch
from torch.utils.data import DataLoader

from r2pvae.calibration import compare_to_exact
from r2pvae.inference import Posterior
from r2pvae.modules import FlowModule, SigmaPerParamVAEModule
from r2pvae.toy import ToyDataset, exact_correlation, unequal_width_problem

SMALL_ENCODER = {"n_blocks": 2, "base_channels": 8, "channel_step": 8, "norm": "none"}
N_TEST, N_SAMPLES = 100, 500


def train_and_compare(module_class, steps: int, batch: int = 128, lr: float = 3e-3,
                      seed: int = 0, **model_kw) -> dict:
    torch.set_num_threads(1)
    problem = unequal_width_problem()
    pl.seed_everything(seed)
    model = module_class((1, *problem.shape), parameter_names=[f"p{i}" for i in range(9)],
                         lr=lr, lr_schedule="cosine", **SMALL_ENCODER, **model_kw)
    trainer = pl.Trainer(max_steps=steps, accelerator="cpu", devices=1, logger=False,
                         enable_checkpointing=False, enable_progress_bar=False,
                         enable_model_summary=False)
    start = time.perf_counter()
    trainer.fit(model, DataLoader(ToyDataset(problem, steps * batch, seed=seed + 1),
                                  batch_size=batch))
    seconds = time.perf_counter() - start
    theta, x = problem.simulate(N_TEST, seed=seed + 2)
    mean, cov = problem.posterior(x)
    samples = Posterior(model).sample(torch.from_numpy(x), N_SAMPLES, seed=seed + 3)
    out = compare_to_exact(samples, theta, mean, cov)
    out["train_seconds"] = seconds
    return out


def _report(name: str, m: dict) -> None:
    iu = np.triu_indices(9, 1)
    strong = np.abs(m["exact_correlation"][iu]) >= 0.5
    print(f"\n{name}: sd ratio {np.round(m['sd_ratio'], 3)}, coverage 50% "
          f"{m['coverage'][0.5]:.3f}, 90% {m['coverage'][0.9]:.3f}, mean error "
          f"{np.round(m['mean_error'], 2)}, SBC p {np.round(m['sbc_p'], 3)}, exact corr "
          f"{np.round(m['exact_correlation'][iu][strong], 2)} -> "
          f"{np.round(m['correlation'][iu][strong], 2)}, max |corr error| "
          f"{m['correlation_error']:.3f}, training {m['train_seconds']:.0f} s")


def _assert_widths_and_coverage(m: dict) -> None:
    assert np.all((m["sd_ratio"] >= 0.8) & (m["sd_ratio"] <= 1.25)), m["sd_ratio"]
    for level in (0.5, 0.9):
        assert abs(m["coverage"][level] - level) <= 0.1
        noise = 3.0 * math.sqrt(level * (1.0 - level) / m["n_cases"])
        per = m["coverage_per_parameter"][level]
        assert np.all(np.abs(per - level) <= 0.1 + noise), (level, per)


def test_unequal_width_toy_design():
    """Exact sds 0.08 … 0.9 (11 ×), four pairs with exact |correlation| ≥ 0.5."""
    p = unequal_width_problem()
    _, cov = p.posterior_u(np.zeros((1, p.A.shape[0])))
    sd = np.sqrt(np.diag(cov))
    np.testing.assert_allclose(sd, np.geomspace(0.08, 0.9, 9), rtol=1e-8)
    rho = np.abs(exact_correlation(p)[np.triu_indices(9, 1)])
    assert np.sum(rho >= 0.5) >= 3 and rho.max() > 0.6


def test_sigma_per_param_vae_widths_match_the_exact_posterior():
    """~20 s on one core: 500 steps of 128 fresh draws."""
    m = train_and_compare(SigmaPerParamVAEModule, steps=500)
    _report("sigma per parameter", m)
    _assert_widths_and_coverage(m)


def test_flow_widths_and_correlations_match_the_exact_posterior():
    """~80 s on one core: 1,200 steps of 128 fresh draws, NSF of 3 transforms (64, 64)."""
    m = train_and_compare(FlowModule, steps=1200, flow_hidden=(64, 64))
    _report("flow", m)
    _assert_widths_and_coverage(m)
    off = ~np.eye(9, dtype=bool)
    assert np.all(np.abs(m["correlation"] - m["exact_correlation"])[off] <= 0.1)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2])
def test_new_estimators_other_seeds(seed):
    """The same bounds with other initialisations and training draws (~2 min per seed)."""
    m = train_and_compare(SigmaPerParamVAEModule, steps=500, seed=seed)
    _report(f"sigma per parameter, seed {seed}", m)
    _assert_widths_and_coverage(m)
    m = train_and_compare(FlowModule, steps=1200, seed=seed, flow_hidden=(64, 64))
    _report(f"flow, seed {seed}", m)
    _assert_widths_and_coverage(m)
    off = ~np.eye(9, dtype=bool)
    assert np.all(np.abs(m["correlation"] - m["exact_correlation"])[off] <= 0.1)
