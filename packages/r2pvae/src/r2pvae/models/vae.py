"""Conditional σ-VAE network of the paper's appendix B (D2P-VAE / R2P-VAE).

image (C, H, W) → five ResBlock("down") (8, 16, 24, 32, 40 channels) → flatten
(40 · ⌊H/32⌋ · ⌊W/32⌋, derived from the input shape); with ``n_blocks="auto"`` the number of
blocks follows the input (`blocks.auto_depth`: five at the paper's 64 × 488, fewer on coarser
grids) → MLP (256, 256) = image features h.
Parameter encoder (training only): [h, θ] (256 + 9 = 265) → 256 → 128 = [μ, log σ] of a 64-d
latent, log σ ← softclip(log σ, -4). Decoder: [h, z] (256 + 64 = 320) → 256 → 9 (θ̂,
z-scored). Posterior samples: z ~ N(0, I) through the decoder.
"""

from __future__ import annotations

import itertools

import torch
from torch import nn

from r2pvae.losses import LOG_SIGMA_MIN, softclip
from r2pvae.models.blocks import ResBlock, mlp, pooled_size, resolve_depth


class ConditionalVAE(nn.Module):
    """Images → posterior over ``n_params`` z-scored parameters (see module docstring)."""

    def __init__(self, input_shape: tuple[int, int, int], n_params: int = 9, latent_dim: int = 64,
                 n_blocks: int | str = 5, base_channels: int = 8, channel_step: int = 8,
                 hidden: int = 256, encoder_hidden: int = 256, norm: str = "instance"):
        super().__init__()
        c, h, w = input_shape
        n_blocks = resolve_depth(n_blocks, h, w)
        self.n_blocks = n_blocks
        chans = [c] + [base_channels + channel_step * i for i in range(n_blocks)]
        self.conv = nn.Sequential(*[ResBlock(a, b, "down", norm)
                                    for a, b in itertools.pairwise(chans)])
        self.flat_size = chans[-1] * pooled_size(h, n_blocks) * pooled_size(w, n_blocks)
        self.image_mlp = mlp([self.flat_size, hidden, hidden])
        self.encoder = mlp([hidden + n_params, encoder_hidden, 2 * latent_dim])
        self.decoder = mlp([hidden + latent_dim, hidden, n_params])
        self.input_shape, self.n_params, self.latent_dim = tuple(input_shape), n_params, latent_dim

    def features(self, x: torch.Tensor) -> torch.Tensor:
        """Image features h, (B, hidden)."""
        return self.image_mlp(self.conv(x).flatten(1))

    def encode(self, h: torch.Tensor, theta: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """μ and softclipped log σ of q(z | image, θ), each (B, latent)."""
        mu, log_sigma = self.encoder(torch.cat([h, theta], -1)).chunk(2, -1)
        return mu, softclip(log_sigma, LOG_SIGMA_MIN)

    def decode(self, h: torch.Tensor, z: torch.Tensor) -> torch.Tensor:
        """θ̂ (z-scored) for features h (..., hidden) and latents z (..., latent)."""
        return self.decoder(torch.cat([h, z], -1))

    def forward(self, x: torch.Tensor, theta: torch.Tensor
                ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Training pass: (θ̂, μ, log σ) with one reparameterised latent per sample."""
        h = self.features(x)
        mu, log_sigma = self.encode(h, theta)
        z = mu + torch.exp(log_sigma) * torch.randn_like(mu)
        return self.decode(h, z), mu, log_sigma

    @torch.no_grad()
    def sample(self, x: torch.Tensor, n: int, generator: torch.Generator | None = None,
               z: torch.Tensor | None = None, noise_std: float = 0.0,
               eps: torch.Tensor | None = None) -> torch.Tensor:
        """n posterior samples per input, z-scored, (B, n, n_params).

        θ = decoder(h, z) + noise_std · ε with z ~ N(0, I) and ε ~ N(0, I): the σ-VAE's
        predictive distribution N(decoder(h, z), σ² I) when noise_std = σ*, the decoder means
        alone when 0. ``z`` (B, n, latent) and ``eps`` (B, n, n_params) override the draws from
        ``generator``. The decoder's first layer is split into its image and latent parts so the
        image part is computed once per input, not once per sample.
        """
        h = self.features(x)
        shape = (x.shape[0], n)
        z = self._draw(z, (*shape, self.latent_dim), generator, h)
        first, rest = self.decoder[0], self.decoder[1:]
        hidden_dim = h.shape[-1]
        a = h @ first.weight[:, :hidden_dim].T + first.bias
        theta = rest(a[:, None, :] + z @ first.weight[:, hidden_dim:].T)
        if noise_std > 0.0:
            theta = theta + noise_std * self._draw(eps, (*shape, self.n_params), generator, h)
        return theta

    @staticmethod
    def _draw(given: torch.Tensor | None, shape: tuple[int, ...],
              generator: torch.Generator | None, like: torch.Tensor) -> torch.Tensor:
        if given is None:
            return torch.randn(shape, generator=generator, device=like.device, dtype=like.dtype)
        if tuple(given.shape) != shape:
            raise ValueError(f"sample: drawn array has shape {tuple(given.shape)}, "
                             f"expected {shape}")
        return given
