"""Conditional normalising flow over the z-scored parameters (zuko NSF or MAF).

q(θ | image) = a flow of ``transforms`` masked autoregressive transforms (rational-quadratic
splines, ``nsf``, or affine, ``maf``) on a standard normal base, conditioned on the image
features h of :class:`~r2pvae.models.embedding.ImageEmbedding` (the σ-VAE's encoder). It is a
full joint density, so correlations and non-Gaussian shapes are learnt, and it is normalised
by construction (log q is exact, no ELBO). The splines act on [-5, 5] (identity outside):
z-scored parameters keep well inside.
"""

from __future__ import annotations

from collections.abc import Sequence

import torch
import zuko
from torch import nn

from r2pvae.models.embedding import ImageEmbedding

FLOWS = {"nsf": zuko.flows.NSF, "maf": zuko.flows.MAF}


class ConditionalFlow(nn.Module):
    """Images → normalised density and samples of ``n_params`` z-scored parameters."""

    def __init__(self, input_shape: tuple[int, int, int], n_params: int = 9,
                 n_blocks: int | str = 5, base_channels: int = 8, channel_step: int = 8,
                 hidden: int = 256, norm: str = "instance", flow: str = "nsf",
                 transforms: int = 3, flow_hidden: Sequence[int] = (128, 128), bins: int = 8):
        super().__init__()
        if flow not in FLOWS:
            raise ValueError(f"flow: unknown {flow!r}, expected one of {tuple(FLOWS)}")
        self.embed = ImageEmbedding(input_shape, n_blocks, base_channels, channel_step, hidden,
                                    norm)
        kw = {"bins": bins} if flow == "nsf" else {}
        self.flow = FLOWS[flow](n_params, context=hidden, transforms=transforms,
                                hidden_features=tuple(flow_hidden), **kw)
        self.input_shape, self.n_params = tuple(input_shape), n_params

    def log_prob(self, x: torch.Tensor, theta: torch.Tensor) -> torch.Tensor:
        """log q(θ | x) (B,) in nats, for z-scored θ (B, n_params)."""
        return self.flow(self.embed(x)).log_prob(theta)

    @torch.no_grad()
    def sample(self, x: torch.Tensor, eps: torch.Tensor) -> torch.Tensor:
        """Posterior samples (B, n, n_params), z-scored: the flow's inverse applied to base
        draws ``eps`` (B, n, n_params) ~ N(0, I)."""
        dist = self.flow(self.embed(x)[:, None, :])  # batch shape (B, 1): broadcasts over n
        return dist.transform.inv(eps)
