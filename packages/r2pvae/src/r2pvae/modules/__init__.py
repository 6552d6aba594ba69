"""Lightning modules: the paper's σ-VAE (D2P/R2P), the σ-VAE with a σ per parameter, the
conditional flow, and R2D-Net."""

from r2pvae.modules.flow_module import FlowModule
from r2pvae.modules.r2d_module import R2DModule
from r2pvae.modules.sigma_per_param_module import SigmaPerParamVAEModule
from r2pvae.modules.vae_module import VAEModule

__all__ = ["FlowModule", "R2DModule", "SigmaPerParamVAEModule", "VAEModule"]
