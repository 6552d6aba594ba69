"""Stage `train`: one `r2pvae fit` per experiment, with the shipped config of its name.

What the study trains is what a user trains by hand: `python -m r2pvae.cli fit --config
NAME --data.paths OUT/generate/data/shards` plus the study's `train.set` flags (fewer epochs,
no loader workers, ...), which the report lists. Each experiment records its own manifest
(`OUT/train/NAME/manifest.json`) when its checkpoint exists, so a killed stage resumes at the
first unfinished experiment.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

from . import manifest
from .config import StudyConfig
from .generate_stage import shard_dir


def _flag(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    return str(value)


def fit_command(config: StudyConfig, out: Path, experiment: str,
                extra: dict[str, Any] | None = None) -> list[str]:
    """The `r2pvae fit` command line of one experiment: the study's `train.set` flags, then
    `extra` (the `reconstruct` stage's R2D-Net flags)."""
    run_dir = out / "train" / experiment
    cmd = [sys.executable, "-m", "r2pvae.cli", "fit", "--config", experiment,
           "--data.paths", str(shard_dir(out)),
           "--trainer.default_root_dir", str(run_dir),
           "--trainer.logger.init_args.save_dir", str(run_dir),
           "--trainer.logger.init_args.name", "logs",
           "--trainer.logger.init_args.version", "run",
           "--trainer.callbacks+=r2pvae.callbacks.ThroughputLog"]
    for key, value in {**config.train.set, **(extra or {})}.items():
        cmd += [f"--{key}", _flag(value)]
    return cmd


def commands(config: StudyConfig, out: Path) -> list[list[str]]:
    return [fit_command(config, out, name) for name in config.train.experiments]


def checkpoint(out: Path, experiment: str) -> Path:
    """The best checkpoint of a finished experiment (lowest validation loss)."""
    found = sorted((out / "train" / experiment).glob("logs/run/checkpoints/best-*.ckpt"))
    if not found:
        raise FileNotFoundError(f"train: no checkpoint of {experiment!r} under {out / 'train'}")
    return found[-1]


def count_split(out: Path, split: str = "train") -> int:
    """Samples of `split` in the study's shards."""
    import h5py
    import numpy as np

    from r2pvae.data.schema import SPLITS

    total = 0
    for path in sorted(shard_dir(out).glob("*.h5")):
        with h5py.File(path, "r") as f:
            total += int(np.sum(np.asarray(f["split"]) == SPLITS.index(split)))
    return total


def run_experiment(config: StudyConfig, out: Path, experiment: str, digest: str,
                   n_train: int, extra: dict[str, Any] | None = None) -> dict:
    """Train one experiment (or skip it when its manifest matches); returns its manifest."""
    run_dir = out / "train" / experiment
    key = f"train/{experiment}"
    if manifest.is_current(out, key, digest):
        return manifest.read(out, key)
    if run_dir.exists():  # an unfinished earlier attempt: start it again from scratch
        shutil.rmtree(run_dir)
    run_dir.mkdir(parents=True)
    start = time.perf_counter()
    subprocess.run(fit_command(config, out, experiment, extra), check=True)
    wall = time.perf_counter() - start
    ckpt = checkpoint(out, experiment)
    epochs = _epochs(run_dir)
    return manifest.write(out, key, digest, outputs=[str(ckpt.relative_to(out))], wall_s=wall,
                          extra={"experiment": experiment, "checkpoint": str(ckpt.relative_to(out)),
                                 "epochs": epochs, "n_train": n_train,
                                 "train_samples_per_s": _samples_per_s(run_dir, epochs,
                                                                       n_train, wall)})


def _metrics_rows(run_dir: Path) -> list[dict[str, str]]:
    import csv

    path = run_dir / "logs" / "run" / "metrics.csv"
    if not path.is_file():
        return []
    with path.open() as f:
        return list(csv.DictReader(f))


def _epochs(run_dir: Path) -> int:
    epochs = [int(r["epoch"]) for r in _metrics_rows(run_dir) if r.get("epoch")]
    return max(epochs) + 1 if epochs else 0


def _samples_per_s(run_dir: Path, epochs: int, n_train: int, wall: float
                   ) -> dict[str, float | None]:
    """Training samples per second: of the training epochs alone (`ThroughputLog`), and of
    the whole fit (process start-up, data loading, validation included)."""
    path = run_dir / "logs" / "run" / "throughput.json"
    loop = json.loads(path.read_text())["samples_per_s"] if path.is_file() else None
    whole = round(n_train * epochs / wall, 1) if epochs and wall > 0 else None
    return {"training_loop": loop, "whole_fit": whole}
