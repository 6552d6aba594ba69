"""Networks: the conditional σ-VAE (D2P/R2P), its per-parameter-σ variant, the conditional
flow, and the R2D-Net U-Net."""

from r2pvae.models.embedding import ImageEmbedding
from r2pvae.models.flow import ConditionalFlow
from r2pvae.models.hetero_vae import HeteroscedasticVAE
from r2pvae.models.unet import R2DNet, fold_columns
from r2pvae.models.vae import ConditionalVAE

__all__ = ["ConditionalFlow", "ConditionalVAE", "HeteroscedasticVAE", "ImageEmbedding", "R2DNet",
           "fold_columns"]
