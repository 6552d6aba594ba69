"""Image embedding of the per-parameter estimators: the σ-VAE's convolutional encoder.

image (C, H, W) → ``n_blocks`` ResBlock("down") (base_channels + channel_step · i channels) →
flatten → MLP (hidden, hidden) = features h, the same layout as the paper network's
``ConditionalVAE.conv`` and ``image_mlp`` (which keeps its own attributes, so its checkpoints
are unchanged).
"""

from __future__ import annotations

import itertools

import torch
from torch import nn

from r2pvae.models.blocks import ResBlock, mlp, pooled_size, resolve_depth


class ImageEmbedding(nn.Module):
    """Normalised images (B, C, H, W) → features h (B, hidden)."""

    def __init__(self, input_shape: tuple[int, int, int], n_blocks: int | str = 5,
                 base_channels: int = 8, channel_step: int = 8, hidden: int = 256,
                 norm: str = "instance"):
        super().__init__()
        c, h, w = input_shape
        self.n_blocks = resolve_depth(n_blocks, h, w)
        chans = [c] + [base_channels + channel_step * i for i in range(self.n_blocks)]
        self.conv = nn.Sequential(*[ResBlock(a, b, "down", norm)
                                    for a, b in itertools.pairwise(chans)])
        self.flat_size = chans[-1] * pooled_size(h, self.n_blocks) * pooled_size(w, self.n_blocks)
        self.mlp = mlp([self.flat_size, hidden, hidden])
        self.out_features = hidden

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.mlp(self.conv(x).flatten(1))
