"""Files of a dataset directory: per-sample results, shards, checksums, part manifests.

    OUT/config.json                   the canonical config (a resumed run must match it)
    OUT/samples/sample-<id>.npz       a finished sample not yet in a shard
    OUT/samples/sample-<id>.failed.json   a failed sample: parameters and error text
    OUT/shards/shard-<k>.h5           shard k: samples k·S … (k+1)·S − 1 that succeeded
    OUT/parts/part-<i>-of-<N>.json    the shards part i of N has completed, with checksums
    OUT/manifest.json                 the merged manifest (`check.merge`)

Every file is written to a temporary name and renamed into place (`os.replace`), so a crash
leaves either the old state or the new one, never a half-written file under a final name.
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import io
import json
import os
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from r2pvae.data.schema import SPLITS, ShardLayout, ShardWriter
from r2pvae.data.schema import Sample as ShardSample
from r2pvae.parameters import PARAMETER_NAMES

if TYPE_CHECKING:  # simulate imports hydro and radiography; check and merge need neither
    from .simulate import SampleResult, SampleTask

PART_FORMAT = "datagen.part"
MANIFEST_FORMAT = "datagen.manifest"
FORMAT_VERSION = 1
_SEP = "|"  # npz member names cannot hold "/"


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write `data` to `path` via `<path>.<pid>.tmp`, fsync and rename.

    The process id keeps the parts of a split run, which share the directory, off each
    other's temporaries.
    """
    tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")
    with open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def write_json(path: Path, document: Mapping[str, Any]) -> None:
    """Atomic, sorted, indented JSON."""
    atomic_write_bytes(path, (json.dumps(document, indent=1, sort_keys=True) + "\n").encode())


def read_json(path: Path) -> dict[str, Any]:
    return json.loads(path.read_text(encoding="utf-8"))


def sha256(path: Path) -> str:
    """Hex SHA-256 of a file's bytes."""
    with open(path, "rb") as f:
        return hashlib.file_digest(f, "sha256").hexdigest()


def sample_file(out: Path, sample_id: int) -> Path:
    return out / "samples" / f"sample-{sample_id:07d}.npz"


def failure_file(out: Path, sample_id: int) -> Path:
    return out / "samples" / f"sample-{sample_id:07d}.failed.json"


def shard_file(out: Path, index: int) -> Path:
    return out / "shards" / f"shard-{index:05d}.h5"


def part_file(out: Path, part: int, of: int) -> Path:
    return out / "parts" / f"part-{part}-of-{of}.json"


def lock_file(out: Path, part: int, of: int) -> Path:
    return out / "parts" / f"part-{part}-of-{of}.lock"


class PartBusyError(RuntimeError):
    """Another process holds the lock of this part (or of a part `repair` must not disturb)."""


@contextlib.contextmanager
def part_lock(out: Path, part: int, of: int) -> Iterator[Path]:
    """Hold `OUT/parts/part-<i>-of-<N>.lock` (an flock, released when the process ends).

    Two runs of one part would share temporaries and delete each other's files; the second
    is refused with `PartBusyError`.
    """
    path = lock_file(out, part, of)
    with open(path, "a+b") as handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise PartBusyError(f"part {part} of {of} is already running in {out} (it holds "
                                f"{path.relative_to(out)}); wait for it to end") from None
        yield path


def make_dirs(out: Path) -> None:
    for sub in ("samples", "shards", "parts"):
        (out / sub).mkdir(parents=True, exist_ok=True)


def remove_stale(out: Path, shards: dict[int, list[int]], part_path: Path) -> int:
    """Delete the leftovers of a killed run of this part: temporaries of its part manifest,
    of its shards (`.partial`) and of their samples; returns how many.

    Only this part's files: other parts sharing the directory may be writing theirs.
    """
    stale = list(part_path.parent.glob(f"{part_path.name}.*.tmp"))
    for k, ids in shards.items():
        partial = shard_file(out, k)
        stale += [partial.with_name(partial.name + ".partial")]
        for i in ids:
            for final in (sample_file(out, i), failure_file(out, i)):
                stale += list(final.parent.glob(f"{final.name}.*.tmp"))
    removed = 0
    for p in stale:
        if p.exists():
            p.unlink()
            removed += 1
    return removed


def failure_record(task: SampleTask, velocity: str | None, error: str) -> dict[str, Any]:
    """What the manifest keeps of a failed sample: id, split, parameters, speed and error."""
    return {"sample_id": task.sample_id, "split": SPLITS[task.split],
            "parameters": task.named(), "velocity": velocity, "error": error}


def save_result(out: Path, result: SampleResult) -> None:
    """Store one worker result: its arrays (npz) or its failure record (json)."""
    task = result.task
    if result.error is not None:
        write_json(failure_file(out, task.sample_id),
                   failure_record(task, result.velocity, result.error))
        return
    members = {key.replace("/", _SEP): a for key, a in result.arrays.items()}
    members["_parameters"] = np.asarray(task.parameters, np.float64)
    members["_split"] = np.asarray(task.split, np.int8)
    members["_sample_id"] = np.asarray(task.sample_id, np.int64)
    buffer = io.BytesIO()
    np.savez(buffer, **members)
    atomic_write_bytes(sample_file(out, task.sample_id), buffer.getvalue())


def is_done(out: Path, sample_id: int) -> bool:
    """True if the sample has a stored result (arrays or failure)."""
    return sample_file(out, sample_id).exists() or failure_file(out, sample_id).exists()


def load_sample(out: Path, sample_id: int) -> ShardSample:
    """A stored sample as a schema `Sample`, ready for `ShardWriter.write`."""
    density, radiograph, noise = {}, {}, {}
    with np.load(sample_file(out, sample_id)) as z:
        for member in z.files:
            if member.startswith("_"):
                continue
            group, *key = member.split(_SEP)
            target = {"density": density, "radiograph": radiograph, "noise": noise}[group]
            target[tuple(key)] = z[member]
        return ShardSample(sample_id=int(z["_sample_id"]), split=SPLITS[int(z["_split"])],
                           parameters=z["_parameters"], density=density,
                           radiograph=radiograph, noise=noise)


def assemble_shard(out: Path, index: int, sample_ids: list[int], layout: ShardLayout,
                   config_text: str, code_version: str, compression: str | None
                   ) -> dict[str, Any]:
    """Write shard `index` from its stored samples; return its manifest record.

    Samples that failed go into the record's `failed` list, not into the shard; a shard whose
    samples all failed has no file (`file` is None).
    """
    ok = [i for i in sample_ids if sample_file(out, i).exists()]
    failed = [read_json(failure_file(out, i)) for i in sample_ids if i not in set(ok)]
    record: dict[str, Any] = {"index": index, "sample_ids": ok, "failed": failed,
                              "file": None, "sha256": None, "bytes": 0}
    if ok:
        path = shard_file(out, index)
        with ShardWriter(path, layout, n_samples=len(ok), config=config_text,
                         code_version=code_version, compression=compression) as writer:
            for row, sample_id in enumerate(ok):
                writer.write(row, load_sample(out, sample_id))
        record |= {"file": str(path.relative_to(out)), "sha256": sha256(path),
                   "bytes": path.stat().st_size}
    return record


def drop_samples(out: Path, sample_ids: list[int]) -> None:
    """Delete the per-sample files once their shard is recorded."""
    for i in sample_ids:
        sample_file(out, i).unlink(missing_ok=True)
        failure_file(out, i).unlink(missing_ok=True)


def new_part(config_digest: str, part: int, of: int) -> dict[str, Any]:
    return {"format": PART_FORMAT, "version": FORMAT_VERSION, "config_digest": config_digest,
            "part": part, "of": of, "shards": {}}


def parameter_units() -> dict[str, str]:
    from r2pvae.parameters import PARAMETER_UNITS

    return {name: PARAMETER_UNITS[name] for name in PARAMETER_NAMES}
