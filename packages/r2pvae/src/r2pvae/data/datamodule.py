"""LightningDataModule over dataset shards: one observable, any velocities and times."""

from __future__ import annotations

from collections.abc import Sequence

import pytorch_lightning as pl
from torch.utils.data import DataLoader

from r2pvae.data.dataset import ShardDataset


class ShardDataModule(pl.LightningDataModule):
    """Train / validation / test loaders from the split stored in the shards.

    Args:
        paths: shard files or directories of ``*.h5`` shards.
        observable: ``density`` | ``clean`` | ``noisy`` | ``ood`` (network input).
        velocities: velocity names stacked as channels, e.g. ``["high", "low"]``.
        times: None (last stored time), ``"all"`` (time series as channels) or seconds.
        target: ``parameters`` (VAE) or ``density`` (R2D-Net).
        batch_size: samples per batch. num_workers: DataLoader worker processes.
        in_memory: ``auto`` (hold a split in RAM when it fits, see :mod:`r2pvae.data.dataset`),
            ``true`` or ``false`` (read item by item from the shards).
    """

    def __init__(self, paths: str | list[str], observable: str = "density",
                 velocities: Sequence[str] = ("high",), times: str | list[float] | None = None,
                 target: str = "parameters", batch_size: int = 32, num_workers: int = 0,
                 in_memory: bool | str = "auto"):
        super().__init__()
        if batch_size <= 0:
            raise ValueError(f"batch_size: must be positive, got {batch_size}")
        self.save_hyperparameters()
        self._sets: dict[str, ShardDataset] = {}

    def dataset(self, split: str) -> ShardDataset:
        """The (cached) dataset of ``split``."""
        if split not in self._sets:
            h = self.hparams
            self._sets[split] = ShardDataset(h.paths, h.observable, h.velocities, h.times,
                                             split=split, target=h.target,
                                             in_memory=h.in_memory)
        return self._sets[split]

    @property
    def input_shape(self) -> tuple[int, int, int]:
        """(channels, height, width) of one network input."""
        ds = self.dataset("train")
        return (ds.channels, *ds.image_shape)

    def _loader(self, split: str, shuffle: bool) -> DataLoader:
        h = self.hparams
        return DataLoader(self.dataset(split), batch_size=h.batch_size, shuffle=shuffle,
                          num_workers=h.num_workers, persistent_workers=h.num_workers > 0)

    def train_dataloader(self) -> DataLoader:
        return self._loader("train", shuffle=True)

    def val_dataloader(self) -> DataLoader:
        return self._loader("validation", shuffle=False)

    def test_dataloader(self) -> DataLoader:
        return self._loader("test", shuffle=False)

    def predict_dataloader(self) -> DataLoader:
        return self._loader("test", shuffle=False)
