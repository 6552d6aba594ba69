"""The per-parameter estimators' pieces: losses by hand, the flow's normalisation, sampling.

The calibration against an exact posterior is in test_toy_unequal.py.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from r2pvae.inference import Posterior
from r2pvae.losses import gaussian_nll, heteroscedastic_vae_loss, sigma_vae_loss
from r2pvae.models.flow import ConditionalFlow
from r2pvae.modules import FlowModule, SigmaPerParamVAEModule, VAEModule

LOG_2PI = math.log(2.0 * math.pi)


def test_gaussian_nll_by_hand():
    theta = torch.tensor([[1.0, -2.0]])
    mean = torch.tensor([[0.5, 0.0]])
    log_sigma = torch.tensor([[math.log(2.0), 0.0]])
    # (log 2 + 0.5²/(2·4) + ½ log 2π) + (0 + 2²/2 + ½ log 2π)
    hand = math.log(2.0) + 0.25 / 8.0 + 2.0 + LOG_2PI
    assert gaussian_nll(theta, mean, log_sigma).item() == pytest.approx(hand, rel=1e-6)
    normal = torch.distributions.Normal(mean, log_sigma.exp())
    assert gaussian_nll(theta, mean, log_sigma).item() == pytest.approx(
        -normal.log_prob(theta).sum().item(), rel=1e-6)


def test_heteroscedastic_loss_with_one_shared_sigma_is_the_paper_loss():
    """All decoder log σ = the paper's log σ*: the same loss up to the constant D/2 log 2π."""
    g = torch.Generator().manual_seed(0)
    theta, theta_hat = torch.randn(16, 9, generator=g), torch.randn(16, 9, generator=g)
    mu, log_sigma = torch.randn(16, 4, generator=g), -torch.rand(16, 4, generator=g)
    paper = sigma_vae_loss(theta, theta_hat, mu, log_sigma)
    shared = paper.log_sigma_star.expand(16, 9)
    ours = heteroscedastic_vae_loss(theta, theta_hat, shared, mu, log_sigma)
    assert ours.loss.item() == pytest.approx(paper.loss.item() + 4.5 * LOG_2PI, rel=1e-5)
    assert ours.kl.item() == pytest.approx(paper.kl.item(), rel=1e-6)


def test_heteroscedastic_loss_is_minimised_by_the_per_parameter_mse():
    """Over a constant log σ_d per parameter, the NLL is smallest at σ_d² = MSE_d."""
    g = torch.Generator().manual_seed(1)
    err = torch.randn(256, 3, generator=g) * torch.tensor([0.1, 1.0, 3.0])
    log_sigma = (0.5 * err.square().mean(0).log()).requires_grad_(True)
    nll = gaussian_nll(err, torch.zeros_like(err), log_sigma.expand(256, 3)).mean()
    (grad,) = torch.autograd.grad(nll, log_sigma)
    np.testing.assert_allclose(grad.numpy(), 0.0, atol=1e-5)


def test_flow_log_prob_is_normalised():
    """∫ q(θ | x) dθ = 1 for a two-parameter flow at random initialisation (grid sum)."""
    torch.manual_seed(0)
    net = ConditionalFlow((1, 8, 8), n_params=2, n_blocks=1, base_channels=2, channel_step=2,
                          hidden=8, norm="none", transforms=2, flow_hidden=(16,))
    with torch.no_grad():
        for p in net.flow.parameters():
            p.add_(0.3 * torch.randn_like(p))  # move away from the near-identity start
        x = torch.randn(2, 1, 8, 8)
        axis = torch.linspace(-8.0, 8.0, 321, dtype=torch.float64)
        grid = torch.stack(torch.meshgrid(axis, axis, indexing="ij"), -1).reshape(-1, 2)
        cell = float(axis[1] - axis[0]) ** 2
        for b in range(2):
            xb = x[b:b + 1].expand(grid.shape[0], -1, -1, -1)
            mass = net.log_prob(xb, grid.float()).double().exp().sum().item() * cell
            assert mass == pytest.approx(1.0, abs=5e-3)


def _tiny(module_class, **kw):
    torch.manual_seed(0)
    m = module_class((1, 8, 8), parameter_names=["a", "b", "c"], n_blocks=1, base_channels=2,
                     channel_step=2, hidden=16, **kw)
    m.stats.update(torch.tensor([[1.0, 10.0, -5.0], [3.0, 30.0, -1.0]], dtype=torch.float64))
    if isinstance(m, VAEModule):
        m.sigma_star_sq.fill_(0.25)
    return m


@pytest.mark.parametrize(("module_class", "kw"), [
    (VAEModule, {"latent_dim": 4, "encoder_hidden": 16}),
    (SigmaPerParamVAEModule, {"latent_dim": 4, "encoder_hidden": 16}),
    (FlowModule, {"flow_hidden": (8,)}),
])
def test_posterior_samples_do_not_depend_on_batching(module_class, kw):
    post = Posterior(_tiny(module_class, **kw))
    x = torch.randn(3, 1, 8, 8)
    whole = post.sample(x, 40, seed=5)
    one_by_one = post.sample(x, 40, seed=5, batch_size=1)
    # float32 networks: batching changes the summation order, hence the last bits
    np.testing.assert_allclose(whole, one_by_one, rtol=1e-4, atol=1e-4 * np.abs(whole).max())
    assert whole.shape == (3, 40, 3) and whole.dtype == np.float64
    assert post.kind == getattr(module_class, "ESTIMATOR", "sigma_vae")


def test_paper_vae_samples_use_the_same_draws_as_before():
    """The paper σ-VAE's samples: z = the first K of each input's stream, ε the rest."""
    m = _tiny(VAEModule, latent_dim=4, encoder_hidden=16)
    x = torch.randn(2, 1, 8, 8)
    draws = torch.stack([torch.randn(30, 4 + 3, generator=torch.Generator().manual_seed(7 + i))
                         for i in range(2)])
    expected = m.sample(x, 30, z=draws[..., :4], eps=draws[..., 4:]).numpy()
    np.testing.assert_allclose(Posterior(m).sample(x, 30, seed=7), expected, rtol=1e-6)


def test_sigma_per_param_without_decoder_noise_gives_decoder_means():
    m = _tiny(SigmaPerParamVAEModule, latent_dim=4, encoder_hidden=16)
    x = torch.randn(2, 1, 8, 8)
    noisy = Posterior(m).sample(x, 200, seed=1)
    means = Posterior(m, decoder_noise=False).sample(x, 200, seed=1)
    assert np.all(means.std(1) < noisy.std(1))
