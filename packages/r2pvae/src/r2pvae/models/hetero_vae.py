"""Conditional σ-VAE whose decoder predicts a σ per parameter (heteroscedastic decoder).

The paper's network (:mod:`r2pvae.models.vae`) with one change: the decoder [h, z] → 256 →
2 D outputs a mean and a log σ for each of the D z-scored parameters, so the predictive
distribution is N(mean(h, z), diag σ(h, z)²) instead of N(decoder(h, z), σ*² I) with one σ*
for all. log σ goes through ``softclip(·, log_sigma_min)`` as the paper's σ* does.
"""

from __future__ import annotations

import torch
from torch import nn

from r2pvae.losses import LOG_SIGMA_MIN, softclip
from r2pvae.models.blocks import mlp
from r2pvae.models.embedding import ImageEmbedding


class HeteroscedasticVAE(nn.Module):
    """Images → posterior over ``n_params`` z-scored parameters (see module docstring)."""

    def __init__(self, input_shape: tuple[int, int, int], n_params: int = 9, latent_dim: int = 64,
                 n_blocks: int | str = 5, base_channels: int = 8, channel_step: int = 8,
                 hidden: int = 256, encoder_hidden: int = 256, norm: str = "instance",
                 log_sigma_min: float = LOG_SIGMA_MIN):
        super().__init__()
        self.embed = ImageEmbedding(input_shape, n_blocks, base_channels, channel_step, hidden,
                                    norm)
        self.encoder = mlp([hidden + n_params, encoder_hidden, 2 * latent_dim])
        self.decoder = mlp([hidden + latent_dim, hidden, 2 * n_params])
        self.input_shape, self.n_params, self.latent_dim = tuple(input_shape), n_params, latent_dim
        self.log_sigma_min = log_sigma_min

    def encode(self, h: torch.Tensor, theta: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """μ and softclipped log σ of q(z | image, θ), each (B, latent)."""
        mu, log_sigma = self.encoder(torch.cat([h, theta], -1)).chunk(2, -1)
        return mu, softclip(log_sigma, LOG_SIGMA_MIN)

    def decode(self, h: torch.Tensor, z: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Mean and softclipped log σ of θ (z-scored), each (..., n_params)."""
        return self._split(self.decoder(torch.cat([h, z], -1)))

    def _split(self, out: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        mean, log_sigma = out.chunk(2, -1)
        return mean, softclip(log_sigma, self.log_sigma_min)

    def forward(self, x: torch.Tensor, theta: torch.Tensor
                ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
        """Training pass: (mean, log σ of θ, μ, log σ of z), one reparameterised z per sample."""
        h = self.embed(x)
        mu, log_sigma = self.encode(h, theta)
        z = mu + torch.exp(log_sigma) * torch.randn_like(mu)
        return (*self.decode(h, z), mu, log_sigma)

    @torch.no_grad()
    def sample(self, x: torch.Tensor, z: torch.Tensor, eps: torch.Tensor | None = None
               ) -> torch.Tensor:
        """Posterior samples (B, n, n_params), z-scored, for latents z (B, n, latent).

        θ = mean(h, z) + σ(h, z) ⊙ ε for standard normal ``eps`` (B, n, n_params); the decoder
        means alone when ``eps`` is None. The image part of the decoder's first layer is
        computed once per input, not once per sample.
        """
        h = self.embed(x)
        first, rest = self.decoder[0], self.decoder[1:]
        a = h @ first.weight[:, :h.shape[-1]].T + first.bias
        mean, log_sigma = self._split(rest(a[:, None, :] + z @ first.weight[:, h.shape[-1]:].T))
        return mean if eps is None else mean + torch.exp(log_sigma) * eps
