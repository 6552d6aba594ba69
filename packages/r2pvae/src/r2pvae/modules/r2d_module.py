"""LightningModule of R2D-Net: MSE on the normalised aluminium densities, AdamW."""

from __future__ import annotations

import pytorch_lightning as pl
import torch

from r2pvae.data.normalization import denormalize_density
from r2pvae.models.blocks import resolve_depth
from r2pvae.models.unet import R2DNet


class R2DModule(pl.LightningModule):
    """Radiographs (C, nz, 2 nr) → aluminium partial densities (C, nz, nr).

    Args:
        input_shape: (channels, height, width) of the input (linked from the data by the CLI);
            the output has the same channels (one density per radiograph).
        levels, base_channels, channel_step: U-Net sizes (paper: 5, 64, 64); ``levels="auto"``
            follows the input (`r2pvae.models.blocks.auto_depth`), stored resolved.
        lr, weight_decay: AdamW settings (paper: lr 1e-4, batch 32).
        lr_schedule: ``constant`` (the paper) or ``cosine`` (decay to 0 over the trainer's
            total steps, for fixed-length runs), as the σ-VAE's.
    """

    def __init__(self, input_shape: tuple[int, int, int], levels: int | str = 5,
                 base_channels: int = 64, channel_step: int = 64, lr: float = 1.0e-4,
                 weight_decay: float = 1.0e-2, lr_schedule: str = "constant"):
        super().__init__()
        if lr_schedule not in ("constant", "cosine"):
            raise ValueError(f"lr_schedule: unknown {lr_schedule!r}, expected constant | cosine")
        self.save_hyperparameters()
        levels = resolve_depth(levels, int(input_shape[1]), int(input_shape[2]))
        self.hparams.levels = levels
        c = int(input_shape[0])
        self.net = R2DNet(c, c, levels, base_channels, channel_step, fold=True)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Normalised density prediction (density / DENSITY_SCALE)."""
        return self.net(x)

    def _loss(self, batch: dict, stage: str) -> torch.Tensor:
        loss = torch.nn.functional.mse_loss(self.net(batch["x"]), batch["y"])
        self.log(f"{stage}_loss", loss, prog_bar=True, batch_size=batch["x"].shape[0],
                 sync_dist=stage != "train")
        return loss

    def training_step(self, batch: dict, batch_idx: int) -> torch.Tensor:
        return self._loss(batch, "train")

    def validation_step(self, batch: dict, batch_idx: int) -> torch.Tensor:
        return self._loss(batch, "val")

    def test_step(self, batch: dict, batch_idx: int) -> torch.Tensor:
        return self._loss(batch, "test")

    def predict_step(self, batch: dict, batch_idx: int) -> torch.Tensor:
        """Density in g/cm³."""
        return denormalize_density(self.net(batch["x"]))

    def configure_optimizers(self):
        opt = torch.optim.AdamW(self.parameters(), lr=self.hparams.lr,
                                weight_decay=self.hparams.weight_decay)
        if self.hparams.get("lr_schedule", "constant") == "constant":
            return opt
        total = int(self.trainer.estimated_stepping_batches)
        sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, T_max=max(total, 1))
        return {"optimizer": opt, "lr_scheduler": {"scheduler": sched, "interval": "step"}}
