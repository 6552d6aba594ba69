"""What the per-parameter estimators' LightningModules share: z-scoring, steps, AdamW.

The paper's :class:`~r2pvae.modules.vae_module.VAEModule` keeps its own code (unchanged); the
per-parameter σ-VAE and the flow derive from :class:`EstimatorModule`, which

* z-scores θ with :class:`RunningStats` updated by training batches only, frozen at fit end;
* runs ``_loss(batch, stage)`` (the subclass's) in training, validation and test;
* writes ``checkpoint["r2pvae_estimator"] = ESTIMATOR`` so that
  :meth:`r2pvae.inference.Posterior.from_checkpoint` knows which class to load;
* samples through ``net_sample(x, noise)`` with ``noise`` (B, n, noise_dim) standard normal
  draws, returned in physical units.
"""

from __future__ import annotations

from collections.abc import Sequence

import pytorch_lightning as pl
import torch

from r2pvae.welford import RunningStats

LR_SCHEDULES = ("constant", "cosine")


class EstimatorModule(pl.LightningModule):
    """Base of the per-parameter σ-VAE and flow modules (see module docstring)."""

    ESTIMATOR = ""  # the checkpoint's estimator kind, set by each subclass

    def _setup(self, parameter_names: Sequence[str], lr_schedule: str) -> None:
        if lr_schedule not in LR_SCHEDULES:
            raise ValueError(f"lr_schedule: unknown {lr_schedule!r}, expected constant | cosine")
        self.parameter_names = tuple(parameter_names)
        self.stats = RunningStats(len(self.parameter_names))

    @property
    def noise_dim(self) -> int:
        """Standard normal draws per posterior sample."""
        raise NotImplementedError

    def _loss(self, batch: dict, stage: str) -> torch.Tensor:
        raise NotImplementedError

    def net_sample(self, x: torch.Tensor, noise: torch.Tensor, decoder_noise: bool
                   ) -> torch.Tensor:
        """Samples (B, n, D) z-scored from draws ``noise`` (B, n, noise_dim)."""
        raise NotImplementedError

    def _log_parts(self, stage: str, n: int, **parts: torch.Tensor) -> None:
        for name, value in parts.items():
            self.log(f"{stage}_{name}", value, prog_bar=name == "loss", batch_size=n,
                     sync_dist=stage != "train")

    def training_step(self, batch: dict, batch_idx: int) -> torch.Tensor:
        if not bool(self.stats.frozen):
            self.stats.update(batch["theta"])
        return self._loss(batch, "train")

    def validation_step(self, batch: dict, batch_idx: int) -> torch.Tensor | None:
        if float(self.stats.count) == 0.0:  # the sanity check runs before any training batch
            return None
        return self._loss(batch, "val")

    def test_step(self, batch: dict, batch_idx: int) -> torch.Tensor:
        return self._loss(batch, "test")

    def predict_step(self, batch: dict, batch_idx: int) -> torch.Tensor:
        """1,000 posterior samples per input in physical units, (B, 1000, D) float64."""
        return self.sample(batch["x"], 1000)

    def on_fit_end(self) -> None:
        self.stats.freeze()

    def on_save_checkpoint(self, checkpoint: dict) -> None:
        checkpoint["r2pvae_estimator"] = self.ESTIMATOR

    @torch.no_grad()
    def sample(self, x: torch.Tensor, n: int, generator: torch.Generator | None = None,
               noise: torch.Tensor | None = None, decoder_noise: bool = True) -> torch.Tensor:
        """n posterior samples per input in physical units, (B, n, D) float64.

        ``noise`` (B, n, noise_dim) overrides the standard normal draws from ``generator``.
        """
        shape = (x.shape[0], n, self.noise_dim)
        if noise is None:
            noise = torch.randn(shape, generator=generator, device=x.device, dtype=x.dtype)
        elif tuple(noise.shape) != shape:
            raise ValueError(f"sample: noise has shape {tuple(noise.shape)}, expected {shape}")
        return self.stats.denormalize(self.net_sample(x, noise.to(x.dtype), decoder_noise))

    def configure_optimizers(self):
        opt = torch.optim.AdamW(self.parameters(), lr=self.hparams.lr,
                                weight_decay=self.hparams.weight_decay)
        if self.hparams.lr_schedule == "constant":
            return opt
        total = int(self.trainer.estimated_stepping_batches)
        sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, T_max=max(total, 1))
        return {"optimizer": opt, "lr_scheduler": {"scheduler": sched, "interval": "step"}}
