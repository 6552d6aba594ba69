"""σ-VAE objective (Rybkin et al. 2021, "optimal σ" variant) as the paper's appendix B uses it.

Per sample i, with D parameters (z-scored) and a latent of size K::

    L_i = D log σ* + D / (2 σ*²) · MSE_i + KL_i,      MSE_i = mean_d (θ_id - θ̂_id)²
    KL_i = ½ Σ_k (μ_ik² + σ_ik² - 1 - 2 log σ_ik)
    σ*² = mean_i MSE_i                                 (the batch MSE, not a learned parameter)

and the loss is the batch mean of L_i. Both log σ_ik and log σ* go through
``softclip(·, -4)``, a soft lower bound e^{-4} on σ. σ* is *not* detached, as in the reference
σ-VAE code: the loss is then the exact function of θ̂ that is minimised. Where the clip is
inactive (log σ* ≫ -4) the choice does not matter — the derivative of D log σ + D MSE/(2σ²)
with respect to σ vanishes at σ² = MSE (envelope theorem), so both give the same gradient (the
softclip offset δ ≈ e^{-(log σ* + 4)} makes them differ by a relative ≈ 2δ). Near the floor,
the attached σ* also carries the gradient of the clipped D log σ* term, so the MSE keeps being
pushed down consistently with the value being reported.

The per-parameter σ-VAE (:func:`heteroscedastic_vae_loss`) replaces D log σ* + D/(2σ*²)·MSE_i by
the Gaussian negative log-likelihood with the decoder's own σ_d(h, z) for each parameter.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import torch

LOG_SIGMA_MIN = -4.0


def softclip(x: torch.Tensor, minimum: float) -> torch.Tensor:
    """softclip_m(x) = m + log(1 + e^{x - m}): ≈ x for x ≫ m, ≥ m always, smooth."""
    return minimum + torch.nn.functional.softplus(x - minimum)


class SigmaVAELoss(NamedTuple):
    """The batch loss and its parts (all scalars): loss = D log σ* + D/(2σ*²) MSE + KL."""

    loss: torch.Tensor
    mse: torch.Tensor
    kl: torch.Tensor
    log_sigma_star: torch.Tensor


def kl_standard_normal(mu: torch.Tensor, log_sigma: torch.Tensor) -> torch.Tensor:
    """KL(N(μ, σ²) ‖ N(0, I)) per sample, summed over the last (latent) dimension."""
    return 0.5 * (mu.square() + torch.exp(2.0 * log_sigma) - 1.0 - 2.0 * log_sigma).sum(-1)


def sigma_vae_loss(theta: torch.Tensor, theta_hat: torch.Tensor, mu: torch.Tensor,
                   log_sigma: torch.Tensor, log_sigma_min: float = LOG_SIGMA_MIN) -> SigmaVAELoss:
    """σ-VAE loss of a batch.

    Args:
        theta, theta_hat: (B, D) z-scored true and reconstructed parameters.
        mu, log_sigma: (B, K) encoder outputs; ``log_sigma`` is already softclipped.
        log_sigma_min: the softclip minimum applied to log σ*.
    """
    d = theta.shape[-1]
    mse_i = (theta - theta_hat).square().mean(-1)
    mse = mse_i.mean()
    log_sigma_star = softclip(0.5 * torch.log(mse), log_sigma_min)
    kl_i = kl_standard_normal(mu, log_sigma)
    loss_i = d * log_sigma_star + d / 2.0 * mse_i * torch.exp(-2.0 * log_sigma_star) + kl_i
    return SigmaVAELoss(loss_i.mean(), mse, kl_i.mean(), log_sigma_star)


def gaussian_nll(theta: torch.Tensor, mean: torch.Tensor, log_sigma: torch.Tensor
                 ) -> torch.Tensor:
    """−log N(θ; mean, diag σ²) per sample (nats), summed over the last dimension:
    Σ_d [log σ_d + (θ_d − mean_d)² / (2 σ_d²) + ½ log 2π]."""
    z2 = (theta - mean).square() * torch.exp(-2.0 * log_sigma)
    return (log_sigma + 0.5 * z2 + 0.5 * math.log(2.0 * math.pi)).sum(-1)


class HeteroscedasticVAELoss(NamedTuple):
    """The batch loss and its parts (scalars): loss = NLL + KL (the negative ELBO, nats);
    ``mse`` and ``mean_log_sigma`` (decoder log σ over batch and parameters) for logging."""

    loss: torch.Tensor
    nll: torch.Tensor
    kl: torch.Tensor
    mse: torch.Tensor
    mean_log_sigma: torch.Tensor


def heteroscedastic_vae_loss(theta: torch.Tensor, mean: torch.Tensor, log_sigma_dec: torch.Tensor,
                             mu: torch.Tensor, log_sigma: torch.Tensor) -> HeteroscedasticVAELoss:
    """Negative ELBO of the per-parameter σ-VAE, batch mean of
    ``gaussian_nll(θ, mean, log σ_dec) + KL``.

    Args:
        theta, mean, log_sigma_dec: (B, D) z-scored truth, decoder mean and (softclipped)
            decoder log σ. mu, log_sigma: (B, K) encoder outputs (softclipped log σ).

    With every log σ_dec equal to one shared log σ the NLL part is the paper's
    D log σ + D/(2σ²) · MSE_i plus a constant, and its minimum over σ is the paper's σ*.
    """
    nll_i = gaussian_nll(theta, mean, log_sigma_dec)
    kl_i = kl_standard_normal(mu, log_sigma)
    return HeteroscedasticVAELoss((nll_i + kl_i).mean(), nll_i.mean(), kl_i.mean(),
                                  (theta - mean).square().mean().detach(),
                                  log_sigma_dec.mean().detach())
