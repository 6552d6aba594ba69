"""Pre-activation residual blocks shared by the VAE encoder and R2D-Net (BigGAN-style).

Main path: InstanceNorm → SiLU → [resample] → 3×3 conv (changes channels) → InstanceNorm →
SiLU → 3×3 conv; skip path: [resample] → 1×1 conv (identity when channels match). The skip
path carries no normalisation, so the absolute scale of the input (which encodes the physics:
a density or an attenuation) reaches the deeper layers; InstanceNorm alone would remove it.
Down-sampling is 2×2 average pooling (floor on odd sizes), up-sampling 2× nearest neighbour.
"""

from __future__ import annotations

import itertools

import torch
from torch import nn

NORMS = {
    "instance": lambda c: nn.InstanceNorm2d(c, affine=True),  # the paper's choice
    "none": lambda c: nn.Identity(),
}


class ResBlock(nn.Module):
    """Residual block; ``resample``: "down" (avg-pool after), "up" (nearest before), None."""

    def __init__(self, c_in: int, c_out: int, resample: str | None = None,
                 norm: str = "instance"):
        super().__init__()
        if resample not in (None, "down", "up"):
            raise ValueError(f"resample: unknown {resample!r}, expected 'down', 'up' or None")
        if norm not in NORMS:
            raise ValueError(f"norm: unknown {norm!r}, expected one of {tuple(NORMS)}")
        self.resample = resample
        self.norm1 = NORMS[norm](c_in)
        self.conv1 = nn.Conv2d(c_in, c_out, 3, padding=1)
        self.norm2 = NORMS[norm](c_out)
        self.conv2 = nn.Conv2d(c_out, c_out, 3, padding=1)
        self.skip = nn.Identity() if c_in == c_out else nn.Conv2d(c_in, c_out, 1)
        self.act = nn.SiLU()

    def _up(self, x: torch.Tensor) -> torch.Tensor:
        if self.resample != "up":
            return x
        return nn.functional.interpolate(x, scale_factor=2, mode="nearest")

    def _down(self, x: torch.Tensor) -> torch.Tensor:
        return nn.functional.avg_pool2d(x, 2) if self.resample == "down" else x

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        h = self.conv1(self._up(self.act(self.norm1(x))))
        h = self.conv2(self.act(self.norm2(h)))
        return self._down(h + self.skip(self._up(x)))


#: the paper's encoder and U-Net depth (64 × 488 density, 488 × 128 radiographs)
PAPER_DEPTH = 5
#: the smallest side a feature map may keep after the last 2×2 pooling
MIN_POOLED_SIDE = 2


def auto_depth(height: int, width: int, max_depth: int = PAPER_DEPTH) -> int:
    """Depth rule: as many 2×2 poolings as leave both sides ≥ MIN_POOLED_SIDE, at most
    `max_depth`. 64 × 488 (the paper's grid): 5, its paper network; 16 × 122: 3; 8 × 61: 2.

    Raises ValueError naming the shape when not even one pooling fits (a side below 4).
    """
    depth = 0
    while depth < max_depth and min(pooled_size(height, depth + 1),
                                    pooled_size(width, depth + 1)) >= MIN_POOLED_SIDE:
        depth += 1
    if depth == 0:
        raise ValueError(f"input_shape: {height} × {width} is too small for any model: one 2×2 "
                         f"pooling needs both sides ≥ {2 * MIN_POOLED_SIDE}")
    return depth


def resolve_depth(depth: int | str, height: int, width: int) -> int:
    """`depth` as given, or `auto_depth(height, width)` for "auto"; an explicit depth too deep
    for the input raises ValueError naming the shape."""
    if depth == "auto":
        return auto_depth(height, width)
    if isinstance(depth, str) or int(depth) < 1:
        raise ValueError(f"n_blocks: expected a positive integer or 'auto', got {depth!r}")
    if min(pooled_size(height, int(depth)), pooled_size(width, int(depth))) < 1:
        raise ValueError(f"input_shape: {height} × {width} is too small for {depth} 2×2 "
                         f"poolings (use 'auto': {auto_depth(height, width)} fit)")
    return int(depth)


def pooled_size(size: int, n_pool: int) -> int:
    """Spatial size after ``n_pool`` floor-halving 2×2 average pools."""
    for _ in range(n_pool):
        size //= 2
    return size


def mlp(sizes: list[int]) -> nn.Sequential:
    """Linear layers with SiLU between them (none after the last)."""
    layers: list[nn.Module] = []
    for i, (a, b) in enumerate(itertools.pairwise(sizes)):
        layers.append(nn.Linear(a, b))
        if i < len(sizes) - 2:
            layers.append(nn.SiLU())
    return nn.Sequential(*layers)
