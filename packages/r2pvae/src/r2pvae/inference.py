"""Posterior samples in physical units from a trained checkpoint of any of the three estimators.

``ESTIMATORS`` maps the kind a checkpoint names (``checkpoint["r2pvae_estimator"]``; absent in
the paper σ-VAE's, which keeps its own module unchanged) to its LightningModule: ``sigma_vae``
(the paper's, one σ*), ``sigma_vae_per_param`` (a σ per parameter) and ``flow``.

>>> post = Posterior.from_checkpoint("r2p_noisy.ckpt")
>>> x = post.prepare(raw)                 # raw: (B, C, nz, W) density (g/cm³) or transmission
>>> s = post.summarize(x, n=1000, seed=0) # s.samples (B, 1000, 9), s.mean, s.intervals[0.9]

Samples of input i use their own random stream (seed + i), so they do not depend on how the
inputs are batched, and the same checkpoint and seed give the same samples.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import torch

from r2pvae.data.normalization import normalize_input
from r2pvae.modules.estimator import EstimatorModule
from r2pvae.modules.flow_module import FlowModule
from r2pvae.modules.sigma_per_param_module import SigmaPerParamVAEModule
from r2pvae.modules.vae_module import VAEModule
from r2pvae.parameters import PARAMETER_UNITS

ESTIMATORS: dict[str, type] = {"sigma_vae": VAEModule,
                               "sigma_vae_per_param": SigmaPerParamVAEModule,
                               "flow": FlowModule}


@dataclass
class PosteriorSummary:
    """Samples (B, n, D) in physical units, their mean (MMSE estimate, (B, D)), std, and the
    central credible intervals ``intervals[level] = (lower (B, D), upper (B, D))``."""

    samples: np.ndarray
    mean: np.ndarray
    std: np.ndarray
    intervals: dict[float, tuple[np.ndarray, np.ndarray]]
    parameter_names: tuple[str, ...]


def central_intervals(samples: np.ndarray, levels: Sequence[float]
                      ) -> dict[float, tuple[np.ndarray, np.ndarray]]:
    """Quantile-based central intervals over axis 1 of (B, n, D) samples, per level in (0, 1)."""
    out = {}
    for level in levels:
        if not 0.0 < level < 1.0:
            raise ValueError(f"levels: {level} is not in (0, 1)")
        lo, hi = np.quantile(samples, [(1 - level) / 2, (1 + level) / 2], axis=1)
        out[float(level)] = (lo, hi)
    return out


def estimator_kind(checkpoint: dict) -> str:
    """The estimator kind a loaded checkpoint names; ValueError naming an unknown one."""
    kind = checkpoint.get("r2pvae_estimator", "sigma_vae")
    if kind not in ESTIMATORS:
        raise ValueError(f"r2pvae_estimator: unknown {kind!r}, expected one of "
                         f"{', '.join(ESTIMATORS)}")
    return kind


class Posterior:
    """A frozen estimator (paper σ-VAE, per-parameter σ-VAE or flow) and what its training
    data looked like (observable, velocities, times)."""

    def __init__(self, module: VAEModule | EstimatorModule, data_hparams: dict | None = None,
                 decoder_noise: bool = True):
        self.module = module.eval()
        self.decoder_noise = decoder_noise
        self.module.stats.freeze()
        self.data = dict(data_hparams or {})
        self.parameter_names = module.parameter_names

    @classmethod
    def from_checkpoint(cls, path: str | os.PathLike, map_location: str = "cpu",
                        decoder_noise: bool = True) -> Posterior:
        """Load a checkpoint of any estimator (from ``r2pvae fit`` or
        ``Trainer.save_checkpoint``), its class chosen by :func:`estimator_kind`.

        ``decoder_noise``: add the σ-VAEs' decoder noise (default; see VAEModule.sample); False
        gives the decoder means alone. A flow has no decoder noise and ignores it.
        """
        ckpt = torch.load(path, map_location=map_location, weights_only=False)
        module_class = ESTIMATORS[estimator_kind(ckpt)]
        module = module_class.load_from_checkpoint(path, map_location=map_location)
        return cls(module, ckpt.get("datamodule_hyper_parameters"), decoder_noise)

    @property
    def kind(self) -> str:
        """``sigma_vae``, ``sigma_vae_per_param`` or ``flow``."""
        return getattr(self.module, "ESTIMATOR", "sigma_vae")

    @property
    def observable(self) -> str:
        return self.data.get("observable", "density")

    @property
    def units(self) -> tuple[str, ...]:
        return tuple(PARAMETER_UNITS.get(p, "") for p in self.parameter_names)

    def prepare(self, raw: np.ndarray) -> torch.Tensor:
        """Raw fields (B, C, nz, W) → normalised network input (see r2pvae.data.normalization)."""
        x = torch.from_numpy(normalize_input(raw, self.observable))
        expected = tuple(self.module.net.input_shape)
        if x.ndim != 4 or tuple(x.shape[1:]) != expected:
            raise ValueError(f"input: shape {tuple(x.shape)}, expected (B, *{expected})")
        return x

    def _noise_dim(self) -> int:
        if isinstance(self.module, VAEModule):
            return self.module.net.latent_dim + self.module.net.n_params
        return self.module.noise_dim

    def _draws(self, start: int, count: int, n: int, seed: int) -> torch.Tensor:
        """Standard normal draws (count, n, noise_dim), one stream per input (for the σ-VAEs
        the latents z are the first K of each row, the decoder noise the rest)."""
        dim = self._noise_dim()
        gens = [torch.Generator().manual_seed(seed + i) for i in range(start, start + count)]
        return torch.stack([torch.randn(n, dim, generator=g) for g in gens])

    @torch.no_grad()
    def sample(self, x: torch.Tensor, n: int = 1000, seed: int = 0, batch_size: int = 64
               ) -> np.ndarray:
        """n posterior samples per normalised input x (B, C, H, W): (B, n, D) float64, CGS."""
        if n <= 0:
            raise ValueError(f"n: must be positive, got {n}")
        device = next(self.module.parameters()).device
        out = []
        for start in range(0, x.shape[0], batch_size):
            xb = x[start:start + batch_size].to(device)
            draws = self._draws(start, xb.shape[0], n, seed).to(device)
            if isinstance(self.module, VAEModule):
                k = self.module.net.latent_dim
                theta = self.module.sample(xb, n, z=draws[..., :k], eps=draws[..., k:],
                                           decoder_noise=self.decoder_noise)
            else:
                theta = self.module.sample(xb, n, noise=draws, decoder_noise=self.decoder_noise)
            out.append(theta.cpu().numpy())
        return np.concatenate(out, axis=0)

    def summarize(self, x: torch.Tensor, n: int = 1000, seed: int = 0,
                  levels: Sequence[float] = (0.5, 0.9, 0.95), batch_size: int = 64
                  ) -> PosteriorSummary:
        """Samples, mean (MMSE estimate), std and central credible intervals."""
        s = self.sample(x, n, seed, batch_size)
        return PosteriorSummary(s, s.mean(1), s.std(1), central_intervals(s, levels),
                                self.parameter_names)
