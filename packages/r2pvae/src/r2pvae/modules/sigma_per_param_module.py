"""LightningModule of the σ-VAE with a σ per parameter (heteroscedastic decoder)."""

from __future__ import annotations

import torch

from r2pvae.losses import LOG_SIGMA_MIN, heteroscedastic_vae_loss
from r2pvae.models.blocks import resolve_depth
from r2pvae.models.hetero_vae import HeteroscedasticVAE
from r2pvae.modules.estimator import EstimatorModule
from r2pvae.parameters import PARAMETER_NAMES


class SigmaPerParamVAEModule(EstimatorModule):
    """Training of :class:`HeteroscedasticVAE` by its negative ELBO
    (:func:`r2pvae.losses.heteroscedastic_vae_loss`).

    The paper's σ-VAE has one σ* for all nine z-scored parameters; here the decoder predicts
    log σ_d(h, z) for each parameter d (learnt, softclipped at ``log_sigma_min``), so each
    parameter, and each input, gets its own width. Arguments as :class:`VAEModule`'s (no
    ``sigma_momentum``: there is no σ* to track).
    """

    ESTIMATOR = "sigma_vae_per_param"

    def __init__(self, input_shape: tuple[int, int, int],
                 parameter_names: tuple[str, ...] = PARAMETER_NAMES, latent_dim: int = 64,
                 lr: float = 1.0e-4, weight_decay: float = 1.0e-2, n_blocks: int | str = 5,
                 base_channels: int = 8, channel_step: int = 8, hidden: int = 256,
                 encoder_hidden: int = 256, log_sigma_min: float = LOG_SIGMA_MIN,
                 norm: str = "instance", lr_schedule: str = "constant"):
        super().__init__()
        self._setup(parameter_names, lr_schedule)
        self.save_hyperparameters()
        n_blocks = resolve_depth(n_blocks, int(input_shape[1]), int(input_shape[2]))
        self.hparams.n_blocks = n_blocks  # the checkpoint states the depth that was built
        self.net = HeteroscedasticVAE(tuple(input_shape), len(self.parameter_names), latent_dim,
                                      n_blocks, base_channels, channel_step, hidden,
                                      encoder_hidden, norm, log_sigma_min)

    @property
    def noise_dim(self) -> int:
        return self.net.latent_dim + self.net.n_params

    def _loss(self, batch: dict, stage: str) -> torch.Tensor:
        theta = self.stats.normalize(batch["theta"]).to(batch["x"].dtype)
        mean, log_sigma_dec, mu, log_sigma = self.net(batch["x"], theta)
        out = heteroscedastic_vae_loss(theta, mean, log_sigma_dec, mu, log_sigma)
        self._log_parts(stage, theta.shape[0], loss=out.loss, nll=out.nll, kl=out.kl,
                        mse=out.mse, mean_log_sigma=out.mean_log_sigma)
        return out.loss

    def net_sample(self, x: torch.Tensor, noise: torch.Tensor, decoder_noise: bool
                   ) -> torch.Tensor:
        """z = the first ``latent_dim`` draws, ε the rest; ``decoder_noise=False``: means only."""
        k = self.net.latent_dim
        return self.net.sample(x, noise[..., :k], noise[..., k:] if decoder_noise else None)
