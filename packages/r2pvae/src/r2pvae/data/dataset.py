"""Reading dataset shards (schema: :mod:`r2pvae.data.schema`): in memory or item by item.

Rule (``in_memory="auto"``): a split whose network inputs (and targets), as float32, take at
most ``IN_MEMORY_LIMIT_BYTES`` (2 GiB) is read whole, one HDF5 read per array and shard, and
served from memory; a larger split is read one item at a time, with open HDF5 handles per
process (reopened after a DataLoader worker forks or spawns), so memory stays bounded by one
item plus h5py's chunk cache. Every ``demo`` and ``study`` split fits (a 16 × 122 study split
of 4,000 samples at two speeds: 0.3 GB); the paper's 8,000 × 2 × 488 × 128 radiographs
(4 GB) are read lazily.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import h5py
import numpy as np
import torch
from torch.utils.data import Dataset

from r2pvae.data.normalization import OBSERVABLES, normalize_density, normalize_input

#: largest split (bytes of float32 inputs and targets) that ``in_memory="auto"`` holds in RAM
IN_MEMORY_LIMIT_BYTES = 2 * 1024**3

from r2pvae.data.schema import (  # noqa: E402
    SPLITS,
    SchemaError,
    ShardLayout,
    density_path,
    radiograph_path,
    read_layout,
)


def resolve_paths(paths: str | Sequence[str]) -> list[Path]:
    """Shard files from a file, a directory (``*.h5`` inside) or a list of either, sorted."""
    items = [paths] if isinstance(paths, str | os.PathLike) else list(paths)
    out: list[Path] = []
    for item in items:
        p = Path(item)
        if p.is_dir():
            out += sorted(p.glob("*.h5"))
        elif p.is_file():
            out.append(p)
        else:
            raise FileNotFoundError(f"paths: no shard file or directory at {p}")
    if not out:
        raise FileNotFoundError(f"paths: no *.h5 shards found in {items}")
    return out


def select_times(layout: ShardLayout, times: str | Sequence[float] | None) -> list[int]:
    """Indices of the requested output times: None = the last, 'all', or values in seconds."""
    if times is None:
        return [layout.nt - 1]
    if isinstance(times, str):
        if times != "all":
            raise ValueError(f"times: expected None, 'all' or a list of seconds, got {times!r}")
        return list(range(layout.nt))
    stored = np.asarray(layout.times)
    out = []
    for t in times:
        i = int(np.argmin(np.abs(stored - t)))
        if abs(stored[i] - t) > 1e-9 * max(1.0, abs(t)) + 1e-12:
            raise ValueError(f"times: {t} s is not stored (stored: {stored.tolist()})")
        out.append(i)
    return out


def field_key(observable: str, velocity: str) -> str:
    """HDF5 path of the network input for ``observable`` at ``velocity``."""
    if observable == "density":
        return density_path("aluminum", velocity)
    if observable in OBSERVABLES:
        return radiograph_path(observable, velocity)
    raise ValueError(f"observable: unknown {observable!r}, expected one of {OBSERVABLES}")


class ShardDataset(Dataset):
    """Samples of one split from one or more shards.

    Item: ``{"x": (C, nz, W) float32, "theta": (9,) float64 physical units, "sample_id": int}``
    with channels ordered velocity-major then time (C = len(velocities) × len(times)), W = nr
    for ``density`` and 2 nr for radiographs; with ``target="density"`` also
    ``"y": (C, nz, nr)`` the normalised aluminium density at the same velocities and times.
    """

    def __init__(self, paths: str | Sequence[str], observable: str = "density",
                 velocities: Sequence[str] = ("high",), times: str | Sequence[float] | None = None,
                 split: str | None = "train", target: str = "parameters",
                 in_memory: bool | str = "auto"):
        if observable not in OBSERVABLES:
            raise ValueError(f"observable: unknown {observable!r}, expected one of {OBSERVABLES}")
        if split is not None and split not in SPLITS:
            raise ValueError(f"split: unknown {split!r}, expected one of {SPLITS} or None")
        if target not in ("parameters", "density"):
            raise ValueError(f"target: unknown {target!r}, expected 'parameters' or 'density'")
        self.paths = resolve_paths(paths)
        self.observable, self.velocities, self.target = observable, tuple(velocities), target
        self._handles: dict[int, h5py.File] = {}
        self._pid = os.getpid()
        self.index: list[tuple[int, int]] = []
        self.layout: ShardLayout | None = None
        for i, path in enumerate(self.paths):
            with h5py.File(path, "r") as f:
                self._check(f, path)
                rows = np.arange(f["split"].shape[0])
                if split is not None:
                    rows = rows[np.asarray(f["split"]) == SPLITS.index(split)]
                self.index += [(i, int(r)) for r in rows]
        self.time_index = select_times(self.layout, times)
        if in_memory not in (True, False, "auto"):
            raise ValueError(f"in_memory: expected true, false or 'auto', got {in_memory!r}")
        self.in_memory = (self.nbytes() <= IN_MEMORY_LIMIT_BYTES if in_memory == "auto"
                          else bool(in_memory))
        self._memory = self._preload() if self.in_memory else None

    def nbytes(self) -> int:
        """Bytes of this split's inputs (and density targets) as float32."""
        h, w = self.image_shape
        per_item = self.channels * h * w * 4
        if self.target == "density":
            per_item += self.channels * h * self.layout.nr * 4
        return per_item * len(self.index)

    def _preload(self) -> dict[str, np.ndarray]:
        """The whole split, normalised, one read per array and shard."""
        parts: dict[str, list[np.ndarray]] = {"x": [], "theta": [], "sample_id": [], "y": []}
        for i, path in enumerate(self.paths):
            rows = np.array([r for j, r in self.index if j == i], dtype=np.intp)
            if rows.size == 0:
                continue
            with h5py.File(path, "r") as f:
                parts["x"].append(self._stack_all(
                    f, rows, lambda v: field_key(self.observable, v),
                    lambda a: normalize_input(a, self.observable)))
                parts["theta"].append(np.asarray(f["parameters"][()], np.float64)[rows])
                parts["sample_id"].append(np.asarray(f["sample_id"][()])[rows])
                if self.target == "density":
                    parts["y"].append(self._stack_all(
                        f, rows, lambda v: density_path("aluminum", v), normalize_density))
        return {k: np.concatenate(v) for k, v in parts.items() if v}

    def _stack_all(self, f: h5py.File, rows: np.ndarray, key_of, normalize) -> np.ndarray:
        t = self.time_index
        return np.concatenate(
            [np.asarray(normalize(f[key_of(v)][()][rows][:, t]), np.float32)
             for v in self.velocities], axis=1)

    def _check(self, f: h5py.File, path: Path) -> ShardLayout:
        layout = read_layout(f)
        for v in self.velocities:
            if v not in layout.velocities:
                raise SchemaError(f"{path}: velocity {v!r} not stored (has {layout.velocities})")
            for key in [field_key(self.observable, v)] + (
                    [density_path("aluminum", v)] if self.target == "density" else []):
                if key not in f:
                    raise SchemaError(f"{path}: missing dataset {key!r}")
        if self.layout is None:
            self.layout = layout
        elif (layout.times, layout.z, layout.r) != (
                self.layout.times, self.layout.z, self.layout.r):
            raise SchemaError(f"{path}: times or grid differ from {self.paths[0]}")
        return layout

    def __len__(self) -> int:
        return len(self.index)

    def _file(self, i: int) -> h5py.File:
        if os.getpid() != self._pid:  # forked into a worker: never share HDF5 handles
            self._handles, self._pid = {}, os.getpid()
        if i not in self._handles:
            self._handles[i] = h5py.File(self.paths[i], "r")
        return self._handles[i]

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        state["_handles"] = {}
        return state

    def _stack(self, f: h5py.File, row: int, key_of, normalize) -> np.ndarray:
        t = self.time_index
        return np.concatenate([normalize(f[key_of(v)][row][t]) for v in self.velocities], axis=0)

    def __getitem__(self, item: int) -> dict:
        if self._memory is not None:
            m = self._memory
            out = {"x": torch.from_numpy(m["x"][item]),
                   "theta": torch.from_numpy(m["theta"][item]),
                   "sample_id": int(m["sample_id"][item])}
            if self.target == "density":
                out["y"] = torch.from_numpy(m["y"][item])
            return out
        i, row = self.index[item]
        f = self._file(i)
        x = self._stack(f, row, lambda v: field_key(self.observable, v),
                        lambda a: normalize_input(a, self.observable))
        out = {"x": torch.from_numpy(x),
               "theta": torch.from_numpy(np.asarray(f["parameters"][row], dtype=np.float64)),
               "sample_id": int(f["sample_id"][row])}
        if self.target == "density":
            out["y"] = torch.from_numpy(
                self._stack(f, row, lambda v: density_path("aluminum", v), normalize_density))
        return out

    @property
    def channels(self) -> int:
        return len(self.velocities) * len(self.time_index)

    @property
    def image_shape(self) -> tuple[int, int]:
        width = self.layout.nr if self.observable == "density" else 2 * self.layout.nr
        return (self.layout.nz, width)
