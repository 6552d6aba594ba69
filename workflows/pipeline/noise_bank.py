"""Fresh draws of the radiograph noise for the training split (the estimators' training data).

The shards hold one noisy radiograph per sample, speed and time: a network trained on 4,000 of
them for 60 epochs learns that noise by heart (the committed study's `r2p_noisy`: training MSE
0.98 → 0.28, validation 0.91 at epoch 17 → 1.34; `docs/study/README.md` "Estimators"). The noise
model is known (`radiography`'s `in_population` preset, drawn per frame), so the training set
can hold several independent draws of it per sample: K bank shards hold, for every training
sample of a source shard, K new noisy radiographs made exactly as the generator makes the
stored one (`radiography.noise.streams`, `draw`, `corrupt` of the stored clean signal; each
component's parameters drawn anew), with seeds `SeedSequence(dataset seed, (BANK_KEY,
sample_id, speed, draw))`. Validation and test samples keep their one stored draw, so the
checkpoint choice and every metric see only noise the network never saw.

A bank shard follows the shard schema (`r2pvae.data.schema`) with only `radiograph/noisy/<v>`,
and only the drawn output times filled (the others are NaN, never allocated on disk); its rows
are all `train`. `r2pvae fit --data.paths SHARDS BANK` then trains on the stored and the banked
draws: what a user would train by hand.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np

#: the first spawn-key entry of the bank's seeds (the generator uses small integers for its own)
BANK_KEY = 1017


def bank_seed(seed: int, sample_id: int, velocity: str, draw: int) -> int:
    """The noise seed of one banked draw."""
    from r2pvae.parameters import VELOCITIES

    key = (BANK_KEY, int(sample_id), list(VELOCITIES).index(velocity), int(draw))
    return int(np.random.SeedSequence(seed, spawn_key=key).generate_state(1)[0])


def corrupt_frame(clean: np.ndarray, seed: int, frame: int, scale: float = 1.0,
                  preset: str = "in_population") -> np.ndarray:
    """One noisy radiograph (units of I0) of a stored clean one, as `radiography.radiograph`
    makes it for noise seed `seed` and frame index `frame`."""
    from radiography import PRESETS
    from radiography import noise as corruption

    ranges = PRESETS[preset]
    rngs = corruption.streams(seed, frame, list(ranges))
    drawn = corruption.draw(ranges, rngs)
    s = np.asarray(clean, np.float64) / scale
    return (scale * corruption.corrupt(s, drawn, rngs)).astype(np.float32)


def _scale(attrs) -> float:
    from radiography.config import RadiographConfig

    config = json.loads(attrs["config"]) if "config" in attrs else {}
    cfg = RadiographConfig.from_mapping(config.get("radiography") or {})
    return float(cfg.gain * cfg.source_intensity)


def write_bank_shard(source: Path, target: Path, draws: int, velocities: Sequence[str],
                     time_index: Sequence[int], seed: int, progress=None) -> int:
    """K = `draws` new noise draws of every training sample of `source`, to `target`.

    Returns the rows written (training samples × draws)."""
    import h5py

    from r2pvae.data.schema import SPLITS, radiograph_path

    with h5py.File(source, "r") as f:
        rows = np.flatnonzero(np.asarray(f["split"]) == SPLITS.index("train"))
        ids = np.asarray(f["sample_id"])[rows]
        params = np.asarray(f["parameters"])[rows]
        clean = {v: np.asarray(f[radiograph_path("clean", v)][rows]) for v in velocities}
        attrs = dict(f.attrs)
        coords = {k: np.asarray(f[f"coords/{k}"]) for k in ("time", "z", "r", "x")}
    scale = _scale(attrs)
    n, nt = len(rows), len(coords["time"])
    time_index = sorted({int(t) % nt for t in time_index})  # -1: the last stored time
    tmp = target.with_name(target.name + ".tmp")
    tmp.parent.mkdir(parents=True, exist_ok=True)
    with h5py.File(tmp, "w") as g:
        for key, value in attrs.items():
            g.attrs[key] = value
        g.attrs["velocities"] = list(velocities)
        g.attrs["radiograph_kinds"] = ["noisy"]
        g.attrs["noise_names"] = []
        g.attrs["noise_bank"] = json.dumps({"source": source.name, "draws": draws,
                                            "times_drawn": list(map(int, time_index)),
                                            "seed": seed, "bank_key": BANK_KEY})
        for k, v in coords.items():
            g[f"coords/{k}"] = v
        g["sample_id"] = np.repeat(ids, draws)
        g["split"] = np.zeros(n * draws, np.int8)
        g["parameters"] = np.repeat(params, draws, axis=0)
        for v in velocities:
            shape = clean[v].shape[2:]
            ds = g.create_dataset(radiograph_path("noisy", v), (n * draws, nt, *shape),
                                  np.float32, chunks=(1, 1, *shape), fillvalue=np.nan)
            items = range(n) if progress is None else progress(range(n))
            for i in items:
                for d in range(draws):
                    s = bank_seed(seed, ids[i], v, d)
                    for t in time_index:
                        ds[i * draws + d, t] = corrupt_frame(clean[v][i, t], s, int(t), scale)
    tmp.replace(target)
    return n * draws
