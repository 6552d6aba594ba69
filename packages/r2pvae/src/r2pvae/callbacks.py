"""Training throughput as a Lightning callback: `throughput.json` in the run's log folder.

`r2pvae fit ... --trainer.callbacks+=r2pvae.callbacks.ThroughputLog` records the seconds spent
in training epochs (validation and process start-up excluded), the training samples seen and
their rate, so a study's cost per sample is the training loop's, not the interpreter's.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytorch_lightning as pl


class ThroughputLog(pl.Callback):
    """Seconds and samples of the training epochs; written at the end of fit."""

    def __init__(self) -> None:
        self.seconds = 0.0
        self.samples = 0
        self._start: float | None = None

    def on_train_epoch_start(self, trainer: pl.Trainer, pl_module: pl.LightningModule) -> None:
        self._start = time.perf_counter()

    def on_train_batch_end(self, trainer, pl_module, outputs, batch, batch_idx) -> None:
        self.samples += int(batch["x"].shape[0])

    def on_train_epoch_end(self, trainer: pl.Trainer, pl_module: pl.LightningModule) -> None:
        if self._start is not None:
            self.seconds += time.perf_counter() - self._start
            self._start = None

    def on_fit_end(self, trainer: pl.Trainer, pl_module: pl.LightningModule) -> None:
        if not trainer.is_global_zero or trainer.log_dir is None:
            return
        rate = self.samples / self.seconds if self.seconds > 0 else None
        Path(trainer.log_dir).mkdir(parents=True, exist_ok=True)
        (Path(trainer.log_dir) / "throughput.json").write_text(json.dumps(
            {"train_seconds": round(self.seconds, 3), "train_samples": self.samples,
             "samples_per_s": None if rate is None else round(rate, 1)}, indent=1))
