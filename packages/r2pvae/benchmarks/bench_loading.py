"""Training input: samples/s read from shards item by item against a split held in memory.

Synthetic shards of the study's grid (16 × 122, two speeds, the paper's seven times, the
package's own schema writer), 1,000 samples in 4 shards; a D2P-VAE (density, high + low, the
depth the input gives) trained one epoch on one core with each reading mode, batch 64.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import torch
from torch.utils.data import DataLoader

from r2pvae.data import ShardDataset
from r2pvae.data.synthetic import make_layout, write_synthetic
from r2pvae.losses import sigma_vae_loss
from r2pvae.models import ConditionalVAE

N_SAMPLES, N_SHARDS, BATCH = 1000, 4, 64


def _write(root: Path) -> Path:
    layout = make_layout(("high", "low"), nt=7, nz=122, nr=16)
    per = N_SAMPLES // N_SHARDS
    for k in range(N_SHARDS):
        write_synthetic(root / f"shard-{k:03d}.h5", layout, per, first_id=k * per, seed=k)
    return root


def _read_rate(ds: ShardDataset) -> float:
    start = time.perf_counter()
    for _ in DataLoader(ds, batch_size=BATCH, shuffle=True):
        pass
    return len(ds) / (time.perf_counter() - start)


def _train_rate(ds: ShardDataset) -> float:
    torch.manual_seed(0)
    net = ConditionalVAE((ds.channels, *ds.image_shape), n_blocks="auto")
    opt = torch.optim.AdamW(net.parameters(), lr=1e-4)
    start = time.perf_counter()
    for batch in DataLoader(ds, batch_size=BATCH, shuffle=True):
        theta = (batch["theta"] - batch["theta"].mean(0)).float()
        theta_hat, mu, log_sigma = net(batch["x"], theta)
        loss = sigma_vae_loss(theta, theta_hat, mu, log_sigma).loss
        opt.zero_grad()
        loss.backward()
        opt.step()
    return len(ds) / (time.perf_counter() - start)


def main() -> None:
    torch.set_num_threads(1)
    with tempfile.TemporaryDirectory() as tmp:
        root = _write(Path(tmp))
        rows = []
        for mode in (False, True):
            start = time.perf_counter()
            ds = ShardDataset(root, "density", ("high", "low"), None, "train", in_memory=mode)
            opened = time.perf_counter() - start
            rows.append((mode, len(ds), opened, _read_rate(ds), _train_rate(ds)))
    print("## r2pvae: training input, item by item against in memory\n")
    print(f"{N_SAMPLES} synthetic samples in {N_SHARDS} shards at the study's 16 × 122 grid "
          "(two speeds, seven times stored, the last one read), the train split; one core, "
          f"batch {BATCH}, no loader workers. `in_memory=auto` holds a split in RAM when its "
          "float32 inputs take ≤ 2 GiB (every demo and study split).\n")
    print("| reading | train samples | open (s) | read samples/s | train samples/s (D2P) |")
    print("|---|---|---|---|---|")
    for mode, n, opened, read, train in rows:
        name = "in memory" if mode else "item by item (h5py)"
        print(f"| {name} | {n} | {opened:.2f} | {read:.0f} | {train:.0f} |")
    lazy, held = rows
    print(f"\nIn memory: reading {held[3] / lazy[3]:.0f}× faster, training "
          f"{held[4] / lazy[4]:.2f}× faster (the open includes the one read of the split).")


if __name__ == "__main__":
    main()
