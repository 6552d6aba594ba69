"""LightningModule of the D2P/R2P σ-VAE: z-scoring, σ-VAE loss, AdamW."""

from __future__ import annotations

import pytorch_lightning as pl
import torch
import torch.distributed as dist

from r2pvae.losses import LOG_SIGMA_MIN, sigma_vae_loss
from r2pvae.models.blocks import resolve_depth
from r2pvae.models.vae import ConditionalVAE
from r2pvae.parameters import PARAMETER_NAMES
from r2pvae.welford import RunningStats


class VAEModule(pl.LightningModule):
    """σ-VAE training of :class:`ConditionalVAE`.

    Parameters are z-scored with :class:`RunningStats`, updated by training batches only (and
    merged across DDP ranks); validation, test and inference use the statistics as they stand,
    and ``on_fit_end`` freezes them. The statistics are buffers, so checkpoints carry them.

    Args:
        input_shape: (channels, height, width) of an input image (the CLI links it from data).
        parameter_names: names of the inferred parameters, in the dataset's order.
        latent_dim: latent size (64). lr, weight_decay: AdamW settings (paper: lr 1e-4).
        n_blocks, base_channels, channel_step, hidden, encoder_hidden: network sizes (paper:
            5, 8, 8, 256, 256). ``n_blocks="auto"`` (the shipped configs) follows the input
            (`r2pvae.models.blocks.auto_depth`: 5 at 64 × 488); the checkpoint's hyperparameters
            hold the depth it resolved to.
        log_sigma_min: softclip minimum of log σ and log σ* (-4).
        norm: normalisation in the conv blocks, ``instance`` (the paper) or ``none``.
        sigma_momentum: weight of each training batch in the moving average of σ*² that
            posterior sampling uses as the decoder's noise (see :meth:`sample`).
        lr_schedule: ``constant`` (the paper) or ``cosine`` (decay to 0 over the trainer's
            total steps, for fixed-length runs).
    """

    def __init__(self, input_shape: tuple[int, int, int],
                 parameter_names: tuple[str, ...] = PARAMETER_NAMES, latent_dim: int = 64,
                 lr: float = 1.0e-4, weight_decay: float = 1.0e-2, n_blocks: int | str = 5,
                 base_channels: int = 8, channel_step: int = 8, hidden: int = 256,
                 encoder_hidden: int = 256, log_sigma_min: float = LOG_SIGMA_MIN,
                 norm: str = "instance", sigma_momentum: float = 0.01,
                 lr_schedule: str = "constant"):
        super().__init__()
        if lr_schedule not in ("constant", "cosine"):
            raise ValueError(f"lr_schedule: unknown {lr_schedule!r}, expected constant | cosine")
        self.save_hyperparameters()
        n_blocks = resolve_depth(n_blocks, int(input_shape[1]), int(input_shape[2]))
        self.hparams.n_blocks = n_blocks  # the checkpoint states the depth that was built
        self.parameter_names = tuple(parameter_names)
        self.net = ConditionalVAE(tuple(input_shape), len(self.parameter_names), latent_dim,
                                  n_blocks, base_channels, channel_step, hidden, encoder_hidden,
                                  norm)
        self.stats = RunningStats(len(self.parameter_names))
        # σ*² of the decoder likelihood N(θ̂, σ*² I), z-scored units; NaN until trained
        self.register_buffer("sigma_star_sq", torch.tensor(float("nan"), dtype=torch.float64))

    def _loss(self, batch: dict, stage: str) -> torch.Tensor:
        theta = self.stats.normalize(batch["theta"]).to(batch["x"].dtype)
        theta_hat, mu, log_sigma = self.net(batch["x"], theta)
        out = sigma_vae_loss(theta, theta_hat, mu, log_sigma, self.hparams.log_sigma_min)
        n = theta.shape[0]
        if stage == "train" and not bool(self.stats.frozen):
            self._track_sigma(out.log_sigma_star.detach())
        self.log(f"{stage}_loss", out.loss, prog_bar=True, batch_size=n, sync_dist=stage != "train")
        self.log(f"{stage}_mse", out.mse, batch_size=n, sync_dist=stage != "train")
        self.log(f"{stage}_kl", out.kl, batch_size=n, sync_dist=stage != "train")
        self.log(f"{stage}_log_sigma_star", out.log_sigma_star, batch_size=n,
                 sync_dist=stage != "train")
        return out.loss

    def _track_sigma(self, log_sigma_star: torch.Tensor) -> None:
        value = torch.exp(2.0 * log_sigma_star.to(torch.float64))
        if dist.is_available() and dist.is_initialized() and dist.get_world_size() > 1:
            dist.all_reduce(value)  # the same σ*² on every rank: the mean over ranks
            value = value / dist.get_world_size()
        if torch.isnan(self.sigma_star_sq):
            self.sigma_star_sq.copy_(value)
        else:
            m = self.hparams.sigma_momentum
            self.sigma_star_sq.mul_(1.0 - m).add_(m * value)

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

    def sample(self, x: torch.Tensor, n: int, generator: torch.Generator | None = None,
               z: torch.Tensor | None = None, eps: torch.Tensor | None = None,
               decoder_noise: bool = True) -> torch.Tensor:
        """n posterior samples per input in physical units, (B, n, D) float64.

        With ``decoder_noise`` (default) a sample is decoder(h, z) + σ* ε, the σ-VAE's own
        predictive distribution; without it, the decoder means alone (as the paper describes
        sampling), which lack the variance σ*² per z-scored parameter.
        """
        noise = float(self.sigma_star_sq.sqrt()) if decoder_noise else 0.0
        if decoder_noise and noise != noise:
            raise RuntimeError("sample: σ* unknown (the model was never trained)")
        return self.stats.denormalize(self.net.sample(x, n, generator, z, noise, eps))

    def configure_optimizers(self):
        opt = torch.optim.AdamW(self.parameters(), lr=self.hparams.lr,
                                weight_decay=self.hparams.weight_decay)
        if self.hparams.lr_schedule == "constant":
            return opt
        total = int(self.trainer.estimated_stepping_batches)
        sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, T_max=max(total, 1))
        return {"optimizer": opt, "lr_scheduler": {"scheduler": sched, "interval": "step"}}
