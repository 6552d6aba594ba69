"""Lazy shard reading: the right rows, velocities, times and normalisation; worker safety."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from torch.utils.data import DataLoader

from r2pvae.data import DENSITY_SCALE, ShardDataModule, ShardDataset
from r2pvae.data.schema import SchemaError
from r2pvae.data.synthetic import aluminium_density, transmission


def test_split_counts_and_ids(shard_dir):
    counts = {s: len(ShardDataset(shard_dir, split=s)) for s in ("train", "validation", "test")}
    assert counts == {"train": 12, "validation": 4, "test": 4}  # pattern 3:1:1 over 2 × 10
    ids = [ShardDataset(shard_dir, split=None)[i]["sample_id"] for i in range(20)]
    assert ids == list(range(20))


def test_density_channels_velocity_major_then_time(shard_dir):
    ds = ShardDataset(shard_dir, "density", ["low", "high"], "all", split=None)
    item = ds[3]
    assert item["x"].shape == (4, 64, 32) and item["x"].dtype == torch.float32
    rho0 = float(item["theta"][0])
    # channel order: (low, t0), (low, t1), (high, t0), (high, t1); low is velocity index 1
    expected = [aluminium_density(rho0, t, v) / DENSITY_SCALE for v in (1, 0) for t in (0, 1)]
    np.testing.assert_allclose(item["x"][:, 5, 7].numpy(), expected, rtol=1e-6)


def test_radiograph_is_attenuation_of_the_last_time(shard_dir):
    for k, kind in enumerate(("clean", "noisy", "ood")):
        item = ShardDataset(shard_dir, kind, ["high"], None, split="test")[0]
        assert item["x"].shape == (1, 64, 64)
        np.testing.assert_allclose(item["x"].numpy(), -np.log(transmission(1, k, 0)), rtol=1e-6)


def test_times_by_value_and_errors(shard_dir):
    ds = ShardDataset(shard_dir, "density", ["high"], [0.0], split="train")
    np.testing.assert_allclose(ds[0]["x"][0, 0, 0], float(ds[0]["theta"][0]) / DENSITY_SCALE,
                               rtol=1e-6)
    with pytest.raises(ValueError, match="times"):
        ShardDataset(shard_dir, "density", ["high"], [5e-6])
    with pytest.raises(SchemaError, match="medium"):
        ShardDataset(shard_dir, "density", ["medium"])
    with pytest.raises(ValueError, match="observable"):
        ShardDataset(shard_dir, "xray")
    with pytest.raises(FileNotFoundError, match="paths"):
        ShardDataset(shard_dir / "nope")


def test_density_target_for_r2d(shard_dir):
    item = ShardDataset(shard_dir, "noisy", ["high", "low"], None, target="density")[0]
    assert item["x"].shape == (2, 64, 64) and item["y"].shape == (2, 64, 32)
    rho0 = float(item["theta"][0])
    np.testing.assert_allclose(item["y"][:, 0, 0].numpy(),
                               [aluminium_density(rho0, 1, v) / DENSITY_SCALE for v in (0, 1)],
                               rtol=1e-6)


def test_workers_read_the_same_data(shard_dir):
    ds = ShardDataset(shard_dir, "noisy", ["high", "low"], "all", split=None)
    ds[0]  # open a handle in the parent: workers must not reuse it
    serial = [b["x"] for b in DataLoader(ds, batch_size=4)]
    parallel = [b["x"] for b in DataLoader(ds, batch_size=4, num_workers=2)]
    for a, b in zip(serial, parallel, strict=True):
        torch.testing.assert_close(a, b, rtol=0, atol=0)


def test_datamodule_shapes(shard_dir):
    dm = ShardDataModule([str(shard_dir)], "clean", ["high", "low"], "all", batch_size=5)
    assert dm.input_shape == (4, 64, 64)
    batch = next(iter(dm.train_dataloader()))
    assert batch["x"].shape == (5, 4, 64, 64) and batch["theta"].dtype == torch.float64
    assert len(dm.val_dataloader().dataset) == 4


@pytest.mark.parametrize("observable, target, times", [("density", "parameters", None),
                                                       ("noisy", "density", "all")])
def test_in_memory_split_serves_what_lazy_reading_serves(shard_dir, observable, target, times):
    lazy = ShardDataset(shard_dir, observable, ("high", "low"), times, "train", target,
                        in_memory=False)
    held = ShardDataset(shard_dir, observable, ("high", "low"), times, "train", target,
                        in_memory=True)
    assert not lazy.in_memory and held.in_memory and len(held) == len(lazy)
    for i in range(len(lazy)):
        a, b = lazy[i], held[i]
        assert set(a) == set(b) and a["sample_id"] == b["sample_id"]
        for key in set(a) - {"sample_id"}:  # the same reads and the same float32 operations
            assert torch.equal(a[key], b[key]), key


def test_in_memory_auto_follows_the_size_rule(shard_dir, monkeypatch):
    import r2pvae.data.dataset as dataset_module

    small = ShardDataset(shard_dir, "density", ("high",), None, "train")
    assert small.in_memory  # a few kB
    monkeypatch.setattr(dataset_module, "IN_MEMORY_LIMIT_BYTES", small.nbytes() - 1)
    assert not ShardDataset(shard_dir, "density", ("high",), None, "train").in_memory
    with pytest.raises(ValueError, match="in_memory"):
        ShardDataset(shard_dir, "density", ("high",), None, "train", in_memory="yes")
