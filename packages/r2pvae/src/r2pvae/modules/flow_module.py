"""LightningModule of the conditional normalising flow (zuko NSF / MAF)."""

from __future__ import annotations

from collections.abc import Sequence

import torch

from r2pvae.models.blocks import resolve_depth
from r2pvae.models.flow import ConditionalFlow
from r2pvae.modules.estimator import EstimatorModule
from r2pvae.parameters import PARAMETER_NAMES


class FlowModule(EstimatorModule):
    """Maximum-likelihood training of :class:`ConditionalFlow`: loss = −mean log q(θ | x)
    over the batch (z-scored θ, nats).

    Args:
        input_shape, parameter_names, lr, weight_decay, n_blocks, base_channels,
            channel_step, hidden, norm, lr_schedule: as :class:`VAEModule`'s (the image
            embedding is the σ-VAE's encoder, ``hidden`` its feature size).
        flow: ``nsf`` (rational-quadratic spline transforms, default) or ``maf`` (affine).
        transforms: number of autoregressive transforms. flow_hidden: hidden sizes of each
            transform's masked MLP. bins: spline bins (``nsf`` only).
    """

    ESTIMATOR = "flow"

    def __init__(self, input_shape: tuple[int, int, int],
                 parameter_names: tuple[str, ...] = PARAMETER_NAMES, lr: float = 1.0e-4,
                 weight_decay: float = 1.0e-2, n_blocks: int | str = 5, base_channels: int = 8,
                 channel_step: int = 8, hidden: int = 256, norm: str = "instance",
                 flow: str = "nsf", transforms: int = 3, flow_hidden: Sequence[int] = (128, 128),
                 bins: int = 8, lr_schedule: str = "constant"):
        super().__init__()
        self._setup(parameter_names, lr_schedule)
        self.save_hyperparameters()
        n_blocks = resolve_depth(n_blocks, int(input_shape[1]), int(input_shape[2]))
        self.hparams.n_blocks = n_blocks  # the checkpoint states the depth that was built
        self.net = ConditionalFlow(tuple(input_shape), len(self.parameter_names), n_blocks,
                                   base_channels, channel_step, hidden, norm, flow, transforms,
                                   flow_hidden, bins)

    @property
    def noise_dim(self) -> int:
        return self.net.n_params

    def _loss(self, batch: dict, stage: str) -> torch.Tensor:
        theta = self.stats.normalize(batch["theta"]).to(batch["x"].dtype)
        loss = -self.net.log_prob(batch["x"], theta).mean()
        self._log_parts(stage, theta.shape[0], loss=loss)
        return loss

    def net_sample(self, x: torch.Tensor, noise: torch.Tensor, decoder_noise: bool
                   ) -> torch.Tensor:
        """The flow's samples; ``decoder_noise`` has no meaning for a flow and is ignored."""
        return self.net.sample(x, noise)
